//! How the vertex stage's outputs feed the fragment stage's inputs: matched by
//! [`IoKind::Location`], with the built-ins (`gl_FragCoord`, `gl_FrontFacing`,
//! `gl_PointCoord`) computed by the rasterizer.

use vitrail_kernel::{IoKind, StageIo};

use crate::state::RasterState;

/// Varying locations of the colour built-ins (the front end's fixed table, notes §2.3).
pub(crate) const LOC_FRONT_COLOR: u32 = 0;
pub(crate) const LOC_BACK_COLOR: u32 = 1;
pub(crate) const LOC_FRONT_SECONDARY: u32 = 2;
pub(crate) const LOC_BACK_SECONDARY: u32 = 3;
pub(crate) const LOC_CLIP_VERTEX: u32 = 5;

/// Where one fragment-stage input slot comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum InSource {
    /// An interpolated varying. `front`/`back` are VS output slots (`None`: the VS does not
    /// write it, read (0, 0, 0, 1)); `back` differs from `front` only for two-sided colours.
    /// `flat`: take the provoking vertex's value (GL 2.1 §2.14.7, colours only).
    Varying {
        front: Option<usize>,
        back: Option<usize>,
        flat: bool,
    },
    FragCoord,
    FrontFacing,
    PointCoord,
    /// An input the rasterizer does not provide (e.g. a FS reading `gl_FragDepth`): zeros.
    Zero,
}

/// The per-draw routing table, built once from both stages' slot tables.
#[derive(Clone, Debug)]
pub(crate) struct IoPlan {
    /// One entry per FS input slot.
    pub(crate) fs_inputs: Vec<InSource>,
    /// For each FS input slot that is a varying, where its components sit in a primitive's
    /// attribute table (the arena layout, see `setup::Prim::attrs`): `(offset, n)`, the
    /// offset in floats and the components the fragment kernel declares (1..=4; the others
    /// it never reads, so they are neither stored nor interpolated). `(0, 0)` for built-ins.
    pub(crate) varying_at: Vec<(usize, usize)>,
    /// Floats of one primitive's attribute table: `3 n` per varying.
    pub(crate) attr_floats: usize,
    pub(crate) vs_position: Option<usize>,
    pub(crate) vs_point_size: Option<usize>,
    pub(crate) vs_clip_vertex: Option<usize>,
    /// VS output slots holding colours (locations 0..=3), clamped to [0, 1] after the VS
    /// (GL 2.1 §2.14.6: vertex colour clamping is on for fixed-point colour buffers).
    pub(crate) vs_colors: Vec<usize>,
    pub(crate) fs_color: Option<usize>,
    pub(crate) fs_depth: Option<usize>,
}

impl IoPlan {
    pub(crate) fn new(vs: &StageIo, fs: &StageIo, state: &RasterState) -> Self {
        let mut fs_inputs = Vec::with_capacity(fs.inputs.len());
        let mut varying_at = Vec::with_capacity(fs.inputs.len());
        let mut attr_floats = 0;
        for slot in &fs.inputs {
            let src = match slot.kind {
                IoKind::Location(loc) => {
                    let front = vs.output(IoKind::Location(loc));
                    // GL 2.1 §2.15.3: with VERTEX_PROGRAM_TWO_SIDE, back-facing polygons take
                    // gl_BackColor / gl_BackSecondaryColor.
                    let back = match loc {
                        LOC_FRONT_COLOR if state.two_side => {
                            vs.output(IoKind::Location(LOC_BACK_COLOR))
                        }
                        LOC_FRONT_SECONDARY if state.two_side => {
                            vs.output(IoKind::Location(LOC_BACK_SECONDARY))
                        }
                        _ => front,
                    };
                    let flat = state.flat_shading && loc <= LOC_BACK_SECONDARY;
                    InSource::Varying { front, back, flat }
                }
                IoKind::FragCoord => InSource::FragCoord,
                IoKind::FrontFacing => InSource::FrontFacing,
                IoKind::PointCoord => InSource::PointCoord,
                IoKind::Position | IoKind::PointSize | IoKind::FragDepth => InSource::Zero,
            };
            if matches!(src, InSource::Varying { .. }) {
                let n = usize::from(slot.components).clamp(1, 4);
                varying_at.push((attr_floats, n));
                attr_floats += 3 * n;
            } else {
                varying_at.push((0, 0));
            }
            fs_inputs.push(src);
        }
        let vs_colors = vs
            .outputs
            .iter()
            .enumerate()
            .filter(|(_, s)| matches!(s.kind, IoKind::Location(l) if l <= LOC_BACK_SECONDARY))
            .map(|(i, _)| i)
            .collect();
        IoPlan {
            fs_inputs,
            varying_at,
            attr_floats,
            vs_position: vs.output(IoKind::Position),
            vs_point_size: vs.output(IoKind::PointSize),
            vs_clip_vertex: vs.output(IoKind::Location(LOC_CLIP_VERTEX)),
            vs_colors,
            fs_color: fs.output(IoKind::Location(0)),
            fs_depth: fs.output(IoKind::FragDepth),
        }
    }
}
