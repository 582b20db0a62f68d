//! What a stage declares and uses, read from its items before lowering: the program-wide
//! assignment of bindings and locations (linking, GL 2.1 §2.15.3) is computed from these.

use std::collections::{BTreeSet, HashMap, HashSet};

use vitrail_kernel::SamplerKind;

use crate::items::{Decl, Item, Storage};
use crate::pp::{Tok, TokKind};
use crate::prelude;
use crate::types::GlslType;

/// A `uniform`, `varying` or `attribute` declarator.
#[derive(Clone, Debug)]
pub(crate) struct GlobalDecl {
    pub(crate) name: String,
    /// The declared type's name (`vec3`, `sampler2D`, a struct name).
    pub(crate) ty_name: String,
    pub(crate) ty: Option<GlslType>,
    pub(crate) array_len: Option<u32>,
    /// Token index of the name.
    pub(crate) tok: usize,
    /// Whether the name is used outside its declarations.
    pub(crate) used: bool,
}

/// A user function definition or prototype.
#[derive(Clone, Debug)]
pub(crate) struct FuncDecl {
    pub(crate) name: String,
    pub(crate) tok: usize,
    pub(crate) defined: bool,
    /// Number of parameters.
    pub(crate) arity: usize,
    /// User functions this one calls: name, argument count, the call's token.
    pub(crate) calls: Vec<(String, usize, usize)>,
}

#[derive(Debug, Default)]
pub(crate) struct StageScan {
    pub(crate) uniforms: Vec<GlobalDecl>,
    pub(crate) varyings: Vec<GlobalDecl>,
    pub(crate) attributes: Vec<GlobalDecl>,
    pub(crate) funcs: Vec<FuncDecl>,
    /// Every identifier in the stage's tokens, with its use count.
    pub(crate) idents: HashMap<String, u32>,
    /// Names declared by the user at global scope or as locals/parameters/struct types.
    pub(crate) declared: BTreeSet<String>,
    pub(crate) struct_names: HashSet<String>,
    /// `const int N = literal;` values (plus the `gl_Max*` constants), for array sizes.
    pub(crate) consts: HashMap<String, i64>,
    /// Names whose declared type is float-valued (float, vecN, matN), for the implicit
    /// int→float portability check.
    pub(crate) floatish: HashSet<String>,
    /// Names declared with a matrix type (scope-free).
    pub(crate) matrices: HashSet<String>,
}

pub(crate) const FLOATISH: &[&str] = &[
    "float", "vec2", "vec3", "vec4", "mat2", "mat3", "mat4", "mat2x2", "mat2x3", "mat2x4",
    "mat3x2", "mat3x3", "mat3x4", "mat4x2", "mat4x3", "mat4x4",
];

pub(crate) fn is_builtin_type(n: &str) -> bool {
    n == "void" || GlslType::from_name(n).is_some() || prelude::sampler_lowering(n).is_some()
}

impl StageScan {
    pub(crate) fn sampler(&self, name: &str) -> Option<(SamplerKind, Option<u32>)> {
        self.uniforms
            .iter()
            .find(|u| u.name == name)
            .and_then(|u| match u.ty {
                Some(GlslType::Sampler(k)) => Some((k, u.array_len)),
                _ => None,
            })
    }
    pub(crate) fn is_type(&self, n: &str) -> bool {
        is_builtin_type(n) || self.struct_names.contains(n)
    }
    /// Evaluate an array size written as an integer literal or a known constant.
    pub(crate) fn array_len(&self, toks: &[Tok], r: &std::ops::Range<usize>) -> Option<u32> {
        let t = toks.get(r.start..r.end)?;
        let v = match t {
            [a] if a.kind == TokKind::Int => a.text.parse::<i64>().ok()?,
            [a] if a.is_ident() => *self.consts.get(&a.text)?,
            [a, op, b] => {
                let val = |t: &Tok| {
                    if t.kind == TokKind::Int {
                        t.text.parse::<i64>().ok()
                    } else {
                        self.consts.get(&t.text).copied()
                    }
                };
                let (a, b) = (val(a)?, val(b)?);
                match op.text.as_str() {
                    "+" => a + b,
                    "-" => a - b,
                    "*" => a * b,
                    _ => return None,
                }
            }
            _ => return None,
        };
        u32::try_from(v).ok().filter(|&n| n > 0 && n < 1 << 16)
    }
}

pub(crate) fn scan_stage(toks: &[Tok], items: &[Item]) -> StageScan {
    let mut s = StageScan::default();
    for (n, v) in prelude::constants() {
        s.consts.insert(n.to_string(), v as i64);
    }
    for t in toks {
        if t.is_ident() {
            *s.idents.entry(t.text.clone()).or_default() += 1;
        }
    }
    // Local declarations and parameters: `T name` pairs anywhere (approximate, scope-free).
    for w in toks.windows(2) {
        if w[0].is_ident() && w[1].is_ident() && FLOATISH.contains(&w[0].text.as_str()) {
            s.floatish.insert(w[1].text.clone());
            if w[0].text.starts_with("mat") {
                s.matrices.insert(w[1].text.clone());
            }
        }
    }
    for t in toks.windows(3) {
        if t[0].is("struct") && t[1].is_ident() && t[2].is("{") {
            s.struct_names.insert(t[1].text.clone());
            s.declared.insert(t[1].text.clone());
        }
        if t[0].is_ident()
            && t[1].is_ident()
            && s.is_type(&t[0].text)
            && !t[1].text.starts_with("gl_")
        {
            s.declared.insert(t[1].text.clone());
        }
    }
    for item in items {
        match item {
            Item::Decl(d) => scan_decl(toks, d, &mut s),
            Item::Func(f) => {
                let name = toks[f.name].text.clone();
                s.declared.insert(name.clone());
                let mut calls = Vec::new();
                if let Some(b) = &f.body {
                    for j in b.start..b.end.saturating_sub(1) {
                        if toks[j].is_ident() && toks[j + 1].is("(") && !s.is_type(&toks[j].text) {
                            calls.push((toks[j].text.clone(), call_arity(toks, j + 1), j));
                        }
                    }
                }
                let arity = f.params.len();
                s.funcs.push(FuncDecl {
                    name,
                    tok: f.name,
                    defined: f.body.is_some(),
                    arity,
                    calls,
                });
            }
            Item::Other(_) => {}
        }
    }
    // A name is used if it occurs more often than it is declared.
    let mut decl_counts: HashMap<String, u32> = HashMap::new();
    for d in s.uniforms.iter().chain(&s.varyings).chain(&s.attributes) {
        *decl_counts.entry(d.name.clone()).or_default() += 1;
    }
    for list in [&mut s.uniforms, &mut s.varyings, &mut s.attributes] {
        for d in list.iter_mut() {
            d.used = s.idents.get(&d.name).copied().unwrap_or(0) > decl_counts[&d.name];
        }
    }
    s
}

fn scan_decl(toks: &[Tok], d: &Decl, s: &mut StageScan) {
    let ty = GlslType::from_name(&d.ty_name)
        .or_else(|| prelude::sampler_lowering(&d.ty_name).map(|(_, k)| GlslType::Sampler(k)));
    for dc in &d.decls {
        let name = toks[dc.name].text.clone();
        if !name.starts_with("gl_") {
            s.declared.insert(name.clone());
        }
        let array_len = match &dc.array {
            // An unsized array is sized by its largest constant index (GLSL 1.10 §4.1.9).
            Some(r) if r.is_empty() => Some(implicit_len(toks, &name)),
            Some(r) => s.array_len(toks, r),
            None => None,
        };
        if d.storage == Storage::Const
            && d.ty_name == "int"
            && dc.array.is_none()
            && let Some(init) = &dc.init
            && init.len() == 1
            && toks[init.start].kind == TokKind::Int
            && let Ok(v) = toks[init.start].text.parse()
        {
            s.consts.insert(name.clone(), v);
        }
        if FLOATISH.contains(&d.ty_name.as_str()) {
            s.floatish.insert(name.clone());
            if d.ty_name.starts_with("mat") {
                s.matrices.insert(name.clone());
            }
        }
        let g = GlobalDecl {
            name,
            ty_name: d.ty_name.clone(),
            ty,
            array_len,
            tok: dc.name,
            used: false,
        };
        match d.storage {
            Storage::Uniform => s.uniforms.push(g),
            Storage::Varying => s.varyings.push(g),
            Storage::Attribute => s.attributes.push(g),
            Storage::None | Storage::Const => {}
        }
    }
}

/// Number of arguments of the call whose `(` is at `open`.
fn call_arity(toks: &[Tok], open: usize) -> usize {
    let close = crate::items::matching(toks, open, "(", ")");
    if close <= open + 1 {
        return 0;
    }
    let mut depth = 0;
    let mut n = 1;
    for t in &toks[open + 1..close] {
        match t.text.as_str() {
            "(" | "[" => depth += 1,
            ")" | "]" => depth -= 1,
            "," if depth == 0 => n += 1,
            _ => {}
        }
    }
    n
}

/// One more than the largest integer-literal index `name[K]` in the stage (at least 1).
pub(crate) fn implicit_len(toks: &[Tok], name: &str) -> u32 {
    let mut n = 1;
    for w in toks.windows(4) {
        if w[0].text == name
            && w[1].is("[")
            && w[2].kind == TokKind::Int
            && w[3].is("]")
            && let Ok(k) = w[2].text.parse::<u32>()
        {
            n = n.max(k.saturating_add(1)).min(1 << 16);
        }
    }
    n
}
