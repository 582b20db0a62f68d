//! Snapshots of the lowered text of the course shaders (`INSTA_UPDATE=always` to bless), and
//! the line-preservation property the span map relies on.

use std::path::PathBuf;

use vitrail_glsl::{Options, SourceUnit, link_program};

const PAIRS: &[&str] = &[
    "essai",
    "interpolation",
    "diffus",
    "phong",
    "dilatation",
    "texture",
    "jourNuit",
];

fn unit(name: &str) -> SourceUnit {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shaders/course")
        .join(name);
    SourceUnit {
        name: name.into(),
        text: std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
    }
}

/// The lowered text with the prelude (line 1 up to the user's first token: built-in
/// declarations) replaced by its size.
fn user_part(lowered: &str, prelude_len: usize) -> String {
    format!(
        "<prelude: {prelude_len} bytes>{}",
        lowered.get(prelude_len..).unwrap_or("")
    )
}

#[test]
fn course_shaders_lowered() {
    for name in PAIRS {
        let (v, f) = (unit(&format!("{name}.vert")), unit(&format!("{name}.frag")));
        let p = link_program(
            std::slice::from_ref(&v),
            std::slice::from_ref(&f),
            &Options::default(),
        )
        .expect("links");
        for (src, m, ext) in [(&v, &p.vertex, "vert"), (&f, &p.fragment, "frag")] {
            // Every user line keeps its number: each non-empty user line's last identifier
            // appears on the same lowered line (declarations are rewritten, names kept).
            let lowered: Vec<&str> = m.lowered.lines().collect();
            for (k, line) in src.text.lines().enumerate().skip(1) {
                let code = line.split("//").next().unwrap_or("").trim();
                let Some(word) = code
                    .split(|c: char| !c.is_alphanumeric() && c != '_')
                    .rfind(|w| !w.is_empty())
                else {
                    continue;
                };
                if word == "version" {
                    continue;
                }
                assert!(
                    lowered.get(k).is_some_and(|l| l.contains(word)),
                    "{name}.{ext}: line {} `{word}` not on the same lowered line: {:?}",
                    k + 1,
                    lowered.get(k)
                );
            }
            insta::assert_snapshot!(
                format!("{name}_{ext}"),
                user_part(&m.lowered, m.prelude_len)
            );
        }
    }
}
