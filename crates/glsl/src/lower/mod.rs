//! Legacy lowering: GLSL 1.10 tokens → the GLSL 4.50 dialect naga parses (notes §2.2). The
//! prelude is one physical line on line 1; every user token is printed on its own line, and a
//! segment map sends each printed byte range back to the token it came from.

use std::collections::{HashMap, HashSet};

use vitrail_kernel::SamplerKind;

use crate::diag::{Diagnostic, Severity};
use crate::items::{Func, Item, matching};

mod body;
mod decls;
mod shortcircuit;
mod swizzle;
use crate::names::naga_reserved;
use crate::pp::Tok;
use crate::prelude;
use crate::scan::{FLOATISH, StageScan};
use crate::types::GlslType;
use crate::{SourceUnit, Stage};

/// Program-wide assignments that lowering reads (same name → same number in both stages).
#[derive(Debug, Default)]
pub(crate) struct LinkMap {
    /// Uniform name → first binding (a sampler takes two per element: texture, sampler).
    pub(crate) bindings: HashMap<String, u32>,
    /// Varying name → first location.
    pub(crate) varyings: HashMap<String, u32>,
    /// Active attribute name → first location (inactive attributes have none).
    pub(crate) attributes: HashMap<String, u32>,
    /// Active attributes that found no free generic location (a link error).
    pub(crate) attribute_overflow: Vec<String>,
}

/// A printed byte range `out..out_end` that came from token `tok`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Seg {
    pub(crate) out: u32,
    pub(crate) tok: usize,
}

#[derive(Debug)]
pub(crate) struct Lowered {
    pub(crate) text: String,
    pub(crate) prelude_len: usize,
    pub(crate) segs: Vec<Seg>,
    pub(crate) diags: Vec<Diagnostic>,
}

/// A matrix-typed varying or attribute: naga allows no matrix IO, so it travels as columns and
/// a generated `main` copies between them and the user's matrix (notes §2.2).
struct MatIo {
    name: String,
    cols: u8,
    rows: u8,
    len: Option<u32>,
    input: bool,
    tok: usize,
}

struct Lowerer<'a> {
    stage: Stage,
    toks: &'a [Tok],
    scan: &'a StageScan,
    map: &'a LinkMap,
    units: &'a [SourceUnit],
    out: Vec<(String, usize)>,
    diags: Vec<Diagnostic>,
    sampler_params: HashMap<String, SamplerKind>,
    mat_io: Vec<MatIo>,
    anon: u32,
    emitted: HashSet<String>,
    /// `glCompileShader` of one stage alone: stub what only linking can supply.
    compile_only: bool,
    /// The vertex stage never names `gl_Position`: a wrapper `main` writes it (naga requires
    /// the output; GLSL 1.10 §7.1 leaves the result undefined).
    position_missing: bool,
    /// A division by a literal zero was rewritten (the prelude declares the zero globals).
    zero_div: bool,
    /// Sized redeclarations of unsized local arrays, already emitted at the unsized one.
    skip_decl: HashSet<usize>,
    /// For each token: the float vector/matrix constructor whose argument list it is directly in.
    ctor_of: Vec<Option<usize>>,
    /// Text to emit right after token `i` (closing what a rewrite opened).
    after: HashMap<usize, Vec<String>>,
    /// Text to emit right before token `i`, and text to emit instead of token `i`
    /// (`shortcircuit`).
    before: HashMap<usize, Vec<String>>,
    replace: HashMap<usize, String>,
    /// Unit of the first declaration of each plain global (`g:name`).
    global_units: HashMap<String, usize>,
}

/// Lower one stage (all its units' tokens, concatenated).
pub(crate) fn lower(
    stage: Stage,
    units: &[SourceUnit],
    toks: &[Tok],
    items: &[Item],
    scan: &StageScan,
    map: &LinkMap,
    compile_only: bool,
) -> Lowered {
    let mut l = Lowerer {
        stage,
        toks,
        scan,
        map,
        units,
        out: Vec::new(),
        diags: Vec::new(),
        sampler_params: HashMap::new(),
        mat_io: Vec::new(),
        anon: 0,
        emitted: HashSet::new(),
        compile_only,
        position_missing: stage == Stage::Vertex && !scan.idents.contains_key("gl_Position"),
        zero_div: false,
        skip_decl: HashSet::new(),
        ctor_of: ctor_args(toks),
        after: HashMap::new(),
        before: HashMap::new(),
        replace: HashMap::new(),
        global_units: HashMap::new(),
    };
    let defined = |f: &Func| {
        scan.funcs
            .iter()
            .any(|g| g.defined && g.name == toks[f.name].text && g.arity == f.params.len())
    };
    // naga numbers functions at their first declaration and requires callees to come first
    // (gfx-rs/naga#2225): with forward declarations, emit the globals first, then the
    // definitions callees-first, without the prototypes.
    let forward = items
        .iter()
        .any(|it| matches!(it, Item::Func(f) if f.body.is_none() && defined(f)));
    let mut funcs = Vec::new();
    for item in items {
        match item {
            Item::Decl(d) => l.decl(d),
            Item::Func(f) if forward => funcs.push(f),
            Item::Func(f) => l.func(f),
            // A stray `;` at global scope (accepted by Mesa and GLSL 4.60).
            Item::Other(r) if r.len() == 1 && toks[r.start].is(";") => {}
            Item::Other(r) => l.range(r.clone()),
        }
    }
    for f in callees_first(toks, &funcs) {
        if f.body.is_some() || !defined(f) {
            l.func(f);
        }
    }
    let has_main = scan.funcs.iter().any(|f| f.name == "main" && f.defined);
    if compile_only && !has_main && !toks.is_empty() {
        // A unit without `main` compiles (another unit of the program may define it).
        let at = toks.len() - 1;
        let pos = if l.position_missing {
            "gl_Position = vec4(0.0); "
        } else {
            ""
        };
        l.emit(format!("void main() {{ {pos}}}"), at);
    } else {
        l.wrapper_main();
    }
    let needs = prelude::Needs {
        idents: scan.idents.keys().cloned().collect(),
        user_declared: scan.declared.clone(),
        divides_by_zero: l.zero_div,
    };
    let pre = prelude::prelude(stage, &needs);
    l.print(pre)
}

impl Lowerer<'_> {
    fn emit(&mut self, s: impl Into<String>, origin: usize) {
        self.out.push((s.into(), origin));
    }

    fn error(&mut self, at: usize, msg: String) {
        let t = &self.toks[at];
        let unit = &self.units[t.unit];
        self.diags
            .push(crate::pp::diag_at(Severity::Error, unit, t.start, msg));
    }

    /// Emit `toks[r]` with identifier rewriting.
    fn range(&mut self, r: std::ops::Range<usize>) {
        let mut i = r.start;
        while i < r.end {
            i += self.tok(i, r.end);
        }
    }

    /// Emit token `i` (rewritten), returning how many tokens it consumed.
    fn tok(&mut self, i: usize, end: usize) -> usize {
        if let Some(v) = self.before.remove(&i) {
            for s in v {
                self.emit(s, i);
            }
        }
        let n = match self.replace.remove(&i) {
            Some(s) => {
                self.emit(s, i);
                1
            }
            None => self.tok_inner(i, end).max(1),
        };
        for k in i..i + n {
            if let Some(v) = self.after.remove(&k) {
                for s in v {
                    self.emit(s, k);
                }
            }
        }
        n
    }

    fn tok_inner(&mut self, i: usize, end: usize) -> usize {
        let t = &self.toks[i];
        if t.is(".")
            && let Some(n) = self.swizzle(i, end)
        {
            return n;
        }
        let arg_start = i > 0 && matches!(self.toks[i - 1].text.as_str(), "(" | ",");
        let in_float_ctor = self.ctor_of.get(i).copied().flatten().is_some();
        if in_float_ctor && arg_start && t.kind == crate::pp::TokKind::Int {
            // `mat2(1, 0, 0, 1)`: naga would build an int matrix; constructors convert anyway
            // (GLSL 1.10 §5.4.1), so spell the literal as a float.
            if self.toks.get(i + 1).is_some_and(|n| n.is(",") || n.is(")")) {
                self.emit(format!("{}.0", t.text), i);
                return 1;
            }
        }
        if let Some(n) = t
            .text
            .strip_prefix("ivec")
            .or_else(|| t.text.strip_prefix("bvec"))
            && matches!(n, "2" | "3" | "4")
            && self.toks.get(i + 1).is_some_and(|o| o.is("("))
            && self.matrix_argument(i + 1)
        {
            // `ivec4(m)` with a matrix `m`: naga cannot convert a matrix to an int vector, but
            // takes `vec4(m)` (components in column order, GLSL 1.10 §5.4.2).
            let close = matching(self.toks, i + 1, "(", ")");
            self.emit(t.text.clone(), i);
            self.after
                .entry(i + 1)
                .or_default()
                .extend([format!("vec{n}"), "(".into()]);
            self.after.entry(close - 1).or_default().push(")".into());
            return 1;
        }
        if in_float_ctor
            && arg_start
            && t.is_ident()
            && self.toks.get(i + 1).is_some_and(|n| n.is("("))
        {
            // `vec3(1.0, ivec2(…))`: naga does not convert int/bool vector arguments.
            if let Some(n) = t
                .text
                .strip_prefix("ivec")
                .or_else(|| t.text.strip_prefix("bvec"))
                && matches!(n, "2" | "3" | "4")
            {
                let close = matching(self.toks, i + 1, "(", ")");
                self.emit(format!("vec{n}"), i);
                self.emit("(", i);
                self.emit(t.text.clone(), i);
                self.after.entry(close).or_default().push(")".into());
                return 1;
            }
        }
        if !t.is_ident() {
            // `x / 0.0` is undefined but legal GLSL (§5.9); naga's constant folding rejects it,
            // so divide by a private global holding zero instead.
            let zero = t.kind != crate::pp::TokKind::Punct
                && t.text.trim_end_matches(['.', '0']).is_empty();
            if zero && i > 0 && self.toks[i - 1].is("/") {
                let z = if t.kind == crate::pp::TokKind::Int {
                    "__glx_zero_i"
                } else {
                    "__glx_zero_f"
                };
                self.emit(z, i);
                self.zero_div = true;
                return 1;
            }
            self.emit(t.text.clone(), i);
            return 1;
        }
        let n = t.text.as_str();
        if n == "struct" && self.toks.get(i + 1).is_some_and(|t| t.is("{")) {
            // naga has no anonymous structs: name it.
            self.anon += 1;
            self.emit("struct", i);
            self.emit(format!("__glx_anon{}", self.anon), i);
            return 1;
        }
        let call = self.toks.get(i + 1).is_some_and(|t| t.is("("));
        let after_dot = i > 0 && self.toks[i - 1].is(".");
        if after_dot {
            let s = if naga_reserved(n) {
                format!("_r_{n}")
            } else {
                n.to_string()
            };
            self.emit(s, i);
            return 1;
        }
        if call && prelude::is_texture_function(n) && !self.scan.declared.contains(n) {
            // `texture2D(s[i], p)` with a non-literal index: a per-array helper selects the
            // element (naga GLSL has no binding arrays).
            if let Some([s, o]) = self.toks.get(i + 2..i + 4) {
                let dynamic = self
                    .scan
                    .sampler(&s.text)
                    .is_some_and(|(_, len)| len.is_some())
                    && o.is("[")
                    && !(self
                        .toks
                        .get(i + 4)
                        .is_some_and(|k| k.kind == crate::pp::TokKind::Int)
                        && self.toks.get(i + 5).is_some_and(|c| c.is("]")));
                if dynamic && !self.sampler_params.contains_key(&s.text) {
                    let close = matching(self.toks, i + 3, "[", "]");
                    self.emit(format!("__glx_{n}__{}", s.text), i);
                    self.emit("(", i + 1);
                    self.range(i + 4..close);
                    return close + 1 - i;
                }
            }
            self.emit(format!("__glx_{n}"), i);
            return 1;
        }
        if call && let Some(r) = self.override_name(n, i) {
            self.emit(r, i);
            return 1;
        }
        if self.sampler_params.contains_key(n) {
            self.emit(format!("{n}__t"), i);
            self.emit(",", i);
            self.emit(format!("{n}__s"), i);
            return 1;
        }
        if let Some((_, len)) = self.scan.sampler(n) {
            if len.is_none() {
                self.emit(format!("{n}__t"), i);
                self.emit(",", i);
                self.emit(format!("{n}__s"), i);
                return 1;
            }
            let idx = self.toks.get(i + 1..i + 4);
            if let Some([a, k, b]) = idx
                && a.is("[")
                && b.is("]")
                && k.kind == crate::pp::TokKind::Int
            {
                let k = k.text.clone();
                self.emit(format!("{n}__{k}__t"), i);
                self.emit(",", i);
                self.emit(format!("{n}__{k}__s"), i);
                return 4;
            }
            self.error(
                i,
                format!("sampler array `{n}` can only be indexed with an integer literal here"),
            );
            self.emit(format!("{n}__0__t"), i);
            self.emit(",", i);
            self.emit(format!("{n}__0__s"), i);
            return 1;
        }
        if let Some(u) = self.scan.uniforms.iter().find(|u| u.name == n)
            && let Some(b @ (GlslType::Bool | GlslType::BVec2 | GlslType::BVec3 | GlslType::BVec4)) =
                u.ty
        {
            // Parenthesised so that `for (; b; )` does not start with a type name (naga
            // would parse a condition declaration).
            let ctor = b.glsl_name();
            self.emit("(", i);
            self.emit(ctor, i);
            self.emit("(", i);
            self.emit(format!("{n}__b"), i);
            let mut used = 1;
            if u.array_len.is_some() && self.toks.get(i + 1).is_some_and(|t| t.is("[")) {
                let close = matching(self.toks, i + 1, "[", "]").min(end.saturating_sub(1));
                self.range(i + 1..close + 1);
                used = close + 1 - i;
            }
            self.emit(")", i);
            self.emit(")", i);
            return used;
        }
        if crate::names::non_square_matrix(n) && self.scan.declared.contains(n) {
            // `float mat4x2;`: an identifier in GLSL 1.10 (the type is 1.20), a type to naga.
            self.emit(format!("_r_{n}"), i);
            return 1;
        }
        if naga_reserved(n) {
            // Texture type names followed by `(` are naga constructors: keep those.
            let keep = call && n.starts_with("texture");
            self.emit(
                if keep {
                    n.to_string()
                } else {
                    format!("_r_{n}")
                },
                i,
            );
            return 1;
        }
        self.emit(n.to_string(), i);
        1
    }

    /// A user function named like a built-in function, seen from token `i`: GLSL 1.10 §6.1
    /// makes the redefinition visible only after its prototype or definition, in the units that
    /// declare it; elsewhere the built-in is called. The user's function is renamed so that
    /// both can exist in the linked stage. `None`: emit `n` as it is.
    fn override_name(&self, n: &str, i: usize) -> Option<String> {
        if !crate::names::builtin_function(n) {
            return None;
        }
        let unit = self.toks[i].unit;
        let visible = self
            .scan
            .funcs
            .iter()
            .any(|f| f.name == n && f.tok <= i && self.toks[f.tok].unit == unit);
        visible.then(|| format!("__glx_user_{n}"))
    }

    /// Print the prelude and the tokens, each on its original line (per unit, after the lines
    /// of the previous units).
    /// Whether the call whose `(` is at `open` has one argument, a matrix: a name declared
    /// with a matrix type or a matrix constructor.
    fn matrix_argument(&self, open: usize) -> bool {
        let close = matching(self.toks, open, "(", ")");
        let Some(first) = self.toks.get(open + 1) else {
            return false;
        };
        if close == open + 2 {
            return first.is_ident() && self.scan.matrices.contains(&first.text);
        }
        let ctor =
            GlslType::from_name(&first.text).is_some_and(|t| matches!(t, GlslType::Mat { .. }));
        ctor && self.toks.get(open + 2).is_some_and(|t| t.is("("))
            && matching(self.toks, open + 2, "(", ")") + 1 == close
    }

    fn print(self, prelude: String) -> Lowered {
        let mut text = prelude;
        text.push(' ');
        let prelude_len = text.len();
        let mut segs = Vec::with_capacity(self.out.len());
        let mut line = 1u32;
        let mut unit = 0usize;
        let mut base = 0u32;
        for (s, origin) in &self.out {
            let t = &self.toks[*origin];
            if t.unit != unit {
                base = line;
                unit = t.unit;
            }
            let want = base + t.line;
            while line < want {
                text.push('\n');
                line += 1;
            }
            segs.push(Seg {
                out: text.len() as u32,
                tok: *origin,
            });
            text.push_str(s);
            text.push(' ');
        }
        text.push('\n');
        Lowered {
            text,
            prelude_len,
            segs,
            diags: self.diags,
        }
    }
}

fn col_name(n: &str, elem: Option<u32>, c: u8) -> String {
    match elem {
        Some(e) => format!("{n}__{e}_{c}"),
        None => format!("{n}__c{c}"),
    }
}

/// The `;` ending the statement that starts at `i` (depth 0), or `close`.
fn stmt_end(toks: &[Tok], i: usize, close: usize) -> usize {
    let mut depth = 0i32;
    for (k, t) in toks.iter().enumerate().take(close).skip(i) {
        match t.text.as_str() {
            "(" | "[" | "{" => depth += 1,
            ")" | "]" | "}" => depth -= 1,
            ";" if depth == 0 => return k,
            _ => {}
        }
        if depth < 0 {
            return k;
        }
    }
    close
}

/// For each token, the float vector/matrix constructor (its token index) whose argument list
/// directly contains it.
fn ctor_args(toks: &[Tok]) -> Vec<Option<usize>> {
    let mut out = vec![None; toks.len()];
    let mut stack: Vec<Option<usize>> = Vec::new();
    for (i, t) in toks.iter().enumerate() {
        match t.text.as_str() {
            "(" | "[" => {
                out[i] = stack.last().copied().flatten();
                let callee = (t.is("(") && i > 0).then(|| i - 1).filter(|&c| {
                    FLOATISH.contains(&toks[c].text.as_str()) && toks[c].text != "float"
                });
                stack.push(callee);
            }
            ")" | "]" => {
                stack.pop();
                out[i] = stack.last().copied().flatten();
            }
            _ => out[i] = stack.last().copied().flatten(),
        }
    }
    out
}

/// Function items ordered so that every definition comes after the definitions it calls
/// (recursion is refused earlier); prototypes of undefined functions first.
fn callees_first<'f>(toks: &[Tok], funcs: &[&'f Func]) -> Vec<&'f Func> {
    let mut out: Vec<&Func> = funcs.iter().copied().filter(|f| f.body.is_none()).collect();
    let defs: Vec<&Func> = funcs.iter().copied().filter(|f| f.body.is_some()).collect();
    let mut done = vec![false; defs.len()];
    fn visit<'f>(
        k: usize,
        toks: &[Tok],
        defs: &[&'f Func],
        done: &mut Vec<bool>,
        out: &mut Vec<&'f Func>,
        depth: usize,
    ) {
        if done[k] || depth > defs.len() {
            return;
        }
        done[k] = true;
        if let Some(b) = &defs[k].body {
            for j in b.start..b.end.saturating_sub(1) {
                if toks[j].is_ident() && toks[j + 1].is("(") {
                    for (c, g) in defs.iter().enumerate() {
                        if toks[g.name].text == toks[j].text {
                            visit(c, toks, defs, done, out, depth + 1);
                        }
                    }
                }
            }
        }
        out.push(defs[k]);
    }
    for k in 0..defs.len() {
        visit(k, toks, &defs, &mut done, &mut out, 0);
    }
    out
}
