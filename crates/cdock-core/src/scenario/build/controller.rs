//! `[controller]`: the control law and its gains, `[controller.ptsmc]` (the
//! predefined-time sliding mode controller, docs/model.md sections 7 to 9: times in s, the
//! length scale in m) or `[controller.lyapunov]` (gains in 1/s, `mu` in m^3/s^2), with the
//! actuator limit; for the PTSMC the pre-flight check of its closed-form demand at
//! `t = 0` (m/s^2) against the authority (docs/model.md section 9).

use nalgebra::{Vector3, Vector6};

use super::builder::Builder;
use crate::check::Num;
use crate::control::{
    ActuatorLimit, AnyController, ControlError, Lyapunov, LyapunovParams, PhiParams, Ptsmc,
    Reference,
};
use crate::scenario::spec::{
    ControllerKind, ControllerSpec, GeometrySpec, LYAPUNOV_DEFAULT_TIME_CONSTANT_S, LyapunovSpec,
    PtsmcSpec,
};
use crate::scenario::{ErrorKind, ScenarioError};

/// The closed-form demand at `t = 0` against the actuator authority (docs/model.md section 9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuthorityCheck {
    /// `gamma + (L/(tau T2)) |Phi_2(z0)|` for the initial scaled error, m/s^2 (the drift
    /// compensation, zero at rest on V-bar, is not included).
    pub initial_demand_mps2: f64,
    /// Smallest per-axis authority at the initial mass, m/s^2 (`None`: no limit).
    pub authority_mps2: Option<f64>,
    /// Whether the demand exceeds the authority (the run will saturate at the start).
    pub exceeded: bool,
}

/// Where the controller starts: the chaser's offset from the target, m, target LVLH,
/// and its initial mass `m_0`, kg.
#[derive(Debug, Clone, Copy)]
pub(super) struct Start<'s> {
    /// The chaser's initial offset, m, target LVLH (`chaser.offset_lvlh_m`).
    pub offset: Vector3<f64>,
    /// The chaser's initial mass, kg.
    pub mass_kg: f64,
    /// `[geometry]`, whose lengths place the docking point.
    pub geometry: &'s GeometrySpec,
}

impl Builder<'_, ControllerSpec> {
    /// `[controller.ptsmc]`.
    pub(super) fn ptsmc(&self) -> Builder<'_, PtsmcSpec> {
        Builder::new(&self.spec.ptsmc, "controller.ptsmc")
    }

    /// `[controller.lyapunov]`.
    fn lyapunov(&self) -> Builder<'_, LyapunovSpec> {
        Builder::new(&self.spec.lyapunov, "controller.lyapunov")
    }

    /// The controller of `kind`, tracking `reference` from `start` with the actuator
    /// `limit` (the truth `mu`, m^3/s^2, is the default of the laws' own), and its
    /// pre-flight check (PTSMC only). An unused `[controller.lyapunov]` is checked as
    /// the used one is (its ranges at parse, its conflicting keys here), so that a file
    /// that passes still builds when its `kind` changes.
    pub(super) fn controller(
        &self,
        mu: f64,
        reference: &Reference,
        start: &Start<'_>,
        limit: Option<ActuatorLimit>,
    ) -> Result<(AnyController, Option<AuthorityCheck>), ScenarioError> {
        match self.spec.kind {
            ControllerKind::Ptsmc => {
                self.lyapunov().gains()?;
                self.ptsmc()
                    .ptsmc(mu, reference, start, limit)
                    .map(|(c, check)| (AnyController::Ptsmc(c), Some(check)))
            }
            ControllerKind::Lyapunov => self
                .lyapunov()
                .lyapunov(mu, reference, limit)
                .map(|c| (AnyController::Lyapunov(c), None)),
        }
    }
}

impl Builder<'_, PtsmcSpec> {
    /// The PTSMC and its pre-flight check.
    fn ptsmc(
        &self,
        orbit_mu: f64,
        reference: &Reference,
        start: &Start<'_>,
        limit: Option<ActuatorLimit>,
    ) -> Result<(Ptsmc, AuthorityCheck), ScenarioError> {
        let s = self.spec;
        let offset = start.offset;
        // m, q and the radius were checked against their ranges: what is left crosses
        // keys, q <= 1/m.
        let phi = |m: f64, q: f64, qk: &str| {
            PhiParams::try_new(m, q, s.phi_radius)
                .map_err(|e| self.out_of_range(qk, ControlError::from(e)))
        };
        phi(s.m1, s.q1, "q1")?;
        phi(s.m2, s.q2, "q2")?;
        let rho_r0 = reference.at(0.0).position_m;
        let initial_error_m = (offset - rho_r0).norm();
        let dock = reference.geometry().docking_point_m();
        let distance_m = (offset - dock).norm();
        if s.length_scale_m.is_none() && distance_m.is_infinite() {
            return Err(infinite_length_scale(start, dock));
        }
        if s.length_scale_m.is_none() && !(distance_m > 0.0) {
            return Err(ScenarioError::new(
                ErrorKind::OutOfRange,
                "chaser.offset_lvlh_m",
                format!(
                    "the chaser starts at the docking point [{}, {}, {}] m: the default length scale controller.ptsmc.length_scale_m (the initial distance to the docking point) would be 0; start the chaser elsewhere or give length_scale_m",
                    Num(dock.x),
                    Num(dock.y),
                    Num(dock.z)
                ),
            ));
        }
        let params = s.params(distance_m, orbit_mu);
        let ctrl = Ptsmc::try_new(params, *reference, limit).map_err(|e| {
            let key = match e {
                // tau computed from T1 when not given.
                ControlError::BadParameter {
                    name: "time_scale_s",
                    ..
                } if s.time_scale_s.is_none() => "t1_s",
                ControlError::BadParameter { name, .. } => name,
                _ => "",
            };
            if key.is_empty() {
                self.whole(e)
            } else {
                self.out_of_range(key, e)
            }
        })?;
        let xi0 = initial_error_m / params.length_scale_m;
        let a0 = ctrl.initial_demand_mps2(xi0).map_err(|e| {
            let mut err = ScenarioError::out_of_range(self.phi_overflow_key(xi0), e);
            err.message = format!(
                "the demand at t = 0 overflows exp() in Phi at these gains ({}); check t1_s, t2_s, length_scale_m and time_scale_s",
                err.message
            );
            err
        })?;
        let authority = limit.map(|l| l.force_max_n().min() / start.mass_kg);
        let check = AuthorityCheck {
            initial_demand_mps2: a0,
            authority_mps2: authority,
            exceeded: authority.is_some_and(|a| a0 > a),
        };
        Ok((ctrl, check))
    }

    /// The key behind an exp() overflow of a PTSMC `Phi` at the start, for the scaled
    /// initial error `xi0`: `Phi_1` acts on the position error over `L` (1 unless `L` is
    /// given), `Phi_2` on `z = tau sigma` (`tau = m1 q1 T1 / e` unless given).
    pub(super) fn phi_overflow_key(&self, xi0: f64) -> String {
        let s = self.spec;
        let phi1 = crate::math::powf(xi0, s.m1 * s.q1) > crate::control::phi::MAX_EXPONENT;
        self.key(match (s.length_scale_m, s.time_scale_s) {
            (Some(_), _) if phi1 => "length_scale_m",
            (_, Some(_)) => "time_scale_s",
            (Some(_), None) => "length_scale_m",
            (None, None) => "t1_s",
        })
    }
}

/// The default length scale, the initial distance to the docking point `dock` (m,
/// target LVLH), overflows: the key of the largest of the lengths it is derived from
/// (the chaser's offset, or the radii and margin that place the docking point).
fn infinite_length_scale(start: &Start<'_>, dock: Vector3<f64>) -> ScenarioError {
    let g = start.geometry;
    let offset_m = start.offset.norm();
    let lengths = [
        ("chaser.offset_lvlh_m", offset_m),
        ("geometry.margin_m", g.margin_m),
        ("geometry.radius_target_m", g.radius_target_m),
        ("geometry.radius_chaser_m", g.radius_chaser_m),
    ];
    let f = |x: f64| Num(x).to_string();
    let (key, value) = lengths
        .iter()
        .fold(lengths[0], |best, &l| if l.1 > best.1 { l } else { best });
    ScenarioError::new(
        ErrorKind::OutOfRange,
        key,
        format!(
            "the default controller.ptsmc.length_scale_m, the initial distance to the docking point [{}, {}, {}] m, would be inf m (derived from {key} = {} m): it must be finite; give smaller lengths or controller.ptsmc.length_scale_m",
            f(dock.x),
            f(dock.y),
            f(dock.z),
            f(value)
        ),
    )
}

impl Builder<'_, LyapunovSpec> {
    /// The gains `P^-1`, 1/s, from `time_constant_s` or `gains_per_s`, not both, and the
    /// key they came from.
    fn gains(&self) -> Result<(Vector6<f64>, &'static str), ScenarioError> {
        let s = self.spec;
        Ok(match (s.time_constant_s, s.gains_per_s) {
            (Some(_), Some(_)) => {
                return Err(self.conflict(
                    "gains_per_s",
                    "give either time_constant_s or gains_per_s, not both",
                ));
            }
            (None, Some(g)) => (Vector6::from(g), "gains_per_s"),
            // Checked against its range (> 0), or the positive default.
            (t, None) => (
                Vector6::repeat(1.0 / t.unwrap_or(LYAPUNOV_DEFAULT_TIME_CONSTANT_S)),
                "time_constant_s",
            ),
        })
    }

    /// The Lyapunov law with [`Self::gains`].
    fn lyapunov(
        &self,
        orbit_mu: f64,
        reference: &Reference,
        limit: Option<ActuatorLimit>,
    ) -> Result<Lyapunov, ScenarioError> {
        let s = self.spec;
        let (gains, key) = self.gains()?;
        let params = LyapunovParams {
            gain_inv_s: gains,
            mu_m3_s2: s.mu_m3_s2.unwrap_or(orbit_mu),
        };
        // The gains and mu were checked against their ranges (> 0).
        Lyapunov::try_new(params, *reference, limit).map_err(|e| self.out_of_range(key, e))
    }
}
