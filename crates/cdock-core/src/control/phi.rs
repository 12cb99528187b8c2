//! Predefined-time functions `Phi_{m,q}` (paper eqs 41-46, docs/model.md section 8).
//!
//! `Phi_{m,q}(x) = (1/(mq)) exp(|x|^{mq}) x / |x|^{mq}` with `m >= 1`, `0 < q <= 1/m`, on a
//! dimensionless `x`. The system `x_dot = -Phi(x)/T_c` reaches `x = 0` at exactly
//! `T_c (1 - exp(-|x0|^{mq}))` (Lemma 2): with `z = |x|^{mq}`, `z_dot = -exp(z)/T_c`, so
//! `exp(-z)` grows linearly in time. [`settling_time_s`] gives that time.
//!
//! Near 0 the gain `exp(|x|^{mq}) / (mq |x|^{mq})` and the Jacobian grow without bound.
//! Inside a ball `|x| < r` ([`PhiParams::regularisation_radius`]) the function is replaced
//! by the linear map that matches it on the sphere `|x| = r`,
//! `Phi(x) = exp(r^{mq}) / (mq r^{mq}) x`. The trajectory then reaches the ball by
//! `T_c (exp(-r^{mq}) - exp(-|x0|^{mq}))` (earlier than the settling time) and decays
//! inside it exponentially with time constant `T_c mq r^{mq} exp(-r^{mq})`, instead of
//! reaching 0 in finite time.

use nalgebra::{SMatrix, SVector};

use crate::check::Num;
use crate::math;

/// Largest `|x|^{mq}` for which `exp` is taken: beyond it the gain would overflow f64.
pub const MAX_EXPONENT: f64 = 700.0;

/// Errors of the predefined-time functions.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PhiError {
    /// `m` must be finite and at least 1.
    #[error("Phi exponent m = {m} must be >= 1", m = Num(*m))]
    MOutOfRange {
        /// The value given.
        m: f64,
    },
    /// `q` must lie in (0, 1/m].
    #[error(
        "Phi exponent q = {q} must lie in (0, 1/m] = (0, {q_max}]",
        q = Num(*q), q_max = Num(*q_max)
    )]
    QOutOfRange {
        /// The value given.
        q: f64,
        /// 1/m.
        q_max: f64,
    },
    /// The regularisation radius must be finite and >= 0.
    #[error(
        "Phi regularisation radius {radius} (dimensionless) must be finite and >= 0",
        radius = Num(*radius)
    )]
    BadRadius {
        /// The value given.
        radius: f64,
    },
    /// `exp(|x|^{mq})` would overflow: the argument is far outside the declared scale.
    #[error(
        "Phi argument |x| = {norm} (dimensionless) gives |x|^(mq) = {exponent} > {MAX_EXPONENT}: exp() overflows; check the declared length/time scales",
        norm = Num(*norm), exponent = Num(*exponent)
    )]
    Overflow {
        /// `|x|`.
        norm: f64,
        /// `|x|^{mq}`.
        exponent: f64,
    },
    /// The argument contains NaN or infinity.
    #[error("Phi argument is not finite (|x| = {norm})", norm = Num(*norm))]
    NonFinite {
        /// `|x|`.
        norm: f64,
    },
}

/// Parameters of one `Phi_{m,q}`: exponents and regularisation radius (dimensionless).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PhiParams {
    m: f64,
    q: f64,
    radius: f64,
}

impl PhiParams {
    /// A placeholder (not a valid set: every field zero), only to be written in
    /// place and overwritten before use (`crate::onboard::OnboardState::init_in`).
    pub(crate) const PLACEHOLDER: Self = Self {
        m: 0.0,
        q: 0.0,
        radius: 0.0,
    };

    /// Validated parameters: `m >= 1`, `0 < q <= 1/m`, `radius >= 0` (0: no
    /// regularisation; `Phi(0) = 0` still holds).
    ///
    /// # Errors
    /// [`PhiError::MOutOfRange`], [`PhiError::QOutOfRange`], [`PhiError::BadRadius`].
    pub fn try_new(m: f64, q: f64, radius: f64) -> Result<Self, PhiError> {
        if !(m.is_finite() && m >= 1.0) {
            return Err(PhiError::MOutOfRange { m });
        }
        let q_max = 1.0 / m;
        // A relative slack of 1e-12 lets q = 1/m typed as a decimal pass.
        if !(q.is_finite() && q > 0.0 && q <= q_max * (1.0 + 1e-12)) {
            return Err(PhiError::QOutOfRange { q, q_max });
        }
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(PhiError::BadRadius { radius });
        }
        Ok(Self { m, q, radius })
    }

    /// Exponent `m`.
    #[must_use]
    pub fn m(&self) -> f64 {
        self.m
    }
    /// Exponent `q`.
    #[must_use]
    pub fn q(&self) -> f64 {
        self.q
    }
    /// The product `mq` in (0, 1] that shapes the convergence.
    #[must_use]
    pub fn mq(&self) -> f64 {
        self.m * self.q
    }
    /// Radius (dimensionless) of the ball in which `Phi` is linear.
    #[must_use]
    pub fn regularisation_radius(&self) -> f64 {
        self.radius
    }

    /// Scalar gain `c(s)` with `Phi(x) = c(|x|) x`, and its derivative `dc/ds`, at
    /// `s = |x|`; inside the ball the gain is constant.
    fn gain(&self, s: f64) -> Result<(f64, f64), PhiError> {
        let a = self.mq();
        if !s.is_finite() {
            return Err(PhiError::NonFinite { norm: s });
        }
        let (s_eff, inside) = if s < self.radius {
            (self.radius, true)
        } else {
            (s, false)
        };
        if s_eff == 0.0 {
            // radius = 0 and x = 0: Phi(0) = 0; the Jacobian is unbounded and reported as
            // such only through the gain, which callers multiply by x = 0.
            return Ok((0.0, 0.0));
        }
        let z = math::powf(s_eff, a);
        if z > MAX_EXPONENT {
            return Err(PhiError::Overflow {
                norm: s,
                exponent: z,
            });
        }
        let ez = math::exp(z);
        let c = ez / (a * z);
        let dc = if inside {
            0.0
        } else {
            ez * (1.0 - 1.0 / z) / s_eff
        };
        Ok((c, dc))
    }

    /// `Phi_{m,q}(x)` (dimensionless in, dimensionless out).
    ///
    /// # Errors
    /// [`PhiError::NonFinite`] for NaN/infinite `x`, [`PhiError::Overflow`] when
    /// `|x|^{mq} > MAX_EXPONENT`.
    pub fn eval<const N: usize>(&self, x: &SVector<f64, N>) -> Result<SVector<f64, N>, PhiError> {
        let (c, _) = self.gain(x.norm())?;
        Ok(x * c)
    }

    /// `Phi(x)` and its Jacobian together, as [`PhiParams::eval`] and
    /// [`PhiParams::jacobian`] give them (to the bit), from one evaluation of the gain
    /// (one `powf` and one `exp` instead of two each).
    ///
    /// # Errors
    /// As [`PhiParams::eval`].
    pub fn eval_with_jacobian<const N: usize>(
        &self,
        x: &SVector<f64, N>,
    ) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>), PhiError> {
        let s = x.norm();
        let (c, dc) = self.gain(s)?;
        Ok((x * c, jacobian_from_gain(x, s, c, dc)))
    }

    /// Jacobian `dPhi/dx = c I + (c'(s)/s) x x^T` at `x`, `s = |x|` (the second term is 0
    /// inside the regularisation ball).
    ///
    /// # Errors
    /// As [`PhiParams::eval`].
    pub fn jacobian<const N: usize>(
        &self,
        x: &SVector<f64, N>,
    ) -> Result<SMatrix<f64, N, N>, PhiError> {
        let s = x.norm();
        let (c, dc) = self.gain(s)?;
        Ok(jacobian_from_gain(x, s, c, dc))
    }

    /// Settling time of `x_dot = -Phi(x)/T_c` from `|x0| = norm_x0` (Lemma 2, without
    /// regularisation): `T_c (1 - exp(-|x0|^{mq}))`, s, always below `T_c`.
    #[must_use]
    pub fn settling_time_s(&self, norm_x0: f64, t_c_s: f64) -> f64 {
        settling_time_s(self.mq(), norm_x0, t_c_s)
    }
}

/// The Jacobian `c I + (dc / s) x x^T` of `Phi` at `x` (norm `s`) from its gain `(c, dc)`.
fn jacobian_from_gain<const N: usize>(
    x: &SVector<f64, N>,
    s: f64,
    c: f64,
    dc: f64,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::identity() * c;
    if dc != 0.0 {
        j += x * x.transpose() * (dc / s);
    }
    j
}

/// Lemma 2's settling time `T_c (1 - exp(-|x0|^{mq}))`, s, for the product `mq`, the
/// initial norm `|x0|` (dimensionless) and the predefined time `T_c` (s).
#[must_use]
pub fn settling_time_s(mq: f64, norm_x0: f64, t_c_s: f64) -> f64 {
    // 1 - exp(-z) without cancellation for small z.
    let z = math::powf(norm_x0, mq);
    -t_c_s * math::exp_m1(-z)
}
