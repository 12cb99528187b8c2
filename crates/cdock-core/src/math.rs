//! One shim for floating-point functions, so the crate builds with `std` or with `libm`
//! on a bare-metal target. Call these instead of `f64` methods: `x.sin()` does not exist
//! in `core` without `std`. `libm` and `std` may differ in the last ulp.

macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {$(
        $(#[$doc])*
        #[inline]
        #[must_use]
        pub fn $name(x: f64) -> f64 {
            #[cfg(feature = "std")]
            { x.$name() }
            #[cfg(not(feature = "std"))]
            { libm::$name(x) }
        }
    )*};
}

unary!(
    /// Sine of an angle in radians.
    sin,
    /// Cosine of an angle in radians.
    cos,
    /// Tangent of an angle in radians.
    tan,
    /// Arc sine, radians in [-pi/2, pi/2].
    asin,
    /// Arc cosine, radians in [0, pi].
    acos,
    /// Arc tangent, radians in (-pi/2, pi/2).
    atan,
    /// Square root (NaN for negative input: callers check first).
    sqrt,
    /// Natural exponential.
    exp,
    /// Cube root.
    cbrt,
    /// Hyperbolic tangent.
    tanh,
    /// Largest integer not greater than `x`.
    floor,
    /// Rounds half away from zero.
    round,
);

/// Four-quadrant arc tangent of `y / x`, radians in (-pi, pi].
#[inline]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        y.atan2(x)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::atan2(y, x)
    }
}

/// Natural logarithm.
#[inline]
#[must_use]
pub fn ln(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.ln()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::log(x)
    }
}

/// `exp(x) - 1`, accurate for small `x`.
#[inline]
#[must_use]
pub fn exp_m1(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.exp_m1()
    }
    #[cfg(not(feature = "std"))]
    {
        libm::expm1(x)
    }
}

/// `x` raised to the real power `y`.
#[inline]
#[must_use]
pub fn powf(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(not(feature = "std"))]
    {
        libm::pow(x, y)
    }
}

/// Sine and cosine of an angle in radians, `(sin x, cos x)`.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    (sin(x), cos(x))
}

/// Floating-point remainder of `x / y` with the sign of `x`.
#[inline]
#[must_use]
pub fn fmod(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x % y
    }
    #[cfg(not(feature = "std"))]
    {
        libm::fmod(x, y)
    }
}

/// Wraps an angle in radians to (-pi, pi].
#[must_use]
pub fn wrap_pi(x: f64) -> f64 {
    let two_pi = 2.0 * core::f64::consts::PI;
    let mut y = fmod(x, two_pi);
    if y <= -core::f64::consts::PI {
        y += two_pi;
    } else if y > core::f64::consts::PI {
        y -= two_pi;
    }
    y
}

/// Wraps an angle in radians to [0, 2 pi).
#[must_use]
pub fn wrap_two_pi(x: f64) -> f64 {
    let two_pi = 2.0 * core::f64::consts::PI;
    let mut y = fmod(x, two_pi);
    if y < 0.0 {
        y += two_pi;
    }
    if y >= two_pi { 0.0 } else { y }
}

/// How far from 1 the norm of a vector given as a unit direction may be before it is
/// rejected (dimensionless). Within it the vector is normalised.
pub const UNIT_NORM_TOLERANCE: f64 = 1e-9;

/// `v` normalised, when it is finite and `| |v| - 1 | <= UNIT_NORM_TOLERANCE`; otherwise
/// `Err(|v|)` so the caller can name the norm in its own error.
pub(crate) fn unit_direction(
    v: &nalgebra::Vector3<f64>,
) -> Result<nalgebra::Unit<nalgebra::Vector3<f64>>, f64> {
    let norm = v.norm();
    if norm.is_finite() && (norm - 1.0).abs() <= UNIT_NORM_TOLERANCE {
        Ok(nalgebra::Unit::new_unchecked(v / norm))
    } else {
        Err(norm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn wraps_into_half_open_intervals() {
        assert_eq!(wrap_pi(PI), PI);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-15);
        // fmod is exact; the arguments 3 pi + 0.1 and 7 pi carry half an ulp of 9.5 and
        // of 22 (4 and 8 EPS): to 16 EPS (measured 2 and 0 EPS).
        let tol = 16.0 * f64::EPSILON;
        assert!((wrap_pi(3.0 * PI + 0.1) - (-PI + 0.1)).abs() <= tol);
        assert!((wrap_two_pi(-0.1) - (2.0 * PI - 0.1)).abs() < 1e-15);
        assert_eq!(wrap_two_pi(2.0 * PI), 0.0);
        assert!((wrap_two_pi(7.0 * PI) - PI).abs() <= tol);
    }
}
