//! Global declarations (GLSL 1.10 §4.3): uniforms become bound loose uniforms (samplers a
//! texture + sampler pair, bools ints), varyings and attributes located IO, structs hoisted.

use super::{Lowerer, MatIo, col_name};
use crate::Stage;
use crate::items::{Decl, Storage, matching};
use crate::prelude;
use crate::types::GlslType;

impl Lowerer<'_> {
    pub(super) fn decl(&mut self, d: &Decl) {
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
    pub(super) fn type_prefix(&mut self, d: &Decl, ty_name: &str, skip: &[&str]) {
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
    pub(super) fn struct_def(&mut self, d: &Decl) -> String {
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
    pub(super) fn struct_named(&mut self, name: &str, at: usize, body: std::ops::Range<usize>) {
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

    pub(super) fn plain_decl(&mut self, d: &Decl) {
        // The same global declared in several units of a stage is one variable (GLSL 1.10
        // §4.3: globals are shared across units); keep the first, sized declaration.
        if let [dc] = d.decls.as_slice() {
            let n = &self.toks[dc.name];
            let key = format!("g:{}", n.text);
            let unit = n.unit;
            if let Some(&first) = self.global_units.get(&key)
                && first != unit
            {
                return;
            }
            self.global_units.insert(key, unit);
        }
        let implicit = d
            .decls
            .iter()
            .any(|dc| dc.array.as_ref().is_some_and(|r| r.is_empty()));
        if d.decls.len() <= 1 && !d.ty_name.is_empty() && d.struct_body.is_none() && !implicit {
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
            if let Some(r) = dc.array.as_ref().filter(|r| r.is_empty()) {
                // GLSL 1.10 §4.1.9: an array declared without a size is sized by its largest
                // constant index (naga wants a size on a private global).
                let name = self.toks[dc.name].text.clone();
                let len = crate::scan::implicit_len(self.toks, &name);
                self.tok(dc.name, dc.name + 1);
                self.emit(format!("[{len}]"), r.start);
                if let Some(init) = dc.init.clone() {
                    self.emit("=", init.start);
                    self.range(init);
                }
                self.emit(";", dc.name);
                continue;
            }
            let end = dc.init.as_ref().map_or_else(
                || dc.array.as_ref().map_or(dc.name + 1, |a| a.end + 1),
                |r| r.end,
            );
            self.range(dc.name..end);
            self.emit(";", dc.name);
        }
    }

    pub(super) fn uniform(&mut self, d: &Decl) {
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

    pub(super) fn io(&mut self, d: &Decl, varying: bool) {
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
                if !varying {
                    // An inactive attribute has no location (GL 2.1 §2.15.3): nothing reads
                    // it, so a plain global keeps the declaration valid.
                    self.range(d.ty.clone());
                    self.tok(at, at + 1);
                    if let Some(a) = dc.array.clone() {
                        self.emit("[", at);
                        self.range(a);
                        self.emit("]", at);
                    }
                    self.emit(";", at);
                    continue;
                }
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

    /// `__glx_<fn>__<s>(int i, coord p[, float b])` for each texture function the stage uses
    /// on sampler type `tex`: selects element `i` of sampler array `s` with an `if` chain.
    pub(super) fn sampler_array_helpers(&mut self, s: &str, tex: &str, len: u32, at: usize) {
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
}
