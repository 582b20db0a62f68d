//! Property test: course shaders mutated at the token level (delete, duplicate, swap tokens)
//! always yield a result or diagnostics — never a panic or a hang.

use std::path::PathBuf;

use proptest::prelude::*;
use vitrail_glsl::{Options, SourceUnit, Stage, compile_unit, link_program};

fn sources() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shaders/course");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "vert" || x == "frag"))
                .map(|p| {
                    (
                        p.display().to_string(),
                        std::fs::read_to_string(&p).unwrap_or_default(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Split into crude tokens (identifiers/numbers, single punctuation, whitespace runs kept).
fn tokens(s: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for c in s.chars() {
        let word = c.is_alphanumeric() || c == '_' || c == '.';
        match out.last_mut() {
            Some(last)
                if word
                    && last
                        .chars()
                        .all(|d| d.is_alphanumeric() || d == '_' || d == '.') =>
            {
                last.push(c)
            }
            Some(last) if c.is_whitespace() && last.chars().all(char::is_whitespace) => {
                last.push(c)
            }
            _ => out.push(c.to_string()),
        }
    }
    out
}

#[derive(Clone, Debug)]
enum Edit {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        any::<usize>().prop_map(Edit::Duplicate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap(a, b)),
    ]
}

fn apply(mut t: Vec<String>, edits: &[Edit]) -> String {
    for e in edits {
        if t.is_empty() {
            break;
        }
        let n = t.len();
        match *e {
            Edit::Delete(i) => {
                t.remove(i % n);
            }
            Edit::Duplicate(i) => {
                let x = t[i % n].clone();
                t.insert(i % n, x);
            }
            Edit::Swap(a, b) => t.swap(a % n, b % n),
        }
    }
    t.concat()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutated_course_shaders_never_panic(pick in any::<usize>(), edits in prop::collection::vec(edit(), 1..6)) {
        let srcs = sources();
        prop_assume!(!srcs.is_empty());
        let (name, text) = &srcs[pick % srcs.len()];
        let mutated = apply(tokens(text), &edits);
        let stage = if name.ends_with(".vert") { Stage::Vertex } else { Stage::Fragment };
        let unit = SourceUnit { name: name.clone(), text: mutated };
        // Either outcome is fine; reaching here without a panic is the property.
        let compiled = compile_unit(stage, &unit, &Options::default());
        if let Err(d) = &compiled {
            prop_assert!(!d.items.is_empty(), "a failed compile must say why");
        }
        let partner = name.replace(".vert", ".frag");
        if stage == Stage::Vertex
            && let Some((_, f)) = srcs.iter().find(|(n, _)| *n == partner) {
                let fs = SourceUnit { name: partner.clone(), text: f.clone() };
                let _ = link_program(&[unit], &[fs], &Options::default());
            }
    }
}
