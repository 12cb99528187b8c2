//! The one-dimensional search over the chaser potential `V_c`, shared by every allocator
//! (they differ only in the fixed-`V_c` solver they hand in).
//!
//! 1. A grid: [`SearchSettings::grid_points`](super::SearchSettings) uniform points over
//!    `[-V_c,lim, V_c,lim]` (ends included) and the breakpoints where the fixed-`V_c`
//!    problem changes form (`0`, `+-V_th,j`, the gun's emission limit), in increasing order.
//! 2. Golden-section search on the bracket formed by the best grid point's neighbours,
//!    down to [`SearchSettings::tolerance_v`](super::SearchSettings).
//!
//! Candidates are compared lexicographically ([`better`]): least force residual (zero
//! when the force is met), then least objective, then least `|V_c|`, then positive `V_c`.
//! The best point evaluated anywhere is returned, so a grid point (such as the end of the
//! interval) is returned exactly.

use super::problem::{MAX_BREAKPOINTS, Setup};
use super::{Allocation, AllocationError, MAX_GRID_POINTS};

/// `1 / phi`, the golden-section ratio.
const INV_PHI: f64 = 0.618_033_988_749_894_8;
/// Cap on golden-section iterations (the tolerance is normally met in about 30).
const MAX_GOLDEN_ITERATIONS: usize = 200;
/// Most grid points including breakpoints.
const MAX_POINTS: usize = MAX_GRID_POINTS + MAX_BREAKPOINTS;

/// Whether `a` is a better allocation than `b` (see the module docs).
pub(crate) fn better(a: &Allocation, b: &Allocation) -> bool {
    let (ra, rb) = (a.residual_n(), b.residual_n());
    if ra != rb {
        return ra < rb;
    }
    if a.objective != b.objective {
        return a.objective < b.objective;
    }
    let (va, vb) = (a.chaser_potential_v, b.chaser_potential_v);
    if va.abs() != vb.abs() {
        return va.abs() < vb.abs();
    }
    va > vb
}

/// `Some` beats `None` (a potential at which the charge cannot be balanced).
fn better_option(a: Option<&Allocation>, b: Option<&Allocation>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => better(a, b),
        (Some(_), None) => true,
        _ => false,
    }
}

/// Searches `V_c` with `solve(vc)`: the allocation at that potential, or `None` where the
/// charge balance cannot be met.
///
/// # Errors
/// [`AllocationError::ChargeBalanceInfeasible`] when no potential tried balances the
/// charge; errors of `solve`.
pub(crate) fn search(
    setup: &Setup<'_>,
    mut solve: impl FnMut(f64) -> Result<Option<Allocation>, AllocationError>,
) -> Result<Allocation, AllocationError> {
    let (points, count) = grid(setup);
    let grid = points.get(..count).unwrap_or(&[]);

    let mut best: Option<Allocation> = None;
    let mut best_index = 0;
    for (i, &vc) in grid.iter().enumerate() {
        let candidate = solve(vc)?;
        if better_option(candidate.as_ref(), best.as_ref()) {
            best = candidate;
            best_index = i;
        }
    }
    let Some(mut best) = best else {
        return Err(AllocationError::ChargeBalanceInfeasible {
            environment_current_a: setup.demand.environment_current_a,
        });
    };

    let at = |i: usize| grid.get(i).copied().unwrap_or(best.chaser_potential_v);
    let a = at(best_index.saturating_sub(1));
    let b = at(best_index + 1);
    let tolerance = setup.config.search.tolerance_v;
    if b - a > tolerance {
        golden(&mut solve, a, b, tolerance, &mut best)?;
    }
    Ok(best)
}

/// Golden-section search of `[a, b]` (V) down to `tolerance` (V); improves `best`.
fn golden(
    solve: &mut impl FnMut(f64) -> Result<Option<Allocation>, AllocationError>,
    mut a: f64,
    mut b: f64,
    tolerance: f64,
    best: &mut Allocation,
) -> Result<(), AllocationError> {
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let mut fc = solve(c)?;
    let mut fd = solve(d)?;
    let mut iterations = 0;
    loop {
        for candidate in [&fc, &fd].into_iter().flatten() {
            if better(candidate, best) {
                *best = *candidate;
            }
        }
        if b - a <= tolerance || iterations >= MAX_GOLDEN_ITERATIONS {
            return Ok(());
        }
        iterations += 1;
        if better_option(fc.as_ref(), fd.as_ref()) {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = solve(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = solve(d)?;
        }
    }
}

/// The grid of step 1, sorted and without duplicates; returns the points and their count.
fn grid(setup: &Setup<'_>) -> ([f64; MAX_POINTS], usize) {
    let mut points = [0.0; MAX_POINTS];
    let limit = setup.vc_limit_v;
    let mut count = 0;
    if limit > 0.0 {
        let n = setup.config.search.grid_points;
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
    used.sort_unstable_by(f64::total_cmp);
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
