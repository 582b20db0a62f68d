//! `vitrail render`: a scene file and/or shaders → PNG, PNG sequence or GIF.
//!
//! Inputs by extension (glslViewer's convention): `.toml` a scene, `.vert`/`.vs` and
//! `.frag`/`.fs` shaders overriding the scene's. A lone fragment shader renders a full-screen
//! quad; a vertex + fragment pair without a scene renders the default sphere.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use vitrail_scene::scene::{CliUniform, StageKind, shader_stage};
use vitrail_scene::{FrameTime, RenderError, Scene, SceneError};

use crate::frames::{FrameSink, Output};

/// Arguments of `vitrail render`.
#[derive(clap::Args)]
pub(crate) struct Args {
    /// A scene file (.toml) and/or shader files (.vert/.vs, .frag/.fs).
    files: Vec<PathBuf>,
    /// Output PNG (`-` for stdout); with several frames a pattern like `frames/f_%04d.png`.
    /// Default `out.png`, or none when `--gif` is given.
    #[arg(short, long)]
    output: Option<String>,
    /// Image size, overriding the scene's `[render] size`.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<[u32; 2]>,
    /// Mesh for every object: a built-in name (square, cube8, cube, sphere, torus, plane) or a
    /// .obj path.
    #[arg(long, value_name = "NAME|PATH")]
    mesh: Option<String>,
    /// A PNG/JPEG texture, bound to the next free unit and to SAMPLER (default: the program's
    /// next unset sampler).
    #[arg(long, value_name = "[SAMPLER=]FILE")]
    texture: Vec<String>,
    /// A uniform value, typed by the shader's declaration (`facteur=0.1`, `teinte=1,0.5,0`).
    #[arg(long, value_name = "NAME=V[,V..]")]
    uniform: Vec<String>,
    /// Number of frames (t = k / fps), overriding `[animation] frames`.
    #[arg(long)]
    frames: Option<u32>,
    /// Frames per second, overriding `[animation] fps`.
    #[arg(long)]
    fps: Option<f32>,
    /// Also (or only, with `-o` left default) write the frames as an animated GIF.
    #[arg(long, value_name = "OUT.gif")]
    gif: Option<PathBuf>,
    /// Rasterizer threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Shader executor.
    #[arg(long, value_enum, default_value = "jit")]
    executor: ExecutorArg,
    /// Keep the framebuffer's alpha in the PNG/GIF. By default images are opaque, as a window
    /// shows them (the course's `gl_FragColor = vec4(0.0, 1.0, 0.0, 0.0)` is a green square).
    #[arg(long)]
    keep_alpha: bool,
    /// Re-render whenever the scene, a shader or a texture file changes (Ctrl-C to stop).
    #[arg(long)]
    watch: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum ExecutorArg {
    Interp,
    Jit,
}

fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{s}`: expected WxH, e.g. 512x512"))?;
    let p = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|&n| (1..=16384).contains(&n))
    };
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok([w, h]),
        _ => Err(format!(
            "`{s}`: width and height must be integers in 1..=16384"
        )),
    }
}

/// What went wrong, and the exit code it maps to.
enum Failure {
    /// Shader compile or link errors: exit 1.
    Shader(String),
    /// Usage, scene or I/O errors: exit 2.
    Other(String),
}

impl From<SceneError> for Failure {
    fn from(e: SceneError) -> Self {
        Failure::Other(e.to_string())
    }
}

impl From<RenderError> for Failure {
    fn from(e: RenderError) -> Self {
        match e {
            RenderError::Shader(s) => Failure::Shader(s.rendered),
            RenderError::Scene(s) => s.into(),
        }
    }
}

pub(crate) fn run(args: Args) -> ExitCode {
    let result = render_once(&args);
    let code = report(&result);
    if !args.watch {
        return code;
    }
    watch(&args)
}

fn report(result: &Result<(), Failure>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Shader(s)) => {
            eprintln!("{}", s.trim_end());
            ExitCode::from(1)
        }
        Err(Failure::Other(s)) => {
            eprintln!("{}", s.trim_end());
            ExitCode::from(2)
        }
    }
}

/// Builds the scene the arguments describe.
fn build_scene(args: &Args) -> Result<Scene, Failure> {
    let mut scene_file = None;
    let (mut vert, mut frag) = (None, None);
    for f in &args.files {
        match (f.extension().and_then(|e| e.to_str()), shader_stage(f)) {
            (Some("toml"), _) if scene_file.is_none() => scene_file = Some(f),
            (Some("toml"), _) => {
                return Err(Failure::Other(format!(
                    "error: two scene files given ({})",
                    f.display()
                )));
            }
            (_, Some(StageKind::Vertex)) => vert = Some(f),
            (_, Some(StageKind::Fragment)) => frag = Some(f),
            _ => {
                return Err(Failure::Other(format!(
                    "error: `{}`: not a scene (.toml) or shader (.vert/.vs, .frag/.fs) file",
                    f.display()
                )));
            }
        }
    }
    let mut scene = match (scene_file, vert, frag) {
        (Some(s), _, _) => Scene::from_file(s)?,
        (None, Some(_), Some(_)) => Scene::default_3d(),
        (None, None, Some(_)) => Scene::fragment_only(),
        (None, Some(_), None) => {
            return Err(Failure::Other(
                "error: a vertex shader alone cannot render; give a fragment shader too".into(),
            ));
        }
        (None, None, None) => {
            return Err(Failure::Other(
                "error: nothing to render: give a scene (.toml) or shader files".into(),
            ));
        }
    };
    for s in [vert, frag].into_iter().flatten() {
        scene.set_shader_file(s)?;
    }
    if let Some(size) = args.size {
        scene.desc.render.size = size;
    }
    if let Some(m) = &args.mesh {
        scene.set_mesh(m)?;
    }
    for t in &args.texture {
        let (sampler, file) = match t.split_once('=') {
            Some((s, f)) => (Some(s), f),
            None => (None, t.as_str()),
        };
        scene.add_texture(sampler, Path::new(file))?;
    }
    for u in &args.uniform {
        let (name, v) = u.split_once('=').ok_or_else(|| {
            Failure::Other(format!("error: --uniform `{u}`: expected NAME=V[,V..]"))
        })?;
        let value = vitrail_scene::uniforms::value_from_cli(v)
            .map_err(|m| Failure::Other(format!("error: --uniform {name}: {m}")))?;
        scene.cli_uniforms.push(CliUniform {
            name: name.trim().to_owned(),
            value,
        });
    }
    Ok(scene)
}

fn render_once(args: &Args) -> Result<(), Failure> {
    let scene = build_scene(args)?;
    let frames = args.frames.unwrap_or(scene.desc.animation.frames).max(1);
    let fps = args.fps.unwrap_or(scene.desc.animation.fps);
    if !(fps.is_finite() && fps > 0.0) {
        return Err(Failure::Other(format!(
            "error: fps must be a positive number, found {fps}"
        )));
    }
    let output = Output::choose(args.output.as_deref(), frames, args.gif.as_deref())
        .map_err(Failure::Other)?;
    let [w, h] = scene.desc.render.size;
    let mut ctx = vitrail_gl::Context::new(w, h);
    ctx.set_threads(
        args.threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
    );
    ctx.set_executor(match args.executor {
        ExecutorArg::Interp => vitrail_gl::Executor::Interp,
        ExecutorArg::Jit => vitrail_gl::Executor::Jit,
    });

    for w in &scene.warnings {
        eprintln!("{w}");
    }
    let loaded = vitrail_scene::init(&scene, &mut ctx)?;
    if let Some(p) = &loaded.program {
        for w in &p.warnings {
            eprintln!("{}", w.trim_end());
        }
    }
    for w in &loaded.warnings {
        eprintln!("{w}");
    }
    let mut sink = FrameSink::new(output, frames, fps, [w, h]);
    let mut warned = 0;
    for k in 0..frames {
        vitrail_scene::draw(&scene, &loaded, &mut ctx, FrameTime::nth(k, fps));
        let err = ctx.get_error();
        if err != 0 {
            let msg = ctx.last_error_message().unwrap_or("").to_owned();
            eprintln!("warning: GL error {err:#06x} while drawing frame {k}: {msg}");
        }
        // The context keeps every warning; print each once.
        for w in &ctx.warnings()[warned..] {
            eprintln!("warning: {w}");
        }
        warned = ctx.warnings().len();
        let rows = ctx.read_pixels(
            0,
            0,
            w as i32,
            h as i32,
            vitrail_gl::RGBA,
            vitrail_gl::UNSIGNED_BYTE,
        );
        let mut image = flip_rows(&rows, w as usize, h as usize);
        if !args.keep_alpha {
            image.iter_mut().skip(3).step_by(4).for_each(|a| *a = 255);
        }
        sink.push(k, image).map_err(Failure::Other)?;
    }
    sink.finish().map_err(Failure::Other)
}

/// GL rows are bottom-up; images are top-down.
fn flip_rows(rgba: &[u8], w: usize, h: usize) -> Vec<u8> {
    let row = w * 4;
    if rgba.len() != row * h {
        return vec![0; row * h];
    }
    rgba.chunks_exact(row).rev().flatten().copied().collect()
}

/// Files whose change triggers a re-render.
fn watched_files(args: &Args) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = args.files.clone();
    if let Ok(scene) = build_scene(args) {
        let dir = scene
            .path
            .as_ref()
            .and_then(|p| p.parent())
            .map(Path::to_path_buf)
            .unwrap_or_default();
        // Generated stages (the full-screen quad's vertex shader) have no file.
        for s in [&scene.vertex, &scene.fragment]
            .into_iter()
            .flatten()
            .filter(|s| Path::new(&s.name).is_file())
        {
            out.push(PathBuf::from(&s.name));
        }
        for o in &scene.objects {
            for t in &o.textures {
                if let Some(f) = &t.desc.file {
                    out.push(dir.join(f.get_ref()));
                }
            }
        }
    }
    out.extend(
        args.texture
            .iter()
            .map(|t| PathBuf::from(t.split_once('=').map_or(t.as_str(), |x| x.1))),
    );
    out.sort();
    out.dedup();
    out
}

fn mtimes(files: &[PathBuf]) -> Vec<Option<std::time::SystemTime>> {
    files
        .iter()
        .map(|f| std::fs::metadata(f).and_then(|m| m.modified()).ok())
        .collect()
}

/// Polls modification times (no notify thread: editors' atomic saves replace the file, which a
/// stat sees as well) and re-renders on change.
fn watch(args: &Args) -> ExitCode {
    let mut files = watched_files(args);
    let mut last = mtimes(&files);
    eprintln!("watching {} file(s); Ctrl-C to stop", files.len());
    loop {
        std::thread::sleep(std::time::Duration::from_millis(300));
        let now = mtimes(&files);
        if now != last {
            // Let the editor finish writing.
            std::thread::sleep(std::time::Duration::from_millis(100));
            let result = render_once(args);
            if result.is_ok() {
                eprintln!("rendered {}", args.output.as_deref().unwrap_or("out.png"));
            }
            let _ = report(&result);
            files = watched_files(args);
            last = mtimes(&files);
        }
    }
}
