//! Checks made on tokens before naga sees them: reserved words (GLSL 1.10 §3.6), portability
//! warnings for the 1.20 conveniences lenient mode accepts (implicit int→float, §4.1.10 of 1.20),
//! the few non-1.10 constructs strict mode rejects, and recursion (§6.1), which naga's validator
//! reports without a span.

use std::collections::{HashMap, HashSet};

use crate::diag::{Diagnostic, Severity};
use crate::items::{Item, Storage};
use crate::names::RESERVED_110;
use crate::pp::{Tok, TokKind};
use crate::scan::StageScan;
use crate::{Options, SourceUnit, Stage};

pub(crate) fn check(
    stage: Stage,
    toks: &[Tok],
    items: &[Item],
    scan: &StageScan,
    units: &[SourceUnit],
    opts: &Options,
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let d = |sev: Severity, i: usize, msg: String| {
        let t = &toks[i];
        crate::pp::diag_at(sev, &units[t.unit], t.start, msg)
    };
    let port = if opts.strict {
        Severity::Error
    } else {
        Severity::Warning
    };
    for (i, t) in toks.iter().enumerate() {
        // GLSL 1.10 §5.1: `%`, `~`, shifts and bitwise operators are reserved.
        let reserved_op = [
            "%", "%=", "~", "<<", ">>", "<<=", ">>=", "&", "|", "^", "&=", "|=", "^=",
        ];
        if t.kind == TokKind::Punct && reserved_op.contains(&t.text.as_str()) {
            let msg = format!("operator `{}` is reserved in GLSL 1.10 (§5.1)", t.text);
            out.push(d(Severity::Error, i, msg));
        }
        // GLSL 1.10 §8.7: the `Lod` texture functions exist only in vertex shaders.
        if stage == Stage::Fragment
            && t.is_ident()
            && t.text.ends_with("Lod")
            && crate::prelude::is_texture_function(&t.text)
            && !scan.declared.contains(&t.text)
            && toks.get(i + 1).is_some_and(|n| n.is("("))
        {
            let msg = format!(
                "`{}` is only available in vertex shaders (GLSL 1.10 §8.7)",
                t.text
            );
            out.push(d(Severity::Error, i, msg));
        }
        if t.is_ident() && RESERVED_110.contains(&t.text.as_str()) {
            out.push(d(
                Severity::Error,
                i,
                format!("`{}` is a reserved word in GLSL 1.10 (§3.6)", t.text),
            ));
        }
        if opts.strict
            && t.is_ident()
            && matches!(
                t.text.as_str(),
                "uint" | "layout" | "precision" | "flat" | "smooth" | "noperspective"
            )
        {
            out.push(d(
                Severity::Error,
                i,
                format!("`{}` is not GLSL 1.10", t.text),
            ));
        }
        if t.kind == TokKind::Int && int_in_float_context(toks, i, scan) {
            out.push(d(
                port,
                i,
                format!(
                    "implicit conversion of the integer literal `{}` to float is GLSL 1.20, not 1.10; write `{}.0` (portability)",
                    t.text, t.text
                ),
            ));
        }
    }
    for item in items {
        let r = match item {
            Item::Decl(dc) => dc.range.clone(),
            Item::Other(r) => r.clone(),
            Item::Func(_) => continue,
        };
        if let Some(first) = toks.get(r.start)
            && matches!(first.text.as_str(), "in" | "out" | "inout")
        {
            out.push(d(
                    Severity::Error,
                    r.start,
                    format!("`{}` is not a storage qualifier for globals in GLSL 1.10 (use `attribute`, `varying` or `uniform`)", first.text),
                ));
        }
        if let Item::Decl(dc) = item {
            // GLSL 1.10 §3.7: `gl_` names are reserved; only `gl_TexCoord` may be redeclared
            // (as a `varying vec4` array, §7.6).
            for x in &dc.decls {
                let n = &toks[x.name].text;
                let v110 = crate::pp::sniff_version(&units[toks[x.name].unit].text) == 110;
                if dc.storage == Storage::Uniform && x.init.is_some() && v110 {
                    let msg =
                        format!("initialising uniform `{n}` is GLSL 1.20, not 1.10 (portability)");
                    out.push(d(port, x.name, msg));
                }
                let texcoord_ok = n == "gl_TexCoord"
                    && dc.storage == Storage::Varying
                    && dc.ty_name == "vec4"
                    && x.array.is_some();
                if n.starts_with("gl_") && !texcoord_ok {
                    let msg = format!(
                        "cannot declare `{n}`: names starting with `gl_` are reserved (GLSL 1.10 §3.7)"
                    );
                    out.push(d(Severity::Error, x.name, msg));
                }
            }
            let float_types = ["float", "vec2", "vec3", "vec4", "mat2", "mat3", "mat4"];
            if dc.storage == Storage::Varying
                && !float_types.contains(&dc.ty_name.as_str())
                && !dc.decls.is_empty()
            {
                out.push(d(
                    Severity::Error,
                    dc.ty.start,
                    format!(
                        "varyings cannot have type `{}` (GLSL 1.10 §4.3.6)",
                        dc.ty_name
                    ),
                ));
            }
            if dc.storage == Storage::Attribute
                && !dc.decls.is_empty()
                && !matches!(
                    dc.ty_name.as_str(),
                    "float" | "vec2" | "vec3" | "vec4" | "mat2" | "mat3" | "mat4"
                )
            {
                out.push(d(
                    Severity::Error,
                    dc.ty.start,
                    format!(
                        "attributes cannot have type `{}` (GLSL 1.10 §4.3.3)",
                        dc.ty_name
                    ),
                ));
            }
        }
    }
    crate::rules110::strict_110(toks, items, scan, units, port, &mut out, &d);
    read_only(stage, toks, scan, &mut out, &d);
    for item in items {
        let Item::Func(f) = item else { continue };
        // `return 1;` in a float function: an implicit conversion (GLSL 1.20 §4.1.10).
        let ret = toks.get(f.ret.start).map_or("", |t| t.text.as_str());
        if crate::scan::FLOATISH.contains(&ret)
            && let Some(b) = &f.body
        {
            for k in b.start..b.end.saturating_sub(2) {
                if toks[k].is("return") && toks[k + 1].kind == TokKind::Int && toks[k + 2].is(";") {
                    let msg = format!(
                        "returning the integer literal `{}` from a `{ret}` function is an implicit conversion (GLSL 1.20, not 1.10; portability)",
                        toks[k + 1].text
                    );
                    out.push(d(port, k + 1, msg));
                }
            }
        }
        // GLSL 1.10 §6.1: `void main()`.
        let ret_void = toks.get(f.ret.start).is_some_and(|t| t.is("void"));
        if toks[f.name].is("main") && (!ret_void || !f.params.is_empty()) {
            let msg = "`main` must be declared `void main()` (GLSL 1.10 §6.1)".to_string();
            out.push(d(Severity::Error, f.name, msg));
        }
        // GLSL 1.10 §6.1.1: `const` only qualifies `in` parameters.
        for p in &f.params {
            let q: Vec<&str> = p.quals.clone().map(|k| toks[k].text.as_str()).collect();
            if q.contains(&"const") && (q.contains(&"out") || q.contains(&"inout")) {
                let msg = "`const` cannot qualify an `out` or `inout` parameter (GLSL 1.10 §6.1.1)";
                out.push(d(Severity::Error, p.range.start, msg.into()));
            }
        }
    }
    if stage == Stage::Fragment
        && scan.idents.contains_key("gl_FragColor")
        && scan.idents.contains_key("gl_FragData")
        && let Some(i) = toks.iter().position(|t| t.is("gl_FragData"))
    {
        out.push(d(
            Severity::Error,
            i,
            "a shader may write `gl_FragColor` or `gl_FragData`, not both (GLSL 1.10 §7.2)".into(),
        ));
    }
    recursion(scan, &mut out, &d);
    out
}

/// An integer literal directly beside an arithmetic or comparison operator whose other operand
/// is a float literal or a float-typed name, or initialising a float-typed name.
fn int_in_float_context(toks: &[Tok], i: usize, scan: &StageScan) -> bool {
    let floaty = |t: Option<&Tok>, before: Option<&Tok>| match t {
        Some(t) if t.kind == TokKind::Float => true,
        Some(t) if t.is_ident() => {
            scan.floatish.contains(&t.text) && !before.is_some_and(|b| b.is("."))
        }
        _ => false,
    };
    let ops = ["+", "-", "*", "/", "<", ">", "<=", ">=", "==", "!="];
    let prev = i.checked_sub(1).and_then(|k| toks.get(k));
    let next = toks.get(i + 1);
    // `x op INT` (the int is the right operand; not a unary minus after an operator).
    if let Some(op) = prev {
        if ops.contains(&op.text.as_str()) {
            let left = i.checked_sub(2).and_then(|k| toks.get(k));
            let before_left = i.checked_sub(3).and_then(|k| toks.get(k));
            if floaty(left, before_left)
                && !next.is_some_and(|n| n.is("[") || n.is(".") || n.is("("))
            {
                return true;
            }
        }
        // `float x = INT;`
        if op.is("=") && next.is_some_and(|n| n.is(";") || n.is(",")) {
            let left = i.checked_sub(2).and_then(|k| toks.get(k));
            let ty = i.checked_sub(3).and_then(|k| toks.get(k));
            if left.is_some_and(|l| l.is_ident())
                && ty.is_some_and(|t| crate::scan::FLOATISH.contains(&t.text.as_str()))
            {
                return true;
            }
        }
    }
    // `INT op x`.
    if let Some(op) = next
        && ops.contains(&op.text.as_str())
    {
        let right = toks.get(i + 2);
        let after = toks.get(i + 3);
        let prev_is_operand_end = prev
            .is_some_and(|p| p.is_ident() || p.is(")") || p.is("]") || p.kind != TokKind::Punct);
        if !prev_is_operand_end
            && floaty(right, Some(op))
            && !after.is_some_and(|a| a.is("(") || a.is("[") || a.is("."))
        {
            return true;
        }
    }
    false
}

fn recursion(
    scan: &StageScan,
    out: &mut Vec<Diagnostic>,
    d: &dyn Fn(Severity, usize, String) -> Diagnostic,
) {
    // Overloads are told apart by parameter count (a token scan has no types).
    let mut graph: HashMap<(&str, usize), HashSet<(&str, usize)>> = HashMap::new();
    let names: HashSet<(&str, usize)> = scan
        .funcs
        .iter()
        .map(|f| (f.name.as_str(), f.arity))
        .collect();
    for f in scan.funcs.iter().filter(|f| f.defined) {
        let e = graph.entry((f.name.as_str(), f.arity)).or_default();
        for (c, n, _) in &f.calls {
            if names.contains(&(c.as_str(), *n)) {
                e.insert((c.as_str(), *n));
            }
        }
    }
    let mut reported = HashSet::new();
    for f in scan.funcs.iter().filter(|f| f.defined) {
        // Is f reachable from itself?
        let me = (f.name.as_str(), f.arity);
        let mut stack: Vec<(&str, usize)> = graph
            .get(&me)
            .map(|s| s.iter().copied().collect())
            .unwrap_or_default();
        let mut seen = HashSet::new();
        while let Some(n) = stack.pop() {
            if n == me && reported.insert(f.name.clone()) {
                out.push(d(
                    Severity::Error,
                    f.tok,
                    format!(
                        "function `{}` is recursive; recursion is not allowed (GLSL 1.10 §6.1)",
                        f.name
                    ),
                ));
                break;
            }
            if seen.insert(n)
                && let Some(next) = graph.get(&n)
            {
                stack.extend(next.iter().copied());
            }
        }
    }
}

/// Uniforms (§4.3.5), attributes (§4.3.3) and fragment-stage varyings (§4.3.6) are read-only:
/// an assignment, `++`/`--`, to the name itself, one of its components or elements is an error.
fn read_only(
    stage: Stage,
    toks: &[Tok],
    scan: &StageScan,
    out: &mut Vec<Diagnostic>,
    d: &dyn Fn(Severity, usize, String) -> Diagnostic,
) {
    let mut ro: HashMap<&str, &str> = HashMap::new();
    for u in &scan.uniforms {
        ro.insert(u.name.as_str(), "uniform");
    }
    for a in &scan.attributes {
        ro.insert(a.name.as_str(), "attribute");
    }
    if stage == Stage::Fragment {
        for v in &scan.varyings {
            ro.insert(v.name.as_str(), "fragment-shader varying");
        }
    }
    let assign = ["=", "+=", "-=", "*=", "/=", "++", "--"];
    let declared_local = |n: &str, i: usize| {
        // A local of the same name shadows it: `T n` anywhere before (scope-free approximation).
        toks[..i]
            .windows(2)
            .any(|w| w[1].text == n && w[0].is_ident() && scan.is_type(&w[0].text))
            && toks[..i].iter().filter(|t| t.text == n).count() > 1
    };
    let decl_toks: HashSet<usize> = scan
        .uniforms
        .iter()
        .chain(&scan.attributes)
        .chain(&scan.varyings)
        .map(|g| g.tok)
        .collect();
    for (i, t) in toks.iter().enumerate() {
        let Some(kind) = ro.get(t.text.as_str()) else {
            continue;
        };
        if !t.is_ident() || (i > 0 && toks[i - 1].is(".")) || decl_toks.contains(&i) {
            continue;
        }
        // Skip `.xyz` or `[ … ]` selectors after the name.
        let mut k = i + 1;
        while let Some(n) = toks.get(k) {
            if n.is(".") && toks.get(k + 1).is_some_and(|x| x.is_ident()) {
                k += 2;
            } else if n.is("[") {
                k = crate::items::matching(toks, k, "[", "]") + 1;
            } else {
                break;
            }
        }
        let pre = i > 0 && (toks[i - 1].is("++") || toks[i - 1].is("--"));
        let post = toks
            .get(k)
            .is_some_and(|n| assign.contains(&n.text.as_str()));
        if (pre || post) && !declared_local(&t.text, i) {
            let msg = format!(
                "cannot write `{}`: a {kind} is read-only (GLSL 1.10 §4.3)",
                t.text
            );
            out.push(d(Severity::Error, i, msg));
        }
    }
}
