//! Legacy lowering: GLSL 1.10 tokens → the GLSL 4.50 dialect naga parses (notes §2.2). The
//! prelude is one physical line on line 1; every user token is printed on its own line, and a
//! segment map sends each printed byte range back to the token it came from.

use std::collections::{HashMap, HashSet};

use vitrail_kernel::SamplerKind;

use crate::diag::{Diagnostic, Severity};
use crate::items::{Decl, Func, Item, Storage, matching};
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
    /// Attribute name → first location.
    pub(crate) attributes: HashMap<String, u32>,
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
        let n = self.tok_inner(i, end).max(1);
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

    fn decl(&mut self, d: &Decl) {
        if d.decls.is_empty() {
            // `attribute struct S { … };` declares only the type (qualifier ignored).
            if d.struct_body.is_some() {
                self.struct_def(d);
            }
            return;
        }
        match d.storage {
            Storage::Uniform => self.uniform(d),
            Storage::Varying => self.io(d, true),
            Storage::Attribute => {
                if self.stage == Stage::Fragment {
                    self.error(
                        d.range.start,
                        "`attribute` is only allowed in a vertex shader (GLSL 1.10 §4.3.3)".into(),
                    );
                    return;
                }
                self.io(d, false)
            }
            Storage::None | Storage::Const => self.plain_decl(d),
        }
    }

    /// Quals + type tokens of `d` (an inline struct replaced by its name once emitted).
    fn type_prefix(&mut self, d: &Decl, ty_name: &str, skip: &[&str]) {
        let at = d.ty.start;
        for q in d.quals.clone() {
            if !skip.contains(&self.toks[q].text.as_str()) {
                self.tok(q, d.quals.end);
            }
        }
        if d.struct_body.is_some() {
            self.emit(ty_name.to_string(), at);
        } else {
            self.range(d.ty.clone());
        }
    }

    /// Emit an inline `struct N { … }` on its own, returning the name to use.
    fn struct_def(&mut self, d: &Decl) -> String {
        let name = if d.ty_name.is_empty() {
            self.anon += 1;
            format!("__glx_anon{}", self.anon)
        } else {
            d.ty_name.clone()
        };
        if let Some(b) = d.struct_body.clone() {
            self.struct_named(&name, d.ty.start, b);
        }
        name
    }

    /// Emit `struct name { body };`, hoisting nested struct definitions (which naga cannot
    /// parse) in front of it as structs of their own.
    fn struct_named(&mut self, name: &str, at: usize, body: std::ops::Range<usize>) {
        let mut nested: Vec<(std::ops::Range<usize>, String)> = Vec::new();
        let mut k = body.start + 1;
        while k + 1 < body.end {
            if self.toks[k].is("struct") {
                let mut open = k + 1;
                let inner = if self.toks[open].is_ident() {
                    open += 1;
                    self.toks[k + 1].text.clone()
                } else {
                    self.anon += 1;
                    format!("__glx_anon{}", self.anon)
                };
                if self.toks.get(open).is_some_and(|t| t.is("{")) {
                    let close = matching(self.toks, open, "{", "}").min(body.end - 1);
                    self.struct_named(&inner, k, open..close + 1);
                    nested.push((k..close + 1, inner));
                    k = close + 1;
                    continue;
                }
            }
            k += 1;
        }
        self.emit("struct", at);
        self.emit(name.to_string(), at);
        let mut k = body.start;
        for (r, n) in nested {
            self.range(k..r.start);
            self.emit(n, r.start);
            k = r.end;
        }
        self.range(k..body.end);
        self.emit(";", body.end - 1);
    }

    fn plain_decl(&mut self, d: &Decl) {
        // The same global declared in several units of a stage is one variable (GLSL 1.10
        // §4.3: globals are shared across units); keep the first, sized declaration.
        if let [dc] = d.decls.as_slice() {
            let n = &self.toks[dc.name];
            let key = format!("g:{}", n.text);
            let unit = n.unit;
            if let Some(&first) = self.global_units.get(&key) {
                if first != unit {
                    return;
                }
            }
            self.global_units.insert(key, unit);
        }
        if d.decls.len() <= 1 && !d.ty_name.is_empty() && d.struct_body.is_none() {
            self.range(d.range.clone());
            return;
        }
        // Split `T a[2], b;` (naga mistypes later declarators, notes §1.4).
        let ty_name = if d.struct_body.is_some() {
            self.struct_def(d)
        } else {
            d.ty_name.clone()
        };
        for dc in &d.decls {
            self.type_prefix(d, &ty_name, &[]);
            let end = dc.init.as_ref().map_or_else(
                || dc.array.as_ref().map_or(dc.name + 1, |a| a.end + 1),
                |r| r.end,
            );
            self.range(dc.name..end);
            self.emit(";", dc.name);
        }
    }

    fn uniform(&mut self, d: &Decl) {
        let ty_name = if d.struct_body.is_some() {
            self.struct_def(d)
        } else {
            d.ty_name.clone()
        };
        for dc in &d.decls {
            let n = self.toks[dc.name].text.clone();
            if !self.emitted.insert(format!("u:{n}")) {
                continue; // declared again in another unit of the stage
            }
            let Some(&b) = self.map.bindings.get(&n) else {
                self.error(
                    dc.name,
                    format!("internal: no binding assigned to uniform `{n}`"),
                );
                continue;
            };
            let at = dc.name;
            let implicit = self
                .scan
                .uniforms
                .iter()
                .find(|u| u.name == n)
                .and_then(|u| u.array_len);
            let arr = |l: &mut Self| {
                if let Some(a) = dc.array.clone() {
                    l.emit("[", a.start.saturating_sub(1));
                    if a.is_empty() {
                        l.emit(implicit.unwrap_or(1).to_string(), a.start.saturating_sub(1));
                    }
                    l.range(a.clone());
                    l.emit("]", a.end);
                }
            };
            if let Some((tex, _)) = prelude::sampler_lowering(&d.ty_name) {
                let len = self.scan.sampler(&n).and_then(|s| s.1);
                let names: Vec<String> = match len {
                    None => vec![n.clone()],
                    Some(len) => (0..len).map(|k| format!("{n}__{k}")).collect(),
                };
                for (k, base) in names.iter().enumerate() {
                    let bt = b + 2 * k as u32;
                    self.emit(format!("layout(binding={bt}) uniform {tex}"), at);
                    self.emit(format!("{base}__t"), at);
                    self.emit(";", at);
                    self.emit(format!("layout(binding={}) uniform sampler", bt + 1), at);
                    self.emit(format!("{base}__s"), at);
                    self.emit(";", at);
                }
                if dc.array.is_some() && len.is_none() {
                    self.error(
                        at,
                        format!("sampler array `{n}` needs a constant integer size"),
                    );
                }
                if let Some(len) = len {
                    self.sampler_array_helpers(&n, tex, len, at);
                }
                continue;
            }
            let lowered_ty = match GlslType::from_name(&d.ty_name) {
                Some(GlslType::Bool) => Some("int"),
                Some(GlslType::BVec2) => Some("ivec2"),
                Some(GlslType::BVec3) => Some("ivec3"),
                Some(GlslType::BVec4) => Some("ivec4"),
                _ => None,
            };
            self.emit(format!("layout(binding={b}) uniform"), d.range.start);
            match lowered_ty {
                Some(t) => {
                    self.emit(t, d.ty.start);
                    self.emit(format!("{n}__b"), at);
                }
                None => {
                    self.type_prefix(d, &ty_name, &["uniform"]);
                    self.tok(at, at + 1);
                }
            }
            arr(self);
            self.emit(";", at);
            // GLSL 1.20 initialiser: naga evaluates it as a constant, which the interface
            // table turns into the uniform's default value (the GL writes it at link).
            if let Some(init) = dc.init.clone() {
                self.emit("const", at);
                self.type_prefix(d, &ty_name, &["uniform"]);
                self.emit(format!("__glx_init_{n}"), at);
                arr(self);
                self.emit("=", init.start.saturating_sub(1));
                self.range(init);
                self.emit(";", at);
            }
        }
    }

    fn io(&mut self, d: &Decl, varying: bool) {
        let input = !varying || self.stage == Stage::Fragment;
        let dir = if input { "in" } else { "out" };
        for dc in &d.decls {
            let n = self.toks[dc.name].text.clone();
            let at = dc.name;
            // Redeclaring a built-in varying (`varying vec4 gl_TexCoord[4];`): the prelude
            // declares it with the maximum size.
            if n.starts_with("gl_") {
                continue;
            }
            if !self.emitted.insert(format!("v:{n}")) {
                continue;
            }
            let map = if varying {
                &self.map.varyings
            } else {
                &self.map.attributes
            };
            let Some(&loc) = map.get(&n) else {
                self.error(at, format!("internal: no location assigned to `{n}`"));
                continue;
            };
            if let Some(GlslType::Mat { columns, rows }) = GlslType::from_name(&d.ty_name) {
                let len = dc
                    .array
                    .as_ref()
                    .and_then(|r| self.scan.array_len(self.toks, r));
                if dc.array.is_some() && len.is_none() {
                    self.error(at, format!("array `{n}` needs a constant integer size"));
                }
                for e in 0..len.unwrap_or(1) {
                    for c in 0..columns {
                        let l = loc + e * columns as u32 + c as u32;
                        let col = col_name(&n, len.map(|_| e), c);
                        self.emit(format!("layout(location={l}) {dir} vec{rows} {col};"), at);
                    }
                }
                self.range(d.ty.clone());
                self.emit(n.clone(), at);
                if let Some(a) = dc.array.clone() {
                    self.emit("[", at);
                    self.range(a);
                    self.emit("]", at);
                }
                self.emit(";", at);
                self.mat_io.push(MatIo {
                    name: n,
                    cols: columns,
                    rows,
                    len,
                    input,
                    tok: at,
                });
                continue;
            }
            self.emit(format!("layout(location={loc}) {dir}"), d.range.start);
            self.range(d.ty.clone());
            self.tok(at, at + 1);
            if let Some(a) = dc.array.clone() {
                self.emit("[", at);
                self.range(a);
                self.emit("]", at);
            }
            self.emit(";", at);
        }
    }

    fn func(&mut self, f: &Func) {
        let name = self.toks[f.name].text.clone();
        self.sampler_params.clear();
        // naga rejects a prototype repeated or following the definition ("Prototype already
        // defined"); GLSL allows both (§6.1).
        let sig: Vec<&str> = f
            .params
            .iter()
            .map(|p| self.toks[p.ty].text.as_str())
            .collect();
        let key = format!("f:{name}({})", sig.join(","));
        let defined_somewhere = self
            .scan
            .funcs
            .iter()
            .any(|g| g.name == name && g.defined && g.arity == f.params.len());
        if f.body.is_none() {
            if !self.emitted.insert(key) {
                return;
            }
        } else {
            self.emitted.insert(key);
        }
        let wrap = name == "main" && (!self.mat_io.is_empty() || self.position_missing);
        self.range(f.ret.clone());
        self.emit(
            if wrap {
                "__glx_user_main".to_string()
            } else {
                name
            },
            f.name,
        );
        self.emit("(", f.lparen);
        for (k, p) in f.params.iter().enumerate() {
            if k > 0 {
                self.emit(",", p.range.start.saturating_sub(1));
            }
            let quals: Vec<usize> = p
                .quals
                .clone()
                .filter(|&q| !self.toks[q].is("const"))
                .collect();
            let ty = self.toks[p.ty].text.clone();
            if let Some((tex, kind)) = prelude::sampler_lowering(&ty) {
                let pname = p
                    .name
                    .map(|i| self.toks[i].text.clone())
                    .unwrap_or_else(|| format!("__glx_p{k}"));
                for &q in &quals {
                    self.tok(q, q + 1);
                }
                self.emit(tex, p.ty);
                self.emit(format!("{pname}__t"), p.ty);
                self.emit(",", p.ty);
                for &q in &quals {
                    self.tok(q, q + 1);
                }
                self.emit("sampler", p.ty);
                self.emit(format!("{pname}__s"), p.ty);
                self.sampler_params.insert(pname, kind);
                continue;
            }
            for &q in &quals {
                self.tok(q, q + 1);
            }
            self.range(p.ty..p.range.end);
            // naga drops unnamed parameters of a definition from its signature; name them.
            if p.name.is_none()
                && p.range.end > p.ty
                && !(f.params.len() == 1 && self.toks[p.ty].is("void"))
            {
                self.emit(format!("__glx_p{k}"), p.ty);
            }
        }
        if f.params.is_empty() && f.rparen == f.lparen + 2 {
            self.emit("void", f.lparen + 1);
        }
        self.emit(")", f.rparen);
        match f.body.clone() {
            None if self.compile_only && !defined_somewhere => {
                // Declared, called maybe, defined in another unit: a stub lets naga validate
                // this unit alone; linking checks the real definition exists.
                let ret = self.ret_text(f);
                let body = if ret == "void" {
                    "{ }".to_string()
                } else {
                    format!("{{ {ret} __glx_ret; return __glx_ret; }}")
                };
                self.emit(body, f.range.end - 1);
            }
            None => self.emit(";", f.range.end - 1),
            Some(b) => self.body(f, b),
        }
        self.sampler_params.clear();
    }

    fn ret_text(&self, f: &Func) -> String {
        f.ret
            .clone()
            .map(|i| self.toks[i].text.as_str())
            .filter(|t| !matches!(*t, "highp" | "mediump" | "lowp" | "const"))
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn body(&mut self, f: &Func, b: std::ops::Range<usize>) {
        let ret = self.ret_text(f);
        let wrap_return = FLOATISH.contains(&ret.as_str());
        let close = b.end - 1;
        let mut i = b.start;
        let mut paren = 0i32;
        while i < close {
            let t = &self.toks[i];
            match t.text.as_str() {
                "(" => paren += 1,
                ")" => paren -= 1,
                _ => {}
            }
            let stmt_start = paren == 0
                && i > b.start
                && matches!(self.toks[i - 1].text.as_str(), "{" | "}" | ";");
            if stmt_start && t.is("return") && wrap_return {
                let end = stmt_end(self.toks, i, close);
                if end > i + 1 {
                    self.emit("return", i);
                    self.emit(ret.clone(), i);
                    self.emit("(", i);
                    self.range(i + 1..end);
                    self.emit(")", end);
                    self.emit(";", end);
                    i = end + 1;
                    continue;
                }
            }
            // `T a[];` (an unsized local array, redeclared later with a size): naga has no
            // unsized locals, and the sized redeclaration is the one that matters.
            if stmt_start && t.is("while") && self.while_decl(i, close) {
                i += 2;
                let cond_close = matching(self.toks, i - 1, "(", ")");
                i = cond_close + 1;
                continue;
            }
            if stmt_start && self.skip_decl.contains(&i) {
                i = stmt_end(self.toks, i, close) + 1;
                continue;
            }
            if stmt_start && self.scan.is_type(&t.text) {
                let w = self.toks.get(i + 1..i + 5);
                if let Some([n, o, c, semi]) = w
                    && n.is_ident()
                    && o.is("[")
                    && c.is("]")
                    && semi.is(";")
                {
                    // Declare it with the size of its redeclaration in the same block.
                    let redecl = self.sized_redeclaration(i, close);
                    if redecl
                        .as_ref()
                        .is_some_and(|(at, _)| self.skip_decl.contains(at))
                    {
                        // Already declared with that size at an earlier `T a[];`.
                    } else if let Some((at, size)) = redecl {
                        self.range(i..i + 3);
                        self.range(size);
                        self.range(i + 3..i + 5);
                        self.skip_decl.insert(at);
                    } else {
                        // Otherwise sized by its largest constant index (§4.1.9).
                        self.range(i..i + 3);
                        self.emit(
                            crate::scan::implicit_len(self.toks, &n.text).to_string(),
                            i + 2,
                        );
                        self.range(i + 3..i + 5);
                    }
                    i += 5;
                    continue;
                }
            }
            if stmt_start && self.local_decl(i, close) {
                i = stmt_end(self.toks, i, close) + 1;
                continue;
            }
            i += self.tok(i, close);
        }
        // A non-void function whose end is reachable fails naga's validation; GLSL leaves the
        // value undefined (§6.1), so return an uninitialised local there.
        if ret != "void" && !ret.is_empty() {
            self.emit(format!("{ret} __glx_ret; return __glx_ret;"), close);
        }
        self.emit("}", close);
    }

    /// `while (T x = e) S` (a condition declaration, GLSL 1.10 §6.3), which naga cannot parse:
    /// emitted as `while (true) { T x = e; if (!x) break; S }`. Returns whether it applied;
    /// the caller continues after the `)`.
    fn while_decl(&mut self, i: usize, close: usize) -> bool {
        let Some([o, ty, name, eq]) = self.toks.get(i + 1..i + 5) else {
            return false;
        };
        if !(o.is("(")
            && ty.is_ident()
            && self.scan.is_type(&ty.text)
            && name.is_ident()
            && eq.is("="))
        {
            return false;
        }
        let name = name.text.clone();
        let cond_close = matching(self.toks, i + 1, "(", ")");
        let s = cond_close + 1;
        if s >= close {
            return false;
        }
        let stmt_last = if self.toks[s].is("{") {
            matching(self.toks, s, "{", "}")
        } else {
            stmt_end(self.toks, s, close)
        };
        self.emit("while ( true ) {", i);
        self.range(i + 2..cond_close);
        self.emit(format!("; if ( ! {name} ) break ;"), cond_close);
        self.after.entry(stmt_last).or_default().push("}".into());
        true
    }

    /// `__glx_<fn>__<s>(int i, coord p[, float b])` for each texture function the stage uses
    /// on sampler type `tex`: selects element `i` of sampler array `s` with an `if` chain.
    fn sampler_array_helpers(&mut self, s: &str, tex: &str, len: u32, at: usize) {
        let mut used: Vec<&String> = self
            .scan
            .idents
            .keys()
            .filter(|n| prelude::is_texture_function(n))
            .collect();
        used.sort();
        let mut text = String::new();
        for f in used {
            let lod = f.ends_with("Lod");
            for (t, coord) in prelude::texture_overloads(f) {
                if t != tex {
                    continue;
                }
                let mut forms = vec![("", "")];
                if lod {
                    forms = vec![(", float l", ", l")];
                } else if self.stage == Stage::Fragment {
                    forms.push((", float b", ", b"));
                }
                for (params, args) in forms {
                    text.push_str(&format!(
                        "vec4 __glx_{f}__{s}(int i, {coord} p{params}) {{ "
                    ));
                    for k in 0..len {
                        text.push_str(&format!(
                            "if (i == {k}) return __glx_{f}({s}__{k}__t, {s}__{k}__s, p{args}); "
                        ));
                    }
                    text.push_str("return vec4(0.0); } ");
                }
            }
        }
        if !text.is_empty() {
            self.emit(text, at);
        }
    }

    /// For `T a[];` at `i`: the later `T a[N];` in the same block (its index, `N`'s tokens).
    fn sized_redeclaration(
        &self,
        i: usize,
        close: usize,
    ) -> Option<(usize, std::ops::Range<usize>)> {
        let (ty, name) = (&self.toks[i].text, &self.toks[i + 1].text);
        let mut depth = 0i32;
        let mut k = i + 5;
        while k < close {
            let t = &self.toks[k];
            match t.text.as_str() {
                "{" => depth += 1,
                "}" => {
                    depth -= 1;
                    if depth < 0 {
                        return None;
                    }
                }
                _ => {}
            }
            if depth == 0
                && t.text == *ty
                && self.toks.get(k + 1).is_some_and(|n| n.text == *name)
                && self.toks.get(k + 2).is_some_and(|b| b.is("["))
            {
                let e = matching(self.toks, k + 2, "[", "]");
                if e > k + 3 && self.toks.get(e + 1).is_some_and(|t| t.is(";")) {
                    return Some((k, k + 3..e));
                }
            }
            k += 1;
        }
        None
    }

    /// A local `T a, b[2];` at `i`: split it into one declaration per declarator.
    fn local_decl(&mut self, i: usize, close: usize) -> bool {
        let mut j = i;
        while j < close
            && matches!(
                self.toks[j].text.as_str(),
                "const" | "highp" | "mediump" | "lowp"
            )
        {
            j += 1;
        }
        let Some(ty) = self.toks.get(j) else {
            return false;
        };
        if !(ty.is_ident() && self.scan.is_type(&ty.text)) {
            return false;
        }
        if !self.toks.get(j + 1).is_some_and(|t| t.is_ident()) {
            return false;
        }
        let end = stmt_end(self.toks, i, close);
        // Declarator starts: after the type, and after each depth-0 comma.
        let mut starts = vec![j + 1];
        let mut depth = 0;
        for k in j + 1..end {
            match self.toks[k].text.as_str() {
                "(" | "[" | "{" => depth += 1,
                ")" | "]" | "}" => depth -= 1,
                "," if depth == 0 => starts.push(k + 1),
                _ => {}
            }
        }
        if starts.len() == 1 {
            return false;
        }
        for (n, &s) in starts.iter().enumerate() {
            let e = starts.get(n + 1).map_or(end, |&x| x - 1);
            self.range(i..j + 1);
            self.range(s..e);
            self.emit(";", e.min(end));
        }
        true
    }

    /// The generated `main` around a renamed user main for matrix varyings/attributes.
    fn wrapper_main(&mut self) {
        if self.mat_io.is_empty() && !self.position_missing {
            return;
        }
        let Some(at) = self
            .mat_io
            .first()
            .map(|m| m.tok)
            .or(self.toks.len().checked_sub(1))
        else {
            return;
        };
        let mut pre = String::new();
        let mut post = String::new();
        if self.position_missing {
            post.push_str("gl_Position = vec4(0.0); ");
        }
        for m in &self.mat_io {
            for e in 0..m.len.unwrap_or(1) {
                let elem = match m.len {
                    Some(_) => format!("{}[{e}]", m.name),
                    None => m.name.clone(),
                };
                if m.input {
                    let cols: Vec<String> = (0..m.cols)
                        .map(|c| col_name(&m.name, m.len.map(|_| e), c))
                        .collect();
                    let ty = if m.cols == m.rows {
                        format!("mat{}", m.cols)
                    } else {
                        format!("mat{}x{}", m.cols, m.rows)
                    };
                    pre.push_str(&format!("{elem} = {ty}({}); ", cols.join(", ")));
                } else {
                    for c in 0..m.cols {
                        post.push_str(&format!(
                            "{} = {elem}[{c}]; ",
                            col_name(&m.name, m.len.map(|_| e), c)
                        ));
                    }
                }
            }
        }
        self.emit(
            format!("void main() {{ {pre}__glx_user_main(); {post}}}"),
            at,
        );
    }

    /// Print the prelude and the tokens, each on its original line (per unit, after the lines
    /// of the previous units).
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
