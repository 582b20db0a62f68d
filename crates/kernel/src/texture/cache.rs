//! What sampling derives from a texture object alone — completeness and the usable levels
//! ([`Shape`]), and the fast path's [`Plan`] — memoised per texture unit and target.
//!
//! A [`Texture`] is immutable once shared behind an `Arc` (the GL crate builds a new `Arc` for
//! any image or parameter change), so what is derived from it stays valid as long as the unit
//! samples *that* allocation. Each slot keeps a `Weak` to the texture it was computed for and is
//! used only when the texture being sampled is the same allocation: the `Weak` keeps the
//! allocation from being freed and reused for another texture, and while it exists
//! `Arc::get_mut` refuses and `Arc::make_mut` moves the value to a new allocation, so the value
//! at that address cannot have changed. A unit whose field is replaced after a lookup (the GL
//! crate builds fresh units per draw; tests may reassign) simply misses the slot: the info is
//! then derived again on every call, never reused from the old texture.

use std::sync::{Arc, OnceLock, Weak};

use super::Texture;
use super::complete::{self, Shape};
use super::fast::Plan;
use crate::abi::SamplerKind;

/// Everything a lookup of one texture as one sampler kind needs that does not depend on the
/// coordinates.
#[derive(Clone, Debug)]
pub(super) struct Info {
    /// `None`: the texture is incomplete for this lookup (GL 2.1 §3.8.10).
    pub(super) shape: Option<Shape>,
    /// `Some` when the lookup can take the four-lane fast path ([`super::fast`]).
    pub(super) fast: Option<Plan>,
}

impl Info {
    pub(super) fn new(tex: &Texture, kind: SamplerKind) -> Info {
        match complete::check(tex, kind) {
            None => Info {
                shape: None,
                fast: None,
            },
            Some(levels) => Info {
                shape: Some(levels.shape()),
                fast: Plan::new(tex, kind, &levels),
            },
        }
    }
}

#[derive(Clone, Debug)]
struct Entry {
    tex: Weak<Texture>,
    info: Info,
}

/// Memoised completeness and level information for the textures a [`TextureUnit`] samples,
/// one slot per target (the 1D and shadow-1D lookups share a slot, as do 2D and shadow 2D:
/// what is memoised depends only on the texture and the lookup's dimensionality; whether a
/// shadow lookup compares is decided per call). Filled on the first lookup of each target; opaque,
/// and always correct whatever the unit's fields are set to (see the module documentation), so
/// building a unit with `..TextureUnit::default()` and assigning its fields is fine.
///
/// [`TextureUnit`]: super::TextureUnit
#[derive(Clone, Debug, Default)]
pub struct UnitCache {
    slots: [OnceLock<Entry>; 4],
}

#[inline]
fn slot_of(kind: SamplerKind) -> usize {
    match kind {
        SamplerKind::D1 | SamplerKind::Shadow1D => 0,
        SamplerKind::D2 | SamplerKind::Shadow2D => 1,
        SamplerKind::D3 => 2,
        SamplerKind::Cube => 3,
    }
}

impl UnitCache {
    /// The memoised info of `tex` looked up as `kind`, if this cache holds it (filling the
    /// slot on first use). `None` when the slot belongs to another texture object.
    #[inline]
    pub(super) fn get(&self, tex: &Arc<Texture>, kind: SamplerKind) -> Option<&Info> {
        let slot = self.slots.get(slot_of(kind))?;
        let entry = slot.get_or_init(|| Entry {
            tex: Arc::downgrade(tex),
            info: Info::new(tex, kind),
        });
        std::ptr::eq(entry.tex.as_ptr(), Arc::as_ptr(tex)).then_some(&entry.info)
    }
}
