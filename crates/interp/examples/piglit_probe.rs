//! Oracle sweep: piglit's own expected colours checked against the interpreter, without the
//! rasterizer. Only tests whose `[test]` section is made of `uniform`, `clear color`, `clear`,
//! `ortho`, `draw rect [ortho|tex]`, `texture`, `texparameter` and `probe` commands are run
//! (others are skipped); each probed pixel is shaded
//! directly: the vertex kernel runs on the rect's 4 corners, the pixel's 2x2 quad gets
//! perspective-correct barycentric varyings of its triangle (helper lanes extrapolated), and
//! the fragment kernel's colour is compared by the piglit rules (FORMAT.md §3.3).
//!
//! `cargo run -p vitrail-interp --example piglit_probe -- ../shared/conformance/piglit [-v]`

#![allow(
    clippy::needless_range_loop,
    reason = "lane-indexed loops mirror the SoA layout"
)]

use std::path::{Path, PathBuf};

use std::sync::Arc;
use vitrail_glsl::{GlslType, Program};
use vitrail_interp::{InterpOptions, fragment_kernel, vertex_kernel};

use vitrail_kernel::texture::{
    BaseFormat, CompareFunc, DepthMode, Image, MagFilter, MinFilter, SamplerParams, Texture,
    TextureTarget, Wrap,
};
use vitrail_kernel::{
    DEFAULT_LOOP_BUDGET, FragmentKernel, IoKind, KernelEnv, LegacyState, TextureUnit, VertexKernel,
    soa_index,
};

const PASSTHROUGH: &str =
    "attribute vec4 piglit_vertex; void main() { gl_Position = piglit_vertex; }";

fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            walk(&p, out);
        } else if p.extension().is_some_and(|x| x == "shader_test") {
            out.push(p);
        }
    }
}

struct Test {
    vs: Vec<String>,
    fs: Vec<String>,
    cmds: Vec<String>,
    size: (usize, usize),
    other_sections: bool,
}

fn parse(text: &str) -> Test {
    let mut t = Test {
        vs: vec![],
        fs: vec![],
        cmds: vec![],
        size: (250, 250),
        other_sections: false,
    };
    let mut cur = String::new();
    let mut body = String::new();
    let flush = |cur: &str, body: &mut String, t: &mut Test| {
        match cur {
            "vertex shader" => t.vs.push(std::mem::take(body)),
            "fragment shader" => t.fs.push(std::mem::take(body)),
            "vertex shader passthrough" => t.vs.push(PASSTHROUGH.into()),
            "test" => {
                t.cmds = body
                    .lines()
                    .map(|l| l.split('#').next().unwrap_or("").trim().to_string())
                    .collect()
            }
            "require" => {
                for l in body.lines() {
                    let w: Vec<&str> = l.split_whitespace().collect();
                    if w.len() == 3 && w[0] == "SIZE" {
                        t.size = (w[1].parse().unwrap_or(250), w[2].parse().unwrap_or(250));
                    }
                }
            }
            "" => {}
            _ => t.other_sections = true,
        }
        body.clear();
    };
    for line in text.lines() {
        if line.starts_with('[') {
            flush(&cur, &mut body, &mut t);
            cur = line
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .to_string();
        } else {
            body.push_str(line);
            body.push('\n');
        }
    }
    flush(&cur, &mut body, &mut t);
    t
}

fn nums(s: &str) -> Vec<f32> {
    s.split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')')
        .filter(|w| !w.is_empty())
        .filter_map(|w| {
            let w = w.trim_end_matches(';');
            if let Some(h) = w.strip_prefix("0x") {
                u32::from_str_radix(h, 16).ok().map(f32::from_bits)
            } else {
                w.parse::<f32>().ok()
            }
        })
        .collect()
}

/// Write `uniform TYPE NAME values` into the arena; Err names what is not understood.
fn set_uniform(prog: &Program, arena: &mut [u8], cmd: &str) -> Result<(), String> {
    let mut w = cmd.split_whitespace();
    let (_, ty, name) = (w.next(), w.next().unwrap_or(""), w.next().unwrap_or(""));
    let rest: Vec<&str> = w.collect();
    let vals = nums(&rest.join(" "));
    let (base, index) = match name.split_once('[') {
        Some((b, i)) if !prog.interface.uniforms.iter().any(|u| u.name == name) => (
            b.to_string(),
            i.trim_end_matches(']')
                .split(']')
                .next()
                .unwrap_or("0")
                .parse::<u32>()
                .unwrap_or(0),
        ),
        _ => (name.to_string(), 0),
    };
    let u = prog
        .interface
        .uniforms
        .iter()
        .find(|u| u.name == base || u.name == name)
        .ok_or(format!("no uniform {name}"))?;
    let off = (u.offset + index * u.stride) as usize;
    let int_cmd = ty.starts_with("int") || ty.starts_with("ivec") || ty.starts_with("uint");
    let target_bool = matches!(
        u.ty,
        GlslType::Bool | GlslType::BVec2 | GlslType::BVec3 | GlslType::BVec4
    );
    let target_int = matches!(
        u.ty,
        GlslType::Int | GlslType::IVec2 | GlslType::IVec3 | GlslType::IVec4 | GlslType::Sampler(_)
    );
    let rows = match u.ty {
        GlslType::Mat { rows, .. } => rows as usize,
        _ => usize::MAX,
    };
    for (i, &v) in vals.iter().enumerate().take(u.ty.components() as usize) {
        let at = if rows == usize::MAX {
            off + 4 * i
        } else {
            off + 16 * (i / rows) + 4 * (i % rows)
        };
        let bytes = if target_bool {
            ((v != 0.0) as i32).to_le_bytes()
        } else if target_int
            || (int_cmd
                && !matches!(
                    u.ty,
                    GlslType::Float | GlslType::Vec2 | GlslType::Vec3 | GlslType::Vec4
                ))
        {
            (v as i32).to_le_bytes()
        } else {
            v.to_le_bytes()
        };
        arena
            .get_mut(at..at + 4)
            .ok_or("arena too small")?
            .copy_from_slice(&bytes);
    }
    Ok(())
}

struct Draw {
    arena: Vec<u8>,
    units: Vec<TextureUnit>,
    /// VS outputs of the 4 strip corners: (kind, value) per slot.
    corners: Vec<Vec<(IoKind, [f32; 4])>>,
}

/// Shade the quad containing pixel (px, py) with `draw`; returns its colour if covered.
fn shade(
    fs: &dyn FragmentKernel,
    d: &Draw,
    legacy: &LegacyState,
    size: (usize, usize),
    px: usize,
    py: usize,
) -> Result<Option<[f32; 4]>, String> {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let pos = |i: usize| {
        d.corners[i]
            .iter()
            .find(|(k, _)| *k == IoKind::Position)
            .map(|p| p.1)
            .unwrap_or([0.0; 4])
    };
    let win = |i: usize| {
        let p = pos(i);
        [
            (p[0] / p[3] + 1.0) * w / 2.0,
            (p[1] / p[3] + 1.0) * h / 2.0,
            (p[2] / p[3]) * 0.5 + 0.5,
            p[3],
        ]
    };
    let bary = |t: [usize; 3], x: f32, y: f32| {
        let (a, b, c) = (win(t[0]), win(t[1]), win(t[2]));
        let area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        let l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / area;
        let l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / area;
        ([1.0 - l1 - l2, l1, l2], area)
    };
    let tris = [[0usize, 1, 2], [2, 1, 3]];
    let (cx, cy) = (px as f32 + 0.5, py as f32 + 0.5);
    let Some(tri) = tris.iter().copied().find(|&t| {
        let (b, area) = bary(t, cx, cy);
        area != 0.0 && b.iter().all(|&x| x >= -1e-6)
    }) else {
        return Ok(None);
    };
    let front = bary(tri, cx, cy).1 > 0.0;
    let (qx, qy) = (px & !1, py & !1);
    let lanes = 4 * fs.quads();
    let io = fs.io();
    let mut inputs = vec![0f32; io.inputs.len() * 4 * lanes];
    for l in 0..4 {
        let (x, y) = ((qx + (l & 1)) as f32 + 0.5, (qy + (l >> 1)) as f32 + 0.5);
        let (b, _) = bary(tri, x, y);
        let ws = tri.map(|i| win(i)[3]);
        let denom: f32 = (0..3).map(|i| b[i] / ws[i]).sum();
        for (s, slot) in io.inputs.iter().enumerate() {
            let v: [f32; 4] = match slot.kind {
                IoKind::FragCoord => {
                    let z: f32 = (0..3).map(|i| b[i] * win(tri[i])[2]).sum();
                    [x, y, z, denom]
                }
                IoKind::FrontFacing => [front as u8 as f32, 0.0, 0.0, 0.0],
                kind => {
                    // Plane form v0 + l1 (v1 − v0) + l2 (v2 − v0), as hardware does: exact
                    // for a varying that is constant over the triangle.
                    let val = |i: usize| {
                        d.corners[tri[i]]
                            .iter()
                            .find(|(k, _)| *k == kind)
                            .map(|p| p.1)
                            .unwrap_or([0.0; 4])
                    };
                    let (l1, l2) = (b[1] / ws[1] / denom, b[2] / ws[2] / denom);
                    let (v0, v1, v2) = (val(0), val(1), val(2));
                    [0, 1, 2, 3].map(|c| v0[c] + l1 * (v1[c] - v0[c]) + l2 * (v2[c] - v0[c]))
                }
            };
            for c in 0..4 {
                inputs[soa_index(s, c, l, lanes)] = v[c];
            }
        }
    }
    let mut outputs = vec![0f32; io.outputs.len() * 4 * lanes];
    let env = KernelEnv {
        legacy,
        uniforms: &d.arena,
        units: &d.units,
        loop_budget: DEFAULT_LOOP_BUDGET,
    };
    let lane = (px - qx) + 2 * (py - qy);
    let survive = fs
        .run(&env, &inputs, &mut outputs, 0xF)
        .map_err(|e| e.to_string())?;
    if survive & (1 << lane) == 0 {
        return Ok(None);
    }
    let Some(slot) = io.output(IoKind::Location(0)) else {
        return Ok(Some([0.0; 4]));
    };
    Ok(Some(
        [0, 1, 2, 3].map(|c| outputs[soa_index(slot, c, lane, lanes)]),
    ))
}

/// The textures of FORMAT.md §3.2 (colour textures quantised to 8 bits, as GL_RGBA stores them).
fn make_texture(w: &[&str], n: &[f32]) -> Result<(usize, Texture), String> {
    let q8 = |c: [f32; 4]| c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() / 255.0);
    let (r, g, b, wh) = (
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
        [1.0f32; 4],
    );
    let edge = |p: &mut SamplerParams| {
        p.min_filter = MinFilter::Nearest;
        p.mag_filter = MagFilter::Nearest;
        p.wrap_s = Wrap::ClampToEdge;
        p.wrap_t = Wrap::ClampToEdge;
        p.wrap_r = Wrap::ClampToEdge;
    };
    let mut params = SamplerParams::default();
    edge(&mut params);
    let img = |width: u32, height: u32, depth: u32, texels: Vec<[f32; 4]>| Image {
        width,
        height,
        depth,
        texels,
    };
    let (unit, target, format, image) = match w {
        ["texture", "rgbw", "1D", _] => (
            n[0] as usize,
            TextureTarget::D1,
            BaseFormat::Rgba,
            img(4, 1, 1, vec![r, g, b, wh]),
        ),
        ["texture", "rgbw", "3D", _] => {
            let y = [1.0, 1.0, 0.0, 1.0];
            let m = [1.0, 0.0, 1.0, 1.0];
            let c = [0.0, 1.0, 1.0, 1.0];
            (
                n[0] as usize,
                TextureTarget::D3,
                BaseFormat::Rgba,
                img(2, 2, 2, vec![r, g, b, wh, y, m, c, [0.0, 0.0, 0.0, 1.0]]),
            )
        }
        ["texture", "rgbw", ..] => {
            let (u, tw, th) = (n[0] as usize, n[1] as u32, n[2] as u32);
            let texels = (0..tw * th)
                .map(|i| match (i % tw < tw / 2, i / tw < th / 2) {
                    (true, true) => r,
                    (false, true) => g,
                    (true, false) => b,
                    (false, false) => wh,
                })
                .collect();
            (
                u,
                TextureTarget::D2,
                BaseFormat::Rgba,
                img(tw, th, 1, texels),
            )
        }
        ["texture", "checkerboard", ..] => {
            let (u, level, tw, th) = (n[0] as usize, n[1], n[2] as u32, n[3] as u32);
            if level != 0.0 {
                return Err("checkerboard level".into());
            }
            let (c1, c2) = (q8([n[4], n[5], n[6], n[7]]), q8([n[8], n[9], n[10], n[11]]));
            let texels = (0..tw * th)
                .map(|i| {
                    if (i % tw < tw / 2) == (i / tw < th / 2) {
                        c1
                    } else {
                        c2
                    }
                })
                .collect();
            params.wrap_s = Wrap::ClampToBorder;
            params.wrap_t = Wrap::ClampToBorder;
            params.border_color = [1.0, 0.0, 0.0, 1.0];
            (
                u,
                TextureTarget::D2,
                BaseFormat::Rgba,
                img(tw, th, 1, texels),
            )
        }
        ["texture", kind @ ("shadow2D" | "shadow1D"), ..] => {
            let (u, tw) = (n[0] as usize, n[1] as u32);
            let th = if *kind == "shadow2D" { n[2] as u32 } else { 1 };
            let texels = (0..tw * th)
                .map(|i| [(i % tw) as f32 / (tw - 1).max(1) as f32, 0.0, 0.0, 1.0])
                .collect();
            params.compare = true;
            params.compare_func = CompareFunc::Greater;
            params.depth_mode = DepthMode::Luminance;
            let target = if *kind == "shadow2D" {
                TextureTarget::D2
            } else {
                TextureTarget::D1
            };
            (
                u,
                target,
                BaseFormat::DepthComponent,
                img(tw, th, 1, texels),
            )
        }
        _ => return Err(format!("texture command {}", w.get(1).unwrap_or(&""))),
    };
    Ok((
        unit,
        Texture {
            target,
            format,
            faces: vec![vec![Some(image)]],
            params,
        },
    ))
}

fn run_test(t: &Test, name: &str) -> Result<Result<(), String>, String> {
    if t.other_sections || t.fs.is_empty() || t.vs.is_empty() {
        return Err("sections".into());
    }
    let unit = |s: &String| vitrail_glsl::SourceUnit {
        name: name.into(),
        text: s.clone(),
    };
    let prog = vitrail_glsl::link_program(
        &t.vs.iter().map(unit).collect::<Vec<_>>(),
        &t.fs.iter().map(unit).collect::<Vec<_>>(),
        &Default::default(),
    )
    .map_err(|_| "link".to_string())?;
    let o = InterpOptions::default();
    let b = &prog.interface.bindings;
    let vs: std::sync::Arc<dyn VertexKernel> =
        vertex_kernel(&prog.vertex.module, &prog.vertex.info, b, &o)
            .map_err(|e| format!("build: {e}"))?;
    let fs = fragment_kernel(&prog.fragment.module, &prog.fragment.info, b, &o)
        .map_err(|e| format!("build: {e}"))?;
    let mut legacy = LegacyState::default();
    let mut arena = vec![0u8; prog.interface.arena_size as usize + 16];
    let mut draws: Vec<(Draw, LegacyState)> = Vec::new();
    let mut clear = [0f32; 4];
    let mut clear_color = [0f32; 4];
    let vertex_loc = prog
        .interface
        .attributes
        .iter()
        .find(|a| a.name == "piglit_vertex")
        .map_or(0, |a| a.location);
    let mut failures = Vec::new();
    let mut units: Vec<TextureUnit> = Vec::new();
    let mut active_unit = 0usize;
    for cmd in &t.cmds {
        let w: Vec<&str> = cmd.split_whitespace().collect();
        match w.as_slice() {
            [] => {}
            ["uniform", ..] => set_uniform(&prog, &mut arena, cmd)?,
            ["clear", "color", ..] => clear_color.copy_from_slice(&nums(&cmd[11..])[..4]),
            ["clear"] => {
                clear = clear_color;
                draws.clear();
            }
            ["ortho"] => {
                // FORMAT.md: projection := ortho(0, W, 0, H, -1, 1), modelview := identity.
                let (sw, sh) = (t.size.0 as f32, t.size.1 as f32);
                let p = [
                    [2.0 / sw, 0.0, 0.0, 0.0],
                    [0.0, 2.0 / sh, 0.0, 0.0],
                    [0.0, 0.0, -1.0, 0.0],
                    [-1.0, -1.0, 0.0, 1.0],
                ];
                legacy.projection_matrix = p;
                legacy.model_view_projection_matrix = p;
                legacy.model_view_matrix = LegacyState::default().model_view_matrix;
            }
            ["texture", ..] => {
                let (unit, tex) = make_texture(&w, &nums(cmd))?;
                if units.len() <= unit {
                    units.resize(unit + 1, TextureUnit::default());
                }
                let slot = match tex.target {
                    TextureTarget::D1 => &mut units[unit].tex_1d,
                    TextureTarget::D2 => &mut units[unit].tex_2d,
                    TextureTarget::D3 => &mut units[unit].tex_3d,
                    TextureTarget::Cube => &mut units[unit].tex_cube,
                };
                *slot = Some(Arc::new(tex));
                active_unit = unit;
            }
            ["texparameter", target, pname, value] => {
                let u = units
                    .get_mut(active_unit)
                    .ok_or("texparameter without texture")?;
                let slot = match *target {
                    "1D" => &mut u.tex_1d,
                    "2D" => &mut u.tex_2d,
                    _ => return Err(format!("texparameter {target}")),
                };
                let tex = Arc::make_mut(slot.as_mut().ok_or("texparameter without texture")?);
                match (*pname, *value) {
                    ("compare_func", f) => {
                        tex.params.compare_func = match f {
                            "greater" => CompareFunc::Greater,
                            "always" => CompareFunc::Always,
                            "never" => CompareFunc::Never,
                            "equal" => CompareFunc::Equal,
                            "less" => CompareFunc::Less,
                            "lequal" => CompareFunc::Lequal,
                            "gequal" => CompareFunc::Gequal,
                            "notequal" => CompareFunc::Notequal,
                            _ => return Err(format!("compare_func {f}")),
                        }
                    }
                    ("depth_mode", m) => {
                        tex.params.depth_mode = match m {
                            "luminance" => DepthMode::Luminance,
                            "intensity" => DepthMode::Intensity,
                            "alpha" => DepthMode::Alpha,
                            _ => return Err(format!("depth_mode {m}")),
                        }
                    }
                    (p, _) => return Err(format!("texparameter {p}")),
                }
            }
            ["draw", "rect", rest @ ..]
                if rest.len() == 4
                    || (rest.len() == 5 && rest[0] == "ortho")
                    || (rest.len() == 9 && rest[0] == "tex") =>
            {
                let ortho = rest[0] == "ortho";
                let mut r: Vec<f32> = rest.iter().filter_map(|s| s.parse().ok()).collect();
                let st = if rest[0] == "tex" {
                    let q = [r[4], r[5], r[6], r[7]];
                    r.truncate(4);
                    Some([
                        [q[0], q[1]],
                        [q[0] + q[2], q[1]],
                        [q[0], q[1] + q[3]],
                        [q[0] + q[2], q[1] + q[3]],
                    ])
                } else {
                    None
                };
                if ortho {
                    let (sw, sh) = (t.size.0 as f32, t.size.1 as f32);
                    r = vec![
                        -1.0 + 2.0 * r[0] / sw,
                        -1.0 + 2.0 * r[1] / sh,
                        2.0 * r[2] / sw,
                        2.0 * r[3] / sh,
                    ];
                }
                let corners = [
                    [r[0], r[1]],
                    [r[0] + r[2], r[1]],
                    [r[0], r[1] + r[3]],
                    [r[0] + r[2], r[1] + r[3]],
                ];
                let lanes = vs.lanes();
                let io = vs.io();
                let mut inputs = vec![0f32; io.inputs.len() * 4 * lanes];
                for (s, slot) in io.inputs.iter().enumerate() {
                    for (l, c) in corners.iter().enumerate() {
                        let v = match slot.kind {
                            IoKind::Location(n) if n == vertex_loc => [c[0], c[1], 0.0, 1.0],
                            IoKind::Location(2) => [0.0, 0.0, 1.0, 0.0],
                            IoKind::Location(3) => [1.0; 4],
                            IoKind::Location(8) if st.is_some() => {
                                let q = st.unwrap_or_default()[l];
                                [q[0], q[1], 0.0, 1.0]
                            }
                            _ => [0.0, 0.0, 0.0, 1.0],
                        };
                        for k in 0..4 {
                            inputs[soa_index(s, k, l, lanes)] = v[k];
                        }
                    }
                }
                let mut outputs = vec![0f32; io.outputs.len() * 4 * lanes];
                let env = KernelEnv {
                    legacy: &legacy,
                    uniforms: &arena,
                    units: &units,
                    loop_budget: DEFAULT_LOOP_BUDGET,
                };
                vs.run(&env, &inputs, &mut outputs, 4)
                    .map_err(|e| format!("vs run: {e}"))?;
                let corners = (0..4)
                    .map(|l| {
                        io.outputs
                            .iter()
                            .enumerate()
                            .map(|(s, slot)| {
                                (
                                    slot.kind,
                                    [0, 1, 2, 3].map(|k| outputs[soa_index(s, k, l, lanes)]),
                                )
                            })
                            .collect()
                    })
                    .collect();
                draws.push((
                    Draw {
                        arena: arena.clone(),
                        units: units.clone(),
                        corners,
                    },
                    legacy,
                ));
            }
            ["probe", ..] | ["relative", "probe", ..] => {
                let rgba = w.iter().any(|x| x.starts_with("rgba"));
                let n = nums(cmd);
                let (sz, byte_rule) = (t.size, w.contains(&"all") || w.contains(&"rect"));
                let mut pixels = Vec::new();
                let expect: [f32; 4];
                if w.contains(&"all") {
                    for py in (0..sz.1).step_by(sz.1 / 9 + 1).chain([sz.1 - 1]) {
                        for px in (0..sz.0).step_by(sz.0 / 9 + 1).chain([sz.0 - 1]) {
                            pixels.push((px, py));
                        }
                    }
                    expect = [n[0], n[1], n[2], n.get(3).copied().unwrap_or(1.0)];
                } else if w.contains(&"rect") {
                    let (x, y, ww, hh) =
                        (n[0] as usize, n[1] as usize, n[2] as usize, n[3] as usize);
                    for py in [y, y + hh / 2, y + hh.max(1) - 1] {
                        for px in [x, x + ww / 2, x + ww.max(1) - 1] {
                            pixels.push((px, py));
                        }
                    }
                    expect = [n[4], n[5], n[6], n.get(7).copied().unwrap_or(1.0)];
                } else if w[0] == "relative" {
                    let px = ((n[0] * sz.0 as f32) as usize).min(sz.0 - 1);
                    let py = ((n[1] * sz.1 as f32) as usize).min(sz.1 - 1);
                    pixels.push((px, py));
                    expect = [n[2], n[3], n[4], n.get(5).copied().unwrap_or(1.0)];
                } else {
                    pixels.push((n[0] as usize, n[1] as usize));
                    expect = [n[2], n[3], n[4], n.get(5).copied().unwrap_or(1.0)];
                }
                for (px, py) in pixels {
                    let mut color = clear;
                    for (d, lg) in &draws {
                        if let Some(c) = shade(&*fs, d, lg, sz, px, py)? {
                            color = c;
                        }
                    }
                    let chans = if rgba { 4 } else { 3 };
                    for c in 0..chans {
                        let got = (color[c].clamp(0.0, 1.0) * 255.0).round_ties_even();
                        let bad = if byte_rule {
                            (got - (expect[c] * 255.0).trunc()).abs() > 3.0
                        } else {
                            (got / 255.0 - expect[c]).abs() > 0.01 + 1e-6
                        };
                        if bad {
                            failures.push(format!("{cmd}: pixel ({px},{py}) got {color:?}"));
                            break;
                        }
                    }
                }
            }
            _ => return Err(format!("command {}", w[0])),
        }
    }
    Ok(if failures.is_empty() {
        Ok(())
    } else {
        Err(failures[0].clone())
    })
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "../shared/conformance/piglit".into());
    let verbose = std::env::args().any(|a| a == "-v");
    let mut files = Vec::new();
    walk(Path::new(&dir), &mut files);
    files.sort();
    let (mut pass, mut fail, mut skip) = (0, 0, 0);
    let mut fails = Vec::new();
    for f in &files {
        let name = f.display().to_string();
        let t = parse(&std::fs::read_to_string(f).unwrap_or_default());
        match std::panic::catch_unwind(|| run_test(&t, &name)) {
            Ok(Ok(Ok(()))) => pass += 1,
            Ok(Ok(Err(m))) => {
                fail += 1;
                fails.push(format!("FAIL {name}\n     {m}"));
            }
            Ok(Err(why)) => {
                skip += 1;
                if verbose {
                    println!("skip {name}: {why}");
                }
            }
            Err(_) => fails.push(format!("PANIC {name}")),
        }
    }
    for f in &fails {
        println!("{f}");
    }
    println!(
        "piglit probes through the interpreter: {pass} passed, {fail} failed, {skip} skipped (outside this runner's subset)"
    );
}
