//! Texture sampling per quad: the lookups of the benchmark scenes through `sample_quad` (fast
//! path and memoised texture info) and through `sample_quad_reference` (general path,
//! completeness checked per call).
//!
//! `cargo bench -p vitrail-kernel --bench texture` runs criterion. For instruction counts:
//! `VITRAIL_TEXBENCH=trilinear valgrind --tool=callgrind target/release/deps/texture-…` runs
//! one case (`<case>`, `<case>/reference`, or `<case>/soa`: the JIT's entry for a lookup classed
//! fast, `sample_quad_soa_fast`, on SoA buffers) over its quads `ROUNDS` times and exits; divide
//! the entry's inclusive count by `ROUNDS × quads × 4` for instructions per lane.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{Criterion, Throughput};
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, Image, Lod, MagFilter, MinFilter, SamplerParams, Texture, TextureTarget,
    TextureUnit, Wrap, build_mipmaps, sample_quad, sample_quad_reference, sample_quad_soa_fast,
};

const ROUNDS: usize = 10;

struct Case {
    name: &'static str,
    unit: TextureUnit,
    quads: Vec<[[f32; 4]; 4]>,
}

fn checker(size: u32, cells: u32) -> Image {
    let cell = (size / cells).max(1);
    let texels = (0..size * size)
        .map(|k| {
            let (i, j) = (k % size, k / size);
            if ((i / cell) + (j / cell)).is_multiple_of(2) {
                [0.9, 0.7, 0.15, 1.0]
            } else {
                [0.15, 0.23, 0.62, 1.0]
            }
        })
        .collect();
    Image {
        width: size,
        height: size,
        depth: 1,
        texels,
    }
}

fn unit(img: Image, mipmaps: bool, min: MinFilter, mag: MagFilter, wrap: Wrap) -> TextureUnit {
    let mut levels = vec![Some(img.clone())];
    if mipmaps {
        levels.extend(build_mipmaps(&img).into_iter().map(Some));
    }
    let tex = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![levels],
        params: SamplerParams {
            min_filter: min,
            mag_filter: mag,
            wrap_s: wrap,
            wrap_t: wrap,
            ..SamplerParams::default()
        },
    };
    TextureUnit {
        tex_2d: Some(Arc::new(tex)),
        ..TextureUnit::default()
    }
}

/// The quads of a `w`×`h` pixel screen (every pixel centre) mapped to uv · `repeat`.
fn screen(w: usize, h: usize, repeat: f32) -> Vec<[[f32; 4]; 4]> {
    let mut quads = Vec::new();
    for y in (0..h).step_by(2) {
        for x in (0..w).step_by(2) {
            let lane = |dx: usize, dy: usize| {
                let u = ((x + dx) as f32 + 0.5) / w as f32;
                let v = ((y + dy) as f32 + 0.5) / h as f32;
                [u * repeat, v * repeat, 0.0, 0.0]
            };
            quads.push([lane(0, 0), lane(1, 0), lane(0, 1), lane(1, 1)]);
        }
    }
    quads
}

fn cases() -> Vec<Case> {
    vec![
        // textured_mipmap_1024x768 (a band of it): 512² checker ×8 over 1024 px, trilinear.
        Case {
            name: "trilinear",
            unit: unit(
                checker(512, 8),
                true,
                MinFilter::LinearMipmapLinear,
                MagFilter::Linear,
                Wrap::Repeat,
            ),
            quads: screen(1024, 96, 8.0),
        },
        // course_texture: 64² checker magnified, NEAREST/NEAREST, REPEAT.
        Case {
            name: "nearest",
            unit: unit(
                checker(64, 8),
                false,
                MinFilter::Nearest,
                MagFilter::Nearest,
                Wrap::Repeat,
            ),
            quads: screen(512, 192, 1.0),
        },
        // Bilinear magnification of a non-power-of-two texture, CLAMP_TO_EDGE.
        Case {
            name: "bilinear_edge_npot",
            unit: unit(
                checker(100, 5),
                false,
                MinFilter::Linear,
                MagFilter::Linear,
                Wrap::ClampToEdge,
            ),
            quads: screen(512, 192, 1.0),
        },
    ]
}

/// Which entry a run goes through.
#[derive(Clone, Copy)]
enum Entry {
    Aos,
    Reference,
    SoaFast,
}

fn run(unit: &TextureUnit, quads: &[[[f32; 4]; 4]], entry: Entry) -> f32 {
    let mut acc = 0.0;
    let mut out = [[0.0f32; 4]; 4];
    let lod = Lod::Implicit { bias: [0.0; 4] };
    for q in quads {
        match entry {
            Entry::Reference => {
                sample_quad_reference(Some(unit), SamplerKind::D2, black_box(q), lod, &mut out)
            }
            Entry::Aos => sample_quad(Some(unit), SamplerKind::D2, black_box(q), lod, &mut out),
            Entry::SoaFast => {
                let mut c = [0.0f32; 16];
                for (lane, v) in q.iter().enumerate() {
                    for comp in 0..4 {
                        c[comp * 4 + lane] = v[comp];
                    }
                }
                let mut o = [0.0f32; 16];
                sample_quad_soa_fast(unit, SamplerKind::D2, black_box(&c), lod, &mut o);
                out[0][0] = o[0];
                out[3][2] = o[11];
            }
        }
        acc += out[0][0] + out[3][2];
    }
    acc
}

fn main() {
    if let Ok(which) = std::env::var("VITRAIL_TEXBENCH") {
        let (name, entry) = if let Some(n) = which.strip_suffix("/reference") {
            (n.to_string(), Entry::Reference)
        } else if let Some(n) = which.strip_suffix("/soa") {
            (n.to_string(), Entry::SoaFast)
        } else {
            (which.clone(), Entry::Aos)
        };
        let all = cases();
        let Some(case) = all.iter().find(|c| c.name == name) else {
            let names: Vec<_> = all.iter().map(|c| c.name).collect();
            eprintln!("unknown case {which}; cases: {names:?} (optionally /reference or /soa)");
            std::process::exit(2);
        };
        let mut acc = 0.0;
        for _ in 0..ROUNDS {
            acc += run(&case.unit, &case.quads, entry);
        }
        println!(
            "{which}: {} quads x {ROUNDS} rounds = {} lanes (checksum {acc})",
            case.quads.len(),
            case.quads.len() * ROUNDS * 4
        );
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    for case in cases() {
        let mut g = c.benchmark_group(format!("texture/{}", case.name));
        g.throughput(Throughput::Elements(case.quads.len() as u64 * 4));
        g.bench_function("sample_quad", |b| {
            b.iter(|| run(&case.unit, &case.quads, Entry::Aos))
        });
        g.bench_function("soa_fast", |b| {
            b.iter(|| run(&case.unit, &case.quads, Entry::SoaFast))
        });
        g.bench_function("reference", |b| {
            b.iter(|| run(&case.unit, &case.quads, Entry::Reference))
        });
        g.finish();
    }
    c.final_summary();
}
