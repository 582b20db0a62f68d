//! GLSL 1.10 rules checked on tokens before naga (which parses GLSL 4.50 and would accept
//! them): declarations, functions (§6.1) and the 1.20 features a 1.10 shader cannot use. Called
//! from [`crate::checks`]; `port` is an error in strict mode and a portability warning otherwise.

use std::collections::HashSet;

use crate::SourceUnit;
use crate::diag::{Diagnostic, Severity};
use crate::items::{Item, Storage};
use crate::pp::Tok;
use crate::scan::StageScan;

/// GLSL 1.10 rules piglit's parser tests check that are not naga's (it parses 4.50).
#[allow(clippy::too_many_arguments)]
pub(crate) fn strict_110(
    toks: &[Tok],
    items: &[Item],
    scan: &StageScan,
    units: &[SourceUnit],
    port: Severity,
    out: &mut Vec<Diagnostic>,
    d: &dyn Fn(Severity, usize, String) -> Diagnostic,
) {
    let v110 = |i: usize| crate::pp::sniff_version(&units[toks[i].unit].text) == 110;
    let mut global_names = HashSet::new();
    for item in items {
        match item {
            Item::Decl(dc) => {
                for x in &dc.decls {
                    global_names.insert(x.name);
                    let n = &toks[x.name].text;
                    // §4.3.3: "Attribute variables cannot be declared as arrays or structures."
                    if dc.storage == Storage::Attribute && x.array.is_some() {
                        let msg = format!("attribute `{n}` cannot be an array (GLSL 1.10 §4.3.3)");
                        out.push(d(Severity::Error, x.name, msg));
                    }
                    // §4.3.6: varyings take their values from the vertex stage, never from an
                    // initialiser (§4.3: only const and plain globals may be initialised).
                    if matches!(dc.storage, Storage::Varying | Storage::Attribute)
                        && x.init.is_some()
                    {
                        let msg = format!(
                            "`{n}` cannot have an initialiser: attributes and varyings are set by GL (GLSL 1.10 §4.3.3, §4.3.6)"
                        );
                        out.push(d(Severity::Error, x.name, msg));
                    }
                }
            }
            Item::Func(f) => {
                func_rules(toks, items, f, scan, units, port, out, d);
                // §6.1: the return type is a type, not a qualified one.
                for k in f.ret.clone() {
                    let q = toks[k].text.as_str();
                    if matches!(
                        q,
                        "const" | "uniform" | "varying" | "attribute" | "in" | "out" | "inout"
                    ) {
                        let msg = format!(
                            "a function return type cannot be qualified with `{q}` (GLSL 1.10 §6.1)"
                        );
                        out.push(d(Severity::Error, k, msg));
                    }
                }
            }
            Item::Other(r) => {
                // `const float one() { … }`: a qualified return type (§6.1 has none).
                let q = &toks[r.start];
                let is_func = toks.get(r.start + 1).is_some_and(|t| scan.is_type(&t.text))
                    && toks.get(r.start + 2).is_some_and(|t| t.is_ident())
                    && toks.get(r.start + 3).is_some_and(|t| t.is("("));
                if is_func
                    && matches!(
                        q.text.as_str(),
                        "const" | "uniform" | "varying" | "attribute"
                    )
                {
                    let msg = format!(
                        "a function return type cannot be qualified with `{}` (GLSL 1.10 §6.1)",
                        q.text
                    );
                    out.push(d(Severity::Error, r.start, msg));
                }
            }
        }
    }
    let void_funcs: HashSet<&str> = items
        .iter()
        .filter_map(|it| match it {
            Item::Func(f) if toks.get(f.ret.start).is_some_and(|t| t.is("void")) => {
                Some(toks[f.name].text.as_str())
            }
            _ => None,
        })
        .collect();
    let rect_disabled: HashSet<usize> = units
        .iter()
        .enumerate()
        .filter(|(_, u)| extension_disabled(&u.text, "GL_ARB_texture_rectangle"))
        .map(|(k, _)| k)
        .collect();
    // Implicitly sized arrays (`T a[];`, and `gl_TexCoord` unless redeclared with a size):
    // GLSL 1.10 §4.1.9 allows only constant integral indices into them.
    let decl_at = |i: usize| {
        i > 0
            && toks[i].is_ident()
            && scan.is_type(&toks[i - 1].text)
            && toks.get(i + 1).is_some_and(|n| n.is("["))
    };
    let mut no_size: HashSet<&str> = HashSet::from(["gl_TexCoord"]);
    let mut sized: HashSet<&str> = HashSet::new();
    for i in 0..toks.len() {
        if decl_at(i) {
            if toks.get(i + 2).is_some_and(|n| n.is("]")) {
                no_size.insert(&toks[i].text);
            } else {
                sized.insert(&toks[i].text);
            }
        }
    }
    no_size.retain(|n| !sized.contains(n));
    let constant_index = |r: std::ops::Range<usize>| {
        toks[r].iter().all(|t| {
            t.kind == crate::pp::TokKind::Int
                || scan.consts.contains_key(&t.text)
                || matches!(t.text.as_str(), "+" | "-" | "*" | "/" | "(" | ")")
        })
    };
    // Inside `const T x = …;`: the index of the `;` that ends it.
    let mut const_init_end = None;
    for (i, t) in toks.iter().enumerate() {
        let next = toks.get(i + 1);
        if const_init_end.is_some_and(|e| i >= e) {
            const_init_end = None;
        }
        if t.is("const")
            && toks.get(i + 3).is_some_and(|e| e.is("="))
            && let Some(end) = (i..toks.len()).find(|&k| toks[k].is(";"))
        {
            const_init_end = Some(end);
        }
        // §4.3.2 of 1.10: a const is initialised with a constant expression, and a function
        // call (built-in or user) is not one before GLSL 1.20.
        if const_init_end.is_some()
            && t.is_ident()
            && next.is_some_and(|n| n.is("("))
            && !scan.is_type(&t.text)
            && v110(i)
        {
            let msg = format!(
                "the initialiser of a `const` calls `{}`: function calls are not constant expressions in GLSL 1.10 (§4.3.2)",
                t.text
            );
            out.push(d(port, i, msg));
        }
        if t.is_ident()
            && no_size.contains(t.text.as_str())
            && next.is_some_and(|n| n.is("["))
            && !decl_at(i)
            && !(i > 0 && toks[i - 1].is("."))
        {
            let close = crate::items::matching(toks, i + 1, "[", "]");
            if close > i + 2 && close < toks.len() && !constant_index(i + 2..close) {
                let msg = format!(
                    "`{}` has no declared size, so it can only be indexed with a constant integral expression (GLSL 1.10 §4.1.9)",
                    t.text
                );
                out.push(d(port, i, msg));
            }
        }
        // §5.1: operators do not apply to `void`.
        if matches!(t.text.as_str(), "+" | "-" | "!")
            && next.is_some_and(|n| void_funcs.contains(n.text.as_str()))
            && toks.get(i + 2).is_some_and(|n| n.is("("))
        {
            let msg = format!(
                "operator `{}` applied to the void result of `{}` (GLSL 1.10 §5.1)",
                t.text,
                toks[i + 1].text
            );
            out.push(d(Severity::Error, i, msg));
        }
        // §4.1.9: arrays have one dimension (`T a[2][2]` is not GLSL 1.10).
        if t.is_ident()
            && i > 0
            && scan.is_type(&toks[i - 1].text)
            && next.is_some_and(|n| n.is("["))
        {
            let close = crate::items::matching(toks, i + 1, "[", "]");
            if toks.get(close + 1).is_some_and(|n| n.is("[")) {
                let msg = format!(
                    "`{}` is declared as an array of arrays, which GLSL 1.10 does not have (§4.1.9)",
                    t.text
                );
                out.push(d(Severity::Error, i, msg));
            }
        }
        if rect_disabled.contains(&t.unit) && t.text.starts_with("sampler2DRect") {
            let msg = format!(
                "`{}` needs GL_ARB_texture_rectangle, which this shader disables (#extension)",
                t.text
            );
            out.push(d(Severity::Error, i, msg));
        }
        // §3.7: `gl_` names are reserved — for locals, parameters, functions and members too
        // (globals are checked with their declaration).
        if t.is_ident()
            && t.text.starts_with("gl_")
            && !global_names.contains(&i)
            && i > 0
            && scan.is_type(&toks[i - 1].text)
            && next.is_some_and(|n| matches!(n.text.as_str(), ";" | "=" | "," | "[" | "(" | ")"))
        {
            let msg = format!(
                "cannot declare `{}`: names starting with `gl_` are reserved (GLSL 1.10 §3.7)",
                t.text
            );
            out.push(d(Severity::Error, i, msg));
        }
        if !t.is_ident() || !v110(i) {
            continue;
        }
        // `.length()` on arrays is GLSL 1.20 (§5.9 of 1.20).
        if t.is("length") && i > 0 && toks[i - 1].is(".") && next.is_some_and(|n| n.is("(")) {
            let msg = "the array `.length()` method is GLSL 1.20, not 1.10".to_string();
            out.push(d(port, i, msg));
        }
        // Non-square matrices (`mat2x3` …, and the `mat2x2` spellings) are GLSL 1.20 (§4.1.6
        // of 1.20); in 1.10 they are not types.
        let non_square = crate::names::non_square_matrix(&t.text);
        let used_as_type = next.is_some_and(|n| n.is_ident() || n.is("(") || n.is("["));
        if non_square && used_as_type && !scan.declared.contains(&t.text) {
            let msg = format!(
                "`{}` is not a type in GLSL 1.10: non-square matrices are GLSL 1.20",
                t.text
            );
            out.push(d(port, i, msg));
        }
        // §5.4.2 of 1.10 builds matrices from scalars and vectors only; a matrix argument
        // (`mat2(m)` with `m` a matrix) is GLSL 1.20.
        if matches!(t.text.as_str(), "mat2" | "mat3" | "mat4")
            && next.is_some_and(|n| n.is("("))
            && toks
                .get(i + 2)
                .is_some_and(|a| a.is_ident() && scan.matrices.contains(&a.text))
            && toks.get(i + 3).is_some_and(|c| c.is(")") || c.is(","))
        {
            let msg = format!(
                "constructing `{}` from the matrix `{}` is GLSL 1.20, not 1.10 (§5.4.2)",
                t.text,
                toks[i + 2].text
            );
            out.push(d(port, i, msg));
        }
    }
}

/// Whether `text` has `#extension <name> : disable` (GLSL 1.10 §3.3).
fn extension_disabled(text: &str, name: &str) -> bool {
    text.lines().any(|l| {
        let l = l.trim_start();
        let Some(rest) = l.strip_prefix('#') else {
            return false;
        };
        let Some(rest) = rest.trim_start().strip_prefix("extension") else {
            return false;
        };
        let mut parts = rest.split(':');
        let n = parts.next().unwrap_or("").trim();
        let b = parts.next().unwrap_or("").trim();
        n == name && b == "disable"
    })
}

/// Rules on one function definition or prototype (GLSL 1.10 §6.1).
#[allow(clippy::too_many_arguments)]
fn func_rules(
    toks: &[Tok],
    items: &[Item],
    f: &crate::items::Func,
    scan: &StageScan,
    units: &[SourceUnit],
    port: Severity,
    out: &mut Vec<Diagnostic>,
    d: &dyn Fn(Severity, usize, String) -> Diagnostic,
) {
    let name = &toks[f.name].text;
    // §4.2.7 / §6.1: a function and a structure cannot share a name in one scope (a
    // structure in a function body is in another scope).
    let global_struct = items
        .iter()
        .any(|it| matches!(it, Item::Decl(dc) if dc.struct_body.is_some() && dc.ty_name == *name));
    if global_struct {
        let msg = format!("function `{name}` has the name of a structure (GLSL 1.10 §4.2.7)");
        out.push(d(Severity::Error, f.name, msg));
    }
    let Some(body) = &f.body else { return };
    // §6.1 / §6.4: a non-void function returns a value (Mesa rejects one with no `return`).
    let void = toks.get(f.ret.start).is_some_and(|t| t.is("void"));
    if !void && !toks[body.clone()].iter().any(|t| t.is("return")) {
        let msg = format!(
            "function `{name}` has a non-void return type but no `return` statement (GLSL 1.10 §6.1)"
        );
        out.push(d(port, f.name, msg));
    }
    let params: Vec<&str> = f
        .params
        .iter()
        .filter_map(|p| p.name.map(|n| toks[n].text.as_str()))
        .collect();
    for p in &f.params {
        // GLSL 1.10 §6.1.1: arrays are passed `in` only (out/inout arrays are GLSL 1.20).
        let q: Vec<&str> = p.quals.clone().map(|k| toks[k].text.as_str()).collect();
        if (q.contains(&"out") || q.contains(&"inout"))
            && toks[p.range.clone()].iter().any(|t| t.is("["))
            && crate::pp::sniff_version(&units[toks[p.ty].unit].text) == 110
        {
            let msg = "an array cannot be an `out` or `inout` parameter in GLSL 1.10".to_string();
            out.push(d(port, p.range.start, msg));
        }
        // §6.1: in a definition every parameter is named (`f(void)` aside).
        if p.name.is_none() && !toks[p.ty].is("void") {
            let msg =
                format!("a parameter of the definition of `{name}` has no name (GLSL 1.10 §6.1)");
            out.push(d(Severity::Error, p.range.start, msg));
        }
    }
    // §6.1: the parameters are in the scope of the body's outer block, so redeclaring one
    // there is a redefinition in the same scope.
    let mut depth = 0;
    for k in body.clone() {
        match toks[k].text.as_str() {
            "{" => depth += 1,
            "}" => depth -= 1,
            _ => {}
        }
        if depth == 1
            && toks[k].is_ident()
            && params.contains(&toks[k].text.as_str())
            && scan.is_type(&toks[k - 1].text)
            && toks
                .get(k + 1)
                .is_some_and(|n| matches!(n.text.as_str(), ";" | "=" | "," | "["))
        {
            let msg = format!(
                "`{}` redeclares a parameter of `{name}` in the same scope (GLSL 1.10 §6.1)",
                toks[k].text
            );
            out.push(d(Severity::Error, k, msg));
        }
    }
    // §6.1.1: a definition's parameter qualifiers match its prototype's (`in` is the default).
    let quals = |g: &crate::items::Func| -> Vec<(String, Vec<String>)> {
        g.params
            .iter()
            .map(|p| {
                let mut q: Vec<String> = p
                    .quals
                    .clone()
                    .map(|k| toks[k].text.clone())
                    .filter(|q| q != "in")
                    .collect();
                q.sort();
                (toks[p.ty].text.clone(), q)
            })
            .collect()
    };
    let mine = quals(f);
    for item in items {
        let Item::Func(g) = item else { continue };
        if g.body.is_some() || toks[g.name].text != *name || g.params.len() != f.params.len() {
            continue;
        }
        let theirs = quals(g);
        let same_types = mine.iter().zip(&theirs).all(|(a, b)| a.0 == b.0);
        if same_types && mine != theirs {
            let msg = format!(
                "the parameter qualifiers of `{name}` differ from its prototype's (GLSL 1.10 §6.1.1)"
            );
            out.push(d(Severity::Error, f.name, msg));
        }
    }
}
