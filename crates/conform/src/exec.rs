//! Runs a parsed [`ShaderTest`] on a fresh `vitrail_gl::Context`, as piglit's shader_runner
//! does (FORMAT.md §1.3–3.5): build the program, bind `[vertex data]`, run `[test]` commands.

use vitrail_gl::{self as gl, Context};

use crate::model::*;
use crate::probe;
use crate::{Executor, Status};

/// vitrail-gl does not expose GL_MAX_{VERTEX,FRAGMENT}_UNIFORM_COMPONENTS or
/// GL_MAX_VARYING_FLOATS yet; the runner answers `[require]` lines with llvmpipe's values (the
/// implementation the references come from). A test above vitrail's real capacity then fails
/// instead of skipping, which keeps the expectation list honest.
const MAX_UNIFORM_COMPONENTS: u32 = 16384;
const MAX_VARYING_FLOATS: u32 = 128;

/// The passthrough vertex shader of `[vertex shader passthrough]` (FORMAT.md §1.3).
const PASSTHROUGH_VS: &str =
    "attribute vec4 piglit_vertex;\nvoid main() { gl_Position = piglit_vertex; }\n";

/// Result of one execution test.
pub(crate) struct ExecResult {
    pub(crate) status: Status,
    pub(crate) message: String,
    /// RGBA8 rows top-down with width and height, for reports of failing tests.
    pub(crate) image: Option<(u32, u32, Vec<u8>)>,
}

fn skip(msg: String) -> ExecResult {
    ExecResult {
        status: Status::Skip,
        message: msg,
        image: None,
    }
}

/// Checks `[require]`; `Some(reason)` when a requirement is unmet.
pub(crate) fn unmet_requirement(t: &ShaderTest) -> Option<String> {
    for r in &t.requires {
        match r.item {
            Require::Glsl(v) if v > 110 => {
                return Some(format!("requires GLSL {}.{:02}", v / 100, v % 100));
            }
            Require::Gl(v) if v > 21 => return Some(format!("requires GL {}.{}", v / 10, v % 10)),
            Require::Limit { limit, op, value } => {
                let have = match limit {
                    Limit::MaxFragmentUniformComponents | Limit::MaxVertexUniformComponents => {
                        MAX_UNIFORM_COMPONENTS
                    }
                    Limit::MaxVaryingComponents => MAX_VARYING_FLOATS,
                };
                if !op.holds(have, value) {
                    return Some(format!(
                        "line {}: requires {} {} {value}, have {have}",
                        r.line,
                        limit.gl_name(),
                        op.symbol()
                    ));
                }
            }
            _ => {}
        }
    }
    None
}

struct Runner<'a> {
    ctx: Context,
    test: &'a ShaderTest,
    width: i32,
    height: i32,
    program: u32,
    linked: bool,
    link_log: String,
    clear_mask: u32,
    tolerance: [f32; 4],
    failures: Vec<String>,
    warned: bool,
    saw_link_error: bool,
}

pub(crate) fn run(test: &ShaderTest, executor: Executor) -> ExecResult {
    if let Some(why) = unmet_requirement(test) {
        return skip(why);
    }
    if !test.shaders.is_empty() && test.glsl_version().is_none() {
        return ExecResult {
            status: Status::Fail,
            message: "the test has GLSL shaders but no `GLSL >=` requirement".into(),
            image: None,
        };
    }
    let (w, h) = test.window_size();
    let mut ctx = Context::new(w, h);
    match executor {
        Executor::Interp => ctx.set_executor(gl::Executor::Interp),
        Executor::Jit => ctx.set_executor(gl::Executor::Jit),
    }
    // piglit runs on Mesa, whose default GLSL 1.10 compiler is strict.
    ctx.set_strict_glsl(true);
    let mut r = Runner {
        ctx,
        test,
        width: w as i32,
        height: h as i32,
        program: 0,
        linked: false,
        link_log: String::new(),
        clear_mask: 0,
        tolerance: [0.01; 4],
        failures: Vec::new(),
        warned: false,
        saw_link_error: false,
    };
    if let Err(e) = r.build_program() {
        return ExecResult {
            status: Status::Fail,
            message: e,
            image: None,
        };
    }
    let Some(commands) = &test.commands else {
        // FORMAT.md §1.3: a file with no [test] section passes if its shaders compile.
        return ExecResult {
            status: Status::Pass,
            message: String::new(),
            image: None,
        };
    };
    if r.linked
        && let Err(e) = r.bind_vertex_data()
    {
        r.failures.push(e);
    }
    for c in commands {
        if let Err(e) = r.command(&c.item) {
            r.failures.push(format!("line {}: {e}", c.line));
        }
    }
    if !r.linked && !r.saw_link_error && !test.shaders.is_empty() {
        r.failures.push(format!(
            "link failed and the test has no `link error`: {}",
            first_line(&r.link_log)
        ));
    }
    let fb = r.ctx.framebuffer();
    let image = Some((fb.width, fb.height, fb.to_rgba_top_down()));
    if !r.failures.is_empty() {
        let mut msg = r.failures[0].clone();
        if r.failures.len() > 1 {
            msg.push_str(&format!(" (and {} more failures)", r.failures.len() - 1));
        }
        ExecResult {
            status: Status::Fail,
            message: msg,
            image,
        }
    } else if r.warned {
        ExecResult {
            status: Status::Warn,
            message: "a `probe warn` mismatched".into(),
            image,
        }
    } else {
        ExecResult {
            status: Status::Pass,
            message: String::new(),
            image: None,
        }
    }
}

fn first_line(log: &str) -> &str {
    log.lines()
        .find(|l| l.contains("error"))
        .or_else(|| log.lines().next())
        .unwrap_or("(empty log)")
}

impl Runner<'_> {
    fn gl_error(&mut self, what: &str) -> Result<(), String> {
        let e = self.ctx.get_error();
        if e == gl::NO_ERROR {
            return Ok(());
        }
        let msg = self.ctx.last_error_message().unwrap_or("").to_string();
        Err(format!("{what}: GL error 0x{e:04X} {msg}"))
    }

    fn build_program(&mut self) -> Result<(), String> {
        if self.test.shaders.is_empty() {
            return Ok(());
        }
        let shaders = &self.test.shaders;
        let prog = self.ctx.create_program();
        for (i, s) in shaders.iter().enumerate() {
            let (ty, src) = match s.kind {
                ShaderKind::Vertex => (gl::VERTEX_SHADER, s.source.clone()),
                ShaderKind::VertexPassthrough => (gl::VERTEX_SHADER, PASSTHROUGH_VS.to_string()),
                ShaderKind::Fragment => (gl::FRAGMENT_SHADER, s.source.clone()),
            };
            // piglit prepends `#version <required>` unless `#version ` occurs from this section
            // to the end of the file (FORMAT.md §1.3).
            let has_version = shaders[i..].iter().any(|t| t.source.contains("#version "));
            let text = if has_version || s.kind == ShaderKind::VertexPassthrough {
                src
            } else {
                let v = self.test.glsl_version().unwrap_or(110);
                format!("#version {v}\n{src}")
            };
            let sh = self.ctx.create_shader(ty);
            self.ctx.shader_source(sh, &[&text], None);
            self.ctx.compile_shader(sh);
            if self.ctx.get_shader_iv(sh, gl::COMPILE_STATUS) == 0 {
                let log = self.ctx.get_shader_info_log(sh);
                let name = match s.kind {
                    ShaderKind::Fragment => "fragment shader",
                    _ => "vertex shader",
                };
                // The prepended #version shifts lines by one; name the file line instead.
                return Err(format!(
                    "{name} at line {} failed to compile: {}",
                    s.header_line,
                    first_line(&log)
                ));
            }
            self.ctx.attach_shader(prog, sh);
        }
        // shader_runner binds piglit's attribute names before every link (PIGLIT_ATTRIB_POS = 0,
        // PIGLIT_ATTRIB_TEX = 1); binding a name the program lacks is harmless in GL.
        self.ctx.bind_attrib_location(prog, 0, "piglit_vertex");
        self.ctx.bind_attrib_location(prog, 1, "piglit_texcoord");
        self.ctx.link_program(prog);
        self.gl_error("building the program")?;
        self.program = prog;
        self.linked = self.ctx.get_program_iv(prog, gl::LINK_STATUS) != 0;
        if self.linked {
            self.ctx.use_program(prog);
            self.gl_error("glUseProgram")?;
        } else {
            self.link_log = self.ctx.get_program_info_log(prog);
        }
        Ok(())
    }

    fn bind_vertex_data(&mut self) -> Result<(), String> {
        let Some(vd) = &self.test.vertex_data else {
            return Ok(());
        };
        let vd = &vd.item;
        let stride: u32 = vd.columns.iter().map(|c| c.components).sum();
        let flat: Vec<f32> = vd.rows.iter().flatten().copied().collect();
        let mut offset = 0usize;
        for col in &vd.columns {
            let loc = match col.location {
                Some(l) => l as i32,
                None => self.ctx.get_attrib_location(self.program, &col.name),
            };
            if loc < 0 {
                return Err(format!(
                    "vertex data column `{}` is not an active attribute",
                    col.name
                ));
            }
            let data: &[f32] = flat.get(offset..).unwrap_or(&[]);
            self.ctx.vertex_attrib_pointer(
                loc as u32,
                col.components as i32,
                gl::FLOAT,
                false,
                (stride * 4) as i32,
                data,
            );
            self.ctx.enable_vertex_attrib_array(loc as u32);
            self.gl_error(&format!("binding vertex data column `{}`", col.name))?;
            offset += col.components as usize;
        }
        Ok(())
    }

    fn need_program(&self, what: &str) -> Result<(), String> {
        if !self.test.shaders.is_empty() && !self.linked {
            return Err(format!(
                "{what} needs a linked program, but linking failed: {}",
                first_line(&self.link_log)
            ));
        }
        Ok(())
    }

    fn command(&mut self, c: &Command) -> Result<(), String> {
        match c {
            Command::ClearColor(v) => {
                self.ctx.clear_color(v[0], v[1], v[2], v[3]);
                self.clear_mask |= gl::COLOR_BUFFER_BIT;
            }
            Command::ClearDepth(d) => {
                self.ctx.clear_depth(*d);
                self.clear_mask |= gl::DEPTH_BUFFER_BIT;
            }
            Command::Clear => self.ctx.clear(self.clear_mask),
            Command::Color(v) => self.ctx.color_4f(v[0], v[1], v[2], v[3]),
            Command::Ortho(lrbt) => {
                let [l, r, b, t] =
                    lrbt.unwrap_or([0.0, self.width as f64, 0.0, self.height as f64]);
                self.set_projection(|ctx| ctx.ortho(l, r, b, t, -1.0, 1.0));
            }
            Command::Frustum(v) => {
                self.set_projection(|ctx| ctx.frustum(v[0], v[1], v[2], v[3], v[4], v[5]))
            }
            Command::DrawRect { space, rect, tex } => {
                self.need_program("draw rect")?;
                let [mut x, mut y, mut w, mut h] = *rect;
                if *space == RectSpace::Pixels {
                    let (ww, wh) = (self.width as f32, self.height as f32);
                    (x, y, w, h) = (
                        -1.0 + 2.0 * x / ww,
                        -1.0 + 2.0 * y / wh,
                        2.0 * w / ww,
                        2.0 * h / wh,
                    );
                }
                self.draw_rect([x, y, w, h], *tex);
            }
            Command::DrawArrays { mode, first, count } => {
                self.need_program("draw arrays")?;
                self.ctx.draw_arrays(prim_mode(*mode), *first, *count);
            }
            Command::Enable(cap, on) => {
                let e = match *cap {
                    Cap::DepthTest => gl::DEPTH_TEST,
                    Cap::VertexProgramTwoSide => gl::VERTEX_PROGRAM_TWO_SIDE,
                    Cap::ProgramPointSize => gl::VERTEX_PROGRAM_POINT_SIZE,
                    Cap::ClipPlane(i) if (i as usize) < MAX_CLIP_PLANES => gl::CLIP_PLANE0 + i,
                    Cap::ClipPlane(i) => {
                        return Err(format!(
                            "GL_CLIP_PLANE{i}: only {MAX_CLIP_PLANES} clip planes"
                        ));
                    }
                    Cap::DepthClamp => return Err("GL_DEPTH_CLAMP is not part of GL 2.1".into()),
                };
                if *on {
                    self.ctx.enable(e)
                } else {
                    self.ctx.disable(e)
                }
            }
            Command::ShadeFlat(flat) => {
                self.ctx
                    .shade_model(if *flat { gl::FLAT } else { gl::SMOOTH })
            }
            Command::ClipPlane { plane, equation } => {
                if *plane as usize >= MAX_CLIP_PLANES {
                    return Err(format!(
                        "clip plane {plane}: only {MAX_CLIP_PLANES} clip planes"
                    ));
                }
                self.ctx.clip_plane(gl::CLIP_PLANE0 + plane, equation);
            }
            Command::Hint => {}
            Command::Uniform { ty, name, values } => {
                self.need_program("uniform")?;
                self.set_uniform(*ty, name, values)?;
            }
            Command::Texture { unit, image } => {
                crate::textures::create(&mut self.ctx, *unit, image)
            }
            Command::TexParameter { target, param } => {
                let t = match target {
                    TexTarget::Tex1d => gl::TEXTURE_1D,
                    TexTarget::Tex2d => gl::TEXTURE_2D,
                    TexTarget::Tex3d => gl::TEXTURE_3D,
                };
                let (p, v) = match *param {
                    TexParam::CompareFunc(f) => (gl::TEXTURE_COMPARE_FUNC, compare_func(f)),
                    TexParam::DepthMode(m) => (
                        gl::DEPTH_TEXTURE_MODE,
                        match m {
                            DepthMode::Luminance => gl::LUMINANCE,
                            DepthMode::Intensity => gl::INTENSITY,
                            DepthMode::Alpha => gl::ALPHA,
                        },
                    ),
                };
                self.ctx.tex_parameter_i(t, p, v as i32);
            }
            Command::Probe(p) => {
                let (x, y, w, h) = probe::region(p.region, self.width, self.height)?;
                let pixels = self
                    .ctx
                    .read_pixels(x, y, w, h, gl::RGBA, gl::UNSIGNED_BYTE);
                self.gl_error("glReadPixels")?;
                if let Err(m) = probe::check(p, (x, y, w, h), &pixels, self.tolerance) {
                    if p.warn {
                        self.warned = true;
                    } else {
                        return Err(m);
                    }
                }
            }
            Command::ProbeDepth { x, y, depth } => {
                if !self.test.wants_depth_buffer() {
                    return Err("probe depth without `depthbuffer` in [require]".into());
                }
                let fb = self.ctx.framebuffer();
                let observed = u32::try_from(*x)
                    .ok()
                    .zip(u32::try_from(*y).ok())
                    .and_then(|(x, y)| fb.depth_at(x, y))
                    .ok_or_else(|| format!("probe depth at ({x},{y}) is outside the window"))?;
                // piglit_probe_pixel_depth: passes when |observed - expected| < 0.01.
                if (observed - depth).abs() >= 0.01 {
                    return Err(format!(
                        "probe depth at ({x},{y}): expected {depth}, observed {observed}"
                    ));
                }
            }
            Command::LinkError => {
                self.saw_link_error = true;
                if self.linked {
                    return Err("`link error` but the program linked".into());
                }
            }
            Command::LinkSuccess => {
                if !self.linked {
                    return Err(format!(
                        "`link success` but linking failed: {}",
                        first_line(&self.link_log)
                    ));
                }
            }
            Command::Tolerance(t) => self.tolerance = *t,
        }
        self.gl_error(&command_name(c))
    }

    fn set_projection(&mut self, f: impl FnOnce(&mut Context)) {
        self.ctx.matrix_mode(gl::PROJECTION);
        self.ctx.load_identity();
        f(&mut self.ctx);
        self.ctx.matrix_mode(gl::MODELVIEW);
        self.ctx.load_identity();
    }

    /// piglit_draw_rect(_tex): a 4-vertex strip from client arrays; positions go to
    /// `piglit_vertex` when the program has it, else to `gl_Vertex` (FORMAT.md §3).
    fn draw_rect(&mut self, [x, y, w, h]: [f32; 4], tex: Option<[f32; 4]>) {
        let pos = [
            x,
            y,
            0.0,
            1.0,
            x + w,
            y,
            0.0,
            1.0,
            x,
            y + h,
            0.0,
            1.0,
            x + w,
            y + h,
            0.0,
            1.0,
        ];
        let vloc = if self.linked {
            self.ctx.get_attrib_location(self.program, "piglit_vertex")
        } else {
            -1
        };
        if vloc >= 0 {
            self.ctx
                .vertex_attrib_pointer(vloc as u32, 4, gl::FLOAT, false, 0, &pos);
            self.ctx.enable_vertex_attrib_array(vloc as u32);
        } else {
            self.ctx.vertex_pointer(4, gl::FLOAT, 0, &pos);
            self.ctx.enable_client_state(gl::VERTEX_ARRAY);
        }
        let mut tloc = -1;
        if let Some([s, t, sw, th]) = tex {
            let tc = [
                s,
                t,
                0.0,
                1.0,
                s + sw,
                t,
                0.0,
                1.0,
                s,
                t + th,
                0.0,
                1.0,
                s + sw,
                t + th,
                0.0,
                1.0,
            ];
            tloc = if self.linked {
                self.ctx
                    .get_attrib_location(self.program, "piglit_texcoord")
            } else {
                -1
            };
            if tloc >= 0 {
                self.ctx
                    .vertex_attrib_pointer(tloc as u32, 4, gl::FLOAT, false, 0, &tc);
                self.ctx.enable_vertex_attrib_array(tloc as u32);
            } else {
                self.ctx.client_active_texture(gl::TEXTURE0);
                self.ctx.tex_coord_pointer(4, gl::FLOAT, 0, &tc);
                self.ctx.enable_client_state(gl::TEXTURE_COORD_ARRAY);
            }
        }
        self.ctx.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
        if vloc >= 0 {
            self.ctx.disable_vertex_attrib_array(vloc as u32);
        } else {
            self.ctx.disable_client_state(gl::VERTEX_ARRAY);
        }
        if tex.is_some() {
            if tloc >= 0 {
                self.ctx.disable_vertex_attrib_array(tloc as u32);
            } else {
                self.ctx.disable_client_state(gl::TEXTURE_COORD_ARRAY);
            }
        }
    }

    fn set_uniform(
        &mut self,
        ty: UniformType,
        name: &str,
        values: &UniformValues,
    ) -> Result<(), String> {
        let loc = self.ctx.get_uniform_location(self.program, name);
        if loc < 0 {
            return Err(format!("uniform `{name}` not found in the program"));
        }
        match (ty, values) {
            (UniformType::Float(n), UniformValues::Floats(v)) => match n {
                1 => self.ctx.uniform_1fv(loc, 1, v),
                2 => self.ctx.uniform_2fv(loc, 1, v),
                3 => self.ctx.uniform_3fv(loc, 1, v),
                _ => self.ctx.uniform_4fv(loc, 1, v),
            },
            (UniformType::Int(n), UniformValues::Ints(v)) => match n {
                1 => self.ctx.uniform_1iv(loc, 1, v),
                2 => self.ctx.uniform_2iv(loc, 1, v),
                3 => self.ctx.uniform_3iv(loc, 1, v),
                _ => self.ctx.uniform_4iv(loc, 1, v),
            },
            (UniformType::Mat(c, r), UniformValues::Floats(v)) if c == r => match c {
                2 => self.ctx.uniform_matrix_2fv(loc, 1, false, v),
                3 => self.ctx.uniform_matrix_3fv(loc, 1, false, v),
                _ => self.ctx.uniform_matrix_4fv(loc, 1, false, v),
            },
            (UniformType::Mat(c, r), _) => {
                return Err(format!(
                    "uniform mat{c}x{r}: vitrail-gl has no glUniformMatrix{c}x{r}fv"
                ));
            }
            _ => return Err(format!("uniform `{name}`: values do not match the type")),
        }
        Ok(())
    }
}

/// vitrail-gl's GL_MAX_CLIP_PLANES (the GL 2.1 minimum, kernel `state::MAX_CLIP_PLANES`).
const MAX_CLIP_PLANES: usize = 6;

fn command_name(c: &Command) -> String {
    let s = format!("{c:?}");
    s.split(['(', ' ', '{'])
        .next()
        .unwrap_or("command")
        .to_string()
}

fn prim_mode(m: PrimMode) -> u32 {
    match m {
        PrimMode::Points => gl::POINTS,
        PrimMode::Lines => gl::LINES,
        PrimMode::LineLoop => gl::LINE_LOOP,
        PrimMode::LineStrip => gl::LINE_STRIP,
        PrimMode::Triangles => gl::TRIANGLES,
        PrimMode::TriangleStrip => gl::TRIANGLE_STRIP,
        PrimMode::TriangleFan => gl::TRIANGLE_FAN,
        PrimMode::Quads => gl::QUADS,
        PrimMode::QuadStrip => gl::QUAD_STRIP,
        PrimMode::Polygon => gl::POLYGON,
    }
}

pub(crate) fn compare_func(f: CompareFunc) -> u32 {
    match f {
        CompareFunc::Never => gl::NEVER,
        CompareFunc::Less => gl::LESS,
        CompareFunc::Equal => gl::EQUAL,
        CompareFunc::Lequal => gl::LEQUAL,
        CompareFunc::Greater => gl::GREATER,
        CompareFunc::Notequal => gl::NOTEQUAL,
        CompareFunc::Gequal => gl::GEQUAL,
        CompareFunc::Always => gl::ALWAYS,
    }
}
