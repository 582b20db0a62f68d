//! The side-by-side loop: per scene, time-to-first-frame on each renderer, a warm-up, then
//! `frames` rounds in which every renderer draws one frame (the order flips each round so
//! neither side always runs right after the other's cache pollution).
//!
//! What is timed, on both sides, with `std::time::Instant` around the calls:
//! * **first frame**: from before the scene loader's `init` (glCreateShader … glLinkProgram,
//!   buffer and texture uploads, uniforms) to after frame 0 is drawn and read back. Context and
//!   framebuffer creation are not included (EGL display/context setup is not shader work).
//!   llvmpipe compiles its shader variants lazily at the first draw, so they are inside this.
//! * **a frame**: the loader's `draw` (glClear, matrices, lights, uniforms, glDrawElements),
//!   then `glFinish` and `glReadPixels` of the whole RGBA8 framebuffer into a reused buffer.

use std::time::{Duration, Instant};

use vitrail_scene::{FrameTime, Loaded, Scene};

use crate::lines::{Line, Side};
use crate::stats::Summary;

/// One renderer under test, holding its context between frames.
pub trait Renderer {
    fn side(&self) -> Side;
    /// Creates the context (untimed), then times compile + upload + frame 0 + read-back.
    fn first_frame(&mut self, scene: &Scene) -> Result<Duration, String>;
    /// Times frame `k` (draw + finish + read-back). `first_frame` must have succeeded.
    fn frame(&mut self, scene: &Scene, k: u32) -> Result<Duration, String>;
    /// The last frame read back (RGBA8, bottom row first).
    fn pixels(&self) -> &[u8];
}

/// Percentage of pixels whose largest channel difference exceeds 3/255 (DESIGN.md's image
/// tolerance, without the neighbour forgiveness): a sanity check that both sides drew the same
/// picture, so a ratio is not the speed of drawing nothing. `None` for different sizes.
pub fn mismatch_percent(a: &[u8], b: &[u8]) -> Option<f64> {
    if a.len() != b.len() || a.is_empty() || !a.len().is_multiple_of(4) {
        return None;
    }
    let bad = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| {
            p.iter()
                .zip(q.iter())
                .take(3)
                .any(|(x, y)| x.abs_diff(*y) > 3)
        })
        .count();
    Some(100.0 * bad as f64 / (a.len() / 4) as f64)
}

/// Which executor runs vitrail's shaders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Executor {
    Interp,
    Jit,
}

impl Executor {
    pub fn as_str(self) -> &'static str {
        match self {
            Executor::Interp => "interp",
            Executor::Jit => "jit",
        }
    }
}

/// vitrail through `vitrail_gl::Context`, as `vitrail render` drives it.
pub struct Vitrail {
    threads: usize,
    executor: Executor,
    size: [u32; 2],
    ctx: Option<vitrail_gl::Context>,
    loaded: Option<Loaded>,
    rows: Vec<u8>,
}

impl Vitrail {
    /// A renderer on `threads` rasterizer threads with `executor` running the shaders.
    pub fn new(threads: usize, executor: Executor) -> Vitrail {
        Vitrail {
            threads,
            executor,
            size: [0, 0],
            ctx: None,
            loaded: None,
            rows: Vec::new(),
        }
    }

    fn read_back(&mut self) -> Result<(), String> {
        let ctx = self.ctx.as_mut().ok_or("vitrail: no context")?;
        ctx.finish();
        let [w, h] = self.size;
        self.rows = ctx.read_pixels(
            0,
            0,
            w as i32,
            h as i32,
            vitrail_gl::RGBA,
            vitrail_gl::UNSIGNED_BYTE,
        );
        match ctx.get_error() {
            0 => Ok(()),
            e => Err(format!(
                "vitrail: GL error {e:#06x}: {}",
                ctx.last_error_message().unwrap_or("")
            )),
        }
    }
}

impl Renderer for Vitrail {
    fn side(&self) -> Side {
        Side::Vitrail
    }

    fn first_frame(&mut self, scene: &Scene) -> Result<Duration, String> {
        let [w, h] = scene.desc.render.size;
        self.size = [w, h];
        let mut ctx = vitrail_gl::Context::new(w, h);
        ctx.set_threads(self.threads);
        ctx.set_executor(match self.executor {
            Executor::Interp => vitrail_gl::Executor::Interp,
            Executor::Jit => vitrail_gl::Executor::Jit,
        });
        let t0 = Instant::now();
        let loaded = vitrail_scene::init(scene, &mut ctx).map_err(|e| e.to_string())?;
        vitrail_scene::draw(scene, &loaded, &mut ctx, FrameTime::still());
        self.ctx = Some(ctx);
        self.loaded = Some(loaded);
        self.read_back()?;
        Ok(t0.elapsed())
    }

    fn frame(&mut self, scene: &Scene, k: u32) -> Result<Duration, String> {
        let (Some(ctx), Some(loaded)) = (self.ctx.as_mut(), self.loaded.as_ref()) else {
            return Err("vitrail: frame before first_frame".into());
        };
        let t0 = Instant::now();
        vitrail_scene::draw(scene, loaded, ctx, frame_time(scene, k));
        self.read_back()?;
        Ok(t0.elapsed())
    }

    fn pixels(&self) -> &[u8] {
        &self.rows
    }
}

/// The clock of frame `k` (animated scenes move; still ones redraw the same image).
pub fn frame_time(scene: &Scene, k: u32) -> FrameTime {
    FrameTime::nth(k, scene.desc.animation.fps)
}

/// Triangles one frame of `scene` submits (before clipping and culling).
pub fn triangles(scene: &Scene) -> u64 {
    scene
        .objects
        .iter()
        .map(|o| {
            let n = o.mesh.draw_count() as u64;
            match o.mesh.primitive {
                vitrail_scene::Primitive::Triangles => n / 3,
                vitrail_scene::Primitive::TriangleStrip => n.saturating_sub(2),
            }
        })
        .sum()
}

/// How many frames to run.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    pub warmup: u32,
    pub frames: u32,
}

/// Runs one scene on every renderer, returning the lines to print (in print order).
pub fn run_scene(
    name: &str,
    scene: &Scene,
    plan: Plan,
    threads: usize,
    executor: Executor,
    renderers: &mut [&mut dyn Renderer],
) -> Result<Vec<Line>, String> {
    let mut out = vec![Line::Scene {
        name: name.to_owned(),
        size: scene.desc.render.size,
        triangles: triangles(scene),
        threads,
        executor: executor.as_str().to_owned(),
    }];
    for r in renderers.iter_mut() {
        let d = r.first_frame(scene)?;
        out.push(Line::FirstFrame {
            name: name.to_owned(),
            side: r.side(),
            ms: d.as_secs_f64() * 1e3,
        });
    }
    for k in 0..plan.warmup {
        for r in renderers.iter_mut() {
            r.frame(scene, 1 + k)?;
        }
    }
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); renderers.len()];
    let n = renderers.len();
    for k in 0..plan.frames {
        for i in 0..n {
            // Alternate the order every round.
            let j = if k % 2 == 0 { i } else { n - 1 - i };
            let d = renderers[j].frame(scene, 1 + plan.warmup + k)?;
            times[j].push(d);
        }
    }
    let mut medians = Vec::new();
    for (r, t) in renderers.iter().zip(&times) {
        let summary = Summary::of(t).ok_or("no frames measured (--frames 0?)")?;
        medians.push((r.side(), summary.median_ms));
        out.push(Line::Frame {
            name: name.to_owned(),
            side: r.side(),
            summary,
        });
    }
    if let [a, b] = renderers
        && let Some(pct) = mismatch_percent(a.pixels(), b.pixels())
    {
        out.push(Line::Mismatch {
            name: name.to_owned(),
            percent: pct,
        });
    }
    let get = |s: Side| medians.iter().find(|m| m.0 == s).map(|m| m.1);
    if let (Some(v), Some(l)) = (get(Side::Vitrail), get(Side::Llvmpipe))
        && v > 0.0
    {
        out.push(Line::Ratio {
            name: name.to_owned(),
            ratio: l / v,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A renderer whose frames take a known time, to check the bookkeeping without a clock.
    struct Fake {
        side: Side,
        ms: Vec<u64>,
        calls: Vec<u32>,
    }

    impl Renderer for Fake {
        fn side(&self) -> Side {
            self.side
        }
        fn first_frame(&mut self, _: &Scene) -> Result<Duration, String> {
            Ok(Duration::from_millis(100))
        }
        fn pixels(&self) -> &[u8] {
            match self.side {
                Side::Vitrail => &[0, 0, 0, 255, 10, 10, 10, 255],
                Side::Llvmpipe => &[0, 0, 3, 255, 10, 14, 10, 255],
            }
        }
        fn frame(&mut self, _: &Scene, k: u32) -> Result<Duration, String> {
            self.calls.push(k);
            let i = self.calls.len() - 1;
            Ok(Duration::from_millis(self.ms.get(i).copied().unwrap_or(1)))
        }
    }

    #[test]
    fn ratio_is_llvmpipe_over_vitrail_medians() {
        let scene = Scene::fragment_only();
        // 1 warm-up frame (ignored: 1000 ms) then 3 measured frames.
        let mut v = Fake {
            side: Side::Vitrail,
            ms: vec![1000, 4, 2, 3],
            calls: vec![],
        };
        let mut l = Fake {
            side: Side::Llvmpipe,
            ms: vec![1000, 6, 9, 12],
            calls: vec![],
        };
        let plan = Plan {
            warmup: 1,
            frames: 3,
        };
        let lines = run_scene(
            "q",
            &scene,
            plan,
            2,
            Executor::Interp,
            &mut [&mut v, &mut l],
        )
        .unwrap();
        assert_eq!(v.calls, vec![1, 2, 3, 4]);
        let Some(Line::Ratio { ratio, .. }) = lines.last() else {
            panic!("no ratio line: {lines:?}");
        };
        assert_eq!(*ratio, 9.0 / 3.0);
        // Pixel 0 differs by 3 (within tolerance), pixel 1 by 4: half the pixels mismatch.
        assert!(lines.contains(&Line::Mismatch {
            name: "q".into(),
            percent: 50.0
        }));
        assert!(lines.contains(&Line::Scene {
            name: "q".into(),
            size: scene.desc.render.size,
            triangles: 2,
            threads: 2,
            executor: "interp".into()
        }));
    }

    #[test]
    fn vitrail_draws_the_full_screen_quad() {
        // A lone fragment shader that writes a constant colour: every read-back pixel has it.
        let mut scene = Scene::fragment_only();
        scene.desc.render.size = [8, 6];
        scene.set_fragment_source(vitrail_scene::ShaderSource {
            name: "c.frag".into(),
            text: "void main() { gl_FragColor = vec4(1.0, 0.0, 1.0, 1.0); }".into(),
        });
        let mut v = Vitrail::new(1, Executor::Interp);
        v.first_frame(&scene).unwrap();
        v.frame(&scene, 1).unwrap();
        assert_eq!(mismatch_percent(v.pixels(), v.pixels()), Some(0.0));
        assert_eq!(mismatch_percent(v.pixels(), &[]), None);
        assert_eq!(v.pixels().len(), 8 * 6 * 4);
        assert!(v.pixels().chunks(4).all(|p| p == [255, 0, 255, 255]));
    }
}
