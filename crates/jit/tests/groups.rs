//! Large stages run compiled code for one group of 4 lanes once per group of the batch (the
//! fragment stage until it is hot, then code for the whole batch): results must be those of
//! the same shader compiled for 4-lane batches, bit for bit, lane by lane, whatever the live
//! mask, before and after the switch.

mod common;

use common::*;
use vitrail_kernel::{BindingMap, FragmentKernel, IoKind, StageIo, soa_index};

/// A Phong-like shader with `pow`, `exp`, `log` inline and a `discard`: well past the size
/// from which the narrow code is used.
const LARGE_FS: &str = "#version 450
layout(location = 0) in vec3 n;
layout(location = 1) in vec3 l;
layout(location = 2) in vec3 v;
layout(location = 0) out vec4 o;
void main() {
    vec3 N = normalize(n);
    vec3 L = normalize(l);
    vec3 V = normalize(v);
    vec3 R = reflect(-L, N);
    float d = max(dot(N, L), 0.0);
    float s = pow(max(dot(V, R), 0.0), 12.0);
    if (n.x > 1.5) discard;
    o = vec4(d, s, exp(-d * s), log(1.0 + s));
}";

const LARGE_VS: &str = "#version 450
layout(location = 0) in vec4 a;
layout(location = 1) in vec4 b;
layout(location = 0) out vec4 c;
void main() {
    vec3 N = normalize(a.xyz);
    vec3 L = normalize(b.xyz);
    float s = pow(max(dot(N, L), 0.0), 7.0);
    c = vec4(s, exp(b.w * 0.5), log(abs(a.w) + 1.0), pow(abs(b.x) + 0.5, a.y));
    gl_Position = vec4(N * s, 1.0) + vec4(reflect(L, N), exp(-s));
}";

/// Random inputs for `lanes` lanes (varyings in [-2, 2): some fragments discard).
fn random_inputs(io: &StageIo, lanes: usize, rng: &mut Rng) -> Vec<f32> {
    (0..io.inputs.len() * 4 * lanes)
        .map(|_| rng.next_f32(-2.0, 2.0))
        .collect()
}

/// Lanes `4 g .. 4 g + 4` of an SoA buffer of `lanes` lanes per row, as a 4-lane buffer.
fn group_of(buf: &[f32], rows: usize, lanes: usize, g: usize) -> Vec<f32> {
    let mut out = vec![0.0; rows * 4];
    for r in 0..rows {
        for l in 0..4 {
            out[r * 4 + l] = buf[r * lanes + 4 * g + l];
        }
    }
    out
}

/// Runs `wide` (4 quads) on one batch and `one` (1 quad) on each of its quads; the surviving
/// lanes and their outputs must agree exactly.
fn compare_batch(
    wide: &dyn FragmentKernel,
    one: &dyn FragmentKernel,
    env: &Env,
    inp: &[f32],
    live: u32,
    what: &str,
) {
    let io = wide.io().clone();
    let e = env.kernel_env();
    let mut ow = vec![f32::NAN; io.outputs.len() * 4 * 16];
    let alive = wide.run(&e, inp, &mut ow, live).expect("wide run");
    let mut want = 0u32;
    for g in 0..4 {
        let sub_in = group_of(inp, io.inputs.len() * 4, 16, g);
        let mut o1 = vec![f32::NAN; io.outputs.len() * 4 * 4];
        let sub_live = (live >> (4 * g)) & 0xf;
        let a1 = one.run(&e, &sub_in, &mut o1, sub_live).expect("1-quad run");
        want |= a1 << (4 * g);
        for l in (0..4).filter(|l| a1 & (1 << l) != 0) {
            for s in 0..io.outputs.len() {
                for c in 0..io.outputs[s].components as usize {
                    let w = ow[soa_index(s, c, 4 * g + l, 16)];
                    let r = o1[soa_index(s, c, l, 4)];
                    assert_eq!(
                        w.to_bits(),
                        r.to_bits(),
                        "{what}: live {live:#06x} quad {g} lane {l} output {s}.{c}: {w} vs {r}"
                    );
                }
            }
        }
    }
    assert_eq!(alive, want, "{what}: surviving lanes for live {live:#06x}");
}

#[test]
fn large_fragment_stage_matches_one_quad_code_before_and_after_it_is_hot() {
    let b = BindingMap::default();
    let wide = fs(LARGE_FS, &b, 4);
    let one = fs(LARGE_FS, &b, 1);
    assert_eq!(wide.quads(), 4);
    assert!(wide.may_discard());
    let env = Env::new(Vec::new());
    let mut rng = Rng(0x5eed);
    let masks = [
        0xffff, 0x0f0f, 0xf0f0, 0x8001, 0x0110, 0x0000, 0x7ffe, 0x00f0,
    ];
    let check = |rng: &mut Rng, what: &str| {
        for (i, &live) in masks.iter().enumerate() {
            let inp = random_inputs(wide.io(), 16, rng);
            compare_batch(
                &*wide,
                &*one,
                &env,
                &inp,
                live,
                &format!("{what} batch {i}"),
            );
        }
    };
    check(&mut rng, "narrow code");
    // Past the count after which the kernel runs the code for whole batches.
    let inp = random_inputs(wide.io(), 16, &mut rng);
    let mut out = vec![0.0; wide.io().outputs.len() * 4 * 16];
    let e = env.kernel_env();
    for _ in 0..(1 << 15) + 2 {
        wide.run(&e, &inp, &mut out, 0xffff).expect("run");
    }
    check(&mut rng, "whole-batch code");
}

#[test]
fn large_vertex_stage_matches_four_lane_code_before_and_after_it_is_hot() {
    let b = BindingMap::default();
    let wide = vs(LARGE_VS, &b, 16);
    let four = vs(LARGE_VS, &b, 4);
    let io = wide.io().clone();
    let env = Env::new(Vec::new());
    let e = env.kernel_env();
    let mut rng = Rng(42);
    let mut batches = Vec::new();
    for _ in 0..2 {
        batches.extend([16, 13, 5, 4, 1]);
    }
    for (i, count) in batches.into_iter().enumerate() {
        if i == 5 {
            // Past the count after which full batches run the code for 16 lanes.
            let inp = random_inputs(&io, 16, &mut rng);
            let mut out = vec![0.0; io.outputs.len() * 4 * 16];
            for _ in 0..(1 << 15) + 2 {
                wide.run(&e, &inp, &mut out, 16).expect("run");
            }
        }
        let inp = random_inputs(&io, 16, &mut rng);
        let mut ow = vec![f32::NAN; io.outputs.len() * 4 * 16];
        wide.run(&e, &inp, &mut ow, count).expect("16-lane run");
        for g in 0..count.div_ceil(4) {
            let sub_in = group_of(&inp, io.inputs.len() * 4, 16, g);
            let mut o4 = vec![f32::NAN; io.outputs.len() * 4 * 4];
            four.run(&e, &sub_in, &mut o4, 4).expect("4-lane run");
            for l in (0..4).filter(|l| 4 * g + l < count) {
                for s in 0..io.outputs.len() {
                    for c in 0..io.outputs[s].components as usize {
                        let w = ow[soa_index(s, c, 4 * g + l, 16)];
                        let r = o4[soa_index(s, c, l, 4)];
                        assert_eq!(
                            w.to_bits(),
                            r.to_bits(),
                            "count {count} lane {}: output {s}.{c}: {w} vs {r}",
                            4 * g + l
                        );
                    }
                }
            }
        }
    }
    // Position is an output like the others here.
    assert!(io.output(IoKind::Position).is_some());
}
