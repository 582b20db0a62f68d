//! The generated fixed-function vertex stage: transform, GL 2.1 §2.14.1 lighting, texture
//! coordinates (texture matrices and §2.11.4 generation), fog coordinate.

use std::fmt::Write;

use super::{LightingKey, VertexKey};
use crate::lighting::{ColorMaterialMode, TexGenMode};

/// GLSL 1.10 source of the vertex stage for `k`.
pub(crate) fn source(k: &VertexKey) -> String {
    let mut s = String::from("#version 110\n");
    let needs_normal = k.lighting.is_some()
        || k.tex_coords.iter().flatten().flatten().flatten().any(|m| {
            matches!(
                m,
                TexGenMode::SphereMap | TexGenMode::NormalMap | TexGenMode::ReflectionMap
            )
        });
    if let Some(l) = &k.lighting {
        lighting_function(&mut s, l);
    }
    s.push_str("void main() {\n");
    s.push_str("    vec4 ecPos = gl_ModelViewMatrix * gl_Vertex;\n");
    // ftransform(): the same product the fixed pipeline uses, so multipass depth matches.
    s.push_str("    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;\n");
    s.push_str("    gl_ClipVertex = ecPos;\n");
    if needs_normal {
        s.push_str("    vec3 normal = gl_NormalMatrix * gl_Normal;\n");
        // GL 2.1 §2.11.3: NORMALIZE wins over RESCALE_NORMAL.
        if k.normalize {
            s.push_str("    normal = normalize(normal);\n");
        } else if k.rescale_normal {
            s.push_str("    normal = normal * gl_NormalScale;\n");
        }
    }
    match &k.lighting {
        Some(l) => {
            s.push_str("    vec4 primary; vec4 secondary;\n");
            let (f_cm, b_cm) = l.color_material.map_or((false, false), |(f, b, _)| (f, b));
            let _ = writeln!(
                s,
                "    light(ecPos, normal, {}, primary, secondary);",
                if f_cm { "true" } else { "false" }
            );
            s.push_str("    gl_FrontColor = primary;\n");
            if l.separate_specular {
                s.push_str("    gl_FrontSecondaryColor = secondary;\n");
            } else {
                s.push_str("    gl_FrontSecondaryColor = vec4(0.0, 0.0, 0.0, 1.0);\n");
            }
            if l.two_side {
                let _ = writeln!(
                    s,
                    "    lightBack(ecPos, -normal, {}, primary, secondary);",
                    if b_cm { "true" } else { "false" }
                );
                s.push_str("    gl_BackColor = primary;\n");
                if l.separate_specular {
                    s.push_str("    gl_BackSecondaryColor = secondary;\n");
                } else {
                    s.push_str("    gl_BackSecondaryColor = vec4(0.0, 0.0, 0.0, 1.0);\n");
                }
            } else {
                s.push_str("    gl_BackColor = gl_FrontColor;\n    gl_BackSecondaryColor = gl_FrontSecondaryColor;\n");
            }
        }
        None => {
            s.push_str("    gl_FrontColor = gl_Color;\n    gl_BackColor = gl_Color;\n");
            s.push_str("    gl_FrontSecondaryColor = gl_SecondaryColor;\n    gl_BackSecondaryColor = gl_SecondaryColor;\n");
        }
    }
    for (i, tc) in k.tex_coords.iter().enumerate() {
        let Some(texgen_of) = tc else { continue };
        let _ = writeln!(s, "    vec4 tc{i} = gl_MultiTexCoord{i};");
        for (c, mode) in texgen_of.iter().enumerate() {
            let Some(mode) = mode else { continue };
            let comp = ["s", "t", "p", "q"][c];
            let plane = ["S", "T", "R", "Q"][c];
            let expr = match mode {
                TexGenMode::ObjectLinear => format!("dot(gl_Vertex, gl_ObjectPlane{plane}[{i}])"),
                TexGenMode::EyeLinear => format!("dot(ecPos, gl_EyePlane{plane}[{i}])"),
                // GL 2.1 §2.11.4: r = u − 2 n (n · u), m = 2 sqrt(rx² + ry² + (rz + 1)²).
                TexGenMode::SphereMap => {
                    let _ = writeln!(
                        s,
                        "    {{ vec3 u = normalize(ecPos.xyz); vec3 r = reflect(u, normal); \
                         float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0)); \
                         tc{i}.{comp} = r.{} / m + 0.5; }}",
                        ["x", "y"][c.min(1)]
                    );
                    continue;
                }
                TexGenMode::NormalMap => format!("normal.{}", ["x", "y", "z", "x"][c]),
                TexGenMode::ReflectionMap => {
                    format!(
                        "reflect(normalize(ecPos.xyz), normal).{}",
                        ["x", "y", "z", "x"][c]
                    )
                }
            };
            let _ = writeln!(s, "    tc{i}.{comp} = {expr};");
        }
        let _ = writeln!(s, "    gl_TexCoord[{i}] = gl_TextureMatrix[{i}] * tc{i};");
    }
    match k.fog {
        Some(true) => s.push_str("    gl_FogFragCoord = gl_FogCoord;\n"),
        // GL 2.1 §3.10 allows |z_e| for the eye distance; Mesa uses it too.
        Some(false) => s.push_str("    gl_FogFragCoord = abs(ecPos.z);\n"),
        None => {}
    }
    s.push_str("}\n");
    s
}

/// Writes `light(...)` (front) and `lightBack(...)` (back): the GL 2.1 §2.14.1 equation,
/// primary = e + a·as + Σ att·spot·(a·al + (n·VP) d·dl [+ f (n·h)^s s·sl]), alpha = diffuse alpha.
fn lighting_function(s: &mut String, l: &LightingKey) {
    for (fname, mat, lmp) in [
        ("light", "gl_FrontMaterial", "gl_FrontLightModelProduct"),
        ("lightBack", "gl_BackMaterial", "gl_BackLightModelProduct"),
    ] {
        if fname == "lightBack" && !l.two_side {
            continue;
        }
        let _ = writeln!(
            s,
            "void {fname}(vec4 ecPos, vec3 n, bool tracked, out vec4 primary, out vec4 secondary) {{"
        );
        let mode = l.color_material.map(|c| c.2);
        let pick = |comp: &str, m: ColorMaterialMode| -> String {
            let tracked = matches!(
                (m, comp),
                (ColorMaterialMode::AmbientAndDiffuse, "ambient" | "diffuse")
                    | (ColorMaterialMode::Ambient, "ambient")
                    | (ColorMaterialMode::Diffuse, "diffuse")
                    | (ColorMaterialMode::Specular, "specular")
                    | (ColorMaterialMode::Emission, "emission")
            );
            if tracked {
                format!("(tracked ? gl_Color : {mat}.{comp})")
            } else {
                format!("{mat}.{comp}")
            }
        };
        let comp = |c: &str| match mode {
            Some(m) => pick(c, m),
            None => format!("{mat}.{c}"),
        };
        let _ = writeln!(s, "    vec4 emission = {};", comp("emission"));
        let _ = writeln!(s, "    vec4 ambient = {};", comp("ambient"));
        let _ = writeln!(s, "    vec4 diffuse = {};", comp("diffuse"));
        let _ = writeln!(s, "    vec4 specular = {};", comp("specular"));
        if mode.is_some() {
            let _ = writeln!(
                s,
                "    vec3 sum = emission.rgb + ambient.rgb * gl_LightModel.ambient.rgb;"
            );
        } else {
            let _ = writeln!(s, "    vec3 sum = {lmp}.sceneColor.rgb;");
        }
        s.push_str("    vec3 spec = vec3(0.0);\n");
        s.push_str("    vec3 eye = ");
        s.push_str(if l.local_viewer {
            "-normalize(ecPos.xyz / ecPos.w);\n"
        } else {
            "vec3(0.0, 0.0, 1.0);\n"
        });
        for (i, lk) in l.lights.iter().enumerate() {
            let Some(lk) = lk else { continue };
            let ls = format!("gl_LightSource[{i}]");
            s.push_str("    {\n");
            if lk.positional {
                let _ = writeln!(
                    s,
                    "        vec3 d = {ls}.position.xyz / {ls}.position.w - ecPos.xyz / ecPos.w;"
                );
                s.push_str("        float dist = length(d);\n        vec3 VP = d / dist;\n");
                let _ = writeln!(
                    s,
                    "        float att = 1.0 / ({ls}.constantAttenuation + {ls}.linearAttenuation * dist + {ls}.quadraticAttenuation * dist * dist);"
                );
            } else {
                let _ = writeln!(s, "        vec3 VP = normalize({ls}.position.xyz);");
                s.push_str("        float att = 1.0;\n");
            }
            if lk.spot {
                let _ = writeln!(
                    s,
                    "        float sd = dot(-VP, normalize({ls}.spotDirection));"
                );
                let _ = writeln!(
                    s,
                    "        att *= sd >= {ls}.spotCosCutoff ? pow(max(sd, 0.0), {ls}.spotExponent) : 0.0;"
                );
            }
            s.push_str("        float nDotVP = max(dot(n, VP), 0.0);\n");
            s.push_str("        vec3 h = normalize(VP + eye);\n");
            s.push_str("        float nDotH = max(dot(n, h), 0.0);\n");
            // f = 0 when n · VP = 0; 0⁰ is taken as 1 (pow(0, 0) is undefined in GLSL).
            let _ = writeln!(
                s,
                "        float pf = nDotVP > 0.0 ? ({mat}.shininess > 0.0 ? pow(nDotH, {mat}.shininess) : 1.0) : 0.0;"
            );
            let _ = writeln!(
                s,
                "        sum += att * (ambient.rgb * {ls}.ambient.rgb + nDotVP * diffuse.rgb * {ls}.diffuse.rgb);"
            );
            let _ = writeln!(
                s,
                "        spec += att * pf * specular.rgb * {ls}.specular.rgb;"
            );
            s.push_str("    }\n");
        }
        if l.separate_specular {
            s.push_str("    primary = vec4(clamp(sum, 0.0, 1.0), clamp(diffuse.a, 0.0, 1.0));\n");
            s.push_str("    secondary = vec4(clamp(spec, 0.0, 1.0), 0.0);\n");
        } else {
            s.push_str(
                "    primary = vec4(clamp(sum + spec, 0.0, 1.0), clamp(diffuse.a, 0.0, 1.0));\n",
            );
            s.push_str("    secondary = vec4(0.0, 0.0, 0.0, 0.0);\n");
        }
        s.push_str("}\n");
    }
}
