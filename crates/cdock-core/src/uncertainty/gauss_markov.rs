//! A first-order Gauss-Markov process sampled at a fixed step.

use crate::math::{exp, sqrt};

/// A stationary first-order Gauss-Markov process `b` with standard deviation `sigma` and
/// time constant `T` (autocorrelation `sigma^2 exp(-|tau| / T)`), sampled every `dt`: the
/// exact discrete form `b_{k+1} = phi b_k + sigma sqrt(1 - phi^2) w_k` with `phi =
/// exp(-dt / T)` and `w_k` standard normal, started from a draw of its stationary law
/// `N(0, sigma^2)`. Units: those of `sigma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov {
    /// Current value.
    value: f64,
    /// `phi = exp(-dt / T)`, dimensionless.
    phi: f64,
    /// `sigma sqrt(1 - phi^2)`: the innovation's standard deviation.
    innovation_sigma: f64,
}

impl GaussMarkov {
    /// The process of standard deviation `sigma` (>= 0) and time constant `time_constant`
    /// (> 0, same time unit as `dt`), started at `sigma z0` (`z0` a standard normal draw).
    #[must_use]
    pub fn new(sigma: f64, time_constant: f64, dt: f64, z0: f64) -> Self {
        let phi = exp(-dt / time_constant);
        Self {
            value: sigma * z0,
            phi,
            innovation_sigma: sigma * sqrt((1.0 - phi) * (1.0 + phi)),
        }
    }

    /// The current value.
    #[must_use]
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Steps the process by `dt` with the standard normal draw `w`; returns the new value.
    pub fn step(&mut self, w: f64) -> f64 {
        self.value = self.phi * self.value + self.innovation_sigma * w;
        self.value
    }
}
