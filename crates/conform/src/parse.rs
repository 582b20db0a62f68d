//! `.shader_test` text → [`ShaderTest`], following piglit's shader_runner as FORMAT.md §1–3
//! describes it. Every error names its line; the caller adds the file name.

use crate::model::*;

/// A parse error at a 1-based line of the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    pub line: u32,
    pub message: String,
}

impl std::fmt::Display for ParseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

type PResult<T> = Result<T, String>;

fn err<T>(line: u32, message: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError {
        line,
        message: message.into(),
    })
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Section {
    Comment,
    Require,
    Shader(ShaderKind),
    VertexData,
    Test,
}

/// Parses a whole `.shader_test` file.
pub fn parse_shader_test(text: &str) -> Result<ShaderTest, ParseError> {
    let mut t = ShaderTest::default();
    let mut section = Section::Comment;
    let mut header_line = 0u32;
    let mut body: Vec<(u32, &str)> = Vec::new();
    let lines: Vec<&str> = text.lines().collect();
    for (i, raw) in lines.iter().enumerate() {
        let line_no = i as u32 + 1;
        // FORMAT.md §1.1: a section header needs `[` as the very first character; everything
        // after the `[test]` header is commands (a `[` line there is an unknown command).
        if raw.starts_with('[') && section != Section::Test {
            finish(&mut t, section, header_line, &body)?;
            body.clear();
            let Some(end) = raw.find(']') else {
                return err(line_no, format!("unterminated section header `{raw}`"));
            };
            section = match &raw[1..end] {
                "require" => Section::Require,
                "vertex shader" => Section::Shader(ShaderKind::Vertex),
                "vertex shader passthrough" => Section::Shader(ShaderKind::VertexPassthrough),
                "fragment shader" => Section::Shader(ShaderKind::Fragment),
                "vertex data" => Section::VertexData,
                "test" => Section::Test,
                other => return err(line_no, format!("unknown section `[{other}]`")),
            };
            header_line = line_no;
            continue;
        }
        body.push((line_no, raw));
    }
    finish(&mut t, section, header_line, &body)?;
    Ok(t)
}

fn finish(
    t: &mut ShaderTest,
    section: Section,
    header_line: u32,
    body: &[(u32, &str)],
) -> Result<(), ParseError> {
    match section {
        Section::Comment => {}
        Section::Require => {
            for &(line, text) in body {
                if let Some(r) = parse_require(text).map_err(|m| ParseError { line, message: m })? {
                    t.requires.push(Located { line, item: r });
                }
            }
        }
        Section::Shader(kind) => {
            let mut source = String::new();
            for (_, l) in body {
                source.push_str(l);
                source.push('\n');
            }
            t.shaders.push(ShaderSection {
                kind,
                header_line,
                source,
            });
        }
        Section::VertexData => {
            let vd = parse_vertex_data(body)?;
            t.vertex_data = Some(Located {
                line: header_line,
                item: vd,
            });
        }
        Section::Test => {
            let mut cmds = Vec::new();
            for &(line, text) in body {
                let s = text.trim();
                if s.is_empty() || s.starts_with('#') {
                    continue;
                }
                let item = parse_command(s).map_err(|m| ParseError { line, message: m })?;
                cmds.push(Located { line, item });
            }
            t.commands = Some(cmds);
        }
    }
    Ok(())
}

/// A `[require]` line; `Ok(None)` for the free text piglit ignores (FORMAT.md §1.2).
fn parse_require(text: &str) -> PResult<Option<Require>> {
    let w: Vec<&str> = text.split_whitespace().collect();
    let version = |v: &str, scale: u32| -> PResult<u32> {
        let (maj, min) = v
            .split_once('.')
            .ok_or_else(|| format!("bad version `{v}`"))?;
        let maj: u32 = maj.parse().map_err(|_| format!("bad version `{v}`"))?;
        let min: u32 = min.parse().map_err(|_| format!("bad version `{v}`"))?;
        Ok(maj * scale + min)
    };
    let op = |o: &str| -> Option<CmpOp> {
        Some(match o {
            ">=" => CmpOp::Ge,
            ">" => CmpOp::Gt,
            "<=" => CmpOp::Le,
            "<" => CmpOp::Lt,
            "==" => CmpOp::Eq,
            _ => return None,
        })
    };
    Ok(Some(match w.as_slice() {
        ["GLSL", o, v, ..] => {
            if *o != ">=" {
                return Err(format!("only `GLSL >=` is supported, found `GLSL {o}`"));
            }
            Require::Glsl(version(v, 100)?)
        }
        ["GL", o, v, ..] => {
            if *o != ">=" {
                return Err(format!("only `GL >=` is supported, found `GL {o}`"));
            }
            Require::Gl(version(v, 10)?)
        }
        ["SIZE", w, h, ..] => Require::Size {
            width: parse_u32(w)?,
            height: parse_u32(h)?,
        },
        ["depthbuffer", ..] => Require::DepthBuffer,
        ["rlimit", n, ..] => Require::Rlimit(parse_int(n)? as u64),
        [name, o, v, ..] if name.starts_with("GL_MAX_") => {
            let limit = match *name {
                "GL_MAX_FRAGMENT_UNIFORM_COMPONENTS" => Limit::MaxFragmentUniformComponents,
                "GL_MAX_VERTEX_UNIFORM_COMPONENTS" => Limit::MaxVertexUniformComponents,
                "GL_MAX_VARYING_COMPONENTS" | "GL_MAX_VARYING_FLOATS" => {
                    Limit::MaxVaryingComponents
                }
                other => return Err(format!("unknown limit `{other}`")),
            };
            let op = op(o).ok_or_else(|| format!("bad comparison `{o}`"))?;
            Require::Limit {
                limit,
                op,
                value: parse_u32(v)?,
            }
        }
        _ => return Ok(None),
    }))
}

fn parse_vertex_data(body: &[(u32, &str)]) -> Result<VertexData, ParseError> {
    let mut columns: Option<Vec<Column>> = None;
    let mut rows = Vec::new();
    for &(line, raw) in body {
        let text = raw.split('#').next().unwrap_or("").trim();
        if text.is_empty() {
            continue;
        }
        match &columns {
            None => {
                let mut cols = Vec::new();
                for h in text.split_whitespace() {
                    cols.push(parse_column(h).map_err(|m| ParseError { line, message: m })?);
                }
                columns = Some(cols);
            }
            Some(cols) => {
                let want: u32 = cols.iter().map(|c| c.components).sum();
                let mut row = Vec::new();
                for tok in text.split_whitespace() {
                    row.push(parse_float(tok).map_err(|m| ParseError { line, message: m })?);
                }
                if row.len() != want as usize {
                    return err(
                        line,
                        format!(
                            "vertex data row has {} values, the header needs {want}",
                            row.len()
                        ),
                    );
                }
                rows.push(row);
            }
        }
    }
    Ok(VertexData {
        columns: columns.unwrap_or_default(),
        rows,
    })
}

fn parse_column(h: &str) -> PResult<Column> {
    let parts: Vec<&str> = h.split('/').collect();
    let [name, ty, n, ..] = parts.as_slice() else {
        return Err(format!("vertex data column `{h}` is not NAME/TYPE/N"));
    };
    if *ty != "float" {
        return Err(format!(
            "vertex data column `{h}`: only type `float` is supported"
        ));
    }
    let components = match *n {
        "1" | "float" => 1,
        "2" | "vec2" => 2,
        "3" | "vec3" => 3,
        "4" | "vec4" => 4,
        other => {
            return Err(format!(
                "vertex data column `{h}`: unsupported component count `{other}`"
            ));
        }
    };
    let location = if name.bytes().all(|b| b.is_ascii_digit()) {
        name.parse().ok()
    } else {
        None
    };
    Ok(Column {
        name: name.to_string(),
        location,
        components,
    })
}

/// C `strtod` on a whole token, plus piglit's `0x` = raw IEEE-754 bits (FORMAT.md §1.5).
pub(crate) fn parse_float(tok: &str) -> PResult<f32> {
    let t = tok.trim();
    if let Some(hex) = t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
        return u32::from_str_radix(hex, 16)
            .map(f32::from_bits)
            .map_err(|_| format!("bad float `{tok}`"));
    }
    if let Ok(v) = t.parse::<f32>() {
        return Ok(v);
    }
    // strtod reads the longest valid prefix (`1.0f`, `2.`): emulate by trimming the tail.
    let mut end = t.len();
    while end > 0 {
        end -= 1;
        if let Ok(v) = t[..end].parse::<f32>() {
            return Ok(v);
        }
    }
    Err(format!("bad number `{tok}`"))
}

/// C `strtol` with base 0: `0x` hex, leading `0` octal, optional sign (FORMAT.md §1.5).
pub(crate) fn parse_int(tok: &str) -> PResult<i64> {
    let t = tok.trim();
    let (neg, body) = match t.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let v = if let Some(h) = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X")) {
        i64::from_str_radix(h, 16)
    } else if body.len() > 1 && body.starts_with('0') {
        i64::from_str_radix(&body[1..], 8)
    } else {
        body.parse::<i64>()
    }
    .map_err(|_| format!("bad integer `{tok}`"))?;
    Ok(if neg { -v } else { v })
}

fn parse_u32(tok: &str) -> PResult<u32> {
    let v = parse_int(tok)?;
    u32::try_from(v).map_err(|_| format!("`{tok}` is not a non-negative 32-bit integer"))
}

/// Numbers of a command's argument text: parentheses and commas are separators.
fn numbers(args: &str) -> Vec<&str> {
    args.split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',')
        .filter(|s| !s.is_empty())
        .collect()
}

/// Exactly the first `n` numbers; the rest of the line is ignored (FORMAT.md §1.5).
fn floats<const N: usize>(cmd: &str, args: &str) -> PResult<[f32; N]> {
    let toks = numbers(args);
    if toks.len() < N {
        return Err(format!("`{cmd}` needs {N} numbers, found {}", toks.len()));
    }
    let mut out = [0f32; N];
    for (o, t) in out.iter_mut().zip(&toks) {
        *o = parse_float(t)?;
    }
    Ok(out)
}

fn doubles<const N: usize>(cmd: &str, args: &str) -> PResult<[f64; N]> {
    let toks = numbers(args);
    if toks.len() < N {
        return Err(format!("`{cmd}` needs {N} numbers, found {}", toks.len()));
    }
    let mut out = [0f64; N];
    for (o, t) in out.iter_mut().zip(&toks) {
        // Matrices are built in double like piglit's piglit_ortho_matrix; strtod precision.
        *o = t
            .parse::<f64>()
            .or_else(|_| parse_float(t).map(f64::from))?;
    }
    Ok(out)
}

/// One `[test]` line, trimmed, non-empty, not a comment.
pub(crate) fn parse_command(s: &str) -> PResult<Command> {
    let pre = |p: &str| {
        s.strip_prefix(p)
            .filter(|r| r.is_empty() || r.starts_with(char::is_whitespace))
    };
    if let Some(a) = pre("clear color") {
        return Ok(Command::ClearColor(floats::<4>("clear color", a)?));
    }
    if let Some(a) = pre("clear depth") {
        return Ok(Command::ClearDepth(doubles::<1>("clear depth", a)?[0]));
    }
    if s == "clear" {
        return Ok(Command::Clear);
    }
    if let Some(a) = pre("color") {
        return Ok(Command::Color(floats::<4>("color", a)?));
    }
    if let Some(a) = pre("ortho") {
        return Ok(Command::Ortho(if numbers(a).is_empty() {
            None
        } else {
            Some(doubles::<4>("ortho", a)?)
        }));
    }
    if let Some(a) = pre("frustum") {
        return Ok(Command::Frustum(doubles::<6>("frustum", a)?));
    }
    if let Some(a) = pre("draw rect") {
        let a = a.trim_start();
        if let Some(r) = a.strip_prefix("tex") {
            let v = floats::<8>("draw rect tex", r)?;
            return Ok(Command::DrawRect {
                space: RectSpace::Object,
                rect: [v[0], v[1], v[2], v[3]],
                tex: Some([v[4], v[5], v[6], v[7]]),
            });
        }
        if let Some(r) = a.strip_prefix("ortho") {
            return Ok(Command::DrawRect {
                space: RectSpace::Pixels,
                rect: floats::<4>("draw rect ortho", r)?,
                tex: None,
            });
        }
        return Ok(Command::DrawRect {
            space: RectSpace::Object,
            rect: floats::<4>("draw rect", a)?,
            tex: None,
        });
    }
    if let Some(a) = pre("draw arrays") {
        let w: Vec<&str> = a.split_whitespace().collect();
        let [mode, first, count, ..] = w.as_slice() else {
            return Err("`draw arrays` needs MODE first count".into());
        };
        let mode = prim_mode(mode).ok_or_else(|| format!("unknown primitive mode `{mode}`"))?;
        let first =
            i32::try_from(parse_int(first)?).map_err(|_| format!("`{first}` out of range"))?;
        let count =
            i32::try_from(parse_int(count)?).map_err(|_| format!("`{count}` out of range"))?;
        return Ok(Command::DrawArrays { mode, first, count });
    }
    for (word, on) in [("enable", true), ("disable", false)] {
        if let Some(a) = pre(word) {
            let name = a.trim();
            return Ok(Command::Enable(
                cap(name).ok_or_else(|| format!("unknown capability `{name}`"))?,
                on,
            ));
        }
    }
    if let Some(a) = pre("shade model") {
        return match a.trim() {
            "flat" => Ok(Command::ShadeFlat(true)),
            "smooth" => Ok(Command::ShadeFlat(false)),
            m => Err(format!("unknown shade model `{m}`")),
        };
    }
    if let Some(a) = pre("clip plane") {
        let toks = numbers(a);
        let Some(first) = toks.first() else {
            return Err("`clip plane` needs i a b c d".into());
        };
        let plane = parse_u32(first)?;
        let eq = doubles::<4>("clip plane", &toks[1..].join(" "))?;
        return Ok(Command::ClipPlane {
            plane,
            equation: eq,
        });
    }
    if pre("hint").is_some() {
        return Ok(Command::Hint);
    }
    if let Some(a) = pre("uniform") {
        return parse_uniform(a);
    }
    if let Some(a) = pre("texture") {
        return parse_texture(a.trim());
    }
    if let Some(a) = pre("texparameter") {
        return parse_texparameter(a);
    }
    if let Some(a) = pre("tolerance") {
        return Ok(Command::Tolerance(floats::<4>("tolerance", a)?));
    }
    if s == "link error" {
        return Ok(Command::LinkError);
    }
    if s == "link success" {
        return Ok(Command::LinkSuccess);
    }
    if let Some(a) = pre("probe depth") {
        let v = floats::<3>("probe depth", a)?;
        return Ok(Command::ProbeDepth {
            x: v[0] as i32,
            y: v[1] as i32,
            depth: v[2],
        });
    }
    parse_probe(s).unwrap_or_else(|| Err(format!("unknown command `{s}`")))
}

fn parse_probe(s: &str) -> Option<PResult<Command>> {
    let (relative, rest) = match s.strip_prefix("relative ") {
        Some(r) => (true, r.trim_start()),
        None => (false, s),
    };
    let rest = rest.strip_prefix("probe ")?.trim_start();
    let (warn, rest) = match rest.strip_prefix("warn ") {
        Some(r) => (true, r.trim_start()),
        None => (false, rest),
    };
    let (all, rest) = match rest.strip_prefix("all ") {
        Some(r) => (true, r.trim_start()),
        None => (false, rest),
    };
    let (rect, rest) = match rest.strip_prefix("rect ") {
        Some(r) => (true, r.trim_start()),
        None => (false, rest),
    };
    let (channels, args) = if let Some(a) = rest.strip_prefix("rgba") {
        (Channels::Rgba, a)
    } else if let Some(a) = rest.strip_prefix("rgb") {
        (Channels::Rgb, a)
    } else {
        return None;
    };
    let nc = channels.count();
    let npos = if all {
        0
    } else if rect {
        4
    } else {
        2
    };
    if relative && (all || rect) {
        return None;
    }
    let cmd = || -> PResult<Command> {
        let toks = numbers(args);
        if toks.len() < npos + nc {
            return Err(format!(
                "`{s}` needs {} numbers, found {}",
                npos + nc,
                toks.len()
            ));
        }
        let mut v = Vec::with_capacity(npos + nc);
        for t in &toks[..npos + nc] {
            v.push(parse_float(t)?);
        }
        let mut expected = [0f32; 4];
        expected[..nc].copy_from_slice(&v[npos..]);
        // piglit reads pixel positions with atoi/int() truncation.
        let region = if all {
            ProbeRegion::All
        } else if rect {
            ProbeRegion::Rect {
                x: v[0] as i32,
                y: v[1] as i32,
                w: v[2] as i32,
                h: v[3] as i32,
            }
        } else if relative {
            ProbeRegion::Relative { fx: v[0], fy: v[1] }
        } else {
            ProbeRegion::Pixel {
                x: v[0] as i32,
                y: v[1] as i32,
            }
        };
        Ok(Command::Probe(ColorProbe {
            region,
            channels,
            expected,
            warn,
        }))
    };
    Some(cmd())
}

fn parse_uniform(a: &str) -> PResult<Command> {
    let mut w = a.split_whitespace();
    let (Some(ty), Some(name)) = (w.next(), w.next()) else {
        return Err("`uniform` needs TYPE NAME values".into());
    };
    let uty = uniform_type(ty).ok_or_else(|| format!("unsupported uniform type `{ty}`"))?;
    let rest: Vec<&str> = w.collect();
    let rest = numbers(&rest.join(" "))
        .into_iter()
        .map(str::to_string)
        .collect::<Vec<_>>();
    let n = uty.count();
    if rest.is_empty() {
        return Err(format!("`uniform {ty} {name}` has no values"));
    }
    // piglit's parse_floats/parse_ints stop at the end of the line and upload the array
    // anyway (glsl-vs-deadcode-2 gives a vec4 three values, the fourth unused): missing
    // trailing values read as 0 here.
    let mut rest = rest;
    rest.resize(n.max(rest.len()), "0".to_string());
    let values = match uty {
        UniformType::Int(_) => {
            let mut v = Vec::with_capacity(n);
            for t in &rest[..n] {
                let x = parse_int(t)?;
                // `uint` values above i32::MAX keep their bits, as glUniform1ui would.
                v.push(x as i32);
            }
            UniformValues::Ints(v)
        }
        _ => UniformValues::Floats(
            rest[..n]
                .iter()
                .map(|t| parse_float(t))
                .collect::<PResult<_>>()?,
        ),
    };
    Ok(Command::Uniform {
        ty: uty,
        name: name.to_string(),
        values,
    })
}

fn uniform_type(t: &str) -> Option<UniformType> {
    Some(match t {
        "float" => UniformType::Float(1),
        "vec2" => UniformType::Float(2),
        "vec3" => UniformType::Float(3),
        "vec4" => UniformType::Float(4),
        "int" | "uint" | "bool" => UniformType::Int(1),
        "ivec2" | "uvec2" | "bvec2" => UniformType::Int(2),
        "ivec3" | "uvec3" | "bvec3" => UniformType::Int(3),
        "ivec4" | "uvec4" | "bvec4" => UniformType::Int(4),
        _ => {
            let m = t.strip_prefix("mat")?;
            let (c, r) = match m.split_once('x') {
                Some((c, r)) => (c.parse().ok()?, r.parse().ok()?),
                None => {
                    let n: u32 = m.parse().ok()?;
                    (n, n)
                }
            };
            if !(2..=4).contains(&c) || !(2..=4).contains(&r) {
                return None;
            }
            UniformType::Mat(c, r)
        }
    })
}

fn parse_texture(a: &str) -> PResult<Command> {
    let (kind, rest) = a.split_once(char::is_whitespace).unwrap_or((a, ""));
    let toks = numbers(rest);
    let num = |i: usize| -> PResult<u32> {
        parse_u32(
            toks.get(i)
                .ok_or_else(|| format!("`texture {kind}` is missing argument {}", i + 1))?,
        )
    };
    let fl = |i: usize| -> PResult<f32> {
        parse_float(
            toks.get(i)
                .ok_or_else(|| format!("`texture {kind}` is missing argument {}", i + 1))?,
        )
    };
    let (unit, image) = match kind {
        "rgbw" => match toks.first().copied() {
            Some("1D") => (num(1)?, TextureImage::Rgbw1d),
            Some("3D") => (num(1)?, TextureImage::Rgbw3d),
            _ => (
                num(0)?,
                TextureImage::Rgbw2d {
                    width: num(1)?,
                    height: num(2)?,
                },
            ),
        },
        "checkerboard" => {
            let c = |k: usize| -> PResult<[f32; 4]> {
                Ok([fl(k)?, fl(k + 1)?, fl(k + 2)?, fl(k + 3)?])
            };
            let image = TextureImage::Checkerboard {
                level: num(1)?,
                width: num(2)?,
                height: num(3)?,
                color1: c(4)?,
                color2: c(8)?,
            };
            (num(0)?, image)
        }
        "shadow2D" => (
            num(0)?,
            TextureImage::Shadow2d {
                width: num(1)?,
                height: num(2)?,
            },
        ),
        "shadow1D" => (num(0)?, TextureImage::Shadow1d { width: num(1)? }),
        other => return Err(format!("unsupported texture kind `{other}`")),
    };
    Ok(Command::Texture { unit, image })
}

fn parse_texparameter(a: &str) -> PResult<Command> {
    let w: Vec<&str> = a.split_whitespace().collect();
    let [target, param, value, ..] = w.as_slice() else {
        return Err("`texparameter` needs TARGET PARAM VALUE".into());
    };
    let target = match *target {
        "1D" => TexTarget::Tex1d,
        "2D" => TexTarget::Tex2d,
        "3D" => TexTarget::Tex3d,
        t => return Err(format!("unsupported texparameter target `{t}`")),
    };
    let param = match *param {
        "compare_func" => TexParam::CompareFunc(match *value {
            "never" => CompareFunc::Never,
            "less" => CompareFunc::Less,
            "equal" => CompareFunc::Equal,
            "lequal" => CompareFunc::Lequal,
            "greater" => CompareFunc::Greater,
            "notequal" => CompareFunc::Notequal,
            "gequal" => CompareFunc::Gequal,
            "always" => CompareFunc::Always,
            v => return Err(format!("unknown compare_func `{v}`")),
        }),
        "depth_mode" => TexParam::DepthMode(match *value {
            "luminance" => DepthMode::Luminance,
            "intensity" => DepthMode::Intensity,
            "alpha" => DepthMode::Alpha,
            v => return Err(format!("unknown depth_mode `{v}`")),
        }),
        p => return Err(format!("unsupported texparameter `{p}`")),
    };
    Ok(Command::TexParameter { target, param })
}

fn prim_mode(s: &str) -> Option<PrimMode> {
    Some(match s {
        "GL_POINTS" => PrimMode::Points,
        "GL_LINES" => PrimMode::Lines,
        "GL_LINE_LOOP" => PrimMode::LineLoop,
        "GL_LINE_STRIP" => PrimMode::LineStrip,
        "GL_TRIANGLES" => PrimMode::Triangles,
        "GL_TRIANGLE_STRIP" => PrimMode::TriangleStrip,
        "GL_TRIANGLE_FAN" => PrimMode::TriangleFan,
        "GL_QUADS" => PrimMode::Quads,
        "GL_QUAD_STRIP" => PrimMode::QuadStrip,
        "GL_POLYGON" => PrimMode::Polygon,
        _ => return None,
    })
}

fn cap(s: &str) -> Option<Cap> {
    Some(match s {
        "GL_DEPTH_TEST" => Cap::DepthTest,
        "GL_VERTEX_PROGRAM_TWO_SIDE" => Cap::VertexProgramTwoSide,
        "GL_PROGRAM_POINT_SIZE" | "GL_VERTEX_PROGRAM_POINT_SIZE" => Cap::ProgramPointSize,
        "GL_DEPTH_CLAMP" => Cap::DepthClamp,
        _ => Cap::ClipPlane(
            s.strip_prefix("GL_CLIP_PLANE")?
                .parse()
                .ok()
                .filter(|i: &u32| *i < 8)?,
        ),
    })
}
