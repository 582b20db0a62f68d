//! Uniformity analysis and uniform control flow: what the generated code looks like (plain
//! loops and branches, scalar uniform values), and that it agrees with the interpreter.

mod common;

use vitrail_jit::JitOptions;

fn scene_unit(name: &str) -> vitrail_glsl::SourceUnit {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../benches/scenes/");
    vitrail_glsl::SourceUnit {
        name: name.into(),
        text: std::fs::read_to_string(format!("{dir}{name}")).expect("bench shader"),
    }
}

fn heavy_clif() -> String {
    let prog = vitrail_glsl::link_program(
        &[scene_unit("fullscreen.vert")],
        &[scene_unit("heavy_sincos.frag")],
        &vitrail_glsl::Options::default(),
    )
    .unwrap_or_else(|d| panic!("{d:?}"));
    vitrail_jit::dump_clif(
        &prog.fragment.module,
        &prog.fragment.info,
        &prog.interface.bindings,
        &JitOptions {
            quads: 2,
            lanes: 16,
        },
    )
    .expect("clif")
}

fn fs_clif(src: &str) -> String {
    let (m, i) = common::parse(src, naga::ShaderStage::Fragment);
    vitrail_jit::dump_clif(
        &m,
        &i,
        &vitrail_kernel::BindingMap::default(),
        &JitOptions {
            quads: 2,
            lanes: 16,
        },
    )
    .expect("clif")
}

/// A lane select (masked store or blend): `blendv` on x86 with SSE4.1, else `bitselect`.
fn masked_select(clif: &str) -> bool {
    clif.contains("blendv") || clif.contains("bitselect")
}

const HEAD: &str = "#version 450
layout(location = 0) in vec4 a;
layout(location = 0) out vec4 o;
";

#[test]
fn heavy_sincos_loop_counter_is_scalar_and_its_exit_unmasked() {
    let clif = heavy_clif();
    // `i < 64` on the scalar counter (an i32, not an i32x4 per quad).
    let exit: Vec<&str> = clif
        .lines()
        .filter(|l| l.contains("icmp.i32 slt") && l.contains("= 64"))
        .collect();
    assert_eq!(exit.len(), 1, "scalar loop exit compare:\n{clif}");
    assert!(
        !clif.contains("icmp slt"),
        "no vector compare of the counter"
    );
    // The remaining vany_true are the sin/cos range-reduction fallbacks (2 in the loop body, 2
    // after it); the loop's own exit mask test is gone.
    assert_eq!(clif.matches("vany_true").count(), 4, "{clif}");
}

#[test]
fn uniform_loop_and_if_have_no_mask_tests() {
    let clif = fs_clif(&format!(
        "{HEAD}void main() {{ float s = 0.0; for (int i = 0; i < 64; i++) {{ if (i == 3) continue; if (i > 40) break; s += a.x * float(i); }} o = vec4(s); }}"
    ));
    assert!(!clif.contains("vany_true"), "{clif}");
    assert!(!masked_select(&clif), "no masked stores: {clif}");
}

#[test]
fn divergent_loop_keeps_its_masks() {
    let clif = fs_clif(&format!(
        "{HEAD}void main() {{ float s = 0.0; for (int i = 0; i < 64; i++) {{ if (a.x > float(i)) break; s += a.y; }} o = vec4(s); }}"
    ));
    assert!(clif.contains("vany_true"), "{clif}");
    assert!(masked_select(&clif), "{clif}");
}

#[test]
fn local_assigned_under_a_varying_condition_is_a_varying_loop_bound() {
    let clif = fs_clif(&format!(
        "{HEAD}void main() {{ int n = 2; if (a.x > 0.0) n = 5; float s = 0.0; for (int i = 0; i < n; i++) s += a.y; o = vec4(s); }}"
    ));
    // One test for the divergent if, one for the loop exit.
    assert!(clif.matches("vany_true").count() >= 2, "{clif}");
    assert!(!clif.contains("icmp.i32 slt"), "{clif}");
}

#[test]
fn endless_plain_loop_stops_with_loop_budget() {
    use vitrail_kernel::{BindingMap, KernelError};
    // A uniform counter that never reaches the bound: a plain loop, still budgeted.
    let src = format!(
        "{HEAD}void main() {{ float x = 1.0; for (int i = 0; i >= 0; i += 0) {{ x += a.x; }} o = vec4(x); }}"
    );
    let clif = fs_clif(&src);
    assert!(!clif.contains("vany_true"), "plain loop: {clif}");
    let k = common::fs(&src, &BindingMap::default(), 2);
    let io = k.io().clone();
    let inp = common::inputs(&io, 8, |_, _, l| l as f32);
    let mut out = vec![0.0; 32];
    let mut env = common::Env::new(Vec::new());
    env.budget = 1000;
    assert_eq!(
        k.run(&env.kernel_env(), &inp, &mut out, 0xFF),
        Err(KernelError::LoopBudget)
    );
}
