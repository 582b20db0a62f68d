//! A whole vitrail frame through `vitrail_gl::Context` (the loader's draw + glFinish + read-back,
//! exactly what `vitrail bench` times) for two bench scenes at 1 and 2 threads.

use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use vitrail_benches::{Executor, Renderer, Vitrail};

fn scene(file: &str) -> vitrail_scene::Scene {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(file);
    vitrail_scene::Scene::from_file(&p).unwrap_or_else(|e| panic!("{e}"))
}

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("frame");
    g.sample_size(10);
    for file in ["course_phong.toml", "trivial_fullscreen_1024x768.toml"] {
        let mut s = scene(file);
        s.desc.render.size = [512, 512];
        for threads in [1, 2] {
            let mut v = Vitrail::new(threads, Executor::Jit);
            v.first_frame(&s).unwrap_or_else(|e| panic!("{file}: {e}"));
            let mut k = 1;
            g.bench_function(
                format!("{}/512x512/{threads}t", file.trim_end_matches(".toml")),
                |b| {
                    b.iter(|| {
                        k += 1;
                        v.frame(&s, k).is_ok()
                    })
                },
            );
        }
    }
    g.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);
