//! The fast path and the memoised texture info (`sample_quad`) against the general path with
//! completeness checked on every call (`sample_quad_reference`, the oracle): bit-identical
//! results on random textures, sampler states, coordinates and levels of detail, and every
//! change of the bound texture seen.

mod support;

use std::sync::Arc;

use support::*;
use vitrail_kernel::SamplerKind;
use vitrail_kernel::texture::{
    BaseFormat, CompareFunc, DepthMode, Image, Lod, MagFilter, MinFilter, SamplerParams, TexClass,
    Texture, TextureTarget, TextureUnit, Wrap, build_mipmaps, sample_quad, sample_quad_reference,
    sample_quad_soa, sample_quad_soa_fast, sample_quad_soa_incomplete, texture_class,
};

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn unit(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len() as u64) as usize]
    }
}

const MINS: [MinFilter; 6] = [
    MinFilter::Nearest,
    MinFilter::Linear,
    MinFilter::NearestMipmapNearest,
    MinFilter::LinearMipmapNearest,
    MinFilter::NearestMipmapLinear,
    MinFilter::LinearMipmapLinear,
];
const MAGS: [MagFilter; 2] = [MagFilter::Nearest, MagFilter::Linear];
/// The two fast wraps twice as often as the others (which take the general path).
const WRAPS: [Wrap; 7] = [
    Wrap::Repeat,
    Wrap::Repeat,
    Wrap::ClampToEdge,
    Wrap::ClampToEdge,
    Wrap::Clamp,
    Wrap::ClampToBorder,
    Wrap::MirroredRepeat,
];
const FORMATS: [BaseFormat; 7] = [
    BaseFormat::Rgba,
    BaseFormat::Rgb,
    BaseFormat::Luminance,
    BaseFormat::LuminanceAlpha,
    BaseFormat::Intensity,
    BaseFormat::Alpha,
    BaseFormat::DepthComponent,
];

fn random_size(rng: &mut Rng) -> u32 {
    if rng.below(3) == 0 {
        1 + rng.below(40) as u32
    } else {
        1 << rng.below(8)
    }
}

/// A texture of `target` (1D or 2D) with random texels, format, sampler state and a full,
/// partial or absent mip chain.
fn random_texture(rng: &mut Rng, target: TextureTarget) -> Texture {
    let w = random_size(rng);
    let h = if target == TextureTarget::D1 {
        1
    } else {
        random_size(rng)
    };
    let texels = (0..w * h)
        .map(|_| [rng.unit(), rng.unit(), rng.unit(), rng.unit()])
        .collect();
    let base = Image {
        width: w,
        height: h,
        depth: 1,
        texels,
    };
    let mut levels = vec![Some(base.clone())];
    match rng.below(4) {
        // Full chain (the usual case), a truncated one (mipmap incomplete unless max_level
        // stops before the gap), or none.
        0 | 1 => levels.extend(build_mipmaps(&base).into_iter().map(Some)),
        2 => {
            let chain = build_mipmaps(&base);
            let keep = rng.below(chain.len() as u64 + 1) as usize;
            levels.extend(chain.into_iter().take(keep).map(Some));
        }
        _ => {}
    }
    let mut p = SamplerParams {
        min_filter: rng.pick(&MINS),
        mag_filter: rng.pick(&MAGS),
        wrap_s: rng.pick(&WRAPS),
        wrap_t: rng.pick(&WRAPS),
        wrap_r: rng.pick(&WRAPS),
        border_color: [rng.unit(), rng.unit(), rng.unit(), rng.unit()],
        compare: rng.below(2) == 0,
        compare_func: rng.pick(&[CompareFunc::Lequal, CompareFunc::Greater]),
        depth_mode: rng.pick(&[DepthMode::Luminance, DepthMode::Intensity, DepthMode::Alpha]),
        ..SamplerParams::default()
    };
    if rng.below(4) == 0 {
        p.lod_bias = rng.range(-2.0, 2.0);
    }
    if rng.below(4) == 0 {
        p.min_lod = rng.range(-1.0, 2.0);
        p.max_lod = rng.range(0.0, 6.0);
    }
    if rng.below(4) == 0 {
        let n = levels.len() as u32;
        p.base_level = rng.below(n as u64) as u32;
        p.max_level = p.base_level + rng.below(n as u64 + 1) as u32;
    }
    Texture {
        target,
        format: rng.pick(&FORMATS),
        faces: vec![levels],
        params: p,
    }
}

/// A coordinate: mostly in [-2, 3], sometimes exactly on a texel edge or centre of a size up
/// to 64, sometimes huge or not finite.
fn coord(rng: &mut Rng) -> f32 {
    match rng.below(16) {
        0 => rng.pick(&[
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1.0e30,
            -3.0e9,
            -0.0,
        ]),
        1 | 2 => {
            let n = rng.pick(&[1.0, 2.0, 3.0, 8.0, 37.0, 64.0]);
            (rng.below(200) as f32 - 60.0) * 0.5 / n
        }
        3 => rng.range(-1.0e-6, 1.0e-6),
        4 => 1.0 - rng.range(0.0, 1.0e-6),
        _ => rng.range(-2.0, 3.0),
    }
}

/// The four lanes of a quad: (s, t) at lane 0 plus random x/y steps (the derivative scale
/// spans magnification to strong minification), the shadow reference in r; or four unrelated
/// points.
fn random_coords(rng: &mut Rng) -> [[f32; 4]; 4] {
    let (s, t) = (coord(rng), coord(rng));
    let scale = 2f32.powf(rng.range(-10.0, 1.0));
    let (dsx, dtx, dsy, dty) = (
        rng.range(-1.0, 1.0) * scale,
        rng.range(-1.0, 1.0) * scale,
        rng.range(-1.0, 1.0) * scale,
        rng.range(-1.0, 1.0) * scale,
    );
    let mut c = [[0.0f32; 4]; 4];
    for (lane, v) in c.iter_mut().enumerate() {
        let (fx, fy) = ((lane & 1) as f32, (lane >> 1) as f32);
        *v = if rng.below(8) == 0 {
            [coord(rng), coord(rng), rng.unit(), 0.0]
        } else {
            [
                s + fx * dsx + fy * dsy,
                t + fx * dtx + fy * dty,
                rng.range(-0.2, 1.2),
                0.0,
            ]
        };
    }
    c
}

fn random_lod(rng: &mut Rng) -> Lod {
    match rng.below(6) {
        0 => Lod::Explicit([rng.range(-2.0, 9.0); 4]),
        1 => Lod::Explicit([
            rng.range(-2.0, 9.0),
            rng.range(-2.0, 9.0),
            rng.range(-2.0, 9.0),
            rng.range(-2.0, 9.0),
        ]),
        2 => Lod::Implicit {
            bias: [rng.range(-3.0, 3.0); 4],
        },
        3 => Lod::Implicit {
            bias: [rng.range(-3.0, 3.0), 0.0, rng.range(-3.0, 3.0), 0.0],
        },
        _ => Lod::Implicit { bias: [0.0; 4] },
    }
}

#[track_caller]
fn assert_bits_eq(got: &[[f32; 4]; 4], want: &[[f32; 4]; 4], what: &dyn Fn() -> String) {
    for l in 0..4 {
        for c in 0..4 {
            assert_eq!(
                got[l][c].to_bits(),
                want[l][c].to_bits(),
                "lane {l} component {c}: got {:?}, want {:?}; {}",
                got[l],
                want[l],
                what()
            );
        }
    }
}

fn check_case(unit: &TextureUnit, kind: SamplerKind, coords: &[[f32; 4]; 4], lod: Lod) {
    let mut fast = [[f32::NAN; 4]; 4];
    let mut slow = [[f32::NAN; 4]; 4];
    sample_quad(Some(unit), kind, coords, lod, &mut fast);
    sample_quad_reference(Some(unit), kind, coords, lod, &mut slow);
    assert_bits_eq(&fast, &slow, &|| {
        let tex = unit.texture_for(kind).map(|t| {
            let sizes: Vec<_> = t.faces[0]
                .iter()
                .map(|l| l.as_ref().map(|i| (i.width, i.height)))
                .collect();
            (t.format, t.params, sizes)
        });
        format!(
            "{kind:?} coords {coords:?} lod {lod:?} unit bias {} tex {tex:?}",
            unit.lod_bias
        )
    });
}

#[test]
fn fast_path_is_bit_identical_to_the_general_path() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for case in 0..3000 {
        let (target, kinds): (_, &[SamplerKind]) = if case % 3 == 0 {
            (TextureTarget::D1, &[SamplerKind::D1, SamplerKind::Shadow1D])
        } else {
            (TextureTarget::D2, &[SamplerKind::D2, SamplerKind::Shadow2D])
        };
        let tex = Arc::new(random_texture(&mut rng, target));
        let mut unit = TextureUnit {
            lod_bias: if rng.below(4) == 0 {
                rng.range(-1.0, 1.0)
            } else {
                0.0
            },
            ..TextureUnit::default()
        };
        match target {
            TextureTarget::D1 => unit.tex_1d = Some(tex),
            _ => unit.tex_2d = Some(tex),
        }
        // Several quads per unit: the first fills the cache, the others read it.
        for _ in 0..40 {
            let kind = rng.pick(kinds);
            let coords = random_coords(&mut rng);
            let lod = random_lod(&mut rng);
            check_case(&unit, kind, &coords, lod);
        }
    }
}

/// The benchmark's case, densely: a 512² trilinear REPEAT checker minified by 3..5, every
/// lane at a pixel centre.
#[test]
fn trilinear_repeat_quads_match_densely() {
    let img = image(512, 512, 1, |i, j, _| {
        let on = ((i / 64) + (j / 64)) % 2 == 0;
        if on {
            [0.9, 0.7, 0.15, 1.0]
        } else {
            [0.15, 0.23, 0.62, 1.0]
        }
    });
    let mut levels = vec![img.clone()];
    levels.extend(build_mipmaps(&img));
    let p = params(
        MinFilter::LinearMipmapLinear,
        MagFilter::Linear,
        Wrap::Repeat,
    );
    let unit = unit_with(
        SamplerKind::D2,
        texture(TextureTarget::D2, BaseFormat::Rgba, levels, p),
    );
    for (w, scale) in [(1024.0f32, 8.0f32), (800.0, 7.0), (333.0, 3.3)] {
        for y in (0..64).step_by(2) {
            for x in (0..w as usize).step_by(2) {
                let lane = |dx: usize, dy: usize| {
                    let u = (x + dx) as f32 + 0.5;
                    let v = (y + dy) as f32 + 0.5;
                    [u / w * scale, v / w * scale, 0.0, 0.0]
                };
                let coords = [lane(0, 0), lane(1, 0), lane(0, 1), lane(1, 1)];
                check_case(
                    &unit,
                    SamplerKind::D2,
                    &coords,
                    Lod::Implicit { bias: [0.0; 4] },
                );
            }
        }
    }
}

fn solid(w: u32, h: u32, c: [f32; 4]) -> Image {
    image(w, h, 1, |_, _, _| c)
}

/// Replacing a bound texture after the cache is filled — new images, new parameters, an
/// incomplete texture, then a complete one again — is seen by the next lookup; so is a clone
/// of the unit whose field is changed.
#[test]
fn the_cache_follows_the_bound_texture() {
    let red = [1.0, 0.0, 0.0, 1.0];
    let green = [0.0, 1.0, 0.0, 1.0];
    let c = [0.3, 0.6, 0.0, 0.0];
    let p = params(MinFilter::Nearest, MagFilter::Nearest, Wrap::Repeat);
    let mut unit = unit_with(
        SamplerKind::D2,
        texture(
            TextureTarget::D2,
            BaseFormat::Rgba,
            vec![solid(4, 4, red)],
            p,
        ),
    );
    assert_eq!(at(&unit, SamplerKind::D2, c, 0.0), red);

    unit.tex_2d = Some(Arc::new(texture(
        TextureTarget::D2,
        BaseFormat::Rgba,
        vec![solid(8, 2, green)],
        p,
    )));
    assert_eq!(at(&unit, SamplerKind::D2, c, 0.0), green);

    // Same image, a mipmap filter without the chain: incomplete.
    let mipmapped = params(
        MinFilter::LinearMipmapLinear,
        MagFilter::Nearest,
        Wrap::Repeat,
    );
    unit.tex_2d = Some(Arc::new(texture(
        TextureTarget::D2,
        BaseFormat::Rgba,
        vec![solid(8, 2, green)],
        mipmapped,
    )));
    assert_eq!(at(&unit, SamplerKind::D2, c, 3.0), [0.0, 0.0, 0.0, 1.0]);

    // The chain supplied: level 1 is blue.
    let blue = [0.0, 0.0, 1.0, 1.0];
    unit.tex_2d = Some(Arc::new(texture(
        TextureTarget::D2,
        BaseFormat::Rgba,
        vec![
            solid(8, 2, green),
            solid(4, 1, blue),
            solid(2, 1, blue),
            solid(1, 1, blue),
        ],
        mipmapped,
    )));
    assert_eq!(at(&unit, SamplerKind::D2, c, 1.0), blue);

    // A clone carries the filled cache; changing its field must not reuse it.
    let mut other = unit.clone();
    assert_eq!(at(&other, SamplerKind::D2, c, 1.0), blue);
    other.tex_2d = Some(Arc::new(texture(
        TextureTarget::D2,
        BaseFormat::Rgba,
        vec![solid(3, 3, [0.25, 0.9, 0.9, 0.9])],
        p,
    )));
    assert_eq!(at(&other, SamplerKind::D2, c, 1.0), [0.25, 0.9, 0.9, 0.9]);
    assert_eq!(at(&unit, SamplerKind::D2, c, 1.0), blue);

    // A texture dropped and another allocated (possibly at the same address while nothing
    // else held it) is still seen as new.
    for k in 0..20 {
        let v = k as f32 / 20.0;
        unit.tex_2d = Some(Arc::new(texture(
            TextureTarget::D2,
            BaseFormat::Rgba,
            vec![solid(2, 2, [v, 0.5, 0.5, 1.0])],
            p,
        )));
        assert_eq!(at(&unit, SamplerKind::D2, c, 0.0), [v, 0.5, 0.5, 1.0]);
    }
}

/// The same texture object bound as 2D and looked up as 2D and as a shadow sampler shares the
/// unit's 2D slot; the comparison is still decided per lookup.
#[test]
fn shadow_and_plain_lookups_share_a_slot_correctly() {
    let p = SamplerParams {
        compare: true,
        compare_func: CompareFunc::Lequal,
        ..params(MinFilter::Nearest, MagFilter::Nearest, Wrap::ClampToEdge)
    };
    let unit = unit_with(
        SamplerKind::D2,
        texture(
            TextureTarget::D2,
            BaseFormat::DepthComponent,
            vec![solid(2, 2, [0.5, 0.0, 0.0, 1.0])],
            p,
        ),
    );
    // Plain: the depth, expanded as luminance.
    assert_eq!(
        at(&unit, SamplerKind::D2, [0.3, 0.3, 0.9, 0.0], 0.0),
        [0.5, 0.5, 0.5, 1.0]
    );
    // Shadow: reference 0.9 ≤ 0.5 fails, 0.2 passes.
    assert_eq!(
        at(&unit, SamplerKind::Shadow2D, [0.3, 0.3, 0.9, 0.0], 0.0),
        [0.0, 0.0, 0.0, 1.0]
    );
    assert_eq!(
        at(&unit, SamplerKind::Shadow2D, [0.3, 0.3, 0.2, 0.0], 0.0),
        [1.0, 1.0, 1.0, 1.0]
    );
}

/// One unit shared by several threads (as the rasterizer's workers share it) gives every
/// thread the oracle's results, whoever fills the cache.
#[test]
fn a_shared_unit_is_deterministic_across_threads() {
    let mut rng = Rng(42);
    let units: Vec<TextureUnit> = (0..16)
        .map(|_| TextureUnit {
            tex_2d: Some(Arc::new(random_texture(&mut rng, TextureTarget::D2))),
            ..TextureUnit::default()
        })
        .collect();
    let cases: Vec<_> = (0..400)
        .map(|_| {
            (
                rng.below(16) as usize,
                random_coords(&mut rng),
                random_lod(&mut rng),
            )
        })
        .collect();
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| {
                for (u, coords, lod) in &cases {
                    check_case(&units[*u], SamplerKind::D2, coords, *lod);
                }
            });
        }
    });
}

type SoaEntry = fn(&TextureUnit, SamplerKind, &[f32; 16], Lod, &mut [f32; 16]);

/// The SoA entries the JIT's specialised kernels call (generic, fast-class and
/// incomplete-class) give `sample_quad`'s results bit for bit on every texture, whatever the
/// class the caller assumed; `texture_class` sees every class.
#[test]
fn soa_entries_match_sample_quad_for_every_class() {
    let mut rng = Rng(0x5EED_50A0);
    let mut seen = [0usize; 3];
    for case in 0..1500 {
        let (target, kinds): (_, &[SamplerKind]) = if case % 3 == 0 {
            (TextureTarget::D1, &[SamplerKind::D1, SamplerKind::Shadow1D])
        } else {
            (TextureTarget::D2, &[SamplerKind::D2, SamplerKind::Shadow2D])
        };
        let tex = Arc::new(random_texture(&mut rng, target));
        let mut unit = TextureUnit {
            lod_bias: rng.range(-1.0, 1.0),
            ..TextureUnit::default()
        };
        if case % 17 != 5 {
            match target {
                TextureTarget::D1 => unit.tex_1d = Some(tex),
                _ => unit.tex_2d = Some(tex),
            }
        }
        for _ in 0..12 {
            let kind = rng.pick(kinds);
            seen[texture_class(Some(&unit), kind) as usize] += 1;
            let coords = random_coords(&mut rng);
            let lod = random_lod(&mut rng);
            let mut want = [[f32::NAN; 4]; 4];
            sample_quad(Some(&unit), kind, &coords, lod, &mut want);
            let mut soa = [0.0f32; 16];
            for l in 0..4 {
                for c in 0..4 {
                    soa[c * 4 + l] = coords[l][c];
                }
            }
            let entries: [(&str, SoaEntry); 3] = [
                ("generic", |u, k, c, l, o| {
                    sample_quad_soa(Some(u), k, c, l, o)
                }),
                ("fast", sample_quad_soa_fast),
                ("incomplete", sample_quad_soa_incomplete),
            ];
            for (name, entry) in entries {
                let mut out = [f32::NAN; 16];
                entry(&unit, kind, &soa, lod, &mut out);
                let mut got = [[0.0f32; 4]; 4];
                for l in 0..4 {
                    for c in 0..4 {
                        got[l][c] = out[c * 4 + l];
                    }
                }
                assert_bits_eq(&got, &want, &|| {
                    format!("{name} entry, {kind:?} {coords:?} {lod:?}")
                });
            }
        }
    }
    assert!(
        seen.iter().all(|&n| n > 100),
        "classes seen (incomplete, fast, general): {seen:?}"
    );
    assert_eq!(texture_class(None, SamplerKind::D2), TexClass::Incomplete);
}
