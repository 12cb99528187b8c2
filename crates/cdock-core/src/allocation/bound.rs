//! Lower bounds on the fixed-`V_c` optimum over an interval of `V_c` (Lagrangian cuts):
//! the reason the outer search in [`super::search`] finds the global optimum.
//!
//! For fixed `V_c` the scaled problem of [`super::problem`] is a convex QP. Dualise its
//! equality rows (force `T x + u f_c = F` with multipliers `lambda` in R^3, charge `a^T x
//! = q` with `nu`) and keep the bounds (`x >= 0`, the groups, `f_c` in its range): for
//! *any* `(lambda, nu)` and *any* `V_c`, weak duality gives
//!
//! `J(V_c) >= lambda^T F + nu q + sum_groups min_{x in group} (1/2 h x^2 + g(V_c)^T x)
//!            + min_{f in [f_lo(V_c), f_hi(V_c)]} (-lambda^T u) f`,
//!
//! with `g_k(V_c) = l_k - nu a_k - lambda^T T_k(V_c)`, and equality at the `V_c` whose
//! optimal multipliers are used (strong duality of a convex QP). A *cut* is such a pair
//! `(lambda, nu)`, taken from any solve. Over an interval `[alpha, beta]` inside one
//! segment (the same variables throughout), `lambda^T T_k(V_c) = (lambda^T d_k) s_k(V_c)`
//! with `s_k` the thrust per unit current, monotone in `V_c`; each group's minimum is
//! nondecreasing in every `g_k`, so using for each `g_k` the smaller of its values at the
//! two ends, and for `f` an enclosure of the Coulomb range over the interval, bounds `J`
//! from below on the whole interval in closed form (no QP).
//!
//! The least-residual problem (when the force cannot be met) has the same structure:
//! `R = 1/2 |r|^2 + delta cost` with `r = F - T x - u f_c` dualised by `lambda` (its
//! optimum `lambda = r*`) adds `-|lambda|^2 / 2` and scales the costs by `delta`; with the
//! costs dropped it bounds `|r|^2 / 2` itself and so proves that no `V_c` in the interval
//! meets the force.

use nalgebra::Vector3;

use super::dense::At;
use super::problem::{NX, VcProblem};
use super::setup::Setup;

/// Which problem a cut bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CutKind {
    /// The meet-the-force QP: bounds `J` (scaled objective).
    Meet,
    /// The least-residual QP with cost weight `delta`: bounds `R = 1/2 |r|^2 + delta cost`.
    Residual,
}

/// Multipliers of the equality rows of one fixed-`V_c` solve (scaled units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cut {
    /// Force-row multipliers, chaser RTN, scaled.
    pub lambda: Vector3<f64>,
    /// Charge-row multiplier, scaled.
    pub nu: f64,
    /// The problem it bounds.
    pub kind: CutKind,
}

/// What a bound is asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    /// The objective of the cut's own problem (`J` or `R`).
    Value,
    /// `|r|^2 / 2` alone (residual cuts): a positive bound proves the force unreachable.
    PureResidual,
}

/// `min 1/2 h x^2 + g x` over `0 <= x <= 1`.
fn single_min(h: f64, g: f64) -> f64 {
    if h > 0.0 {
        let x = (-g / h).clamp(0.0, 1.0);
        0.5 * h * x * x + g * x
    } else {
        g.min(0.0)
    }
}

/// `min 1/2 h1 x1^2 + g1 x1 + 1/2 h2 x2^2 + g2 x2` over `x >= 0`, `x1 + x2 <= 1`.
/// Nondecreasing in `g1` and `g2`.
fn pair_min(h1: f64, g1: f64, h2: f64, g2: f64) -> f64 {
    let clamp = |h: f64, g: f64| {
        if h > 0.0 {
            (-g / h).clamp(0.0, 1.0)
        } else if g < 0.0 {
            1.0
        } else {
            0.0
        }
    };
    let (x1, x2) = (clamp(h1, g1), clamp(h2, g2));
    if x1 + x2 <= 1.0 {
        return 0.5 * h1 * x1 * x1 + g1 * x1 + 0.5 * h2 * x2 * x2 + g2 * x2;
    }
    // The sum constraint is active: x1 = t, x2 = 1 - t.
    let t = if h1 + h2 > 0.0 {
        ((h2 + g2 - g1) / (h1 + h2)).clamp(0.0, 1.0)
    } else if g1 < g2 {
        1.0
    } else {
        0.0
    };
    let s = 1.0 - t;
    0.5 * h1 * t * t + g1 * t + 0.5 * h2 * s * s + g2 * s
}

/// A cut's per-variable terms over `[p_lo.vc, p_hi.vc]`: the cost curvature `h_k` and
/// the slope without thrust `l_k - nu a_k` of variable `k` in the bounded problem, and
/// `lambda^T T_k` at both ends (scaled). Computed once per cut and piece, they give the
/// group term over the piece and the dual function at either end.
struct CutTerms {
    h: [f64; NX],
    base: [f64; NX],
    at_lo: [f64; NX],
    at_hi: [f64; NX],
}

impl CutTerms {
    fn new(
        cut: &Cut,
        target: Target,
        residual_weight: f64,
        p_lo: &VcProblem,
        p_hi: &VcProblem,
    ) -> Self {
        let mut terms = Self {
            h: [0.0; NX],
            base: [0.0; NX],
            at_lo: [0.0; NX],
            at_hi: [0.0; NX],
        };
        for k in 0..p_lo.n.min(NX) {
            // Cost curvature and slope of variable k in the bounded problem (the same at
            // both ends: a segment has one set of variables).
            let hess = p_lo.hess.at(k, 0);
            let (h, l) = match (cut.kind, target) {
                (CutKind::Meet, _) => (hess, p_lo.lin.at(k, 0)),
                (CutKind::Residual, Target::PureResidual) => (0.0, 0.0),
                (CutKind::Residual, Target::Value) if hess > 0.0 => (residual_weight * hess, 0.0),
                (CutKind::Residual, Target::Value) => {
                    (residual_weight, residual_weight * p_lo.lin.at(k, 0))
                }
            };
            if let (Some(hk), Some(bk), Some(lo), Some(hi)) = (
                terms.h.get_mut(k),
                terms.base.get_mut(k),
                terms.at_lo.get_mut(k),
                terms.at_hi.get_mut(k),
            ) {
                *hk = h;
                *bk = l - cut.nu * p_lo.charge.at(k, 0);
                *lo = cut.lambda.dot(&p_lo.thrust.column(k));
                *hi = cut.lambda.dot(&p_hi.thrust.column(k));
            }
        }
        terms
    }

    /// The sum of the groups' minima with `lambda^T T_k` taken as `thrust(at_lo, at_hi)`.
    fn groups(&self, p: &VcProblem, thrust: impl Fn(f64, f64) -> f64) -> f64 {
        let get = |a: &[f64; NX], k: usize| a.get(k).copied().unwrap_or(0.0);
        let g = |k: usize| get(&self.base, k) - thrust(get(&self.at_lo, k), get(&self.at_hi, k));
        let h = |k: usize| get(&self.h, k);
        p.groups()
            .iter()
            .map(|grp| match grp.second {
                Some(s) => pair_min(h(grp.first), g(grp.first), h(s), g(s)),
                None => single_min(h(grp.first), g(grp.first)),
            })
            .sum()
    }

    /// The group term over the piece: each `g_k` at its worst end.
    fn over_piece(&self, p_lo: &VcProblem) -> f64 {
        self.groups(p_lo, f64::max)
    }
}

/// The demand-independent part of a cut's bound over `[p_lo.vc, p_hi.vc]`: the sum of the
/// groups' minima. `p_lo` and `p_hi` are the problems at the interval's ends (same
/// segment, so the same variables).
pub(crate) fn group_term(
    cut: &Cut,
    target: Target,
    residual_weight: f64,
    p_lo: &VcProblem,
    p_hi: &VcProblem,
) -> f64 {
    CutTerms::new(cut, target, residual_weight, p_lo, p_hi).over_piece(p_lo)
}

/// The demand-dependent part of a cut's bound: the constant `lambda^T F + nu q` (less
/// `|lambda|^2 / 2` for residual cuts) and the Coulomb term over the enclosure
/// `[f_lo, f_hi]` (scaled).
pub(crate) fn demand_term(
    cut: &Cut,
    force: &Vector3<f64>,
    charge_target: f64,
    u: &Vector3<f64>,
    coulomb: (f64, f64),
) -> f64 {
    let mut constant = cut.lambda.dot(force) + cut.nu * charge_target;
    if cut.kind == CutKind::Residual {
        constant -= 0.5 * cut.lambda.norm_squared();
    }
    let kappa = -cut.lambda.dot(u);
    let (f_lo, f_hi) = coulomb;
    constant
        + if kappa >= 0.0 {
            kappa * f_lo
        } else {
            kappa * f_hi
        }
}

/// Enclosure (N) of the Coulomb force along `u` over every allowed `V_t` and every `V_c`
/// in `[alpha, beta]` (V). For the bilinear models `f = k V_t V_c` its extremes over that
/// polygon lie where `V_c` is an end, a kink of the `V_t` interval (`+-(V_t,max - dV)`)
/// or the vertex of a diagonal edge (`+-dV/2`): the hull of the exact fixed-`V_c` ranges
/// there is exact. For the two-sphere model the hull at the ends is widened by a
/// Lipschitz bound of the range's ends times half the width.
pub(crate) fn coulomb_enclosure_n(setup: &Setup<'_>, alpha: f64, beta: f64) -> (f64, f64) {
    let (mut lo, mut hi) = setup.coulomb_range_n(alpha);
    let mut include = |v: f64| {
        let (l, h) = setup.coulomb_range_n(v);
        lo = lo.min(l);
        hi = hi.max(h);
    };
    include(beta);
    if let Some(dv) = setup.demand.max_potential_difference_v {
        let vt = setup.config.target_voltage_max_v;
        for v in [0.5 * dv, -0.5 * dv, vt - dv, dv - vt] {
            if v > alpha && v < beta {
                include(v);
            }
        }
    }
    let pad = 0.5 * (beta - alpha) * setup.coulomb_lipschitz_n_per_v();
    (lo - pad, hi + pad)
}

/// A cut's lower bound over `[p_lo.vc, p_hi.vc]` (scaled units of its problem): the larger
/// of the first-order bound (each group at its worst end) and, where it applies, the
/// second-order bound of [`curvature_bound`].
#[cfg(test)]
pub(crate) fn lower_bound(
    cut: &Cut,
    target: Target,
    residual_weight: f64,
    setup: &Setup<'_>,
    p_lo: &VcProblem,
    p_hi: &VcProblem,
) -> f64 {
    let enclosure = scaled_enclosure(setup, p_lo, p_hi);
    piece_bound(cut, target, residual_weight, setup, p_lo, p_hi, enclosure).0
}

/// [`coulomb_enclosure_n`] over `[p_lo.vc, p_hi.vc]` in units of the force scale: what
/// [`piece_bound`] takes (the same for every cut of a piece).
pub(crate) fn scaled_enclosure(
    setup: &Setup<'_>,
    p_lo: &VcProblem,
    p_hi: &VcProblem,
) -> (f64, f64) {
    let (f_lo, f_hi) = coulomb_enclosure_n(setup, p_lo.vc_v, p_hi.vc_v);
    let f_s = setup.force_scale_n;
    (f_lo / f_s, f_hi / f_s)
}

/// A cut's lower bound over `[p_lo.vc, p_hi.vc]` (scaled units of its problem) and its
/// group term ([`group_term`]): the larger of the first-order bound (each group at its
/// worst end) and, where it applies, the second-order bound of [`curvature_bound`].
/// `enclosure` is [`scaled_enclosure`] of the piece.
#[inline(never)]
pub(crate) fn piece_bound(
    cut: &Cut,
    target: Target,
    residual_weight: f64,
    setup: &Setup<'_>,
    p_lo: &VcProblem,
    p_hi: &VcProblem,
    enclosure: (f64, f64),
) -> (f64, f64) {
    let terms = CutTerms::new(cut, target, residual_weight, p_lo, p_hi);
    let groups = terms.over_piece(p_lo);
    let first = groups + demand_term(cut, &p_lo.force, p_lo.charge_target, &p_lo.u, enclosure);
    let bound = match curvature_bound(cut, &terms, setup, p_lo, p_hi) {
        Some(second) => first.max(second),
        None => first,
    };
    (bound, groups)
}

/// The dual function of a cut at one end of a piece (the problem `p` there, the cut's
/// terms over the piece with `lambda^T T_k` at that end, `thrust`), exact.
fn dual_at(cut: &Cut, terms: &CutTerms, p: &VcProblem, thrust: impl Fn(f64, f64) -> f64) -> f64 {
    terms.groups(p, thrust)
        + demand_term(
            cut,
            &p.force,
            p.charge_target,
            &p.u,
            (p.coulomb_lo, p.coulomb_hi),
        )
}

/// The largest distance from its chord of a function `c sqrt(x)` (`x` affine in the
/// piece's parameter, `c` of either sign) whose values at the ends are `a` and `b`: with
/// `x` from `x1` to `x2` it is `|c| (sqrt(x2) - sqrt(x1))^2 / (4 (sqrt(x1) + sqrt(x2)))`,
/// at `sqrt(x) = (sqrt(x1) + sqrt(x2)) / 2`, i.e. `(b - a)^2 / (4 (|a| + |b|))`; 0 for
/// `a = b = 0`.
fn square_root_chord_distance(a: f64, b: f64) -> f64 {
    let size = a.abs() + b.abs();
    if size > 0.0 {
        (b - a) * (b - a) / (4.0 * size)
    } else {
        0.0
    }
}

/// The second-order bound over `[alpha, beta]` (the potentials of `p_lo`, `p_hi`): the
/// dual function is a concave function `G` of the thrust columns `T_k(V_c)` (each group's
/// minimum is concave in its linear coefficients, which are affine in the columns) and,
/// for the bilinear models without a potential-difference limit on a piece that does not
/// straddle `0`, of the Coulomb range's ends, which are linear in `V_c` there. Along the
/// chord between the two ends a concave function is at least its smaller end value; the
/// columns leave the chord by at most the largest distance of `sqrt(V_eff)` from its
/// chord (`T_k ~ sqrt(V_eff)` along the thruster's direction: for `x` from `x1` to `x2`,
/// `(sqrt(x2) - sqrt(x1))^2 / (4 (sqrt(x1) + sqrt(x2)))`, exact, and finite up to an open
/// limit where the second derivative is not) and `G` changes by at most
/// `|lambda^T dT_k|` per column change (its current is at most one). So `min(G(alpha), G(beta))` less that
/// remainder bounds the dual function on the whole piece, tight to second order in the
/// width: this is what lets a piece next to a smooth minimum be pruned.
fn curvature_bound(
    cut: &Cut,
    terms: &CutTerms,
    setup: &Setup<'_>,
    p_lo: &VcProblem,
    p_hi: &VcProblem,
) -> Option<f64> {
    let (alpha, beta) = (p_lo.vc_v, p_hi.vc_v);
    let bilinear = setup.coulomb_lipschitz_n_per_v() == 0.0;
    let straddles = alpha < 0.0 && beta > 0.0;
    if !bilinear || straddles {
        return None;
    }
    let w = beta - alpha;
    let mut remainder = 0.0;
    if let Some(dv) = setup.demand.max_potential_difference_v {
        // The ends of the Coulomb range are quadratic in V_c between the kinks of the
        // target interval: they leave their chord by at most w^2/8 of their second
        // derivative, which the Coulomb term of G feels times |lambda^T u|.
        let vt = setup.config.target_voltage_max_v;
        if [0.5 * dv, -0.5 * dv, vt - dv, dv - vt]
            .iter()
            .any(|&k| k > alpha && k < beta)
        {
            return None;
        }
        remainder += cut.lambda.dot(&p_lo.u).abs() * setup.coulomb_curvature_n_per_v2()
            / setup.force_scale_n
            * w
            * w
            / 8.0;
    }
    for (k, var) in p_lo.vars.iter().enumerate().take(p_lo.n) {
        if !matches!(var, super::problem::Var::Thruster { .. }) {
            continue;
        }
        // lambda^T T_k(V_c) = (lambda^T d_k) s(V_c) with s ~ sqrt(V_eff), V_eff affine in
        // V_c: a concave function, whose largest distance from its chord over the piece
        // is (sqrt(x2) - sqrt(x1))^2 / (4 (sqrt(x1) + sqrt(x2))) in units of its scale,
        // i.e. (b - a)^2 / (4 (|a| + |b|)) with a, b its values at the ends.
        let (a, b) = (
            terms.at_lo.get(k).copied().unwrap_or(0.0),
            terms.at_hi.get(k).copied().unwrap_or(0.0),
        );
        remainder += square_root_chord_distance(a, b);
    }
    let ends = dual_at(cut, terms, p_lo, |lo, _| lo).min(dual_at(cut, terms, p_hi, |_, hi| hi));
    Some(ends - remainder)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column remainder of the second-order bound, `(b - a)^2 / (4 (|a| + |b|))` for a
    /// column `c sqrt(x)` with values `a`, `b` at the ends, against the largest distance of
    /// `c sqrt(x)` from its chord on a fine grid, up to an open limit (`x1 -> 0`) and for
    /// either sign of `c`.
    #[test]
    fn square_root_chord_distance_matches_a_grid() {
        for (x1, x2, c) in [
            (1.0, 1.37, 1.0),
            (1.0, 101.0, -2.5),
            (1e-6, 3.0, 0.7),
            (1500.0, 3500.0, 1e-3),
            (21_500.0, 21_500.5, -4.0),
        ] {
            let (a, b): (f64, f64) = (c * f64::sqrt(x1), c * f64::sqrt(x2));
            let formula = square_root_chord_distance(a, b);
            let n = 200_000;
            let grid = (0..=n)
                .map(|i| {
                    let t = f64::from(i) / f64::from(n);
                    let x = x1 + t * (x2 - x1);
                    (c * x.sqrt() - (a + t * (b - a))).abs()
                })
                .fold(0.0, f64::max);
            // The grid's own rounding: differences of values of size |a|, |b|.
            let rounding = 8.0 * f64::EPSILON * a.abs().max(b.abs());
            assert!(
                grid <= formula + rounding && formula - grid <= 1e-6 * formula + rounding,
                "x {x1}..{x2}, c {c}: formula {formula:e}, grid {grid:e}"
            );
        }
    }

    /// The closed-form group minima against a fine grid.
    #[test]
    fn pair_min_matches_a_grid() {
        let cases = [
            (1.0, -0.3, 2.0, -0.4),
            (1.0, -2.0, 1.0, -2.0),
            (0.5, 0.2, 3.0, -5.0),
            (0.0, -1.0, 0.0, -0.5),
            (0.0, 0.3, 1.0, -0.2),
            (2.0, 1.0, 2.0, 1.0),
        ];
        for (h1, g1, h2, g2) in cases {
            let n = 2000;
            let mut best = f64::INFINITY;
            for i in 0..=n {
                for j in 0..=(n - i) {
                    let (x1, x2) = (i as f64 / n as f64, j as f64 / n as f64);
                    best = best.min(0.5 * h1 * x1 * x1 + g1 * x1 + 0.5 * h2 * x2 * x2 + g2 * x2);
                }
            }
            let exact = pair_min(h1, g1, h2, g2);
            assert!(
                exact <= best + 1e-12,
                "{h1} {g1} {h2} {g2}: {exact} > grid {best}"
            );
            assert!(
                best - exact < 1e-5,
                "{h1} {g1} {h2} {g2}: {exact} vs grid {best}"
            );
        }
        for (h, g) in [
            (1.0, -0.5),
            (1.0, -3.0),
            (0.0, -1.0),
            (0.0, 1.0),
            (2.0, 0.1),
        ] {
            let best = (0..=10_000)
                .map(|i| {
                    let x = i as f64 / 10_000.0;
                    0.5 * h * x * x + g * x
                })
                .fold(f64::INFINITY, f64::min);
            assert!((single_min(h, g) - best).abs() < 1e-7);
        }
    }
}
