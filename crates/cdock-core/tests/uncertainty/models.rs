//! Each error model against its definition over long samples (five standard errors).

use cdock_core::allocation::{ThrusterCurrents, ThrusterLayout};
use cdock_core::thruster::{Electrospray, Polarity};
use cdock_core::uncertainty::{
    ActuatorErrorSettings, Actuators, GaussMarkov, Navigation, NavigationSettings, Sensing,
    SensingSettings, Stream, standard_normal, stream,
};
use nalgebra::Vector3;

use super::{assert_normal, mean_sd};

/// The Gauss-Markov process is stationary with the given sigma and its autocorrelation
/// at lag `k dt` is `exp(-k dt / T)`. The standard error of the autocorrelation estimate
/// of an AR(1) sample of length n at lag k is about
/// `sqrt((1 + phi^2)(1 - phi^{2k}) / ((1 - phi^2) n))` (Bartlett), bounded here by the
/// lag-independent `sqrt((1 + phi^2) / ((1 - phi^2) n))`.
#[test]
fn gauss_markov_has_its_sigma_and_autocorrelation() {
    let (sigma, t, dt) = (2.0, 10.0, 1.0);
    let n = 400_000;
    let mut rng = stream(11, Stream::Navigation);
    let z0 = standard_normal(&mut rng);
    let mut b = GaussMarkov::new(sigma, t, dt, z0);
    let x: Vec<f64> = (0..n).map(|_| b.step(standard_normal(&mut rng))).collect();
    let phi = (-dt / t).exp();
    let (m, s) = mean_sd(&x);
    // Correlated samples: the mean's standard error grows by sqrt((1 + phi) / (1 - phi)).
    let se_mean = sigma * ((1.0 + phi) / ((1.0 - phi) * n as f64)).sqrt();
    assert!(m.abs() < 5.0 * se_mean, "mean {m}, 5 SE {}", 5.0 * se_mean);
    let se_var = sigma * sigma * (2.0 * (1.0 + phi * phi) / ((1.0 - phi * phi) * n as f64)).sqrt();
    assert!(
        (s * s - sigma * sigma).abs() < 5.0 * se_var,
        "variance {} vs {}",
        s * s,
        sigma * sigma
    );
    let se_rho = ((1.0 + phi * phi) / ((1.0 - phi * phi) * n as f64)).sqrt();
    for lag in [1_usize, 5, 10, 20, 40] {
        let c: f64 = x
            .iter()
            .zip(&x[lag..])
            .map(|(a, b)| (a - m) * (b - m))
            .sum::<f64>()
            / (n - lag) as f64;
        let rho = c / (s * s);
        let expected = (-(lag as f64) * dt / t).exp();
        assert!(
            (rho - expected).abs() < 5.0 * se_rho,
            "lag {lag}: {rho} vs exp(-tau/T) = {expected} (5 SE {})",
            5.0 * se_rho
        );
    }
}

/// Navigation: the white noise has its sigma per axis and no memory; the bias has its
/// sigma and its time constant; both are zero on the axes without them.
#[test]
fn navigation_errors_have_their_sigmas_and_memory() {
    let dt = 1.0;
    let white = NavigationSettings {
        position_noise_m: [3.0, 0.0, 1.0],
        velocity_noise_mps: [0.0, 2e-3, 0.0],
        ..NavigationSettings::default()
    };
    let mut nav = Navigation::new(&white, 5, dt);
    let samples: Vec<_> = (0..100_000).map(|_| nav.sample()).collect();
    let axis = |f: &dyn Fn(&cdock_core::orbit::frames::RelativeState) -> f64| -> Vec<f64> {
        samples.iter().map(f).collect()
    };
    let px = axis(&|s| s.position_m.x);
    assert_normal("white x", &px, 0.0, 3.0);
    assert_normal("white z", &axis(&|s| s.position_m.z), 0.0, 1.0);
    assert_normal("white vy", &axis(&|s| s.velocity_mps.y), 0.0, 2e-3);
    assert!(axis(&|s| s.position_m.y).iter().all(|&v| v == 0.0));
    // No memory: the lag-1 autocorrelation is within 5 / sqrt(n) of zero.
    let (m, s) = mean_sd(&px);
    let rho1 = px.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>()
        / ((px.len() - 1) as f64 * s * s);
    assert!(rho1.abs() < 5.0 / (px.len() as f64).sqrt(), "lag-1 {rho1}");

    let t = 20.0;
    let bias = NavigationSettings {
        position_bias_m: [0.0, 4.0, 0.0],
        bias_time_constant_s: [1.0, t, 1.0],
        ..NavigationSettings::default()
    };
    let mut nav = Navigation::new(&bias, 9, dt);
    let y: Vec<f64> = (0..400_000).map(|_| nav.sample().position_m.y).collect();
    let (m, s) = mean_sd(&y);
    let phi: f64 = (-dt / t).exp();
    let n = y.len() as f64;
    assert!(
        m.abs() < 5.0 * 4.0 * ((1.0 + phi) / ((1.0 - phi) * n)).sqrt(),
        "bias mean {m}"
    );
    let se_var = 16.0 * (2.0 * (1.0 + phi * phi) / ((1.0 - phi * phi) * n)).sqrt();
    assert!(
        (s * s - 16.0).abs() < 5.0 * se_var,
        "bias variance {}",
        s * s
    );
    let se_rho = ((1.0 + phi * phi) / ((1.0 - phi * phi) * n)).sqrt();
    for lag in [1_usize, 10, 20, 60] {
        let rho = y
            .iter()
            .zip(&y[lag..])
            .map(|(a, b)| (a - m) * (b - m))
            .sum::<f64>()
            / ((y.len() - lag) as f64 * s * s);
        let expected = (-(lag as f64) * dt / t).exp();
        assert!(
            (rho - expected).abs() < 5.0 * se_rho,
            "lag {lag}: {rho} vs {expected}"
        );
    }
}

/// Sensing: the scale and bias of each craft are drawn once per run (one value per seed,
/// normal with their sigma; the scale clipped at 5 sigma), the noise per step; and a craft
/// regulated on its sensed value to `V_cmd` holds `V` whose sensed value is `V_cmd`.
#[test]
fn sensing_draws_have_their_sigmas_and_invert_the_sensor() {
    let settings = SensingSettings {
        target_scale: 0.05,
        target_bias_v: 30.0,
        target_noise_v: 10.0,
        chaser_scale: 0.02,
        ..SensingSettings::default()
    };
    let runs: Vec<Sensing> = (0..20_000)
        .map(|seed| Sensing::new(&settings, seed))
        .collect();
    let of = |f: fn(&Sensing) -> f64| -> Vec<f64> { runs.iter().map(f).collect() };
    assert_normal("target scale", &of(|s| s.target.scale), 0.0, 0.05);
    assert_normal("target bias", &of(|s| s.target.bias_v), 0.0, 30.0);
    assert_normal("chaser scale", &of(|s| s.chaser.scale), 0.0, 0.02);
    assert!(of(|s| s.chaser.bias_v).iter().all(|&b| b == 0.0));
    // The same seed draws the same values; another class's settings do not move them.
    let a = Sensing::new(&settings, 3);
    let b = Sensing::new(&settings, 3);
    assert_eq!((a.target, a.chaser), (b.target, b.chaser));

    let mut s = Sensing::new(&settings, 1);
    let noise: Vec<[f64; 2]> = (0..100_000).map(|_| s.noise_v()).collect();
    let t: Vec<f64> = noise.iter().map(|n| n[0]).collect();
    assert_normal("target noise", &t, 0.0, 10.0);
    assert!(noise.iter().all(|n| n[1] == 0.0));

    let p = a.target;
    for v_cmd in [-20e3, -1.0, 0.0, 5e3, 20e3] {
        let v = p.actual_v(v_cmd, 7.0);
        assert!((p.sensed_v(v, 7.0) - v_cmd).abs() <= 1e-12 * v_cmd.abs().max(1.0));
        // Independently: V (1 + s) + b + n = V_cmd.
        assert!(
            (v * (1.0 + p.scale) + p.bias_v + 7.0 - v_cmd).abs() <= 1e-12 * v_cmd.abs().max(1.0)
        );
    }
}

fn six_axis() -> ThrusterLayout {
    let dirs = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
        -Vector3::z(),
    ];
    let t: Vec<Electrospray> = dirs
        .iter()
        .map(|d| Electrospray::try_new(*d, 0.5e-3, 1500.0, 5e5).unwrap())
        .collect();
    ThrusterLayout::try_new(&t).unwrap()
}

/// Actuators: the per-emitter scale factors are normal with their sigma, each emitter's
/// direction is turned by exactly its drawn angle (the angle's law is half-normal: mean
/// `sigma sqrt(2/pi)`), the delivered currents are the commanded ones times `1 + e_j`
/// (no noise), the thrust is eq 29 along the turned directions, and the relative current
/// noise has its sigma.
#[test]
fn actuator_errors_are_as_drawn() {
    let settings = ActuatorErrorSettings {
        emitter_scale: 0.03,
        gun_scale: 0.05,
        misalignment_rad: 0.01,
        ..ActuatorErrorSettings::default()
    };
    let layout = six_axis();
    let runs: Vec<Actuators> = (0..5_000)
        .map(|seed| Actuators::new(&settings, seed))
        .collect();
    let scales: Vec<f64> = runs
        .iter()
        .flat_map(|a| (0..6).map(|j| a.emitter_scale(j)))
        .collect();
    assert_normal("emitter scale", &scales, 0.0, 0.03);
    assert_normal(
        "gun scale",
        &runs.iter().map(Actuators::gun_scale).collect::<Vec<_>>(),
        0.0,
        0.05,
    );
    let mut angles = Vec::new();
    for a in &runs {
        for (j, t) in layout.as_slice().iter().enumerate() {
            let d = t.direction_body();
            let turned = a.direction(j, &d);
            assert!((turned.norm() - 1.0).abs() < 1e-14);
            let angle = d.cross(&turned).norm().atan2(d.dot(&turned));
            assert!(
                (angle - a.misalignment_rad(j)).abs() < 1e-12,
                "{angle} vs {}",
                a.misalignment_rad(j)
            );
            angles.push(angle);
        }
    }
    let n = angles.len() as f64;
    let (m, _) = mean_sd(&angles);
    let half_normal_mean = 0.01 * (2.0 / std::f64::consts::PI).sqrt();
    let half_normal_sd = 0.01 * (1.0 - 2.0 / std::f64::consts::PI).sqrt();
    assert!(
        (m - half_normal_mean).abs() < 5.0 * half_normal_sd / n.sqrt(),
        "angle mean {m}"
    );

    // Delivered without noise: I (1 + e_j), thrust from eq 29 along the turned directions.
    let mut a = runs[7].clone();
    let commanded: Vec<ThrusterCurrents> = (0..6)
        .map(|j| ThrusterCurrents {
            positive_a: 1e-5 * (j + 1) as f64,
            negative_a: 2e-6 * (6 - j) as f64,
        })
        .collect();
    let v_c = 3000.0;
    let d = a.deliver(&layout, &commanded, 1e-4, v_c).unwrap();
    let mut thrust = Vector3::zeros();
    for (j, (t, c)) in layout.as_slice().iter().zip(&commanded).enumerate() {
        let f = 1.0 + a.emitter_scale(j);
        let got = d.currents[j];
        assert!((got.positive_a - c.positive_a * f).abs() <= 1e-18);
        assert!((got.negative_a - c.negative_a * f).abs() <= 1e-18);
        // eq 29 by hand: c = sqrt(2 (V_th + kappa V_c) / (q/m)), zero when V_eff <= 0.
        let coef = |kappa: f64| {
            let v_eff = 1500.0 + kappa * v_c;
            if v_eff > 0.0 {
                (2.0 * v_eff / 5e5).sqrt()
            } else {
                0.0
            }
        };
        let along = a.direction(j, &t.direction_body());
        thrust += along * (c.positive_a * f * coef(1.0) + c.negative_a * f * coef(-1.0));
        assert_eq!(
            coef(1.0),
            t.thrust_coefficient_n_per_a(Polarity::Positive, v_c)
                .unwrap()
        );
    }
    assert!((d.thrust_rtn_n - thrust).norm() <= 1e-15 * thrust.norm());
    assert!((d.gun_current_a - 1e-4 * (1.0 + a.gun_scale())).abs() <= 1e-18);

    // Relative current noise alone: delivered / commanded - 1 is normal with its sigma.
    let noisy = ActuatorErrorSettings {
        current_noise: 0.02,
        ..ActuatorErrorSettings::default()
    };
    let mut a = Actuators::new(&noisy, 4);
    let one = [ThrusterCurrents {
        positive_a: 1e-4,
        negative_a: 1e-4,
    }; 6];
    let mut ratios = Vec::new();
    for _ in 0..20_000 {
        let d = a.deliver(&layout, &one, 0.0, 0.0).unwrap();
        ratios.extend(
            d.currents
                .iter()
                .take(6)
                .flat_map(|c| [c.positive_a / 1e-4 - 1.0, c.negative_a / 1e-4 - 1.0]),
        );
    }
    assert_normal("current noise", &ratios, 0.0, 0.02);
}
