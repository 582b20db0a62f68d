//! The fragment batch contract: 2x2 quads aligned to even pixels, helper lanes interpolated
//! like covered ones (so derivatives by lane differences work on edges), live masks, stats.

mod common;

use std::sync::{Arc, Mutex};

use common::*;
use vitrail_kernel::{
    FragmentKernel, IoKind, IoSlot, KernelEnv, KernelError, ProgramKernels, StageIo, soa_index,
};
use vitrail_raster::{Framebuffer, PrimitiveMode, Renderer};

/// Lane 0's gl_FragCoord.xy, the live bits, and the varying at the four lanes.
type Seen = ([f32; 2], u32, [[f32; 2]; 4]);

/// Records, for every quad it is given, lane 0's pixel, the live bits and the varying (the
/// window position of the pixel centre, interpolated) at all four lanes.
struct Recorder {
    io: StageIo,
    quads: usize,
    seen: Mutex<Vec<Seen>>,
}

impl FragmentKernel for Recorder {
    fn io(&self) -> &StageIo {
        &self.io
    }
    fn quads(&self) -> usize {
        self.quads
    }
    fn may_discard(&self) -> bool {
        false
    }
    fn writes_depth(&self) -> bool {
        false
    }
    fn run(
        &self,
        _: &KernelEnv<'_>,
        i: &[f32],
        o: &mut [f32],
        live: u32,
    ) -> Result<u32, KernelError> {
        let lanes = 4 * self.quads;
        let mut seen = self.seen.lock().unwrap();
        for q in 0..self.quads {
            let bits = (live >> (4 * q)) & 0xf;
            if bits == 0 {
                continue;
            }
            let frag = [
                i[soa_index(1, 0, 4 * q, lanes)],
                i[soa_index(1, 1, 4 * q, lanes)],
            ];
            let v = std::array::from_fn(|k| {
                [
                    i[soa_index(0, 0, 4 * q + k, lanes)],
                    i[soa_index(0, 1, 4 * q + k, lanes)],
                ]
            });
            seen.push((frag, bits, v));
        }
        o.fill(1.0);
        Ok(live)
    }
}

#[test]
fn helper_lanes_are_interpolated_and_quads_aligned() {
    let (w, h) = (40u32, 30u32);
    let slot = |kind| IoSlot {
        kind,
        components: 4,
    };
    let rec = Arc::new(Recorder {
        io: StageIo {
            inputs: vec![slot(IoKind::Location(16)), slot(IoKind::FragCoord)],
            outputs: vec![slot(IoKind::Location(0))],
        },
        quads: 3,
        seen: Mutex::new(Vec::new()),
    });
    // A user varying (location 16): not a colour, so not clamped to [0, 1].
    let vs = program(&[IoKind::Position, IoKind::Location(16)], &[], |_| None).vertex;
    let prog = ProgramKernels {
        vertex: vs,
        fragment: rec.clone(),
    };
    // The varying is each vertex's window position (w = 1, so interpolation is affine): at
    // every lane, covered or helper, it must equal that lane's pixel centre.
    // Positions on the 1/256 sub-pixel grid, so snapping does not move them.
    let snap = |v: f32| (v * 256.0).round() / 256.0;
    let tri = [(3.3f32, 2.7f32), (37.1, 9.4), (12.6, 27.9)].map(|(x, y)| (snap(x), snap(y)));
    let attribs: Vec<[f32; 4]> = tri
        .iter()
        .flat_map(|&(x, y)| [win(x, y, w, h), [x, y, 0.0, 1.0]])
        .collect();
    let mut fb = Framebuffer::new(w, h);
    let stats = draw(
        &Renderer::new(2).with_tile_size(16),
        &mut fb,
        &prog,
        &state(w, h),
        PrimitiveMode::Triangles,
        &attribs,
        None,
    );
    let seen = rec.seen.lock().unwrap();
    let mut partial = 0;
    let mut live_total = 0;
    for (frag, bits, v) in seen.iter() {
        // Lane 0 is the quad's lower-left pixel, at even coordinates.
        assert_eq!(
            ((frag[0] - 0.5) as i32 % 2, (frag[1] - 0.5) as i32 % 2),
            (0, 0),
            "{frag:?}"
        );
        for (k, lane) in v.iter().enumerate() {
            let want = [frag[0] + (k & 1) as f32, frag[1] + (k >> 1) as f32];
            assert!(
                (lane[0] - want[0]).abs() < 1e-3 && (lane[1] - want[1]).abs() < 1e-3,
                "lane {k} of quad {frag:?} (live {bits:04b}): {lane:?} vs {want:?}"
            );
        }
        partial += usize::from(*bits != 0xf);
        live_total += bits.count_ones() as u64;
    }
    assert!(partial > 10, "{partial} partial quads");
    assert_eq!(live_total, stats.fragments_shaded);
    assert_eq!(
        stats.fragments_written,
        fb.color.iter().filter(|p| p[0] == 255).count() as u64
    );
    assert_eq!(
        (
            stats.vertices_shaded,
            stats.primitives_in,
            stats.primitives_out
        ),
        (3, 1, 1)
    );
}

#[test]
fn stats_count_assembly_clipping_and_culling() {
    let (w, h) = (16u32, 16u32);
    let st = vitrail_raster::RasterState {
        cull: Some(vitrail_raster::Face::Back),
        ..state(w, h)
    };
    // A counter-clockwise triangle, a clockwise one (culled), and one crossing the near plane
    // with one vertex out (clipped into a quad → 2 fan triangles).
    let mut pos = vec![
        win(1.0, 1.0, w, h),
        win(8.0, 1.0, w, h),
        win(1.0, 8.0, w, h),
        win(9.0, 9.0, w, h),
        win(9.0, 15.0, w, h),
        win(15.0, 9.0, w, h),
    ];
    pos.extend([
        [-0.5, -0.5, 0.0, 1.0],
        [0.5, -0.5, 0.0, 1.0],
        [0.0, 0.5, -3.0, 1.0],
    ]);
    let mut fb = Framebuffer::new(w, h);
    let s = draw(
        &Renderer::new(1),
        &mut fb,
        &const_program([1.0; 4]),
        &st,
        PrimitiveMode::Triangles,
        &pos,
        None,
    );
    assert_eq!(
        (s.vertices_shaded, s.primitives_in, s.primitives_out),
        (9, 3, 3)
    );
}

#[test]
fn kernel_errors_propagate_and_bad_batch_shapes_are_refused() {
    struct Failing(StageIo);
    impl FragmentKernel for Failing {
        fn io(&self) -> &StageIo {
            &self.0
        }
        fn quads(&self) -> usize {
            1
        }
        fn may_discard(&self) -> bool {
            false
        }
        fn writes_depth(&self) -> bool {
            false
        }
        fn run(
            &self,
            _: &KernelEnv<'_>,
            _: &[f32],
            _: &mut [f32],
            _: u32,
        ) -> Result<u32, KernelError> {
            Err(KernelError::LoopBudget)
        }
    }
    let (w, h) = (64u32, 64u32);
    let vs = const_program([1.0; 4]).vertex;
    let io = StageIo {
        inputs: vec![],
        outputs: vec![IoSlot {
            kind: IoKind::Location(0),
            components: 4,
        }],
    };
    let prog = ProgramKernels {
        vertex: vs.clone(),
        fragment: Arc::new(Failing(io)),
    };
    let pos = [
        [-1.0, -1.0, 0.0, 1.0],
        [3.0, -1.0, 0.0, 1.0],
        [-1.0, 3.0, 0.0, 1.0],
    ];
    let st = state(w, h);
    let call = |p| vitrail_raster::DrawCall {
        mode: PrimitiveMode::Triangles,
        attribs: &pos,
        vertex_count: 3,
        indices: None,
        index_range: None,
        kernels: p,
        env: env(),
        state: &st,
    };
    let mut fb = Framebuffer::new(w, h);
    for threads in [1, 2, 4] {
        assert_eq!(
            Renderer::new(threads)
                .with_tile_size(8)
                .draw(&mut fb, &call(&prog)),
            Err(KernelError::LoopBudget)
        );
    }
    // 9 quads would not fit the u32 live mask.
    let wide = program_with(&[IoKind::Position], &[], 4, 9, false, false, |_| {
        Some([1.0; 4])
    });
    assert!(matches!(
        Renderer::new(1).draw(&mut fb, &call(&wide)),
        Err(KernelError::Internal(_))
    ));
}
