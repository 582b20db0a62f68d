//! Print the naga IR of a course program's fragment stage (debugging aid).
fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "phong".into());
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders/course/");
    let unit = |n: String| vitrail_glsl::SourceUnit {
        text: std::fs::read_to_string(format!("{dir}{n}")).expect("course shader"),
        name: n,
    };
    let prog = vitrail_glsl::link_program(
        &[unit(format!("{name}.vert"))],
        &[unit(format!("{name}.frag"))],
        &Default::default(),
    )
    .expect("links");
    for (_, f) in prog.fragment.module.functions.iter() {
        println!(
            "fn {:?}: {} expressions, body {:#?}",
            f.name,
            f.expressions.len(),
            f.body
        );
        for (h, e) in f.expressions.iter() {
            println!("  {h:?} {e:?}");
        }
    }
}
