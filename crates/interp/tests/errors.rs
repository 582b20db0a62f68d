//! Build-time errors name the construct; run-time misuse is a `KernelError`, never a panic;
//! batch shapes other than the defaults (several quads, odd vertex widths) work.

mod common;

use common::*;
use naga::ShaderStage;
use vitrail_interp::{InterpOptions, fragment_kernel, vertex_kernel};
use vitrail_kernel::{BindingMap, IoKind, KernelError};

const FS: &str = "#version 450
layout(location=16) in vec4 v;
layout(location=0) out vec4 o;
void main() { if (v.x > 0.5) discard; o = v * 2.0; }";

#[test]
fn missing_entry_point_is_named() {
    let (m, info) = module(FS, ShaderStage::Fragment);
    let e = vertex_kernel(&m, &info, &arena(&[]), &InterpOptions::default())
        .err()
        .expect("no vertex stage");
    assert!(e.message.contains("no Vertex entry point"), "{e}");
    assert!(
        e.to_string()
            .starts_with("interpreter cannot run this shader"),
        "{e}"
    );
}

#[test]
fn unsupported_lookup_is_named() {
    let src = "#version 450
layout(binding=1) uniform texture2D t__t; layout(binding=2) uniform sampler t__s;
layout(location=16) in vec2 uv;
layout(location=0) out vec4 o;
void main() { o = textureGrad(sampler2D(t__t, t__s), uv, vec2(0.1), vec2(0.1)); }";
    let (m, info) = module(src, ShaderStage::Fragment);
    let b = BindingMap {
        entries: vec![
            (
                1,
                vitrail_kernel::BindingTarget::Texture {
                    unit_offset: 0,
                    kind: vitrail_kernel::SamplerKind::D2,
                },
            ),
            (2, vitrail_kernel::BindingTarget::Sampler),
        ],
    };
    let e = fragment_kernel(&m, &info, &b, &InterpOptions::default())
        .err()
        .expect("gradients unsupported");
    assert!(e.message.contains("explicit gradients"), "{e}");
}

#[test]
fn uniform_without_binding_target_is_named() {
    let src = "#version 450
layout(binding=7) uniform float facteur;
layout(location=0) out vec4 o;
void main() { o = vec4(facteur); }";
    let (m, info) = module(src, ShaderStage::Fragment);
    let e = fragment_kernel(&m, &info, &arena(&[]), &InterpOptions::default())
        .err()
        .expect("unbound");
    assert!(
        e.message.contains("facteur") && e.message.contains("binding"),
        "{e}"
    );
}

#[test]
fn bad_batch_shapes_are_errors() {
    let (m, info) = module(FS, ShaderStage::Fragment);
    for quads in [0, 9] {
        let r = fragment_kernel(&m, &info, &arena(&[]), &InterpOptions { quads, lanes: 16 });
        assert!(r.is_err(), "{quads} quads");
    }
    let k = fs(FS, &arena(&[]));
    let env = Env::default();
    let mut out = vec![0f32; 4];
    let r = k.run(&env.kenv(), &[0.0; 3], &mut out, 0xF);
    assert!(matches!(r, Err(KernelError::Internal(_))), "{r:?}");

    let vsrc = "#version 450
layout(location=16) in vec4 a;
void main() { gl_Position = a; }";
    let k = vs(vsrc, &arena(&[]));
    let inb = vec![0f32; 4 * k.lanes()];
    let mut outb = vec![0f32; 4 * k.lanes()];
    let r = k.run(&env.kenv(), &inb, &mut outb, k.lanes() + 1);
    assert!(matches!(r, Err(KernelError::Internal(_))), "{r:?}");
}

#[test]
fn integer_edge_cases_do_not_panic() {
    let src = "#version 450
layout(location=16) in vec4 v;
layout(location=0) out vec4 o;
void main() {
    int a = int(v.x); int b = int(v.y);
    int q = a / b; int r = a % b;
    int s = a << (b + 38); int t = (-2147483647 - 1) / b;
    o = vec4(float(q), float(r), float(s), float(t));
}";
    let k = fs(src, &arena(&[]));
    let lanes = vec![
        [7.0, 0.0, 0.0, 0.0],
        [7.0, -1.0, 0.0, 0.0],
        [1.0, 2.0, 0.0, 0.0],
        [-8.0, 3.0, 0.0, 0.0],
    ];
    let (out, _) = run_fs(&*k, &Env::default(), &[(IoKind::Location(16), lanes)], 0xF).unwrap();
    let o = out.get(IoKind::Location(0));
    // Division by zero and i32::MIN / -1 give 0 here (undefined in GLSL); shift counts are
    // taken mod 32 (b + 38 = 38, 37, 40, 41).
    assert_eq!(o[0], [0.0, 0.0, 448.0, 0.0]);
    assert_eq!(o[1], [-7.0, 0.0, 224.0, 0.0]);
    assert_eq!(o[2], [0.0, 1.0, 256.0, (i32::MIN / 2) as f32]);
    assert_eq!(o[3], [-2.0, -2.0, -4096.0, (i32::MIN / 3) as f32]);
}

#[test]
fn several_quads_per_call_and_live_masks() {
    let (m, info) = module(FS, ShaderStage::Fragment);
    let k = fragment_kernel(
        &m,
        &info,
        &arena(&[]),
        &InterpOptions {
            quads: 2,
            lanes: 16,
        },
    )
    .unwrap();
    assert_eq!(k.quads(), 2);
    let v: Vec<[f32; 4]> = (0..8)
        .map(|l| [if l == 5 { 1.0 } else { 0.0 }, l as f32, 0.0, 1.0])
        .collect();
    // Lane 2 not covered; lane 5 discards.
    let (out, survive) = run_fs(
        &*k,
        &Env::default(),
        &[(IoKind::Location(16), v)],
        0b1111_1011,
    )
    .unwrap();
    assert_eq!(survive, 0b1101_1011);
    let o = out.get(IoKind::Location(0));
    assert_eq!(o[7], [0.0, 14.0, 0.0, 2.0]);
    assert_eq!(o[0], [0.0, 0.0, 0.0, 2.0]);
}

#[test]
fn vertex_batch_width_not_a_multiple_of_four() {
    let src = "#version 450
layout(location=16) in vec4 a;
layout(location=16) out float s;
void main() { gl_Position = a; s = a.x + a.y; }";
    let (m, info) = module(src, ShaderStage::Vertex);
    let k = vertex_kernel(
        &m,
        &info,
        &arena(&[]),
        &InterpOptions { lanes: 6, quads: 1 },
    )
    .unwrap();
    let inputs: Vec<[f32; 4]> = (0..6).map(|i| [i as f32, 10.0, 0.0, 1.0]).collect();
    let out = run_vs(&*k, &Env::default(), &[(IoKind::Location(16), inputs)], 6).unwrap();
    for i in 0..6 {
        assert_eq!(
            out.get(IoKind::Location(16))[i][0],
            i as f32 + 10.0,
            "vertex {i}"
        );
    }
    assert_eq!(
        k.io()
            .outputs
            .iter()
            .find(|s| s.kind == IoKind::Location(16))
            .unwrap()
            .components,
        1
    );
}

#[test]
fn kernels_are_shared_between_threads() {
    // Each caller gets its own scratch (and its own cache of uniform-only values), so two
    // threads with different uniform data do not see each other's values.
    let src = "#version 450
layout(binding=1) uniform float facteur;
layout(location=16) in vec4 v;
layout(location=0) out vec4 o;
void main() { o = v * (facteur * 2.0); }";
    let k = fs(src, &arena(&[(1, 0)]));
    std::thread::scope(|s| {
        for t in 0..4 {
            let k = k.clone();
            s.spawn(move || {
                let mut env = Env::default();
                env.put_f32(0, &[t as f32]);
                for i in 0..200 {
                    let v: Vec<[f32; 4]> =
                        (0..4).map(|l| [(i + l) as f32, 1.0, 0.0, 0.0]).collect();
                    let (out, _) = run_fs(&*k, &env, &[(IoKind::Location(16), v)], 0xF).unwrap();
                    let o = out.get(IoKind::Location(0));
                    assert_eq!(
                        o[3],
                        [(i + 3) as f32 * 2.0 * t as f32, 2.0 * t as f32, 0.0, 0.0]
                    );
                }
            });
        }
    });
}

#[test]
fn uniform_only_values_follow_uniform_changes() {
    let src = "#version 450
layout(binding=1) uniform float facteur;
layout(location=0) out vec4 o;
void main() { o = vec4(facteur * facteur, gl_ModelViewMatrix[3].x, 0.0, 1.0); }";
    let src = src.replace(
        "#version 450\n",
        &format!("#version 450\n{}\n", LEGACY_BLOCK),
    );
    let k = fs(&src, &arena(&[(1, 0)]));
    let mut env = Env::default();
    for (f, tx) in [(1.0f32, 0.0f32), (3.0, 0.0), (3.0, 5.0), (0.5, 5.0)] {
        env.put_f32(0, &[f]);
        env.legacy.model_view_matrix[3][0] = tx;
        let (out, _) = run_fs(&*k, &env, &[], 0xF).unwrap();
        assert_eq!(
            out.get(IoKind::Location(0))[0],
            [f * f, tx, 0.0, 1.0],
            "facteur {f}, tx {tx}"
        );
    }
}

/// Just enough of the legacy block (binding 0, std140) to read `gl_ModelViewMatrix`.
const LEGACY_BLOCK: &str =
    "layout(std140, binding=0) uniform gl_LegacyState { mat4 gl_ModelViewMatrix; };";
