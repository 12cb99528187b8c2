//! Issue 21: the error models against their definitions over long samples, the closed
//! loop seeing them (a navigation bias moves where the chaser settles, a potential scale
//! error scales the Coulomb force, a delay shifts the commands by exactly k steps), and
//! every model off being the run without them.
#![cfg(feature = "scenario")]

mod closed_loop;
mod input;
mod models;

/// Mean and (sample) standard deviation.
pub fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

/// Checks that a sample of `n` independent draws of a normal law has mean `mu` and
/// standard deviation `sigma` within five standard errors (`sigma / sqrt(n)` for the
/// mean, `sigma / sqrt(2 (n - 1))` for the standard deviation): a false alarm in about
/// one run in 1.7 million.
pub fn assert_normal(what: &str, x: &[f64], mu: f64, sigma: f64) {
    let n = x.len() as f64;
    let (m, s) = mean_sd(x);
    let se_mean = sigma / n.sqrt();
    let se_sd = sigma / (2.0 * (n - 1.0)).sqrt();
    assert!(
        (m - mu).abs() <= 5.0 * se_mean,
        "{what}: mean {m} vs {mu} (5 SE = {})",
        5.0 * se_mean
    );
    assert!(
        (s - sigma).abs() <= 5.0 * se_sd,
        "{what}: sd {s} vs {sigma} (5 SE = {})",
        5.0 * se_sd
    );
}
