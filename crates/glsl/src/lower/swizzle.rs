//! Swizzles naga cannot store through (GLSL 1.10 §5.5, §5.8: a swizzle without repeated
//! components is an l-value, and so is a component of a matrix column): rewritten on tokens
//! into forms naga takes on both sides of `=`.
//! - `v.zyx.x` (swizzle of a swizzle) → `v.z`, composed;
//! - `v.wzyx[2]` → `v.y`; `v.wzyx[e]` → `v[int[4](3, 2, 1, 0)[e]]`;
//! - `m[0].x` with `m` a matrix → `m[0][0]`.

use super::Lowerer;
use crate::items::matching;
use crate::pp::TokKind;

/// Component indices of a swizzle name (`zyx` → [2, 1, 0]), all letters from one set.
fn components(s: &str) -> Option<Vec<usize>> {
    if s.is_empty() || s.len() > 4 {
        return None;
    }
    ["xyzw", "rgba", "stpq"].iter().find_map(|set| {
        s.chars()
            .map(|c| set.find(c))
            .collect::<Option<Vec<usize>>>()
    })
}

impl Lowerer<'_> {
    /// At a `.` (token `i`): the rewritten swizzle and the number of tokens it consumed, or
    /// `None` when the tokens are left as they are.
    pub(super) fn swizzle(&mut self, i: usize, end: usize) -> Option<usize> {
        let toks = self.toks;
        let name = toks.get(i + 1).filter(|_| i + 1 < end)?;
        let mut comps = components(&name.text)?;
        let mut j = i + 2;
        while j + 1 < end && toks[j].is(".") {
            let Some(c2) = components(&toks[j + 1].text) else {
                break;
            };
            if c2.iter().any(|&k| k >= comps.len()) {
                break;
            }
            comps = c2.iter().map(|&k| comps[k]).collect();
            j += 2;
        }
        let composed = j > i + 2;
        let mut dynamic = None;
        if j < end && toks[j].is("[") && comps.len() >= 2 {
            let close = matching(toks, j, "[", "]");
            if close < end {
                let idx = &toks[j + 1..close];
                match idx {
                    [k] if k.kind == TokKind::Int => {
                        let k: usize = k.text.parse().ok()?;
                        if k >= comps.len() {
                            return None; // out of range: let naga report it
                        }
                        comps = vec![comps[k]];
                        j = close + 1;
                    }
                    _ => dynamic = Some(close),
                }
            }
        }
        let column = comps.len() == 1 && dynamic.is_none() && self.after_matrix_column(i);
        if !composed && dynamic.is_none() && j == i + 2 && !column {
            return None;
        }
        if self.names_a_member(&name.text) {
            return None;
        }
        if let Some(close) = dynamic {
            let list: Vec<String> = comps.iter().map(|k| k.to_string()).collect();
            self.emit(format!("[int[{}]({})[", comps.len(), list.join(", ")), i);
            self.range(j + 1..close);
            self.emit("]]", close);
            return Some(close + 1 - i);
        }
        if column {
            self.emit(format!("[{}]", comps[0]), i);
        } else {
            let s: String = comps.iter().map(|&k| b"xyzw"[k] as char).collect();
            self.emit(format!(".{s}"), i);
        }
        Some(j - i)
    }

    /// Whether token `i` follows `m[…]` with `m` a matrix (not a member of something).
    fn after_matrix_column(&self, i: usize) -> bool {
        let toks = self.toks;
        if i == 0 || !toks[i - 1].is("]") {
            return false;
        }
        let mut depth = 0;
        let mut k = i - 1;
        loop {
            match toks[k].text.as_str() {
                "]" => depth += 1,
                "[" => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                _ => {}
            }
            if k == 0 {
                return false;
            }
            k -= 1;
        }
        k > 0 && self.scan.matrices.contains(&toks[k - 1].text) && !(k > 1 && toks[k - 2].is("."))
    }

    /// Whether `n` is declared somewhere as a name (a struct member called `xy`, say), in
    /// which case `.n` may be a member access, not a swizzle.
    fn names_a_member(&self, n: &str) -> bool {
        self.toks
            .windows(2)
            .any(|w| w[1].text == n && self.scan.is_type(&w[0].text))
    }
}
