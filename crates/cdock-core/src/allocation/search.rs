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
//!    ends [`Tolerances::open_limit_margin_v`](super::Tolerances::open_limit_margin_v)
//!    (by default 1 V) short of the breakpoint; the search never returns a potential
//!    within the margin of a cut-off point on its working side.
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
//! What a search proved is kept for the next demand (`super::certificate`).

use super::bound::{CutKind, Target, piece_bound, scaled_enclosure};
use super::certificate::{Certificate, MAX_CUTS, MAX_EVALUATIONS, MAX_PIECES, Piece, threshold};

const _: () = assert!(
    MAX_EVALUATIONS <= 256,
    "a cut's evaluation slot is kept in a byte"
);
use super::problem::VcProblem;
use super::qp::{MI, NA, NV};
use super::setup::{MAX_BREAKPOINTS, Setup};
use super::traits::{Candidate, SearchStats, SolverWork, VcSolver};
use super::{Allocation, AllocationError, AllocatorConfig, Objective};

/// Most segments: one more than the breakpoints.
const MAX_SEGMENTS: usize = MAX_BREAKPOINTS + 1;

/// The search state of one demand.
struct State<'a> {
    setup: &'a Setup<'a>,
    solver: &'a mut dyn VcSolver,
    cert: &'a mut Certificate,
    best: Option<Candidate>,
    /// Evaluated potentials (V) and what they gave (kept in the certificate's storage,
    /// [`Certificate::evaluation`]).
    n_evaluated: usize,
    /// Whether some evaluation hit a cap (no certificate then).
    capped: bool,
    /// Pieces visited.
    visits: usize,
    /// What the search did.
    stats: SearchStats,
    /// The evaluation (its slot, [`Certificate::evaluation`]) of each cut, by the cut's
    /// index: its potential is the evaluation's (one byte here instead of the potential's
    /// eight: this state is on the stack, which is at most 16 KiB on the firmware).
    cut_slot: [u8; MAX_CUTS],
    /// The index of the best point's cut.
    best_cut: Option<usize>,
}

impl State<'_> {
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
        self.stats.evaluations += 1;
        let mut p = VcProblem::EMPTY;
        p.fill(self.setup, vc)?;
        let candidate = if p.charge_feasible {
            self.solver.solve(self.setup, &p)?
        } else {
            None
        };
        self.cert
            .set_evaluation(slot, (vc, candidate.map(|c| (c.met, c.value))));
        if let Some(c) = candidate {
            let mut index = None;
            if let Some(cut) = c.cut {
                index = self.cert.add_cut(cut);
                match (
                    index.and_then(|k| self.cut_slot.get_mut(k)),
                    u8::try_from(slot),
                ) {
                    (Some(entry), Ok(slot)) => *entry = slot,
                    _ => self.capped = true,
                }
            }
            if self.best.is_none_or(|b| c.better(&b)) {
                self.best = Some(c);
                self.best_cut = index;
            }
        }
        Ok(candidate)
    }

    /// Whether some point in `[lo, hi]` has been evaluated.
    fn has_point(&self, lo: f64, hi: f64) -> bool {
        (0..self.n_evaluated)
            .filter_map(|i| self.cert.evaluation(i))
            .any(|(v, _)| v >= lo && v <= hi)
    }

    /// What the evaluation at `vc` gave, evaluating it if needed.
    fn value_at(&mut self, vc: f64) -> Result<Option<(bool, f64)>, AllocationError> {
        if let Some((_, found)) = (0..self.n_evaluated)
            .filter_map(|i| self.cert.evaluation(i))
            .find(|&(v, _)| v == vc)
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
    fn prune(&mut self, lo: f64, hi: f64) -> Result<Result<Piece, f64>, AllocationError> {
        let Some(best) = self.best else {
            return Ok(Err(f64::NEG_INFINITY));
        };
        let mut lowest = f64::NEG_INFINITY;
        let (mut p_lo, mut p_hi) = (VcProblem::EMPTY, VcProblem::EMPTY);
        p_lo.fill(self.setup, lo)?;
        p_hi.fill(self.setup, hi)?;
        let tolerances = &self.setup.config.tolerances;
        let level = threshold(best.value, tolerances);
        let enclosure = scaled_enclosure(self.setup, &p_lo, &p_hi);
        // The cuts of the points in the piece, of the nearest point on either side and of
        // the best point: a cut is tight at its own potential and loosens with the
        // distance from it, so the others seldom prune what these do not.
        let n_cuts = self.cert.n_cuts().min(MAX_CUTS);
        // The potential of cut `k` (NaN, compared false, for a cut without one).
        let (cert, cut_slot) = (&*self.cert, &self.cut_slot);
        let cut_vc = |k: usize| {
            cut_slot
                .get(k)
                .and_then(|&e| cert.evaluation(usize::from(e)))
                .map_or(f64::NAN, |(vc, _)| vc)
        };
        let left = (0..n_cuts)
            .map(cut_vc)
            .filter(|&v| v < lo)
            .fold(f64::NEG_INFINITY, f64::max);
        let right = (0..n_cuts)
            .map(cut_vc)
            .filter(|&v| v > hi)
            .fold(f64::INFINITY, f64::min);
        for (k, v) in (0..n_cuts).map(cut_vc).enumerate() {
            let near = (v >= lo && v <= hi) || v == left || v == right;
            if !near && self.best_cut != Some(k) {
                continue;
            }
            let Some(cut) = self.cert.cut(k) else {
                continue;
            };
            let (target, needed) = match (best.met, cut.kind) {
                (true, CutKind::Meet) => (Target::Value, level),
                (true, CutKind::Residual) => {
                    (Target::PureResidual, tolerances.unreachable_residual)
                }
                (false, CutKind::Residual) => (Target::Value, level),
                (false, CutKind::Meet) => continue,
            };
            let delta = tolerances.least_residual_weight;
            self.stats.bounds += 1;
            let (bound, groups) =
                piece_bound(&cut, target, delta, self.setup, &p_lo, &p_hi, enclosure);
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
                    groups,
                    target,
                }));
            }
        }
        Ok(Err(lowest))
    }

    /// Best-first branch and bound over the segments (module docs).
    fn run(&mut self, segs: &[(f64, f64)]) -> Result<(), AllocationError> {
        let tolerance = self.setup.config.search.tolerance_v;
        // Pending pieces (lo, hi, lower bound when queued, whether a whole segment), kept
        // in the certificate's storage ([`Certificate::pending`]).
        let mut count = 0;
        for &(lo, hi) in segs {
            // Charge feasibility is the same throughout a segment.
            if !VcProblem::charge_feasible_at(self.setup, lo)? {
                continue;
            }
            if self
                .cert
                .set_pending(count, (lo, hi, f64::NEG_INFINITY, true))
            {
                count += 1;
            }
        }
        while count > 0 {
            // The piece with the lowest bound.
            let mut pick = 0;
            for i in 1..count {
                if self.cert.pending_bound(i) < self.cert.pending_bound(pick) {
                    pick = i;
                }
            }
            let (a, b, _, whole) = self.cert.pending(pick).unwrap_or_default();
            count -= 1;
            self.cert.swap_pending(pick, count);
            self.visits += 1;
            self.stats.visits += 1;
            if self.visits > self.setup.config.tolerances.max_visits {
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
                if self.cert.set_pending(count, (a, b, lowest, false)) {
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
                if self.cert.set_pending(count, (lo, hi, lowest, false)) {
                    count += 1;
                } else {
                    self.capped = true;
                }
            }
        }
        Ok(())
    }

    /// Where the best point is a segment end, probes
    /// [`Tolerances::end_probe_steps`](super::Tolerances::end_probe_steps) tolerances
    /// inward; if that is better, the valley that runs into the end (within the gap of the
    /// bounds, which cannot tell it from the end) is refined by Brent's minimisation.
    #[inline(never)]
    fn polish_end(&mut self, segs: &[(f64, f64)]) -> Result<(), AllocationError> {
        let Some(best) = self.best else {
            return Ok(());
        };
        let v = best.allocation.chaser_potential_v;
        let step =
            self.setup.config.tolerances.end_probe_steps * self.setup.config.search.tolerance_v;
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
        for _ in 0..self.setup.config.tolerances.max_brent_iterations {
            self.stats.brent_iterations += 1;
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

/// The most work one cold search can do under `config` (docs/model.md section 10.4): every
/// counter of [`SearchStats`] that a search of this configuration reports is at most the
/// same counter here, derived from the search's fixed limits alone:
/// - evaluations: at most `MAX_EVALUATIONS` (96);
/// - visits: at most `max_visits + 1` before the cap, then every pending piece once
///   (`MAX_PIECES` = 160) and each segment's pieces of the two passes
///   (`3 MAX_SEGMENTS`), no piece being split once capped;
/// - bounds: at most one per kept cut (`MAX_CUTS` = 96) and visit;
/// - Brent iterations: each evaluates or ends its call, and each call follows an
///   evaluation: at most `2 MAX_EVALUATIONS`;
/// - QP solves: per evaluation the meet-the-force QP (`proximal_max_iterations + 1`
///   proximal steps for the total-current objective) and the least-residual QP;
/// - active-set steps of one QP: `ME` equality steps and, per outer iteration (at most
///   `20 (NV + MI + 1)`, the QP's own limit), one step per active constraint dropped and
///   one to add (`NA + 1`).
#[must_use]
pub fn search_work_bound(config: &AllocatorConfig) -> SearchStats {
    let widen = |n: usize| n as u64;
    let evaluations = widen(MAX_EVALUATIONS);
    let visits = widen(config.tolerances.max_visits + 1 + MAX_PIECES + 3 * MAX_SEGMENTS);
    let per_evaluation = match config.objective {
        Objective::SumOfSquares => 2,
        Objective::TotalCurrent => widen(config.tolerances.proximal_max_iterations) + 2,
    };
    let qp_solves = evaluations * per_evaluation;
    let max_qp_steps = widen(super::qp::ME + 20 * (NV + MI + 1) * (NA + 1));
    SearchStats {
        cold: true,
        evaluations,
        visits,
        bounds: visits * widen(super::certificate::MAX_CUTS),
        brent_iterations: 2 * evaluations,
        passes: 2,
        solver: SolverWork {
            qp_solves,
            qp_steps: qp_solves * max_qp_steps,
            max_qp_steps,
            hot_tries: evaluations,
        },
        capped: true,
    }
}

/// The segments of the allowed `V_c` interval (see the module docs): closed pieces, in
/// increasing order, each with one form throughout.
fn segments(setup: &Setup<'_>) -> Result<([(f64, f64); MAX_SEGMENTS], usize), AllocationError> {
    let limit = setup.vc_limit_v;
    let margin = setup.config.tolerances.open_limit_margin_v;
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
    super::dense::sort_total(used);
    let mut n = 0;
    let mut previous: Option<f64> = None;
    for &b in used.iter() {
        if let Some(a) = previous.filter(|&a| b > a) {
            let inside = setup.form(0.5 * (a + b))?;
            let mut lo = if setup.form(a)? == inside {
                a
            } else {
                a + margin
            };
            let mut hi = if setup.form(b)? == inside {
                b
            } else {
                b - margin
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

/// The certified search (module docs) with the fixed-`V_c` solver `solver`. `cert`
/// receives what was proved.
///
/// # Errors
/// [`AllocationError::ChargeBalanceInfeasible`] when no allowed potential balances the
/// charge; errors of the solver.
pub(crate) fn search(
    setup: &Setup<'_>,
    solver: &mut dyn VcSolver,
    cert: &mut Certificate,
) -> Result<Allocation, AllocationError> {
    cert.clear();
    // The counters from here on are this search's.
    let _ = solver.take_work();
    let (segs, n_segs) = segments(setup)?;
    let segs = segs.get(..n_segs).unwrap_or(&[]);
    let mut state = State {
        setup,
        solver,
        cert,
        best: None,
        n_evaluated: 0,
        capped: false,
        visits: 0,
        cut_slot: [0; MAX_CUTS],
        best_cut: None,
        stats: SearchStats {
            cold: true,
            ..SearchStats::default()
        },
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
        state.cert.restart_pieces();
        state.stats.passes += 1;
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
    let mut stats = state.stats;
    stats.capped = capped;
    stats.solver = state.solver.take_work();
    cert.stats = stats;
    cert.close(setup, vc, !capped && best.met && at_end)?;
    Ok(best.allocation)
}
