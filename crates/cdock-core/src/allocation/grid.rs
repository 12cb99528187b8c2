//! A grid-and-golden-section search over the chaser potential `V_c`, used by the eq 71
//! allocator when a potential-difference limit makes its optimum leave `+V_c,lim`
//! ([`super::simplified`]); the allocators that solve the full problem use the certified
//! search of [`super::search`]. It is not certified: a valley between grid points can be
//! missed.
//!
//! 1. A grid: [`SearchSettings::grid_points`](super::SearchSettings) uniform points over
//!    `[-V_c,lim, V_c,lim]` (ends included) and the breakpoints where the fixed-`V_c`
//!    problem changes form (`0`, `+-V_th,j`, the gun's emission limit), in increasing order.
//! 2. Golden-section search on the brackets formed by the neighbours of the two best
//!    local minima of the grid (the second only if its grid value is within 25 % of the
//!    best), down to [`SearchSettings::tolerance_v`](super::SearchSettings).
//!    The problem is nearly symmetric under `V_c -> -V_c` (the gun and `I_env` break
//!    the symmetry), so its two best valleys are often of nearly equal depth on either
//!    side of zero, and the better grid point need not lie in the deeper one.
//!
//! Candidates are compared lexicographically (`Merit`): least force residual (zero
//! when the force is met), then least objective, then least `|V_c|`, then positive `V_c`.
//! The best point evaluated anywhere is returned, so a grid point (such as the end of the
//! interval) is returned exactly.

use super::setup::{MAX_BREAKPOINTS, Setup};
use super::{Allocation, AllocationError, MAX_GRID_POINTS};

/// `1 / phi`, the golden-section ratio.
const INV_PHI: f64 = 0.618_033_988_749_894_8;
/// Most grid points including breakpoints.
const MAX_POINTS: usize = MAX_GRID_POINTS + MAX_BREAKPOINTS;
/// How many of the best local minima of the grid are refined.
const REFINED_MINIMA: usize = 2;

/// What candidates are ranked by (see the module docs).
#[derive(Debug, Clone, Copy)]
struct Merit {
    residual_n: f64,
    objective: f64,
    vc_v: f64,
}

impl Merit {
    /// The merit of an allocation at `vc` (V); `None` (charge not balanced) ranks last.
    fn of(candidate: Option<&Allocation>, vc: f64) -> Self {
        match candidate {
            Some(a) => Self {
                residual_n: a.residual_n(),
                objective: a.objective,
                vc_v: a.chaser_potential_v,
            },
            None => Self {
                residual_n: f64::INFINITY,
                objective: f64::INFINITY,
                vc_v: vc,
            },
        }
    }

    /// Whether this grid merit is within `valley_margin`
    /// ([`Tolerances::valley_margin`](super::Tolerances::valley_margin)) of `best`'s.
    fn competitive_with(&self, best: &Self, valley_margin: f64) -> bool {
        let margin = 1.0 + valley_margin;
        if best.residual_n > 0.0 || self.residual_n > 0.0 {
            self.residual_n <= best.residual_n * margin
        } else {
            self.objective <= best.objective * margin
        }
    }

    fn better(&self, other: &Self) -> bool {
        if self.residual_n != other.residual_n {
            return self.residual_n < other.residual_n;
        }
        if self.objective != other.objective {
            return self.objective < other.objective;
        }
        let (a, b) = (self.vc_v, other.vc_v);
        if a.abs() != b.abs() {
            return a.abs() < b.abs();
        }
        a > b
    }
}

/// The solver handed to the search: the allocation at a chaser potential (V), or `None`
/// where the charge balance cannot be met.
type Solve<'s> = dyn FnMut(f64) -> Result<Option<Allocation>, AllocationError> + 's;

/// The best allocation found so far and its merit.
struct Best {
    allocation: Option<Allocation>,
    merit: Merit,
}

impl Best {
    /// Evaluates `vc`, keeps the allocation if it is the best, returns its merit.
    fn evaluate(&mut self, solve: &mut Solve<'_>, vc: f64) -> Result<Merit, AllocationError> {
        let candidate = solve(vc)?;
        let merit = Merit::of(candidate.as_ref(), vc);
        if candidate.is_some() && merit.better(&self.merit) {
            self.allocation = candidate;
            self.merit = merit;
        }
        Ok(merit)
    }
}

/// Searches `V_c` with `solve(vc)`: the allocation at that potential, or `None` where the
/// charge balance cannot be met.
///
/// # Errors
/// [`AllocationError::ChargeBalanceInfeasible`] when no potential tried balances the
/// charge; errors of `solve`.
pub(crate) fn grid_search(
    setup: &Setup<'_>,
    mut solve: impl FnMut(f64) -> Result<Option<Allocation>, AllocationError>,
) -> Result<Allocation, AllocationError> {
    let solve: &mut Solve<'_> = &mut solve;
    let (points, count) = grid(setup);
    let grid = points.get(..count).unwrap_or(&[]);
    let mut best = Best {
        allocation: None,
        merit: Merit::of(None, 0.0),
    };
    let mut merits = [Merit::of(None, 0.0); MAX_POINTS];
    for (&vc, slot) in grid.iter().zip(merits.iter_mut()) {
        *slot = best.evaluate(solve, vc)?;
    }
    let merits = merits.get(..count).unwrap_or(&[]);

    // The best grid points that are not worse than their neighbours.
    let mut refine: [Option<usize>; REFINED_MINIMA] = [None; REFINED_MINIMA];
    for (i, m) in merits.iter().enumerate() {
        let left = i.checked_sub(1).and_then(|j| merits.get(j));
        let right = merits.get(i + 1);
        let local = [left, right].into_iter().flatten().all(|n| !n.better(m));
        if !local || m.residual_n == f64::INFINITY {
            continue;
        }
        // Insert into the ranked list of local minima.
        let mut current = Some(i);
        for slot in refine.iter_mut() {
            let Some(c) = current else { break };
            match *slot {
                Some(s)
                    if merits
                        .get(s)
                        .is_some_and(|ms| !merits.get(c).is_some_and(|mc| mc.better(ms))) => {}
                _ => {
                    current = *slot;
                    *slot = Some(c);
                }
            }
        }
    }
    let tolerance = setup.config.search.tolerance_v;
    let first = refine
        .first()
        .copied()
        .flatten()
        .and_then(|i| merits.get(i).copied());
    for i in refine.into_iter().flatten() {
        // A valley much shallower than the best on the grid is not refined.
        if let (Some(first), Some(m)) = (first, merits.get(i)) {
            if !m.competitive_with(&first, setup.config.tolerances.valley_margin) {
                continue;
            }
        }
        let at = |j: usize| grid.get(j).copied().unwrap_or(0.0);
        let a = at(i.saturating_sub(1));
        let b = at((i + 1).min(count.saturating_sub(1)));
        if b - a > tolerance {
            let iterations = setup.config.tolerances.golden_max_iterations;
            golden(solve, &mut best, (a, b), tolerance, iterations)?;
        }
    }
    best.allocation
        .ok_or(AllocationError::ChargeBalanceInfeasible {
            environment_current_a: setup.demand.environment_current_a,
        })
}

/// Golden-section search of `[a, b]` (V) down to `tolerance` (V), in at most
/// `max_iterations` steps, updating `best`.
fn golden(
    solve: &mut Solve<'_>,
    best: &mut Best,
    (mut a, mut b): (f64, f64),
    tolerance: f64,
    max_iterations: usize,
) -> Result<(), AllocationError> {
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let mut fc = best.evaluate(solve, c)?;
    let mut fd = best.evaluate(solve, d)?;
    for _ in 0..max_iterations {
        if b - a <= tolerance {
            break;
        }
        if fc.better(&fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = best.evaluate(solve, c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = best.evaluate(solve, d)?;
        }
    }
    Ok(())
}

/// The grid of step 1, sorted and without duplicates; returns the points and their count.
fn grid(setup: &Setup<'_>) -> ([f64; MAX_POINTS], usize) {
    let mut points = [0.0; MAX_POINTS];
    let limit = setup.vc_limit_v;
    let mut count = 0;
    if limit > 0.0 {
        let n = setup.config.search.grid_points as usize;
        let step = 2.0 * limit / (n - 1) as f64;
        for (i, slot) in points.iter_mut().take(n).enumerate() {
            *slot = if i + 1 == n {
                limit
            } else {
                -limit + step * i as f64
            };
        }
        count = n;
    }
    let (breakpoints, n_break) = setup.breakpoints();
    for &v in breakpoints.iter().take(n_break) {
        if let Some(slot) = points.get_mut(count) {
            *slot = v;
            count += 1;
        }
    }
    let used = points.get_mut(..count).unwrap_or(&mut []);
    super::dense::sort_total(used);
    // Remove duplicates in place.
    let mut unique = 0;
    for i in 0..used.len() {
        let v = used.get(i).copied().unwrap_or(0.0);
        let duplicate = unique > 0 && used.get(unique - 1).is_some_and(|&w| w == v);
        if !duplicate {
            if let Some(slot) = used.get_mut(unique) {
                *slot = v;
            }
            unique += 1;
        }
    }
    (points, unique)
}
