//! vitrail-benches: measuring the whole data path. Scene files go through `vitrail_scene` into
//! both `vitrail_gl::Context` and Mesa llvmpipe (EGL surfaceless) in the same process, frames
//! alternating ([`harness`]); the printed lines ([`lines`]) are what `vitrail bench` shows and
//! what [`results`] turns into `benches/RESULTS.md`. The criterion benches in `benches/benches/`
//! time the stages (front end, kernel builds, kernels, a frame) on their own.

pub mod harness;
pub mod lines;
pub mod results;
pub mod stats;

// The reference generator's GL function table and `GlTarget`, reused for a context that
// lives over many frames (refgen itself makes a fresh context per image).
use vitrail_refgen::{glfns, target as refgen_target};

#[allow(unsafe_code, reason = "EGL setup and GL calls of the llvmpipe side")]
pub mod llvmpipe;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

pub use harness::{Executor, Plan, Renderer, Vitrail};
pub use lines::{Line, Side};
pub use stats::{Summary, median};

/// Set in a child's environment by [`run_child`], so it does not spawn children itself.
pub const CHILD_ENV: &str = "VITRAIL_BENCH_CHILD";

/// One in-process run.
#[derive(Clone, Debug)]
pub struct Options {
    pub scenes: Vec<PathBuf>,
    pub plan: Plan,
    pub threads: usize,
    pub size: Option<[u32; 2]>,
    pub llvmpipe: bool,
    pub executor: Executor,
    /// Render on this side only (the `--memory` children); `None`: vitrail, and llvmpipe when
    /// `llvmpipe` is set.
    pub only: Option<Side>,
    /// After the scene, print this process's peak RSS (one scene per process, see `--memory`).
    pub peak_rss: bool,
}

/// This process's peak resident set size in MiB (`VmHWM` of `/proc/self/status`), or `None`
/// where the kernel does not report it.
pub fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    vm_hwm_mib(&status)
}

/// The `VmHWM:` field of a `/proc/PID/status` text, in MiB.
pub fn vm_hwm_mib(status: &str) -> Option<f64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut w = line.split_whitespace().skip(1);
    let kib: f64 = w.next()?.parse().ok()?;
    (w.next()? == "kB").then_some(kib / 1024.0)
}

/// The name a scene is reported under: its file stem, plus the size when `--size` overrides it.
pub fn scene_name(path: &Path) -> String {
    path.file_stem()
        .map_or_else(
            || path.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        )
        .replace(char::is_whitespace, "_")
}

/// The environment llvmpipe runs with, besides `LP_NUM_THREADS`: no shader disk cache (so
/// first-frame times include the LLVM compiles), and Mesa's driconf option that accepts the
/// GLSL 1.20 conveniences in 1.10 shaders (the course's `1-eclaire`), as vitrail's lenient
/// default mode and NVIDIA's compiler do.
pub const MESA_ENV: &[(&str, &str)] = &[
    ("MESA_SHADER_CACHE_DISABLE", "true"),
    ("allow_glsl_120_subset_in_110", "true"),
];

/// Whether this process's environment already is what llvmpipe needs for `threads`.
pub fn env_ready(threads: usize) -> bool {
    std::env::var("LP_NUM_THREADS").ok() == Some(threads.to_string())
        && MESA_ENV
            .iter()
            .all(|(k, v)| std::env::var(k).ok().as_deref() == Some(*v))
}

/// What [`run_in_process`] measured, and the scenes that failed (each message names its file).
#[derive(Clone, Debug, Default)]
pub struct Outcome {
    pub lines: Vec<Line>,
    pub errors: Vec<String>,
}

/// Runs every scene in this process, calling `emit` with each line as soon as it is known. A
/// scene that fails (a shader one side rejects, a GL error) is reported in
/// [`Outcome::errors`] and the run goes on; `Err` is for a run that cannot start.
pub fn run_in_process(opts: &Options, emit: &mut dyn FnMut(&str)) -> Result<Outcome, String> {
    if opts.llvmpipe && !env_ready(opts.threads) {
        return Err(format!(
            "llvmpipe needs LP_NUM_THREADS={} and {} in the environment before it starts",
            opts.threads,
            MESA_ENV
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
    }
    if opts.peak_rss && opts.scenes.len() != 1 {
        return Err("a peak-RSS run takes exactly one scene (the figure is per process)".into());
    }
    let run_vitrail = opts.only != Some(Side::Llvmpipe);
    let run_mesa = match opts.only {
        Some(side) => side == Side::Llvmpipe,
        None => opts.llvmpipe,
    };
    if opts.peak_rss && run_vitrail && run_mesa {
        return Err("a peak-RSS run renders on one side only (`only`)".into());
    }
    let mesa = if run_mesa {
        Some(llvmpipe::Llvmpipe::open()?)
    } else {
        None
    };
    let mut all = Outcome::default();
    let mut mesa_reported = false;
    for path in &opts.scenes {
        let mut scene = match vitrail_scene::Scene::from_file(path) {
            Ok(s) => s,
            Err(e) => {
                all.errors.push(e.to_string());
                continue;
            }
        };
        if let Some(size) = opts.size {
            scene.desc.render.size = size;
        }
        let name = scene_name(path);
        let mut v = Vitrail::new(opts.threads, opts.executor);
        let mut l = mesa.as_ref().map(llvmpipe::Llvmpipe::renderer);
        let mut sides: Vec<&mut dyn Renderer> = Vec::new();
        if run_vitrail {
            sides.push(&mut v);
        }
        if let Some(l) = l.as_mut() {
            sides.push(l);
        }
        let lines = harness::run_scene(
            &name,
            &scene,
            opts.plan,
            opts.threads,
            opts.executor,
            &mut sides,
        );
        drop(sides);
        if let Some(l) = &l
            && !mesa_reported
            && !l.version.is_empty()
        {
            emit(&format!("# mesa {} | {}", l.version, l.renderer));
            mesa_reported = true;
        }
        match lines {
            Ok(mut lines) => {
                if opts.peak_rss {
                    let side = if run_vitrail {
                        Side::Vitrail
                    } else {
                        Side::Llvmpipe
                    };
                    let mib = peak_rss_mib().ok_or("this system does not report peak RSS")?;
                    lines.push(Line::PeakRss { name, side, mib });
                }
                for l in &lines {
                    emit(&l.to_string());
                }
                all.lines.extend(lines);
            }
            Err(e) => all.errors.push(format!("{}: {e}", path.display())),
        }
    }
    Ok(all)
}

/// What a child run reported.
#[derive(Clone, Debug, Default)]
pub struct ChildRun {
    pub threads: usize,
    pub lines: Vec<Line>,
    /// `GL_VERSION | GL_RENDERER` of llvmpipe, when it ran.
    pub mesa: Option<String>,
    /// Whether the child reported failures (its stderr, shown as it ran, says which).
    pub failed: bool,
}

/// Runs `cmd` (this program, asked for one thread count) with llvmpipe's environment set,
/// echoing its output and parsing the lines back.
pub fn run_child(mut cmd: Command, threads: usize) -> Result<ChildRun, String> {
    cmd.env("LP_NUM_THREADS", threads.to_string())
        .envs(MESA_ENV.iter().copied())
        .env(CHILD_ENV, "1")
        .stdout(Stdio::piped());
    let mut child = cmd
        .spawn()
        .map_err(|e| format!("cannot start the benchmark child: {e}"))?;
    let mut run = ChildRun {
        threads,
        ..ChildRun::default()
    };
    if let Some(out) = child.stdout.take() {
        for line in BufReader::new(out).lines() {
            let line = line.map_err(|e| format!("reading the child's output: {e}"))?;
            println!("{line}");
            if let Some(m) = line.strip_prefix("# mesa ") {
                run.mesa = Some(m.to_owned());
            } else if let Some(l) = lines::parse(&line) {
                run.lines.push(l);
            }
        }
    }
    let status = child
        .wait()
        .map_err(|e| format!("waiting for the child: {e}"))?;
    if !status.success() {
        return Err(format!(
            "the benchmark run with {threads} thread(s) failed ({status})"
        ));
    }
    Ok(run)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vm_hwm_is_read_in_mib() {
        let status =
            "Name:\tvitrail\nVmPeak:\t  300000 kB\nVmHWM:\t   51200 kB\nVmRSS:\t 1024 kB\n";
        assert_eq!(vm_hwm_mib(status), Some(50.0));
        assert_eq!(vm_hwm_mib("VmRSS:\t 1024 kB\n"), None);
        assert_eq!(vm_hwm_mib("VmHWM:\t 12 MB\n"), None);
        // This process is running, so it has a high-water mark on Linux.
        if cfg!(target_os = "linux") {
            assert!(peak_rss_mib().is_some_and(|m| m > 0.0));
        }
    }
}
