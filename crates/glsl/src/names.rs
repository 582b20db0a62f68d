//! Identifier classes: GLSL 1.10 reserved words (§3.6), names naga's lexer takes as keywords or
//! types although 1.10 allows them as identifiers (renamed `_r_<name>`), and the demangler that
//! turns lowered names back into the user's in messages.

/// Reserved for future use by GLSL 1.10 §3.6: using one is an error.
pub(crate) const RESERVED_110: &[&str] = &[
    "asm",
    "class",
    "union",
    "enum",
    "typedef",
    "template",
    "this",
    "packed",
    "goto",
    "switch",
    "default",
    "inline",
    "noinline",
    "volatile",
    "public",
    "static",
    "extern",
    "external",
    "interface",
    "long",
    "short",
    "double",
    "half",
    "fixed",
    "unsigned",
    "input",
    "output",
    "hvec2",
    "hvec3",
    "hvec4",
    "dvec2",
    "dvec3",
    "dvec4",
    "fvec2",
    "fvec3",
    "fvec4",
    "sampler3DRect",
    "sizeof",
    "cast",
    "namespace",
    "using",
];

/// naga keywords that are plain identifiers in GLSL 1.10.
const NAGA_KEYWORDS: &[&str] = &[
    "layout",
    "buffer",
    "shared",
    "flat",
    "noperspective",
    "smooth",
    "sample",
    "restrict",
    "readonly",
    "writeonly",
    "case",
    "precision",
    "highp",
    "mediump",
    "lowp",
];

/// Whether naga's lexer or type parser would take `n` for something other than an identifier,
/// while GLSL 1.10 takes it as one.
pub(crate) fn naga_reserved(n: &str) -> bool {
    if NAGA_KEYWORDS.contains(&n) {
        return true;
    }
    if matches!(n, "uint" | "float16_t" | "sampler" | "samplerShadow") {
        return true;
    }
    for (word, prefixes) in [
        ("vec", &["u", "d", "f16"][..]),
        ("mat", &["b", "i", "u", "d", "f16"][..]),
        ("texture", &["", "i", "u"][..]),
        ("image", &["", "i", "u"][..]),
    ] {
        if let Some(pos) = n.find(word) {
            let (pre, rest) = (&n[..pos], &n[pos + word.len()..]);
            if prefixes.contains(&pre)
                && !rest.is_empty()
                && rest.chars().all(|c| c.is_ascii_alphanumeric())
            {
                let shape_ok = match word {
                    "vec" => matches!(rest, "2" | "3" | "4"),
                    "mat" => rest.len() == 1 || rest.len() == 3,
                    _ => matches!(
                        rest,
                        "1D" | "1DArray"
                            | "2D"
                            | "2DArray"
                            | "2DMS"
                            | "2DMSArray"
                            | "3D"
                            | "Cube"
                            | "CubeArray"
                            | "2DRect"
                            | "Buffer"
                    ),
                };
                if shape_ok {
                    return true;
                }
            }
        }
    }
    false
}

/// Turn lowered identifiers in a message back into the user's: `s__t` → `s`, `s__2__t` →
/// `s[2]`, `b__b` → `b`, `m__c1` → `m`, `_r_sample` → `sample`, `__glx_texture2D` →
/// `texture2D`, `__glx_user_main` → `main`.
pub(crate) fn demangle(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut word = String::new();
    let flush = |w: &mut String, out: &mut String| {
        if !w.is_empty() {
            out.push_str(&demangle_ident(w));
            w.clear();
        }
    };
    for c in msg.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

fn demangle_ident(w: &str) -> String {
    if w == "__glx_user_main" {
        return "main".into();
    }
    if let Some(r) = w.strip_prefix("__glx_init_") {
        return r.into();
    }
    if let Some(r) = w.strip_prefix("__glx_") {
        return r.into();
    }
    if let Some(r) = w.strip_prefix("_r_") {
        return r.into();
    }
    for suf in ["__t", "__s", "__b"] {
        if let Some(base) = w.strip_suffix(suf) {
            // `s__2__t` is element 2 of a sampler array.
            if let Some((b, k)) = base.rsplit_once("__")
                && !b.is_empty()
                && k.chars().all(|c| c.is_ascii_digit())
                && !k.is_empty()
            {
                return format!("{b}[{k}]");
            }
            if !base.is_empty() {
                return base.into();
            }
        }
    }
    if let Some((b, k)) = w.rsplit_once("__") {
        let col = k.strip_prefix('c').unwrap_or(k);
        if !b.is_empty() && !col.is_empty() && col.chars().all(|c| c.is_ascii_digit() || c == '_') {
            return b.into();
        }
    }
    w.into()
}

/// `matCxR` with C ≠ R or the `mat2x2` spellings: GLSL 1.20 types, plain identifiers in 1.10.
pub(crate) fn non_square_matrix(n: &str) -> bool {
    let b = n.as_bytes();
    b.len() == 6
        && n.starts_with("mat")
        && b[4] == b'x'
        && matches!(b[3], b'2'..=b'4')
        && matches!(b[5], b'2'..=b'4')
}

/// The built-in functions of GLSL 1.10 §8 other than the texture lookups (§8.7, handled with
/// the samplers): the names a shader may redefine with GLSL 1.10 §6.1's visibility rule.
pub(crate) fn builtin_function(n: &str) -> bool {
    matches!(
        n,
        "radians"
            | "degrees"
            | "sin"
            | "cos"
            | "tan"
            | "asin"
            | "acos"
            | "atan"
            | "pow"
            | "exp"
            | "log"
            | "exp2"
            | "log2"
            | "sqrt"
            | "inversesqrt"
            | "abs"
            | "sign"
            | "floor"
            | "ceil"
            | "fract"
            | "mod"
            | "min"
            | "max"
            | "clamp"
            | "mix"
            | "step"
            | "smoothstep"
            | "length"
            | "distance"
            | "dot"
            | "cross"
            | "normalize"
            | "ftransform"
            | "faceforward"
            | "reflect"
            | "refract"
            | "matrixCompMult"
            | "lessThan"
            | "lessThanEqual"
            | "greaterThan"
            | "greaterThanEqual"
            | "equal"
            | "notEqual"
            | "any"
            | "all"
            | "not"
            | "dFdx"
            | "dFdy"
            | "fwidth"
            | "noise1"
            | "noise2"
            | "noise3"
            | "noise4"
    )
}
