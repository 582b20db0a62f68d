//! The course shaders (`shaders/course/`), compiled by the real front end
//! (`vitrail_glsl::link_program`), run on sample inputs; outputs checked against the course's
//! formulas computed here in Rust (Gouraud diffuse, dilation, per-pixel Phong, textures).

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use std::sync::Arc;

use common::*;
use vitrail_interp::{InterpOptions, fragment_kernel, vertex_kernel};
use vitrail_kernel::texture::BaseFormat;
use vitrail_kernel::texture::{Image, MagFilter, MinFilter, SamplerParams, Texture, TextureTarget};
use vitrail_kernel::{FragmentKernel, IoKind, TextureUnit, VertexKernel};

struct Linked {
    prog: vitrail_glsl::Program,
    vs: Arc<dyn VertexKernel>,
    fs: Arc<dyn FragmentKernel>,
}

fn link(name_vs: &str, name_fs: &str) -> Linked {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders/course/");
    let unit = |n: &str| vitrail_glsl::SourceUnit {
        name: n.to_string(),
        text: std::fs::read_to_string(format!("{dir}{n}")).unwrap_or_else(|e| panic!("{n}: {e}")),
    };
    let prog = vitrail_glsl::link_program(
        &[unit(name_vs)],
        &[unit(name_fs)],
        &vitrail_glsl::Options::default(),
    )
    .unwrap_or_else(|d| panic!("{name_vs}+{name_fs}: {d:?}"));
    let b = &prog.interface.bindings;
    let o = InterpOptions::default();
    let vs = vertex_kernel(&prog.vertex.module, &prog.vertex.info, b, &o)
        .unwrap_or_else(|e| panic!("{e}"));
    let fs = fragment_kernel(&prog.fragment.module, &prog.fragment.info, b, &o)
        .unwrap_or_else(|e| panic!("{e}"));
    Linked { prog, vs, fs }
}

impl Linked {
    fn uniform_offset(&self, name: &str) -> usize {
        self.prog
            .interface
            .uniforms
            .iter()
            .find(|u| u.name == name)
            .unwrap_or_else(|| panic!("no uniform {name}"))
            .offset as usize
    }
    fn env(&self) -> Env {
        Env {
            uniforms: vec![0; (self.prog.interface.arena_size as usize).max(16)],
            ..Env::default()
        }
    }
    /// Run the vertex stage, then feed its varyings (same locations) to one fragment quad whose
    /// 4 lanes take the first 4 vertices' outputs unchanged (no interpolation).
    fn run(&self, env: &Env, attribs: &[(IoKind, Vec<[f32; 4]>)], n: usize) -> (Outputs, Outputs) {
        let vo = run_vs(&*self.vs, env, attribs, n).unwrap();
        let fin: Vec<(IoKind, Vec<[f32; 4]>)> = vo
            .kinds
            .iter()
            .zip(&vo.values)
            .map(|(k, v)| (*k, v[..4].to_vec()))
            .collect();
        let (fo, survive) = run_fs(&*self.fs, env, &fin, 0xF).unwrap();
        assert_eq!(survive, 0xF);
        (vo, fo)
    }
}

const GL_VERTEX: IoKind = IoKind::Location(0);
const GL_NORMAL: IoKind = IoKind::Location(2);
const GL_COLOR: IoKind = IoKind::Location(3);
const GL_MULTI_TEX_COORD0: IoKind = IoKind::Location(8);
const GL_FRAG_COLOR: IoKind = IoKind::Location(0);

type M4 = [[f32; 4]; 4];

fn mul(m: &M4, v: [f32; 4]) -> [f32; 4] {
    [0, 1, 2, 3].map(|i| (0..4).map(|k| m[k][i] * v[k]).sum())
}
fn dot3(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn normalize3(a: [f32; 3]) -> [f32; 3] {
    let l = dot3(a, a).sqrt();
    a.map(|x| x / l)
}

fn sample_state(env: &mut Env) -> M4 {
    // A model-view with rotation about z and a translation, an orthographic-ish projection.
    let (c, s) = (0.8f32, 0.6f32);
    let mv: M4 = [
        [c, s, 0.0, 0.0],
        [-s, c, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.5, -0.25, -3.0, 1.0],
    ];
    env.legacy.model_view_matrix = mv;
    env.legacy.projection_matrix = [
        [2.0, 0.0, 0.0, 0.0],
        [0.0, 2.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, -1.0],
        [0.0, 0.0, -0.2, 0.0],
    ];
    // Normal matrix of a rotation = the rotation.
    env.legacy.normal_matrix = [[c, s, 0.0, 0.0], [-s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]];
    env.legacy.light_source[0].position = [1.0, 2.0, 3.0, 0.0];
    env.legacy.light_source[0].diffuse = [0.9, 0.8, 0.7, 1.0];
    env.legacy.light_source[0].specular = [1.0, 1.0, 0.5, 1.0];
    env.legacy.front_material.diffuse = [0.5, 0.25, 1.0, 1.0];
    env.legacy.front_material.specular = [0.3, 0.6, 0.9, 1.0];
    env.legacy.front_material.shininess = 12.0;
    mv
}

fn vertices() -> (Vec<[f32; 4]>, Vec<[f32; 4]>) {
    let pos = vec![
        [0.0, 0.0, 0.0, 1.0],
        [1.0, 0.5, -0.5, 1.0],
        [-0.5, 1.0, 0.25, 1.0],
        [0.3, -0.7, 1.0, 1.0],
        [2.0, 1.0, 0.0, 1.0],
    ];
    let nor = vec![
        [0.0, 0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 1.0, 0.0],
        [-1.0, 2.0, 0.5, 0.0],
        [0.3, 0.3, 0.3, 0.0],
    ];
    (pos, nor)
}

fn close4(got: [f32; 4], want: [f32; 4], tol: f64, what: &str) {
    for i in 0..4 {
        assert_close(got[i], want[i] as f64, tol, &format!("{what}[{i}]"));
    }
}

#[test]
fn essai_and_interpolation() {
    let l = link("essai.vert", "essai.frag");
    let mut env = l.env();
    let mv = sample_state(&mut env);
    let (pos, _) = vertices();
    let (vo, fo) = l.run(&env, &[(GL_VERTEX, pos.clone())], 5);
    for (i, p) in pos.iter().enumerate() {
        let want = mul(&env.legacy.projection_matrix, mul(&mv, *p));
        close4(vo.get(IoKind::Position)[i], want, 1e-5, "essai gl_Position");
    }
    assert_eq!(fo.get(GL_FRAG_COLOR)[2], [0.0, 1.0, 0.0, 0.0]);

    let l = link("interpolation.vert", "interpolation.frag");
    let colors: Vec<[f32; 4]> = (0..5)
        .map(|i| [0.1 * i as f32, 0.5, 1.0 - 0.2 * i as f32, 1.0])
        .collect();
    let (_, fo) = l.run(&env, &[(GL_VERTEX, pos), (GL_COLOR, colors.clone())], 5);
    for (i, c) in colors.iter().enumerate().take(4) {
        assert_eq!(fo.get(GL_FRAG_COLOR)[i], *c, "interpolation lane {i}");
    }
}

#[test]
fn gouraud_diffuse() {
    let l = link("diffus.vert", "diffus.frag");
    let mut env = l.env();
    sample_state(&mut env);
    let (pos, nor) = vertices();
    let (_, fo) = l.run(&env, &[(GL_VERTEX, pos), (GL_NORMAL, nor.clone())], 5);
    let nm = env.legacy.normal_matrix;
    let lp = env.legacy.light_source[0].position;
    let kd = env.legacy.front_material.diffuse;
    for i in 0..4 {
        let n = [0, 1, 2].map(|r| (0..3).map(|k| nm[k][r] * nor[i][k]).sum::<f32>());
        let d = dot3(normalize3(n), normalize3([lp[0], lp[1], lp[2]])).max(0.0);
        close4(fo.get(GL_FRAG_COLOR)[i], kd.map(|x| d * x), 1e-5, "diffus");
    }
}

#[test]
fn dilatation_moves_vertices_along_normals() {
    let l = link("dilatation.vert", "dilatation.frag");
    let mut env = l.env();
    let mv = sample_state(&mut env);
    let f = 0.375f32;
    env.put_f32(l.uniform_offset("facteur"), &[f]);
    let (pos, nor) = vertices();
    let (vo, fo) = l.run(
        &env,
        &[(GL_VERTEX, pos.clone()), (GL_NORMAL, nor.clone())],
        5,
    );
    let lp = env.legacy.light_source[0].position;
    let nm = env.legacy.normal_matrix;
    for i in 0..5 {
        let local = [0, 1, 2, 3].map(|k| f * [nor[i][0], nor[i][1], nor[i][2], 0.0][k] + pos[i][k]);
        let eye = mul(&mv, local);
        close4(
            vo.get(IoKind::Position)[i],
            mul(&env.legacy.projection_matrix, eye),
            1e-5,
            "dilatation gl_Position",
        );
        if i < 4 {
            let lv = normalize3([0, 1, 2].map(|k| lp[k] - eye[k] / eye[3]));
            let n =
                normalize3([0, 1, 2].map(|r| (0..3).map(|k| nm[k][r] * nor[i][k]).sum::<f32>()));
            let d = dot3(n, lv);
            close4(
                fo.get(GL_FRAG_COLOR)[i],
                env.legacy.front_material.diffuse.map(|x| x * d),
                1e-5,
                "dilatation colour",
            );
        }
    }
}

#[test]
fn phong_per_pixel() {
    let l = link("phong.vert", "phong.frag");
    let mut env = l.env();
    let mv = sample_state(&mut env);
    let (pos, nor) = vertices();
    let (_, fo) = l.run(
        &env,
        &[(GL_VERTEX, pos.clone()), (GL_NORMAL, nor.clone())],
        5,
    );
    let lg = &env.legacy.light_source[0];
    let m = &env.legacy.front_material;
    let nm = env.legacy.normal_matrix;
    for i in 0..4 {
        let eye = mul(&mv, pos[i]);
        let v = normalize3([0, 1, 2].map(|k| -eye[k] / eye[3]));
        let lv = normalize3([0, 1, 2].map(|k| lg.position[k] - eye[k] / eye[3]));
        let n = normalize3([0, 1, 2].map(|r| (0..3).map(|k| nm[k][r] * nor[i][k]).sum::<f32>()));
        // R = reflect(-L, N) = -L + 2 (N·L) N.
        let nl = dot3(n, lv);
        let r = [0, 1, 2].map(|k| -lv[k] + 2.0 * nl * n[k]);
        let diff = nl.max(0.0);
        let spec = dot3(v, r).max(0.0).powf(m.shininess);
        let want = [0, 1, 2, 3]
            .map(|k| diff * m.diffuse[k] * lg.diffuse[k] + spec * m.specular[k] * lg.specular[k]);
        close4(fo.get(GL_FRAG_COLOR)[i], want, 1e-5, "phong");
    }
}

/// A 2x2 RGBA texture, nearest filtering: texel (i, j) = (i, j, 0.5, 1).
fn checker_unit() -> TextureUnit {
    let texels = vec![
        [0.0, 0.0, 0.5, 1.0],
        [1.0, 0.0, 0.5, 1.0],
        [0.0, 1.0, 0.5, 1.0],
        [1.0, 1.0, 0.5, 1.0],
    ];
    let params = SamplerParams {
        min_filter: MinFilter::Nearest,
        mag_filter: MagFilter::Nearest,
        ..SamplerParams::default()
    };
    let tex = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![vec![Some(Image {
            width: 2,
            height: 2,
            depth: 1,
            texels,
        })]],
        params,
    };
    TextureUnit {
        tex_2d: Some(Arc::new(tex)),
        ..TextureUnit::default()
    }
}

#[test]
fn texture_lookup_on_unit_1() {
    let l = link("texture.vert", "texture.frag");
    let mut env = l.env();
    sample_state(&mut env);
    env.units = vec![TextureUnit::default(), checker_unit()];
    env.put_i32(l.uniform_offset("uneTexture"), 1);
    let (pos, _) = vertices();
    let st = vec![
        [0.25, 0.25, 0.0, 1.0],
        [0.75, 0.25, 0.0, 1.0],
        [0.25, 0.75, 0.0, 1.0],
        [0.75, 0.75, 0.0, 1.0],
        [0.0; 4],
    ];
    let (_, fo) = l.run(
        &env,
        &[(GL_VERTEX, pos.clone()), (GL_MULTI_TEX_COORD0, st.clone())],
        5,
    );
    for i in 0..4 {
        let (ti, tj) = ((st[i][0] * 2.0) as usize, (st[i][1] * 2.0) as usize);
        assert_eq!(
            fo.get(GL_FRAG_COLOR)[i],
            [ti as f32, tj as f32, 0.5, 1.0],
            "lane {i}"
        );
    }
    // Unit 0 has no texture: GL 2.1 §3.8.10, an incomplete texture samples (0, 0, 0, 1).
    env.put_i32(l.uniform_offset("uneTexture"), 0);
    let (_, fo) = l.run(&env, &[(GL_VERTEX, pos), (GL_MULTI_TEX_COORD0, st)], 5);
    assert_eq!(fo.get(GL_FRAG_COLOR)[0], [0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn jour_nuit_mixes_two_textures() {
    let l = link("jourNuit.vert", "jourNuit.frag");
    let mut env = l.env();
    sample_state(&mut env);
    // Day = the checker on unit 0; night = a constant texture on unit 2.
    let night = Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![vec![Some(Image {
            width: 1,
            height: 1,
            depth: 1,
            texels: vec![[0.1, 0.1, 0.3, 1.0]],
        })]],
        params: SamplerParams {
            min_filter: MinFilter::Nearest,
            ..SamplerParams::default()
        },
    };
    env.units = vec![
        checker_unit(),
        TextureUnit::default(),
        TextureUnit {
            tex_2d: Some(Arc::new(night)),
            ..TextureUnit::default()
        },
    ];
    env.put_i32(l.uniform_offset("texJour"), 0);
    env.put_i32(l.uniform_offset("texNuit"), 2);
    let (pos, nor) = vertices();
    let st = vec![
        [0.25, 0.25, 0.0, 1.0],
        [0.75, 0.25, 0.0, 1.0],
        [0.25, 0.75, 0.0, 1.0],
        [0.75, 0.75, 0.0, 1.0],
        [0.0; 4],
    ];
    let (_, fo) = l.run(
        &env,
        &[
            (GL_VERTEX, pos),
            (GL_NORMAL, nor.clone()),
            (GL_MULTI_TEX_COORD0, st.clone()),
        ],
        5,
    );
    let lp = env.legacy.light_source[0].position;
    let nm = env.legacy.normal_matrix;
    for i in 0..4 {
        let n = normalize3([0, 1, 2].map(|r| (0..3).map(|k| nm[k][r] * nor[i][k]).sum::<f32>()));
        let e = (dot3(normalize3([lp[0], lp[1], lp[2]]), n) + 1.0) / 2.0;
        let (ti, tj) = ((st[i][0] * 2.0) as usize, (st[i][1] * 2.0) as usize);
        let day = [ti as f32, tj as f32, 0.5, 1.0];
        let nightc = [0.1, 0.1, 0.3, 1.0];
        let want = [0, 1, 2, 3].map(|k| day[k] * (1.0 - e) + nightc[k] * e);
        close4(fo.get(GL_FRAG_COLOR)[i], want, 1e-5, "jourNuit");
    }
}
