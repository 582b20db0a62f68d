//! The generated fixed-function fragment stage: texture environments per enabled unit
//! (GL 2.1 §3.8.13, tables 3.22–3.23), colour sum (§3.9) and fog (§3.10).

use std::fmt::Write;

use vitrail_kernel::texture::BaseFormat;

use super::{FragmentKey, UnitTarget, sampler_name};
use crate::lighting::{FogMode, TexEnvMode};

/// GLSL 1.10 source of the fragment stage for `k`.
pub(crate) fn source(k: &FragmentKey) -> String {
    let mut s = String::from("#version 110\n");
    for (i, u) in k.units.iter().enumerate() {
        let Some((t, _, _)) = u else { continue };
        let ty = match t {
            UnitTarget::D1 => "sampler1D",
            UnitTarget::D2 => "sampler2D",
            UnitTarget::D3 => "sampler3D",
            UnitTarget::Cube => "samplerCube",
        };
        let _ = writeln!(s, "uniform {ty} {};", sampler_name(i));
    }
    s.push_str("void main() {\n    vec4 color = gl_Color;\n");
    for (i, u) in k.units.iter().enumerate() {
        let Some((t, mode, format)) = u else { continue };
        let name = sampler_name(i);
        // The fixed pipeline divides by q (GL 2.1 §3.8.8); cube maps use (s, t, r).
        let fetch = match t {
            UnitTarget::D1 => format!("texture1DProj({name}, gl_TexCoord[{i}])"),
            UnitTarget::D2 => format!("texture2DProj({name}, gl_TexCoord[{i}])"),
            UnitTarget::D3 => format!("texture3DProj({name}, gl_TexCoord[{i}])"),
            UnitTarget::Cube => format!("textureCube({name}, gl_TexCoord[{i}].stp)"),
        };
        let _ = writeln!(s, "    {{\n        vec4 t = {fetch};");
        let env = format!("gl_TextureEnvColor[{i}]");
        let (rgb, a) = env_mode(*mode, *format, &env);
        let _ = writeln!(
            s,
            "        color = clamp(vec4({rgb}, {a}), 0.0, 1.0);\n    }}"
        );
    }
    if k.color_sum {
        s.push_str("    color.rgb = clamp(color.rgb + gl_SecondaryColor.rgb, 0.0, 1.0);\n");
    }
    if let Some(mode) = k.fog {
        let f = match mode {
            FogMode::Linear => "(gl_Fog.end - gl_FogFragCoord) * gl_Fog.scale",
            FogMode::Exp => "exp(-gl_Fog.density * gl_FogFragCoord)",
            FogMode::Exp2 => {
                "exp(-(gl_Fog.density * gl_FogFragCoord) * (gl_Fog.density * gl_FogFragCoord))"
            }
        };
        let _ = writeln!(s, "    float fogF = clamp({f}, 0.0, 1.0);");
        s.push_str("    color.rgb = mix(gl_Fog.color.rgb, color.rgb, fogF);\n");
    }
    s.push_str("    gl_FragColor = color;\n}\n");
    s
}

/// (rgb, alpha) expressions of GL 2.1 tables 3.22–3.23 with Cf = `color`, Cs = `t`,
/// Cc = `env`. Texels arrive expanded (L → (L, L, L, 1), I → (I, I, I, I), A → (0, 0, 0, A)),
/// so a format is described by whether it carries colour and alpha.
fn env_mode(mode: TexEnvMode, format: BaseFormat, env: &str) -> (String, String) {
    use BaseFormat as F;
    let has_rgb = !matches!(format, F::Alpha);
    let has_alpha = matches!(
        format,
        F::Alpha | F::LuminanceAlpha | F::Rgba | F::Intensity
    );
    let cf = ("color.rgb".to_string(), "color.a".to_string());
    let pick = |rgb: &str, a: &str| {
        (
            if has_rgb {
                rgb.to_string()
            } else {
                cf.0.clone()
            },
            if has_alpha {
                a.to_string()
            } else {
                cf.1.clone()
            },
        )
    };
    match mode {
        TexEnvMode::Replace => pick("t.rgb", "t.a"),
        TexEnvMode::Modulate => pick("color.rgb * t.rgb", "color.a * t.a"),
        TexEnvMode::Decal => match format {
            F::Rgb => ("t.rgb".into(), "color.a".into()),
            F::Rgba => ("mix(color.rgb, t.rgb, t.a)".into(), "color.a".into()),
            // Undefined for the other formats (table 3.23): leave the fragment unchanged.
            _ => cf,
        },
        TexEnvMode::Blend => {
            let a = if format == F::Intensity {
                format!("mix(color.a, {env}.a, t.a)")
            } else {
                "color.a * t.a".into()
            };
            pick(&format!("mix(color.rgb, {env}.rgb, t.rgb)"), &a)
        }
        TexEnvMode::Add => {
            let a = if format == F::Intensity {
                "color.a + t.a"
            } else {
                "color.a * t.a"
            };
            pick("color.rgb + t.rgb", a)
        }
    }
}
