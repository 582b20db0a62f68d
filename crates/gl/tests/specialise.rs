//! The per-program cache of JIT fragment kernels specialised for the draw's texture state:
//! a change of the sampler uniform or of the bound texture's parameters selects the right
//! variant (images identical to the generic kernel's and close to the interpreter's), keys
//! seen before hit, the cache is bounded, and relinking or deleting the program drops it.

use vitrail_gl::{self as gl, Context, Executor, course};

const TEXTURE_VERT: &str = include_str!("../../../shaders/course/texture.vert");
const TEXTURE_FRAG: &str = include_str!("../../../shaders/course/texture.frag");

/// The RGB bytes of a `w` × `h` image with a pattern depending on `seed`.
fn image(w: usize, h: usize, seed: usize) -> Vec<u8> {
    let mut v = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            v.extend_from_slice(&[
                ((x * 37 + y * 11 + seed * 50) % 256) as u8,
                ((x * 5 + y * 71 + seed * 20) % 256) as u8,
                (((x ^ y) * 29 + seed) % 256) as u8,
            ]);
        }
    }
    v
}

struct Scene {
    c: Context,
    program: u32,
    loc: i32,
    tex_b: u32,
}

fn scene(executor: Executor, specialise: bool) -> Scene {
    let mut c = Context::new(48, 48);
    c.set_executor(executor);
    c.set_jit_specialisation(specialise);
    c.matrix_mode(gl::PROJECTION);
    c.load_identity();
    c.ortho(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0);
    c.matrix_mode(gl::MODELVIEW);
    c.load_identity();
    // Unit 0: 32x32, LINEAR; unit 1: 8x8 with mipmaps, LINEAR_MIPMAP_LINEAR.
    let a = course::init_texture(&mut c, &image(32, 32, 1), 32, 32);
    assert_ne!(a, 0);
    c.active_texture(gl::TEXTURE1);
    let tex_b = c.gen_texture();
    c.bind_texture(gl::TEXTURE_2D, tex_b);
    c.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        8,
        8,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Some(&image(8, 8, 2)[..]),
    );
    c.generate_mipmap(gl::TEXTURE_2D);
    c.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_MIN_FILTER,
        gl::LINEAR_MIPMAP_LINEAR as i32,
    );
    let program = course::create(&mut c, TEXTURE_VERT, TEXTURE_FRAG);
    c.use_program(program);
    let loc = c.get_uniform_location(program, "uneTexture");
    assert!(loc >= 0);
    Scene {
        c,
        program,
        loc,
        tex_b,
    }
}

/// Two triangles with texture coordinates beyond [0, 1] and a magnified/minified gradient.
fn draw(c: &mut Context) -> Vec<[u8; 4]> {
    c.clear_color(0.1, 0.2, 0.3, 1.0);
    c.clear(gl::COLOR_BUFFER_BIT);
    c.begin(gl::TRIANGLES);
    for &(x, y, s, t) in &[
        (-1.0f32, -1.0f32, -1.3f32, -0.7f32),
        (1.0, -1.0, 2.7, -0.2),
        (-1.0, 1.0, 0.1, 1.9),
        (1.0, -1.0, 0.4, 0.45),
        (1.0, 1.0, 9.0, 7.5),
        (-1.0, 1.0, -0.2, 0.3),
    ] {
        c.tex_coord_2f(s, t);
        c.vertex_2f(x, y);
    }
    c.end();
    assert_eq!(c.get_error(), gl::NO_ERROR, "{:?}", c.last_error_message());
    c.framebuffer().color.clone()
}

/// The draws of the sequence: (what changes before it, expected variants after it).
fn sequence(s: &mut Scene) -> Vec<(Vec<[u8; 4]>, usize)> {
    let mut frames = Vec::new();
    let mut step = |s: &mut Scene, f: &dyn Fn(&mut Scene)| {
        f(s);
        let img = draw(&mut s.c);
        frames.push((img, s.c.program_variant_count(s.program)));
    };
    // 1: unit 0; 2: same again (hit).
    step(s, &|s| s.c.uniform_1i(s.loc, 0));
    step(s, &|_| {});
    // 3: unit 1 (mipmapped).
    step(s, &|s| s.c.uniform_1i(s.loc, 1));
    // 4: unit 1's texture NEAREST/NEAREST (still a fast-path class: same key, new image).
    step(s, &|s| {
        s.c.active_texture(gl::TEXTURE1);
        s.c.bind_texture(gl::TEXTURE_2D, s.tex_b);
        s.c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
        s.c.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    });
    // 5: MIRRORED_REPEAT along s: the general class.
    step(s, &|s| {
        s.c.tex_parameter_i(
            gl::TEXTURE_2D,
            gl::TEXTURE_WRAP_S,
            gl::MIRRORED_REPEAT as i32,
        );
    });
    // 6: a level missing for the mipmap filter: incomplete.
    step(s, &|s| {
        s.c.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
        s.c.tex_image_2d(
            gl::TEXTURE_2D,
            1,
            3,
            3,
            3,
            0,
            gl::RGB,
            gl::UNSIGNED_BYTE,
            Some(&image(3, 3, 3)[..]),
        );
        s.c.tex_parameter_i(
            gl::TEXTURE_2D,
            gl::TEXTURE_MIN_FILTER,
            gl::NEAREST_MIPMAP_NEAREST as i32,
        );
    });
    // 7: back to unit 0 (hit on the first key).
    step(s, &|s| s.c.uniform_1i(s.loc, 0));
    // 8: an empty unit (incomplete, on unit 5).
    step(s, &|s| s.c.uniform_1i(s.loc, 5));
    frames
}

#[test]
fn variants_follow_sampler_units_and_texture_parameters() {
    let mut on = scene(Executor::Jit, true);
    let mut off = scene(Executor::Jit, false);
    let mut interp = scene(Executor::Interp, true);
    let a = sequence(&mut on);
    let b = sequence(&mut off);
    let r = sequence(&mut interp);
    let counts: Vec<usize> = a.iter().map(|f| f.1).collect();
    assert_eq!(counts, [1, 1, 2, 2, 3, 4, 4, 5]);
    assert!(
        b.iter().all(|f| f.1 == 0),
        "specialisation off: no variants"
    );
    assert!(r.iter().all(|f| f.1 == 0), "interpreter: no variants");
    for (i, ((fa, fb), fr)) in a.iter().zip(&b).zip(&r).enumerate() {
        assert!(
            fa.0 == fb.0,
            "draw {}: specialised and generic images differ",
            i + 1
        );
        let worst =
            fa.0.iter()
                .zip(&fr.0)
                .flat_map(|(p, q)| p.iter().zip(q).map(|(x, y)| x.abs_diff(*y)))
                .max()
                .unwrap_or(0);
        assert!(
            worst <= 1,
            "draw {}: JIT vs interpreter worst {worst}",
            i + 1
        );
    }
    // The changes really change the image (so the variants are told apart).
    for (i, j) in [(1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (0, 6)] {
        let same = a[i].0 == a[j].0;
        assert_eq!(same, i == 0 && j == 6, "draws {} and {}", i + 1, j + 1);
    }
    // Incomplete and empty units sample (0, 0, 0, 1): black where the triangles are.
    assert!(a[5].0.iter().all(|p| *p == [0, 0, 0, 255]));
    assert_eq!(a[5].0, a[7].0);
    assert!(on.c.warnings().is_empty(), "{:?}", on.c.warnings());
}

#[test]
fn relinking_and_deleting_drop_the_variants() {
    let mut s = scene(Executor::Jit, true);
    s.c.uniform_1i(s.loc, 1);
    let before = draw(&mut s.c);
    assert_eq!(s.c.program_variant_count(s.program), 1);
    s.c.link_program(s.program);
    assert_eq!(s.c.program_variant_count(s.program), 0);
    // Relinking resets the sampler to unit 0 (uniforms are re-initialised).
    let loc = s.c.get_uniform_location(s.program, "uneTexture");
    s.c.uniform_1i(loc, 1);
    let after = draw(&mut s.c);
    assert_eq!(before, after);
    assert_eq!(s.c.program_variant_count(s.program), 1);
    s.c.use_program(0);
    s.c.delete_program(s.program);
    assert_eq!(s.c.program_variant_count(s.program), 0);
    assert!(!s.c.is_program(s.program));
}

#[test]
fn the_cache_is_bounded_and_later_keys_run_the_generic_kernel() {
    let mut on = scene(Executor::Jit, true);
    let mut off = scene(Executor::Jit, false);
    // Units 0, 1 and 2..12 (empty), then 0 and 1 again.
    for round in 0..2 {
        for unit in 0..12 {
            if round == 1 && unit >= 2 {
                break;
            }
            for s in [&mut on, &mut off] {
                s.c.uniform_1i(s.loc, unit);
            }
            let (a, b) = (draw(&mut on.c), draw(&mut off.c));
            assert!(a == b, "unit {unit}: images differ");
            // Units 2.. are all empty: one incomplete key per unit number, up to the bound.
            let want = (unit as usize + 1).min(8);
            if round == 0 {
                assert_eq!(on.c.program_variant_count(on.program), want, "unit {unit}");
            }
        }
    }
    assert_eq!(on.c.program_variant_count(on.program), 8);
}
