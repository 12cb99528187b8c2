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

use super::bound::{Cut, Target, coulomb_enclosure_n, demand_term, group_term};
use super::problem::VcProblem;
use super::settings::Tolerances;
use super::setup::Setup;
use super::traits::{SearchStats, VcSolver};
use super::{Allocation, AllocationError};

/// Most cuts kept.
pub(crate) const MAX_CUTS: usize = 96;
/// Most pieces pending or kept in the certificate.
pub(crate) const MAX_PIECES: usize = 160;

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
    cuts: [Option<Cut>; MAX_CUTS],
    n_cuts: usize,
    pieces: [Piece; MAX_PIECES],
    n_pieces: usize,
    /// The fixed-`V_c` problem at the optimum, refreshed with each warm demand.
    problem: Option<VcProblem>,
    /// The piece that holds the optimum and the problems at its ends (its bound is the
    /// one that must be renewed at almost every warm call: it is tight at the optimum).
    star: Option<(usize, VcProblem, VcProblem)>,
    /// What the last cold search did.
    pub(crate) stats: SearchStats,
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
            stats: SearchStats::default(),
        }
    }
}

impl Certificate {
    /// Forgets everything (the next search is cold).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Empties it for a new search.
    pub(crate) fn clear(&mut self) {
        self.valid = false;
        self.stats = SearchStats::default();
        self.n_cuts = 0;
        self.n_pieces = 0;
    }

    /// Forgets the settled pieces (a new pass of the search), keeping the cuts.
    pub(crate) fn restart_pieces(&mut self) {
        self.n_pieces = 0;
    }

    /// Keeps a cut; its index, or `None` when the certificate is full.
    pub(crate) fn add_cut(&mut self, cut: Cut) -> Option<usize> {
        let k = self.n_cuts;
        let slot = self.cuts.get_mut(k)?;
        *slot = Some(cut);
        self.n_cuts += 1;
        Some(k)
    }

    /// Number of cuts kept.
    pub(crate) fn n_cuts(&self) -> usize {
        self.n_cuts
    }

    /// Cut `k`.
    pub(crate) fn cut(&self, k: usize) -> Option<Cut> {
        self.cuts.get(k).copied().flatten()
    }

    /// Keeps a settled piece; `false` when the certificate is full.
    pub(crate) fn push_piece(&mut self, piece: Piece) -> bool {
        match self.pieces.get_mut(self.n_pieces) {
            Some(slot) => {
                *slot = piece;
                self.n_pieces += 1;
                true
            }
            None => false,
        }
    }

    /// Completes what a search proved: its optimum at `vc_v` (V), the limits and the
    /// environment current of `setup`'s demand, and whether it can serve a warm start
    /// (`usable`: the search was not capped, the optimum meets the force and lies at a
    /// segment end; and every piece accepted at the tolerance lies next to the optimum).
    ///
    /// # Errors
    /// Those of [`VcProblem::new`].
    pub(crate) fn close(
        &mut self,
        setup: &Setup<'_>,
        vc_v: f64,
        usable: bool,
    ) -> Result<(), AllocationError> {
        let vc = vc_v;
        self.valid = usable;
        self.vc_v = vc;
        self.problem = Some(VcProblem::new(setup, vc)?);
        self.star = None;
        if let Some((i, piece)) = self
            .pieces
            .iter()
            .take(self.n_pieces)
            .enumerate()
            .find(|(_, p)| p.cut.is_some() && p.lo <= vc && vc <= p.hi)
        {
            let (lo, hi) = (piece.lo, piece.hi);
            self.star = Some((i, VcProblem::new(setup, lo)?, VcProblem::new(setup, hi)?));
        }
        self.vc_limit_v = setup.vc_limit_v;
        self.max_difference_v = setup.demand.max_potential_difference_v;
        self.environment_current_a = setup.demand.environment_current_a;
        // Accepted pieces must lie next to the optimum for a warm start to stand on them.
        let tolerance = setup.config.search.tolerance_v;
        let near = |p: &Piece| p.lo - tolerance <= vc && vc <= p.hi + tolerance;
        if self
            .pieces
            .iter()
            .take(self.n_pieces)
            .any(|p| p.cut.is_none() && !near(p) && p.hi - p.lo > 0.0)
        {
            self.valid = false;
        }
        Ok(())
    }
}

/// A warm search: the allocation at the certified optimum's `V_c` for a new demand, if
/// the certificate still proves it optimal (with the solve of `solver` there); `None`
/// when the cold search must run.
///
/// # Errors
/// Errors of the solver.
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
    let Some(p) = cert.problem.as_mut() else {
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
        let groups = match &cert.star {
            Some((star, p_lo, p_hi)) if *star == i => {
                group_term(&new_cut, Target::Value, delta, p_lo, p_hi)
            }
            _ => {
                let p_lo = VcProblem::new(setup, piece.lo)?;
                let p_hi = VcProblem::new(setup, piece.hi)?;
                group_term(&new_cut, Target::Value, delta, &p_lo, &p_hi)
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
