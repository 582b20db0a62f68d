//! The two executors behind one GL context: every course example renders the same image
//! with the JIT as with the interpreter (within a small per-channel tolerance for the
//! transcendental functions' last bits), and the JIT compiles every course shader (no
//! fallback warning).

use vitrail_gl::{self as gl, Context, Executor, course};

#[test]
fn jit_matches_the_interpreter_on_the_course() {
    for (name, draw) in course::EXAMPLES {
        let mut a = Context::new(96, 96);
        draw(&mut a);
        let mut b = Context::new(96, 96);
        b.set_executor(Executor::Jit);
        draw(&mut b);
        assert_eq!(
            b.get_error(),
            gl::NO_ERROR,
            "{name}: {:?}",
            b.last_error_message()
        );
        assert!(b.warnings().is_empty(), "{name}: {:?}", b.warnings());
        let (fa, fb) = (a.framebuffer(), b.framebuffer());
        let mut worst = 0u8;
        let mut differing = 0usize;
        for (p, q) in fa.color.iter().zip(&fb.color) {
            let d = p
                .iter()
                .zip(q)
                .map(|(x, y)| x.abs_diff(*y))
                .max()
                .unwrap_or(0);
            worst = worst.max(d);
            differing += (d > 1) as usize;
        }
        assert!(
            worst <= 2 && differing <= fa.color.len() / 1000,
            "{name}: worst {worst}, {differing} pixels off by more than 1"
        );
    }
}

#[test]
fn fixed_function_on_the_jit() {
    let mut c = Context::new(16, 16);
    c.set_executor(Executor::Jit);
    c.enable(gl::LIGHTING);
    c.enable(gl::LIGHT0);
    c.material_fv(gl::FRONT, gl::DIFFUSE, &[0.5, 0.25, 1.0, 1.0]);
    c.normal_3f(0.0, 0.0, 1.0);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(
        2,
        gl::FLOAT,
        0,
        &[-1.0f32, -1.0, 1.0, -1.0, -1.0, 1.0, 1.0, 1.0],
    );
    c.draw_arrays(gl::TRIANGLE_STRIP, 0, 4);
    assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    // 0.04 + (0.5, 0.25, 1.0), as with the interpreter (tests/fixed_function.rs).
    assert_eq!(
        c.framebuffer().color_at(8, 8),
        Some([138, 74, 255, 255]),
        "{:?}",
        c.warnings()
    );
}
