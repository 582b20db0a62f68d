//! The loader issues the GL calls a course C program would, in the same order: recorded here
//! through a `GlTarget` that logs every call.

use std::path::Path;

use vitrail_glsl::{GlslType, SamplerKind};
use vitrail_scene::target::{
    ElementSource, GlTarget, Pointer, ProgramInfo, ShaderError, glenum as gl,
};
use vitrail_scene::{FrameTime, RenderError, Scene, UniformDecl};

#[derive(Default)]
struct Recorder {
    calls: Vec<String>,
    uniforms: Vec<UniformDecl>,
    next: u32,
    fail_compile: bool,
}

impl Recorder {
    fn with_uniforms(u: &[(&str, GlslType)]) -> Self {
        let uniforms = u
            .iter()
            .map(|(n, t)| UniformDecl {
                name: (*n).into(),
                ty: *t,
                array_len: None,
                declared_at: None,
            })
            .collect();
        Recorder {
            uniforms,
            ..Default::default()
        }
    }
    fn log(&mut self, s: String) {
        self.calls.push(s);
    }
    fn pos(&self, prefix: &str) -> usize {
        self.calls
            .iter()
            .position(|c| c.starts_with(prefix))
            .unwrap_or_else(|| panic!("no call `{prefix}` in {:#?}", self.calls))
    }
    fn has(&self, call: &str) -> bool {
        self.calls.iter().any(|c| c == call)
    }
}

impl GlTarget for Recorder {
    fn viewport(&mut self, x: i32, y: i32, w: i32, h: i32) {
        self.log(format!("viewport {x} {y} {w} {h}"))
    }
    fn clear_color(&mut self, r: f32, g: f32, b: f32, a: f32) {
        self.log(format!("clear_color {r} {g} {b} {a}"))
    }
    fn clear(&mut self, mask: u32) {
        self.log(format!("clear {mask:#x}"))
    }
    fn enable(&mut self, cap: u32) {
        self.log(format!("enable {cap:#x}"))
    }
    fn disable(&mut self, cap: u32) {
        self.log(format!("disable {cap:#x}"))
    }
    fn cull_face(&mut self, mode: u32) {
        self.log(format!("cull_face {mode:#x}"))
    }
    fn blend_func(&mut self, s: u32, d: u32) {
        self.log(format!("blend_func {s:#x} {d:#x}"))
    }
    fn blend_equation(&mut self, mode: u32) {
        self.log(format!("blend_equation {mode:#x}"))
    }
    fn depth_func(&mut self, func: u32) {
        self.log(format!("depth_func {func:#x}"))
    }
    fn depth_mask(&mut self, flag: bool) {
        self.log(format!("depth_mask {flag}"))
    }
    fn shade_model(&mut self, mode: u32) {
        self.log(format!("shade_model {mode:#x}"))
    }
    fn point_size(&mut self, size: f32) {
        self.log(format!("point_size {size}"))
    }
    fn line_width(&mut self, width: f32) {
        self.log(format!("line_width {width}"))
    }
    fn tex_env_i(&mut self, target: u32, pname: u32, param: i32) {
        self.log(format!("tex_env_i {target:#x} {pname:#x} {param:#x}"))
    }
    fn tex_env_fv(&mut self, target: u32, pname: u32, params: &[f32]) {
        self.log(format!("tex_env_fv {target:#x} {pname:#x} {params:?}"))
    }
    fn matrix_mode(&mut self, mode: u32) {
        self.log(format!("matrix_mode {mode:#x}"))
    }
    fn load_identity(&mut self) {
        self.log("load_identity".into())
    }
    fn push_matrix(&mut self) {
        self.log("push_matrix".into())
    }
    fn pop_matrix(&mut self) {
        self.log("pop_matrix".into())
    }
    fn perspective(&mut self, f: f64, a: f64, n: f64, far: f64) {
        self.log(format!("perspective {f} {a} {n} {far}"))
    }
    fn ortho(&mut self, l: f64, r: f64, b: f64, t: f64, n: f64, f: f64) {
        self.log(format!("ortho {l} {r} {b} {t} {n} {f}"))
    }
    fn look_at(&mut self, e: [f64; 3], c: [f64; 3], u: [f64; 3]) {
        self.log(format!("look_at {e:?} {c:?} {u:?}"))
    }
    fn translate_f(&mut self, x: f32, y: f32, z: f32) {
        self.log(format!("translate {x} {y} {z}"))
    }
    fn rotate_f(&mut self, a: f32, x: f32, y: f32, z: f32) {
        self.log(format!("rotate {a} {x} {y} {z}"))
    }
    fn scale_f(&mut self, x: f32, y: f32, z: f32) {
        self.log(format!("scale {x} {y} {z}"))
    }
    fn light_fv(&mut self, l: u32, p: u32, v: &[f32]) {
        self.log(format!("light {} {p:#x} {v:?}", l - gl::LIGHT0))
    }
    fn light_model_fv(&mut self, p: u32, v: &[f32]) {
        self.log(format!("light_model {p:#x} {v:?}"))
    }
    fn material_fv(&mut self, f: u32, p: u32, v: &[f32]) {
        self.log(format!("material {f:#x} {p:#x} {v:?}"))
    }
    fn color_4f(&mut self, r: f32, g: f32, b: f32, a: f32) {
        self.log(format!("color {r} {g} {b} {a}"))
    }
    fn normal_3f(&mut self, x: f32, y: f32, z: f32) {
        self.log(format!("normal {x} {y} {z}"))
    }
    fn multi_tex_coord_4f(&mut self, u: u32, s: f32, t: f32, r: f32, q: f32) {
        self.log(format!("multi_tex_coord {u:#x} {s} {t} {r} {q}"))
    }
    fn build_program(
        &mut self,
        v: Option<(&str, &str)>,
        f: Option<(&str, &str)>,
    ) -> Result<ProgramInfo, ShaderError> {
        self.log(format!(
            "build_program {:?} {:?}",
            v.map(|x| x.0),
            f.map(|x| x.0)
        ));
        if self.fail_compile {
            return Err(ShaderError {
                rendered: "a.frag:1:1: error: boom".into(),
            });
        }
        Ok(ProgramInfo {
            id: 7,
            uniforms: self.uniforms.clone(),
            warnings: Vec::new(),
        })
    }
    fn use_program(&mut self, p: u32) {
        self.log(format!("use_program {p}"))
    }
    fn get_uniform_location(&mut self, _p: u32, name: &str) -> i32 {
        self.uniforms
            .iter()
            .position(|u| u.name == name)
            .map_or(-1, |i| i as i32)
    }
    fn uniform_fv(&mut self, loc: i32, n: u32, c: u32, v: &[f32]) {
        let name = self.uniforms[loc as usize].name.clone();
        self.log(format!("uniform{n}fv {name} {c} {v:?}"))
    }
    fn uniform_iv(&mut self, loc: i32, n: u32, c: u32, v: &[i32]) {
        let name = self.uniforms[loc as usize].name.clone();
        self.log(format!("uniform{n}iv {name} {c} {v:?}"))
    }
    fn uniform_matrix_fv(&mut self, loc: i32, cols: u32, rows: u32, c: u32, v: &[f32]) {
        self.log(format!("uniform_matrix{cols}x{rows} {loc} {c} {v:?}"))
    }
    fn gen_buffer(&mut self) -> u32 {
        self.next += 1;
        self.next
    }
    fn bind_buffer(&mut self, t: u32, b: u32) {
        self.log(format!("bind_buffer {t:#x} {b}"))
    }
    fn buffer_data(&mut self, t: u32, bytes: &[u8], _u: u32) {
        self.log(format!("buffer_data {t:#x} {}", bytes.len()))
    }
    fn enable_client_state(&mut self, a: u32) {
        self.log(format!("enable_client_state {a:#x}"))
    }
    fn disable_client_state(&mut self, a: u32) {
        self.log(format!("disable_client_state {a:#x}"))
    }
    fn client_active_texture(&mut self, u: u32) {
        self.log(format!("client_active_texture {u:#x}"))
    }
    fn vertex_pointer(&mut self, s: i32, _st: i32, p: Pointer<'_>) {
        self.log(format!("vertex_pointer {s} {}", ptr(p)))
    }
    fn normal_pointer(&mut self, _st: i32, p: Pointer<'_>) {
        self.log(format!("normal_pointer {}", ptr(p)))
    }
    fn color_pointer(&mut self, s: i32, _st: i32, p: Pointer<'_>) {
        self.log(format!("color_pointer {s} {}", ptr(p)))
    }
    fn tex_coord_pointer(&mut self, s: i32, _st: i32, p: Pointer<'_>) {
        self.log(format!("tex_coord_pointer {s} {}", ptr(p)))
    }
    fn draw_arrays(&mut self, m: u32, f: i32, c: i32) {
        self.log(format!("draw_arrays {m:#x} {f} {c}"))
    }
    fn draw_elements(&mut self, m: u32, c: i32, i: ElementSource<'_>) {
        let src = match i {
            ElementSource::Offset(o) => format!("offset {o}"),
            ElementSource::Client(v) => format!("client {}", v.len()),
        };
        self.log(format!("draw_elements {m:#x} {c} {src}"))
    }
    fn gen_texture(&mut self) -> u32 {
        self.next += 1;
        self.next
    }
    fn active_texture(&mut self, u: u32) {
        self.log(format!("active_texture {}", u - gl::TEXTURE0))
    }
    fn bind_texture(&mut self, t: u32, id: u32) {
        self.log(format!("bind_texture {t:#x} {id}"))
    }
    fn tex_image_2d_rgba8(&mut self, _t: u32, w: i32, h: i32, rgba: &[u8]) {
        self.log(format!("tex_image_2d {w} {h} {}", rgba.len()))
    }
    fn tex_parameter_i(&mut self, _t: u32, p: u32, v: i32) {
        self.log(format!("tex_parameter {p:#x} {v:#x}"))
    }
    fn generate_mipmap(&mut self, _t: u32) {
        self.log("generate_mipmap".into())
    }
}

fn ptr(p: Pointer<'_>) -> String {
    match p {
        Pointer::Offset(o) => format!("offset {o}"),
        Pointer::Client(v) => format!("client {}", v.len()),
    }
}

fn scene(text: &str) -> Scene {
    Scene::from_str(Path::new("s.toml"), text).unwrap()
}

#[test]
fn lights_follow_the_view_matrix_like_gllightfv_after_glulookat() {
    let s = scene(
        "[camera]\neye = [0, 0, 5]\n[[light]]\nposition = [1, 2, 3, 1]\n[[light]]\nspace = \"eye\"\nposition = [0, 0, 1, 0]\n[[object]]\nmesh = \"cube8\"\n",
    );
    let mut r = Recorder::default();
    vitrail_scene::render(&s, &mut r, FrameTime::still()).unwrap();
    let look = r.pos("look_at [0.0, 0.0, 5.0]");
    let world = r.pos(&format!("light 0 {:#x} [1.0, 2.0, 3.0, 1.0]", gl::POSITION));
    let eye = r.pos(&format!("light 1 {:#x} [0.0, 0.0, 1.0, 0.0]", gl::POSITION));
    let modelview = r
        .calls
        .iter()
        .rposition(|c| c == &format!("matrix_mode {:#x}", gl::MODELVIEW))
        .unwrap();
    assert!(
        modelview < eye && eye < look && look < world,
        "{:#?}",
        r.calls
    );
    assert!(r.pos("perspective 45 1 0.1") < modelview);
    // GL 2.1 table 6.11: light 1's diffuse defaults to black, light 0's to white.
    assert!(r.has(&format!("light 0 {:#x} [1.0, 1.0, 1.0, 1.0]", gl::DIFFUSE)));
    assert!(r.has(&format!("light 1 {:#x} [0.0, 0.0, 0.0, 1.0]", gl::DIFFUSE)));
    // cube8 draws 36 indices from its element buffer.
    assert!(r.has(&format!("draw_elements {:#x} 36 offset 0", gl::TRIANGLES)));
}

#[test]
fn object_transforms_in_order_between_push_and_pop() {
    let s = scene(
        "[[object]]\nmesh = \"square\"\narrays = \"client\"\ntransform = [{ translate = [1, 0, 0] }, { rotate = [90, 0, 0, 1] }, { scale = [2, 2, 2] }]\ncolor = [0.5, 0.5, 0.5]\n[object.material]\ndiffuse = [1, 0, 0, 1]\n",
    );
    let mut r = Recorder::default();
    vitrail_scene::render(&s, &mut r, FrameTime::still()).unwrap();
    let seq: Vec<usize> = [
        "push_matrix",
        "translate 1 0 0",
        "rotate 90 0 0 1",
        "scale 2 2 2",
        "draw_arrays",
        "pop_matrix",
    ]
    .iter()
    .map(|c| r.pos(c))
    .collect();
    assert!(seq.windows(2).all(|w| w[0] < w[1]), "{:#?}", r.calls);
    assert!(r.has(&format!("draw_arrays {:#x} 0 4", gl::TRIANGLE_STRIP)));
    assert!(r.has("vertex_pointer 3 client 12"));
    assert!(r.has("color_pointer 4 client 16"));
    assert!(r.has(&format!(
        "material {:#x} {:#x} [1.0, 0.0, 0.0, 1.0]",
        gl::FRONT_AND_BACK,
        gl::DIFFUSE
    )));
    assert!(r.has("color 0.5 0.5 0.5 1"));
    assert!(
        !r.has("build_program None None"),
        "no shaders: fixed function, no program built"
    );
}

#[test]
fn uniforms_are_typed_by_the_declaration() {
    let dir = std::env::temp_dir().join(format!("vitrail-scene-loader-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("d.vert"),
        "uniform float facteur;\nuniform vec3 teinte;\nvoid main() { gl_Position = gl_Vertex; }\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("d.frag"),
        "uniform sampler2D tex;\nvoid main() { gl_FragColor = vec4(1.0); }\n",
    )
    .unwrap();
    let path = dir.join("s.toml");
    let decls = [
        ("facteur", GlslType::Float),
        ("teinte", GlslType::Vec3),
        ("tex", GlslType::Sampler(SamplerKind::D2)),
        ("u_time", GlslType::Float),
    ];

    let ok = "[shaders]\nvertex = \"d.vert\"\nfragment = \"d.frag\"\n[uniforms]\nfacteur = 1\nabsent = 2\n[[object]]\nmesh = \"cube\"\nspin = [90, 0, 1, 0]\ntransform = [{ translate = [0, 1, 0] }]\n[[object.texture]]\nunit = 3\nprocedural = \"checker:4:1\"\n";
    let s = Scene::from_str(&path, ok).unwrap();
    let mut r = Recorder::with_uniforms(&decls);
    let loaded = vitrail_scene::render(&s, &mut r, FrameTime::nth(12, 24.0)).unwrap();
    assert!(r.has("uniform1fv facteur 1 [1.0]"), "{:#?}", r.calls);
    assert!(
        r.has("uniform1iv tex 1 [3]"),
        "the unnamed texture feeds the first sampler"
    );
    assert!(
        r.has("uniform1fv u_time 1 [0.5]"),
        "frame 12 at 24 fps is t = 0.5 s"
    );
    assert!(r.pos("active_texture 3") < r.pos("tex_image_2d 4 4 64"));
    assert!(
        r.has("generate_mipmap"),
        "GL's default min filter is a mipmap filter"
    );
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.contains("s.toml:6:10") && w.contains("absent")),
        "{:?}",
        loaded.warnings
    );

    let bad = "[shaders]\nvertex = \"d.vert\"\nfragment = \"d.frag\"\n[uniforms]\nteinte = [1, 2]\n[[object]]\nmesh = \"cube\"\n";
    let s = Scene::from_str(&path, bad).unwrap();
    let mut r = Recorder::with_uniforms(&decls);
    let Err(RenderError::Scene(e)) = vitrail_scene::render(&s, &mut r, FrameTime::still()) else {
        panic!("expected a scene error")
    };
    let text = e.to_string();
    assert!(
        text.contains("s.toml:5:10")
            && text.contains("uniform vec3 teinte")
            && text.contains("d.vert:2"),
        "{text}"
    );

    let mut r = Recorder {
        fail_compile: true,
        ..Recorder::with_uniforms(&decls)
    };
    assert!(matches!(
        vitrail_scene::render(&s, &mut r, FrameTime::still()),
        Err(RenderError::Shader(_))
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn frame(s: &Scene) -> Recorder {
    let mut r = Recorder::default();
    vitrail_scene::render(s, &mut r, FrameTime::still()).unwrap();
    r
}

#[test]
fn absent_state_keys_issue_gl_defaults() {
    let r = frame(&scene("[[object]]\nmesh = \"square\"\n"));
    // GL 2.1 tables 6.21, 6.23, §2.14.7, §3.3, §3.4.
    for call in [
        "disable 0xbe2",
        "depth_func 0x201",
        "depth_mask true",
        "shade_model 0x1d01",
        "point_size 1",
        "line_width 1",
    ] {
        assert!(r.has(call), "no `{call}` in {:#?}", r.calls);
    }
    // The square's own mode: a strip of its 4 vertices.
    assert!(r.has("draw_arrays 0x5 0 4"), "{:#?}", r.calls);
    // No texture: no texture environment set, no unit enabled.
    assert!(!r.calls.iter().any(|c| c.starts_with("tex_env")));
    assert!(!r.has("enable 0xde1"));
}

#[test]
fn render_state_keys_become_their_gl_calls() {
    let r = frame(&scene(
        "[render]\nblend = { src = \"src_alpha\", dst = \"one_minus_src_alpha\", equation = \"reverse_subtract\" }\n\
         depth_func = \"lequal\"\ndepth_mask = false\nshade_model = \"flat\"\n\
         [[object]]\nmesh = \"square\"\nprimitive = \"line_loop\"\npoint_size = 4\nline_width = 2.5\n",
    ));
    let blend = r.pos("enable 0xbe2");
    assert!(r.pos("blend_func 0x302 0x303") > blend);
    assert!(r.pos("blend_equation 0x800b") > blend);
    assert!(r.has("depth_func 0x203"));
    // Depth writes on for glClear (GL 2.1 §4.2.3), then the scene's mask.
    assert!(r.pos("depth_mask true") < r.pos("clear "));
    assert!(r.pos("depth_mask false") > r.pos("clear "));
    assert!(r.has("shade_model 0x1d00"));
    assert!(r.pos("point_size 4") < r.pos("draw_arrays"));
    assert!(r.pos("line_width 2.5") < r.pos("draw_arrays"));
    // `primitive` changes the mode only: the same 4 vertices.
    assert!(r.has("draw_arrays 0x2 0 4"), "{:#?}", r.calls);
}

#[test]
fn primitive_draws_an_indexed_mesh_s_indices() {
    let r = frame(&scene(
        "[[object]]\nmesh = \"cube\"\nprimitive = \"points\"\n",
    ));
    // The 24-vertex cube's 36 indices (12 triangles), as points.
    assert!(r.has("draw_elements 0x0 36 offset 0"), "{:#?}", r.calls);
}

#[test]
fn fixed_function_textures_enable_their_unit_with_its_environment() {
    let text = "[[object]]\nmesh = \"square\"\n[[object.texture]]\nunit = 1\nprocedural = \"solid:1,0,0\"\n\
                env = \"blend\"\nenv_color = [0.25, 0.5, 0.75, 1]\n[[object]]\nmesh = \"square\"\n";
    let r = frame(&scene(text));
    let draw = r.pos("draw_arrays");
    let enable = r.pos("enable 0xde1");
    assert!(enable < draw);
    // On unit 1: the last active_texture before the enable.
    let unit = r.calls[..enable]
        .iter()
        .rev()
        .find(|c| c.starts_with("active_texture"))
        .unwrap();
    assert_eq!(unit, "active_texture 1");
    assert!(r.pos("tex_env_i 0x2300 0x2200 0xbe2") < draw);
    assert!(r.pos("tex_env_fv 0x2300 0x2201 [0.25, 0.5, 0.75, 1.0]") < draw);
    // Disabled again after its object: the second square is untextured.
    let disable = r.pos("disable 0xde1");
    assert!(disable > draw);
    let second_draw = draw
        + 1
        + r.calls[draw + 1..]
            .iter()
            .position(|c| c.starts_with("draw_arrays"))
            .unwrap();
    assert!(disable < second_draw);
    // Default env is modulate (GL 2.1 table 6.20), colour (0, 0, 0, 0).
    let r = frame(&scene(
        "[[object]]\nmesh = \"square\"\n[[object.texture]]\nprocedural = \"solid:1,0,0\"\n",
    ));
    assert!(r.has("tex_env_i 0x2300 0x2200 0x2100"));
    assert!(r.has("tex_env_fv 0x2300 0x2201 [0.0, 0.0, 0.0, 0.0]"));
}

#[test]
fn a_vertex_shader_alone_leaves_texturing_to_the_texture_environment() {
    let mut s = scene(
        "[[object]]\nmesh = \"square\"\n[[object.texture]]\nprocedural = \"solid:1,0,0\"\nenv = \"decal\"\n",
    );
    s.vertex = Some(vitrail_scene::ShaderSource {
        name: "v.vert".into(),
        text: "void main() { gl_Position = ftransform(); }".into(),
    });
    let mut r = Recorder::default();
    let loaded = vitrail_scene::render(&s, &mut r, FrameTime::still()).unwrap();
    // No "no sampler uniform to feed" warning: the fixed-function fragment stage uses the unit.
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    assert!(r.has("enable 0xde1"), "{:#?}", r.calls);
    assert!(r.has("tex_env_i 0x2300 0x2200 0x2101"));
}
