//! Development aid: lower one shader file and print the lowered text and the diagnostics.
//! `cargo run -p vitrail-glsl --example lower -- FILE.vert|FILE.frag`

use vitrail_glsl::{ErrorFormat, Options, SourceUnit, Stage, compile_stage, render_diagnostics};

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: lower FILE");
        return;
    };
    let stage = if path.ends_with(".vert") {
        Stage::Vertex
    } else {
        Stage::Fragment
    };
    let unit = SourceUnit {
        name: path.clone(),
        text: std::fs::read_to_string(&path).unwrap_or_default(),
    };
    match compile_stage(stage, std::slice::from_ref(&unit), &Options::default()) {
        Ok((m, w)) => {
            println!("{}", m.lowered);
            print!("{}", render_diagnostics(&w, &[unit], ErrorFormat::Gnu));
        }
        Err(d) => print!(
            "{}",
            render_diagnostics(&d.items, &[unit], ErrorFormat::Gnu)
        ),
    }
}
