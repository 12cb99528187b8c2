//! One-sided lower confidence bounds on a rate (exact binomial, Clopper-Pearson): how
//! sure a count of successes in independent cases makes a success probability
//! (dimensionless, in [0, 1]). The dispersion report ([`super::report`]) states its rates
//! with them and the horizon design ([`super::design`]) judges a horizon by one.

use statrs::distribution::{Beta, ContinuousCDF};

use crate::check::Num;

/// The one-sided lower confidence bound at `confidence` (in (0, 1)) on a success
/// probability from `successes` in `trials` independent cases (exact binomial,
/// Clopper-Pearson): the `1 - confidence` quantile of `Beta(s, n - s + 1)`, which is
/// `(1 - confidence)^(1/n)` when every case succeeds (Hanson and Beard, NASA/TP-2010-216447:
/// 852 clean cases show 99.73 % at 90 %). Dimensionless, in [0, 1]; 0 when no case
/// succeeded or there are no cases.
///
/// # Panics
/// Never: a `confidence` outside (0, 1) or `successes > trials` gives NaN
/// ([`checked_lower_bound`] refuses both with an error instead).
#[must_use]
pub fn lower_bound(successes: u64, trials: u64, confidence: f64) -> f64 {
    if !(confidence > 0.0 && confidence < 1.0) || successes > trials {
        return f64::NAN;
    }
    if successes == 0 {
        return 0.0;
    }
    let failures = trials - successes;
    if failures == 0 {
        // The closed form: P(all n succeed | p) = p^n = 1 - C.
        return crate::math::powf(1.0 - confidence, 1.0 / trials as f64);
    }
    Beta::new(successes as f64, failures as f64 + 1.0)
        .map_or(f64::NAN, |b| b.inverse_cdf(1.0 - confidence))
}

/// Why [`checked_lower_bound`] has no bound to give.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BoundError {
    /// The confidence is not strictly between 0 and 1 (or is NaN).
    #[error("confidence must be in (0, 1) (exclusive), got {}", Num(*.0))]
    Confidence(f64),
    /// More successes than trials.
    #[error("successes = {successes} must be at most trials = {trials} (allowed: 0 to trials)")]
    Successes {
        /// The successes given.
        successes: u64,
        /// The trials given.
        trials: u64,
    },
}

/// [`lower_bound`] that refuses what has no bound: a `confidence` outside (0, 1) and
/// `successes > trials`. Dimensionless, in [0, 1].
///
/// # Errors
/// [`BoundError`] naming the value and its allowed range.
pub fn checked_lower_bound(
    successes: u64,
    trials: u64,
    confidence: f64,
) -> Result<f64, BoundError> {
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(BoundError::Confidence(confidence));
    }
    if successes > trials {
        return Err(BoundError::Successes { successes, trials });
    }
    Ok(lower_bound(successes, trials, confidence))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_failure_bound_is_the_closed_form() {
        // 0.9973010839771... : p^852 = 0.1 (computed here with ln and exp, independently).
        let p = (0.1_f64.ln() / 852.0).exp();
        assert!((lower_bound(852, 852, 0.9) - p).abs() < 1e-15);
        assert!(lower_bound(852, 852, 0.9) >= 0.9973);
        assert!(lower_bound(851, 851, 0.9) < 0.9973);
        // 1,109 clean cases show 99.73 % at 95 %.
        assert!(lower_bound(1109, 1109, 0.95) >= 0.9973);
    }

    #[test]
    fn bound_with_failures_solves_the_binomial_tail() {
        // The bound p_L makes P(X >= s | n, p_L) = 1 - C: summed here term by term.
        for (s, n, c) in [(120_u64, 128_u64, 0.95), (1, 10, 0.9), (999, 1000, 0.9)] {
            let p = lower_bound(s, n, c);
            let tail: f64 = (s..=n)
                .map(|k| {
                    let ln_choose: f64 =
                        (0..k).map(|i| ((n - i) as f64 / (k - i) as f64).ln()).sum();
                    (ln_choose + k as f64 * p.ln() + (n - k) as f64 * (1.0 - p).ln()).exp()
                })
                .sum();
            assert!(
                (tail - (1.0 - c)).abs() < 1e-9,
                "{s}/{n} at {c}: tail {tail}"
            );
        }
    }

    #[test]
    fn refuses_what_has_no_bound() {
        assert!(lower_bound(3, 2, 0.9).is_nan());
        assert!(lower_bound(1, 2, 1.0).is_nan());
        assert!(lower_bound(1, 2, 0.0).is_nan());
        assert_eq!(lower_bound(0, 5, 0.9), 0.0);
    }

    #[test]
    fn checked_bound_names_the_value_and_the_range() {
        let e = checked_lower_bound(3, 5, 1.5).unwrap_err();
        assert_eq!(e, BoundError::Confidence(1.5));
        assert_eq!(
            e.to_string(),
            "confidence must be in (0, 1) (exclusive), got 1.5"
        );
        assert!(matches!(
            checked_lower_bound(3, 5, f64::NAN),
            Err(BoundError::Confidence(c)) if c.is_nan()
        ));
        assert!(checked_lower_bound(3, 5, 0.0).is_err());
        let e = checked_lower_bound(6, 5, 0.9).unwrap_err();
        assert_eq!(
            e.to_string(),
            "successes = 6 must be at most trials = 5 (allowed: 0 to trials)"
        );
        let p = checked_lower_bound(5, 5, 0.9).unwrap();
        assert!((p - 0.1_f64.powf(0.2)).abs() < 1e-15, "{p}");
    }
}
