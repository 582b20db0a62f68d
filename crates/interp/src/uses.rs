//! Build-time pruning of work the lockstep loop would otherwise repeat per lane group.
//!
//! naga's GLSL front end re-materialises every member of an anonymous uniform block (the
//! legacy state block has 42) as an `AccessIndex` at the start of every function, used or not.
//! An expression nobody reads is skipped, and a pointer `AccessIndex` whose base is a fixed
//! global or local is resolved once here, so only real work remains at run time.

use naga::{Block, Expression as E, Function, Handle, SampleLevel, Statement as S};

use crate::plan::{ExprPlan, Place, Root};

fn operands(e: &E, mut f: impl FnMut(Handle<E>)) {
    match *e {
        E::Compose { ref components, .. } => components.iter().for_each(|&c| f(c)),
        E::Access { base, index } => {
            f(base);
            f(index);
        }
        E::AccessIndex { base, .. } => f(base),
        E::Splat { value, .. } => f(value),
        E::Swizzle { vector, .. } => f(vector),
        E::Load { pointer } => f(pointer),
        E::ImageSample {
            image,
            sampler,
            coordinate,
            array_index,
            offset,
            ref level,
            depth_ref,
            ..
        } => {
            f(image);
            f(sampler);
            f(coordinate);
            array_index
                .into_iter()
                .chain(offset)
                .chain(depth_ref)
                .for_each(&mut f);
            match *level {
                SampleLevel::Exact(x) | SampleLevel::Bias(x) => f(x),
                SampleLevel::Gradient { x, y } => {
                    f(x);
                    f(y);
                }
                SampleLevel::Auto | SampleLevel::Zero => {}
            }
        }
        E::ImageQuery { image, ref query } => {
            f(image);
            if let naga::ImageQuery::Size { level: Some(l) } = *query {
                f(l);
            }
        }
        E::Unary { expr, .. }
        | E::Derivative { expr, .. }
        | E::As { expr, .. }
        | E::Bitcast { expr, .. } => f(expr),
        E::Relational { argument, .. } => f(argument),
        E::Binary { left, right, .. } => {
            f(left);
            f(right);
        }
        E::Select {
            condition,
            accept,
            reject,
        } => {
            f(condition);
            f(accept);
            f(reject);
        }
        E::Math {
            arg,
            arg1,
            arg2,
            arg3,
            ..
        } => {
            f(arg);
            arg1.into_iter().chain(arg2).chain(arg3).for_each(f);
        }
        _ => {}
    }
}

fn statement_uses(block: &Block, used: &mut [bool]) {
    for s in block.iter() {
        let mut mark = |h: Handle<E>| used[h.index()] = true;
        match *s {
            S::Block(ref b) => statement_uses(b, used),
            S::If {
                condition,
                ref accept,
                ref reject,
            } => {
                mark(condition);
                statement_uses(accept, used);
                statement_uses(reject, used);
            }
            S::Switch {
                selector,
                ref cases,
            } => {
                mark(selector);
                for c in cases {
                    statement_uses(&c.body, used);
                }
            }
            S::Loop {
                ref body,
                ref continuing,
                break_if,
            } => {
                if let Some(b) = break_if {
                    mark(b);
                }
                statement_uses(body, used);
                statement_uses(continuing, used);
            }
            S::Return { value: Some(v) } => mark(v),
            S::Store { pointer, value } => {
                mark(pointer);
                mark(value);
            }
            S::Call { ref arguments, .. } => arguments.iter().for_each(|&a| mark(a)),
            _ => {}
        }
    }
}

/// What an `Emit` may skip, and what to evaluate once per uniform state instead.
pub(crate) struct Pruned {
    /// Unused expressions, fixed pointer chains (resolved into `ptrs` here) and hoisted ones.
    pub(crate) skip: Vec<bool>,
    /// Lane-invariant expressions (built from uniforms and constants only), in handle order:
    /// evaluated once whenever the uniform data changes, not per lane group.
    pub(crate) hoist: Vec<Handle<E>>,
}

/// Prune a function; `ptrs` is the function's slice of the pointer template.
pub(crate) fn prune(f: &Function, exprs: &[ExprPlan], ptrs: &mut [Place]) -> Pruned {
    let n = f.expressions.len();
    let mut used = vec![false; n];
    statement_uses(&f.body, &mut used);
    // Operands of used expressions are used; handles only refer backwards, so one reverse pass.
    for (h, e) in f.expressions.iter().rev() {
        if used[h.index()] {
            operands(e, |o| used[o.index()] = true);
        }
    }
    let mut fixed = vec![false; n];
    let mut invariant = vec![false; n];
    let mut hoist = Vec::new();
    let mut skip: Vec<bool> = used.iter().map(|u| !u).collect();
    for (h, e) in f.expressions.iter() {
        let i = h.index();
        let pure_op = matches!(
            e,
            E::Compose { .. }
                | E::Splat { .. }
                | E::Swizzle { .. }
                | E::Access { .. }
                | E::AccessIndex { .. }
                | E::Unary { .. }
                | E::Binary { .. }
                | E::Select { .. }
                | E::Relational { .. }
                | E::Math { .. }
                | E::As { .. }
                | E::Bitcast { .. }
        );
        let mut all_inv = true;
        operands(e, |o| all_inv &= invariant[o.index()]);
        match *e {
            E::Literal(_) | E::Constant(_) | E::ZeroValue(_) => invariant[i] = true,
            E::Load { pointer }
                if fixed[pointer.index()] && ptrs[pointer.index()].root != Root::Mem =>
            {
                invariant[i] = true;
            }
            _ if pure_op && !exprs[i].ptr && all_inv => invariant[i] = true,
            _ => {}
        }
        if invariant[i] && !matches!(e, E::Literal(_) | E::Constant(_) | E::ZeroValue(_)) {
            skip[i] = true;
            if used[i] {
                hoist.push(h);
            }
        }
        match *e {
            E::GlobalVariable(_) | E::LocalVariable(_) => fixed[i] = exprs[i].ptr,
            E::AccessIndex { base, .. } if exprs[i].ptr && fixed[base.index()] => {
                let mut p = ptrs[base.index()];
                for o in &mut p.off {
                    *o += exprs[i].a;
                }
                ptrs[i] = p;
                fixed[i] = true;
                skip[i] = true;
            }
            _ => {}
        }
    }
    Pruned { skip, hoist }
}
