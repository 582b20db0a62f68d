//! `a || b` and `a && b` evaluate `b` only when they must (GLSL 1.10 §5.9), but naga's GLSL
//! front end evaluates both operands. Its `?:` does evaluate one branch only (it becomes an
//! `if`), so an operator whose later operands have side effects is spelled with it:
//! `a || b` → `((a) ? true : (b))`, `a && b` → `((a) ? (b) : false)`. Operators without side
//! effects on their right stay as they are (an `if` costs more than a select).
//!
//! The scan works on a function body's tokens: expression regions are delimited by brackets,
//! `;`, `,`, `?`, `:`, assignments and statement keywords; inside a region, `||` binds loosest,
//! then `^^`, then `&&` (GLSL 1.10 §5.1).

use std::collections::{HashMap, HashSet};

use crate::pp::Tok;

/// Text to insert before a token, to emit instead of a token, and to insert after a token.
#[derive(Debug, Default)]
pub(crate) struct Rewrites {
    pub(crate) before: HashMap<usize, Vec<String>>,
    pub(crate) replace: HashMap<usize, String>,
    pub(crate) after: HashMap<usize, Vec<String>>,
}

const ASSIGN: [&str; 11] = [
    "=", "+=", "-=", "*=", "/=", "%=", "<<=", ">>=", "&=", "|=", "^=",
];

/// Plans the rewrites for the tokens `range` (a body, braces excluded). `user_funcs` are the
/// functions the program defines: a call to one may have side effects; built-ins do not.
pub(crate) fn plan(
    toks: &[Tok],
    range: std::ops::Range<usize>,
    user_funcs: &HashSet<&str>,
) -> Rewrites {
    let mut rw = Rewrites::default();
    // Region starts, one per open bracket (the body itself is the outermost).
    let mut stack = vec![range.start];
    for k in range.clone() {
        let t = toks[k].text.as_str();
        match t {
            "(" | "[" | "{" => stack.push(k + 1),
            ")" | "]" | "}" if stack.len() > 1 => {
                let s = stack.pop().unwrap_or(k);
                region(toks, s..k, user_funcs, &mut rw);
                // The region began right after its opening bracket.
                let keyword = s
                    .checked_sub(2)
                    .is_some_and(|p| matches!(toks[p].text.as_str(), "if" | "while" | "for"));
                // `if (c) a || ++b;`: the statement's expression starts after the `)`.
                if ((t == ")" && keyword) || t == "}")
                    && let Some(top) = stack.last_mut()
                {
                    *top = k + 1;
                }
            }
            ";" | "," | "?" | ":" | "return" | "else" | "do" => {
                if let Some(top) = stack.last_mut() {
                    let s = *top;
                    region(toks, s..k, user_funcs, &mut rw);
                    *top = k + 1;
                }
            }
            _ if ASSIGN.contains(&t) => {
                if let Some(top) = stack.last_mut() {
                    let s = *top;
                    region(toks, s..k, user_funcs, &mut rw);
                    *top = k + 1;
                }
            }
            _ => {}
        }
    }
    if let Some(&s) = stack.first() {
        region(toks, s..range.end, user_funcs, &mut rw);
    }
    rw
}

/// Positions of `op` at bracket depth 0 in `r`.
fn top_level(toks: &[Tok], r: &std::ops::Range<usize>, op: &str) -> Vec<usize> {
    let mut depth = 0i32;
    let mut out = Vec::new();
    for k in r.clone() {
        match toks[k].text.as_str() {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => depth -= 1,
            t if depth == 0 && t == op => out.push(k),
            _ => {}
        }
    }
    out
}

fn has_side_effects(toks: &[Tok], r: std::ops::Range<usize>, user_funcs: &HashSet<&str>) -> bool {
    r.clone().any(|k| {
        let t = toks[k].text.as_str();
        t == "++"
            || t == "--"
            || ASSIGN.contains(&t)
            || (user_funcs.contains(t) && toks.get(k + 1).is_some_and(|n| n.is("(")))
    })
}

/// One expression region without top-level separators.
fn region(toks: &[Tok], r: std::ops::Range<usize>, user_funcs: &HashSet<&str>, rw: &mut Rewrites) {
    if r.is_empty() {
        return;
    }
    for (op, level) in [("||", 0), ("^^", 1), ("&&", 2)] {
        let at = top_level(toks, &r, op);
        if at.is_empty() {
            continue;
        }
        let mut bounds = vec![r.start];
        for &p in &at {
            bounds.push(p + 1);
        }
        let operands: Vec<std::ops::Range<usize>> = bounds
            .iter()
            .enumerate()
            .map(|(i, &s)| s..at.get(i).copied().unwrap_or(r.end))
            .collect();
        let rewrite = level != 1
            && operands
                .iter()
                .skip(1)
                .any(|o| has_side_effects(toks, o.clone(), user_funcs));
        if rewrite {
            let n = at.len();
            rw.before
                .entry(r.start)
                .or_default()
                .push("(".repeat(n + 1));
            for (i, &p) in at.iter().enumerate() {
                let s = match (level, i) {
                    (0, 0) => ") ? true : (",
                    (0, _) => ")) ? true : (",
                    (_, 0) => ") ? (",
                    (_, _) => ") : false) ? (",
                };
                rw.replace.insert(p, s.to_string());
            }
        }
        for o in &operands {
            region(toks, o.clone(), user_funcs, rw);
        }
        if rewrite {
            let end = if level == 0 { "))" } else { ") : false)" };
            rw.after.entry(r.end - 1).or_default().push(end.to_string());
        }
        return;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pp::TokKind;

    /// The body text with the rewrites applied, tokens separated by spaces.
    fn rewrite(src: &str, funcs: &[&str]) -> String {
        let toks: Vec<Tok> = src
            .split_whitespace()
            .map(|w| Tok {
                kind: if w.starts_with(|c: char| c.is_alphabetic() || c == '_') {
                    TokKind::Ident
                } else if w.starts_with(|c: char| c.is_ascii_digit()) {
                    TokKind::Float
                } else {
                    TokKind::Punct
                },
                text: w.to_string(),
                unit: 0,
                start: 0,
                line: 1,
            })
            .collect();
        let user: HashSet<&str> = funcs.iter().copied().collect();
        let rw = plan(&toks, 0..toks.len(), &user);
        let mut out = Vec::new();
        for (k, t) in toks.iter().enumerate() {
            out.extend(rw.before.get(&k).into_iter().flatten().cloned());
            out.push(
                rw.replace
                    .get(&k)
                    .cloned()
                    .unwrap_or_else(|| t.text.clone()),
            );
            out.extend(rw.after.get(&k).into_iter().flatten().cloned());
        }
        out.join(" ")
    }

    #[test]
    fn side_effects_on_the_right_become_conditionals() {
        assert_eq!(
            rewrite("if ( x >= 0.5 || ++ x >= 0.0 ) { x += 0.1 ; }", &[]),
            "if ( (( x >= 0.5 ) ? true : ( ++ x >= 0.0 )) ) { x += 0.1 ; }"
        );
        assert_eq!(
            rewrite("b = i < n && f ( i ) ;", &["f"]),
            "b = (( i < n ) ? ( f ( i ) ) : false) ;"
        );
        assert_eq!(
            rewrite("return a || b || c ++ ;", &[]),
            "return ((( a ) ? true : ( b )) ? true : ( c ++ )) ;"
        );
    }

    #[test]
    fn pure_operands_and_other_separators_are_left_alone() {
        for src in [
            "if ( a || b ) discard ;",
            "x = a && sin ( y ) > 0.0 ;",
            "c = ++ a || b ;",
            "f ( a || b , c ++ ) ;",
        ] {
            assert_eq!(rewrite(src, &[]), src, "{src}");
        }
        // `^^` evaluates both sides anyway; only the `&&` inside its operand is rewritten.
        assert_eq!(
            rewrite("x = a ^^ b && ++ c ;", &[]),
            "x = a ^^ (( b ) ? ( ++ c ) : false) ;"
        );
    }

    #[test]
    fn nested_levels_close_inside_out() {
        assert_eq!(
            rewrite("x = a || b && ++ c ;", &[]),
            "x = (( a ) ? true : ( (( b ) ? ( ++ c ) : false) )) ;"
        );
        assert_eq!(
            rewrite("if ( c ) y = a || g ( ) ;", &["g"]),
            "if ( c ) y = (( a ) ? true : ( g ( ) )) ;"
        );
    }
}
