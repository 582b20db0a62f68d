//! Draws reuse per-thread index/attribute buffers and the renderer's buffers: indexed draws
//! whose smallest index is not 0, of every index type, with float and normalized-byte arrays,
//! must match the same triangles drawn from expanded arrays, whatever was drawn before.

use vitrail_gl::{self as gl, Context};

const VS: &str = "void main() { gl_FrontColor = gl_Color; gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex; }";
const FS: &str = "void main() { gl_FragColor = gl_Color; }";

fn ctx(threads: usize) -> Context {
    let mut c = Context::new(48, 40);
    c.set_threads(threads);
    let p = c.create_program();
    for (ty, src) in [(gl::VERTEX_SHADER, VS), (gl::FRAGMENT_SHADER, FS)] {
        let s = c.create_shader(ty);
        c.shader_source(s, &[src], None);
        c.compile_shader(s);
        c.attach_shader(p, s);
    }
    c.link_program(p);
    c.use_program(p);
    c.enable(gl::BLEND);
    c.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
    c
}

/// A grid of `n` x `n` vertices over the viewport, with byte colours.
fn grid(n: usize) -> (Vec<f32>, Vec<u8>) {
    let mut pos = Vec::new();
    let mut col = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let x = -1.0 + 2.0 * i as f32 / (n - 1) as f32 + 0.013 * ((i * 7 + j * 3) % 5) as f32;
            let y = -1.0 + 2.0 * j as f32 / (n - 1) as f32 - 0.011 * ((i * 5 + j) % 3) as f32;
            pos.extend([x, y]);
            col.extend([
                (i * 37 % 256) as u8,
                (j * 59 % 256) as u8,
                ((i + j) * 23 % 256) as u8,
                160,
            ]);
        }
    }
    (pos, col)
}

/// Triangles of the grid cells in rows `r0..n-1`, as vertex numbers.
fn cells(n: usize, r0: usize) -> Vec<u32> {
    let mut ix = Vec::new();
    for j in r0..n - 1 {
        for i in 0..n - 1 {
            let v = (j * n + i) as u32;
            let n = n as u32;
            ix.extend([v, v + 1, v + n + 1, v, v + n + 1, v + n]);
        }
    }
    ix
}

fn elements(c: &mut Context, n: usize, r0: usize, ty: u32) {
    let (pos, col) = grid(n);
    let ix = cells(n, r0);
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &pos);
    c.enable_client_state(gl::COLOR_ARRAY);
    c.color_pointer(4, gl::UNSIGNED_BYTE, 0, &col);
    let bytes: Vec<u8> = match ty {
        gl::UNSIGNED_BYTE => ix.iter().map(|&i| u8::try_from(i).unwrap()).collect(),
        gl::UNSIGNED_SHORT => ix.iter().flat_map(|&i| (i as u16).to_ne_bytes()).collect(),
        _ => ix.iter().flat_map(|&i| i.to_ne_bytes()).collect(),
    };
    c.draw_elements(gl::TRIANGLES, ix.len() as i32, ty, &bytes[..]);
    assert_eq!(c.get_error(), gl::NO_ERROR);
}

fn expanded(c: &mut Context, n: usize, r0: usize) {
    let (pos, col) = grid(n);
    let ix = cells(n, r0);
    let p: Vec<f32> = ix
        .iter()
        .flat_map(|&i| [pos[2 * i as usize], pos[2 * i as usize + 1]])
        .collect();
    let k: Vec<u8> = ix
        .iter()
        .flat_map(|&i| col[4 * i as usize..4 * i as usize + 4].to_vec())
        .collect();
    c.enable_client_state(gl::VERTEX_ARRAY);
    c.vertex_pointer(2, gl::FLOAT, 0, &p);
    c.enable_client_state(gl::COLOR_ARRAY);
    c.color_pointer(4, gl::UNSIGNED_BYTE, 0, &k);
    c.draw_arrays(gl::TRIANGLES, 0, ix.len() as i32);
    assert_eq!(c.get_error(), gl::NO_ERROR);
}

#[test]
fn indexed_draws_match_expanded_arrays_after_other_draws() {
    for threads in [1, 2] {
        // (grid size, first row, index type): the smallest index is r0 * n.
        for (n, r0, ty) in [
            (12, 3, gl::UNSIGNED_BYTE),
            (90, 7, gl::UNSIGNED_SHORT),
            (160, 11, gl::UNSIGNED_INT),
            (9, 0, gl::UNSIGNED_INT),
        ] {
            let mut a = ctx(threads);
            // Something bigger first, so the reused buffers hold stale data.
            elements(&mut a, 200, 0, gl::UNSIGNED_INT);
            a.clear(gl::COLOR_BUFFER_BIT);
            elements(&mut a, n, r0, ty);
            let mut b = ctx(threads);
            expanded(&mut b, n, r0);
            assert!(
                a.framebuffer().color == b.framebuffer().color,
                "{threads} threads, grid {n}, first row {r0}"
            );
            let mut colours = b.framebuffer().color.clone();
            colours.sort();
            colours.dedup();
            assert!(colours.len() > 20, "grid {n}: {} colours", colours.len());
        }
    }
}
