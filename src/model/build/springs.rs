//! Spring–damper laws as a posture writes them (linear, cubic, tabulated), checked.

use super::context::*;
use crate::model::error::{shown, LoadError};
use crate::model::posture::SpringSpec;
use crate::model::*;

impl Posture<'_> {
    /// A joint spring: stiffness > 0 (a joint held by damping alone has no equilibrium).
    pub(super) fn spring(&self, key: &str, s: &SpringSpec) -> Result<Spring, LoadError> {
        self.law(key, s, false)
    }

    /// A coupling component, which may be a pure damper (stiffness 0, damping > 0): Cho & Yoon (2001)
    /// print kR1 = 0 with cR1 = 2576.5 N·m·s/rad at the hip bushing.
    pub(super) fn component(&self, key: &str, s: &SpringSpec) -> Result<Spring, LoadError> {
        self.law(key, s, true)
    }

    pub(super) fn law(
        &self,
        key: &str,
        s: &SpringSpec,
        damper_allowed: bool,
    ) -> Result<Spring, LoadError> {
        let bad = |k: &str, v: f64, what: &str, hint: &str| {
            self.err(
                &format!("{key}.{k}"),
                format!("`{key}`: {k} {} {what}", shown(v)),
            )
            .hint(hint.to_string())
        };
        let units = "N/m for translation, N·m/rad for rotation; remove the block for no spring";
        if !(s.damping.is_finite() && s.damping >= 0.0 && s.damping <= MAX_SPRING) {
            return Err(bad(
                "damping",
                s.damping,
                &format!("must be finite and ≥ 0 (at most {MAX_SPRING:e})"),
                "N·s/m for translation, N·m·s/rad for rotation",
            ));
        }
        let (stiffness, table) = match (s.stiffness, &s.table) {
            (Some(k), None) => {
                let pure_damper = damper_allowed && k == 0.0 && s.damping > 0.0;
                if !(pure_damper || (k.is_finite() && k > 0.0 && k <= MAX_SPRING)) {
                    let also = if damper_allowed { ", or 0 with damping > 0 (a pure damper)" } else { "" };
                    return Err(bad("stiffness", k, &format!("must be finite and > 0 (at most {MAX_SPRING:e}){also}"), units));
                }
                (k, None)
            }
            (None, Some(points)) => {
                let (table, slope) = self.table(key, points)?;
                self.tables.borrow_mut().push(table);
                (slope, Some(self.tables.borrow().len() - 1))
            }
            _ => {
                return Err(self
                    .err(key, format!("`{key}` needs exactly one of `stiffness` or `table`"))
                    .hint("e.g. `{ stiffness: 4.0e4, damping: 700 }` or `{ table: [[-0.01, -600], [0, 0], [0.01, 300]], damping: 700 }`"))
            }
        };
        let cubic = s.cubic.unwrap_or(0.0);
        if !(cubic.is_finite() && cubic.abs() <= 1e20) || (cubic != 0.0 && table.is_some()) {
            return Err(bad(
                "cubic",
                cubic,
                "must be a finite number, and only with `stiffness`",
                "f = stiffness·δ + cubic·δ³; negative values soften",
            ));
        }
        Ok(Spring {
            stiffness,
            damping: s.damping,
            cubic,
            table,
            preload: s.preload,
        })
    }

    /// Validates a force–deflection table: ≥ 2 points, deflections and forces strictly ascending (so the
    /// law can be inverted for preloads), passing through (0, 0). Returns it with its slope at 0.
    pub(super) fn table(
        &self,
        key: &str,
        points: &[[f64; 2]],
    ) -> Result<(ForceTable, f64), LoadError> {
        let hint = "`table: [[deflection, force], ...]` in m (or rad) and N (or N·m), both ascending, through [0, 0]";
        let tkey = format!("{key}.table");
        let ok = points.len() >= 2
            && points.iter().all(|p| {
                p[0].is_finite() && p[1].is_finite() && p[0].abs() <= 1e3 && p[1].abs() <= 1e12
            })
            && points
                .windows(2)
                .all(|w| w[1][0] > w[0][0] && w[1][1] > w[0][1]);
        if !ok {
            return Err(self.err(&tkey, format!("`{key}`: the table must have ≥ 2 finite points, deflection and force strictly ascending")).hint(hint));
        }
        let table = ForceTable {
            deflection: points.iter().map(|p| p[0]).collect(),
            force: points.iter().map(|p| p[1]).collect(),
        };
        let (d, f) = (&table.deflection, &table.force);
        let i = d
            .iter()
            .rposition(|x| *x <= 0.0)
            .unwrap_or(0)
            .min(d.len() - 2);
        let slope = (f[i + 1] - f[i]) / (d[i + 1] - d[i]);
        let f0 = f[i] + slope * (0.0 - d[i]);
        let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if f0.abs() > 1e-9 * scale {
            return Err(self
                .err(
                    &tkey,
                    format!("`{key}`: the table gives {f0} at zero deflection, not 0"),
                )
                .hint(hint));
        }
        Ok((table, slope))
    }
}
