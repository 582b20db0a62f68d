//! A light structural scan of a stage's token stream into top-level items (GLSL 1.10 §6.1,
//! §4.1–4.3): qualified global declarations, function definitions and prototypes, and the rest.
//! It never fails: anything it does not understand is passed through for naga to diagnose.

use std::ops::Range;

use crate::pp::Tok;

/// Storage qualifier of a global declaration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Storage {
    None,
    Const,
    Uniform,
    Varying,
    Attribute,
}

#[derive(Clone, Debug)]
pub(crate) struct Declarator {
    /// Index of the name token.
    pub(crate) name: usize,
    /// Tokens inside `[ ]` (empty range for `[]`), if an array.
    pub(crate) array: Option<Range<usize>>,
    /// Tokens after `=`.
    pub(crate) init: Option<Range<usize>>,
}

#[derive(Clone, Debug)]
pub(crate) struct Decl {
    pub(crate) storage: Storage,
    /// Qualifier tokens before the type (`uniform`, `centroid`, `invariant`, precision …).
    pub(crate) quals: Range<usize>,
    /// The type specifier tokens (a name, or `struct N? { … }`).
    pub(crate) ty: Range<usize>,
    /// The type's name (`vec3`, the struct name, or `""` for an anonymous struct).
    pub(crate) ty_name: String,
    /// `{ … }` of an inline struct definition (the braces included).
    pub(crate) struct_body: Option<Range<usize>>,
    pub(crate) decls: Vec<Declarator>,
    /// The whole item, `;` included.
    pub(crate) range: Range<usize>,
}

#[derive(Clone, Debug)]
pub(crate) struct Param {
    /// Qualifier tokens (`const`, `in`, `out`, `inout`).
    pub(crate) quals: Range<usize>,
    pub(crate) ty: usize,
    pub(crate) name: Option<usize>,
    /// Whole parameter range.
    pub(crate) range: Range<usize>,
}

#[derive(Clone, Debug)]
pub(crate) struct Func {
    /// Return type tokens.
    pub(crate) ret: Range<usize>,
    pub(crate) name: usize,
    pub(crate) params: Vec<Param>,
    /// `(` and `)` positions.
    pub(crate) lparen: usize,
    pub(crate) rparen: usize,
    /// `{ … }` (braces included), `None` for a prototype.
    pub(crate) body: Option<Range<usize>>,
    pub(crate) range: Range<usize>,
}

#[derive(Clone, Debug)]
pub(crate) enum Item {
    Decl(Decl),
    Func(Func),
    Other(Range<usize>),
}

pub(crate) const QUALIFIERS: &[&str] = &[
    "uniform",
    "varying",
    "attribute",
    "const",
    "centroid",
    "invariant",
    "highp",
    "mediump",
    "lowp",
];

/// Split the stream into items.
pub(crate) fn scan(toks: &[Tok]) -> Vec<Item> {
    let mut items = Vec::new();
    let mut i = 0;
    while i < toks.len() {
        let end = item_end(toks, i);
        items.push(classify(toks, i..end));
        i = end.max(i + 1);
    }
    items
}

/// End (exclusive) of the item starting at `i`: a `;` at depth 0, or the `}` closing a function
/// body (a `{` at depth 0 right after a `)` at depth 0).
fn item_end(toks: &[Tok], start: usize) -> usize {
    let mut depth = 0i32;
    let mut last_close_paren = false;
    let mut i = start;
    while i < toks.len() {
        let t = &toks[i].text;
        match t.as_str() {
            "(" | "[" => depth += 1,
            ")" | "]" => depth -= 1,
            "{" if depth == 0 && last_close_paren => return matching(toks, i, "{", "}") + 1,
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if depth < 0 {
                    return i + 1;
                }
            }
            ";" if depth <= 0 => return i + 1,
            _ => {}
        }
        last_close_paren = t == ")" && depth == 0;
        i += 1;
    }
    toks.len()
}

/// Index of the token closing the bracket opened at `open` (or the last token).
pub(crate) fn matching(toks: &[Tok], open: usize, o: &str, c: &str) -> usize {
    let mut depth = 0i32;
    for (j, t) in toks.iter().enumerate().skip(open) {
        if t.is(o) {
            depth += 1;
        } else if t.is(c) {
            depth -= 1;
            if depth == 0 {
                return j;
            }
        }
    }
    toks.len().saturating_sub(1)
}

fn classify(toks: &[Tok], r: Range<usize>) -> Item {
    let mut i = r.start;
    let mut storage = Storage::None;
    while i < r.end && QUALIFIERS.contains(&toks[i].text.as_str()) {
        storage = match toks[i].text.as_str() {
            "uniform" => Storage::Uniform,
            "varying" => Storage::Varying,
            "attribute" => Storage::Attribute,
            "const" if storage == Storage::None => Storage::Const,
            _ => storage,
        };
        i += 1;
    }
    let quals = r.start..i;
    if i >= r.end || !toks[i].is_ident() {
        return Item::Other(r);
    }
    // Type specifier.
    let ty_start = i;
    let mut struct_body = None;
    let ty_name;
    if toks[i].is("struct") {
        i += 1;
        if i < r.end && toks[i].is_ident() {
            ty_name = toks[i].text.clone();
            i += 1;
        } else {
            ty_name = String::new();
        }
        if i >= r.end || !toks[i].is("{") {
            return Item::Other(r);
        }
        let close = matching(toks, i, "{", "}");
        if close >= r.end {
            return Item::Other(r);
        }
        struct_body = Some(i..close + 1);
        i = close + 1;
    } else {
        ty_name = toks[i].text.clone();
        i += 1;
    }
    let ty = ty_start..i;
    // Function?
    if i + 1 < r.end && toks[i].is_ident() && toks[i + 1].is("(") && struct_body.is_none() {
        if storage != Storage::None {
            return Item::Other(r);
        }
        return func(toks, r, quals.start..ty.end, i);
    }
    // Declarators.
    let mut decls = Vec::new();
    let last = r.end - 1;
    if !toks[last].is(";") {
        return Item::Other(r);
    }
    while i < last {
        if !toks[i].is_ident() {
            return Item::Other(r);
        }
        let name = i;
        i += 1;
        let mut array = None;
        if i < last && toks[i].is("[") {
            let close = matching(toks, i, "[", "]");
            if close >= last {
                return Item::Other(r);
            }
            array = Some(i + 1..close);
            i = close + 1;
        }
        let mut init = None;
        if i < last && toks[i].is("=") {
            let s = i + 1;
            let mut depth = 0;
            while i < last && !(depth == 0 && toks[i].is(",")) {
                match toks[i].text.as_str() {
                    "(" | "[" | "{" => depth += 1,
                    ")" | "]" | "}" => depth -= 1,
                    _ => {}
                }
                i += 1;
            }
            init = Some(s..i);
        }
        decls.push(Declarator { name, array, init });
        if i < last {
            if !toks[i].is(",") {
                return Item::Other(r);
            }
            i += 1;
        }
    }
    Item::Decl(Decl {
        storage,
        quals,
        ty,
        ty_name,
        struct_body,
        decls,
        range: r,
    })
}

fn func(toks: &[Tok], r: Range<usize>, ret: Range<usize>, name: usize) -> Item {
    let lparen = name + 1;
    let rparen = matching(toks, lparen, "(", ")");
    if rparen >= r.end {
        return Item::Other(r);
    }
    let mut params = Vec::new();
    let mut s = lparen + 1;
    // `f(void)` and `f()` have no parameters.
    let void_only = rparen == lparen + 2 && toks[lparen + 1].is("void");
    if rparen > lparen + 1 && !void_only {
        let mut j = s;
        while j <= rparen {
            if toks[j].is(",") || j == rparen {
                params.push(param(toks, s..j));
                s = j + 1;
            }
            j += 1;
        }
    }
    let body = if rparen + 1 < r.end && toks[rparen + 1].is("{") {
        Some(rparen + 1..r.end)
    } else {
        None
    };
    Item::Func(Func {
        ret,
        name,
        params,
        lparen,
        rparen,
        body,
        range: r,
    })
}

fn param(toks: &[Tok], r: Range<usize>) -> Param {
    let mut i = r.start;
    while i < r.end
        && matches!(
            toks[i].text.as_str(),
            "const" | "in" | "out" | "inout" | "highp" | "mediump" | "lowp"
        )
    {
        i += 1;
    }
    let quals = r.start..i;
    let ty = i.min(r.end.saturating_sub(1));
    let name = (i + 1 < r.end && toks[i + 1].is_ident()).then_some(i + 1);
    Param {
        quals,
        ty,
        name,
        range: r,
    }
}
