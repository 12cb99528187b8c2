//! Coulomb force between the two spherical craft (paper eqs 26-27, docs/model.md section 3).
//!
//! The paper's eq 27 is dimensionally wrong (`1/(k R_t R_c)`); for an isolated sphere in
//! vacuum `V = k_c q / R`, so `q = R V / k_c` and the force on the chaser is
//! `F_c = (R_t R_c V_t V_c / k_c) (r_c - r_t) / |r_c - r_t|^3` (like signs repel).
//! Three models, switched by [`CoulombModel`]:
//!
//! | model | charges | force magnitude along `u = (r_c - r_t)/d` |
//! |---|---|---|
//! | (a) [`CoulombModel::PointCharge`] | `q = R V / k_c` | `k_c q_t q_c / d^2` |
//! | (b) [`CoulombModel::DebyeShielded`] | `q = (R V / k_c)(1 + R/lambda_D)` | `k_c q_t q_c exp(-d/lambda_D)(1 + d/lambda_D) / d^2` |
//! | (c) [`CoulombModel::TwoSphere`] | `[V_t; V_c] = k_c [[1/R_t, 1/d], [1/d, 1/R_c]] [q_t; q_c]` | `k_c q_t q_c / d^2` |
//!
//! Models (a) and (b) are bilinear in the potentials: `F = beta(d) V_t V_c u`, with `beta`
//! from [`CoulombInteraction::force_coefficient_n_per_v2`] (the allocator's form, docs/model.md
//! section 10). Model (c) is the close-proximity correction; with one sphere per body it is
//! exactly Basilisk's multi-sphere method (`tests/data/electrostatic_force.csv`).
//!
//! Forces are in ECI (N); [`CoulombForce::on_chaser_rtn_n`] rotates the force into the
//! chaser's RTN frame, where it enters the control input of eq 31. Spheres that intersect
//! (`d < R_t + R_c`) are refused by every model.

use nalgebra::Vector3;

use crate::check::{NonFinite, Num, finite};
use crate::constants::K_COULOMB_N_M2_C2;
use crate::math;
use crate::orbit::frames::{eci_to_rtn, rtn_axes};
use crate::orbit::{CartesianState, OrbitError};

/// Above this `d / lambda_D` the Debye factor `exp(-x)(1 + x)` is below 1e-320: it is
/// returned as exactly zero, which also avoids `0 * inf` when `x` itself overflows.
const DEBYE_CUTOFF: f64 = 750.0;

/// Errors of the Coulomb models. Each names the value with its unit and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CoulombError {
    /// An input was NaN or infinite.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// A sphere radius was zero or negative.
    #[error("sphere radius {name} = {radius_m} m must be > 0", radius_m = Num(*radius_m))]
    NonPositiveRadius {
        /// Which radius (`R_t` or `R_c`).
        name: &'static str,
        /// The radius given, m.
        radius_m: f64,
    },
    /// The Coulomb constant was zero or negative.
    #[error(
        "Coulomb constant k_c = {k_c_n_m2_c2} N m^2/C^2 must be > 0",
        k_c_n_m2_c2 = Num(*k_c_n_m2_c2)
    )]
    NonPositiveCoulombConstant {
        /// The constant given, N m^2/C^2.
        k_c_n_m2_c2: f64,
    },
    /// The Debye length was zero or negative.
    #[error(
        "Debye length lambda_D = {debye_length_m} m must be > 0",
        debye_length_m = Num(*debye_length_m)
    )]
    NonPositiveDebyeLength {
        /// The Debye length given, m.
        debye_length_m: f64,
    },
    /// The spheres intersect: the centre distance is below the sum of the radii.
    #[error(
        "centre distance d = {distance_m} m must be >= R_t + R_c = {contact_distance_m} m \
         (the spheres intersect)",
        distance_m = Num(*distance_m), contact_distance_m = Num(*contact_distance_m)
    )]
    IntersectingSpheres {
        /// Centre distance `d`, m.
        distance_m: f64,
        /// `R_t + R_c`, m.
        contact_distance_m: f64,
    },
    /// The two-sphere model is not bilinear in `V_t V_c`: it has no coefficient `beta`.
    #[error(
        "the two-sphere model's force is not proportional to V_t V_c: no coefficient beta \
         (use the point-charge or Debye model)"
    )]
    NotBilinear,
    /// A result overflowed (inputs of absurd size, e.g. a Debye length of 1e-310 m).
    #[error(
        "{name} = {value} is not finite: the inputs are too large or too small",
        value = Num(*value)
    )]
    Overflow {
        /// Quantity with its unit.
        name: &'static str,
        /// The value computed.
        value: f64,
    },
    /// The chaser state does not define an RTN frame.
    #[error(transparent)]
    Frame(#[from] OrbitError),
}

/// Self-capacitance of an isolated sphere in vacuum, `C = R / k_c`, F
/// (about 111 pF for `R = 1 m`). The sphere's charge at potential `V` is `q = C V`.
///
/// # Errors
/// [`CoulombError::NonFinite`], [`CoulombError::NonPositiveRadius`],
/// [`CoulombError::NonPositiveCoulombConstant`].
pub fn self_capacitance_f(radius_m: f64, k_c_n_m2_c2: f64) -> Result<f64, CoulombError> {
    Ok(check_radius("R", radius_m)? / check_k_c(k_c_n_m2_c2)?)
}

fn check_radius(name: &'static str, radius_m: f64) -> Result<f64, CoulombError> {
    finite(name, radius_m)?;
    if radius_m > 0.0 {
        Ok(radius_m)
    } else {
        Err(CoulombError::NonPositiveRadius { name, radius_m })
    }
}

fn check_k_c(k_c_n_m2_c2: f64) -> Result<f64, CoulombError> {
    finite("k_c (N m^2/C^2)", k_c_n_m2_c2)?;
    if k_c_n_m2_c2 > 0.0 {
        Ok(k_c_n_m2_c2)
    } else {
        Err(CoulombError::NonPositiveCoulombConstant { k_c_n_m2_c2 })
    }
}

/// The two spheres and the Coulomb constant. Validated by [`SpherePair::try_new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpherePair {
    radius_target_m: f64,
    radius_chaser_m: f64,
    k_c_n_m2_c2: f64,
}

impl SpherePair {
    /// A placeholder (not a valid pair: every field zero), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        radius_target_m: 0.0,
        radius_chaser_m: 0.0,
        k_c_n_m2_c2: 0.0,
    };

    /// Target radius `R_t` and chaser radius `R_c` (m), both finite and > 0, with the
    /// CODATA Coulomb constant [`K_COULOMB_N_M2_C2`] (change it with
    /// [`SpherePair::with_coulomb_constant`]).
    ///
    /// # Errors
    /// [`CoulombError::NonFinite`], [`CoulombError::NonPositiveRadius`].
    pub fn try_new(radius_target_m: f64, radius_chaser_m: f64) -> Result<Self, CoulombError> {
        Ok(Self {
            radius_target_m: check_radius("R_t", radius_target_m)?,
            radius_chaser_m: check_radius("R_c", radius_chaser_m)?,
            k_c_n_m2_c2: K_COULOMB_N_M2_C2,
        })
    }

    /// The same spheres with another Coulomb constant, N m^2/C^2 (Basilisk uses 8.99e9).
    ///
    /// # Errors
    /// [`CoulombError::NonFinite`], [`CoulombError::NonPositiveCoulombConstant`].
    pub fn with_coulomb_constant(self, k_c_n_m2_c2: f64) -> Result<Self, CoulombError> {
        Ok(Self {
            k_c_n_m2_c2: check_k_c(k_c_n_m2_c2)?,
            ..self
        })
    }

    /// Target sphere radius `R_t`, m.
    #[must_use]
    pub fn radius_target_m(&self) -> f64 {
        self.radius_target_m
    }

    /// Chaser sphere radius `R_c`, m.
    #[must_use]
    pub fn radius_chaser_m(&self) -> f64 {
        self.radius_chaser_m
    }

    /// Coulomb constant `k_c`, N m^2/C^2.
    #[must_use]
    pub fn k_c_n_m2_c2(&self) -> f64 {
        self.k_c_n_m2_c2
    }

    /// `R_t + R_c`, m: the centre distance at contact.
    #[must_use]
    pub fn contact_distance_m(&self) -> f64 {
        self.radius_target_m + self.radius_chaser_m
    }

    /// Checks a centre distance `d` (m): finite and `>= R_t + R_c`.
    fn check_distance(&self, distance_m: f64) -> Result<f64, CoulombError> {
        finite("centre distance d (m)", distance_m)?;
        let contact_distance_m = self.contact_distance_m();
        if distance_m >= contact_distance_m {
            Ok(distance_m)
        } else {
            Err(CoulombError::IntersectingSpheres {
                distance_m,
                contact_distance_m,
            })
        }
    }
}

/// Which electrostatic model gives the charges and the force (docs/model.md section 3).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CoulombModel {
    /// (a) Isolated point charges in vacuum, the paper's model (eq 26 corrected).
    PointCharge,
    /// (b) Debye-shielded plasma (Schaub/King); ~200 m at GEO, ~mm in LEO.
    DebyeShielded {
        /// Debye length `lambda_D`, m, finite and > 0.
        debye_length_m: f64,
    },
    /// (c) Two-sphere elastance: mutual induction of the two spheres, for close proximity.
    TwoSphere,
}

impl CoulombModel {
    /// Checks the model's parameters.
    ///
    /// # Errors
    /// [`CoulombError::NonFinite`], [`CoulombError::NonPositiveDebyeLength`].
    pub fn validate(&self) -> Result<(), CoulombError> {
        if let Self::DebyeShielded { debye_length_m } = *self {
            finite("Debye length lambda_D (m)", debye_length_m)?;
            if debye_length_m <= 0.0 {
                return Err(CoulombError::NonPositiveDebyeLength { debye_length_m });
            }
        }
        Ok(())
    }
}

/// Force between the craft and the charges the model implies.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CoulombForce {
    /// Force on the chaser, N, ECI. The force on the target is its negative.
    pub on_chaser_eci_n: Vector3<f64>,
    /// Target charge `q_t`, C.
    pub charge_target_c: f64,
    /// Chaser charge `q_c`, C.
    pub charge_chaser_c: f64,
    /// Centre distance `d = |r_c - r_t|`, m.
    pub distance_m: f64,
}

impl CoulombForce {
    /// Force on the target, N, ECI: `-on_chaser_eci_n` (Newton's third law).
    #[must_use]
    pub fn on_target_eci_n(&self) -> Vector3<f64> {
        -self.on_chaser_eci_n
    }

    /// Force on the chaser rotated into the chaser's RTN frame, N (radial, transverse,
    /// normal), the frame in which it enters the control input (eq 31).
    ///
    /// # Errors
    /// [`CoulombError::Frame`] when the chaser state defines no RTN frame.
    pub fn on_chaser_rtn_n(&self, chaser: &CartesianState) -> Result<Vector3<f64>, CoulombError> {
        Ok(eci_to_rtn(&rtn_axes(chaser)?, &self.on_chaser_eci_n))
    }
}

/// A validated pair of spheres with a validated model: the hot functions need no checks
/// of their parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoulombInteraction {
    spheres: SpherePair,
    model: CoulombModel,
}

impl CoulombInteraction {
    /// A placeholder (not a valid interaction: every field zero), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        spheres: SpherePair::PLACEHOLDER,
        model: CoulombModel::PointCharge,
    };

    /// Combines spheres (already validated) and a model (validated here).
    ///
    /// # Errors
    /// As [`CoulombModel::validate`].
    pub fn try_new(spheres: SpherePair, model: CoulombModel) -> Result<Self, CoulombError> {
        model.validate()?;
        Ok(Self { spheres, model })
    }

    /// The spheres.
    #[must_use]
    pub fn spheres(&self) -> &SpherePair {
        &self.spheres
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> CoulombModel {
        self.model
    }

    /// Charges `(q_t, q_c)`, C, the model gives for potentials `V_t`, `V_c` (V, relative
    /// to the surrounding plasma) at centre distance `d` (m).
    ///
    /// # Errors
    /// [`CoulombError::NonFinite`] for NaN/infinite input,
    /// [`CoulombError::IntersectingSpheres`] for `d < R_t + R_c`,
    /// [`CoulombError::Overflow`] if a charge overflows.
    pub fn charges_c(
        &self,
        distance_m: f64,
        voltage_target_v: f64,
        voltage_chaser_v: f64,
    ) -> Result<(f64, f64), CoulombError> {
        let d = self.spheres.check_distance(distance_m)?;
        let v_t = finite("target potential V_t (V)", voltage_target_v)?;
        let v_c = finite("chaser potential V_c (V)", voltage_chaser_v)?;
        let (q_t, q_c) = self.charges_unchecked(d, v_t, v_c);
        Ok((
            check_overflow("target charge q_t (C)", q_t)?,
            check_overflow("chaser charge q_c (C)", q_c)?,
        ))
    }

    /// Coefficient `beta(d)`, N/V^2, of the bilinear models (a) and (b): the force on the
    /// chaser is `beta V_t V_c u` with `u` the unit vector from the target to the chaser.
    /// (a): `beta = R_t R_c / (k_c d^2)`; (b): that times
    /// `(1 + R_t/lambda_D)(1 + R_c/lambda_D) exp(-d/lambda_D)(1 + d/lambda_D)`.
    ///
    /// # Errors
    /// [`CoulombError::NotBilinear`] for the two-sphere model, [`CoulombError::NonFinite`],
    /// [`CoulombError::IntersectingSpheres`], [`CoulombError::Overflow`].
    pub fn force_coefficient_n_per_v2(&self, distance_m: f64) -> Result<f64, CoulombError> {
        let d = self.spheres.check_distance(distance_m)?;
        let beta = self.beta_unchecked(d).ok_or(CoulombError::NotBilinear)?;
        check_overflow("force coefficient beta (N/V^2)", beta)
    }

    /// Force on the chaser (N, ECI) and the charges, for the ECI positions of the target
    /// and chaser centres (m) and their potentials `V_t`, `V_c` (V). Like signs repel.
    ///
    /// # Errors
    /// [`CoulombError::NonFinite`] for NaN/infinite input,
    /// [`CoulombError::IntersectingSpheres`] for `d < R_t + R_c`,
    /// [`CoulombError::Overflow`] if the force or a charge overflows.
    pub fn force(
        &self,
        target_eci_m: &Vector3<f64>,
        chaser_eci_m: &Vector3<f64>,
        voltage_target_v: f64,
        voltage_chaser_v: f64,
    ) -> Result<CoulombForce, CoulombError> {
        for (name, x) in [
            ("target rx (m)", target_eci_m.x),
            ("target ry (m)", target_eci_m.y),
            ("target rz (m)", target_eci_m.z),
            ("chaser rx (m)", chaser_eci_m.x),
            ("chaser ry (m)", chaser_eci_m.y),
            ("chaser rz (m)", chaser_eci_m.z),
        ] {
            finite(name, x)?;
        }
        let separation = chaser_eci_m - target_eci_m;
        let d = separation.norm();
        let (q_t, q_c) = self.charges_c(d, voltage_target_v, voltage_chaser_v)?;
        // d >= R_t + R_c > 0 here, so the unit vector exists.
        let u = separation / d;
        let magnitude_n = match self.beta_unchecked(d) {
            Some(beta) => beta * voltage_target_v * voltage_chaser_v,
            None => self.spheres.k_c_n_m2_c2 * q_t * q_c / (d * d),
        };
        check_overflow("Coulomb force along u (N)", magnitude_n)?;
        Ok(CoulombForce {
            on_chaser_eci_n: u * magnitude_n,
            charge_target_c: q_t,
            charge_chaser_c: q_c,
            distance_m: d,
        })
    }

    /// The force on the chaser, N, ECI, of [`CoulombInteraction::force`] with the target
    /// at the origin and the chaser at `separation_m` (m, ECI), whose norm the caller has
    /// computed (`distance_m` must be `separation_m.norm()`): the same value and the same
    /// errors, bit for bit, with the checks of the usual case (a finite separation outside
    /// contact, finite potentials, charges and force) made together. The hot path of the
    /// simulation's dynamics, which evaluates the force at every derivative evaluation.
    ///
    /// # Errors
    /// As [`CoulombInteraction::force`].
    #[cfg(feature = "alloc")] // its one caller, the simulation, needs `alloc`
    #[inline]
    pub(crate) fn force_on_chaser_eci_n(
        &self,
        separation_m: &Vector3<f64>,
        distance_m: f64,
        voltage_target_v: f64,
        voltage_chaser_v: f64,
    ) -> Result<Vector3<f64>, CoulombError> {
        // `force` takes `chaser - target = separation_m - 0`, which is `separation_m` to
        // the bit, and its norm.
        let d = distance_m;
        let in_range = separation_m.x.is_finite()
            && separation_m.y.is_finite()
            && separation_m.z.is_finite()
            && d.is_finite()
            && d >= self.spheres.contact_distance_m()
            && voltage_target_v.is_finite()
            && voltage_chaser_v.is_finite();
        if in_range {
            let (q_t, q_c) = self.charges_unchecked(d, voltage_target_v, voltage_chaser_v);
            let magnitude_n = match self.beta_unchecked(d) {
                Some(beta) => beta * voltage_target_v * voltage_chaser_v,
                None => self.spheres.k_c_n_m2_c2 * q_t * q_c / (d * d),
            };
            if q_t.is_finite() && q_c.is_finite() && magnitude_n.is_finite() {
                return Ok(separation_m / d * magnitude_n);
            }
        }
        // A check fails: `force` names it.
        self.force(
            &Vector3::zeros(),
            separation_m,
            voltage_target_v,
            voltage_chaser_v,
        )
        .map(|f| f.on_chaser_eci_n)
    }

    /// Charges for a checked distance and potentials; may overflow only for absurd input.
    #[inline]
    fn charges_unchecked(&self, d: f64, v_t: f64, v_c: f64) -> (f64, f64) {
        let SpherePair {
            radius_target_m: r_t,
            radius_chaser_m: r_c,
            k_c_n_m2_c2: k,
        } = self.spheres;
        match self.model {
            CoulombModel::PointCharge => (r_t * v_t / k, r_c * v_c / k),
            CoulombModel::DebyeShielded { debye_length_m } => (
                r_t * v_t / k * (1.0 + r_t / debye_length_m),
                r_c * v_c / k * (1.0 + r_c / debye_length_m),
            ),
            CoulombModel::TwoSphere => {
                // Inverse of k [[1/R_t, 1/d], [1/d, 1/R_c]] times R_t R_c d^2:
                // q_t = R_t d (d V_t - R_c V_c) / (k (d^2 - R_t R_c)), and symmetrically.
                // d >= R_t + R_c makes d^2 - R_t R_c > 0.
                let den = k * (d * d - r_t * r_c);
                (
                    r_t * d * (d * v_t - r_c * v_c) / den,
                    r_c * d * (d * v_c - r_t * v_t) / den,
                )
            }
        }
    }

    /// `beta(d)` for the bilinear models, `None` for the two-sphere model.
    #[inline]
    fn beta_unchecked(&self, d: f64) -> Option<f64> {
        let SpherePair {
            radius_target_m: r_t,
            radius_chaser_m: r_c,
            k_c_n_m2_c2: k,
        } = self.spheres;
        let point = r_t * r_c / (k * d * d);
        match self.model {
            CoulombModel::PointCharge => Some(point),
            CoulombModel::DebyeShielded { debye_length_m } => {
                let x = d / debye_length_m;
                if x > DEBYE_CUTOFF {
                    return Some(0.0);
                }
                let capacitance_gain = (1.0 + r_t / debye_length_m) * (1.0 + r_c / debye_length_m);
                Some(point * capacitance_gain * math::exp(-x) * (1.0 + x))
            }
            CoulombModel::TwoSphere => None,
        }
    }
}

fn check_overflow(name: &'static str, value: f64) -> Result<f64, CoulombError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CoulombError::Overflow { name, value })
    }
}
