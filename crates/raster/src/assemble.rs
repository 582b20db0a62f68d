//! Primitive assembly (GL 2.1 §2.6.1): vertex numbers → points, lines and triangles in GL's
//! order, with the provoking vertex of GL 2.1 table 2.12 (§2.14.7) for flat shading.

use crate::state::PrimitiveMode;

/// An assembled primitive. Vertex numbers index the draw's vertices (after element lookup).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Assembled {
    Point(u32),
    Line {
        v: [u32; 2],
        provoking: u32,
    },
    /// `edges` bit i set: edge (v[i], v[i+1 mod 3]) is a boundary edge of the original
    /// polygon (GL 2.1 §3.5.4 edge flags; interior edges of quads/polygons split into fans are
    /// not drawn in `PolygonMode::Line`).
    Tri {
        v: [u32; 3],
        provoking: u32,
        edges: u8,
    },
}

/// The vertex numbers referenced by a draw, and how many there are.
pub(crate) struct Elements<'a> {
    pub(crate) indices: Option<&'a [u32]>,
    pub(crate) len: usize,
    pub(crate) vertex_count: usize,
    /// `index_bounds(indices)` if known (`DrawCall::index_range`).
    pub(crate) bounds: Option<(u32, u32)>,
}

impl Elements<'_> {
    /// Vertex number of element `i`, `None` if it is out of range (the primitive is skipped).
    #[inline]
    fn get(&self, i: usize) -> Option<u32> {
        let v = match self.indices {
            Some(ix) => *ix.get(i)? as usize,
            None => i,
        };
        (v < self.vertex_count).then_some(v as u32)
    }

    /// The smallest and largest valid vertex numbers referenced, if any.
    pub(crate) fn range(&self) -> Option<(usize, usize)> {
        match self.indices {
            None => (self.len > 0).then(|| (0, self.len - 1)),
            Some(ix) => {
                // Usually every index is valid: the plain bounds, without the per-index filter.
                let bounds = match self.bounds {
                    Some(b) if self.len == ix.len() => Some(b),
                    _ => index_bounds(&ix[..self.len]),
                };
                match bounds {
                    None => return None,
                    Some((lo, hi)) if (hi as usize) < self.vertex_count => {
                        return Some((lo as usize, hi as usize));
                    }
                    Some(_) => {}
                }
                let valid = ix[..self.len]
                    .iter()
                    .map(|&v| v as usize)
                    .filter(|&v| v < self.vertex_count);
                let (lo, hi) = valid.fold((usize::MAX, 0), |(lo, hi), v| (lo.min(v), hi.max(v)));
                (lo != usize::MAX).then_some((lo, hi))
            }
        }
    }
}

/// The smallest and largest of `ix` (`None` if empty), in lanes of 16 that the compiler can
/// keep in vector registers (a big mesh has millions of indices, scanned once per draw). The
/// values are compared as i32 with the sign bit flipped (the order of u32): baseline x86-64
/// (SSE2) has a signed 32-bit vector compare but no unsigned min/max.
pub fn index_bounds(ix: &[u32]) -> Option<(u32, u32)> {
    const L: usize = 16;
    const FLIP: u32 = 1 << 31;
    let key = |v: u32| (v ^ FLIP) as i32;
    let (chunks, rest) = ix.as_chunks::<L>();
    let mut lo = [i32::MAX; L];
    let mut hi = [i32::MIN; L];
    for c in chunks {
        for k in 0..L {
            let x = key(c[k]);
            lo[k] = if x < lo[k] { x } else { lo[k] };
            hi[k] = if x > hi[k] { x } else { hi[k] };
        }
    }
    let lo = rest.iter().map(|&v| key(v)).chain(lo).min()?;
    let hi = rest.iter().map(|&v| key(v)).chain(hi).max()?;
    let unkey = |x: i32| x as u32 ^ FLIP;
    (!ix.is_empty()).then(|| (unkey(lo), unkey(hi)))
}

/// How many primitive *slots* `mode` has over `n` elements: slot k is the k-th primitive of
/// GL's order (quads and quad strips: the k-th quad, two triangles). A slot whose vertices are
/// out of range emits nothing, so any split of the slots keeps draw order.
pub(crate) fn slots(mode: PrimitiveMode, n: usize) -> usize {
    match mode {
        PrimitiveMode::Points => n,
        PrimitiveMode::Lines => n / 2,
        PrimitiveMode::LineStrip => n.saturating_sub(1),
        PrimitiveMode::LineLoop => {
            if n >= 2 {
                n
            } else {
                0
            }
        }
        PrimitiveMode::Triangles => n / 3,
        PrimitiveMode::TriangleStrip | PrimitiveMode::TriangleFan | PrimitiveMode::Polygon => {
            n.saturating_sub(2)
        }
        PrimitiveMode::Quads => n / 4,
        PrimitiveMode::QuadStrip => (n / 2).saturating_sub(1),
    }
}

/// Most primitives one slot emits.
pub(crate) fn prims_per_slot(mode: PrimitiveMode) -> usize {
    match mode {
        PrimitiveMode::Quads | PrimitiveMode::QuadStrip => 2,
        _ => 1,
    }
}

/// Calls `emit` for every primitive of `mode` over `el`, in GL order.
#[cfg(test)]
pub(crate) fn assemble(mode: PrimitiveMode, el: &Elements<'_>, emit: impl FnMut(Assembled)) {
    assemble_range(mode, el, 0..slots(mode, el.len), emit)
}

/// Calls `emit` for the primitives of slots `range` (see [`slots`]) of `mode` over `el`, in GL
/// order.
pub(crate) fn assemble_range(
    mode: PrimitiveMode,
    el: &Elements<'_>,
    range: std::ops::Range<usize>,
    mut emit: impl FnMut(Assembled),
) {
    let n = el.len;
    let range = range.start..range.end.min(slots(mode, n));
    let mut line = |a: usize, b: usize, p: usize| {
        if let (Some(a), Some(b), Some(p)) = (el.get(a), el.get(b), el.get(p)) {
            emit(Assembled::Line {
                v: [a, b],
                provoking: p,
            });
        }
    };
    match mode {
        PrimitiveMode::Points => {
            for i in range {
                if let Some(v) = el.get(i) {
                    emit(Assembled::Point(v));
                }
            }
            return;
        }
        PrimitiveMode::Lines => {
            for k in range {
                line(2 * k, 2 * k + 1, 2 * k + 1);
            }
            return;
        }
        PrimitiveMode::LineStrip | PrimitiveMode::LineLoop => {
            for k in range {
                if k + 1 < n {
                    line(k, k + 1, k + 1);
                } else {
                    // The closing segment's provoking vertex is the first vertex (table 2.12).
                    line(n - 1, 0, 0);
                }
            }
            return;
        }
        _ => {}
    }
    let g = |i: usize| el.get(i);
    let mut tri = |a: usize, b: usize, c: usize, p: usize, edges: u8| {
        if let (Some(a), Some(b), Some(c), Some(p)) = (g(a), g(b), g(c), g(p)) {
            emit(Assembled::Tri {
                v: [a, b, c],
                provoking: p,
                edges,
            });
        }
    };
    match mode {
        PrimitiveMode::Points
        | PrimitiveMode::Lines
        | PrimitiveMode::LineStrip
        | PrimitiveMode::LineLoop => {}
        PrimitiveMode::Triangles => match el.indices {
            // The common indexed case: whole triples of indices (the provoking vertex is the
            // third), no per-element lookup of the index slice.
            Some(ix) if 3 * range.end <= ix.len() => {
                let (triples, _) = ix[3 * range.start..3 * range.end].as_chunks::<3>();
                let count = el.vertex_count;
                for &[a, b, c] in triples {
                    if [a, b, c].iter().all(|&v| (v as usize) < count) {
                        emit(Assembled::Tri {
                            v: [a, b, c],
                            provoking: c,
                            edges: 0b111,
                        });
                    }
                }
            }
            _ => {
                for k in range {
                    tri(3 * k, 3 * k + 1, 3 * k + 2, 3 * k + 2, 0b111);
                }
            }
        },
        PrimitiveMode::TriangleStrip => {
            for k in range {
                // Odd triangles swap their first two vertices so every triangle keeps the
                // strip's winding (GL 2.1 §2.6.1).
                if k % 2 == 0 {
                    tri(k, k + 1, k + 2, k + 2, 0b111);
                } else {
                    tri(k + 1, k, k + 2, k + 2, 0b111);
                }
            }
        }
        PrimitiveMode::TriangleFan => {
            for k in range {
                tri(0, k + 1, k + 2, k + 2, 0b111);
            }
        }
        PrimitiveMode::Quads => {
            // Quad k is (4k, 4k+1, 4k+2, 4k+3), provoking vertex 4k+3; split along 4k–4k+2.
            for k in range {
                let b = 4 * k;
                tri(b, b + 1, b + 2, b + 3, 0b011);
                tri(b, b + 2, b + 3, b + 3, 0b110);
            }
        }
        PrimitiveMode::QuadStrip => {
            // Quad k is (2k, 2k+1, 2k+3, 2k+2) as a polygon, provoking vertex 2k+3.
            for k in range {
                let b = 2 * k;
                tri(b, b + 1, b + 3, b + 3, 0b011);
                tri(b, b + 3, b + 2, b + 3, 0b110);
            }
        }
        PrimitiveMode::Polygon => {
            // A fan from vertex 0; the provoking vertex of a polygon is its first.
            let m = n.saturating_sub(2);
            for k in range {
                let mut edges = 0b010;
                if k == 0 {
                    edges |= 0b001;
                }
                if k + 1 == m {
                    edges |= 0b100;
                }
                tri(0, k + 1, k + 2, 0, edges);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(mode: PrimitiveMode, n: usize) -> Vec<Assembled> {
        let mut out = Vec::new();
        assemble(
            mode,
            &Elements {
                indices: None,
                len: n,
                vertex_count: n,
                bounds: None,
            },
            |p| out.push(p),
        );
        out
    }

    #[test]
    fn strips_fans_quads_follow_gl_order() {
        use Assembled::Tri;
        assert_eq!(
            run(PrimitiveMode::TriangleStrip, 5),
            vec![
                Tri {
                    v: [0, 1, 2],
                    provoking: 2,
                    edges: 7
                },
                Tri {
                    v: [2, 1, 3],
                    provoking: 3,
                    edges: 7
                },
                Tri {
                    v: [2, 3, 4],
                    provoking: 4,
                    edges: 7
                },
            ]
        );
        assert_eq!(
            run(PrimitiveMode::QuadStrip, 4),
            vec![
                Tri {
                    v: [0, 1, 3],
                    provoking: 3,
                    edges: 3
                },
                Tri {
                    v: [0, 3, 2],
                    provoking: 3,
                    edges: 6
                }
            ]
        );
        assert_eq!(run(PrimitiveMode::Quads, 7).len(), 2);
        assert_eq!(
            run(PrimitiveMode::Polygon, 5)[2],
            Tri {
                v: [0, 3, 4],
                provoking: 0,
                edges: 6
            }
        );
        assert_eq!(run(PrimitiveMode::Triangles, 2), vec![]);
    }

    #[test]
    fn any_split_of_the_slots_gives_the_whole_in_order() {
        use PrimitiveMode::*;
        let ix: Vec<u32> = (0..23u32).map(|i| (i * 7) % 19).collect();
        for mode in [
            Points,
            Lines,
            LineStrip,
            LineLoop,
            Triangles,
            TriangleStrip,
            TriangleFan,
            Quads,
            QuadStrip,
            Polygon,
        ] {
            for len in [0, 1, 2, 3, 4, 5, 8, 23] {
                let el = Elements {
                    indices: Some(&ix),
                    len,
                    vertex_count: 17,
                    bounds: None,
                };
                let mut whole = Vec::new();
                assemble(mode, &el, |p| whole.push(p));
                let n = slots(mode, len);
                assert!(whole.len() <= n * prims_per_slot(mode), "{mode:?} {len}");
                for step in 1..4 {
                    let mut parts = Vec::new();
                    for k in (0..n).step_by(step) {
                        assemble_range(mode, &el, k..k + step, |p| parts.push(p));
                    }
                    assert_eq!(parts, whole, "{mode:?}, {len} elements, step {step}");
                }
            }
        }
        assert_eq!(run(LineLoop, 1), vec![]);
        assert_eq!(run(LineStrip, 5).len(), 4);
        assert_eq!(run(Points, 4).len(), 4);
    }

    #[test]
    fn line_loop_closes_with_first_vertex_provoking() {
        let l = run(PrimitiveMode::LineLoop, 3);
        assert_eq!(l.len(), 3);
        assert_eq!(
            l[2],
            Assembled::Line {
                v: [2, 0],
                provoking: 0
            }
        );
    }

    #[test]
    fn out_of_range_indices_skip_the_primitive() {
        let ix = [0, 1, 2, 0, 9, 2];
        let mut out = Vec::new();
        let el = Elements {
            indices: Some(&ix),
            len: 6,
            vertex_count: 3,
            bounds: None,
        };
        assemble(PrimitiveMode::Triangles, &el, |p| out.push(p));
        assert_eq!(out.len(), 1);
        assert_eq!(el.range(), Some((0, 2)));
    }

    #[test]
    fn index_bounds_and_ranges_match_a_plain_scan() {
        let mut seed = 12345u32;
        let mut next = move || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            seed
        };
        assert_eq!(super::index_bounds(&[]), None);
        assert_eq!(super::index_bounds(&[u32::MAX, 0, 7]), Some((0, u32::MAX)));
        let top = [u32::MAX; 40];
        assert_eq!(super::index_bounds(&top), Some((u32::MAX, u32::MAX)));
        let mut wide = [1u32 << 31; 40];
        wide[33] = (1 << 31) - 1;
        assert_eq!(super::index_bounds(&wide), Some(((1 << 31) - 1, 1 << 31)));
        for len in [1, 2, 15, 16, 17, 31, 32, 33, 100, 1000] {
            for spread in [1u32, 7, 1000, u32::MAX] {
                let ix: Vec<u32> = (0..len).map(|_| next() % spread.max(1)).collect();
                let lo = *ix.iter().min().unwrap();
                let hi = *ix.iter().max().unwrap();
                assert_eq!(super::index_bounds(&ix), Some((lo, hi)), "{len} {spread}");
                // Vertex counts around the largest index: the valid ones only.
                for vc in [hi as usize + 1, hi as usize, 3, 0] {
                    let el = Elements {
                        indices: Some(&ix),
                        len: ix.len(),
                        vertex_count: vc,
                        bounds: None,
                    };
                    let valid: Vec<usize> =
                        ix.iter().map(|&v| v as usize).filter(|&v| v < vc).collect();
                    let want = valid
                        .iter()
                        .min()
                        .map(|&lo| (lo, *valid.iter().max().unwrap()));
                    assert_eq!(el.range(), want, "{len} {spread} {vc}");
                    // Bounds passed by the caller: the same range, invalid indices or not.
                    let known = Elements {
                        bounds: Some((lo, hi)),
                        ..el
                    };
                    assert_eq!(known.range(), want, "known bounds {len} {spread} {vc}");
                }
            }
        }
    }
}
