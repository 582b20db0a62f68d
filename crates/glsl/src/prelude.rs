//! The built-in prelude: GLSL 1.10 §7 (built-in variables, uniform state, constants) and §8
//! (the legacy built-in functions naga lacks), declared in naga's GLSL 4.50 dialect under their
//! real names. Only what a stage uses is declared, except the fixed-layout state block.

use std::collections::BTreeSet;
use std::fmt::Write;

use vitrail_kernel::state::{self, LEGACY_STATE_GLSL};

use crate::Stage;

/// Built-in vertex attributes: name, type, fixed location (notes §2.3).
pub(crate) const ATTRIBUTES: &[(&str, &str, u32)] = &[
    ("gl_Vertex", "vec4", 0),
    ("gl_Normal", "vec3", 2),
    ("gl_Color", "vec4", 3),
    ("gl_SecondaryColor", "vec4", 4),
    ("gl_FogCoord", "float", 5),
    ("gl_MultiTexCoord0", "vec4", 8),
    ("gl_MultiTexCoord1", "vec4", 9),
    ("gl_MultiTexCoord2", "vec4", 10),
    ("gl_MultiTexCoord3", "vec4", 11),
    ("gl_MultiTexCoord4", "vec4", 12),
    ("gl_MultiTexCoord5", "vec4", 13),
    ("gl_MultiTexCoord6", "vec4", 14),
    ("gl_MultiTexCoord7", "vec4", 15),
];

/// Built-in varyings written by the vertex stage: name, type, array length, location.
pub(crate) const VS_VARYINGS: &[(&str, &str, u32, u32)] = &[
    ("gl_FrontColor", "vec4", 0, 0),
    ("gl_BackColor", "vec4", 0, 1),
    ("gl_FrontSecondaryColor", "vec4", 0, 2),
    ("gl_BackSecondaryColor", "vec4", 0, 3),
    ("gl_FogFragCoord", "float", 0, 4),
    ("gl_ClipVertex", "vec4", 0, 5),
    ("gl_TexCoord", "vec4", 8, 6),
];

/// Built-in varyings read by the fragment stage (GLSL 1.10 §7.6).
pub(crate) const FS_VARYINGS: &[(&str, &str, u32, u32)] = &[
    ("gl_Color", "vec4", 0, 0),
    ("gl_SecondaryColor", "vec4", 0, 2),
    ("gl_FogFragCoord", "float", 0, 4),
    ("gl_TexCoord", "vec4", 8, 6),
];

/// First location of user varyings.
pub(crate) const FIRST_USER_LOCATION: u32 = 16;

/// GL_MAX_VERTEX_ATTRIBS: generic attribute locations are 0..16 (GL 2.1 §2.7, table 6.37).
pub(crate) const MAX_VERTEX_ATTRIBS: u32 = 16;

/// Names of the uniform state members of the legacy block (GLSL 1.10 §7.5).
pub(crate) fn is_legacy_state(name: &str) -> bool {
    state::legacy_member_offsets()
        .iter()
        .any(|(n, _)| *n == name)
}

/// [`LEGACY_STATE_GLSL`] with explicit padding members where naga's std140 differs from the
/// std140 of GLSL 4.50 §7.6.2.2 rule 9 (and from `LegacyState`): naga aligns a struct to its
/// largest member instead of rounding that up to 16, so the scalar-only structs
/// `gl_DepthRangeParameters` and `gl_PointParameters` would get alignment 4 and sizes 12 and 28,
/// and `gl_DepthRange` would follow `gl_NormalScale` at 2868 instead of 2880. The pads mirror
/// the `_pad` fields of the Rust structs; the layout test below pins the result.
pub(crate) fn legacy_block_glsl() -> String {
    LEGACY_STATE_GLSL
        .replace("float diff; };", "float diff; float __glx_pad_dr; };")
        .replace(
            "float distanceQuadraticAttenuation; };",
            "float distanceQuadraticAttenuation; float __glx_pad_pt; };",
        )
        .replace(
            "float gl_NormalScale;\n",
            "float gl_NormalScale;\nfloat __glx_pad_ns0; float __glx_pad_ns1; float __glx_pad_ns2;\n",
        )
}

/// Implementation-dependent constants (GLSL 1.10 §7.4).
pub(crate) fn constants() -> Vec<(&'static str, usize)> {
    vec![
        ("gl_MaxLights", state::MAX_LIGHTS),
        ("gl_MaxClipPlanes", state::MAX_CLIP_PLANES),
        ("gl_MaxTextureUnits", state::MAX_TEXTURE_UNITS),
        ("gl_MaxTextureCoords", state::MAX_TEXTURE_COORDS),
        ("gl_MaxVertexAttribs", MAX_VERTEX_ATTRIBS as usize),
        ("gl_MaxVertexUniformComponents", 4096),
        ("gl_MaxVaryingFloats", 64),
        (
            "gl_MaxVertexTextureImageUnits",
            state::MAX_TEXTURE_IMAGE_UNITS,
        ),
        (
            "gl_MaxCombinedTextureImageUnits",
            state::MAX_TEXTURE_IMAGE_UNITS,
        ),
        ("gl_MaxTextureImageUnits", state::MAX_TEXTURE_IMAGE_UNITS),
        ("gl_MaxFragmentUniformComponents", 4096),
        ("gl_MaxDrawBuffers", state::MAX_DRAW_BUFFERS),
    ]
}

/// Legacy texture functions: (GLSL name, lowered texture type, coordinate type, how the
/// coordinate becomes naga's, naga sampler constructor). Each exists in plain, bias and (for
/// `…Lod`) explicit-LOD forms.
const TEX_FUNCS: &[(&str, &str, &str, &str, &str)] = &[
    (
        "texture1D",
        "texture2D",
        "float",
        "vec2(p, 0.0)",
        "sampler2D",
    ),
    (
        "texture1DProj",
        "texture2D",
        "vec2",
        "vec2(p.x / p.y, 0.0)",
        "sampler2D",
    ),
    (
        "texture1DProj",
        "texture2D",
        "vec4",
        "vec2(p.x / p.w, 0.0)",
        "sampler2D",
    ),
    ("texture2D", "texture2D", "vec2", "p", "sampler2D"),
    (
        "texture2DProj",
        "texture2D",
        "vec3",
        "p.xy / p.z",
        "sampler2D",
    ),
    (
        "texture2DProj",
        "texture2D",
        "vec4",
        "p.xy / p.w",
        "sampler2D",
    ),
    ("texture3D", "texture3D", "vec3", "p", "sampler3D"),
    (
        "texture3DProj",
        "texture3D",
        "vec4",
        "p.xyz / p.w",
        "sampler3D",
    ),
    ("textureCube", "textureCube", "vec3", "p", "samplerCube"),
    // GL_ARB_texture_rectangle (always exposed, as Mesa does): unnormalised coordinates,
    // divided by the level-0 size here so the executor sees an ordinary 2D texture.
    (
        "texture2DRect",
        "texture2D",
        "vec2",
        "p / vec2(textureSize(sampler2D(t, s), 0))",
        "sampler2D",
    ),
    (
        "texture2DRectProj",
        "texture2D",
        "vec3",
        "(p.xy / p.z) / vec2(textureSize(sampler2D(t, s), 0))",
        "sampler2D",
    ),
    (
        "texture2DRectProj",
        "texture2D",
        "vec4",
        "(p.xy / p.w) / vec2(textureSize(sampler2D(t, s), 0))",
        "sampler2D",
    ),
    (
        "shadow2DRect",
        "texture3D",
        "vec3",
        "vec3(p.xy / vec2(textureSize(sampler3D(t, s), 0).xy), p.z)",
        "sampler3D",
    ),
    (
        "shadow2DRectProj",
        "texture3D",
        "vec4",
        "vec3((p.xy / p.w) / vec2(textureSize(sampler3D(t, s), 0).xy), p.z / p.w)",
        "sampler3D",
    ),
    // Shadow samplers are naga 3D textures with the depth reference in r (see the kernel's
    // `BindingTarget::Texture`); the executor compares and applies DEPTH_TEXTURE_MODE.
    (
        "shadow1D",
        "texture3D",
        "vec3",
        "vec3(p.x, 0.0, p.z)",
        "sampler3D",
    ),
    (
        "shadow1DProj",
        "texture3D",
        "vec4",
        "vec3(p.x / p.w, 0.0, p.z / p.w)",
        "sampler3D",
    ),
    ("shadow2D", "texture3D", "vec3", "p", "sampler3D"),
    (
        "shadow2DProj",
        "texture3D",
        "vec4",
        "p.xyz / p.w",
        "sampler3D",
    ),
];

/// The `(lowered texture type, coordinate type)` overloads of legacy texture function `name`
/// (plain or `Lod`).
pub(crate) fn texture_overloads(name: &str) -> Vec<(&'static str, &'static str)> {
    let base = name.strip_suffix("Lod").unwrap_or(name);
    TEX_FUNCS
        .iter()
        .filter(|f| f.0 == base)
        .map(|f| (f.1, f.2))
        .collect()
}

/// Whether `name` is a legacy texture function (plain or `Lod`).
pub(crate) fn is_texture_function(name: &str) -> bool {
    let base = name.strip_suffix("Lod").unwrap_or(name);
    TEX_FUNCS.iter().any(|f| f.0 == base)
}

/// Lowered texture type for a sampler type name, and its kind.
pub(crate) fn sampler_lowering(ty: &str) -> Option<(&'static str, vitrail_kernel::SamplerKind)> {
    use vitrail_kernel::SamplerKind as K;
    Some(match ty {
        "sampler1D" => ("texture2D", K::D1),
        "sampler2D" => ("texture2D", K::D2),
        "sampler3D" => ("texture3D", K::D3),
        "samplerCube" => ("textureCube", K::Cube),
        "sampler1DShadow" => ("texture3D", K::Shadow1D),
        "sampler2DShadow" => ("texture3D", K::Shadow2D),
        "sampler2DRect" => ("texture2D", K::D2),
        "sampler2DRectShadow" => ("texture3D", K::Shadow2D),
        _ => return None,
    })
}

/// What a stage's prelude must declare.
#[derive(Debug, Default)]
pub(crate) struct Needs {
    /// Every identifier the stage's tokens use.
    pub(crate) idents: BTreeSet<String>,
    /// Names the user declared themselves (they win over built-ins).
    pub(crate) user_declared: BTreeSet<String>,
    /// Some `/` has a literal zero divisor (see the lowering).
    pub(crate) divides_by_zero: bool,
}

impl Needs {
    fn uses(&self, n: &str) -> bool {
        self.idents.contains(n) && !self.user_declared.contains(n)
    }
}

/// The prelude text (one line, no newline) for `stage`.
pub(crate) fn prelude(stage: Stage, needs: &Needs) -> String {
    let mut p = String::new();
    if needs.divides_by_zero {
        p.push_str("float __glx_zero_f = 0.0; int __glx_zero_i = 0; ");
    }
    for (n, v) in constants() {
        let _ = write!(p, "const int {n} = {v}; ");
    }
    let legacy = needs.idents.iter().any(|n| is_legacy_state(n)) || needs.uses("ftransform");
    if legacy {
        p.push_str(&legacy_block_glsl().replace('\n', " "));
    }
    match stage {
        Stage::Vertex => {
            let ftransform = needs.uses("ftransform");
            for &(n, t, loc) in ATTRIBUTES {
                if needs.uses(n) || (ftransform && n == "gl_Vertex") {
                    let _ = write!(p, "layout(location={loc}) in {t} {n}; ");
                }
            }
            for &(n, t, len, loc) in VS_VARYINGS {
                if needs.uses(n) {
                    let arr = if len > 0 {
                        format!("[{len}]")
                    } else {
                        String::new()
                    };
                    let _ = write!(p, "layout(location={loc}) out {t} {n}{arr}; ");
                }
            }
            if ftransform {
                p.push_str(
                    "vec4 ftransform() { return gl_ModelViewProjectionMatrix * gl_Vertex; } ",
                );
            }
        }
        Stage::Fragment => {
            for &(n, t, len, loc) in FS_VARYINGS {
                if needs.uses(n) {
                    let arr = if len > 0 {
                        format!("[{len}]")
                    } else {
                        String::new()
                    };
                    let _ = write!(p, "layout(location={loc}) in {t} {n}{arr}; ");
                }
            }
            if needs.uses("gl_FragColor") {
                p.push_str("layout(location=0) out vec4 gl_FragColor; ");
            }
            if needs.uses("gl_FragData") {
                p.push_str("layout(location=0) out vec4 gl_FragData[gl_MaxDrawBuffers]; ");
            }
        }
    }
    if needs.uses("matrixCompMult") {
        for n in 2..=4 {
            let body: Vec<String> = (0..n).map(|c| format!("a[{c}] * b[{c}]")).collect();
            let _ = write!(
                p,
                "mat{n} matrixCompMult(mat{n} a, mat{n} b) {{ return mat{n}({}); }} ",
                body.join(", ")
            );
        }
    }
    // GLSL 1.10 §8.9: noise may return 0 (the spec allows a constant result of 0 for
    // implementations without noise).
    for (n, t) in [
        ("noise1", "float"),
        ("noise2", "vec2"),
        ("noise3", "vec3"),
        ("noise4", "vec4"),
    ] {
        if needs.uses(n) {
            for a in ["float", "vec2", "vec3", "vec4"] {
                let _ = write!(p, "{t} {n}({a} x) {{ return {t}(0.0); }} ");
            }
        }
    }
    // naga's geometric built-ins lack the genType = float overloads of GLSL 1.10 §8.4; a user
    // overload next to naga's vector forms is accepted.
    for (n, def) in [
        ("normalize", "float normalize(float x) { return sign(x); }"),
        ("dot", "float dot(float a, float b) { return a * b; }"),
        (
            "reflect",
            "float reflect(float i, float n) { return i - 2.0 * n * i * n; }",
        ),
        (
            "faceforward",
            "float faceforward(float n, float i, float r) { return r * i < 0.0 ? n : -n; }",
        ),
        (
            "refract",
            "float refract(float i, float n, float eta) { float d = n * i; \
             float k = 1.0 - eta * eta * (1.0 - d * d); \
             return k < 0.0 ? 0.0 : eta * i - (eta * d + sqrt(k)) * n; }",
        ),
    ] {
        if needs.uses(n) {
            p.push_str(def);
            p.push(' ');
        }
    }
    for &(name, tex, coord, expr, ctor) in TEX_FUNCS {
        let s = format!("{ctor}(t, s)");
        let head = |n: &str| format!("vec4 __glx_{n}({tex} t, sampler s, {coord} p");
        if needs.uses(name) {
            match stage {
                // No implicit derivatives in a vertex shader: GLSL 1.10 §8.7 uses level 0
                // there, and the bias form is not available.
                Stage::Vertex => {
                    let _ = write!(
                        p,
                        "{}) {{ return textureLod({s}, {expr}, 0.0); }} ",
                        head(name)
                    );
                }
                Stage::Fragment => {
                    let _ = write!(p, "{}) {{ return texture({s}, {expr}); }} ", head(name));
                    let _ = write!(
                        p,
                        "{}, float b) {{ return texture({s}, {expr}, b); }} ",
                        head(name)
                    );
                }
            }
        }
        let lod = format!("{name}Lod");
        if needs.uses(&lod) {
            let _ = write!(
                p,
                "{}, float l) {{ return textureLod({s}, {expr}, l); }} ",
                head(&lod)
            );
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use vitrail_kernel::state::{LEGACY_STATE_GLSL, LegacyState, legacy_member_offsets};

    /// `(member name, offset)` of the binding-0 block naga builds from `block`, and its size.
    fn naga_layout(block: &str) -> (Vec<(String, usize)>, usize) {
        let src = format!("{block}\nvoid main() {{ }}\n");
        let mut fe = naga::front::glsl::Frontend::default();
        let module = fe
            .parse(
                &naga::front::glsl::Options::from(naga::ShaderStage::Vertex),
                &src,
            )
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&src)));
        let (_, g) = module
            .global_variables
            .iter()
            .find(|(_, g)| g.binding.as_ref().is_some_and(|b| b.binding == 0))
            .expect("the block is a global at binding 0");
        let naga::TypeInner::Struct { members, span } = &module.types[g.ty].inner else {
            panic!("the block is a struct");
        };
        let offs = members
            .iter()
            .filter_map(|m| m.name.clone().map(|n| (n, m.offset as usize)))
            .filter(|(n, _)| !n.starts_with("__glx_pad"))
            .collect();
        (offs, *span as usize)
    }

    #[test]
    fn prelude_block_matches_legacy_state() {
        let (offs, size) = naga_layout(&super::legacy_block_glsl());
        let rust: Vec<(String, usize)> = legacy_member_offsets()
            .into_iter()
            .map(|(n, o)| (n.to_string(), o))
            .collect();
        assert_eq!(offs, rust);
        assert_eq!(size, LegacyState::SIZE);
    }

    /// Pins the naga deviation the padding works around: on the unpadded text naga puts
    /// `gl_DepthRange` 12 bytes early and everything after it 16 bytes early.
    #[test]
    fn verbatim_block_shows_naga_struct_alignment_deviation() {
        let (offs, size) = naga_layout(LEGACY_STATE_GLSL);
        let rust = legacy_member_offsets();
        let at = |n: &str| offs.iter().find(|(m, _)| m == n).map(|x| x.1);
        let rust_at = |n: &str| rust.iter().find(|(m, _)| *m == n).map(|x| x.1);
        assert_eq!(at("gl_NormalScale"), rust_at("gl_NormalScale"));
        assert_eq!(
            at("gl_DepthRange")
                .zip(rust_at("gl_DepthRange"))
                .map(|(a, b)| b - a),
            Some(12)
        );
        assert_eq!(
            at("gl_Fog").zip(rust_at("gl_Fog")).map(|(a, b)| b - a),
            Some(16)
        );
        assert_eq!(LegacyState::SIZE - size, 16);
    }
}
