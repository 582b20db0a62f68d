//! Linking (GL 2.1 §2.15.3, GLSL 1.10 §4.3.6): program-wide bindings and locations, varying
//! matching by name, link errors, and the [`InterfaceTable`].

use std::collections::HashMap;

use crate::diag::{Diagnostic, Severity};
use crate::layout::{self, round_up};
use crate::lower::LinkMap;
use crate::prelude::{self, FIRST_USER_LOCATION, MAX_VERTEX_ATTRIBS};
use crate::scan::{GlobalDecl, StageScan};
use crate::types::GlslType;
use crate::{Attribute, InterfaceTable, Options, StageModule, Uniform, Varying};
use vitrail_kernel::BindingTarget;

/// A stage's scan plus what is needed to place diagnostics.
pub(crate) struct StageRef<'a> {
    pub(crate) scan: &'a StageScan,
    pub(crate) at: &'a dyn Fn(usize) -> Option<crate::SourceLocation>,
}

fn slots(d: &GlobalDecl) -> u32 {
    let per = match d.ty {
        Some(GlslType::Mat { columns, .. }) => columns as u32,
        _ => 1,
    };
    per * d.array_len.unwrap_or(1)
}

/// Assign bindings (from 1; binding 0 is the legacy block) and locations, program-wide.
pub(crate) fn assign(stages: &[&StageScan], opts: &Options) -> LinkMap {
    let mut map = LinkMap::default();
    let mut next_binding = 1;
    let mut next_var = FIRST_USER_LOCATION;
    for s in stages {
        for u in &s.uniforms {
            if map.bindings.contains_key(&u.name) {
                continue;
            }
            map.bindings.insert(u.name.clone(), next_binding);
            next_binding += match u.ty {
                Some(GlslType::Sampler(_)) => 2 * u.array_len.unwrap_or(1),
                _ => 1,
            };
        }
        for v in &s.varyings {
            if v.name.starts_with("gl_") || map.varyings.contains_key(&v.name) {
                continue;
            }
            map.varyings.insert(v.name.clone(), next_var);
            next_var += slots(v);
        }
    }
    // Attributes (GL 2.1 §2.7, §2.15.3): glBindAttribLocation requests first, then, like Mesa,
    // every other *active* attribute takes the lowest free generic locations 0..15, the
    // largest (matrices: one location per column) first, in declaration order among equals.
    // Locations of the built-in attributes the stage reads are not free: vitrail aliases
    // generic attribute N and the conventional array at N (NVIDIA's table, notes §2.3), so
    // without a `gl_Vertex` the first user attribute gets 0 and a `[vertex data]` draw through
    // it enables array 0 as GL 2.1 §2.8 requires. Inactive attributes get no location (Mesa's
    // glGetAttribLocation answers -1 for them); lowering declares them as plain globals.
    let mut taken: Vec<(u32, u32)> = Vec::new();
    let Some(vs) = stages.first() else {
        return map;
    };
    let ftransform = vs.idents.contains_key("ftransform");
    for &(n, _, loc) in prelude::ATTRIBUTES {
        if vs.idents.contains_key(n) || (ftransform && n == "gl_Vertex") {
            taken.push((loc, loc + 1));
        }
    }
    let mut attrs: Vec<&GlobalDecl> = vs.attributes.iter().filter(|a| a.used).collect();
    for a in &attrs {
        if let Some((_, loc)) = opts.attrib_bindings.iter().find(|(n, _)| *n == a.name) {
            map.attributes.insert(a.name.clone(), *loc);
            taken.push((*loc, *loc + slots(a)));
        }
    }
    // Stable: equal sizes keep declaration order.
    attrs.sort_by_key(|a| std::cmp::Reverse(slots(a)));
    for a in &attrs {
        if map.attributes.contains_key(&a.name) {
            continue;
        }
        let n = slots(a);
        let free = (0..=MAX_VERTEX_ATTRIBS.saturating_sub(n))
            .find(|&l| !taken.iter().any(|&(s, e)| l < e && s < l + n));
        match free {
            Some(l) => {
                map.attributes.insert(a.name.clone(), l);
                taken.push((l, l + n));
            }
            None => {
                // Still give lowering a location; `attribute_overflow` makes it a link error.
                map.attributes.insert(a.name.clone(), MAX_VERTEX_ATTRIBS);
                map.attribute_overflow.push(a.name.clone());
            }
        }
    }
    map
}

fn err(msg: String, loc: Option<crate::SourceLocation>, notes: Vec<String>) -> Diagnostic {
    Diagnostic {
        severity: Severity::Error,
        message: msg,
        location: loc,
        notes,
    }
}

/// GL 2.1 §2.15.3: linking fails when the active attributes need more than
/// GL_MAX_VERTEX_ATTRIBS generic locations.
pub(crate) fn attribute_overflow(
    map: &LinkMap,
    vs: &StageScan,
    at: &dyn Fn(usize) -> Option<crate::SourceLocation>,
) -> Vec<Diagnostic> {
    map.attribute_overflow
        .iter()
        .map(|n| {
            let tok = vs.attributes.iter().find(|a| a.name == *n).map(|a| a.tok);
            err(
                format!(
                    "too many vertex attributes: `{n}` finds no free location among the {MAX_VERTEX_ATTRIBS} generic attributes (GL 2.1 §2.15.3)"
                ),
                tok.and_then(at),
                vec![],
            )
        })
        .collect()
}

/// GLSL 1.10 §4.3 / Mesa's linker: a global initialised in several units of a stage is one
/// variable, so the initialisers must be the same constant expression (the same tokens, and no
/// names or calls, which could differ per unit).
pub(crate) fn repeated_initialisers(
    toks: &[crate::pp::Tok],
    items: &[crate::items::Item],
    scan: &StageScan,
    at: &dyn Fn(usize) -> Option<crate::SourceLocation>,
) -> Vec<Diagnostic> {
    use crate::items::{Item, Storage};
    let mut first: HashMap<&str, (usize, Vec<&str>)> = HashMap::new();
    let mut out = Vec::new();
    for item in items {
        let Item::Decl(d) = item else { continue };
        if !matches!(d.storage, Storage::None | Storage::Const) {
            continue;
        }
        for x in &d.decls {
            let Some(init) = &x.init else { continue };
            let name = toks[x.name].text.as_str();
            let text: Vec<&str> = toks[init.clone()].iter().map(|t| t.text.as_str()).collect();
            let Some((tok0, text0)) = first.get(name) else {
                first.insert(name, (x.name, text));
                continue;
            };
            if toks[*tok0].unit == toks[x.name].unit {
                continue; // a redefinition in one unit is the compiler's to report
            }
            let constant = toks[init.clone()]
                .iter()
                .all(|t| !t.is_ident() || scan.is_type(&t.text));
            let why = if *text0 != text {
                "a different initialiser"
            } else if !constant {
                "an initialiser that is not a constant expression"
            } else {
                continue;
            };
            let note = match at(*tok0) {
                Some(l) => format!("first initialised at {}:{}:{}", l.unit, l.line, l.column),
                None => "first initialised in another shader".into(),
            };
            out.push(err(
                format!(
                    "global `{name}` is initialised in several shaders of the stage with {why}"
                ),
                at(x.name),
                vec![note],
            ));
        }
    }
    out
}

/// Link checks between the two stages' declarations.
pub(crate) fn check(vs: &StageRef<'_>, fs: &StageRef<'_>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (stage, s) in [("vertex", vs), ("fragment", fs)] {
        if !s.scan.funcs.iter().any(|f| f.name == "main" && f.defined) {
            out.push(err(
                format!("the {stage} stage has no `main` function"),
                None,
                vec![],
            ));
        }
        let defined: Vec<&str> = s
            .scan
            .funcs
            .iter()
            .filter(|f| f.defined)
            .map(|f| f.name.as_str())
            .collect();
        for f in s.scan.funcs.iter().filter(|f| f.defined) {
            for (callee, _, tok) in &f.calls {
                let declared_only = s.scan.funcs.iter().any(|g| g.name == *callee && !g.defined)
                    && !defined.contains(&callee.as_str());
                if declared_only {
                    out.push(err(
                        format!("undefined function `{callee}`: declared but defined in no {stage} shader"),
                        (s.at)(*tok),
                        vec![],
                    ));
                }
            }
        }
    }
    for v in &fs.scan.varyings {
        if v.name.starts_with("gl_") {
            continue;
        }
        match vs.scan.varyings.iter().find(|w| w.name == v.name) {
            None if v.used => out.push(err(
                format!("varying `{}` is read by the fragment shader but not declared by the vertex shader", v.name),
                (fs.at)(v.tok),
                vec![],
            )),
            // GL 2.1 §2.15.3 / Mesa: a varying the fragment stage reads must be written by
            // the vertex stage; one the vertex stage only declares never is.
            Some(w) if v.used && !w.used => out.push(err(
                format!("varying `{}` is read by the fragment shader but never written by the vertex shader", v.name),
                (fs.at)(v.tok),
                vec![],
            )),
            Some(w) if w.ty_name != v.ty_name || w.array_len != v.array_len => {
                let show = |d: &GlobalDecl| match d.array_len {
                    Some(n) => format!("{}[{n}]", d.ty_name),
                    None => d.ty_name.clone(),
                };
                let note = match (vs.at)(w.tok) {
                    Some(l) => format!("the vertex shader declares it as `{}` at {}:{}:{}", show(w), l.unit, l.line, l.column),
                    None => format!("the vertex shader declares it as `{}`", show(w)),
                };
                out.push(err(
                    format!("varying `{}` has type `{}` here but `{}` in the vertex shader", v.name, show(v), show(w)),
                    (fs.at)(v.tok),
                    vec![note],
                ));
            }
            _ => {}
        }
    }
    out
}

/// Find a uniform's global in a module by its user name.
fn find_global<'m>(m: &'m naga::Module, name: &str) -> Option<(&'m naga::GlobalVariable, bool)> {
    let bool_name = format!("{name}__b");
    let uniform = |g: &naga::GlobalVariable| {
        matches!(
            g.space,
            naga::AddressSpace::Uniform | naga::AddressSpace::Handle
        )
    };
    m.global_variables
        .iter()
        .filter(|(_, g)| uniform(g))
        .find_map(|(_, g)| match g.name.as_deref() {
            Some(n) if n == name => Some((g, false)),
            Some(n) if n == bool_name => Some((g, true)),
            _ => None,
        })
}

fn uses_global(m: &naga::Module, name: &str) -> bool {
    let hs: Vec<_> = m
        .global_variables
        .iter()
        .filter(|(_, g)| {
            g.name
                .as_deref()
                .is_some_and(|n| n == name || n.starts_with(&format!("{name}__")))
        })
        .map(|(h, _)| h)
        .collect();
    let f_uses = |f: &naga::Function| {
        f.expressions
            .iter()
            .any(|(_, e)| matches!(e, naga::Expression::GlobalVariable(h) if hs.contains(h)))
    };
    m.functions.iter().any(|(_, f)| f_uses(f))
        || m.entry_points.iter().any(|ep| f_uses(&ep.function))
}

/// Build the interface table; uniform type conflicts between stages are link errors.
pub(crate) fn interface(
    vs: (&StageScan, &StageModule),
    fs: (&StageScan, &StageModule),
    map: &LinkMap,
    fs_at: &dyn Fn(usize) -> Option<crate::SourceLocation>,
) -> Result<InterfaceTable, Vec<Diagnostic>> {
    let mut t = InterfaceTable::default();
    let mut errors = Vec::new();
    // Uniforms, in binding order.
    let mut order: Vec<(&String, &u32)> = map.bindings.iter().collect();
    order.sort_by_key(|(_, b)| **b);
    let mut arena = 0u32;
    let mut legacy = false;
    for (scan, sm) in [vs, fs] {
        legacy |= sm
            .module
            .global_variables
            .iter()
            .any(|(_, g)| g.binding.as_ref().is_some_and(|b| b.binding == 0));
        let _ = scan;
    }
    if legacy {
        t.bindings.entries.push((0, BindingTarget::Legacy));
    }
    for (name, &binding) in order {
        let decl =
            vs.0.uniforms
                .iter()
                .chain(&fs.0.uniforms)
                .find(|u| &u.name == name);
        let active = uses_global(&vs.1.module, name) || uses_global(&fs.1.module, name);
        if let Some(GlslType::Sampler(kind)) = decl.and_then(|d| d.ty) {
            let len = decl.and_then(|d| d.array_len);
            let base = round_up(arena, 16);
            let stride = 16;
            for k in 0..len.unwrap_or(1) {
                let unit_offset = base + k * stride;
                t.bindings.entries.push((
                    binding + 2 * k,
                    BindingTarget::Texture { unit_offset, kind },
                ));
                t.bindings
                    .entries
                    .push((binding + 2 * k + 1, BindingTarget::Sampler));
            }
            t.uniforms.push(Uniform {
                name: name.clone(),
                ty: GlslType::Sampler(kind),
                array_len: len,
                offset: base,
                stride: if len.is_some() { stride } else { 0 },
                active,
                default_value: None,
            });
            arena = base + stride * len.unwrap_or(1);
            continue;
        }
        let in_vs = find_global(&vs.1.module, name).map(|g| (g, &vs.1.module));
        let in_fs = find_global(&fs.1.module, name).map(|g| (g, &fs.1.module));
        if let (Some(((a, _), ma)), Some(((b, _), mb))) = (in_vs, in_fs) {
            let (sa, sb) = (layout::signature(ma, a.ty), layout::signature(mb, b.ty));
            if sa != sb {
                let loc =
                    fs.0.uniforms
                        .iter()
                        .find(|u| &u.name == name)
                        .and_then(|u| fs_at(u.tok));
                errors.push(err(
                    format!("uniform `{name}` is declared with different types in the two stages"),
                    loc,
                    vec![format!(
                        "vertex: {}; fragment: {}",
                        crate::names::demangle(&sa),
                        crate::names::demangle(&sb)
                    )],
                ));
            }
        }
        let Some(((g, is_bool), m)) = in_vs.or(in_fs) else {
            continue;
        };
        let base = round_up(arena, 16);
        let (size, _) = layout::size_align(m, g.ty);
        t.bindings
            .entries
            .push((binding, BindingTarget::Arena { offset: base }));
        let mut leaves = Vec::new();
        layout::leaves(m, g.ty, name, base, is_bool, &mut leaves);
        let default = default_value(vs.1, fs.1, name);
        let single = leaves.len() == 1;
        for l in leaves {
            let default_value = if single { default.clone() } else { None };
            t.uniforms.push(Uniform {
                name: l.name,
                ty: l.ty,
                array_len: l.array_len,
                offset: l.offset,
                stride: l.stride,
                active,
                default_value,
            });
        }
        arena = base + size;
    }
    t.arena_size = round_up(arena, 16);
    t.bindings.entries.sort_by_key(|e| e.0);
    // Attributes.
    for a in &vs.0.attributes {
        if let (Some(ty), Some(&loc)) = (a.ty, map.attributes.get(&a.name)) {
            t.attributes.push(Attribute {
                name: a.name.clone(),
                ty,
                location: loc,
                builtin: false,
            });
        }
    }
    for &(n, ty, loc) in prelude::ATTRIBUTES {
        let ftransform = n == "gl_Vertex" && vs.0.idents.contains_key("ftransform");
        if vs.0.idents.contains_key(n) || ftransform {
            let ty = GlslType::from_name(ty).unwrap_or(GlslType::Vec4);
            t.attributes.push(Attribute {
                name: n.into(),
                ty,
                location: loc,
                builtin: true,
            });
        }
    }
    // Varyings.
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (stage_vs, scan) in [(true, vs.0), (false, fs.0)] {
        for v in scan.varyings.iter().filter(|v| !v.name.starts_with("gl_")) {
            if let Some(&k) = seen.get(v.name.as_str()) {
                let e: &mut Varying = &mut t.varyings[k];
                e.read_by_fragment |= !stage_vs && v.used;
                continue;
            }
            let (Some(ty), Some(&loc)) = (v.ty, map.varyings.get(&v.name)) else {
                continue;
            };
            seen.insert(&v.name, t.varyings.len());
            t.varyings.push(Varying {
                name: v.name.clone(),
                ty,
                array_len: v.array_len,
                location: loc,
                builtin: false,
                written_by_vertex: stage_vs,
                read_by_fragment: !stage_vs && v.used,
            });
        }
    }
    let mut builtin = |n: &str, ty: &str, len: u32, loc: u32, w: bool, r: bool| {
        let ty = GlslType::from_name(ty).unwrap_or(GlslType::Vec4);
        let array_len = (len > 0).then_some(len);
        t.varyings.push(Varying {
            name: n.into(),
            ty,
            array_len,
            location: loc,
            builtin: true,
            written_by_vertex: w,
            read_by_fragment: r,
        });
    };
    for &(n, ty, len, loc) in prelude::VS_VARYINGS {
        let w = vs.0.idents.contains_key(n);
        let fs_name = match n {
            "gl_FrontColor" => "gl_Color",
            "gl_FrontSecondaryColor" => "gl_SecondaryColor",
            "gl_BackColor" | "gl_BackSecondaryColor" | "gl_ClipVertex" => "",
            other => other,
        };
        let r = !fs_name.is_empty() && fs.0.idents.contains_key(fs_name);
        if w || r {
            builtin(n, ty, len, loc, w, r);
        }
    }
    let _ = FIRST_USER_LOCATION;
    t.vertex_builtins = builtins_used(vs.0);
    t.fragment_builtins = builtins_used(fs.0);
    if errors.is_empty() {
        Ok(t)
    } else {
        Err(errors)
    }
}

fn builtins_used(s: &StageScan) -> Vec<String> {
    let mut v: Vec<String> = s
        .idents
        .keys()
        .filter(|n| n.starts_with("gl_"))
        .cloned()
        .collect();
    v.sort();
    v
}

/// The default value of uniform `name` from its GLSL 1.20 initialiser (the lowering's
/// `const __glx_init_<name>`), laid out as the arena stores it.
fn default_value(vs: &StageModule, fs: &StageModule, name: &str) -> Option<Vec<u32>> {
    let cname = format!("__glx_init_{name}");
    for sm in [vs, fs] {
        let m = &sm.module;
        if let Some((_, c)) = m
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some(&cname))
        {
            let mut flat = Vec::new();
            layout::const_words(m, c.init, &mut flat)?;
            return layout::arena_words(m, c.ty, &mut flat.iter());
        }
    }
    None
}
