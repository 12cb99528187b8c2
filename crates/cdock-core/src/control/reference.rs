//! Reference trajectory `rho_r(t)` in the target LVLH frame, carrying the docking geometry
//! (docs/model.md section 9, last item; section 11).
//!
//! The docking point lies on a docking axis (a unit vector in target LVLH) at distance
//! `R_t + R_c + margin` from the target's centre. The reference either sits there from the
//! start ([`Approach::Hold`]) or glides to it from a start point along a minimum-jerk
//! (quintic) profile with zero rate and acceleration at both ends ([`Approach::Glide`]).

use nalgebra::Vector3;

use crate::check::Num;

/// Errors of the docking geometry and reference profile.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ReferenceError {
    /// A length must be finite and > 0 (radii) or >= 0 (margin).
    #[error("{name} = {value} m must be finite and {bound}", value = Num(*value))]
    BadLength {
        /// Quantity.
        name: &'static str,
        /// The value given, m.
        value: f64,
        /// The allowed range, in words.
        bound: &'static str,
    },
    /// The docking axis must be a finite, non-zero vector.
    #[error(
        "docking axis ({x}, {y}, {z}) (target LVLH) must be finite and non-zero",
        x = Num(*x), y = Num(*y), z = Num(*z)
    )]
    BadAxis {
        /// Radial component.
        x: f64,
        /// Transverse component.
        y: f64,
        /// Normal component.
        z: f64,
    },
    /// The glide duration must be finite and > 0.
    #[error("glide duration {duration_s} s must be finite and > 0", duration_s = Num(*duration_s))]
    BadDuration {
        /// The value given, s.
        duration_s: f64,
    },
    /// A glide start point must be finite.
    #[error("glide start point must be finite (target LVLH, m)")]
    BadStart,
}

/// Where the chaser docks: sphere radii, stand-off margin and docking axis.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DockingGeometry {
    radius_target_m: f64,
    radius_chaser_m: f64,
    margin_m: f64,
    axis_lvlh: Vector3<f64>,
}

impl DockingGeometry {
    /// A placeholder (not a valid geometry: every field zero), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        radius_target_m: 0.0,
        radius_chaser_m: 0.0,
        margin_m: 0.0,
        axis_lvlh: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Geometry with target and chaser sphere radii (m, > 0), margin (m, >= 0; docs/model.md
    /// default 0.5 m) and a docking axis in target LVLH (normalised here), e.g.
    /// `(0, -1, 0)` for docking from behind on V-bar.
    ///
    /// # Errors
    /// [`ReferenceError::BadLength`], [`ReferenceError::BadAxis`].
    pub fn try_new(
        radius_target_m: f64,
        radius_chaser_m: f64,
        margin_m: f64,
        axis_lvlh: Vector3<f64>,
    ) -> Result<Self, ReferenceError> {
        for (name, value) in [
            ("target radius R_t", radius_target_m),
            ("chaser radius R_c", radius_chaser_m),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(ReferenceError::BadLength {
                    name,
                    value,
                    bound: "> 0",
                });
            }
        }
        if !(margin_m.is_finite() && margin_m >= 0.0) {
            return Err(ReferenceError::BadLength {
                name: "docking margin",
                value: margin_m,
                bound: ">= 0",
            });
        }
        let n = axis_lvlh.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(ReferenceError::BadAxis {
                x: axis_lvlh.x,
                y: axis_lvlh.y,
                z: axis_lvlh.z,
            });
        }
        Ok(Self {
            radius_target_m,
            radius_chaser_m,
            margin_m,
            axis_lvlh: axis_lvlh / n,
        })
    }

    /// Target sphere radius, m.
    #[must_use]
    pub fn radius_target_m(&self) -> f64 {
        self.radius_target_m
    }
    /// Chaser sphere radius, m.
    #[must_use]
    pub fn radius_chaser_m(&self) -> f64 {
        self.radius_chaser_m
    }
    /// Stand-off margin between the spheres at docking, m.
    #[must_use]
    pub fn margin_m(&self) -> f64 {
        self.margin_m
    }
    /// Unit docking axis, target LVLH.
    #[must_use]
    pub fn axis_lvlh(&self) -> Vector3<f64> {
        self.axis_lvlh
    }
    /// Contact distance `R_t + R_c` between the centres, m.
    #[must_use]
    pub fn contact_distance_m(&self) -> f64 {
        self.radius_target_m + self.radius_chaser_m
    }
    /// Docking point `(R_t + R_c + margin) * axis`, m, target LVLH.
    #[must_use]
    pub fn docking_point_m(&self) -> Vector3<f64> {
        self.axis_lvlh * (self.contact_distance_m() + self.margin_m)
    }
}

/// How the reference reaches the docking point.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Approach {
    /// The reference is the docking point at all times.
    Hold,
    /// Minimum-jerk glide from `start_lvlh_m` (target LVLH, m) at `t = 0` to the docking
    /// point at `t = duration_s`, held there afterwards.
    Glide {
        /// Start point, m, target LVLH.
        start_lvlh_m: Vector3<f64>,
        /// Glide duration, s.
        duration_s: f64,
    },
}

/// The reference position, velocity and acceleration at one time, target LVLH (rates as
/// seen in the rotating frame).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ReferencePoint {
    /// `rho_r`, m, target LVLH.
    pub position_m: Vector3<f64>,
    /// `rho_r_dot`, m/s, target LVLH.
    pub velocity_mps: Vector3<f64>,
    /// `rho_r_ddot`, m/s^2, target LVLH.
    pub acceleration_mps2: Vector3<f64>,
}

/// A reference trajectory: docking geometry plus approach profile.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Reference {
    geometry: DockingGeometry,
    approach: Approach,
}

impl Reference {
    /// A placeholder (not a valid reference: every field zero), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        geometry: DockingGeometry::PLACEHOLDER,
        approach: Approach::Hold,
    };

    /// A validated reference.
    ///
    /// # Errors
    /// [`ReferenceError::BadDuration`] / [`ReferenceError::BadStart`] for a bad glide.
    pub fn try_new(geometry: DockingGeometry, approach: Approach) -> Result<Self, ReferenceError> {
        if let Approach::Glide {
            start_lvlh_m,
            duration_s,
        } = approach
        {
            if !(duration_s.is_finite() && duration_s > 0.0) {
                return Err(ReferenceError::BadDuration { duration_s });
            }
            if !start_lvlh_m.iter().all(|x| x.is_finite()) {
                return Err(ReferenceError::BadStart);
            }
        }
        Ok(Self { geometry, approach })
    }

    /// The docking geometry.
    #[must_use]
    pub fn geometry(&self) -> &DockingGeometry {
        &self.geometry
    }

    /// The approach profile.
    #[must_use]
    pub fn approach(&self) -> &Approach {
        &self.approach
    }

    /// Reference at time `t_s` (s since the start of the run).
    #[must_use]
    pub fn at(&self, t_s: f64) -> ReferencePoint {
        let dock = self.geometry.docking_point_m();
        match self.approach {
            Approach::Hold => ReferencePoint {
                position_m: dock,
                velocity_mps: Vector3::zeros(),
                acceleration_mps2: Vector3::zeros(),
            },
            Approach::Glide {
                start_lvlh_m,
                duration_s,
            } => {
                let tau = (t_s / duration_s).clamp(0.0, 1.0);
                let (s, ds, dds) = min_jerk(tau);
                let span = dock - start_lvlh_m;
                ReferencePoint {
                    position_m: start_lvlh_m + span * s,
                    velocity_mps: span * (ds / duration_s),
                    acceleration_mps2: span * (dds / (duration_s * duration_s)),
                }
            }
        }
    }
}

/// Minimum-jerk blend `s = 10 tau^3 - 15 tau^4 + 6 tau^5` on [0, 1] and its first two
/// derivatives with respect to `tau`.
fn min_jerk(tau: f64) -> (f64, f64, f64) {
    let t2 = tau * tau;
    let t3 = t2 * tau;
    let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
    let ds = 30.0 * t2 * (1.0 - tau) * (1.0 - tau);
    let dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau);
    (s, ds, dds)
}
