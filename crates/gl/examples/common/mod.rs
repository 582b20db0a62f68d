//! Shared by the examples: run one course listing in a fresh context and write its PNG to
//! the path given as the first argument, or `target/examples-out/<name>.png`.

use std::path::PathBuf;

use vitrail_gl::Context;

/// Size of the example images.
pub(crate) const SIZE: u32 = 256;

pub(crate) fn run(name: &str) {
    let Some(&(_, draw)) = vitrail_gl::course::EXAMPLES
        .iter()
        .find(|(n, _)| *n == name)
    else {
        eprintln!("no course example named {name}");
        std::process::exit(2);
    };
    let mut gl = Context::new(SIZE, SIZE);
    gl.set_threads(0);
    draw(&mut gl);
    let err = gl.get_error();
    if err != vitrail_gl::NO_ERROR {
        eprintln!(
            "GL error 0x{err:04X}: {}",
            gl.last_error_message().unwrap_or("")
        );
    }
    for w in gl.warnings() {
        eprintln!("warning: {w}");
    }
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("../../target/examples-out")
                .join(format!("{name}.png"))
        });
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    let fb = gl.framebuffer();
    match image::save_buffer(
        &path,
        &fb.to_rgba_top_down(),
        fb.width,
        fb.height,
        image::ColorType::Rgba8,
    ) {
        Ok(()) => println!("{}", path.display()),
        Err(e) => {
            eprintln!("cannot write {}: {e}", path.display());
            std::process::exit(1);
        }
    }
}
