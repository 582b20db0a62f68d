//! `refgen SCENE.toml... --out conformance/reference/`: reference PNGs + JSON sidecars from Mesa
//! llvmpipe; `--check` reports stale or missing references without Mesa.
//!
//! Exit codes: 0 ok, 1 stale/missing references (`--check`) or a scene that failed to render,
//! 2 usage or Mesa unavailable.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use vitrail_refgen::{Freshness, Sidecar, check_reference, inputs_hash, mesa, scene_inputs};

#[derive(Parser)]
#[command(
    name = "refgen",
    about = "Reference images from Mesa llvmpipe for vitrail scenes"
)]
struct Args {
    /// Scene files (TOML); a directory means every `*.toml` in it.
    #[arg(required = true)]
    scenes: Vec<PathBuf>,
    /// Where NAME.png and NAME.json go.
    #[arg(long, default_value = "conformance/reference")]
    out: PathBuf,
    /// Only compare the recorded input hashes with the files now (no Mesa needed).
    #[arg(long)]
    check: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let mut scenes = Vec::new();
    for s in &args.scenes {
        if s.is_dir() {
            match vitrail_refgen::scenes_in(s) {
                Ok(v) => scenes.extend(v),
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            }
        } else {
            scenes.push(s.clone());
        }
    }
    if args.check {
        return check(&scenes, &args);
    }
    let mesa = match mesa::Mesa::open() {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create `{}`: {e}", args.out.display());
        return ExitCode::from(2);
    }
    let mut failed = 0;
    for path in &scenes {
        match generate(&mesa, path, &args) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                failed += 1;
                // Scene errors already read `error: file:line:col: …`.
                let e = e.strip_prefix("error: ").unwrap_or(&e);
                eprintln!("error: {}: {e}", path.display());
            }
        }
    }
    println!("{} written, {failed} failed", scenes.len() - failed);
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn generate(mesa: &mesa::Mesa, path: &std::path::Path, args: &Args) -> Result<String, String> {
    let scene = vitrail_scene::Scene::from_file(path).map_err(|e| e.to_string())?;
    let inputs = scene_inputs(path)?;
    let hash = inputs_hash(&inputs)?;
    let r = mesa.render(&scene)?;
    let name = vitrail_refgen::scene_name(path);
    let png = args.out.join(format!("{name}.png"));
    vitrail_compare::save_png(&png, &r.image)?;
    let side = Sidecar {
        scene: path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        size: [r.image.width, r.image.height],
        mesa_version: vitrail_refgen::version_after(&r.gl_version, "Mesa"),
        llvm_version: vitrail_refgen::version_after(&r.gl_renderer, "LLVM"),
        gl_version: r.gl_version,
        gl_renderer: r.gl_renderer,
        lp_num_threads: std::env::var("LP_NUM_THREADS").ok(),
        inputs: inputs.into_iter().map(|(rel, _)| rel).collect(),
        inputs_hash: hash,
        generator: concat!("vitrail-refgen ", env!("CARGO_PKG_VERSION")).into(),
    };
    let json = serde_json::to_string_pretty(&side).map_err(|e| e.to_string())? + "\n";
    let jpath = args.out.join(format!("{name}.json"));
    std::fs::write(&jpath, json).map_err(|e| format!("cannot write `{}`: {e}", jpath.display()))?;
    Ok(format!(
        "{} ({}, {})",
        png.display(),
        side.gl_renderer,
        side.gl_version
    ))
}

fn check(scenes: &[PathBuf], args: &Args) -> ExitCode {
    let mut bad = 0;
    for path in scenes {
        match check_reference(path, &args.out) {
            Ok(Freshness::Fresh) => {}
            Ok(Freshness::Missing(what)) => {
                bad += 1;
                println!("{}: missing reference `{what}`", path.display());
            }
            Ok(Freshness::Stale { recorded, now }) => {
                bad += 1;
                println!(
                    "{}: stale reference (recorded {recorded}, inputs now {now}); rerun refgen",
                    path.display()
                );
            }
            Err(e) => {
                bad += 1;
                println!("{}: {e}", path.display());
            }
        }
    }
    println!("{} fresh, {bad} stale or missing", scenes.len() - bad);
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}
