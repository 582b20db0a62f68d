//! The loader: a [`Scene`] turned into the GL 2.1 calls a course C program makes — `init` once
//! (program, buffers, textures, typed uniforms), then `draw` per frame.

use std::collections::BTreeMap;

use crate::error::SceneError;
use crate::mesh::{DrawStyle, Mesh, Primitive};
use crate::model::{
    Arrays, BlendEquation, BlendFactor, Color, Cull, DepthFunc, LightDesc, MagFilter, MaterialDesc,
    MinFilter, PrimitiveMode, Projection, ShadeModel, Space, TexEnvMode, Transform, Wrap,
};
use crate::scene::Scene;
use crate::shadertoy::{FrameTime, auto_uniforms, fit};
use crate::target::{ElementSource, GlTarget, Pointer, ProgramInfo, ShaderError, glenum as gl};
use crate::uniforms::{UniformData, UniformDecl, UniformValue, find_declaration, typed_value};

/// Why a scene could not be drawn: the CLI exits 1 for shader errors, 2 for the rest.
#[derive(Clone, Debug)]
pub enum RenderError {
    Shader(ShaderError),
    Scene(SceneError),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::Shader(e) => f.write_str(e.rendered.trim_end()),
            RenderError::Scene(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for RenderError {}

impl From<SceneError> for RenderError {
    fn from(e: SceneError) -> Self {
        RenderError::Scene(e)
    }
}

/// GL objects of one object, created by [`init`].
#[derive(Clone, Debug)]
struct LoadedObject {
    /// Buffers for positions, normals, texcoords, colours, indices (0 = none / client arrays).
    buffers: [u32; 5],
    /// (unit, texture name).
    textures: Vec<(u32, u32)>,
    /// Uniforms to set before drawing it: (location, value), scene then object then CLI values.
    uniforms: Vec<(i32, UniformValue)>,
}

/// What [`init`] created.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub program: Option<ProgramInfo>,
    objects: Vec<LoadedObject>,
    /// Warnings (unknown uniform names, unused textures), already located.
    pub warnings: Vec<String>,
}

/// Renders one frame: [`init`] then [`draw`].
pub fn render(scene: &Scene, gl: &mut impl GlTarget, t: FrameTime) -> Result<Loaded, RenderError> {
    let loaded = init(scene, gl)?;
    draw(scene, &loaded, gl, t);
    Ok(loaded)
}

/// Builds the program, uploads meshes and textures, types every uniform value.
pub fn init(scene: &Scene, gl: &mut impl GlTarget) -> Result<Loaded, RenderError> {
    let program = match (&scene.vertex, &scene.fragment) {
        (None, None) => None,
        (v, f) => Some(
            gl.build_program(
                v.as_ref().map(|s| (s.name.as_str(), s.text.as_str())),
                f.as_ref().map(|s| (s.name.as_str(), s.text.as_str())),
            )
            .map_err(RenderError::Shader)?,
        ),
    };
    let mut warnings = Vec::new();
    let sources: Vec<(String, String)> = [&scene.vertex, &scene.fragment]
        .into_iter()
        .flatten()
        .map(|s| (s.name.clone(), s.text.clone()))
        .collect();
    let mut objects = Vec::new();
    for obj in &scene.objects {
        let buffers = match obj.desc.arrays {
            Arrays::Vbo => upload(gl, &obj.mesh),
            Arrays::Client => [0; 5],
        };
        let mut textures = Vec::new();
        for t in &obj.textures {
            let id = gl.gen_texture();
            gl.active_texture(gl::TEXTURE0 + t.unit);
            gl.bind_texture(gl::TEXTURE_2D, id);
            gl.tex_image_2d_rgba8(
                gl::TEXTURE_2D,
                t.image.width as i32,
                t.image.height as i32,
                &t.image.bytes(),
            );
            gl.tex_parameter_i(
                gl::TEXTURE_2D,
                gl::TEXTURE_MIN_FILTER,
                min_filter(t.desc.min_filter) as i32,
            );
            gl.tex_parameter_i(
                gl::TEXTURE_2D,
                gl::TEXTURE_MAG_FILTER,
                mag_filter(t.desc.mag_filter) as i32,
            );
            gl.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, wrap(t.desc.wrap) as i32);
            gl.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_T, wrap(t.desc.wrap) as i32);
            if t.desc.min_filter.uses_mipmaps() {
                gl.generate_mipmap(gl::TEXTURE_2D);
            }
            textures.push((t.unit, id));
        }
        gl.active_texture(gl::TEXTURE0);
        let uniforms = match &program {
            Some(p) => object_uniforms(scene, obj, p, gl, &sources, &mut warnings)?,
            None => {
                if !scene.desc.uniforms.is_empty() || !obj.desc.uniforms.is_empty() {
                    warnings.push("warning: uniforms given but no shaders: the fixed-function pipeline ignores them".into());
                }
                Vec::new()
            }
        };
        objects.push(LoadedObject {
            buffers,
            textures,
            uniforms,
        });
    }
    Ok(Loaded {
        program,
        objects,
        warnings,
    })
}

/// The uniform values for one object, in precedence order (later wins): top-level `[uniforms]`,
/// `[object.uniforms]`, sampler units of its textures, `--uniform`.
fn object_uniforms(
    scene: &Scene,
    obj: &crate::scene::SceneObject,
    p: &ProgramInfo,
    gl: &mut impl GlTarget,
    sources: &[(String, String)],
    warnings: &mut Vec<String>,
) -> Result<Vec<(i32, UniformValue)>, SceneError> {
    let decl_of = |name: &str| p.uniforms.iter().find(|u| u.name == name);
    let mut values: BTreeMap<String, UniformValue> = BTreeMap::new();
    for table in [&scene.desc.uniforms, &obj.desc.uniforms] {
        for (name, v) in table {
            let at = scene
                .location(v.span())
                .map(|l| format!("{l}: "))
                .unwrap_or_default();
            let Some(decl) = decl_of(name) else {
                warnings.push(format!(
                    "{at}warning: the program has no active uniform `{name}`; value ignored"
                ));
                continue;
            };
            let typed = typed_value(v.get_ref(), decl)
                .map_err(|m| declared_error(scene, v.span(), name, decl, sources, m))?;
            values.insert(name.clone(), typed);
        }
    }
    // Samplers: named ones take their entry's unit; unnamed entries take the program's
    // still-unset samplers in declaration order.
    let mut free_samplers = p
        .uniforms
        .iter()
        .filter(|u| matches!(u.ty, vitrail_glsl::GlslType::Sampler(_)));
    let named: Vec<&str> = obj
        .textures
        .iter()
        .filter_map(|t| t.desc.sampler.as_ref().map(|s| s.get_ref().as_str()))
        .collect();
    for t in &obj.textures {
        let name = match &t.desc.sampler {
            Some(s) => s.get_ref().clone(),
            None => match free_samplers.find(|u| !named.contains(&u.name.as_str())) {
                Some(u) => u.name.clone(),
                // A vertex shader alone: the fixed-function fragment stage reads the unit
                // through its texture environment (GL 2.1 §3.8.15), no sampler needed.
                None if scene.fragment.is_none() => continue,
                None => {
                    warnings.push(format!(
                        "warning: texture on unit {} has no sampler uniform to feed",
                        t.unit
                    ));
                    continue;
                }
            },
        };
        match decl_of(&name) {
            Some(d) if matches!(d.ty, vitrail_glsl::GlslType::Sampler(_)) => {
                values.insert(
                    name.clone(),
                    UniformValue {
                        name,
                        ty: d.ty,
                        count: 1,
                        data: UniformData::Int(vec![t.unit as i32]),
                    },
                );
            }
            Some(d) => {
                let span = t.desc.sampler.as_ref().map_or(0..0, |s| s.span());
                return Err(declared_error(
                    scene,
                    span,
                    &name,
                    d,
                    sources,
                    "a texture's `sampler` must name a sampler uniform".into(),
                ));
            }
            None => {
                let at = t
                    .desc
                    .sampler
                    .as_ref()
                    .and_then(|s| scene.location(s.span()))
                    .map(|l| format!("{l}: "))
                    .unwrap_or_default();
                warnings.push(format!(
                    "{at}warning: the program has no active sampler `{name}`"
                ));
            }
        }
    }
    for u in &scene.cli_uniforms {
        let Some(decl) = decl_of(&u.name) else {
            warnings.push(format!(
                "warning: --uniform {}: the program has no active uniform of that name",
                u.name
            ));
            continue;
        };
        let typed = typed_value(&u.value, decl).map_err(|m| {
            SceneError::new(format!("--uniform {}: {m}", u.name))
                .with_note(declared_note(decl, sources))
        })?;
        values.insert(u.name.clone(), typed);
    }
    Ok(values
        .into_values()
        .map(|v| (gl.get_uniform_location(p.id, &v.name), v))
        .collect())
}

fn declared_note(decl: &UniformDecl, sources: &[(String, String)]) -> String {
    let at = decl
        .declared_at
        .clone()
        .or_else(|| find_declaration(sources, &decl.name));
    match at {
        Some(at) => format!("the shader declares `{}` at {at}", decl.spelling()),
        None => format!("the shader declares `{}`", decl.spelling()),
    }
}

fn declared_error(
    scene: &Scene,
    span: std::ops::Range<usize>,
    name: &str,
    decl: &UniformDecl,
    sources: &[(String, String)],
    m: String,
) -> SceneError {
    scene
        .error_at(span, format!("wrong value for uniform `{name}`: {m}"))
        .with_note(declared_note(decl, sources))
}

/// glGenBuffers + glBufferData for each attribute the mesh has.
fn upload(gl: &mut impl GlTarget, m: &Mesh) -> [u32; 5] {
    let mut ids = [0; 5];
    let floats: [Vec<f32>; 4] = [
        m.positions.iter().flatten().copied().collect(),
        m.normals.iter().flatten().copied().collect(),
        m.texcoords.iter().flatten().copied().collect(),
        m.colors.iter().flatten().copied().collect(),
    ];
    for (k, data) in floats.iter().enumerate() {
        if !data.is_empty() {
            ids[k] = gl.gen_buffer();
            gl.bind_buffer(gl::ARRAY_BUFFER, ids[k]);
            gl.buffer_data(gl::ARRAY_BUFFER, &f32_bytes(data), gl::STATIC_DRAW);
        }
    }
    if m.draw == DrawStyle::Elements {
        ids[4] = gl.gen_buffer();
        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, ids[4]);
        gl.buffer_data(
            gl::ELEMENT_ARRAY_BUFFER,
            &m.indices
                .iter()
                .flat_map(|i| i.to_ne_bytes())
                .collect::<Vec<u8>>(),
            gl::STATIC_DRAW,
        );
        gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, 0);
    }
    gl.bind_buffer(gl::ARRAY_BUFFER, 0);
    ids
}

fn f32_bytes(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_ne_bytes()).collect()
}

/// Draws one frame with what [`init`] made.
pub fn draw(scene: &Scene, loaded: &Loaded, gl: &mut impl GlTarget, t: FrameTime) {
    let d = &scene.desc;
    let [w, h] = d.render.size;
    gl.viewport(0, 0, w as i32, h as i32);
    let c = d.render.clear_color.0;
    gl.clear_color(c[0], c[1], c[2], c[3]);
    // glClear honours the depth write mask (GL 2.1 §4.2.3): a scene's depth_mask = false
    // must not keep the next frame from clearing depth.
    gl.depth_mask(true);
    gl.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    set_cap(gl, gl::DEPTH_TEST, d.render.depth_test);
    set_cap(gl, gl::LIGHTING, d.render.lighting);
    match d.render.cull {
        Cull::None => gl.disable(gl::CULL_FACE),
        Cull::Back | Cull::Front => {
            gl.enable(gl::CULL_FACE);
            gl.cull_face(if d.render.cull == Cull::Back {
                gl::BACK
            } else {
                gl::FRONT
            });
        }
    }
    match d.render.blend {
        None => gl.disable(gl::BLEND),
        Some(b) => {
            gl.enable(gl::BLEND);
            gl.blend_func(blend_factor(b.src), blend_factor(b.dst));
            gl.blend_equation(blend_equation(b.equation));
        }
    }
    gl.depth_func(depth_func(d.render.depth_func));
    gl.depth_mask(d.render.depth_mask);
    gl.shade_model(match d.render.shade_model {
        ShadeModel::Flat => gl::FLAT,
        ShadeModel::Smooth => gl::SMOOTH,
    });
    // Fixed-function fragment processing (no fragment shader) textures only from the units
    // whose GL_TEXTURE_2D is enabled (GL 2.1 §3.8.15); a fragment shader ignores the enables.
    let ff_texturing = scene.fragment.is_none();

    // Projection (GL 2.1 §2.11.2; gluPerspective, aspect from the viewport).
    let cam = &d.camera;
    gl.matrix_mode(gl::PROJECTION);
    gl.load_identity();
    match cam.projection {
        Projection::Perspective => gl.perspective(
            cam.fovy as f64,
            w as f64 / h as f64,
            cam.near as f64,
            cam.far as f64,
        ),
        Projection::Ortho => {
            let o = cam.ortho.map(|v| v as f64);
            gl.ortho(o[0], o[1], o[2], o[3], o[4], o[5]);
        }
        Projection::Identity => {}
    }
    gl.matrix_mode(gl::MODELVIEW);
    gl.load_identity();

    // Lights: glLightfv transforms position and spot direction by the current modelview
    // (GL 2.1 §2.14.1), so eye-space lights go before gluLookAt and world-space ones after.
    for (i, l) in d.light.iter().enumerate() {
        if l.space == Space::Eye {
            set_light(gl, i as u32, l);
        }
    }
    if cam.projection != Projection::Identity {
        let f = |v: [f32; 3]| v.map(|x| x as f64);
        gl.look_at(f(cam.eye), f(cam.center), f(cam.up));
    }
    for (i, l) in d.light.iter().enumerate() {
        if l.space == Space::World {
            set_light(gl, i as u32, l);
        }
    }
    let lm = &d.light_model;
    gl.light_model_fv(gl::LIGHT_MODEL_AMBIENT, &lm.ambient.0);
    gl.light_model_fv(gl::LIGHT_MODEL_TWO_SIDE, &[lm.two_side as i32 as f32]);
    gl.light_model_fv(
        gl::LIGHT_MODEL_LOCAL_VIEWER,
        &[lm.local_viewer as i32 as f32],
    );

    let program = loaded.program.as_ref();
    gl.use_program(program.map_or(0, |p| p.id));

    // Per-frame uniforms the program declares and nothing else sets.
    let mut frame_values = Vec::new();
    if let Some(p) = program {
        for (name, vals) in auto_uniforms(d.render.size, t, &d.animation.time_uniforms) {
            if let Some(decl) = p
                .uniforms
                .iter()
                .find(|u| u.name == name && u.array_len.is_none())
                && let Some(v) = fit(&vals, decl.ty.components() as usize)
                && let Ok(typed) = typed_value(&v, decl)
            {
                frame_values.push((gl.get_uniform_location(p.id, &name), typed));
            }
        }
    }

    for (obj, lo) in scene.objects.iter().zip(&loaded.objects) {
        gl.push_matrix();
        if let Some([speed, x, y, z]) = obj.desc.spin {
            gl.rotate_f(t.time * speed, x, y, z);
        }
        for step in &obj.desc.transform {
            match *step {
                Transform::Translate([x, y, z]) => gl.translate_f(x, y, z),
                Transform::Rotate([a, x, y, z]) => gl.rotate_f(a, x, y, z),
                Transform::Scale([x, y, z]) => gl.scale_f(x, y, z),
            }
        }
        let front = obj.desc.material.clone().unwrap_or_default();
        match &obj.desc.back_material {
            None => set_material(gl, gl::FRONT_AND_BACK, &front),
            Some(back) => {
                set_material(gl, gl::FRONT, &front);
                set_material(gl, gl::BACK, back);
            }
        }
        let Color(col) = obj.desc.color.unwrap_or(Color([1.0; 4]));
        gl.color_4f(col[0], col[1], col[2], col[3]);
        for (&(unit, id), t) in lo.textures.iter().zip(&obj.textures) {
            gl.active_texture(gl::TEXTURE0 + unit);
            gl.bind_texture(gl::TEXTURE_2D, id);
            if ff_texturing {
                gl.enable(gl::TEXTURE_2D);
                gl.tex_env_i(
                    gl::TEXTURE_ENV,
                    gl::TEXTURE_ENV_MODE,
                    tex_env_mode(t.desc.env) as i32,
                );
                gl.tex_env_fv(gl::TEXTURE_ENV, gl::TEXTURE_ENV_COLOR, &t.desc.env_color.0);
            }
        }
        gl.active_texture(gl::TEXTURE0);
        gl.point_size(obj.desc.point_size.unwrap_or(1.0));
        gl.line_width(obj.desc.line_width.unwrap_or(1.0));
        for (loc, v) in frame_values
            .iter()
            .filter(|(_, v)| !lo.uniforms.iter().any(|(_, u)| u.name == v.name))
            .chain(&lo.uniforms)
        {
            set_uniform(gl, *loc, v);
        }
        draw_mesh(
            gl,
            &obj.mesh,
            lo.buffers,
            obj.desc.arrays,
            obj.desc.primitive,
        );
        if ff_texturing && !lo.textures.is_empty() {
            // The next object may have no texture: leave no unit enabled behind.
            for &(unit, _) in &lo.textures {
                gl.active_texture(gl::TEXTURE0 + unit);
                gl.disable(gl::TEXTURE_2D);
            }
            gl.active_texture(gl::TEXTURE0);
        }
        gl.pop_matrix();
    }
    gl.use_program(0);
}

fn set_cap(gl: &mut impl GlTarget, cap: u32, on: bool) {
    if on { gl.enable(cap) } else { gl.disable(cap) }
}

/// All of a light's parameters, GL 2.1 table 6.11 defaults for the absent ones.
fn set_light(gl: &mut impl GlTarget, i: u32, l: &LightDesc) {
    let id = gl::LIGHT0 + i;
    let (d, s) = if i == 0 {
        ([1.0; 4], [1.0; 4])
    } else {
        ([0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.0])
    };
    gl.enable(id);
    gl.light_fv(
        id,
        gl::AMBIENT,
        &l.ambient.map_or([0.0, 0.0, 0.0, 1.0], |c| c.0),
    );
    gl.light_fv(id, gl::DIFFUSE, &l.diffuse.map_or(d, |c| c.0));
    gl.light_fv(id, gl::SPECULAR, &l.specular.map_or(s, |c| c.0));
    gl.light_fv(
        id,
        gl::POSITION,
        &l.position.unwrap_or([0.0, 0.0, 1.0, 0.0]),
    );
    gl.light_fv(
        id,
        gl::SPOT_DIRECTION,
        &l.spot_direction.unwrap_or([0.0, 0.0, -1.0]),
    );
    gl.light_fv(id, gl::SPOT_EXPONENT, &[l.spot_exponent.unwrap_or(0.0)]);
    gl.light_fv(id, gl::SPOT_CUTOFF, &[l.spot_cutoff.unwrap_or(180.0)]);
    gl.light_fv(
        id,
        gl::CONSTANT_ATTENUATION,
        &[l.constant_attenuation.unwrap_or(1.0)],
    );
    gl.light_fv(
        id,
        gl::LINEAR_ATTENUATION,
        &[l.linear_attenuation.unwrap_or(0.0)],
    );
    gl.light_fv(
        id,
        gl::QUADRATIC_ATTENUATION,
        &[l.quadratic_attenuation.unwrap_or(0.0)],
    );
}

fn set_material(gl: &mut impl GlTarget, face: u32, m: &MaterialDesc) {
    gl.material_fv(face, gl::AMBIENT, &m.ambient.0);
    gl.material_fv(face, gl::DIFFUSE, &m.diffuse.0);
    gl.material_fv(face, gl::SPECULAR, &m.specular.0);
    gl.material_fv(face, gl::EMISSION, &m.emission.0);
    gl.material_fv(face, gl::SHININESS, &[m.shininess]);
}

fn set_uniform(gl: &mut impl GlTarget, loc: i32, v: &UniformValue) {
    match (&v.data, v.ty) {
        (UniformData::Float(f), vitrail_glsl::GlslType::Mat { columns, rows }) => {
            gl.uniform_matrix_fv(loc, columns as u32, rows as u32, v.count, f)
        }
        (UniformData::Float(f), ty) => gl.uniform_fv(loc, ty.components(), v.count, f),
        (UniformData::Int(i), ty) => gl.uniform_iv(loc, ty.components(), v.count, i),
    }
}

/// Arrays bound (VBOs or client memory), then glDrawArrays / glDrawElements.
fn draw_mesh(
    gl: &mut impl GlTarget,
    m: &Mesh,
    buffers: [u32; 5],
    arrays: Arrays,
    primitive: Option<PrimitiveMode>,
) {
    let vbo = arrays == Arrays::Vbo;
    // Client arrays point into the mesh itself (no copy; with VBOs they are not read).
    let normals = m.normals.as_flattened();
    let positions = m.positions.as_flattened();
    let texcoords = m.texcoords.as_flattened();
    let colors = m.colors.as_flattened();
    fn ptr(vbo: bool, buffers: [u32; 5], k: usize, data: &[f32]) -> (u32, Pointer<'_>) {
        if vbo {
            (buffers[k], Pointer::Offset(0))
        } else {
            (0, Pointer::Client(data))
        }
    }
    // Position.
    let (b, p) = ptr(vbo, buffers, 0, positions);
    gl.bind_buffer(gl::ARRAY_BUFFER, b);
    gl.enable_client_state(gl::VERTEX_ARRAY);
    gl.vertex_pointer(3, 0, p);
    // Absent attributes keep their current value (GL 2.1 §2.7): normal (0, 0, 1), texcoord 0.
    if m.normals.is_empty() {
        gl.disable_client_state(gl::NORMAL_ARRAY);
        gl.normal_3f(0.0, 0.0, 1.0);
    } else {
        let (b, p) = ptr(vbo, buffers, 1, normals);
        gl.bind_buffer(gl::ARRAY_BUFFER, b);
        gl.enable_client_state(gl::NORMAL_ARRAY);
        gl.normal_pointer(0, p);
    }
    gl.client_active_texture(gl::TEXTURE0);
    if m.texcoords.is_empty() {
        gl.disable_client_state(gl::TEXTURE_COORD_ARRAY);
        gl.multi_tex_coord_4f(gl::TEXTURE0, 0.0, 0.0, 0.0, 1.0);
    } else {
        let (b, p) = ptr(vbo, buffers, 2, texcoords);
        gl.bind_buffer(gl::ARRAY_BUFFER, b);
        gl.enable_client_state(gl::TEXTURE_COORD_ARRAY);
        gl.tex_coord_pointer(2, 0, p);
    }
    if m.colors.is_empty() {
        gl.disable_client_state(gl::COLOR_ARRAY);
    } else {
        let (b, p) = ptr(vbo, buffers, 3, colors);
        gl.bind_buffer(gl::ARRAY_BUFFER, b);
        gl.enable_client_state(gl::COLOR_ARRAY);
        gl.color_pointer(4, 0, p);
    }
    gl.bind_buffer(gl::ARRAY_BUFFER, 0);
    // An object's `primitive` replaces the mode only: the same indices (or vertices in order)
    // are drawn, as a C program changing the first argument of glDrawElements would.
    let mode = match (primitive, m.primitive) {
        (Some(p), _) => primitive_mode(p),
        (None, Primitive::Triangles) => gl::TRIANGLES,
        (None, Primitive::TriangleStrip) => gl::TRIANGLE_STRIP,
    };
    match m.draw {
        DrawStyle::Arrays => gl.draw_arrays(mode, 0, m.positions.len() as i32),
        DrawStyle::Elements if vbo => {
            gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, buffers[4]);
            gl.draw_elements(mode, m.indices.len() as i32, ElementSource::Offset(0));
            gl.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, 0);
        }
        DrawStyle::Elements => gl.draw_elements(
            mode,
            m.indices.len() as i32,
            ElementSource::Client(&m.indices),
        ),
    }
    for a in [
        gl::VERTEX_ARRAY,
        gl::NORMAL_ARRAY,
        gl::TEXTURE_COORD_ARRAY,
        gl::COLOR_ARRAY,
    ] {
        gl.disable_client_state(a);
    }
}

fn min_filter(f: MinFilter) -> u32 {
    match f {
        MinFilter::Nearest => gl::NEAREST,
        MinFilter::Linear => gl::LINEAR,
        MinFilter::NearestMipmapNearest => gl::NEAREST_MIPMAP_NEAREST,
        MinFilter::LinearMipmapNearest => gl::LINEAR_MIPMAP_NEAREST,
        MinFilter::NearestMipmapLinear => gl::NEAREST_MIPMAP_LINEAR,
        MinFilter::LinearMipmapLinear => gl::LINEAR_MIPMAP_LINEAR,
    }
}

fn mag_filter(f: MagFilter) -> u32 {
    match f {
        MagFilter::Nearest => gl::NEAREST,
        MagFilter::Linear => gl::LINEAR,
    }
}

fn wrap(w: Wrap) -> u32 {
    match w {
        Wrap::Repeat => gl::REPEAT,
        Wrap::Clamp => gl::CLAMP,
        Wrap::ClampToEdge => gl::CLAMP_TO_EDGE,
        Wrap::MirroredRepeat => gl::MIRRORED_REPEAT,
    }
}

fn primitive_mode(p: PrimitiveMode) -> u32 {
    match p {
        PrimitiveMode::Points => gl::POINTS,
        PrimitiveMode::Lines => gl::LINES,
        PrimitiveMode::LineStrip => gl::LINE_STRIP,
        PrimitiveMode::LineLoop => gl::LINE_LOOP,
        PrimitiveMode::Triangles => gl::TRIANGLES,
        PrimitiveMode::TriangleStrip => gl::TRIANGLE_STRIP,
        PrimitiveMode::TriangleFan => gl::TRIANGLE_FAN,
        PrimitiveMode::Quads => gl::QUADS,
        PrimitiveMode::QuadStrip => gl::QUAD_STRIP,
        PrimitiveMode::Polygon => gl::POLYGON,
    }
}

fn blend_factor(f: BlendFactor) -> u32 {
    match f {
        BlendFactor::Zero => gl::ZERO,
        BlendFactor::One => gl::ONE,
        BlendFactor::SrcColor => gl::SRC_COLOR,
        BlendFactor::OneMinusSrcColor => gl::ONE_MINUS_SRC_COLOR,
        BlendFactor::DstColor => gl::DST_COLOR,
        BlendFactor::OneMinusDstColor => gl::ONE_MINUS_DST_COLOR,
        BlendFactor::SrcAlpha => gl::SRC_ALPHA,
        BlendFactor::OneMinusSrcAlpha => gl::ONE_MINUS_SRC_ALPHA,
        BlendFactor::DstAlpha => gl::DST_ALPHA,
        BlendFactor::OneMinusDstAlpha => gl::ONE_MINUS_DST_ALPHA,
        BlendFactor::SrcAlphaSaturate => gl::SRC_ALPHA_SATURATE,
    }
}

fn blend_equation(e: BlendEquation) -> u32 {
    match e {
        BlendEquation::Add => gl::FUNC_ADD,
        BlendEquation::Subtract => gl::FUNC_SUBTRACT,
        BlendEquation::ReverseSubtract => gl::FUNC_REVERSE_SUBTRACT,
        BlendEquation::Min => gl::MIN,
        BlendEquation::Max => gl::MAX,
    }
}

fn depth_func(f: DepthFunc) -> u32 {
    match f {
        DepthFunc::Never => gl::NEVER,
        DepthFunc::Less => gl::LESS,
        DepthFunc::Equal => gl::EQUAL,
        DepthFunc::Lequal => gl::LEQUAL,
        DepthFunc::Greater => gl::GREATER,
        DepthFunc::Notequal => gl::NOTEQUAL,
        DepthFunc::Gequal => gl::GEQUAL,
        DepthFunc::Always => gl::ALWAYS,
    }
}

fn tex_env_mode(m: TexEnvMode) -> u32 {
    match m {
        TexEnvMode::Modulate => gl::MODULATE,
        TexEnvMode::Replace => gl::REPLACE,
        TexEnvMode::Decal => gl::DECAL,
        TexEnvMode::Blend => gl::BLEND,
        TexEnvMode::Add => gl::ADD,
    }
}
