//! Modified equinoctial elements (paper eqs 1-10, 25; docs/model.md section 1).
//!
//! `Delta = (p, f, g, h, k, L)`: semi-latus rectum `p` (m), eccentricity-vector components
//! `f, g`, node-vector components `h, k` and true longitude `L` (rad), with the prograde
//! convention (`h = tan(i/2) cos RAAN`, `k = tan(i/2) sin RAAN`), singular only at
//! i = 180 deg.

use nalgebra::{Vector3, Vector6};

use super::{CartesianState, OrbitError, check_mu};
use crate::check::finite;
use crate::math;

/// A set of modified equinoctial elements that describes a closed orbit: all finite,
/// `p > 0`, `f^2 + g^2 < 1`. The true longitude `L` (rad) is kept as given (not wrapped),
/// so that a propagated `L` stays continuous.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(try_from = "[f64; 6]", into = "[f64; 6]")
)]
pub struct Mee {
    p_m: f64,
    f: f64,
    g: f64,
    h: f64,
    k: f64,
    l_rad: f64,
}

/// The auxiliary quantities of paper eqs 7-10 and the sine and cosine of `L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeeAux {
    /// `w = 1 + f cos L + g sin L` (eq 9), dimensionless, > 0 for closed orbits.
    pub w: f64,
    /// `s^2 = 1 + h^2 + k^2` (eq 8), dimensionless.
    pub s2: f64,
    /// `alpha^2 = h^2 - k^2` (eq 7), dimensionless.
    pub alpha2: f64,
    /// Orbit radius `r = p / w` (eq 10), m.
    pub r_m: f64,
    /// `sin L`.
    pub sin_l: f64,
    /// `cos L`.
    pub cos_l: f64,
}

impl Mee {
    /// Validated elements: `p_m` semi-latus rectum (m), `f, g, h, k` dimensionless,
    /// `l_rad` true longitude (rad).
    ///
    /// # Errors
    /// [`OrbitError::NonFinite`] for NaN/infinite values,
    /// [`OrbitError::NonPositiveSemiLatusRectum`] for `p <= 0`, [`OrbitError::NotClosed`]
    /// for `e = sqrt(f^2 + g^2) >= 1`.
    #[inline]
    pub fn try_new(
        p_m: f64,
        f: f64,
        g: f64,
        h: f64,
        k: f64,
        l_rad: f64,
    ) -> Result<Self, OrbitError> {
        // The usual case, all checks at once (the elements of every derivative
        // evaluation pass here); a failure goes through the checks in their order.
        // `x - x` is 0 for a finite `x` and NaN otherwise, so the sum is 0 exactly when all
        // six are finite. `f^2 + g^2 < 1` is `e < 1` exactly: the correctly rounded square
        // root of the largest double below 1 is below 1, and of 1 or more is not.
        #[allow(clippy::eq_op)] // x - x is the finiteness test
        let finite_sum = (p_m - p_m) + (f - f) + (g - g) + (h - h) + (k - k) + (l_rad - l_rad);
        if finite_sum == 0.0 && p_m > 0.0 && f * f + g * g < 1.0 {
            Ok(Self {
                p_m,
                f,
                g,
                h,
                k,
                l_rad,
            })
        } else {
            Err(Self::rejection(p_m, f, g, h, k, l_rad))
        }
    }

    /// Why [`Mee::try_new`] refuses these elements (called only when it does).
    #[cold]
    #[inline(never)]
    fn rejection(p_m: f64, f: f64, g: f64, h: f64, k: f64, l_rad: f64) -> OrbitError {
        match Self::checked(p_m, f, g, h, k, l_rad) {
            Err(e) => e,
            // Not reached: the checks refuse what the usual case refused.
            Ok(_) => OrbitError::NotClosed {
                e: math::sqrt(f * f + g * g),
            },
        }
    }

    /// [`Mee::try_new`]'s checks one by one, in the order that names the first failure.
    fn checked(p_m: f64, f: f64, g: f64, h: f64, k: f64, l_rad: f64) -> Result<Self, OrbitError> {
        finite("p (m)", p_m)?;
        finite("f", f)?;
        finite("g", g)?;
        finite("h", h)?;
        finite("k", k)?;
        finite("L (rad)", l_rad)?;
        if !(p_m > 0.0) {
            return Err(OrbitError::NonPositiveSemiLatusRectum { p_m });
        }
        let e = math::sqrt(f * f + g * g);
        if !(e < 1.0) {
            return Err(OrbitError::NotClosed { e });
        }
        Ok(Self {
            p_m,
            f,
            g,
            h,
            k,
            l_rad,
        })
    }

    /// Validated elements from the vector `(p [m], f, g, h, k, L [rad])`.
    ///
    /// # Errors
    /// As [`Mee::try_new`].
    pub fn try_from_vector(x: &Vector6<f64>) -> Result<Self, OrbitError> {
        Self::try_new(x.x, x.y, x.z, x.w, x.a, x.b)
    }

    /// The elements as the vector `(p [m], f, g, h, k, L [rad])`.
    #[must_use]
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(self.p_m, self.f, self.g, self.h, self.k, self.l_rad)
    }

    /// Semi-latus rectum `p`, m.
    #[must_use]
    pub fn p_m(&self) -> f64 {
        self.p_m
    }
    /// `f = e cos(argp + RAAN)`, dimensionless.
    #[must_use]
    pub fn f(&self) -> f64 {
        self.f
    }
    /// `g = e sin(argp + RAAN)`, dimensionless.
    #[must_use]
    pub fn g(&self) -> f64 {
        self.g
    }
    /// `h = tan(i/2) cos RAAN`, dimensionless.
    #[must_use]
    pub fn h(&self) -> f64 {
        self.h
    }
    /// `k = tan(i/2) sin RAAN`, dimensionless.
    #[must_use]
    pub fn k(&self) -> f64 {
        self.k
    }
    /// True longitude `L = RAAN + argp + nu`, rad (not wrapped).
    #[must_use]
    pub fn l_rad(&self) -> f64 {
        self.l_rad
    }
    /// Eccentricity `e = sqrt(f^2 + g^2)`, dimensionless, in [0, 1).
    #[must_use]
    pub fn eccentricity(&self) -> f64 {
        math::sqrt(self.f * self.f + self.g * self.g)
    }

    /// The same orbit with the true longitude replaced by `l_rad` (rad).
    ///
    /// # Errors
    /// [`OrbitError::NonFinite`] if `l_rad` is not finite.
    pub fn with_true_longitude(&self, l_rad: f64) -> Result<Self, OrbitError> {
        finite("L (rad)", l_rad)?;
        Ok(Self { l_rad, ..*self })
    }

    /// The auxiliary quantities of eqs 7-10.
    #[must_use]
    #[inline]
    pub fn aux(&self) -> MeeAux {
        let (sin_l, cos_l) = math::sin_cos(self.l_rad);
        let w = 1.0 + self.f * cos_l + self.g * sin_l;
        MeeAux {
            w,
            s2: 1.0 + self.h * self.h + self.k * self.k,
            alpha2: self.h * self.h - self.k * self.k,
            r_m: self.p_m / w,
            sin_l,
            cos_l,
        }
    }

    /// ECI position (eq 25) and velocity (docs/model.md section 1, Betts) for gravitational
    /// parameter `mu_m3_s2` (m^3/s^2).
    ///
    /// # Errors
    /// [`OrbitError::NonPositiveMu`] / [`OrbitError::NonFinite`] for a bad `mu`.
    pub fn to_cartesian(&self, mu_m3_s2: f64) -> Result<CartesianState, OrbitError> {
        self.cartesian_with_aux(&self.aux(), mu_m3_s2)
    }

    /// [`Mee::to_cartesian`] with this orbit's [`Mee::aux`] already computed, so that a
    /// caller who also needs the Gauss equations evaluates `sin L`, `cos L` once.
    /// `aux` must be `self.aux()`.
    ///
    /// # Errors
    /// As [`Mee::to_cartesian`].
    #[inline]
    pub(crate) fn cartesian_with_aux(
        &self,
        aux: &MeeAux,
        mu_m3_s2: f64,
    ) -> Result<CartesianState, OrbitError> {
        let mu = check_mu(mu_m3_s2)?;
        let MeeAux {
            w,
            s2,
            alpha2: a2,
            r_m: r,
            sin_l: sl,
            cos_l: cl,
        } = *aux;
        let (f, g, h, k) = (self.f, self.g, self.h, self.k);
        let hk2 = 2.0 * h * k;
        let pos = Vector3::new(
            cl + a2 * cl + hk2 * sl,
            sl - a2 * sl + hk2 * cl,
            2.0 * (h * sl - k * cl),
        ) * (r / s2);
        let vel = Vector3::new(
            sl + a2 * sl - hk2 * cl + g - 2.0 * f * h * k + a2 * g,
            -cl + a2 * cl + hk2 * sl - f + 2.0 * g * h * k + a2 * f,
            -2.0 * (h * cl + k * sl + f * h + g * k),
        ) * (-math::sqrt(mu / self.p_m) / s2);
        // w >= 1 - e > 0, so r and both vectors are finite for a valid Mee.
        let _ = w;
        Ok(CartesianState {
            r_m: pos,
            v_mps: vel,
        })
    }

    /// Elements of the orbit through an ECI state, for `mu_m3_s2` (m^3/s^2). `L` comes out
    /// in (-pi, pi].
    ///
    /// # Errors
    /// [`OrbitError::ZeroRadius`] / [`OrbitError::ZeroAngularMomentum`] for a state with no
    /// orbit plane, [`OrbitError::InclinationOutOfRange`] for a retrograde equatorial orbit
    /// (i = 180 deg, where h and k are infinite), [`OrbitError::NotClosed`] for a parabolic
    /// or hyperbolic state, and the errors of [`Mee::try_new`].
    pub fn from_cartesian(state: &CartesianState, mu_m3_s2: f64) -> Result<Self, OrbitError> {
        let mu = check_mu(mu_m3_s2)?;
        let s = CartesianState::try_new(state.r_m, state.v_mps)?;
        let r = s.r_m.norm();
        let h_vec = s.angular_momentum();
        let h_norm = h_vec.norm();
        if !(h_norm > 1e-14 * r * s.v_mps.norm()) {
            return Err(OrbitError::ZeroAngularMomentum { h_m2_s: h_norm });
        }
        let h_hat = h_vec / h_norm;
        let denom = 1.0 + h_hat.z;
        // 1 + cos i: below ~1e-15 the node vector (h, k) = tan(i/2)(cos, sin) RAAN is lost
        // to round-off; that is i = 180 deg to double precision.
        if !(denom > 1e-15) {
            return Err(OrbitError::InclinationOutOfRange {
                i_rad: math::acos(h_hat.z.clamp(-1.0, 1.0)),
            });
        }
        let hh = -h_hat.y / denom;
        let kk = h_hat.x / denom;
        let s2 = 1.0 + hh * hh + kk * kk;
        let f_hat = Vector3::new(1.0 - kk * kk + hh * hh, 2.0 * hh * kk, -2.0 * kk) / s2;
        let g_hat = Vector3::new(2.0 * hh * kk, 1.0 + kk * kk - hh * hh, 2.0 * hh) / s2;
        let e_vec = s.v_mps.cross(&h_vec) / mu - s.r_m / r;
        let e = e_vec.norm();
        if !(e < 1.0) {
            return Err(OrbitError::NotClosed { e });
        }
        let p = h_norm * h_norm / mu;
        let l = math::atan2(s.r_m.dot(&g_hat), s.r_m.dot(&f_hat));
        Self::try_new(p, e_vec.dot(&f_hat), e_vec.dot(&g_hat), hh, kk, l)
    }
}

impl TryFrom<[f64; 6]> for Mee {
    type Error = OrbitError;
    /// From `[p (m), f, g, h, k, L (rad)]`, validated as [`Mee::try_new`].
    fn try_from(x: [f64; 6]) -> Result<Self, OrbitError> {
        let [p, f, g, h, k, l] = x;
        Self::try_new(p, f, g, h, k, l)
    }
}

impl From<Mee> for [f64; 6] {
    fn from(m: Mee) -> Self {
        [m.p_m, m.f, m.g, m.h, m.k, m.l_rad]
    }
}
