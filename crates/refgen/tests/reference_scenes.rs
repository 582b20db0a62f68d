//! Every scene in `conformance/scenes/` rendered by vitrail (scene loader → `vitrail_gl::Context`,
//! interpreter executor) and compared with its Mesa llvmpipe reference in
//! `conformance/reference/` (DESIGN.md tolerances; `overrides.toml` for per-scene latitude and
//! known vitrail failures, each with its reason). A stale reference (inputs changed since
//! `refgen` ran) fails too. Failures leave actual/reference/diff PNGs in `target/conformance/`.

use std::path::{Path, PathBuf};

use vitrail_compare::{Image, compare, load_png, write_failure_images};
use vitrail_refgen::{Freshness, Overrides, check_reference, scene_name, scenes_in};
use vitrail_scene::{FrameTime, Scene};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn render_vitrail(scene: &Scene, executor: vitrail_gl::Executor) -> Result<Image, String> {
    let [w, h] = scene.desc.render.size;
    let mut ctx = vitrail_gl::Context::new(w, h);
    ctx.set_threads(2);
    ctx.set_executor(executor);
    let loaded =
        vitrail_scene::render(scene, &mut ctx, FrameTime::still()).map_err(|e| e.to_string())?;
    // A loader warning (unknown uniform, unused texture, …) means the scene does not test what
    // its comment says.
    if let Some(w) = scene.warnings.iter().chain(&loaded.warnings).next() {
        return Err(format!("scene warning: {w}"));
    }
    // The loader issues only valid calls; a GL error means the context disagrees with GL 2.1.
    let err = ctx.get_error();
    if err != 0 {
        return Err(format!(
            "GL error {err:#06x} while drawing: {}",
            ctx.last_error_message().unwrap_or("")
        ));
    }
    let rows = ctx.read_pixels(
        0,
        0,
        w as i32,
        h as i32,
        vitrail_gl::RGBA,
        vitrail_gl::UNSIGNED_BYTE,
    );
    let row = (w * 4) as usize;
    let mut rgba: Vec<u8> = rows.chunks_exact(row).rev().flatten().copied().collect();
    rgba.iter_mut().skip(3).step_by(4).for_each(|a| *a = 255);
    Image::new(w, h, rgba).ok_or_else(|| "glReadPixels returned a short buffer".into())
}

#[test]
fn reference_scenes_match_llvmpipe() {
    let root = root();
    let scenes_dir = root.join("conformance/scenes");
    let ref_dir = root.join("conformance/reference");
    let out_dir = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| root.join("target"), PathBuf::from)
        .join("conformance");
    let overrides = Overrides::load(&ref_dir.join("overrides.toml")).unwrap();
    let scenes = scenes_in(&scenes_dir).unwrap();
    assert!(scenes.len() >= 28, "only {} scenes", scenes.len());
    for name in overrides
        .tolerance
        .keys()
        .chain(overrides.known_failure.keys())
    {
        assert!(
            scenes.iter().any(|s| &scene_name(s) == name),
            "overrides.toml names `{name}`, which is not a scene"
        );
    }

    let (mut passed, mut expected_fail) = (0, 0);
    let mut problems = Vec::new();
    for path in &scenes {
        let name = scene_name(path);
        match check_reference(path, &ref_dir) {
            Ok(Freshness::Fresh) => {}
            Ok(other) => {
                problems.push(format!(
                    "{name}: reference not fresh: {other:?} (run refgen)"
                ));
                continue;
            }
            Err(e) => {
                problems.push(format!("{name}: {e}"));
                continue;
            }
        }
        let tol = overrides.tolerance_for(&name);
        // Both executors must match the reference: the JIT (vitrail's default) and the
        // interpreter (the oracle).
        for executor in [vitrail_gl::Executor::Jit, vitrail_gl::Executor::Interp] {
            let label = format!("{name} ({executor:?})");
            let outcome = Scene::from_file(path)
                .map_err(|e| e.to_string())
                .and_then(|s| render_vitrail(&s, executor))
                .and_then(|actual| {
                    let reference = load_png(&ref_dir.join(format!("{name}.png")))?;
                    let o = compare(&actual, &reference, &tol).map_err(|e| e.to_string())?;
                    if !o.passed {
                        let diff = write_failure_images(
                            &out_dir,
                            &format!("{name}-{executor:?}"),
                            &actual,
                            &reference,
                            &tol,
                        )?;
                        return Err(format!("{o}; diff: {}", diff.display()));
                    }
                    Ok(o)
                });
            let known = overrides.known_failure.get(&name);
            match (outcome, known) {
                (Ok(o), None) => {
                    passed += 1;
                    println!("{label}: {o}");
                }
                (Ok(o), Some(k)) => problems.push(format!(
                    "{label}: unexpected pass ({o}); remove its known_failure entry ({})",
                    k.reason
                )),
                (Err(e), Some(_)) => {
                    expected_fail += 1;
                    println!("{label}: known failure: {e}");
                }
                (Err(e), None) => problems.push(format!("{label}: {e}")),
            }
        }
    }
    println!(
        "reference scenes x executors: {passed} passed, {expected_fail} known failures, {} unexpected, of {} scenes x 2 executors",
        problems.len(),
        scenes.len()
    );
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}
