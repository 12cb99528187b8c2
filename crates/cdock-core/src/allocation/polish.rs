//! The polish of a fixed-`V_c` solution: moved into its bounds, then the equality
//! residuals that a solver's tolerance leaves (the charge balance and, where asked, the
//! force balance) removed by the least-norm change of the variables strictly inside their
//! bounds, in a few rounds (`super::dense::least_norm_step`).

use nalgebra::{SMatrix, SVector};

use super::dense::{At, clamp, least_norm_step};
use super::problem::{NX, VcProblem};
use super::settings::Tolerances;

/// Columns of the polishing step: the currents and `f_c`.
const NV_POLISH: usize = NX + 1;

impl VcProblem {
    /// Moves a solution into the bounds, then removes what is left of the equality
    /// residuals (the charge balance and, when `force_rows`, the force balance) by the
    /// least-norm change of the variables strictly inside their bounds (`x` scaled
    /// currents, `coulomb` = `f_c`, units of `F_s`), clamping into the bounds after each of
    /// [`Tolerances::polish_rounds`] rounds.
    pub fn polish(
        &self,
        x: &mut SVector<f64, NX>,
        coulomb: &mut f64,
        force_rows: bool,
        tolerances: &Tolerances,
    ) {
        self.clamp_into_bounds(x, coulomb);
        for _ in 0..tolerances.polish_rounds {
            if !self.correct(x, coulomb, force_rows, tolerances) {
                break;
            }
            self.clamp_into_bounds(x, coulomb);
        }
    }

    /// Moves `x` into `[0, 1]` and the groups, `coulomb` into its range.
    fn clamp_into_bounds(&self, x: &mut SVector<f64, NX>, coulomb: &mut f64) {
        for v in x.iter_mut().take(self.n) {
            *v = v.clamp(0.0, 1.0);
        }
        for g in self.groups() {
            if let Some(second) = g.second {
                let total = x.at(g.first, 0) + x.at(second, 0);
                if total > 1.0 {
                    x.put(g.first, 0, x.at(g.first, 0) / total);
                    x.put(second, 0, x.at(second, 0) / total);
                }
            }
        }
        *coulomb = clamp(
            *coulomb,
            self.coulomb_lo,
            self.coulomb_hi.max(self.coulomb_lo),
        );
    }

    /// One least-norm correction of the equality residuals over the variables strictly
    /// inside their bounds; `false` when there is nothing (left) to correct. Out of line:
    /// its matrices are on the stack only while it runs, not beside the QP solve's.
    #[inline(never)]
    fn correct(
        &self,
        x: &mut SVector<f64, NX>,
        coulomb: &mut f64,
        force_rows: bool,
        tolerances: &Tolerances,
    ) -> bool {
        // At most NX by construction; the `min` lets the optimiser drop the views' checks.
        let n = self.n.min(NX);
        let mut residual = nalgebra::Vector4::<f64>::zeros();
        residual.put(
            0,
            0,
            self.charge.rows(0, n).dot(&x.rows(0, n)) - self.charge_target,
        );
        if force_rows {
            let force = self.thrust.columns(0, n) * x.rows(0, n) + self.u * *coulomb - self.force;
            for i in 0..3 {
                residual.put(i + 1, 0, force.at(i, 0));
            }
        }
        if residual.amax() <= tolerances.polish_done {
            return false;
        }
        // Free: strictly inside its own bounds and its group's.
        let mut free = SVector::<bool, NX>::repeat(false);
        for g in self.groups() {
            let spare = 1.0 - x.at(g.first, 0) - g.second.map_or(0.0, |k| x.at(k, 0));
            for k in [Some(g.first), g.second].into_iter().flatten() {
                free.put(k, 0, spare > 0.0 && x.at(k, 0) > 0.0 && x.at(k, 0) < 1.0);
            }
        }
        let coulomb_free = force_rows && *coulomb > self.coulomb_lo && *coulomb < self.coulomb_hi;
        // Rows: charge, then force; columns: the currents, then f_c.
        let rows = if force_rows { 4 } else { 1 };
        let mut a = SMatrix::<f64, 4, NV_POLISH>::zeros();
        for k in (0..n).filter(|&k| free.at(k, 0)) {
            a.put(0, k, self.charge.at(k, 0));
            if force_rows {
                for i in 0..3 {
                    a.put(i + 1, k, self.thrust.at(i, k));
                }
            }
        }
        if coulomb_free {
            for i in 0..3 {
                a.put(i + 1, NX, self.u.at(i, 0));
            }
        }
        let Some(step) = least_norm_step(&a, &residual, rows, tolerances.polish_regularisation)
        else {
            return false;
        };
        for k in 0..n {
            x.put(k, 0, x.at(k, 0) - (step.at(k, 0)));
        }
        *coulomb -= step.at(NX, 0);
        true
    }
}
