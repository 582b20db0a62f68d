//! Shadertoy and glslViewer conventions for a lone fragment shader: `mainImage` wrapped into a
//! `main`, Shadertoy's implicit uniforms declared, and the well-known per-frame uniforms fed
//! when a program declares them.

/// Shadertoy's implicit uniforms (shadertoy.com/howto), declared for a `mainImage` shader that
/// uses them without declaring them.
const IMPLICIT: &[(&str, &str)] = &[
    ("iResolution", "vec3"),
    ("iTime", "float"),
    ("iTimeDelta", "float"),
    ("iFrame", "int"),
    ("iFrameRate", "float"),
    ("iMouse", "vec4"),
    ("iDate", "vec4"),
    ("iChannel0", "sampler2D"),
    ("iChannel1", "sampler2D"),
    ("iChannel2", "sampler2D"),
    ("iChannel3", "sampler2D"),
];

/// Identifiers of `text` outside comments, in order.
fn words(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else if b[i].is_ascii_alphabetic() || b[i] == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(&text[s..i]);
        } else {
            i += 1;
        }
    }
    out
}

/// Whether the shader defines `mainImage` and no `main`.
pub fn is_shadertoy(text: &str) -> bool {
    let w = words(text);
    w.contains(&"mainImage") && !w.contains(&"main")
}

/// Wraps a Shadertoy shader; returns other shaders unchanged. The added declarations go at the
/// start of the first line that is not a preprocessor directive and the `main` at the end, so
/// every line of the user's text keeps its number (only that line's columns shift).
pub fn wrap(text: &str) -> String {
    if !is_shadertoy(text) {
        return text.to_owned();
    }
    let w = words(text);
    let mut decls = String::new();
    for (name, ty) in IMPLICIT {
        // Declared by the user: a type word precedes the name somewhere as `uniform T name`.
        let declared = w.windows(3).any(|x| x[0] == "uniform" && x[2] == *name);
        if w.contains(name) && !declared {
            decls.push_str(&format!("uniform {ty} {name}; "));
        }
    }
    let mut out = String::with_capacity(text.len() + decls.len() + 200);
    let mut inserted = false;
    for line in text.split_inclusive('\n') {
        if !inserted && !line.trim_start().starts_with('#') {
            out.push_str(&decls);
            inserted = true;
        }
        out.push_str(line);
    }
    if !inserted {
        out.push('\n');
        out.push_str(&decls);
    }
    if !out.ends_with('\n') {
        out.push('\n');
    }
    // Shadertoy ignores alpha: the canvas is opaque.
    out.push_str(
        "void main() { vec4 c = vec4(0.0, 0.0, 0.0, 1.0); mainImage(c, gl_FragCoord.xy); gl_FragColor = vec4(c.rgb, 1.0); }\n",
    );
    out
}

/// One frame's clock.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTime {
    /// Seconds since the start of the animation.
    pub time: f32,
    pub frame: u32,
    /// Seconds per frame (1 / fps).
    pub delta: f32,
}

impl FrameTime {
    pub fn still() -> Self {
        FrameTime {
            time: 0.0,
            frame: 0,
            delta: 1.0 / 24.0,
        }
    }

    pub fn nth(frame: u32, fps: f32) -> Self {
        FrameTime {
            time: frame as f32 / fps,
            frame,
            delta: 1.0 / fps,
        }
    }
}

/// Values of the well-known per-frame uniforms, as TOML values typed later by the declaration
/// (a `vec2 u_resolution` takes the first two components of a 3-component value, see
/// [`fit`]). `time_names` are the scene's `[animation] time_uniforms`.
pub fn auto_uniforms(
    size: [u32; 2],
    t: FrameTime,
    time_names: &[String],
) -> Vec<(String, Vec<f64>)> {
    let (w, h) = (size[0] as f64, size[1] as f64);
    let mut v: Vec<(String, Vec<f64>)> = vec![
        ("u_resolution".into(), vec![w, h, 1.0]),
        ("iResolution".into(), vec![w, h, 1.0]),
        ("u_delta".into(), vec![t.delta as f64]),
        ("iTimeDelta".into(), vec![t.delta as f64]),
        ("iFrameRate".into(), vec![1.0 / t.delta as f64]),
        ("u_frame".into(), vec![t.frame as f64]),
        ("iFrame".into(), vec![t.frame as f64]),
        ("u_mouse".into(), vec![0.0; 4]),
        ("iMouse".into(), vec![0.0; 4]),
        ("iDate".into(), vec![0.0; 4]),
    ];
    for n in time_names {
        v.push((n.clone(), vec![t.time as f64]));
    }
    v
}

/// Cuts an automatic value to the declared number of components (`None` if it has fewer).
pub fn fit(values: &[f64], components: usize) -> Option<toml::Value> {
    if components > values.len() {
        return None;
    }
    let num = |x: f64| {
        if x.fract() == 0.0 && x.abs() < 1e15 {
            toml::Value::Integer(x as i64)
        } else {
            toml::Value::Float(x)
        }
    };
    Some(if components == 1 {
        num(values[0])
    } else {
        toml::Value::Array(values[..components].iter().map(|&x| num(x)).collect())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn main_image_is_wrapped_keeping_line_numbers() {
        let src = "#define K 2.0\n// colours\nvoid mainImage(out vec4 o, in vec2 p) {\n  o = vec4(p / iResolution.xy, sin(iTime), 1.0);\n}\n";
        let out = wrap(src);
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "#define K 2.0");
        assert_eq!(
            lines[1],
            "uniform vec3 iResolution; uniform float iTime; // colours"
        );
        assert_eq!(lines[2], "void mainImage(out vec4 o, in vec2 p) {");
        assert!(lines[5].starts_with("void main() {"));
        assert!(!out.contains("iMouse"), "only used names are declared");
    }

    #[test]
    fn shaders_with_main_are_untouched() {
        let src = "void main() { gl_FragColor = vec4(1.0); } // mainImage\n";
        assert_eq!(wrap(src), src);
        assert!(is_shadertoy(
            "/* void main() */ void mainImage(out vec4 o, in vec2 p) {}"
        ));
    }

    #[test]
    fn declared_uniforms_are_not_redeclared() {
        let out = wrap(
            "uniform float iTime;\nvoid mainImage(out vec4 o, in vec2 p) { o = vec4(iTime); }\n",
        );
        assert_eq!(out.matches("uniform float iTime").count(), 1);
    }
}
