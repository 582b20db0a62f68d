//! Statements: masked structured control flow (notes §3.4 item 4) and call inlining.
//!
//! An `if` or loop the uniformity analysis (`uniform`) proves uniform is a plain branch / plain
//! loop. Every other one is divergent: each side runs under `exec & cond` and is skipped by a
//! `vany_true` branch when no lane of any quad is active.
//! `break`/`continue`/`return`/`discard` move lanes out of `exec` into a mask whose scope ends
//! with the loop, the inlined function or the invocation.

use cranelift_codegen::ir::condcodes::IntCC;
use cranelift_codegen::ir::{InstBuilder, Value};
use naga::{Block, Statement};

use super::{Arg, Cached, Frame, Gen, INLINE_BUDGET, LoopCtx};
use crate::JitError;

impl<'a> Gen<'a, '_> {
    pub(super) fn block(&mut self, fr: &mut Frame<'a>, blk: &'a Block) -> Result<(), JitError> {
        for st in blk.iter() {
            self.stmt(fr, st)?;
        }
        Ok(())
    }

    /// Whether running `blk` may take lanes out of `exec` beyond its own end. `plain`: the
    /// innermost enclosing loop is a plain loop (its `break`/`continue` are jumps).
    fn may_remove_lanes(&self, blk: &Block, plain: bool) -> bool {
        blk.iter().any(|st| match st {
            Statement::Kill | Statement::Return { .. } => true,
            Statement::Break | Statement::Continue => !plain,
            Statement::Block(b) => self.may_remove_lanes(b, plain),
            Statement::If { accept, reject, .. } => {
                self.may_remove_lanes(accept, plain) || self.may_remove_lanes(reject, plain)
            }
            // A loop's own breaks end with it.
            Statement::Loop {
                body, continuing, ..
            } => {
                self.may_remove_lanes_outside_loop(body)
                    || self.may_remove_lanes_outside_loop(continuing)
            }
            Statement::Switch { cases, .. } => {
                cases.iter().any(|c| self.may_remove_lanes(&c.body, false))
            }
            Statement::Call { function, .. } => self.info[*function].may_kill,
            _ => false,
        })
    }

    fn in_plain_loop(fr: &Frame<'_>) -> bool {
        fr.loops.last().is_some_and(|l| l.plain.is_some())
    }

    /// `switch` under masks (GLSL 1.30 §6.2; naga `Statement::Switch`). Cases run in source
    /// order; the lanes entering case i are those whose selector equals its value (for
    /// `default`: those matching no value) plus the lanes still active at the end of a
    /// fall-through predecessor. `break` retires lanes into a mask scoped to the switch;
    /// `continue` goes to the enclosing loop's mask (naga: `continue` in a switch targets the
    /// loop).
    fn switch(
        &mut self,
        fr: &mut Frame<'a>,
        selector: naga::Handle<naga::Expression>,
        cases: &'a [naga::SwitchCase],
    ) -> Result<(), JitError> {
        let sel = self.eval(fr, selector)?;
        let sel = sel.0[0].q.clone();
        let saved = self.exec_vals();
        let saved_full = self.full;
        let removes = cases.iter().any(|c| self.may_remove_lanes(&c.body, false));
        // Per-case match masks (restricted to the lanes active at entry).
        let mut matches: Vec<Option<Vec<Value>>> = Vec::with_capacity(cases.len());
        let mut any_match = vec![self.mask_const(false); self.q];
        for case in cases {
            let v = match case.value {
                naga::SwitchValue::I32(v) => Some(v),
                naga::SwitchValue::U32(v) => Some(v as i32),
                naga::SwitchValue::Default => None,
            };
            matches.push(match v {
                Some(v) => {
                    let k = self.i_const(v);
                    let m: Vec<Value> = (0..self.q)
                        .map(|q| {
                            let eq = self.b.ins().icmp(IntCC::Equal, sel[q], k);
                            any_match[q] = self.b.ins().bor(any_match[q], eq);
                            self.b.ins().band(saved[q], eq)
                        })
                        .collect();
                    Some(m)
                }
                None => None,
            });
        }
        let brk = self.new_mask_vars();
        // `continue` in a switch targets the loop's mask (the analysis never makes such a loop
        // plain).
        let cont = match fr.loops.last() {
            Some(l) if l.plain.is_none() => l.cont.clone(),
            _ => self.new_mask_vars(),
        };
        fr.loops.push(LoopCtx {
            brk,
            cont,
            plain: None,
        });
        let mut fall = vec![self.mask_const(false); self.q];
        for (case, m) in cases.iter().zip(matches) {
            let m = match m {
                Some(m) => m,
                None => (0..self.q)
                    .map(|q| self.b.ins().band_not(saved[q], any_match[q]))
                    .collect(),
            };
            let start: Vec<Value> = (0..self.q)
                .map(|q| self.b.ins().bor(fall[q], m[q]))
                .collect();
            self.restore_exec(fr, &start, true);
            self.full = false;
            if !case.body.is_empty() {
                let e = self.exec_vals();
                let any = self.any_lane(&e);
                let run = self.b.create_block();
                let after = self.b.create_block();
                self.b.ins().brif(any, run, &[], after, &[]);
                self.b.switch_to_block(run);
                self.block(fr, &case.body)?;
                self.b.ins().jump(after, &[]);
                self.b.switch_to_block(after);
            }
            fall = if case.fall_through {
                self.exec_vals()
            } else {
                vec![self.mask_const(false); self.q]
            };
        }
        fr.loops.pop();
        self.restore_exec(fr, &saved, true);
        self.full = saved_full && !removes;
        Ok(())
    }

    fn stmt(&mut self, fr: &mut Frame<'a>, st: &'a Statement) -> Result<(), JitError> {
        match st {
            Statement::Emit(range) => {
                for h in range.clone() {
                    let c = if self.is_pointer(fr, h) {
                        Cached::Place(self.eval_place(fr, h)?)
                    } else {
                        Cached::Val(self.eval(fr, h)?)
                    };
                    fr.cache[h.index()] = Some(c);
                }
            }
            Statement::Block(b) => self.block(fr, b)?,
            Statement::If {
                condition,
                accept,
                reject,
            } if fr.uni.is_plain(st) => {
                // Uniform condition: every active lane takes the same side.
                let c = self.eval(fr, *condition)?;
                let c = self.force_scalar(&c.0[0]);
                let saved_full = self.full;
                let plain = Self::in_plain_loop(fr);
                let removes =
                    self.may_remove_lanes(accept, plain) || self.may_remove_lanes(reject, plain);
                let yes = self.b.create_block();
                let no = self.b.create_block();
                let after = self.b.create_block();
                self.brif_mask(c, yes, no);
                for (blk, body) in [(yes, accept), (no, reject)] {
                    self.b.switch_to_block(blk);
                    self.full = saved_full;
                    self.block(fr, body)?;
                    self.b.ins().jump(after, &[]);
                }
                self.b.switch_to_block(after);
                self.full = saved_full && !removes;
            }
            Statement::Loop {
                body,
                continuing,
                break_if,
            } if fr.uni.is_plain(st) => {
                // Uniform exits: an ordinary loop, no masks.
                let header = self.b.create_block();
                let run = self.b.create_block();
                let cont_b = self.b.create_block();
                let exit = self.b.create_block();
                fr.loops.push(LoopCtx {
                    brk: Vec::new(),
                    cont: Vec::new(),
                    plain: Some((exit, cont_b)),
                });
                self.b.ins().jump(header, &[]);
                self.b.switch_to_block(header);
                self.budget_check(run);
                self.block(fr, body)?;
                self.b.ins().jump(cont_b, &[]);
                self.b.switch_to_block(cont_b);
                self.block(fr, continuing)?;
                match break_if {
                    Some(cond) => {
                        let c = self.eval(fr, *cond)?;
                        let c = self.force_scalar(&c.0[0]);
                        self.brif_mask(c, exit, header);
                    }
                    None => {
                        self.b.ins().jump(header, &[]);
                    }
                }
                self.b.switch_to_block(exit);
                fr.loops.pop();
            }
            Statement::If {
                condition,
                accept,
                reject,
            } => {
                let c = self.eval(fr, *condition)?;
                let c = c.0[0].q.clone();
                let saved = self.exec_vals();
                let saved_full = self.full;
                let plain = Self::in_plain_loop(fr);
                let removes =
                    self.may_remove_lanes(accept, plain) || self.may_remove_lanes(reject, plain);
                for (side, body) in [(true, accept), (false, reject)] {
                    if body.is_empty() {
                        continue;
                    }
                    let m: Vec<Value> = (0..self.q)
                        .map(|q| {
                            if side {
                                self.b.ins().band(saved[q], c[q])
                            } else {
                                self.b.ins().band_not(saved[q], c[q])
                            }
                        })
                        .collect();
                    self.set_exec(&m);
                    self.full = false;
                    let any = self.any_lane(&m);
                    let run = self.b.create_block();
                    let after = self.b.create_block();
                    self.b.ins().brif(any, run, &[], after, &[]);
                    self.b.switch_to_block(run);
                    self.block(fr, body)?;
                    self.b.ins().jump(after, &[]);
                    self.b.switch_to_block(after);
                }
                if removes {
                    self.restore_exec(fr, &saved, true);
                } else {
                    self.set_exec(&saved);
                }
                self.full = saved_full && !removes;
            }
            Statement::Loop {
                body,
                continuing,
                break_if,
            } => {
                let saved = self.exec_vals();
                let saved_full = self.full;
                let brk = self.new_mask_vars();
                let cont = self.new_mask_vars();
                fr.loops.push(LoopCtx {
                    brk: brk.clone(),
                    cont: cont.clone(),
                    plain: None,
                });
                let header = self.b.create_block();
                let checked = self.b.create_block();
                let run = self.b.create_block();
                let exit = self.b.create_block();
                self.b.ins().jump(header, &[]);
                self.b.switch_to_block(header);
                self.budget_check(checked);
                let z = self.mask_const(false);
                for &c in &cont {
                    self.b.def_var(c, z);
                }
                self.restore_exec(fr, &saved, true);
                self.full = false;
                let e = self.exec_vals();
                let any = self.any_lane(&e);
                self.b.ins().brif(any, run, &[], exit, &[]);
                self.b.switch_to_block(run);
                self.block(fr, body)?;
                // `continue`d lanes run the continuing block (naga IR `Loop` semantics).
                for &c in &cont {
                    self.b.def_var(c, z);
                }
                self.restore_exec(fr, &saved, true);
                self.block(fr, continuing)?;
                if let Some(cond) = break_if {
                    let c = self.eval(fr, *cond)?;
                    for q in 0..self.q {
                        let e = self.b.use_var(self.exec[q]);
                        let m = self.b.ins().band(e, c.0[0].q[q]);
                        let old = self.b.use_var(brk[q]);
                        let nb = self.b.ins().bor(old, m);
                        self.b.def_var(brk[q], nb);
                    }
                }
                self.b.ins().jump(header, &[]);
                self.b.switch_to_block(exit);
                fr.loops.pop();
                self.restore_exec(fr, &saved, true);
                self.full = saved_full && !(self.may_remove_lanes_outside_loop(body));
            }
            Statement::Break | Statement::Continue => {
                let brk = matches!(st, Statement::Break);
                let l = fr
                    .loops
                    .last()
                    .ok_or_else(|| JitError::internal("break or continue outside a loop"))?;
                if let Some((exit, cont_b)) = l.plain {
                    // Plain loop: the analysis proved every active lane gets here.
                    self.b.ins().jump(if brk { exit } else { cont_b }, &[]);
                    let dead = self.b.create_block();
                    self.b.switch_to_block(dead);
                } else {
                    let v = if brk { l.brk.clone() } else { l.cont.clone() };
                    self.retire_exec(&v);
                }
            }
            Statement::Kill => {
                let d = self.dead.clone();
                self.retire_exec(&d);
            }
            Statement::Return { value } => {
                if fr.is_entry {
                    if let Some(v) = value {
                        let val = self.eval(fr, *v)?;
                        self.write_outputs(&val)?;
                    }
                    self.b.ins().jump(self.exit_block, &[]);
                    // Anything after is unreachable; give it a block to land in.
                    let dead = self.b.create_block();
                    self.b.switch_to_block(dead);
                } else {
                    if let (Some(v), Some(set)) = (value, fr.ret_set) {
                        let val = self.eval(fr, *v)?;
                        self.store_vars(set, 0, &val, &[], None);
                    }
                    let rm = fr
                        .ret_mask
                        .clone()
                        .ok_or_else(|| JitError::internal("return mask"))?;
                    self.retire_exec(&rm);
                }
            }
            Statement::Store { pointer, value } => {
                let p = self.eval_place(fr, *pointer)?;
                let v = self.eval(fr, *value)?;
                self.store_place(&p, &v)?;
            }
            Statement::Call {
                function,
                arguments,
                result,
            } => {
                // Inline unless the callee's whole call tree would exceed this function's budget;
                // then call it out of line.
                let weight = self.call_weight(*function);
                let outlined =
                    self.inlined.saturating_add(1).saturating_add(weight) > INLINE_BUDGET;
                if !outlined {
                    self.inlined += 1;
                }
                let callee = &self.m.functions[*function];
                let mut args = Vec::with_capacity(arguments.len());
                for (i, &a) in arguments.iter().enumerate() {
                    let ty = &self.m.types[callee.arguments[i].ty].inner;
                    args.push(match ty {
                        naga::TypeInner::Pointer { .. } | naga::TypeInner::ValuePointer { .. } => {
                            Arg::Place(self.eval_place(fr, a)?)
                        }
                        naga::TypeInner::Image { .. } | naga::TypeInner::Sampler { .. } => {
                            Arg::Global(self.resolve_global(fr, a)?)
                        }
                        _ => Arg::Val(self.eval(fr, a)?),
                    });
                }
                if outlined {
                    return self.call_outlined(fr, *function, args, *result);
                }
                let saved = self.exec_vals();
                let saved_full = self.full;
                let finfo = &self.info[*function];
                let flags: Vec<bool> = arguments
                    .iter()
                    .zip(&args)
                    .map(|(&a, arg)| matches!(arg, Arg::Val(_)) && fr.uni.uniform(a))
                    .collect();
                let divergent = fr.uni.divergent_calls.contains(&super::uniform::key(st));
                let uni = self.analysis(callee, flags, divergent);
                let mut callee_fr = self.new_frame(callee, finfo, args, false, uni)?;
                self.block(&mut callee_fr, &callee.body)?;
                let ret = match callee_fr.ret_set {
                    Some(set) => {
                        let n = self.vars[set].len();
                        Some(self.load_vars(set, 0, n, &[]))
                    }
                    None => None,
                };
                // Lanes that returned are active again in the caller; discarded ones are not.
                self.restore_exec_after_call(&saved);
                self.full = saved_full && !finfo.may_kill;
                if let (Some(r), Some(val)) = (result, ret) {
                    fr.cache[r.index()] = Some(Cached::Val(val));
                }
            }
            Statement::Switch { selector, cases } => self.switch(fr, *selector, cases)?,
            other => return Err(JitError::unsupported(format!("statement {other:?}"))),
        }
        Ok(())
    }

    /// Count one loop iteration against the budget, then continue in `next`.
    fn budget_check(&mut self, next: cranelift_codegen::ir::Block) {
        // Iteration budget, counted per batch (lanes run in lockstep).
        let n = self.b.use_var(self.loop_count);
        let n = self.b.ins().iadd_imm_s(n, 1);
        self.b.def_var(self.loop_count, n);
        let over = self
            .b
            .ins()
            .icmp(IntCC::UnsignedGreaterThan, n, self.budget);
        self.b.ins().brif(over, self.abort_block, &[], next, &[]);
        self.b.switch_to_block(next);
    }

    fn may_remove_lanes_outside_loop(&self, blk: &Block) -> bool {
        blk.iter().any(|st| match st {
            Statement::Kill | Statement::Return { .. } => true,
            Statement::Block(b) => self.may_remove_lanes_outside_loop(b),
            Statement::If { accept, reject, .. } => {
                self.may_remove_lanes_outside_loop(accept)
                    || self.may_remove_lanes_outside_loop(reject)
            }
            Statement::Loop { body, .. } => self.may_remove_lanes_outside_loop(body),
            Statement::Switch { cases, .. } => cases
                .iter()
                .any(|c| self.may_remove_lanes_outside_loop(&c.body)),
            Statement::Call { function, .. } => self.info[*function].may_kill,
            _ => false,
        })
    }
}
