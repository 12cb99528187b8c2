//! The certified search over the chaser potential `V_c`, shared by the active-set and
//! clarabel allocators (they differ only in the fixed-`V_c` solver they hand in).
//!
//! ## Why the result is the global optimum
//! 1. **Segments.** The fixed-`V_c` problem changes form only at its breakpoints (`0`,
//!    `+-V_th,j`, the gun's emission limit): between them the same variables exist and the
//!    optimum `J(V_c)` is a continuous function. A breakpoint where a polarity (or the
//!    gun) is cut off is an *open* limit for the side on which it still works: there the
//!    slowed polarity's thrust per ampere vanishes like `sqrt(V_th - |V_c|)` and it
//!    becomes a cheap way to carry charge, so `J` falls toward an infimum that the
//!    breakpoint itself (where the polarity is gone) does not attain. That side's segment
//!    ends [`OPEN_LIMIT_MARGIN_V`] short of the breakpoint; the search never returns a
//!    potential within the margin of a cut-off point on its working side.
//! 2. **Bounds.** Every fixed-`V_c` solve returns the multipliers of its force and charge
//!    rows, a *cut* ([`super::bound`]), which bounds `J` from below over any interval of
//!    any segment in closed form, exactly at its own `V_c` and loosely elsewhere.
//! 3. **Branch and bound.** Each segment is split until every piece is either *pruned*
//!    (some cut proves no point in it is better than the best found by more than
//!    `1e-7` relative, or a least-residual cut proves the force unreachable in it) or
//!    narrower than [`SearchSettings::tolerance_v`](super::SearchSettings) (*accepted*).
//!    A piece without an evaluated point is evaluated at its middle (adding a cut); where
//!    that evaluation becomes the best, Brent's minimisation refines the valley within the
//!    piece; where the best point is a segment end, a probe ten tolerances inward catches
//!    a valley that runs into it. The result is the best evaluated point; no point of the
//!    interval is better by more than the gap, except within the accepted pieces, each
//!    narrower than the tolerance. (Safety caps on the evaluations and pieces end a
//!    pathological search with its best point and no certificate.)
//!
//! When no potential meets the force, the same search runs on the least-residual problem
//! (least `|F - F_achieved|`, then least current); should a point that meets the force
//! turn up on the way, the search restarts in that mode (any point that meets the force
//! ranks before any that does not). Ties go to the smaller `|V_c|`, then positive `V_c`.
//!
//! ## Warm starts
//! The pruned pieces, their cuts and the optimum form a [`Certificate`]. For the next
//! demand of a run (which differs by parts per million), when the optimum lay at a
//! segment end, the allocator solves at that same `V_c` and re-checks every pruned piece
//! with the new demand (the cuts stay valid lower bounds; only their demand-dependent
//! terms change); a piece that no longer prunes is tried with the new solve's cut, and
//! if it still does not, the cold search runs. A changed form (another potential limit,
//! the force no longer met) also falls back to the cold search.

use super::bound::{
    Cut, CutKind, Target, coulomb_enclosure_n, demand_term, group_term, lower_bound,
};
use super::problem::{MAX_BREAKPOINTS, Setup, VcProblem};
use super::{Allocation, AllocationError};

/// How far short of a cut-off point the segment on its working side ends, V.
pub const OPEN_LIMIT_MARGIN_V: f64 = 1.0;
/// Relative optimality gap of the pruning test.
const GAP_REL: f64 = 1e-7;
/// Absolute optimality gap (scaled units).
const GAP_ABS: f64 = 1e-18;
/// A least-residual cut proves the force unreachable when it bounds `|r|^2 / 2` above
/// this (scaled units: a residual of 1e-9 `F_s`).
const UNREACHABLE: f64 = 0.5e-18;
/// Most fixed-`V_c` solves of one search (a safety cap; a search that reaches it returns
/// its best point without a certificate).
const MAX_EVALUATIONS: usize = 96;
/// Most cuts kept.
const MAX_CUTS: usize = 96;
/// Most pieces pending or kept in the certificate.
const MAX_PIECES: usize = 160;
/// Most segments: one more than the breakpoints.
const MAX_SEGMENTS: usize = MAX_BREAKPOINTS + 1;
/// Most pieces one search visits (a safety cap, like [`MAX_EVALUATIONS`]).
const MAX_VISITS: usize = 4096;
/// How many search tolerances inward of a segment end the final probe looks.
const END_PROBE_STEPS: f64 = 10.0;
/// Iterations of Brent's minimisation in one valley.
const MAX_BRENT_ITERATIONS: usize = 60;
/// Weight `delta` of the current in the least-residual problem (scaled units); the
/// fixed-`V_c` solvers use the same.
pub(crate) const LEAST_RESIDUAL_WEIGHT: f64 = 1e-8;

/// One fixed-`V_c` result handed back to the search.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    /// The physical allocation.
    pub allocation: Allocation,
    /// Whether it meets the force.
    pub met: bool,
    /// The scaled value of its problem: `J` when met, else `R = 1/2 |r|^2 + delta cost`.
    pub value: f64,
    /// Its multipliers, if the solver gives them.
    pub cut: Option<Cut>,
}

impl Candidate {
    /// Whether `self` ranks before `other` (see the module docs).
    fn better(&self, other: &Self) -> bool {
        if self.met != other.met {
            return self.met;
        }
        if self.value != other.value {
            return self.value < other.value;
        }
        let (a, b) = (
            self.allocation.chaser_potential_v,
            other.allocation.chaser_potential_v,
        );
        if a.abs() != b.abs() {
            return a.abs() < b.abs();
        }
        a > b
    }
}

/// The fixed-`V_c` solver: the candidate at the problem's `V_c`, or `None` where the
/// charge cannot be balanced.
pub(crate) type Solve<'s> =
    dyn FnMut(&VcProblem) -> Result<Option<Candidate>, AllocationError> + 's;

/// A piece `[lo, hi]` (V) of a segment and how it was settled.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    lo: f64,
    hi: f64,
    /// The cut that pruned it (index into the certificate's cuts), or `None` when it was
    /// accepted at the tolerance.
    cut: Option<usize>,
    /// The cut's demand-independent group term over the piece (scaled).
    groups: f64,
    /// What the cut bounded.
    target: Target,
}

/// What the last cold search proved, kept for warm starts (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct Certificate {
    /// Whether it can serve a warm start.
    valid: bool,
    /// The optimum's `V_c`, V.
    vc_v: f64,
    /// The `V_c` limit and potential-difference limit it was proved for.
    vc_limit_v: f64,
    max_difference_v: Option<f64>,
    /// The environment current it was proved for, A (it decides whether the currents
    /// are pinned at zero, which changes the problems' variables).
    environment_current_a: f64,
    cuts: [Option<Cut>; MAX_CUTS],
    n_cuts: usize,
    pieces: [Piece; MAX_PIECES],
    n_pieces: usize,
    /// The fixed-`V_c` problem at the optimum, refreshed with each warm demand.
    problem: Option<VcProblem>,
    /// The piece that holds the optimum and the problems at its ends (its bound is the
    /// one that must be renewed at almost every warm call: it is tight at the optimum).
    star: Option<(usize, VcProblem, VcProblem)>,
}

impl Default for Certificate {
    fn default() -> Self {
        Self {
            valid: false,
            vc_v: 0.0,
            vc_limit_v: 0.0,
            max_difference_v: None,
            environment_current_a: 0.0,
            cuts: [None; MAX_CUTS],
            n_cuts: 0,
            pieces: [Piece {
                lo: 0.0,
                hi: 0.0,
                cut: None,
                groups: 0.0,
                target: Target::Value,
            }; MAX_PIECES],
            n_pieces: 0,
            problem: None,
            star: None,
        }
    }
}

impl Certificate {
    /// Forgets everything (the next search is cold).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    fn clear(&mut self) {
        self.valid = false;
        self.n_cuts = 0;
        self.n_pieces = 0;
    }

    fn add_cut(&mut self, cut: Cut) -> Option<usize> {
        let k = self.n_cuts;
        let slot = self.cuts.get_mut(k)?;
        *slot = Some(cut);
        self.n_cuts += 1;
        Some(k)
    }

    fn cut(&self, k: usize) -> Option<Cut> {
        self.cuts.get(k).copied().flatten()
    }

    fn push_piece(&mut self, piece: Piece) -> bool {
        match self.pieces.get_mut(self.n_pieces) {
            Some(slot) => {
                *slot = piece;
                self.n_pieces += 1;
                true
            }
            None => false,
        }
    }
}

/// The pruning threshold for best value `v`: a bound at or above it prunes.
fn threshold(v: f64) -> f64 {
    v - (GAP_REL * v.abs() + GAP_ABS)
}

/// The search state of one demand.
struct State<'a, 's> {
    setup: &'a Setup<'a>,
    solve: &'a mut Solve<'s>,
    cert: &'a mut Certificate,
    best: Option<Candidate>,
    /// Evaluated potentials (V) and what they gave: `(met, value)`, `None` where the
    /// charge could not be balanced.
    evaluated: [(f64, Option<(bool, f64)>); MAX_EVALUATIONS],
    n_evaluated: usize,
    /// Whether some evaluation hit a cap (no certificate then).
    capped: bool,
    /// Pieces visited.
    visits: usize,
}

impl State<'_, '_> {
    /// Whether any point has met the force.
    fn met(&self) -> bool {
        self.best.is_some_and(|b| b.met)
    }

    /// Solves at `vc`, records its cut, keeps it if it is the best; its candidate.
    // This and the other `#[inline(never)]` functions of the allocator hold or build the
    // fixed-size problems (a few kB each): inlined into one frame, every call site would
    // keep its own copies on the stack at once (the firmware measures the stack).
    #[inline(never)]
    fn evaluate(&mut self, vc: f64) -> Result<Option<Candidate>, AllocationError> {
        if self.n_evaluated >= MAX_EVALUATIONS {
            self.capped = true;
            return Ok(None);
        }
        let slot = self.n_evaluated;
        self.n_evaluated += 1;
        let p = VcProblem::new(self.setup, vc)?;
        let candidate = if p.charge_feasible {
            (self.solve)(&p)?
        } else {
            None
        };
        if let Some(entry) = self.evaluated.get_mut(slot) {
            *entry = (vc, candidate.map(|c| (c.met, c.value)));
        }
        if let Some(c) = candidate {
            if let Some(cut) = c.cut {
                if self.cert.add_cut(cut).is_none() {
                    self.capped = true;
                }
            }
            if self.best.is_none_or(|b| c.better(&b)) {
                self.best = Some(c);
            }
        }
        Ok(candidate)
    }

    /// Whether some point in `[lo, hi]` has been evaluated.
    fn has_point(&self, lo: f64, hi: f64) -> bool {
        self.evaluated
            .iter()
            .take(self.n_evaluated)
            .any(|&(v, _)| v >= lo && v <= hi)
    }

    /// What the evaluation at `vc` gave, evaluating it if needed.
    fn value_at(&mut self, vc: f64) -> Result<Option<(bool, f64)>, AllocationError> {
        if let Some(&(_, found)) = self
            .evaluated
            .iter()
            .take(self.n_evaluated)
            .find(|&&(v, _)| v == vc)
        {
            return Ok(found);
        }
        Ok(self.evaluate(vc)?.map(|c| (c.met, c.value)))
    }

    /// Evaluates `vc` unless it was evaluated already.
    fn ensure(&mut self, vc: f64) -> Result<(), AllocationError> {
        if !self.has_point(vc, vc) {
            self.evaluate(vc)?;
        }
        Ok(())
    }

    /// The pruning evidence for `[lo, hi]`: `Ok(piece)` if it is pruned, else the best
    /// lower bound of the value there (`-inf` without one).
    #[inline(never)]
    fn prune(&self, lo: f64, hi: f64) -> Result<Result<Piece, f64>, AllocationError> {
        let Some(best) = self.best else {
            return Ok(Err(f64::NEG_INFINITY));
        };
        let mut lowest = f64::NEG_INFINITY;
        let p_lo = VcProblem::new(self.setup, lo)?;
        let p_hi = VcProblem::new(self.setup, hi)?;
        let level = threshold(best.value);
        for k in 0..self.cert.n_cuts {
            let Some(cut) = self.cert.cut(k) else {
                continue;
            };
            let (target, needed) = match (best.met, cut.kind) {
                (true, CutKind::Meet) => (Target::Value, level),
                (true, CutKind::Residual) => (Target::PureResidual, UNREACHABLE),
                (false, CutKind::Residual) => (Target::Value, level),
                (false, CutKind::Meet) => continue,
            };
            let bound = lower_bound(
                &cut,
                target,
                LEAST_RESIDUAL_WEIGHT,
                self.setup,
                &p_lo,
                &p_hi,
            );
            let pruned = match target {
                Target::Value => {
                    lowest = lowest.max(bound);
                    bound >= needed
                }
                Target::PureResidual => bound > needed,
            };
            if pruned {
                return Ok(Ok(Piece {
                    lo,
                    hi,
                    cut: Some(k),
                    groups: group_term(&cut, target, LEAST_RESIDUAL_WEIGHT, &p_lo, &p_hi),
                    target,
                }));
            }
        }
        Ok(Err(lowest))
    }

    /// Best-first branch and bound over the segments (module docs).
    fn run(&mut self, segs: &[(f64, f64)]) -> Result<(), AllocationError> {
        let tolerance = self.setup.config.search.tolerance_v;
        // Pending pieces: (lo, hi, lower bound when queued, whether a whole segment).
        let mut pending = [(0.0, 0.0, f64::NEG_INFINITY, false); MAX_PIECES];
        let mut count = 0;
        for &(lo, hi) in segs {
            // Charge feasibility is the same throughout a segment.
            if !VcProblem::new(self.setup, lo)?.charge_feasible {
                continue;
            }
            if let Some(slot) = pending.get_mut(count) {
                *slot = (lo, hi, f64::NEG_INFINITY, true);
                count += 1;
            }
        }
        while count > 0 {
            // The piece with the lowest bound.
            let mut pick = 0;
            for i in 1..count {
                if pending.get(i).map(|p| p.2) < pending.get(pick).map(|p| p.2) {
                    pick = i;
                }
            }
            let (a, b, _, whole) = pending.get(pick).copied().unwrap_or_default();
            count -= 1;
            pending.swap(pick, count);
            self.visits += 1;
            if self.visits > MAX_VISITS {
                self.capped = true;
            }
            let lowest = match self.prune(a, b)? {
                Ok(piece) => {
                    if !self.cert.push_piece(piece) {
                        self.capped = true;
                    }
                    continue;
                }
                Err(lowest) => lowest,
            };
            if whole {
                // A segment's ends are the most frequent optima (the limits, the open
                // limits).
                self.ensure(a)?;
                self.ensure(b)?;
                if let Some(slot) = pending.get_mut(count) {
                    *slot = (a, b, lowest, false);
                    count += 1;
                }
                continue;
            }
            if b - a <= tolerance || self.capped {
                let accepted = Piece {
                    lo: a,
                    hi: b,
                    cut: None,
                    groups: 0.0,
                    target: Target::Value,
                };
                if !self.cert.push_piece(accepted) {
                    self.capped = true;
                }
                continue;
            }
            let mid = 0.5 * (a + b);
            if !self.has_point(a, b) {
                let before = self.best;
                if let Some(c) = self.evaluate(mid)? {
                    if before.is_none_or(|b| c.better(&b)) {
                        self.valley(a, mid, b, c.met, c.value)?;
                    }
                }
            }
            for (lo, hi) in [(a, mid), (mid, b)] {
                match pending.get_mut(count) {
                    Some(slot) => {
                        *slot = (lo, hi, lowest, false);
                        count += 1;
                    }
                    None => self.capped = true,
                }
            }
        }
        Ok(())
    }

    /// Where the best point is a segment end, probes [`END_PROBE_STEPS`] tolerances
    /// inward; if that is better, the valley that runs into the end (within the gap of the
    /// bounds, which cannot tell it from the end) is refined by Brent's minimisation.
    #[inline(never)]
    fn polish_end(&mut self, segs: &[(f64, f64)]) -> Result<(), AllocationError> {
        let Some(best) = self.best else {
            return Ok(());
        };
        let v = best.allocation.chaser_potential_v;
        let step = END_PROBE_STEPS * self.setup.config.search.tolerance_v;
        for &(lo, hi) in segs {
            let inward = if v == hi && hi - lo > step {
                v - step
            } else if v == lo && hi - lo > step {
                v + step
            } else {
                continue;
            };
            if let Some(c) = self.evaluate(inward)? {
                if c.better(&best) {
                    let (a, b) = if inward < v { (lo, v) } else { (v, hi) };
                    self.brent(a, b, inward, c.value, c.met)?;
                }
            }
            break;
        }
        Ok(())
    }

    /// Refines a valley: when the new best point `mid` (value `fm`) lies below both ends
    /// of its piece `[a, b]`, Brent's minimisation there; otherwise the piece's lower end
    /// is the better side and the bisection goes on.
    #[inline(never)]
    fn valley(
        &mut self,
        a: f64,
        mid: f64,
        b: f64,
        met: bool,
        fm: f64,
    ) -> Result<(), AllocationError> {
        let below = |end: Option<(bool, f64)>| end.is_none_or(|(m, v)| m != met || fm < v);
        let (fa, fb) = (self.value_at(a)?, self.value_at(b)?);
        if below(fa) && below(fb) {
            self.brent(a, b, mid, fm, met)?;
        }
        Ok(())
    }

    /// Brent's minimisation of the value over `[a, b]` from the point `x` (value `fx`),
    /// among points of the same kind (met or not) as `x`.
    #[inline(never)]
    fn brent(
        &mut self,
        mut a: f64,
        mut b: f64,
        x: f64,
        fx: f64,
        met: bool,
    ) -> Result<(), AllocationError> {
        const CGOLD: f64 = 0.381_966_011_250_105_1;
        let tolerance = self.setup.config.search.tolerance_v;
        let (mut x, mut w, mut v) = (x, x, x);
        let (mut fx, mut fw, mut fv) = (fx, fx, fx);
        let (mut d, mut e): (f64, f64) = (0.0, 0.0);
        for _ in 0..MAX_BRENT_ITERATIONS {
            let m = 0.5 * (a + b);
            let tol1 = 0.5 * tolerance;
            let tol2 = 2.0 * tol1;
            if (x - m).abs() <= tol2 - 0.5 * (b - a) {
                break;
            }
            let mut golden = true;
            if e.abs() > tol1 {
                let r = (x - w) * (fx - fv);
                let mut q = (x - v) * (fx - fw);
                let mut p = (x - v) * q - (x - w) * r;
                q = 2.0 * (q - r);
                if q > 0.0 {
                    p = -p;
                }
                q = q.abs();
                if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                    e = d;
                    d = p / q;
                    let u = x + d;
                    if u - a < tol2 || b - u < tol2 {
                        d = if m >= x { tol1 } else { -tol1 };
                    }
                    golden = false;
                }
            }
            if golden {
                e = if x >= m { a - x } else { b - x };
                d = CGOLD * e;
            }
            let u = if d.abs() >= tol1 {
                x + d
            } else if d > 0.0 {
                x + tol1
            } else {
                x - tol1
            };
            let fu = match self.evaluate(u)? {
                Some(c) if c.met == met => c.value,
                _ => f64::INFINITY,
            };
            if self.capped {
                break;
            }
            if fu <= fx {
                if u >= x {
                    a = x;
                } else {
                    b = x;
                }
                (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
            } else {
                if u < x {
                    a = u;
                } else {
                    b = u;
                }
                if fu <= fw || w == x {
                    (v, fv, w, fw) = (w, fw, u, fu);
                } else if fu <= fv || v == x || v == w {
                    (v, fv) = (u, fu);
                }
            }
        }
        Ok(())
    }
}

/// The segments of the allowed `V_c` interval (see the module docs): closed pieces, in
/// increasing order, each with one form throughout.
fn segments(setup: &Setup<'_>) -> Result<([(f64, f64); MAX_SEGMENTS], usize), AllocationError> {
    let limit = setup.vc_limit_v;
    let mut out = [(0.0, 0.0); MAX_SEGMENTS];
    if limit <= 0.0 {
        return Ok((out, 1));
    }
    let (breaks, n_breaks) = setup.breakpoints();
    let mut points = [0.0; MAX_BREAKPOINTS + 2];
    let mut count = 0;
    for v in breaks.iter().take(n_breaks).copied().chain([-limit, limit]) {
        if let Some(slot) = points.get_mut(count) {
            *slot = v;
            count += 1;
        }
    }
    let used = points.get_mut(..count).unwrap_or(&mut []);
    used.sort_unstable_by(f64::total_cmp);
    let mut n = 0;
    let mut previous: Option<f64> = None;
    for &b in used.iter() {
        if let Some(a) = previous.filter(|&a| b > a) {
            let inside = setup.form(0.5 * (a + b))?;
            let mut lo = if setup.form(a)? == inside {
                a
            } else {
                a + OPEN_LIMIT_MARGIN_V
            };
            let mut hi = if setup.form(b)? == inside {
                b
            } else {
                b - OPEN_LIMIT_MARGIN_V
            };
            if lo > hi {
                let mid = 0.5 * (a + b);
                (lo, hi) = (mid, mid);
            }
            if let Some(slot) = out.get_mut(n) {
                *slot = (lo, hi);
                n += 1;
            }
        }
        if previous.is_none_or(|a| b > a) {
            previous = Some(b);
        }
    }
    Ok((out, n))
}

/// The certified search (module docs). `cert` receives what was proved.
///
/// # Errors
/// [`AllocationError::ChargeBalanceInfeasible`] when no allowed potential balances the
/// charge; errors of `solve`.
pub(crate) fn search(
    setup: &Setup<'_>,
    solve: &mut Solve<'_>,
    cert: &mut Certificate,
) -> Result<Allocation, AllocationError> {
    cert.clear();
    let (segs, n_segs) = segments(setup)?;
    let segs = segs.get(..n_segs).unwrap_or(&[]);
    let mut state = State {
        setup,
        solve,
        cert,
        best: None,
        evaluated: [(0.0, None); MAX_EVALUATIONS],
        n_evaluated: 0,
        capped: false,
        visits: 0,
    };
    // The ends of the whole interval first: the optimum lies there in most cases, and
    // their cuts prune most of the rest.
    if let (Some(first), Some(last)) = (segs.first(), segs.last()) {
        state.ensure(last.1)?;
        state.ensure(first.0)?;
    }
    // Two passes at most: a point that meets the force, found while minimising the
    // residual, restarts the search in that mode.
    for _ in 0..2 {
        let met_before = state.met();
        state.cert.n_pieces = 0;
        state.run(segs)?;
        if state.met() == met_before {
            break;
        }
    }
    state.polish_end(segs)?;
    let best = state.best.ok_or(AllocationError::ChargeBalanceInfeasible {
        environment_current_a: setup.demand.environment_current_a,
    })?;
    let vc = best.allocation.chaser_potential_v;
    let at_end = segs.iter().any(|&(lo, hi)| vc == lo || vc == hi);
    let capped = state.capped;
    cert.valid = !capped && best.met && at_end;
    cert.vc_v = vc;
    cert.problem = Some(VcProblem::new(setup, vc)?);
    cert.star = None;
    if let Some((i, piece)) = cert
        .pieces
        .iter()
        .take(cert.n_pieces)
        .enumerate()
        .find(|(_, p)| p.cut.is_some() && p.lo <= vc && vc <= p.hi)
    {
        let (lo, hi) = (piece.lo, piece.hi);
        cert.star = Some((i, VcProblem::new(setup, lo)?, VcProblem::new(setup, hi)?));
    }
    cert.vc_limit_v = setup.vc_limit_v;
    cert.max_difference_v = setup.demand.max_potential_difference_v;
    cert.environment_current_a = setup.demand.environment_current_a;
    // Accepted pieces must lie next to the optimum for a warm start to stand on them.
    let tolerance = setup.config.search.tolerance_v;
    let near = |p: &Piece| p.lo - tolerance <= vc && vc <= p.hi + tolerance;
    if cert
        .pieces
        .iter()
        .take(cert.n_pieces)
        .any(|p| p.cut.is_none() && !near(p) && p.hi - p.lo > 0.0)
    {
        cert.valid = false;
    }
    Ok(best.allocation)
}

/// A warm search: the allocation at the certified optimum's `V_c` for a new demand, if
/// the certificate still proves it optimal; `None` when the cold search must run.
///
/// # Errors
/// Errors of `solve`.
pub(crate) fn warm(
    setup: &Setup<'_>,
    solve: &mut Solve<'_>,
    cert: &mut Certificate,
) -> Result<Option<Allocation>, AllocationError> {
    if !cert.valid
        || cert.vc_limit_v != setup.vc_limit_v
        || cert.max_difference_v != setup.demand.max_potential_difference_v
        || cert.environment_current_a != setup.demand.environment_current_a
    {
        return Ok(None);
    }
    let Some(p) = cert.problem.as_mut() else {
        return Ok(None);
    };
    if !p.refresh_demand(setup) || !p.charge_feasible {
        return Ok(None);
    }
    let Some(candidate) = solve(p)? else {
        return Ok(None);
    };
    if !candidate.met {
        return Ok(None);
    }
    let (force, charge_target, u) = (p.force, p.charge_target, p.u);
    let level = threshold(candidate.value);
    let f_s = setup.force_scale_n;
    let mut fresh: Option<usize> = None;
    for i in 0..cert.n_pieces {
        let Some(piece) = cert.pieces.get(i).copied() else {
            continue;
        };
        let Some(k) = piece.cut else { continue };
        let Some(cut) = cert.cut(k) else {
            return Ok(None);
        };
        let (f_lo, f_hi) = coulomb_enclosure_n(setup, piece.lo, piece.hi);
        let coulomb = (f_lo / f_s, f_hi / f_s);
        let holds = |cut: &Cut, groups: f64| {
            let bound = groups + demand_term(cut, &force, charge_target, &u, coulomb);
            match piece.target {
                Target::Value => bound >= level,
                Target::PureResidual => bound > UNREACHABLE,
            }
        };
        if holds(&cut, piece.groups) {
            continue;
        }
        // The new solve's cut, over this piece.
        let Some(new_cut) = candidate.cut.filter(|_| piece.target == Target::Value) else {
            cert.invalidate();
            return Ok(None);
        };
        let groups = match &cert.star {
            Some((star, p_lo, p_hi)) if *star == i => {
                group_term(&new_cut, Target::Value, LEAST_RESIDUAL_WEIGHT, p_lo, p_hi)
            }
            _ => {
                let p_lo = VcProblem::new(setup, piece.lo)?;
                let p_hi = VcProblem::new(setup, piece.hi)?;
                group_term(&new_cut, Target::Value, LEAST_RESIDUAL_WEIGHT, &p_lo, &p_hi)
            }
        };
        if !holds(&new_cut, groups) {
            cert.invalidate();
            return Ok(None);
        }
        let index = match fresh {
            Some(index) => index,
            None => match cert.add_cut(new_cut) {
                Some(index) => {
                    fresh = Some(index);
                    index
                }
                None => {
                    cert.invalidate();
                    return Ok(None);
                }
            },
        };
        if let Some(slot) = cert.pieces.get_mut(i) {
            slot.cut = Some(index);
            slot.groups = groups;
        }
    }
    Ok(Some(candidate.allocation))
}
