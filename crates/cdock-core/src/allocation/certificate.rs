//! What a cold search proved, kept for warm starts ([`Certificate`]), and the warm start
//! itself ([`warm`]).
//!
//! The pruned pieces, their cuts and the optimum form a [`Certificate`]. For the next
//! demand of a run (which differs by parts per million), when the optimum lay at a
//! segment end, the allocator solves at that same `V_c` and re-checks every pruned piece
//! with the new demand (the cuts stay valid lower bounds; only their demand-dependent
//! terms change); a piece that no longer prunes is tried with the new solve's cut, and
//! if it still does not, the cold search runs. A changed form (another potential limit,
//! the force no longer met) also falls back to the cold search.

use nalgebra::Vector3;

use super::bound::{Cut, CutKind, Target, coulomb_enclosure_n, demand_term, group_term};
use super::problem::VcProblem;
use super::settings::Tolerances;
use super::setup::Setup;
use super::traits::{SearchStats, VcSolver};
use super::{Allocation, AllocationError};

/// Most cuts kept.
pub(crate) const MAX_CUTS: usize = 96;
/// Most pieces pending or kept in the certificate.
pub(crate) const MAX_PIECES: usize = 160;
/// Most fixed-`V_c` solves of one search (a safety cap; a search that reaches it returns
/// its best point without a certificate).
pub(crate) const MAX_EVALUATIONS: usize = 96;

/// Marks a piece without a cut in [`Pieces::cut`].
const NO_CUT: u16 = u16::MAX;
const _: () = assert!(MAX_CUTS < NO_CUT as usize);

/// The settled pieces, kept by columns (a [`Piece`] each; no padding).
#[derive(Debug, Clone, Copy)]
struct Pieces {
    lo: [f64; MAX_PIECES],
    hi: [f64; MAX_PIECES],
    groups: [f64; MAX_PIECES],
    /// The cut's index, or [`NO_CUT`].
    cut: [u16; MAX_PIECES],
    target: [Target; MAX_PIECES],
}

impl Pieces {
    const EMPTY: Self = Self {
        lo: [0.0; MAX_PIECES],
        hi: [0.0; MAX_PIECES],
        groups: [0.0; MAX_PIECES],
        cut: [NO_CUT; MAX_PIECES],
        target: [Target::Value; MAX_PIECES],
    };

    /// Piece `i`.
    fn get(&self, i: usize) -> Option<Piece> {
        let cut = *self.cut.get(i)?;
        Some(Piece {
            lo: *self.lo.get(i)?,
            hi: *self.hi.get(i)?,
            cut: (cut != NO_CUT).then_some(usize::from(cut)),
            groups: *self.groups.get(i)?,
            target: *self.target.get(i)?,
        })
    }

    /// Sets piece `i`; `false` beyond the capacity.
    fn set(&mut self, i: usize, piece: Piece) -> bool {
        let cut = piece
            .cut
            .and_then(|k| u16::try_from(k).ok())
            .unwrap_or(NO_CUT);
        match (
            self.lo.get_mut(i),
            self.hi.get_mut(i),
            self.groups.get_mut(i),
            self.cut.get_mut(i),
            self.target.get_mut(i),
        ) {
            (Some(lo), Some(hi), Some(groups), Some(c), Some(target)) => {
                (*lo, *hi, *groups, *c, *target) =
                    (piece.lo, piece.hi, piece.groups, cut, piece.target);
                true
            }
            _ => false,
        }
    }

    /// The first `n` pieces.
    fn iter(&self, n: usize) -> impl Iterator<Item = Piece> + '_ {
        (0..n).filter_map(|i| self.get(i))
    }
}

/// The cuts, kept by columns (a [`Cut`] each; no padding).
#[derive(Debug, Clone, Copy)]
struct Cuts {
    lambda: [Vector3<f64>; MAX_CUTS],
    nu: [f64; MAX_CUTS],
    kind: [CutKind; MAX_CUTS],
    /// Slots written since the certificate was made (a slot once written stays readable,
    /// as a cut kept in an `Option` slot would).
    written: usize,
}

impl Cuts {
    const EMPTY: Self = Self {
        lambda: [Vector3::new(0.0, 0.0, 0.0); MAX_CUTS],
        nu: [0.0; MAX_CUTS],
        kind: [CutKind::Meet; MAX_CUTS],
        written: 0,
    };

    fn get(&self, k: usize) -> Option<Cut> {
        if k >= self.written {
            return None;
        }
        Some(Cut {
            lambda: *self.lambda.get(k)?,
            nu: *self.nu.get(k)?,
            kind: *self.kind.get(k)?,
        })
    }

    /// Sets slot `k`; `false` beyond the capacity.
    fn set(&mut self, k: usize, cut: Cut) -> bool {
        match (
            self.lambda.get_mut(k),
            self.nu.get_mut(k),
            self.kind.get_mut(k),
        ) {
            (Some(lambda), Some(nu), Some(kind)) => {
                (*lambda, *nu, *kind) = (cut.lambda, cut.nu, cut.kind);
                self.written = self.written.max(k + 1);
                true
            }
            _ => false,
        }
    }
}

/// A pending piece of the cold search: `(lo, hi, lower bound when queued, whether a
/// whole segment)` (V, V, scaled value).
pub(crate) type PendingPiece = (f64, f64, f64, bool);

/// An evaluated potential (V) and what it gave: `(met, value)`, `None` where the charge
/// could not be balanced.
pub(crate) type Evaluation = (f64, Option<(bool, f64)>);

/// The cold search's working lists, kept by columns (no padding).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SearchLists {
    lo: [f64; MAX_PIECES],
    hi: [f64; MAX_PIECES],
    bound: [f64; MAX_PIECES],
    whole: [bool; MAX_PIECES],
    vc: [f64; MAX_EVALUATIONS],
    value: [f64; MAX_EVALUATIONS],
    /// 0: charge not balanced, 1: force not met, 2: met.
    kind: [u8; MAX_EVALUATIONS],
}

/// What the certificate's large storage holds: the cold search's lists while it runs
/// (they are dead once it has closed), then the problems a warm start reuses (written
/// when the search closes). One storage for both keeps the workspace small and the
/// lists off the stack.
// The variants are of similar size (5.6 kB and 5.5 kB) and share one storage on purpose.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
enum Scratch {
    Search(SearchLists),
    Warm {
        /// The fixed-`V_c` problem at the optimum, refreshed with each warm demand.
        problem: VcProblem,
        /// The piece that holds the optimum and the problems at its ends (its bound is
        /// the one that must be renewed at almost every warm call: it is tight at the
        /// optimum).
        star: Option<(usize, VcProblem, VcProblem)>,
    },
}

impl SearchLists {
    const EMPTY: Self = Self {
        lo: [0.0; MAX_PIECES],
        hi: [0.0; MAX_PIECES],
        bound: [0.0; MAX_PIECES],
        whole: [false; MAX_PIECES],
        vc: [0.0; MAX_EVALUATIONS],
        value: [0.0; MAX_EVALUATIONS],
        kind: [0; MAX_EVALUATIONS],
    };
}

/// The pruning threshold for best value `v`: a bound at or above it prunes
/// ([`Tolerances::gap_rel`], [`Tolerances::gap_abs`]).
pub(crate) fn threshold(v: f64, tolerances: &Tolerances) -> f64 {
    v - (tolerances.gap_rel * v.abs() + tolerances.gap_abs)
}

/// A piece `[lo, hi]` (V) of a segment and how it was settled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Piece {
    pub lo: f64,
    pub hi: f64,
    /// The cut that pruned it (index into the certificate's cuts), or `None` when it was
    /// accepted at the tolerance.
    pub cut: Option<usize>,
    /// The cut's demand-independent group term over the piece (scaled).
    pub groups: f64,
    /// What the cut bounded.
    pub target: Target,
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
    cuts: Cuts,
    n_cuts: usize,
    pieces: Pieces,
    n_pieces: usize,
    /// The search's lists, or the warm start's problems.
    scratch: Scratch,
    /// What the last cold search did.
    pub(crate) stats: SearchStats,
}

impl Default for Certificate {
    fn default() -> Self {
        Self::BLANK
    }
}

impl Certificate {
    /// An empty certificate, as a constant (written in place, not built on the stack).
    pub(crate) const BLANK: Self = Self {
        valid: false,
        vc_v: 0.0,
        vc_limit_v: 0.0,
        max_difference_v: None,
        environment_current_a: 0.0,
        cuts: Cuts::EMPTY,
        n_cuts: 0,
        pieces: Pieces::EMPTY,
        n_pieces: 0,
        scratch: Scratch::Search(SearchLists::EMPTY),
        stats: SearchStats::ZERO,
    };
}

impl Certificate {
    /// Forgets everything (the next search is cold).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Empties it for a new search (its storage now holds the search's lists).
    pub(crate) fn clear(&mut self) {
        self.valid = false;
        self.stats = SearchStats::ZERO;
        self.n_cuts = 0;
        self.n_pieces = 0;
        if !matches!(self.scratch, Scratch::Search(_)) {
            self.scratch = Scratch::Search(SearchLists::EMPTY);
        }
    }

    /// The search's lists (`None` outside a search: never, between [`Certificate::clear`]
    /// and [`Certificate::close`]).
    fn lists(&self) -> Option<&SearchLists> {
        match &self.scratch {
            Scratch::Search(lists) => Some(lists),
            Scratch::Warm { .. } => None,
        }
    }

    fn lists_mut(&mut self) -> Option<&mut SearchLists> {
        match &mut self.scratch {
            Scratch::Search(lists) => Some(lists),
            Scratch::Warm { .. } => None,
        }
    }

    /// Pending piece `i`.
    pub(crate) fn pending(&self, i: usize) -> Option<PendingPiece> {
        let l = self.lists()?;
        Some((
            *l.lo.get(i)?,
            *l.hi.get(i)?,
            *l.bound.get(i)?,
            *l.whole.get(i)?,
        ))
    }

    /// The bound of pending piece `i`.
    pub(crate) fn pending_bound(&self, i: usize) -> Option<f64> {
        self.lists()?.bound.get(i).copied()
    }

    /// Sets pending piece `i`; `false` beyond the capacity ([`MAX_PIECES`]).
    pub(crate) fn set_pending(&mut self, i: usize, piece: PendingPiece) -> bool {
        let Some(l) = self.lists_mut() else {
            return false;
        };
        match (
            l.lo.get_mut(i),
            l.hi.get_mut(i),
            l.bound.get_mut(i),
            l.whole.get_mut(i),
        ) {
            (Some(lo), Some(hi), Some(bound), Some(whole)) => {
                (*lo, *hi, *bound, *whole) = piece;
                true
            }
            _ => false,
        }
    }

    /// Swaps pending pieces `i` and `j` (nothing if either is beyond the capacity).
    pub(crate) fn swap_pending(&mut self, i: usize, j: usize) {
        if let Some(l) = self.lists_mut() {
            if i.max(j) < MAX_PIECES {
                l.lo.swap(i, j);
                l.hi.swap(i, j);
                l.bound.swap(i, j);
                l.whole.swap(i, j);
            }
        }
    }

    /// Evaluation `i`.
    pub(crate) fn evaluation(&self, i: usize) -> Option<Evaluation> {
        let l = self.lists()?;
        let vc = *l.vc.get(i)?;
        let value = *l.value.get(i)?;
        Some(match l.kind.get(i)? {
            0 => (vc, None),
            k => (vc, Some((*k == 2, value))),
        })
    }

    /// Sets evaluation `i` (nothing beyond the capacity, [`MAX_EVALUATIONS`]).
    pub(crate) fn set_evaluation(&mut self, i: usize, (vc, found): Evaluation) {
        if let Some(l) = self.lists_mut() {
            if let (Some(v), Some(value), Some(kind)) =
                (l.vc.get_mut(i), l.value.get_mut(i), l.kind.get_mut(i))
            {
                *v = vc;
                (*value, *kind) = match found {
                    None => (0.0, 0),
                    Some((met, x)) => (x, 1 + u8::from(met)),
                };
            }
        }
    }

    /// Forgets the settled pieces (a new pass of the search), keeping the cuts.
    pub(crate) fn restart_pieces(&mut self) {
        self.n_pieces = 0;
    }

    /// Keeps a cut; its index, or `None` when the certificate is full.
    pub(crate) fn add_cut(&mut self, cut: Cut) -> Option<usize> {
        let k = self.n_cuts;
        if !self.cuts.set(k, cut) {
            return None;
        }
        self.n_cuts += 1;
        Some(k)
    }

    /// Number of cuts kept.
    pub(crate) fn n_cuts(&self) -> usize {
        self.n_cuts
    }

    /// Cut `k`.
    pub(crate) fn cut(&self, k: usize) -> Option<Cut> {
        self.cuts.get(k)
    }

    /// Keeps a settled piece; `false` when the certificate is full.
    pub(crate) fn push_piece(&mut self, piece: Piece) -> bool {
        let stored = self.pieces.set(self.n_pieces, piece);
        if stored {
            self.n_pieces += 1;
        }
        stored
    }

    /// Completes what a search proved: its optimum at `vc_v` (V), the limits and the
    /// environment current of `setup`'s demand, and whether it can serve a warm start
    /// (`usable`: the search was not capped, the optimum meets the force and lies at a
    /// segment end; and every piece accepted at the tolerance lies next to the optimum).
    ///
    /// # Errors
    /// Those of [`VcProblem::new`].
    #[inline(never)]
    pub(crate) fn close(
        &mut self,
        setup: &Setup<'_>,
        vc_v: f64,
        usable: bool,
    ) -> Result<(), AllocationError> {
        let vc = vc_v;
        self.valid = usable;
        self.vc_v = vc;
        // The problems are filled where they are kept, over the search's lists (no copy
        // on the stack); should a fill fail, the certificate cannot serve a warm start.
        let star = self
            .pieces
            .iter(self.n_pieces)
            .enumerate()
            .find(|(_, p)| p.cut.is_some() && p.lo <= vc && vc <= p.hi)
            .map(|(i, piece)| (i, piece.lo, piece.hi));
        self.scratch = Scratch::Warm {
            problem: VcProblem::EMPTY,
            star: star.map(|(i, _, _)| (i, VcProblem::EMPTY, VcProblem::EMPTY)),
        };
        if let Scratch::Warm {
            problem,
            star: kept,
        } = &mut self.scratch
        {
            let mut filled = problem.fill(setup, vc);
            if let (Some((_, lo, hi)), Some((_, p_lo, p_hi))) = (star, kept.as_mut()) {
                filled = filled
                    .and_then(|()| p_lo.fill(setup, lo))
                    .and_then(|()| p_hi.fill(setup, hi));
            }
            if let Err(e) = filled {
                self.valid = false;
                self.scratch = Scratch::Search(SearchLists::EMPTY);
                return Err(e);
            }
        }
        self.vc_limit_v = setup.vc_limit_v;
        self.max_difference_v = setup.demand.max_potential_difference_v;
        self.environment_current_a = setup.demand.environment_current_a;
        // Accepted pieces must lie next to the optimum for a warm start to stand on them.
        let tolerance = setup.config.search.tolerance_v;
        let near = |p: &Piece| p.lo - tolerance <= vc && vc <= p.hi + tolerance;
        if self
            .pieces
            .iter(self.n_pieces)
            .any(|p| p.cut.is_none() && !near(&p) && p.hi - p.lo > 0.0)
        {
            self.valid = false;
        }
        Ok(())
    }
}

/// The group term of `cut` over `piece` ([`group_term`] with the problems at its ends),
/// the two problems in this function's frame only.
#[inline(never)]
fn piece_group_term(
    setup: &Setup<'_>,
    cut: &Cut,
    delta: f64,
    piece: &Piece,
) -> Result<f64, AllocationError> {
    let (mut p_lo, mut p_hi) = (VcProblem::EMPTY, VcProblem::EMPTY);
    p_lo.fill(setup, piece.lo)?;
    p_hi.fill(setup, piece.hi)?;
    Ok(group_term(cut, Target::Value, delta, &p_lo, &p_hi))
}

/// A warm search: the allocation at the certified optimum's `V_c` for a new demand, if
/// the certificate still proves it optimal (with the solve of `solver` there); `None`
/// when the cold search must run.
///
/// # Errors
/// Errors of the solver.
#[inline(never)]
pub(crate) fn warm(
    setup: &Setup<'_>,
    solver: &mut dyn VcSolver,
    cert: &mut Certificate,
) -> Result<Option<Allocation>, AllocationError> {
    let tolerances = &setup.config.tolerances;
    let delta = tolerances.least_residual_weight;
    if !cert.valid
        || cert.vc_limit_v != setup.vc_limit_v
        || cert.max_difference_v != setup.demand.max_potential_difference_v
        || cert.environment_current_a != setup.demand.environment_current_a
    {
        return Ok(None);
    }
    let Scratch::Warm { problem: p, .. } = &mut cert.scratch else {
        return Ok(None);
    };
    if !p.refresh_demand(setup) || !p.charge_feasible {
        return Ok(None);
    }
    let Some(candidate) = solver.solve(setup, p)? else {
        return Ok(None);
    };
    if !candidate.met {
        return Ok(None);
    }
    let (force, charge_target, u) = (p.force, p.charge_target, p.u);
    let level = threshold(candidate.value, tolerances);
    let f_s = setup.force_scale_n;
    let mut fresh: Option<usize> = None;
    for i in 0..cert.n_pieces {
        let Some(piece) = cert.pieces.get(i) else {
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
                Target::PureResidual => bound > tolerances.unreachable_residual,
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
        let groups = match &cert.scratch {
            Scratch::Warm {
                star: Some((star, p_lo, p_hi)),
                ..
            } if *star == i => group_term(&new_cut, Target::Value, delta, p_lo, p_hi),
            _ => piece_group_term(setup, &new_cut, delta, &piece)?,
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
        cert.pieces.set(
            i,
            Piece {
                cut: Some(index),
                groups,
                ..piece
            },
        );
    }
    Ok(Some(candidate.allocation))
}
