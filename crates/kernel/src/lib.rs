//! The kernel contract: what the rasterizer (`vitrail-raster`) calls and both executors
//! (`vitrail-interp`, `vitrail-jit`) implement.
//!
//! It owns the batch shape and slot numbering ([`abi`]), the legacy GL state block
//! ([`state`]), texture objects and sampling ([`texture`]) and the math helpers with stated
//! accuracy ([`math`]). It knows nothing of naga or GL enums.
#![allow(
    unsafe_code,
    reason = "the ABI types are viewed as bytes; each block has a SAFETY line"
)]

pub mod abi;
pub mod math;
pub mod state;
pub mod texture;

pub use abi::*;
pub use state::LegacyState;
pub use texture::{Lod, Texture, TextureUnit};

/// The layout rule of the user-uniform arena, followed by the front end (which assigns offsets
/// and writes `glUniform*` values) and by both executors (which read them). It is std140
/// (GLSL 4.50 §7.6.2.2), computed from the type — never from naga's `StructMember::offset` or
/// `Array::stride` of loose uniforms, which follow other rules:
///
/// * each uniform global starts at its own offset, aligned to 16 bytes;
/// * scalars are 4 bytes, aligned 4 (`float` f32, `int` i32, `bool` i32 0/1, a sampler the i32
///   texture unit);
/// * `vec2` is 8 bytes aligned 8, `vec3` 12 aligned 16, `vec4` 16 aligned 16 (same for ivec/bvec);
/// * a matrix `matCxR` is C columns `vecR`, column `c` at `c * 16`; size `C * 16`, aligned 16;
/// * an array has stride = element size rounded up to 16, aligned 16;
/// * a struct is aligned 16, each member at the next offset aligned for it, size rounded up to 16.
pub const ARENA_LAYOUT: &str = "std140 from the type";
