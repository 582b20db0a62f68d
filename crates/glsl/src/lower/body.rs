//! Function headers and bodies (GLSL 1.10 §6): sampler parameters split, `return` wrapped in
//! the return type's constructor, split declarators, condition declarations, and the
//! generated `main` wrapper.

use super::{Lowerer, col_name, stmt_end};
use crate::items::{Func, matching};
use crate::prelude;
use crate::scan::FLOATISH;

impl Lowerer<'_> {
    pub(super) fn func(&mut self, f: &Func) {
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
        let emitted_name = if wrap {
            "__glx_user_main".to_string()
        } else {
            self.override_name(&name, f.name).unwrap_or(name)
        };
        self.emit(emitted_name, f.name);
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

    pub(super) fn ret_text(&self, f: &Func) -> String {
        f.ret
            .clone()
            .map(|i| self.toks[i].text.as_str())
            .filter(|t| !matches!(*t, "highp" | "mediump" | "lowp" | "const"))
            .collect::<Vec<_>>()
            .join(" ")
    }

    pub(super) fn body(&mut self, f: &Func, b: std::ops::Range<usize>) {
        let ret = self.ret_text(f);
        let wrap_return = FLOATISH.contains(&ret.as_str());
        let close = b.end - 1;
        let user_funcs: std::collections::HashSet<&str> =
            self.scan.funcs.iter().map(|f| f.name.as_str()).collect();
        let rw = super::shortcircuit::plan(self.toks, b.start + 1..close, &user_funcs);
        self.before.extend(rw.before);
        self.replace.extend(rw.replace);
        for (k, v) in rw.after {
            self.after.entry(k).or_default().extend(v);
        }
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
            if stmt_start && let Some(next) = self.ternary_statement(i, close) {
                i = next;
                continue;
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

    /// `c ? f() : g();` as a statement (legal with void operands, GLSL 1.10 §5.9), which
    /// naga rejects: emitted as `if (c) { f(); } else { g(); }`, the same evaluation. Returns
    /// the token after the `;` when it applied.
    pub(super) fn ternary_statement(&mut self, i: usize, close: usize) -> Option<usize> {
        let toks = self.toks;
        let t = &toks[i];
        let keyword = matches!(
            t.text.as_str(),
            "return" | "if" | "else" | "for" | "while" | "do" | "break" | "continue" | "discard"
        );
        if keyword || self.scan.is_type(&t.text) || t.is("const") {
            return None;
        }
        let end = stmt_end(toks, i, close);
        if end >= close || !toks[end].is(";") {
            return None;
        }
        let mut depth = 0i32;
        let mut question = None;
        let mut colon = None;
        let mut nested = 0;
        for (k, tk) in toks.iter().enumerate().take(end).skip(i) {
            match tk.text.as_str() {
                "(" | "[" | "{" => depth += 1,
                ")" | "]" | "}" => depth -= 1,
                "=" | "+=" | "-=" | "*=" | "/=" if depth == 0 => return None,
                "?" if depth == 0 => {
                    if question.is_none() {
                        question = Some(k);
                    } else {
                        nested += 1;
                    }
                }
                ":" if depth == 0 && question.is_some() => {
                    if nested == 0 {
                        colon = Some(k);
                        break;
                    }
                    nested -= 1;
                }
                _ => {}
            }
        }
        let (q, c) = (question?, colon?);
        self.emit("if", i);
        self.emit("(", i);
        self.range(i..q);
        self.emit(")", q);
        self.emit("{", q);
        self.range(q + 1..c);
        self.emit(";", c);
        self.emit("}", c);
        self.emit("else", c);
        self.emit("{", c);
        self.range(c + 1..end);
        self.emit(";", end);
        self.emit("}", end);
        Some(end + 1)
    }

    /// `while (T x = e) S` (a condition declaration, GLSL 1.10 §6.3), which naga cannot parse:
    /// emitted as `while (true) { T x = e; if (!x) break; S }`. Returns whether it applied;
    /// the caller continues after the `)`.
    pub(super) fn while_decl(&mut self, i: usize, close: usize) -> bool {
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

    /// For `T a[];` at `i`: the later `T a[N];` in the same block (its index, `N`'s tokens).
    pub(super) fn sized_redeclaration(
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
    pub(super) fn local_decl(&mut self, i: usize, close: usize) -> bool {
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
    pub(super) fn wrapper_main(&mut self) {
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
}
