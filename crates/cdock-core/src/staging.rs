//! Staged chaser mass and separation impulses (paper eq 30, docs/model.md section 5).
//!
//! `N` separations of a stage of mass `m_s` each, every `t_s` seconds. Stage `n` spans
//! `[n t_s, (n+1) t_s)` and the chaser mass there is `m_n = m_0 - n m_s - m_prop` with
//! `n = min(floor(t / t_s), N)` and `m_prop` the propellant used (the paper ignores it;
//! pass 0 to follow it). At `t = n t_s` exactly the `n`-th separation has happened.
//!
//! A separation is an impulse: a stage of mass `m_s` ejected at relative speed `v_sep`
//! gives the chaser `dv = (m_s / m_after) v_sep` opposite to the ejection direction, with
//! `m_after` the chaser mass just after the separation (momentum conservation in the
//! chaser's frame just before separation). The direction rule is [`SeparationDirection`].

use nalgebra::{Unit, Vector3};

use crate::check::{NonFinite, Num, finite};
use crate::math;
use crate::param::{
    DefaultKind::{Computed, Value},
    Range,
};

/// Most stage separations a schedule may have. The paper drops 3 stages; each separation
/// is a line of `summary.json` (its time, mass and impulse) and a marked line with a label
/// in the mass figure, so their number is bounded far beyond any staged chaser: 60 000
/// separations made a 7 MB `summary.json` and a 153 MB `mass.svg`. `cdock plot` refuses a
/// `summary.json` that lists more.
pub const MAX_SEPARATIONS: u32 = 100;

/// Errors of the staging model. Each names the value with its unit and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StagingError {
    /// An input was NaN or infinite.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// A mass that must be positive was not.
    #[error("{name} = {mass_kg} kg must be > 0", mass_kg = Num(*mass_kg))]
    NonPositiveMass {
        /// Which mass (`m_0` or `m_s`).
        name: &'static str,
        /// The mass given, kg.
        mass_kg: f64,
    },
    /// The stage interval was zero or negative.
    #[error("stage interval t_s = {interval_s} s must be > 0", interval_s = Num(*interval_s))]
    NonPositiveInterval {
        /// The interval given, s.
        interval_s: f64,
    },
    /// The mission duration was zero or negative.
    #[error("mission duration = {duration_s} s must be > 0", duration_s = Num(*duration_s))]
    NonPositiveDuration {
        /// The duration given, s.
        duration_s: f64,
    },
    /// The separation speed was negative.
    #[error("separation speed v_sep = {v_sep_mps} m/s must be >= 0", v_sep_mps = Num(*v_sep_mps))]
    NegativeSeparationSpeed {
        /// The speed given, m/s.
        v_sep_mps: f64,
    },
    /// A propellant mass (used, or budget) was negative.
    #[error("{name} = {propellant_kg} kg must be >= 0", propellant_kg = Num(*propellant_kg))]
    NegativePropellant {
        /// Which propellant mass.
        name: &'static str,
        /// The mass given, kg.
        propellant_kg: f64,
    },
    /// More propellant used than the schedule's budget.
    #[error(
        "propellant used = {propellant_kg} kg must be <= the budget of {budget_kg} kg",
        propellant_kg = Num(*propellant_kg), budget_kg = Num(*budget_kg)
    )]
    PropellantOverBudget {
        /// Propellant used, kg.
        propellant_kg: f64,
        /// The budget, kg.
        budget_kg: f64,
    },
    /// The schedule itself would take the mass to zero or below.
    #[error(
        "final mass m_0 - N m_s - propellant budget = {final_mass_kg} kg (after N = \
         {separations} separations) must be > 0",
        final_mass_kg = Num(*final_mass_kg)
    )]
    FinalMassNonPositive {
        /// Mass after all separations with the whole propellant budget spent, kg.
        final_mass_kg: f64,
        /// Number of separations `N`.
        separations: u32,
    },
    /// The mass at some time, with the propellant used, would be zero or below.
    #[error("chaser mass m = {mass_kg} kg (stage {stage}) must be > 0", mass_kg = Num(*mass_kg))]
    MassNonPositive {
        /// The mass that would result, kg.
        mass_kg: f64,
        /// The stage index `n`.
        stage: u32,
    },
    /// A time before the start of the schedule.
    #[error("time since start t = {time_s} s must be >= 0", time_s = Num(*time_s))]
    NegativeTime {
        /// The time given, s.
        time_s: f64,
    },
    /// More separations than [`MAX_SEPARATIONS`].
    #[error("N = {separations} separations; a schedule may have at most {MAX_SEPARATIONS}")]
    TooManySeparations {
        /// Number of separations `N` given.
        separations: u32,
    },
    /// A separation index outside `1..=N`.
    #[error("separation index n = {n} must lie in 1..={separations}")]
    SeparationOutOfRange {
        /// The index given.
        n: u32,
        /// Number of separations `N`.
        separations: u32,
    },
    /// A fixed ejection direction that is not a unit vector (within 1e-9).
    #[error("ejection direction |d| = {norm} must be 1 within 1e-9", norm = Num(*norm))]
    DirectionNotUnit {
        /// Norm of the vector given, dimensionless.
        norm: f64,
    },
    /// The target and chaser coincide: "away from the target" is undefined.
    #[error(
        "target-chaser distance = {distance_m} m must be > 0 to throw a stage away from the target",
        distance_m = Num(*distance_m)
    )]
    CoincidentCraft {
        /// The distance, m.
        distance_m: f64,
    },
}

/// The mass schedule, validated by [`StageSchedule::try_new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageSchedule {
    initial_mass_kg: f64,
    stage_mass_kg: f64,
    interval_s: f64,
    separations: u32,
    propellant_budget_kg: Option<f64>,
}

impl StageSchedule {
    /// Initial mass `m_0` (kg, > 0), stage mass `m_s` (kg, > 0), interval `t_s` (s, > 0)
    /// and number of separations `N` (at most [`MAX_SEPARATIONS`]); requires `m_0 - N m_s >
    /// 0`. No propellant budget (add one with [`StageSchedule::with_propellant_budget`]).
    ///
    /// # Errors
    /// [`StagingError::NonFinite`], [`StagingError::NonPositiveMass`],
    /// [`StagingError::NonPositiveInterval`], [`StagingError::TooManySeparations`],
    /// [`StagingError::FinalMassNonPositive`].
    pub fn try_new(
        initial_mass_kg: f64,
        stage_mass_kg: f64,
        interval_s: f64,
        separations: u32,
    ) -> Result<Self, StagingError> {
        check_positive_mass("initial mass m_0", initial_mass_kg)?;
        check_positive_mass("stage mass m_s", stage_mass_kg)?;
        finite("stage interval t_s (s)", interval_s)?;
        if interval_s <= 0.0 {
            return Err(StagingError::NonPositiveInterval { interval_s });
        }
        if separations > MAX_SEPARATIONS {
            return Err(StagingError::TooManySeparations { separations });
        }
        let schedule = Self {
            initial_mass_kg,
            stage_mass_kg,
            interval_s,
            separations,
            propellant_budget_kg: None,
        };
        schedule.check_final_mass(0.0)?;
        Ok(schedule)
    }

    /// The same schedule with a propellant budget (kg, >= 0): requires
    /// `m_0 - N m_s - budget > 0`, and later calls refuse propellant use above it.
    ///
    /// # Errors
    /// [`StagingError::NonFinite`], [`StagingError::NegativePropellant`],
    /// [`StagingError::FinalMassNonPositive`].
    pub fn with_propellant_budget(self, budget_kg: f64) -> Result<Self, StagingError> {
        check_propellant("propellant budget", budget_kg)?;
        self.check_final_mass(budget_kg)?;
        Ok(Self {
            propellant_budget_kg: Some(budget_kg),
            ..self
        })
    }

    fn check_final_mass(&self, propellant_kg: f64) -> Result<(), StagingError> {
        let final_mass_kg = self.stage_mass(self.separations) - propellant_kg;
        if final_mass_kg > 0.0 {
            Ok(())
        } else {
            Err(StagingError::FinalMassNonPositive {
                final_mass_kg,
                separations: self.separations,
            })
        }
    }

    /// Initial mass `m_0`, kg.
    #[must_use]
    pub fn initial_mass_kg(&self) -> f64 {
        self.initial_mass_kg
    }

    /// Mass of one stage `m_s`, kg.
    #[must_use]
    pub fn stage_mass_kg(&self) -> f64 {
        self.stage_mass_kg
    }

    /// Interval between separations `t_s`, s.
    #[must_use]
    pub fn interval_s(&self) -> f64 {
        self.interval_s
    }

    /// Number of separations `N`.
    #[must_use]
    pub fn separations(&self) -> u32 {
        self.separations
    }

    /// Propellant budget, kg, if one was set.
    #[must_use]
    pub fn propellant_budget_kg(&self) -> Option<f64> {
        self.propellant_budget_kg
    }

    /// Stage index `n = min(floor(t / t_s), N)` at time `t` (s since the start, >= 0).
    /// Consistent with [`StageSchedule::separation_time_s`]: at `t = separation_time_s(n)`
    /// the index is `n`, just before it `n - 1`.
    ///
    /// # Errors
    /// [`StagingError::NonFinite`], [`StagingError::NegativeTime`].
    pub fn stage_index(&self, time_s: f64) -> Result<u32, StagingError> {
        finite("time since start t (s)", time_s)?;
        if time_s < 0.0 {
            return Err(StagingError::NegativeTime { time_s });
        }
        // `as` saturates for large quotients; the loops then fix floor's rounding so that
        // n t_s <= t < (n + 1) t_s holds with the products separation_time_s computes.
        let mut n = (math::floor(time_s / self.interval_s) as u32).min(self.separations);
        while n > 0 && self.time_of(n) > time_s {
            n -= 1;
        }
        while n < self.separations && self.time_of(n + 1) <= time_s {
            n += 1;
        }
        Ok(n)
    }

    /// Chaser mass `m_0 - n m_s - m_prop`, kg, at time `t` (s, >= 0) with propellant used
    /// `m_prop` (kg, >= 0, within the budget if any).
    ///
    /// # Errors
    /// [`StagingError::NonFinite`], [`StagingError::NegativeTime`],
    /// [`StagingError::NegativePropellant`], [`StagingError::PropellantOverBudget`],
    /// [`StagingError::MassNonPositive`].
    pub fn mass_kg(&self, time_s: f64, propellant_used_kg: f64) -> Result<f64, StagingError> {
        let n = self.stage_index(time_s)?;
        self.mass_in_stage(n, propellant_used_kg)
    }

    /// Time of the `n`-th separation, `n t_s`, s, for `n` in `1..=N`.
    ///
    /// # Errors
    /// [`StagingError::SeparationOutOfRange`].
    pub fn separation_time_s(&self, n: u32) -> Result<f64, StagingError> {
        self.check_separation(n)?;
        Ok(self.time_of(n))
    }

    /// Chaser mass just after the `n`-th separation (`n` in `1..=N`), kg, with propellant
    /// used `m_prop` (kg): `m_0 - n m_s - m_prop`.
    ///
    /// # Errors
    /// [`StagingError::SeparationOutOfRange`] and as [`StageSchedule::mass_kg`].
    pub fn mass_after_separation_kg(
        &self,
        n: u32,
        propellant_used_kg: f64,
    ) -> Result<f64, StagingError> {
        self.check_separation(n)?;
        self.mass_in_stage(n, propellant_used_kg)
    }

    /// Speed change of the chaser at the `n`-th separation, m/s:
    /// `dv = (m_s / m_after) v_sep` with `v_sep` (m/s, >= 0) the stage's speed relative to
    /// the chaser and `m_after` from [`StageSchedule::mass_after_separation_kg`].
    ///
    /// # Errors
    /// [`StagingError::NegativeSeparationSpeed`] and as
    /// [`StageSchedule::mass_after_separation_kg`].
    pub fn separation_dv_mps(
        &self,
        n: u32,
        v_sep_mps: f64,
        propellant_used_kg: f64,
    ) -> Result<f64, StagingError> {
        finite("separation speed v_sep (m/s)", v_sep_mps)?;
        if v_sep_mps < 0.0 {
            return Err(StagingError::NegativeSeparationSpeed { v_sep_mps });
        }
        let m_after = self.mass_after_separation_kg(n, propellant_used_kg)?;
        Ok(self.stage_mass_kg / m_after * v_sep_mps)
    }

    /// Velocity change of the chaser at the `n`-th separation, m/s, in the frame of
    /// `target_from_chaser_m` (the target's position relative to the chaser, m; pass the
    /// chaser RTN frame, where the Gauss equations take it): magnitude from
    /// [`StageSchedule::separation_dv_mps`], direction from
    /// [`SeparationDirection::chaser_dv_direction`].
    ///
    /// # Errors
    /// As [`StageSchedule::separation_dv_mps`] and
    /// [`SeparationDirection::chaser_dv_direction`].
    pub fn separation_dv_vector_mps(
        &self,
        n: u32,
        v_sep_mps: f64,
        propellant_used_kg: f64,
        direction: &SeparationDirection,
        target_from_chaser_m: &Vector3<f64>,
    ) -> Result<Vector3<f64>, StagingError> {
        let dv = self.separation_dv_mps(n, v_sep_mps, propellant_used_kg)?;
        Ok(direction.chaser_dv_direction(target_from_chaser_m)? * dv)
    }

    /// `m_0 - n m_s`, kg (no checks).
    fn stage_mass(&self, n: u32) -> f64 {
        self.initial_mass_kg - f64::from(n) * self.stage_mass_kg
    }

    /// `n t_s`, s (no checks).
    fn time_of(&self, n: u32) -> f64 {
        f64::from(n) * self.interval_s
    }

    fn check_separation(&self, n: u32) -> Result<(), StagingError> {
        if (1..=self.separations).contains(&n) {
            Ok(())
        } else {
            Err(StagingError::SeparationOutOfRange {
                n,
                separations: self.separations,
            })
        }
    }

    fn mass_in_stage(&self, n: u32, propellant_used_kg: f64) -> Result<f64, StagingError> {
        check_propellant("propellant used", propellant_used_kg)?;
        if let Some(budget_kg) = self.propellant_budget_kg {
            if propellant_used_kg > budget_kg {
                return Err(StagingError::PropellantOverBudget {
                    propellant_kg: propellant_used_kg,
                    budget_kg,
                });
            }
        }
        let mass_kg = self.stage_mass(n) - propellant_used_kg;
        if mass_kg > 0.0 {
            Ok(mass_kg)
        } else {
            Err(StagingError::MassNonPositive { mass_kg, stage: n })
        }
    }
}

fn check_positive_mass(name: &'static str, mass_kg: f64) -> Result<f64, StagingError> {
    finite(name, mass_kg)?;
    if mass_kg > 0.0 {
        Ok(mass_kg)
    } else {
        Err(StagingError::NonPositiveMass { name, mass_kg })
    }
}

fn check_propellant(name: &'static str, propellant_kg: f64) -> Result<f64, StagingError> {
    finite(name, propellant_kg)?;
    if propellant_kg >= 0.0 {
        Ok(propellant_kg)
    } else {
        Err(StagingError::NegativePropellant {
            name,
            propellant_kg,
        })
    }
}

/// Interval `t_s = duration / (N + 1)`, s, for a mission of `duration_s` (s, > 0) with `N`
/// separations: the separations split the mission into `N + 1` equal stages, so the last
/// stage ends with the mission (the paper: "based on mission duration"). Docking under
/// PTSMC typically comes at 40-70 % of `T1 + T2`, so pass the expected docking time, not
/// `T1 + T2`, to have every stage used.
///
/// # Errors
/// [`StagingError::NonFinite`], [`StagingError::NonPositiveDuration`].
pub fn interval_from_mission_duration(
    duration_s: f64,
    separations: u32,
) -> Result<f64, StagingError> {
    finite("mission duration (s)", duration_s)?;
    if duration_s <= 0.0 {
        return Err(StagingError::NonPositiveDuration { duration_s });
    }
    Ok(duration_s / (f64::from(separations) + 1.0))
}

/// Which way the stage is ejected, and so which way the chaser is pushed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeparationDirection {
    /// The stage is ejected along this unit vector (chaser RTN, or the frame of the target
    /// offset passed alongside); the chaser's dv is along its negative. Build it with
    /// [`SeparationDirection::fixed`].
    Fixed(Unit<Vector3<f64>>),
    /// The stage is thrown away from the target, so the chaser's dv points toward the
    /// target (keep `v_sep` of order mm/s: a few cm/s already collides).
    AwayFromTarget,
}

impl SeparationDirection {
    /// A fixed ejection direction; `d` must have unit norm within
    /// [`math::UNIT_NORM_TOLERANCE`] (it is then normalised).
    ///
    /// # Errors
    /// [`StagingError::DirectionNotUnit`].
    pub fn fixed(d: Vector3<f64>) -> Result<Self, StagingError> {
        math::unit_direction(&d)
            .map(Self::Fixed)
            .map_err(|norm| StagingError::DirectionNotUnit { norm })
    }

    /// Unit direction of the chaser's dv, in the frame of `target_from_chaser_m` (the
    /// target's position relative to the chaser, m): `-d` for `Fixed(d)`,
    /// `target_from_chaser_m / |target_from_chaser_m|` for `AwayFromTarget`.
    ///
    /// # Errors
    /// [`StagingError::NonFinite`] for a NaN/infinite offset,
    /// [`StagingError::CoincidentCraft`] for a zero offset (`AwayFromTarget` only).
    pub fn chaser_dv_direction(
        &self,
        target_from_chaser_m: &Vector3<f64>,
    ) -> Result<Vector3<f64>, StagingError> {
        match self {
            Self::Fixed(d) => Ok(-d.into_inner()),
            Self::AwayFromTarget => {
                for x in target_from_chaser_m.iter() {
                    finite("target offset from chaser (m)", *x)?;
                }
                let distance_m = target_from_chaser_m.norm();
                if distance_m > 0.0 {
                    Ok(target_from_chaser_m / distance_m)
                } else {
                    Err(StagingError::CoincidentCraft { distance_m })
                }
            }
        }
    }
}

/// Which way stages are ejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum DirectionKind {
    /// Thrown away from the target (the chaser is pushed toward it).
    #[default]
    AwayFromTarget,
    /// Ejected along `direction_rtn` (chaser RTN).
    Fixed,
}

/// Default stage interval when neither `interval_s` nor `mission_duration_s` is given, s
/// (2.5 h, docs/model.md section 12).
pub const DEFAULT_STAGE_INTERVAL_S: f64 = 9_000.0;

/// `0..=MAX_SEPARATIONS`.
const SEPARATIONS: Range = Range::new("0 to 100 (0 = unstaged)", |x| {
    (0.0..=f64::from(MAX_SEPARATIONS)).contains(&x)
});

crate::param::settings! {
    /// Stage separations (eq 30, docs/model.md section 5).
    #[derive(Copy)]
    pub struct StagingSettings {
        /// Number of stage separations `N`.
        separations: u32 = 3; "-", SEPARATIONS, Value,
        /// Mass of one stage `m_s`.
        stage_mass_kg: f64 = 10.0; "kg", Range::POSITIVE.described("> 0; m_0 - N m_s > 0"), Value,
        /// Interval between separations `t_s` (separation n at `n t_s`). Give this or `mission_duration_s`.
        interval_s: Option<f64> = None; "s", Range::POSITIVE, Computed("9000.0, or from `mission_duration_s`"),
        /// Mission duration: `t_s = duration / (N + 1)`.
        mission_duration_s: Option<f64> = None; "s", Range::POSITIVE, Computed("none"),
        /// Ejection speed of a stage relative to the chaser; the chaser gets `(m_s / m_after) v_sep`.
        v_sep_mps: f64 = 1e-3; "m/s", Range::NON_NEGATIVE, Value,
        /// Ejection direction rule.
        direction: DirectionKind = DirectionKind::AwayFromTarget; "-", Range::choice("\"away_from_target\" or \"fixed\""), Value,
        /// Fixed ejection direction of the stage, chaser RTN (the chaser is pushed the other way).
        direction_rtn: Option<[f64; 3]> = None; "-", Range::FINITE.described("unit norm (within 1e-9)"), Computed("required for `direction = \"fixed\"`"),
        /// Propellant budget, checked against the final mass when the scenario is built; a run's mass book subtracts the propellant its thrusters burn and does not stop at the budget.
        propellant_budget_kg: Option<f64> = None; "kg", Range::NON_NEGATIVE.described(">= 0; m_0 - N m_s - budget > 0"), Computed("none"),
    }
}

crate::param::choice!(DirectionKind);
