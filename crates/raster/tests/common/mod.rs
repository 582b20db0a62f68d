//! Mock kernels for the rasterizer tests: scalar Rust closures behind the kernel traits, so the
//! tests exercise `vitrail-raster` alone.
#![allow(
    dead_code,
    unreachable_pub,
    reason = "each test binary uses a different subset"
)]

use std::sync::Arc;

use vitrail_kernel::{
    FragmentKernel, IoKind, IoSlot, KernelEnv, KernelError, LegacyState, ProgramKernels, StageIo,
    VertexKernel, soa_index,
};
use vitrail_raster::{
    DrawCall, DrawStats, Framebuffer, PrimitiveMode, RasterState, Rect, Renderer,
};

fn slot(kind: IoKind) -> IoSlot {
    IoSlot {
        kind,
        components: 4,
    }
}

/// A vertex kernel copying input slot i to output slot i (the outputs' kinds say what they are).
pub struct PassVs {
    io: StageIo,
    lanes: usize,
}

impl VertexKernel for PassVs {
    fn io(&self) -> &StageIo {
        &self.io
    }
    fn lanes(&self) -> usize {
        self.lanes
    }
    fn run(
        &self,
        _: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        count: usize,
    ) -> Result<(), KernelError> {
        assert!(count <= self.lanes);
        for s in 0..self.io.outputs.len() {
            for c in 0..4 {
                for l in 0..count {
                    outputs[soa_index(s, c, l, self.lanes)] =
                        inputs[soa_index(s, c, l, self.lanes)];
                }
            }
        }
        Ok(())
    }
}

/// Per-lane fragment function: the input slots of one lane → colour, or `None` to discard.
pub type FsFn = dyn Fn(&[[f32; 4]]) -> Option<[f32; 4]> + Send + Sync;

pub struct MockFs {
    io: StageIo,
    quads: usize,
    f: Box<FsFn>,
    may_discard: bool,
}

impl FragmentKernel for MockFs {
    fn io(&self) -> &StageIo {
        &self.io
    }
    fn quads(&self) -> usize {
        self.quads
    }
    fn may_discard(&self) -> bool {
        self.may_discard
    }
    fn writes_depth(&self) -> bool {
        self.io.output(IoKind::FragDepth).is_some()
    }
    fn run(
        &self,
        _: &KernelEnv<'_>,
        inputs: &[f32],
        outputs: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError> {
        let lanes = 4 * self.quads;
        let n_in = self.io.inputs.len();
        let mut survivors = 0;
        let mut lane_in = vec![[0.0f32; 4]; n_in];
        for l in 0..lanes {
            for (s, v) in lane_in.iter_mut().enumerate() {
                *v = std::array::from_fn(|c| inputs[soa_index(s, c, l, lanes)]);
            }
            // Helper lanes run too, as the contract says.
            if let Some(color) = (self.f)(&lane_in) {
                if live & (1 << l) != 0 {
                    survivors |= 1 << l;
                }
                for c in 0..4 {
                    outputs[soa_index(0, c, l, lanes)] = color[c];
                }
                if self.io.outputs.len() > 1 {
                    // FragDepth test shaders: depth = input 0's z component.
                    outputs[soa_index(1, 0, l, lanes)] = lane_in[0][2];
                }
            }
        }
        Ok(survivors)
    }
}

/// A program: VS outputs of the given kinds (attribute slot i feeds output i), FS inputs of the
/// given kinds and a per-lane function.
pub fn program(
    vs_out: &[IoKind],
    fs_in: &[IoKind],
    f: impl Fn(&[[f32; 4]]) -> Option<[f32; 4]> + Send + Sync + 'static,
) -> ProgramKernels {
    program_with(vs_out, fs_in, 4, 2, false, false, f)
}

pub fn program_with(
    vs_out: &[IoKind],
    fs_in: &[IoKind],
    vs_lanes: usize,
    fs_quads: usize,
    may_discard: bool,
    writes_depth: bool,
    f: impl Fn(&[[f32; 4]]) -> Option<[f32; 4]> + Send + Sync + 'static,
) -> ProgramKernels {
    let vs = PassVs {
        io: StageIo {
            inputs: (0..vs_out.len() as u32)
                .map(|i| slot(IoKind::Location(i)))
                .collect(),
            outputs: vs_out.iter().map(|&k| slot(k)).collect(),
        },
        lanes: vs_lanes,
    };
    let mut outputs = vec![slot(IoKind::Location(0))];
    if writes_depth {
        outputs.push(slot(IoKind::FragDepth));
    }
    let fs = MockFs {
        io: StageIo {
            inputs: fs_in.iter().map(|&k| slot(k)).collect(),
            outputs,
        },
        quads: fs_quads,
        f: Box::new(f),
        may_discard,
    };
    ProgramKernels {
        vertex: Arc::new(vs),
        fragment: Arc::new(fs),
    }
}

/// The common case: VS (position, colour) → FS outputs its interpolated colour.
pub fn color_program() -> ProgramKernels {
    program(
        &[IoKind::Position, IoKind::Location(0)],
        &[IoKind::Location(0)],
        |i| Some(i[0]),
    )
}

/// Position only; the FS outputs a constant colour.
pub fn const_program(rgba: [f32; 4]) -> ProgramKernels {
    program(&[IoKind::Position], &[], move |_| Some(rgba))
}

/// State with the viewport covering `w` x `h`.
pub fn state(w: u32, h: u32) -> RasterState {
    RasterState {
        viewport: Rect::new(0, 0, w, h),
        ..RasterState::default()
    }
}

/// Additive blending (ONE, ONE), to count how many times each pixel is hit.
pub fn additive(mut s: RasterState) -> RasterState {
    s.blend = Some(vitrail_raster::Blend {
        src_rgb: vitrail_raster::BlendFactor::One,
        dst_rgb: vitrail_raster::BlendFactor::One,
        src_alpha: vitrail_raster::BlendFactor::One,
        dst_alpha: vitrail_raster::BlendFactor::One,
        ..Default::default()
    });
    s
}

/// Window coordinates (for a viewport at the origin of `w` x `h`) → clip coordinates, w = 1.
pub fn win(x: f32, y: f32, w: u32, h: u32) -> [f32; 4] {
    [x / w as f32 * 2.0 - 1.0, y / h as f32 * 2.0 - 1.0, 0.0, 1.0]
}

pub fn legacy() -> &'static LegacyState {
    static L: std::sync::OnceLock<LegacyState> = std::sync::OnceLock::new();
    L.get_or_init(LegacyState::default)
}

pub fn env() -> KernelEnv<'static> {
    KernelEnv {
        legacy: legacy(),
        uniforms: &[],
        units: &[],
        loop_budget: vitrail_kernel::DEFAULT_LOOP_BUDGET,
    }
}

/// Draw `attribs` (AoS, `slots` per vertex) with `mode`.
pub fn draw(
    r: &Renderer,
    fb: &mut Framebuffer,
    prog: &ProgramKernels,
    st: &RasterState,
    mode: PrimitiveMode,
    attribs: &[[f32; 4]],
    indices: Option<&[u32]>,
) -> DrawStats {
    let slots = prog.vertex.io().inputs.len();
    let call = DrawCall {
        mode,
        attribs,
        vertex_count: attribs.len() / slots,
        indices,
        index_range: None,
        kernels: prog,
        env: env(),
        state: st,
    };
    r.draw(fb, &call).expect("draw")
}

/// Red channel of every pixel, bottom row first.
pub fn reds(fb: &Framebuffer) -> Vec<u8> {
    fb.color.iter().map(|p| p[0]).collect()
}

/// A picture of the red channel (one char per pixel, top row first) for failure messages.
pub fn picture(fb: &Framebuffer) -> String {
    let mut s = String::new();
    for y in (0..fb.height).rev() {
        for x in 0..fb.width {
            let r = fb.color_at(x, y).unwrap()[0];
            s.push(match r {
                0 => '.',
                1 => '1',
                2 => '2',
                255 => '#',
                _ => '+',
            });
        }
        s.push('\n');
    }
    s
}

/// Small deterministic generator for test geometry.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next_f32(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }
}
