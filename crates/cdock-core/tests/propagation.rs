//! The Gauss equations in MEE against independent propagations: a Cartesian propagation
//! under the same constant RTN acceleration (integrator and RTN frame written here), and
//! Kepler's equation for the unperturbed true longitude.

use std::f64::consts::PI;

use cdock_core::Error;
use cdock_core::constants::MU_EARTH_M3_S2 as MU;
use cdock_core::integrate::{AbsTol, AdaptiveSettings, integrate_adaptive};
use cdock_core::math::wrap_pi;
use cdock_core::orbit::gauss::mee_rate;
use cdock_core::orbit::{ClassicalElements, Mee};
use nalgebra::{Matrix3, Vector3, Vector6};

fn mee_settings() -> AdaptiveSettings<6> {
    AdaptiveSettings {
        rtol: 1e-13,
        atol: AbsTol::PerComponent(Vector6::new(1e-6, 1e-15, 1e-15, 1e-15, 1e-15, 1e-15)),
        max_steps: 10_000_000,
        ..AdaptiveSettings::default()
    }
}

fn propagate_mee(m0: &Mee, u_rtn: Vector3<f64>, t_s: f64) -> Mee {
    let mut f = |_t: f64, y: &Vector6<f64>| -> Result<Vector6<f64>, Error> {
        Ok(mee_rate(&Mee::try_from_vector(y)?, MU, &u_rtn)?)
    };
    let (y, _) = integrate_adaptive(&mut f, 0.0, &m0.to_vector(), t_s, &mee_settings()).unwrap();
    Mee::try_from_vector(&y).unwrap()
}

/// Two-body motion plus a constant acceleration in the instantaneous RTN frame, by
/// classical RK4 with a fixed 0.5 s step: nothing of cdock but the initial state.
fn propagate_cartesian(
    r0: Vector3<f64>,
    v0: Vector3<f64>,
    u_rtn: Vector3<f64>,
    t_s: f64,
) -> Vector3<f64> {
    let accel = |r: &Vector3<f64>, v: &Vector3<f64>| {
        let r_hat = r.normalize();
        let n_hat = r.cross(v).normalize();
        let t_hat = n_hat.cross(&r_hat);
        let c = Matrix3::from_columns(&[r_hat, t_hat, n_hat]);
        -r * (MU / r.norm().powi(3)) + c * u_rtn
    };
    let steps = (t_s / 0.5).round() as usize;
    let h = t_s / steps as f64;
    let (mut r, mut v) = (r0, v0);
    for _ in 0..steps {
        let (k1r, k1v) = (v, accel(&r, &v));
        let (k2r, k2v) = (
            v + k1v * (h / 2.0),
            accel(&(r + k1r * (h / 2.0)), &(v + k1v * (h / 2.0))),
        );
        let (k3r, k3v) = (
            v + k2v * (h / 2.0),
            accel(&(r + k2r * (h / 2.0)), &(v + k2v * (h / 2.0))),
        );
        let (k4r, k4v) = (v + k3v * h, accel(&(r + k3r * h), &(v + k3v * h)));
        r += (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0);
        v += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
    }
    r
}

/// Issue 2: constant RTN thrust on two LEO orbits for two revolutions: the MEE solution
/// and the Cartesian one agree to 1e-4 m (issue 2 asked for 1 m; measured 2.1e-7 m and
/// 1.0e-5 m, the latter mostly the fixed-step RK4's truncation on the e = 0.05 orbit).
#[test]
fn gauss_equations_match_cartesian_propagation_under_constant_rtn_thrust() {
    let cases = [
        (
            ClassicalElements::try_new(6_778_137.0, 0.001, 51.6f64.to_radians(), 0.5, 0.8, 0.2)
                .unwrap(),
            Vector3::new(2e-4, 5e-4, -3e-4),
        ),
        (
            ClassicalElements::try_new(7_078_137.0, 0.05, 98.0f64.to_radians(), 2.1, 1.6, 3.5)
                .unwrap(),
            Vector3::new(-1e-4, -2e-4, 4e-4),
        ),
    ];
    for (coe, u) in cases {
        let m0 = Mee::from_classical(&coe).unwrap();
        let s0 = m0.to_cartesian(MU).unwrap();
        let period = 2.0 * PI * (coe.a_m.powi(3) / MU).sqrt();
        let t = 2.0 * period;
        let r_mee = propagate_mee(&m0, u, t).to_cartesian(MU).unwrap().r_m;
        let r_cart = propagate_cartesian(s0.r_m, s0.v_mps, u, t);
        let r_kepler = propagate_mee(&m0, Vector3::zeros(), t)
            .to_cartesian(MU)
            .unwrap()
            .r_m;
        let diff = (r_mee - r_cart).norm();
        println!(
            "a = {} m: |MEE - Cartesian| = {diff:.3e} m; thrust moved the craft {:.0} m",
            coe.a_m,
            (r_mee - r_kepler).norm()
        );
        assert!(diff < 1e-4, "MEE and Cartesian differ by {diff} m");
        // The thrust must matter far more than the tolerance, or the test shows nothing.
        assert!((r_mee - r_kepler).norm() > 1e4);
    }
}

/// Issue 2: with no thrust, L follows Kepler's equation over 10 revolutions of an
/// e = 0.5 orbit to 1e-9 rad (issue 2 asked for 1e-8; measured 1.1e-10 rad, the
/// integration's error at rtol 1e-13).
#[test]
fn unperturbed_true_longitude_follows_keplers_equation() {
    let (a, e, raan, argp, nu0) = (2.0e7, 0.5, 0.7, 1.9, 0.3_f64);
    let coe = ClassicalElements::try_new(a, e, 0.4, raan, argp, nu0).unwrap();
    let m0 = Mee::from_classical(&coe).unwrap();
    let n = (MU / a.powi(3)).sqrt();
    let ecc_anomaly = |nu: f64| 2.0 * (((1.0 - e) / (1.0 + e)).sqrt() * (nu / 2.0).tan()).atan();
    let mean0 = {
        let big_e = ecc_anomaly(nu0);
        big_e - e * big_e.sin()
    };
    let true_anomaly_at = |t: f64| {
        let mean = mean0 + n * t;
        let mut big_e = mean;
        for _ in 0..50 {
            big_e -= (big_e - e * big_e.sin() - mean) / (1.0 - e * big_e.cos());
        }
        2.0 * (((1.0 + e) / (1.0 - e)).sqrt() * (big_e / 2.0).tan()).atan()
    };
    let period = 2.0 * PI / n;
    let mut worst = 0.0_f64;
    for k in 1..=20 {
        let t = 0.5 * f64::from(k) * period + 0.137 * period;
        let l = propagate_mee(&m0, Vector3::zeros(), t).l_rad();
        let expected = raan + argp + true_anomaly_at(t);
        worst = worst.max(wrap_pi(l - expected).abs());
    }
    println!("Kepler: worst L error over 10 revolutions {worst:.2e} rad");
    assert!(worst < 1e-9, "L error {worst} rad");
}
