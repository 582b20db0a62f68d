//! The C view of [`vitrail_kernel::KernelEnv`] that compiled kernels receive, and the Rust
//! helpers they call (transcendental math, texture sampling).
//!
//! The kernel crate's `KernelEnv` holds Rust slices; JIT code needs fixed offsets, so each call
//! builds a [`JitEnv`] on the stack. Its field offsets are read from `offset_of!` when code is
//! generated (Wasmtime's `vmoffsets` idea), never written twice by hand.

use std::mem::offset_of;
use std::panic::{AssertUnwindSafe, catch_unwind};

use vitrail_kernel::texture::{
    Lod, TexClass, TextureUnit, sample_quad, sample_quad_soa, sample_quad_soa_fast,
    sample_quad_soa_incomplete,
};
use vitrail_kernel::{KernelEnv, SamplerKind};

/// `JitEnv::abort` values.
pub(crate) const ABORT_NONE: u32 = 0;
pub(crate) const ABORT_LOOP_BUDGET: u32 = 1;
pub(crate) const ABORT_HELPER_PANIC: u32 = 2;
/// A uniform `pow` exponent is 0, ±∞ or NaN, which the code assumed it is not
/// (`codegen::Target::pow_fast`): its outputs are unspecified, the batch is to be run again
/// on code without the assumption. The call itself runs to its end.
pub(crate) const ABORT_POW_EXPONENT: u32 = 3;

/// What a kernel call reads besides its lane buffers. Built per call from a `KernelEnv`.
#[repr(C)]
pub(crate) struct JitEnv {
    pub(crate) legacy: *const u8,
    pub(crate) uniforms: *const u8,
    pub(crate) uniforms_len: usize,
    pub(crate) units: *const TextureUnit,
    pub(crate) units_len: usize,
    pub(crate) loop_budget: u64,
    /// Set by helpers (and by the loop-budget check) to stop the batch; see `ABORT_*`.
    pub(crate) abort: u32,
}

pub(crate) const OFF_LEGACY: i32 = offset_of!(JitEnv, legacy) as i32;
pub(crate) const OFF_UNIFORMS: i32 = offset_of!(JitEnv, uniforms) as i32;
pub(crate) const OFF_LOOP_BUDGET: i32 = offset_of!(JitEnv, loop_budget) as i32;
pub(crate) const OFF_ABORT: i32 = offset_of!(JitEnv, abort) as i32;

impl JitEnv {
    pub(crate) fn new(env: &KernelEnv<'_>) -> JitEnv {
        JitEnv {
            legacy: env.legacy.as_bytes().as_ptr(),
            uniforms: env.uniforms.as_ptr(),
            uniforms_len: env.uniforms.len(),
            units: env.units.as_ptr(),
            units_len: env.units.len(),
            loop_budget: env.loop_budget,
            abort: ABORT_NONE,
        }
    }
}

/// Transcendental functions computed by Rust (`f32` methods, correctly rounded or within a few
/// ULP), once per component for all lanes of a call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub(crate) enum MathOp {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Exp,
    Exp2,
    Log,
    Log2,
    Pow,
}

const MATH_OPS: [MathOp; 18] = [
    MathOp::Sin,
    MathOp::Cos,
    MathOp::Tan,
    MathOp::Asin,
    MathOp::Acos,
    MathOp::Atan,
    MathOp::Atan2,
    MathOp::Sinh,
    MathOp::Cosh,
    MathOp::Tanh,
    MathOp::Asinh,
    MathOp::Acosh,
    MathOp::Atanh,
    MathOp::Exp,
    MathOp::Exp2,
    MathOp::Log,
    MathOp::Log2,
    MathOp::Pow,
];

pub(crate) fn math_scalar(op: MathOp, a: f32, b: f32) -> f32 {
    use vitrail_kernel::math as km;
    // The kernel crate's helpers, shared with the interpreter so both executors agree bit for
    // bit on these functions (accuracy bounds stated there).
    match op {
        MathOp::Sin => km::sin(a),
        MathOp::Cos => km::cos(a),
        MathOp::Tan => km::tan(a),
        MathOp::Asin => km::asin(a),
        MathOp::Acos => km::acos(a),
        MathOp::Atan => km::atan(a),
        // GLSL atan(y, x): `a` is y.
        MathOp::Atan2 => km::atan2(a, b),
        MathOp::Sinh => a.sinh(),
        MathOp::Cosh => a.cosh(),
        MathOp::Tanh => a.tanh(),
        MathOp::Asinh => a.asinh(),
        MathOp::Acosh => a.acosh(),
        MathOp::Atanh => a.atanh(),
        MathOp::Exp => km::exp(a),
        MathOp::Exp2 => km::exp2(a),
        MathOp::Log => km::log(a),
        MathOp::Log2 => km::log2(a),
        MathOp::Pow => km::pow(a, b),
    }
}

/// `out[i] = op(a[i], b[i])` for `n` lanes. `b` is read only by two-argument ops.
pub(crate) extern "C" fn math_helper(op: u32, a: *const f32, b: *const f32, out: *mut f32, n: u32) {
    let Some(&op) = MATH_OPS.get(op as usize) else {
        return;
    };
    for i in 0..n as usize {
        // SAFETY: generated code passes stack buffers of `n` f32 each for a, b and out.
        unsafe {
            let bv = if matches!(op, MathOp::Atan2 | MathOp::Pow) {
                *b.add(i)
            } else {
                0.0
            };
            *out.add(i) = math_scalar(op, *a.add(i), bv);
        }
    }
}

pub(crate) const SAMPLER_KINDS: [SamplerKind; 6] = [
    SamplerKind::D1,
    SamplerKind::D2,
    SamplerKind::D3,
    SamplerKind::Cube,
    SamplerKind::Shadow1D,
    SamplerKind::Shadow2D,
];

/// `SampleBuf` float offsets: coordinates SoA (4 components × 4 lanes), LOD or bias per lane,
/// result SoA (4 components × 4 lanes).
pub(crate) const SB_COORDS: i32 = 0;
pub(crate) const SB_LOD: i32 = 16;
pub(crate) const SB_OUT: i32 = 20;
pub(crate) const SB_FLOATS: u32 = 36;

/// `lod_mode`: 0 implicit with bias (fragment `Auto`/`Bias`), 1 explicit LOD.
pub(crate) const LOD_IMPLICIT: u32 = 0;
pub(crate) const LOD_EXPLICIT: u32 = 1;

/// Sample one quad through `vitrail_kernel::texture::sample_quad`. The texture unit number is
/// the i32 at `unit_offset` in the uniform arena; a panic inside sampling is caught and turned
/// into an abort code (no unwinding through JIT frames).
pub(crate) extern "C" fn sample_helper(
    env: *mut JitEnv,
    unit_offset: u32,
    kind: u32,
    lod_mode: u32,
    buf: *mut f32,
) {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `env` is the JitEnv built by `run` for this call, alive for its duration.
        let env = unsafe { &*env };
        // SAFETY: generated code passes a stack buffer of SB_FLOATS f32.
        let buf = unsafe { std::slice::from_raw_parts_mut(buf, SB_FLOATS as usize) };
        let off = unit_offset as usize;
        let unit_no = if off + 4 <= env.uniforms_len {
            // SAFETY: bounds checked against the arena length just above.
            let bytes = unsafe { std::slice::from_raw_parts(env.uniforms.add(off), 4) };
            i32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])
        } else {
            -1
        };
        let unit = if unit_no >= 0 && (unit_no as usize) < env.units_len {
            // SAFETY: index checked against the slice length the env was built from.
            Some(unsafe { &*env.units.add(unit_no as usize) })
        } else {
            None
        };
        let kind = SAMPLER_KINDS
            .get(kind as usize)
            .copied()
            .unwrap_or(SamplerKind::D2);
        let mut coords = [[0.0f32; 4]; 4];
        for (lane, c) in coords.iter_mut().enumerate() {
            for (comp, v) in c.iter_mut().enumerate() {
                *v = buf[comp * 4 + lane];
            }
        }
        let mut lod4 = [0.0f32; 4];
        lod4.copy_from_slice(&buf[SB_LOD as usize..SB_LOD as usize + 4]);
        let lod = if lod_mode == LOD_EXPLICIT {
            Lod::Explicit(lod4)
        } else {
            Lod::Implicit { bias: lod4 }
        };
        let mut out = [[0.0f32; 4]; 4];
        sample_quad(unit, kind, &coords, lod, &mut out);
        for (lane, texel) in out.iter().enumerate() {
            for (comp, v) in texel.iter().enumerate() {
                buf[SB_OUT as usize + comp * 4 + lane] = *v;
            }
        }
    }));
    if result.is_err() {
        // SAFETY: as above; the closure no longer borrows env.
        unsafe { (*env).abort = ABORT_HELPER_PANIC };
    }
}

/// `TexClass` as a const generic parameter of [`sample_baked`].
const CLASS_INCOMPLETE: u32 = 0;
const CLASS_FAST: u32 = 1;
const CLASS_GENERAL: u32 = 2;

/// The specialised sampling entry: the texture unit number `unit` is baked into the calling
/// code (the kernel's `call` checked it against the units slice once per call), the sampler
/// kind (index `K` of [`SAMPLER_KINDS`]), LOD mode `M` and texture class `C` are compile-time
/// constants, and the buffer is used in the JIT's SoA layout as is (`sample_quad_soa*`). Same
/// signature as [`sample_helper`]; the two middle arguments are unused.
extern "C" fn sample_baked<const K: usize, const M: u32, const C: u32>(
    env: *mut JitEnv,
    unit: u32,
    _kind: u32,
    _mode: u32,
    buf: *mut f32,
) {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `env` is the JitEnv built by `call` for this call, alive for its duration;
        // `call` refused the call unless every baked unit number is below `units_len`.
        let unit = unsafe { &*(*env).units.add(unit as usize) };
        // SAFETY: generated code passes a stack buffer of SB_FLOATS f32: coordinates at
        // SB_COORDS (16), LOD at SB_LOD (4), result at SB_OUT (16), not overlapping.
        let (coords, lod4, out) = unsafe {
            (
                &*(buf.add(SB_COORDS as usize) as *const [f32; 16]),
                *(buf.add(SB_LOD as usize) as *const [f32; 4]),
                &mut *(buf.add(SB_OUT as usize) as *mut [f32; 16]),
            )
        };
        let kind = SAMPLER_KINDS[K];
        let lod = if M == LOD_EXPLICIT {
            Lod::Explicit(lod4)
        } else {
            Lod::Implicit { bias: lod4 }
        };
        match C {
            CLASS_INCOMPLETE => sample_quad_soa_incomplete(unit, kind, coords, lod, out),
            CLASS_FAST => sample_quad_soa_fast(unit, kind, coords, lod, out),
            _ => sample_quad_soa(Some(unit), kind, coords, lod, out),
        }
    }));
    if result.is_err() {
        // SAFETY: as above; the closure no longer borrows env.
        unsafe { (*env).abort = ABORT_HELPER_PANIC };
    }
}

macro_rules! baked_table {
    ($($k:literal),*) => {
        [$([
            [
                sample_baked::<$k, LOD_IMPLICIT, CLASS_INCOMPLETE> as *const (),
                sample_baked::<$k, LOD_IMPLICIT, CLASS_FAST> as *const (),
                sample_baked::<$k, LOD_IMPLICIT, CLASS_GENERAL> as *const (),
            ],
            [
                sample_baked::<$k, LOD_EXPLICIT, CLASS_INCOMPLETE> as *const (),
                sample_baked::<$k, LOD_EXPLICIT, CLASS_FAST> as *const (),
                sample_baked::<$k, LOD_EXPLICIT, CLASS_GENERAL> as *const (),
            ],
        ]),*]
    };
}

/// The [`sample_baked`] instance for a sampler kind, LOD mode and texture class.
pub(crate) fn specialised_helper(kind: SamplerKind, mode: u32, class: TexClass) -> *const () {
    let table: [[[*const (); 3]; 2]; 6] = baked_table!(0, 1, 2, 3, 4, 5);
    let k = SAMPLER_KINDS.iter().position(|&x| x == kind).unwrap_or(1);
    let m = usize::from(mode == LOD_EXPLICIT);
    let c = match class {
        TexClass::Incomplete => CLASS_INCOMPLETE,
        TexClass::Fast => CLASS_FAST,
        TexClass::General => CLASS_GENERAL,
    } as usize;
    table[k][m][c]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn env_layout_is_pinned() {
        // The generated code bakes these offsets in; a change here must be deliberate.
        assert_eq!(OFF_LEGACY, 0);
        assert_eq!(OFF_UNIFORMS, 8);
        assert_eq!(offset_of!(JitEnv, uniforms_len), 16);
        assert_eq!(offset_of!(JitEnv, units), 24);
        assert_eq!(offset_of!(JitEnv, units_len), 32);
        assert_eq!(OFF_LOOP_BUDGET, 40);
        assert_eq!(OFF_ABORT, 48);
    }

    #[test]
    fn math_helper_ops_follow_the_table() {
        let a = [0.5f32, 1.0, 2.0, 3.0];
        let b = [2.0f32; 4];
        let mut out = [0.0f32; 4];
        math_helper(
            MathOp::Pow as u32,
            a.as_ptr(),
            b.as_ptr(),
            out.as_mut_ptr(),
            4,
        );
        assert_eq!(out, [0.25, 1.0, 4.0, 9.0]);
        math_helper(
            MathOp::Atan2 as u32,
            a.as_ptr(),
            b.as_ptr(),
            out.as_mut_ptr(),
            1,
        );
        assert_eq!(out[0], 0.5f32.atan2(2.0));
        for (i, op) in MATH_OPS.iter().enumerate() {
            assert_eq!(*op as usize, i);
        }
    }
}
