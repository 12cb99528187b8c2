//! Bipolar electrospray thrusters, the charge-control gun and the chaser's charge balance
//! (paper eqs 28-29 and 64-69, docs/model.md sections 4 and 10).
//!
//! One emitter of polarity `kappa` (+1 positive ions, -1 negative ions) at current `I`
//! on a craft at potential `V_c`:
//! - effective accelerating voltage `V_eff = V_th + kappa V_c` (a positively charged craft
//!   speeds positive ions up and slows negative ones);
//! - thrust `F = I sqrt(2 V_eff / (q/m))` (eq 29 is the `kappa = +1` case; the draft's eq 65
//!   is garbled, `psi = 2/(q/m)` as in eq 69); for `V_eff <= 0` the beam cannot escape and
//!   the thrust is zero ([`EmitterOutput::cut_off`]);
//! - propellant flow `m_dot = I / (q/m)`;
//! - emitted current `kappa I` (positive charge leaving the craft).
//!
//! Charge balance of the chaser (sign convention used throughout): `I_net` is the net
//! positive charge per second *leaving* the craft, `I_net = sum_j kappa_j I_j + s_g I_g`
//! with `s_g = -1` for an electron gun (electrons leaving = positive charge gained) and
//! `+1` for an ion gun, and `I_env` is the net positive current *collected* from the
//! environment. Then `dQ_c/dt = -I_net + I_env` ([`charge_rate_a`]), and the potential is
//! held when `sum_j (I_j+ - I_j-) + s_g I_g = I_env` ([`charge_balance_residual_a`] = 0),
//! which is docs/model.md section 10's constraint.
//!
//! The craft's self-capacitance is `C = R / k_c` ([`crate::coulomb::self_capacitance_f`],
//! ~111 pF for 1 m), so thruster currents move its potential in milliseconds
//! ([`potential_settling_time_s`]).

use nalgebra::{Unit, Vector3};

use crate::check::{NonFinite, Num, finite};
use crate::math;
use crate::param::{DefaultKind::Value, Range};

/// Errors of the thruster, gun and charge-balance models. Each names the value with its
/// unit and the allowed range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ThrusterError {
    /// An input was NaN or infinite.
    #[error(transparent)]
    NonFinite(#[from] NonFinite),
    /// A direction that must be a unit vector was not (within 1e-9).
    #[error("thruster direction |d| = {norm} must be 1 within 1e-9", norm = Num(*norm))]
    DirectionNotUnit {
        /// Norm of the vector given, dimensionless.
        norm: f64,
    },
    /// A maximum current was zero or negative.
    #[error(
        "maximum current {name} = {current_max_a} A must be > 0",
        current_max_a = Num(*current_max_a)
    )]
    NonPositiveMaxCurrent {
        /// Which limit (`I_max` or `I_g,max`).
        name: &'static str,
        /// The limit given, A.
        current_max_a: f64,
    },
    /// The extraction (beam) voltage was zero or negative.
    #[error("extraction voltage V_th = {v_th_v} V must be > 0", v_th_v = Num(*v_th_v))]
    NonPositiveExtractionVoltage {
        /// The voltage given, V.
        v_th_v: f64,
    },
    /// The propellant's specific charge was zero or negative.
    #[error(
        "specific charge q/m = {q_over_m_c_per_kg} C/kg must be > 0",
        q_over_m_c_per_kg = Num(*q_over_m_c_per_kg)
    )]
    NonPositiveSpecificCharge {
        /// The value given, C/kg.
        q_over_m_c_per_kg: f64,
    },
    /// The gun's beam energy was zero or negative.
    #[error(
        "gun beam energy E_g = {beam_energy_ev} eV must be > 0",
        beam_energy_ev = Num(*beam_energy_ev)
    )]
    NonPositiveBeamEnergy {
        /// The energy given, eV per unit charge.
        beam_energy_ev: f64,
    },
    /// A commanded current was outside `[0, I_max]`.
    #[error(
        "{name} = {current_a} A must lie in [0, {current_max_a}] A",
        current_a = Num(*current_a), current_max_a = Num(*current_max_a)
    )]
    CurrentOutOfRange {
        /// Which current.
        name: &'static str,
        /// The current given, A.
        current_a: f64,
        /// The allowed maximum, A.
        current_max_a: f64,
    },
    /// A current that must be positive (to make thrust, or to charge the craft) was zero.
    #[error("{name} = {current_a} A must be > 0", current_a = Num(*current_a))]
    NonPositiveCurrent {
        /// Which current.
        name: &'static str,
        /// The current given, A.
        current_a: f64,
    },
    /// A desired thrust was zero or negative (zero thrust needs no particular voltage).
    #[error("desired thrust F = {thrust_n} N must be > 0", thrust_n = Num(*thrust_n))]
    NonPositiveThrust {
        /// The thrust given, N.
        thrust_n: f64,
    },
    /// A craft-voltage limit was zero or negative.
    #[error(
        "chaser voltage limit V_c,max = {v_c_max_v} V must be > 0",
        v_c_max_v = Num(*v_c_max_v)
    )]
    NonPositiveVoltageLimit {
        /// The limit given, V.
        v_c_max_v: f64,
    },
    /// The craft voltage needed for a thrust lies outside the allowed range.
    #[error(
        "chaser voltage V_c = {v_c_v} V needed for this thrust must lie in [-{v_c_max_v}, {v_c_max_v}] V",
        v_c_v = Num(*v_c_v), v_c_max_v = Num(*v_c_max_v)
    )]
    VoltageOutOfRange {
        /// The voltage that would be needed, V.
        v_c_v: f64,
        /// The limit, V.
        v_c_max_v: f64,
    },
    /// A capacitance was zero or negative.
    #[error("capacitance C = {capacitance_f} F must be > 0", capacitance_f = Num(*capacitance_f))]
    NonPositiveCapacitance {
        /// The capacitance given, F.
        capacitance_f: f64,
    },
}

/// Which ions an emitter sends out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Polarity {
    /// Positive ions, `kappa = +1`.
    Positive,
    /// Negative ions, `kappa = -1`.
    Negative,
}

impl Polarity {
    /// `kappa`: +1 for positive ions, -1 for negative ions (dimensionless).
    #[must_use]
    pub fn kappa(self) -> f64 {
        match self {
            Self::Positive => 1.0,
            Self::Negative => -1.0,
        }
    }
}

/// What one emitter does at a given current and craft potential.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EmitterOutput {
    /// Thrust magnitude, N (zero when cut off).
    pub thrust_n: f64,
    /// Force on the chaser, N, chaser body frame: `thrust_n` along the emitter's direction.
    pub force_body_n: Vector3<f64>,
    /// Effective accelerating voltage `V_eff = V_th + kappa V_c`, V (may be <= 0).
    pub v_eff_v: f64,
    /// Propellant mass leaving the craft, kg/s: `I / (q/m)`, zero when cut off.
    pub mass_flow_kg_s: f64,
    /// Signed current leaving the craft, `kappa I`, A (positive = positive charge
    /// leaving); zero when cut off.
    pub emitted_current_a: f64,
    /// `true` when `V_eff <= 0`: the beam cannot escape the craft's potential, so it
    /// returns to the craft and carries away no momentum, mass or charge.
    pub cut_off: bool,
}

/// One electrospray emitter, validated by [`Electrospray::try_new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Electrospray {
    direction_body: Unit<Vector3<f64>>,
    current_max_a: f64,
    v_th_v: f64,
    q_over_m_c_per_kg: f64,
}

impl Electrospray {
    /// A placeholder (not a valid emitter: every field zero, the direction `+x`), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        direction_body: Unit::new_unchecked(Vector3::new(1.0, 0.0, 0.0)),
        current_max_a: 0.0,
        v_th_v: 0.0,
        q_over_m_c_per_kg: 0.0,
    };

    /// An emitter pushing the chaser along `direction_body` (chaser body frame, unit norm
    /// within [`math::UNIT_NORM_TOLERANCE`], then normalised; the beam leaves along the
    /// opposite direction), with maximum current `I_max` (A), extraction voltage `V_th`
    /// (V) and propellant specific charge `q/m` (C/kg), all finite and > 0.
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`], [`ThrusterError::DirectionNotUnit`],
    /// [`ThrusterError::NonPositiveMaxCurrent`],
    /// [`ThrusterError::NonPositiveExtractionVoltage`],
    /// [`ThrusterError::NonPositiveSpecificCharge`].
    pub fn try_new(
        direction_body: Vector3<f64>,
        current_max_a: f64,
        v_th_v: f64,
        q_over_m_c_per_kg: f64,
    ) -> Result<Self, ThrusterError> {
        let direction_body = math::unit_direction(&direction_body)
            .map_err(|norm| ThrusterError::DirectionNotUnit { norm })?;
        finite("I_max (A)", current_max_a)?;
        finite("V_th (V)", v_th_v)?;
        finite("q/m (C/kg)", q_over_m_c_per_kg)?;
        if current_max_a <= 0.0 {
            return Err(ThrusterError::NonPositiveMaxCurrent {
                name: "I_max",
                current_max_a,
            });
        }
        if v_th_v <= 0.0 {
            return Err(ThrusterError::NonPositiveExtractionVoltage { v_th_v });
        }
        if q_over_m_c_per_kg <= 0.0 {
            return Err(ThrusterError::NonPositiveSpecificCharge { q_over_m_c_per_kg });
        }
        Ok(Self {
            direction_body,
            current_max_a,
            v_th_v,
            q_over_m_c_per_kg,
        })
    }

    /// The default layout of docs/model.md section 4: six identical emitters pushing along
    /// +R, -R, +T, -T, +N, -N (body frame aligned with RTN), in that order.
    ///
    /// # Errors
    /// As [`Electrospray::try_new`].
    pub fn six_axis(
        current_max_a: f64,
        v_th_v: f64,
        q_over_m_c_per_kg: f64,
    ) -> Result<[Self; 6], ThrusterError> {
        let one = |d: Vector3<f64>| Self::try_new(d, current_max_a, v_th_v, q_over_m_c_per_kg);
        Ok([
            one(Vector3::x())?,
            one(-Vector3::x())?,
            one(Vector3::y())?,
            one(-Vector3::y())?,
            one(Vector3::z())?,
            one(-Vector3::z())?,
        ])
    }

    /// Direction of the force on the chaser, unit vector, chaser body frame.
    #[must_use]
    pub fn direction_body(&self) -> Vector3<f64> {
        self.direction_body.into_inner()
    }

    /// Maximum current `I_max`, A.
    #[must_use]
    pub fn current_max_a(&self) -> f64 {
        self.current_max_a
    }

    /// Extraction voltage `V_th`, V.
    #[must_use]
    pub fn v_th_v(&self) -> f64 {
        self.v_th_v
    }

    /// Propellant specific charge `q/m`, C/kg.
    #[must_use]
    pub fn q_over_m_c_per_kg(&self) -> f64 {
        self.q_over_m_c_per_kg
    }

    /// Checks `0 <= I <= I_max` (A).
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`], [`ThrusterError::CurrentOutOfRange`].
    pub fn check_current(&self, current_a: f64) -> Result<f64, ThrusterError> {
        check_current_range("emitter current I", current_a, self.current_max_a)
    }

    /// Effective accelerating voltage `V_eff = V_th + kappa V_c`, V, for craft potential
    /// `V_c` (V).
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`] for NaN/infinite `V_c`.
    pub fn effective_voltage_v(
        &self,
        polarity: Polarity,
        v_c_v: f64,
    ) -> Result<f64, ThrusterError> {
        Ok(self.v_th_v + polarity.kappa() * finite("chaser potential V_c (V)", v_c_v)?)
    }

    /// Thrust per unit current, `c(V_c) = sqrt(2 V_eff / (q/m))`, N/A (docs/model.md section
    /// 10: `c+-(V_c) = sqrt(2 (V_th +- V_c)/(q/m))`); zero when `V_eff <= 0`.
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`] for NaN/infinite `V_c`.
    pub fn thrust_coefficient_n_per_a(
        &self,
        polarity: Polarity,
        v_c_v: f64,
    ) -> Result<f64, ThrusterError> {
        let v_eff = self.effective_voltage_v(polarity, v_c_v)?;
        Ok(self.coefficient_from_v_eff(v_eff))
    }

    /// Propellant flow `m_dot = I / (q/m)`, kg/s, at current `I` (A) of an escaping beam.
    ///
    /// # Errors
    /// As [`Electrospray::check_current`].
    pub fn mass_flow_kg_s(&self, current_a: f64) -> Result<f64, ThrusterError> {
        Ok(self.check_current(current_a)? / self.q_over_m_c_per_kg)
    }

    /// Thrust, flow and emitted current at current `I` (A, `0 <= I <= I_max`) with the
    /// given polarity on a craft at potential `V_c` (V).
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`], [`ThrusterError::CurrentOutOfRange`].
    pub fn output(
        &self,
        polarity: Polarity,
        current_a: f64,
        v_c_v: f64,
    ) -> Result<EmitterOutput, ThrusterError> {
        let current_a = self.check_current(current_a)?;
        let v_eff_v = self.effective_voltage_v(polarity, v_c_v)?;
        let cut_off = v_eff_v <= 0.0;
        let escaping_a = if cut_off { 0.0 } else { current_a };
        let thrust_n = escaping_a * self.coefficient_from_v_eff(v_eff_v);
        Ok(EmitterOutput {
            thrust_n,
            force_body_n: self.direction_body.into_inner() * thrust_n,
            v_eff_v,
            mass_flow_kg_s: escaping_a / self.q_over_m_c_per_kg,
            emitted_current_a: polarity.kappa() * escaping_a,
            cut_off,
        })
    }

    /// Inverse of eq 29: the craft potential `V_c` (V) at which current `I` (A,
    /// `0 < I <= I_max`) of the given polarity gives thrust `F` (N, > 0):
    /// `V_c = kappa ((q/m) F^2 / (2 I^2) - V_th)`, required to lie within
    /// `[-V_c,max, V_c,max]` (V, > 0).
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`], [`ThrusterError::NonPositiveThrust`],
    /// [`ThrusterError::NonPositiveCurrent`], [`ThrusterError::CurrentOutOfRange`],
    /// [`ThrusterError::NonPositiveVoltageLimit`], [`ThrusterError::VoltageOutOfRange`].
    pub fn chaser_voltage_for_thrust_v(
        &self,
        thrust_n: f64,
        current_a: f64,
        polarity: Polarity,
        v_c_max_v: f64,
    ) -> Result<f64, ThrusterError> {
        finite("desired thrust F (N)", thrust_n)?;
        finite("V_c,max (V)", v_c_max_v)?;
        if thrust_n <= 0.0 {
            return Err(ThrusterError::NonPositiveThrust { thrust_n });
        }
        if v_c_max_v <= 0.0 {
            return Err(ThrusterError::NonPositiveVoltageLimit { v_c_max_v });
        }
        let current_a = self.check_current(current_a)?;
        if current_a == 0.0 {
            return Err(ThrusterError::NonPositiveCurrent {
                name: "emitter current I",
                current_a,
            });
        }
        let per_amp = thrust_n / current_a;
        let v_eff_v = self.q_over_m_c_per_kg * per_amp * per_amp / 2.0;
        let v_c_v = polarity.kappa() * (v_eff_v - self.v_th_v);
        // Also catches an overflowing v_c_v (inf > limit).
        if v_c_v.abs() <= v_c_max_v {
            Ok(v_c_v)
        } else {
            Err(ThrusterError::VoltageOutOfRange { v_c_v, v_c_max_v })
        }
    }

    fn coefficient_from_v_eff(&self, v_eff_v: f64) -> f64 {
        if v_eff_v > 0.0 {
            math::sqrt(2.0 * v_eff_v / self.q_over_m_c_per_kg)
        } else {
            0.0
        }
    }
}

fn check_current_range(
    name: &'static str,
    current_a: f64,
    current_max_a: f64,
) -> Result<f64, ThrusterError> {
    finite(name, current_a)?;
    if (0.0..=current_max_a).contains(&current_a) {
        Ok(current_a)
    } else {
        Err(ThrusterError::CurrentOutOfRange {
            name,
            current_a,
            current_max_a,
        })
    }
}

/// Net current leaving the craft from a set of emitters, `I_net = sum_j kappa_j I_j`, A
/// (positive = positive charge leaving). Each current must be finite and >= 0; pass zero
/// for an emitter that is cut off (its beam returns to the craft).
///
/// # Errors
/// [`ThrusterError::NonFinite`], [`ThrusterError::CurrentOutOfRange`] for a negative current.
pub fn net_emitted_current_a(currents: &[(Polarity, f64)]) -> Result<f64, ThrusterError> {
    currents
        .iter()
        .try_fold(0.0, |sum, &(polarity, current_a)| {
            let current_a = check_current_range("emitter current I", current_a, f64::INFINITY)?;
            Ok(sum + polarity.kappa() * current_a)
        })
}

/// What a charge-control gun emits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum GunKind {
    /// Electrons, `s_g = -1`: emitting them raises the craft's charge.
    Electron,
    /// Positive ions, `s_g = +1`: emitting them lowers the craft's charge.
    Ion,
}

impl GunKind {
    /// `s_g`, the sign of the emitted particles' charge: -1 electron, +1 ion.
    #[must_use]
    pub fn sign(self) -> f64 {
        match self {
            Self::Electron => -1.0,
            Self::Ion => 1.0,
        }
    }
}

/// A charge-control emitter (electron or ion gun, docs/model.md section 4), validated by
/// [`ChargeGun::try_new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargeGun {
    kind: GunKind,
    beam_energy_ev: f64,
    current_max_a: f64,
}

impl ChargeGun {
    /// A gun of the given kind with beam energy `E_g` (eV per unit charge, i.e. the beam's
    /// accelerating voltage in V) and maximum current `I_g,max` (A), both finite and > 0.
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`], [`ThrusterError::NonPositiveBeamEnergy`],
    /// [`ThrusterError::NonPositiveMaxCurrent`].
    pub fn try_new(
        kind: GunKind,
        beam_energy_ev: f64,
        current_max_a: f64,
    ) -> Result<Self, ThrusterError> {
        finite("E_g (eV)", beam_energy_ev)?;
        finite("I_g,max (A)", current_max_a)?;
        if beam_energy_ev <= 0.0 {
            return Err(ThrusterError::NonPositiveBeamEnergy { beam_energy_ev });
        }
        if current_max_a <= 0.0 {
            return Err(ThrusterError::NonPositiveMaxCurrent {
                name: "I_g,max",
                current_max_a,
            });
        }
        Ok(Self {
            kind,
            beam_energy_ev,
            current_max_a,
        })
    }

    /// Electron or ion gun.
    #[must_use]
    pub fn kind(&self) -> GunKind {
        self.kind
    }

    /// Beam energy `E_g`, eV per unit charge.
    #[must_use]
    pub fn beam_energy_ev(&self) -> f64 {
        self.beam_energy_ev
    }

    /// Maximum current `I_g,max`, A.
    #[must_use]
    pub fn current_max_a(&self) -> f64 {
        self.current_max_a
    }

    /// Whether the beam escapes a craft at potential `V_c` (V, relative to the plasma).
    /// A particle of charge `s_g e` leaving the craft must climb the potential energy
    /// `-s_g e V_c` to reach the plasma, so it escapes iff `E_g > -s_g V_c` (volts):
    /// - electron gun (`s_g = -1`): electrons leaving a craft at `+V_c` must climb `V_c`,
    ///   so they escape iff `V_c < E_g` (always, for a negative craft);
    /// - ion gun (`s_g = +1`): positive ions must climb `-V_c`, so they escape iff
    ///   `-V_c < E_g` (always, for a positive craft).
    ///
    /// At exactly `V_c = +-E_g` the beam stalls: no escape. NaN potential: no escape.
    #[must_use]
    pub fn can_emit(&self, craft_potential_v: f64) -> bool {
        -self.kind.sign() * craft_potential_v < self.beam_energy_ev
    }

    /// The current (A, >= 0) that actually leaves the craft when the gun runs at
    /// `current_a` (`0 <= I_g <= I_g,max`) on a craft at potential `V_c` (V): `current_a`
    /// if the beam escapes ([`ChargeGun::can_emit`]), else zero. This is the `I_g` of the
    /// charge balance.
    ///
    /// # Errors
    /// [`ThrusterError::NonFinite`], [`ThrusterError::CurrentOutOfRange`].
    pub fn escaping_current_a(
        &self,
        current_a: f64,
        craft_potential_v: f64,
    ) -> Result<f64, ThrusterError> {
        let current_a = check_current_range("gun current I_g", current_a, self.current_max_a)?;
        finite("craft potential V_c (V)", craft_potential_v)?;
        Ok(if self.can_emit(craft_potential_v) {
            current_a
        } else {
            0.0
        })
    }
}

/// Residual of the charge balance (docs/model.md section 10), A:
/// `sum_j (I_j+ - I_j-) + s_g I_g - I_env`, with `i_net_thrusters_a = sum_j (I_j+ - I_j-)`
/// (from [`net_emitted_current_a`]), `gun_current_a = I_g >= 0` (escaping, from
/// [`ChargeGun::escaping_current_a`]) and `i_env_a` the net positive current collected from
/// the environment. Zero when the potential is held; it equals `-dQ_c/dt`. With an electron
/// gun (`s_g = -1`) a zero residual means `sum_j (I_j+ - I_j-) = I_env + I_g`: the
/// thrusters must shed the positive charge the gun and the environment bring in.
///
/// # Errors
/// [`ThrusterError::NonFinite`], [`ThrusterError::CurrentOutOfRange`] for `I_g < 0`.
pub fn charge_balance_residual_a(
    i_net_thrusters_a: f64,
    gun_current_a: f64,
    gun_kind: GunKind,
    i_env_a: f64,
) -> Result<f64, ThrusterError> {
    finite("thruster net current (A)", i_net_thrusters_a)?;
    finite("environment current I_env (A)", i_env_a)?;
    let gun_current_a = check_current_range("gun current I_g", gun_current_a, f64::INFINITY)?;
    Ok(i_net_thrusters_a + gun_kind.sign() * gun_current_a - i_env_a)
}

/// Rate of change of the chaser's charge, `dQ_c/dt = -I_net + I_env`, A (C/s), where
/// `I_net = i_net_thrusters_a + s_g I_g` is everything leaving the craft (an electron gun
/// emitting `I_g` counts as `-I_g`: it raises the charge). Equals
/// `-`[`charge_balance_residual_a`]; arguments as there.
///
/// # Errors
/// As [`charge_balance_residual_a`].
pub fn charge_rate_a(
    i_net_thrusters_a: f64,
    gun_current_a: f64,
    gun_kind: GunKind,
    i_env_a: f64,
) -> Result<f64, ThrusterError> {
    Ok(-charge_balance_residual_a(
        i_net_thrusters_a,
        gun_current_a,
        gun_kind,
        i_env_a,
    )?)
}

/// Time to move a craft of capacitance `C` (F, > 0) through a potential change `Delta V`
/// (V) with a net charging current `I` (A, > 0): `tau = C |Delta V| / I`, s.
/// (1 m sphere, `C` = 111 pF, 20 kV at 0.1 mA: 22 ms.)
///
/// # Errors
/// [`ThrusterError::NonFinite`], [`ThrusterError::NonPositiveCapacitance`],
/// [`ThrusterError::NonPositiveCurrent`].
pub fn potential_settling_time_s(
    capacitance_f: f64,
    delta_v_v: f64,
    current_a: f64,
) -> Result<f64, ThrusterError> {
    finite("capacitance C (F)", capacitance_f)?;
    finite("potential change Delta V (V)", delta_v_v)?;
    finite("charging current I (A)", current_a)?;
    if capacitance_f <= 0.0 {
        return Err(ThrusterError::NonPositiveCapacitance { capacitance_f });
    }
    if current_a <= 0.0 {
        return Err(ThrusterError::NonPositiveCurrent {
            name: "charging current I",
            current_a,
        });
    }
    Ok(capacitance_f * delta_v_v.abs() / current_a)
}

/// The chaser's charge-control gun.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum GunChoice {
    /// No gun: the thrusters alone balance the charge, and `|V_c| <= min V_th`.
    None,
    /// An electron gun (emitting raises the craft's charge).
    #[default]
    Electron,
    /// An ion gun (emitting lowers the craft's charge).
    Ion,
}

/// Default beam energy of the charge-control gun, eV (the demo's, docs/model.md section 12).
pub const DEFAULT_GUN_BEAM_ENERGY_EV: f64 = 30e3;
/// Default maximum current of the charge-control gun, A (the demo's).
pub const DEFAULT_GUN_CURRENT_MAX_A: f64 = 3e-3;

crate::param::settings! {
    /// The chaser's charge-control gun (docs/model.md section 4).
    #[derive(Copy)]
    pub struct GunSettings {
        /// The chaser's charge-control gun (electrons raise the craft's charge, ions lower it).
        kind: GunChoice = GunChoice::Electron; "-", Range::choice("\"electron\", \"ion\" or \"none\""), Value,
        /// Beam energy `E_g` (the beam's accelerating voltage): the gun cannot emit against a potential beyond it.
        beam_energy_ev: f64 = DEFAULT_GUN_BEAM_ENERGY_EV; "eV", Range::POSITIVE, Value,
        /// Maximum gun current `I_g,max`.
        current_max_a: f64 = DEFAULT_GUN_CURRENT_MAX_A; "A", Range::POSITIVE, Value,
    }
}

crate::param::choice!(GunChoice);

impl GunSettings {
    /// The gun these settings describe (`None` for `kind = "none"`).
    ///
    /// # Errors
    /// As [`ChargeGun::try_new`] (a beam energy or maximum current out of range).
    pub fn gun(&self) -> Result<Option<ChargeGun>, ThrusterError> {
        let kind = match self.kind {
            GunChoice::None => return Ok(None),
            GunChoice::Electron => GunKind::Electron,
            GunChoice::Ion => GunKind::Ion,
        };
        ChargeGun::try_new(kind, self.beam_energy_ev, self.current_max_a).map(Some)
    }
}
