//! `[orbit]`: the target's initial orbit, from `[orbit.classical]` (angles in degrees,
//! lengths in m) or `[orbit.mee]`, as modified equinoctial elements (`p` in m, `L` in rad),
//! and its ECI state (m, m/s) under the truth gravitational parameter `mu_m3_s2`
//! (m^3/s^2).

use core::f64::consts::PI;

use super::builder::Builder;
use crate::orbit::{CartesianState, ClassicalElements, Mee, OrbitError};
use crate::scenario::ScenarioError;
use crate::scenario::spec::OrbitSpec;

/// Degrees to radians.
fn deg(x: f64) -> f64 {
    x * PI / 180.0
}

impl Builder<'_, OrbitSpec> {
    /// The target's initial MEE: from `[orbit.classical]` (the demo's elements when
    /// neither table is given) or `[orbit.mee]`, not both.
    pub(super) fn target_mee(&self) -> Result<Mee, ScenarioError> {
        match (&self.spec.classical, &self.spec.mee) {
            (Some(_), Some(_)) => Err(self.conflict(
                "mee",
                "give either [orbit.classical] or [orbit.mee], not both",
            )),
            (classical, None) => {
                let c = classical.unwrap_or_default();
                let table = Builder::new(&c, "orbit.classical");
                let key = |e: &OrbitError| match e {
                    OrbitError::NonPositiveSemiMajorAxis { .. } => "a_m",
                    OrbitError::NotClosed { .. } => "e",
                    OrbitError::InclinationOutOfRange { .. } => "inclination_deg",
                    _ => "a_m",
                };
                ClassicalElements::try_new(
                    c.a_m,
                    c.e,
                    deg(c.inclination_deg),
                    deg(c.raan_deg),
                    deg(c.argp_deg),
                    deg(c.true_anomaly_deg),
                )
                .and_then(|coe| Mee::from_classical(&coe))
                .map_err(|e| table.out_of_range(key(&e), e))
            }
            (None, Some(m)) => {
                let table = Builder::new(m, "orbit.mee");
                let key = |e: &OrbitError| match e {
                    OrbitError::NonPositiveSemiLatusRectum { .. } => "p_m",
                    OrbitError::NotClosed { .. } => {
                        if m.f.abs() >= m.g.abs() {
                            "f"
                        } else {
                            "g"
                        }
                    }
                    _ => "p_m",
                };
                Mee::try_new(m.p_m, m.f, m.g, m.h, m.k, deg(m.l_deg))
                    .map_err(|e| table.out_of_range(key(&e), e))
            }
        }
    }

    /// The ECI state of the orbit `mee` under the truth `mu`: a refusal is the orbit's.
    pub(super) fn state(&self, mee: &Mee) -> Result<CartesianState, ScenarioError> {
        mee.to_cartesian(self.spec.mu_m3_s2)
            .map_err(|e| self.whole(crate::Error::from(e)))
    }
}
