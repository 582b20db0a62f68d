//! Specialised fragment kernels (texture unit and texture class baked in, direct calls to the
//! SoA sampling entries) against the generic JIT kernel (bit for bit) and the interpreter, on
//! the course's texture shaders, every fast-path filter/wrap class, general and incomplete
//! textures, stale classes and unit changes.

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

mod common;

use std::sync::Arc;

use common::*;
use vitrail_interp::InterpOptions;
use vitrail_jit::{JitOptions, SpecTexture, Specialisation};
use vitrail_kernel::texture::{
    BaseFormat, Image, MagFilter, MinFilter, SamplerParams, TexClass, Texture, TextureTarget, Wrap,
    build_mipmaps, texture_class,
};
use vitrail_kernel::{BindingMap, BindingTarget, FragmentKernel, IoKind, KernelEnv, TextureUnit};

fn texture(seed: u64, w: u32, h: u32, params: SamplerParams, mips: bool) -> Arc<Texture> {
    let mut rng = Rng(seed);
    let texels = (0..w * h)
        .map(|_| {
            [
                rng.next_f32(0.0, 1.0),
                rng.next_f32(0.0, 1.0),
                rng.next_f32(0.0, 1.0),
                rng.next_f32(0.0, 1.0),
            ]
        })
        .collect();
    let base = Image {
        width: w,
        height: h,
        depth: 1,
        texels,
    };
    let mut chain = vec![Some(base.clone())];
    if mips {
        chain.extend(build_mipmaps(&base).into_iter().map(Some));
    }
    Arc::new(Texture {
        target: TextureTarget::D2,
        format: BaseFormat::Rgba,
        faces: vec![chain],
        params,
    })
}

const MINS: [MinFilter; 6] = [
    MinFilter::Nearest,
    MinFilter::Linear,
    MinFilter::NearestMipmapNearest,
    MinFilter::LinearMipmapNearest,
    MinFilter::NearestMipmapLinear,
    MinFilter::LinearMipmapLinear,
];

/// Textures of every class: fast (each filter pair, REPEAT/CLAMP_TO_EDGE per axis, power of
/// two or not), general (other wraps), incomplete (mipmap filter without levels).
fn textures() -> Vec<Option<Arc<Texture>>> {
    let mut out = Vec::new();
    let mut seed = 1;
    for (i, &min) in MINS.iter().enumerate() {
        for mag in [MagFilter::Nearest, MagFilter::Linear] {
            for (ws, wt) in [
                (Wrap::Repeat, Wrap::Repeat),
                (Wrap::ClampToEdge, Wrap::Repeat),
                (Wrap::Repeat, Wrap::ClampToEdge),
            ] {
                let (w, h) = if i % 2 == 0 { (8, 4) } else { (6, 5) };
                seed += 1;
                out.push(Some(texture(
                    seed,
                    w,
                    h,
                    SamplerParams {
                        min_filter: min,
                        mag_filter: mag,
                        wrap_s: ws,
                        wrap_t: wt,
                        ..SamplerParams::default()
                    },
                    true,
                )));
            }
        }
    }
    for wrap in [Wrap::Clamp, Wrap::MirroredRepeat, Wrap::ClampToBorder] {
        seed += 1;
        out.push(Some(texture(
            seed,
            4,
            4,
            SamplerParams {
                min_filter: MinFilter::LinearMipmapLinear,
                wrap_s: wrap,
                border_color: [0.25, 0.5, 0.75, 1.0],
                ..SamplerParams::default()
            },
            true,
        )));
    }
    // Incomplete: the default min filter needs mipmaps this texture does not have.
    out.push(Some(texture(99, 4, 4, SamplerParams::default(), false)));
    out.push(None);
    out
}

struct Prog {
    name: String,
    p: vitrail_glsl::Program,
}

fn course(stem: &str) -> Prog {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders/course/");
    let unit = |ext: &str| vitrail_glsl::SourceUnit {
        name: format!("{stem}.{ext}"),
        text: std::fs::read_to_string(format!("{dir}{stem}.{ext}")).expect("shader file"),
    };
    let p = vitrail_glsl::link_program(
        &[unit("vert")],
        &[unit("frag")],
        &vitrail_glsl::Options::default(),
    )
    .unwrap_or_else(|d| panic!("{stem}: {d:?}"));
    Prog {
        name: stem.into(),
        p,
    }
}

/// `(binding, unit_offset, kind)` of the program's samplers.
fn samplers(b: &BindingMap) -> Vec<(u32, u32, vitrail_kernel::SamplerKind)> {
    b.entries
        .iter()
        .filter_map(|&(binding, t)| match t {
            BindingTarget::Texture { unit_offset, kind } => Some((binding, unit_offset, kind)),
            _ => None,
        })
        .collect()
}

/// Random varyings; with `smooth`, each quad's lanes are base + (0, dx, dy, dx + dy) so the
/// four lanes usually share a level choice (the fast path), else independent per lane.
fn random_inputs(io: &vitrail_kernel::StageIo, lanes: usize, seed: u64, smooth: bool) -> Vec<f32> {
    let mut rng = Rng(seed);
    let mut inp = vec![0.0; io.inputs.len() * 4 * lanes];
    for (s, slot) in io.inputs.iter().enumerate() {
        for c in 0..4 {
            for q in 0..lanes / 4 {
                let base = rng.next_f32(-2.0, 2.0);
                let scale = [0.001, 0.05, 0.5][(seed as usize + q) % 3];
                let (dx, dy) = (rng.next_f32(-scale, scale), rng.next_f32(-scale, scale));
                for l in 0..4 {
                    let v = if slot.kind == IoKind::FrontFacing {
                        1.0
                    } else if smooth {
                        base + [0.0, dx, dy, dx + dy][l]
                    } else {
                        rng.next_f32(-2.0, 2.0)
                    };
                    inp[vitrail_kernel::soa_index(s, c, 4 * q + l, lanes)] = v;
                }
            }
        }
    }
    inp
}

fn run(k: &dyn FragmentKernel, env: &KernelEnv<'_>, inp: &[f32]) -> Result<Vec<u32>, String> {
    let lanes = 4 * k.quads();
    let mut out = vec![0.0f32; k.io().outputs.len() * 4 * lanes];
    let live = ((1u64 << lanes) - 1) as u32;
    k.run(env, inp, &mut out, live).map_err(|e| e.to_string())?;
    Ok(out.iter().map(|v| v.to_bits()).collect())
}

/// Generic JIT, specialised JIT (with the key of `classes`, or the true classes) and the
/// interpreter on one texture setup; returns how many lookups' keys were fast.
fn check_setup(
    prog: &Prog,
    units: &[TextureUnit],
    unit_of: &[u32],
    classes: Option<&[TexClass]>,
    seed: u64,
) -> usize {
    let itf = &prog.p.interface;
    let b = &itf.bindings;
    let fsm = &prog.p.fragment;
    let mut uniforms = vec![0u8; (itf.arena_size as usize).max(16)];
    let mut rng = Rng(seed);
    for chunk in uniforms.chunks_exact_mut(4) {
        chunk.copy_from_slice(&rng.next_f32(-1.0, 1.0).to_le_bytes());
    }
    let sams = samplers(b);
    let mut key = Specialisation::default();
    let mut fast = 0;
    for (i, &(binding, off, kind)) in sams.iter().enumerate() {
        let unit = unit_of[i % unit_of.len()];
        let o = off as usize;
        uniforms[o..o + 4].copy_from_slice(&(unit as i32).to_le_bytes());
        let class = match classes {
            Some(c) => c[i % c.len()],
            None => texture_class(units.get(unit as usize), kind),
        };
        fast += usize::from(class == TexClass::Fast);
        key.textures.push(SpecTexture {
            binding,
            unit,
            class,
        });
    }
    let mut env = Env::new(uniforms);
    env.units = units.to_vec();
    let env = env.kernel_env();
    for q in [1, 2, 4] {
        let opts = JitOptions {
            quads: q,
            lanes: 16,
        };
        let generic =
            vitrail_jit::fragment_kernel(&fsm.module, &fsm.info, b, &opts).expect("generic kernel");
        let spec = vitrail_jit::fragment_kernel_specialised(&fsm.module, &fsm.info, b, &opts, &key)
            .expect("specialised kernel");
        let interp = vitrail_interp::fragment_kernel(
            &fsm.module,
            &fsm.info,
            b,
            &InterpOptions {
                lanes: 16,
                quads: q,
            },
        )
        .expect("interpreter kernel");
        for round in 0..6u64 {
            let inp = random_inputs(generic.io(), 4 * q, seed * 31 + round, round % 3 != 2);
            let g = run(generic.as_ref(), &env, &inp).expect("generic run");
            let s = run(spec.as_ref(), &env, &inp).expect("specialised run");
            assert_eq!(
                g, s,
                "{} q={q} round {round} units {unit_of:?} key {key:?}: specialised differs",
                prog.name
            );
            let r = run(interp.as_ref(), &env, &inp).expect("interp run");
            for (i, (&a, &b)) in g.iter().zip(&r).enumerate() {
                let (a, b) = (f32::from_bits(a), f32::from_bits(b));
                assert!(
                    close(a, b, 1e-5),
                    "{} q={q} round {round} output {i}: jit {a} interp {b}",
                    prog.name
                );
            }
        }
    }
    fast
}

fn unit_with(tex: Option<Arc<Texture>>, bias: f32) -> TextureUnit {
    TextureUnit {
        tex_2d: tex,
        lod_bias: bias,
        ..TextureUnit::default()
    }
}

#[test]
fn course_texture_specialised_matches_generic_on_every_class() {
    let prog = course("texture");
    let texs = textures();
    let mut seen = [0usize; 3];
    for (i, t) in texs.iter().enumerate() {
        let units = vec![
            unit_with(None, 0.0),
            unit_with(t.clone(), [0.0, 0.5, -1.25][i % 3]),
        ];
        let class = texture_class(units.get(1), vitrail_kernel::SamplerKind::D2);
        seen[class as usize] += 1;
        check_setup(&prog, &units, &[1], None, 10 + i as u64);
    }
    // Every class was exercised: incomplete, fast, general.
    assert!(seen.iter().all(|&n| n > 0), "classes seen {seen:?}");
    assert!(seen[TexClass::Fast as usize] >= 36, "fast {seen:?}");
}

#[test]
fn jour_nuit_specialised_matches_generic_with_unit_changes() {
    let prog = course("jourNuit");
    let texs = textures();
    let units: Vec<TextureUnit> = [0usize, 5, 20, 37, 38, 39]
        .iter()
        .map(|&i| unit_with(texs[i % texs.len()].clone(), 0.0))
        .collect();
    // Both samplers on one unit, on two units either way round, on an incomplete one.
    let mut fast = 0;
    for (k, unit_of) in [[0u32, 1], [1, 0], [2, 2], [3, 4], [5, 1], [4, 3]]
        .iter()
        .enumerate()
    {
        fast += check_setup(&prog, &units, unit_of, None, 200 + k as u64);
    }
    assert!(fast > 0);
}

#[test]
fn stale_texture_classes_fall_back_to_the_same_results() {
    // A key whose class no longer matches the bound texture (the entry checks it) must give
    // the generic kernel's results: each wrong class on fast, general and incomplete textures.
    let prog = course("texture");
    let texs = textures();
    for (i, t) in [&texs[7], &texs[36], &texs[39], &texs[40]]
        .iter()
        .enumerate()
    {
        let units = vec![unit_with((*t).clone(), 0.0)];
        for class in [TexClass::Incomplete, TexClass::Fast, TexClass::General] {
            check_setup(&prog, &units, &[0], Some(&[class]), 300 + i as u64);
        }
    }
}

#[test]
fn a_baked_unit_past_the_draws_units_is_refused() {
    let prog = course("texture");
    let fsm = &prog.p.fragment;
    let b = &prog.p.interface.bindings;
    let (binding, _, _) = samplers(b)[0];
    let key = Specialisation {
        textures: vec![SpecTexture {
            binding,
            unit: 3,
            class: TexClass::Fast,
        }],
    };
    let k = vitrail_jit::fragment_kernel_specialised(
        &fsm.module,
        &fsm.info,
        b,
        &JitOptions::default(),
        &key,
    )
    .expect("specialised kernel");
    let mut env = Env::new(vec![0u8; (prog.p.interface.arena_size as usize).max(16)]);
    env.units = vec![TextureUnit::default(); 3];
    let inp = random_inputs(k.io(), 4 * k.quads(), 5, true);
    let e = run(k.as_ref(), &env.kernel_env(), &inp).expect_err("unit 3 of 3 units");
    assert!(e.contains("texture unit 3"), "{e}");
    env.units.push(TextureUnit::default());
    let out = run(k.as_ref(), &env.kernel_env(), &inp).expect("4 units");
    // An empty unit samples (0, 0, 0, 1).
    let lanes = 4 * k.quads();
    let s = k
        .io()
        .outputs
        .iter()
        .position(|o| o.kind == IoKind::Location(0))
        .expect("colour output");
    for l in 0..lanes {
        let c: Vec<f32> = (0..4)
            .map(|c| f32::from_bits(out[vitrail_kernel::soa_index(s, c, l, lanes)]))
            .collect();
        assert_eq!(c, [0.0, 0.0, 0.0, 1.0]);
    }
}

#[test]
fn the_baked_unit_is_read_not_the_uniform() {
    // Unit 1 baked, the uniform says 0: the specialised kernel samples unit 1 (what a draw
    // with the uniform at 1 gives through the generic kernel), so the bake is really used.
    let prog = course("texture");
    let fsm = &prog.p.fragment;
    let b = &prog.p.interface.bindings;
    let (binding, off, _) = samplers(b)[0];
    let texs = textures();
    let units = vec![
        unit_with(texs[1].clone(), 0.0),
        unit_with(texs[2].clone(), 0.0),
    ];
    let class = texture_class(units.get(1), vitrail_kernel::SamplerKind::D2);
    assert_eq!(class, TexClass::Fast);
    let key = Specialisation {
        textures: vec![SpecTexture {
            binding,
            unit: 1,
            class,
        }],
    };
    let opts = JitOptions::default();
    let spec = vitrail_jit::fragment_kernel_specialised(&fsm.module, &fsm.info, b, &opts, &key)
        .expect("specialised kernel");
    let generic =
        vitrail_jit::fragment_kernel(&fsm.module, &fsm.info, b, &opts).expect("generic kernel");
    let size = (prog.p.interface.arena_size as usize).max(16);
    let mut env0 = Env::new(vec![0u8; size]);
    env0.units = units.clone();
    let mut arena1 = vec![0u8; size];
    arena1[off as usize..off as usize + 4].copy_from_slice(&1i32.to_le_bytes());
    let mut env1 = Env::new(arena1);
    env1.units = units;
    let inp = random_inputs(spec.io(), 4 * spec.quads(), 9, true);
    let s = run(spec.as_ref(), &env0.kernel_env(), &inp).expect("specialised");
    let g0 = run(generic.as_ref(), &env0.kernel_env(), &inp).expect("generic, unit 0");
    let g1 = run(generic.as_ref(), &env1.kernel_env(), &inp).expect("generic, unit 1");
    assert_ne!(g0, g1, "the two units' textures must differ for this test");
    assert_eq!(s, g1);
}
