//! Tests of the perturbation models: J2 against the gradient of its potential, SRP and
//! drag against hand arithmetic, the disturbance's bound and determinism, the RTN
//! helpers, and every invalid parameter.

use cdock_core::Error;
use cdock_core::constants::{J2_EARTH, MU_EARTH_M3_S2, R_EARTH_M};
use cdock_core::orbit::CartesianState;
use cdock_core::orbit::OrbitError;
use cdock_core::perturbation::{
    Atmosphere, AtmosphereLayer, BoundedDisturbance, DisturbanceParams, ExponentialDrag, J2Gravity,
    Perturbation, PerturbationError, PerturbationSet, SolarRadiationPressure,
    eci_to_spacecraft_rtn, spacecraft_rtn_to_eci,
};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn state(r: [f64; 3], v: [f64; 3]) -> CartesianState {
    CartesianState::try_new(Vector3::from(r), Vector3::from(v)).unwrap()
}

/// A random bound orbit-like state: |r| in [r_min, r_max], speed near circular.
fn random_state(rng: &mut ChaCha8Rng, r_min: f64, r_max: f64) -> CartesianState {
    let dir = |rng: &mut ChaCha8Rng| {
        Vector3::new(
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
            rng.random::<f64>() - 0.5,
        )
        .normalize()
    };
    let r = r_min + (r_max - r_min) * rng.random::<f64>();
    let r_hat = dir(rng);
    let mut v_hat = dir(rng);
    v_hat -= r_hat * r_hat.dot(&v_hat);
    let v = (MU_EARTH_M3_S2 / r).sqrt() * (0.8 + 0.4 * rng.random::<f64>());
    CartesianState::try_new(r_hat * r, v_hat.normalize() * v).unwrap()
}

fn rel_err(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

// ---------------------------------------------------------------------------------------
// J2

/// The J2 part of the gravitational potential (positive convention, a = +grad U), m^2/s^2.
fn j2_potential(r: &Vector3<f64>) -> f64 {
    let rn = r.norm();
    let sin_lat = r.z / rn;
    -MU_EARTH_M3_S2 * J2_EARTH * R_EARTH_M * R_EARTH_M / rn.powi(3)
        * 0.5
        * (3.0 * sin_lat * sin_lat - 1.0)
}

#[test]
fn j2_is_the_gradient_of_its_potential() {
    let j2 = J2Gravity::default();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let step_m = 10.0;
    let mut worst = 0.0_f64;
    for _ in 0..200 {
        let s = random_state(&mut rng, R_EARTH_M + 200e3, 45_000e3);
        let a = j2.acceleration_eci(0.0, &s).unwrap();
        let grad = Vector3::from_fn(|i, _| {
            let mut dr = Vector3::zeros();
            dr[i] = step_m;
            (j2_potential(&(s.r_m + dr)) - j2_potential(&(s.r_m - dr))) / (2.0 * step_m)
        });
        // The quotient's round-off, EPS |U| / step relative to |a| ~ 3 |U| / r, is about
        // EPS r / step (1e-9 at 45 000 km; measured at most 1.25 of it), its truncation
        // (step / r)^2 < 3e-12: to 16 EPS r / step.
        let tol = 16.0 * f64::EPSILON * s.r_m.norm() / step_m;
        assert!(
            rel_err(&a, &grad) <= tol,
            "J2 {a} vs finite differences {grad}"
        );
        worst = worst.max(rel_err(&a, &grad));
    }
    eprintln!("J2 vs central differences of the potential: worst relative error {worst:.2e}");
}

#[test]
fn j2_magnitude_in_leo() {
    let j2 = J2Gravity::default();
    let r = R_EARTH_M + 400e3;
    // Equator: |a| = 1.5 mu J2 R^2 / r^4 = 0.01247539 m/s^2 (hand), toward the Earth; the
    // formula to 8 EPS (a few operations in another order), the printed figure to half a
    // unit of its last digit.
    let equator = 1.5 * MU_EARTH_M3_S2 * J2_EARTH * R_EARTH_M.powi(2) / r.powi(4);
    let a = j2
        .acceleration_eci(0.0, &state([r, 0.0, 0.0], [0.0, 7668.6, 0.0]))
        .unwrap();
    assert!(
        (a.norm() / equator - 1.0).abs() <= 8.0 * f64::EPSILON,
        "{}",
        a.norm()
    );
    assert!((a.norm() - 0.012_475_39).abs() <= 0.5e-8, "{}", a.norm());
    assert!(a.x < 0.0 && a.y.abs() < 1e-18 && a.z.abs() < 1e-18);
    // Pole: |a| = 3 mu J2 R^2 / r^4 = 0.02495078 m/s^2, away from the Earth.
    let a = j2
        .acceleration_eci(0.0, &state([0.0, 0.0, r], [7668.6, 0.0, 0.0]))
        .unwrap();
    assert!(
        (a.z / (2.0 * equator) - 1.0).abs() <= 8.0 * f64::EPSILON,
        "{}",
        a.z
    );
    assert!((a.z - 0.024_950_78).abs() <= 0.5e-8, "{}", a.z);
    // Time does not matter.
    let s = state([r, 1e5, 2e6], [0.0, 7000.0, 1000.0]);
    assert_eq!(
        j2.acceleration_eci(0.0, &s).unwrap(),
        j2.acceleration_eci(1e6, &s).unwrap()
    );
}

// ---------------------------------------------------------------------------------------
// Solar radiation pressure

fn srp_example() -> SolarRadiationPressure {
    SolarRadiationPressure {
        reflectivity: 1.5,
        area_m2: 2.0,
        mass_kg: 100.0,
        sun_direction_eci: Vector3::new(1.0, 2.0, -0.5).normalize(),
        ..SolarRadiationPressure::default()
    }
}

#[test]
fn srp_points_away_from_the_sun_with_the_cannonball_magnitude() {
    let srp = srp_example();
    srp.validate().unwrap();
    let s = state([7000e3, 0.0, 0.0], [0.0, 7500.0, 0.0]);
    let a = srp.acceleration_eci(0.0, &s).unwrap();
    // P C_R A / m = 4.56e-6 * 1.5 * 2 / 100 = 1.368e-7 m/s^2 (hand).
    assert!((a.norm() / 1.368e-7 - 1.0).abs() < 1e-12);
    assert!((a.normalize() + srp.sun_direction_eci).norm() < 1e-12);
    assert!(a.dot(&srp.sun_direction_eci) < 0.0);
}

#[test]
fn srp_cylindrical_shadow_switch() {
    let off = srp_example();
    let on = SolarRadiationPressure {
        cylindrical_shadow: true,
        ..off
    };
    let s_hat = off.sun_direction_eci;
    let v = Vector3::new(0.0, 0.0, 7500.0);
    let behind = CartesianState::try_new(-s_hat * 7000e3, v).unwrap();
    let sunlit = CartesianState::try_new(s_hat * 7000e3, v).unwrap();
    // Night side but 1.1 R_E off the Earth-Sun line: outside the cylinder.
    let perp = s_hat.cross(&Vector3::z()).normalize();
    let beside = CartesianState::try_new(-s_hat * 7000e3 + perp * 1.1 * R_EARTH_M, v).unwrap();
    assert_eq!(on.acceleration_eci(0.0, &behind).unwrap(), Vector3::zeros());
    assert!(on.in_shadow(&behind.r_m));
    assert!(off.acceleration_eci(0.0, &behind).unwrap().norm() > 1e-7);
    for s in [sunlit, beside] {
        assert!(!on.in_shadow(&s.r_m));
        assert_eq!(
            on.acceleration_eci(0.0, &s).unwrap(),
            off.acceleration_eci(0.0, &s).unwrap()
        );
    }
}

// ---------------------------------------------------------------------------------------
// Drag

fn drag_example() -> ExponentialDrag {
    ExponentialDrag {
        drag_coefficient: 2.2,
        area_m2: 2.0,
        mass_kg: 100.0,
        ..ExponentialDrag::default()
    }
}

#[test]
fn drag_opposes_the_relative_velocity_with_the_hand_magnitude() {
    let drag = drag_example();
    drag.validate().unwrap();
    // Circular equatorial orbit at 400 km (a table node: rho = 3.725e-12 kg/m^3).
    let r = R_EARTH_M + 400e3;
    let v = (MU_EARTH_M3_S2 / r).sqrt(); // 7668.558 m/s
    let a = drag
        .acceleration_eci(0.0, &state([r, 0.0, 0.0], [0.0, v, 0.0]))
        .unwrap();
    // v_rel = 7668.558 - 7.292115e-5 * 6778137 = 7174.289 m/s;
    // |a| = 0.5 * 3.725e-12 * 2.2 * (2 / 100) * 7174.289^2 = 4.21800e-6 m/s^2 (hand): the
    // formula to 8 EPS, the printed figure to half a unit of its last digit.
    let v_rel = v - 7.292_115e-5 * r;
    let by_hand = 0.5 * 3.725e-12 * 2.2 * (2.0 / 100.0) * v_rel * v_rel;
    assert!(
        (a.norm() / by_hand - 1.0).abs() <= 8.0 * f64::EPSILON,
        "{}",
        a.norm()
    );
    assert!((a.norm() - 4.218_00e-6).abs() <= 0.5e-11, "{}", a.norm());
    assert!(a.y < 0.0 && a.x == 0.0 && a.z == 0.0);

    // Inclined, eccentric-ish state: a is antiparallel to v - omega x r.
    let s = state([5000e3, -4000e3, 2500e3], [3000.0, 5000.0, 4000.0]);
    let a = drag.acceleration_eci(0.0, &s).unwrap();
    let v_rel = s.v_mps - Vector3::new(0.0, 0.0, 7.292_115e-5).cross(&s.r_m);
    assert_eq!(drag.relative_velocity(&s), v_rel);
    assert!((a.normalize() + v_rel.normalize()).norm() < 1e-12);
}

#[test]
fn atmosphere_density_follows_the_table() {
    let table = Atmosphere::ValladoTable;
    // Inside the 400-450 km layer: 3.725e-12 exp(-25 / 58.515) = 2.429841e-12 (hand): the
    // formula to 8 EPS, the printed figure to half a unit of its last digit.
    let rho = table.density_kg_m3(425e3).unwrap();
    let by_hand = 3.725e-12 * (-25.0 / 58.515f64).exp();
    assert!((rho / by_hand - 1.0).abs() <= 8.0 * f64::EPSILON, "{rho}");
    assert!((rho - 2.429_841e-12).abs() <= 0.5e-18, "{rho}");
    assert_eq!(table.density_kg_m3(0.0).unwrap(), 1.225);
    // Density decreases with altitude across all layers up to GEO.
    let mut previous = f64::INFINITY;
    for h_km in (0..2000).map(|k| f64::from(k) * 20.0) {
        let rho = table.density_kg_m3(h_km * 1e3).unwrap();
        assert!(rho > 0.0 && rho < previous, "at {h_km} km");
        previous = rho;
    }
    let single = Atmosphere::SingleLayer(AtmosphereLayer {
        base_altitude_m: 400e3,
        density_kg_m3: 4e-12,
        scale_height_m: 60e3,
    });
    single.validate().unwrap();
    let rho = single.density_kg_m3(520e3).unwrap();
    assert!((rho / (4e-12 * (-2.0f64).exp()) - 1.0).abs() < 1e-12);
}

#[test]
fn drag_vanishes_at_geo_and_fails_below_ground() {
    let drag = drag_example();
    let r_geo = 42_164e3;
    let v_geo = (MU_EARTH_M3_S2 / r_geo).sqrt();
    let a = drag
        .acceleration_eci(0.0, &state([r_geo, 0.0, 0.0], [0.0, v_geo, 0.0]))
        .unwrap();
    assert!(a.norm() < 1e-60, "{}", a.norm());
    let err = drag
        .acceleration_eci(0.0, &state([R_EARTH_M - 1.0, 0.0, 0.0], [0.0, 7900.0, 0.0]))
        .unwrap_err();
    assert!(matches!(err, PerturbationError::BelowSurface { altitude_m } if altitude_m < 0.0));
    assert!(matches!(
        Atmosphere::ValladoTable.density_kg_m3(-10.0),
        Err(PerturbationError::BelowSurface { .. })
    ));
}

// ---------------------------------------------------------------------------------------
// Bounded disturbance

#[test]
fn disturbance_never_exceeds_its_bound_and_comes_close() {
    let bound = 3e-8;
    let mut times = ChaCha8Rng::seed_from_u64(99);
    let (mut lowest, mut highest) = (1.0_f64, 0.0_f64);
    for seed in 0..20u64 {
        let d = BoundedDisturbance::try_new(&DisturbanceParams {
            seed,
            bound_m_s2: bound,
            ..DisturbanceParams::default()
        })
        .unwrap();
        assert_eq!(d.bound_m_s2(), bound);
        let mut largest = 0.0_f64;
        for _ in 0..100_000 {
            let t = 1e7 * times.random::<f64>();
            let a = d.acceleration_rtn_at(t).unwrap();
            assert!(
                a.norm() <= bound,
                "seed {seed}: |a({t})| = {} > {bound}",
                a.norm()
            );
            largest = largest.max(a.norm());
        }
        assert!(
            largest > 0.7 * bound,
            "seed {seed}: largest |a| = {largest}"
        );
        lowest = lowest.min(largest / bound);
        highest = highest.max(largest / bound);
    }
    eprintln!(
        "disturbance: largest |a| / bound over 1e5 times: {lowest:.3} to {highest:.3} (20 seeds)"
    );
}

#[test]
fn disturbance_is_reproducible_and_depends_on_the_seed() {
    let params = DisturbanceParams {
        seed: 7,
        ..DisturbanceParams::default()
    };
    let a = BoundedDisturbance::try_new(&params).unwrap();
    let b = BoundedDisturbance::try_new(&params).unwrap();
    let c = BoundedDisturbance::try_new(&DisturbanceParams { seed: 8, ..params }).unwrap();
    let s = state([42_164e3, 0.0, 0.0], [0.0, 3074.7, 0.0]);
    let mut differs = 0;
    for k in 0..1000 {
        let t = f64::from(k) * 37.3;
        let (va, vb, vc) = (
            a.acceleration_rtn_at(t).unwrap(),
            b.acceleration_rtn_at(t).unwrap(),
            c.acceleration_rtn_at(t).unwrap(),
        );
        for (x, y) in va.iter().zip(vb.iter()) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
        if (va - vc).norm() > 1e-3 * params.bound_m_s2 {
            differs += 1;
        }
        // The trait's RTN value is the same function of time.
        assert_eq!(a.acceleration_rtn(t, &s).unwrap(), va);
    }
    assert!(
        differs > 990,
        "seeds 7 and 8 agree at {} of 1000 times",
        1000 - differs
    );
    // Smooth in time: a tiny time step changes it by a tiny amount.
    let da = (a.acceleration_rtn_at(1000.0 + 1e-3).unwrap()
        - a.acceleration_rtn_at(1000.0).unwrap())
    .norm();
    // |da/dt| <= bound * 2 pi f_max.
    assert!(da <= params.bound_m_s2 * 2.0 * core::f64::consts::PI * params.f_max_hz * 1e-3);
}

// ---------------------------------------------------------------------------------------
// RTN helpers and the set

#[test]
fn rtn_components_rotate_back_to_eci() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let models: [&dyn Perturbation; 4] = [
        &J2Gravity::default(),
        &srp_example(),
        &drag_example(),
        &BoundedDisturbance::try_new(&DisturbanceParams::default()).unwrap(),
    ];
    for _ in 0..100 {
        let s = random_state(&mut rng, R_EARTH_M + 300e3, 42_164e3);
        // RTN axes built by hand.
        let r_hat = s.r_m.normalize();
        let n_hat = s.r_m.cross(&s.v_mps).normalize();
        let t_hat = n_hat.cross(&r_hat);
        for model in models {
            let a_eci = model.acceleration_eci(100.0, &s).unwrap();
            let a_rtn = model.acceleration_rtn(100.0, &s).unwrap();
            let by_hand = Vector3::new(a_eci.dot(&r_hat), a_eci.dot(&t_hat), a_eci.dot(&n_hat));
            assert!((a_rtn - by_hand).norm() <= 1e-12 * a_eci.norm());
            let back = r_hat * a_rtn.x + t_hat * a_rtn.y + n_hat * a_rtn.z;
            assert!((back - a_eci).norm() <= 1e-12 * a_eci.norm());
            let back = spacecraft_rtn_to_eci(&s, &a_rtn).unwrap();
            assert!((back - a_eci).norm() <= 1e-12 * a_eci.norm());
            assert!(
                (eci_to_spacecraft_rtn(&s, &a_eci).unwrap() - a_rtn).norm() <= 1e-12 * a_eci.norm()
            );
        }
    }
    // No RTN frame for rectilinear motion.
    let radial = state([7000e3, 0.0, 0.0], [10.0, 0.0, 0.0]);
    assert!(matches!(
        J2Gravity::default().acceleration_rtn(0.0, &radial),
        Err(PerturbationError::Orbit(
            OrbitError::ZeroAngularMomentum { .. }
        ))
    ));
}

#[test]
fn perturbation_set_sums_the_selected_models() {
    let disturbance = BoundedDisturbance::try_new(&DisturbanceParams::default()).unwrap();
    let set = PerturbationSet {
        j2: Some(J2Gravity::default()),
        drag: Some(drag_example()),
        srp: Some(srp_example()),
        disturbance: Some(disturbance),
    };
    set.validate().unwrap();
    let s = state([R_EARTH_M + 500e3, 1e5, 3e5], [100.0, 7500.0, 900.0]);
    let t = 321.0;
    let sum_rtn = J2Gravity::default().acceleration_rtn(t, &s).unwrap()
        + drag_example().acceleration_rtn(t, &s).unwrap()
        + srp_example().acceleration_rtn(t, &s).unwrap()
        + disturbance.acceleration_rtn(t, &s).unwrap();
    let total_rtn = set.acceleration_rtn(t, &s).unwrap();
    assert!((total_rtn - sum_rtn).norm() <= 1e-14 * sum_rtn.norm());
    let total_eci = set.acceleration_eci(t, &s).unwrap();
    assert!(
        (spacecraft_rtn_to_eci(&s, &total_rtn).unwrap() - total_eci).norm()
            <= 1e-14 * total_eci.norm()
    );
    // Nothing selected: zero.
    assert_eq!(
        PerturbationSet::default().acceleration_rtn(t, &s),
        Ok(Vector3::zeros())
    );

    // A stage separation halves the mass: drag and SRP double.
    let mut staged = PerturbationSet {
        j2: None,
        disturbance: None,
        ..set
    };
    let before = staged.acceleration_eci(t, &s).unwrap();
    staged.set_mass_kg(50.0).unwrap();
    let after = staged.acceleration_eci(t, &s).unwrap();
    assert!(rel_err(&after, &(before * 2.0)) < 1e-12);
    assert!(matches!(
        staged.set_mass_kg(0.0),
        Err(PerturbationError::NonPositiveMass { .. })
    ));
    assert_eq!(staged.drag.unwrap().mass_kg, 50.0);
}

// ---------------------------------------------------------------------------------------
// Invalid parameters

#[test]
fn invalid_parameters_give_typed_errors() {
    use PerturbationError as E;
    let srp = srp_example();
    let check = |p: SolarRadiationPressure| p.validate().unwrap_err();
    assert!(
        matches!(check(SolarRadiationPressure { area_m2: -1.0, ..srp }), E::NonPositiveArea { area_m2 } if area_m2 == -1.0)
    );
    assert!(matches!(
        check(SolarRadiationPressure {
            area_m2: f64::NAN,
            ..srp
        }),
        E::NonPositiveArea { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            mass_kg: 0.0,
            ..srp
        }),
        E::NonPositiveMass { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            mass_kg: -5.0,
            ..srp
        }),
        E::NonPositiveMass { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            reflectivity: 0.9,
            ..srp
        }),
        E::ReflectivityOutOfRange { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            reflectivity: 2.1,
            ..srp
        }),
        E::ReflectivityOutOfRange { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            reflectivity: f64::NAN,
            ..srp
        }),
        E::ReflectivityOutOfRange { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            pressure_n_m2: f64::INFINITY,
            ..srp
        }),
        E::NonFinite { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            pressure_n_m2: 0.0,
            ..srp
        }),
        E::NonPositive { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            sun_direction_eci: Vector3::new(1.0, 1.0, 0.0),
            ..srp
        }),
        E::SunDirectionNotUnit { .. }
    ));
    assert!(matches!(
        check(SolarRadiationPressure {
            sun_direction_eci: Vector3::new(f64::NAN, 0.0, 0.0),
            ..srp
        }),
        E::NonFinite { .. }
    ));

    let drag = drag_example();
    let check = |p: ExponentialDrag| p.validate().unwrap_err();
    assert!(matches!(
        check(ExponentialDrag {
            area_m2: -2.0,
            ..drag
        }),
        E::NonPositiveArea { .. }
    ));
    assert!(matches!(
        check(ExponentialDrag {
            mass_kg: 0.0,
            ..drag
        }),
        E::NonPositiveMass { .. }
    ));
    assert!(matches!(
        check(ExponentialDrag {
            drag_coefficient: 0.0,
            ..drag
        }),
        E::NonPositiveDragCoefficient { .. }
    ));
    assert!(matches!(
        check(ExponentialDrag {
            earth_rate_rad_s: f64::NAN,
            ..drag
        }),
        E::NonFinite { .. }
    ));
    let bad_layer = Atmosphere::SingleLayer(AtmosphereLayer {
        base_altitude_m: 0.0,
        density_kg_m3: 1.0,
        scale_height_m: -1.0,
    });
    assert!(matches!(
        check(ExponentialDrag {
            atmosphere: bad_layer,
            ..drag
        }),
        E::NonPositive { .. }
    ));

    let j2 = J2Gravity::default();
    assert!(matches!(
        J2Gravity {
            mu_m3_s2: -1.0,
            ..j2
        }
        .validate(),
        Err(E::Orbit(OrbitError::NonPositiveMu { .. }))
    ));
    assert!(matches!(
        J2Gravity { j2: f64::NAN, ..j2 }.validate(),
        Err(E::NonFinite { .. })
    ));
    assert!(matches!(
        J2Gravity { r_eq_m: 0.0, ..j2 }.validate(),
        Err(E::NonPositive { .. })
    ));

    let params = DisturbanceParams::default();
    let check = |p: DisturbanceParams| BoundedDisturbance::try_new(&p).unwrap_err();
    assert!(matches!(
        check(DisturbanceParams {
            bound_m_s2: 0.0,
            ..params
        }),
        E::NonPositive { .. }
    ));
    assert!(matches!(
        check(DisturbanceParams {
            bound_m_s2: f64::NAN,
            ..params
        }),
        E::NonFinite { .. }
    ));
    assert!(matches!(
        check(DisturbanceParams {
            f_min_hz: 0.0,
            ..params
        }),
        E::InvalidBand { .. }
    ));
    assert!(matches!(
        check(DisturbanceParams {
            f_min_hz: 1e-2,
            f_max_hz: 1e-3,
            ..params
        }),
        E::InvalidBand { .. }
    ));
    assert!(matches!(
        check(DisturbanceParams {
            f_max_hz: f64::INFINITY,
            ..params
        }),
        E::InvalidBand { .. }
    ));
    let d = BoundedDisturbance::try_new(&params).unwrap();
    assert!(matches!(
        d.acceleration_rtn_at(f64::NAN),
        Err(E::NonFinite { .. })
    ));

    // The set reports its first invalid member, and as a crate error.
    let set = PerturbationSet {
        srp: Some(SolarRadiationPressure {
            mass_kg: 0.0,
            ..srp
        }),
        ..PerturbationSet::default()
    };
    assert!(matches!(set.validate(), Err(E::NonPositiveMass { .. })));
    // Used without validation, a zero mass gives an error, never an infinite or NaN value.
    let s = state([7000e3, 0.0, 0.0], [0.0, 7500.0, 0.0]);
    assert!(matches!(
        set.acceleration_rtn(0.0, &s),
        Err(E::NonFinite { .. })
    ));
    // The set returns its own error, which converts into the crate error with `?`.
    assert!(matches!(
        set.acceleration_rtn(0.0, &s).map_err(Error::from),
        Err(Error::Perturbation(E::NonFinite { .. }))
    ));

    // Messages carry the value and the allowed range.
    let msg = check(DisturbanceParams {
        f_min_hz: 0.0,
        ..params
    })
    .to_string();
    assert!(msg.contains("Hz") && msg.contains("0 < f_min"), "{msg}");
    let msg = SolarRadiationPressure {
        reflectivity: 2.5,
        ..srp
    }
    .validate()
    .unwrap_err()
    .to_string();
    assert!(msg.contains("2.5") && msg.contains("[1, 2]"), "{msg}");
}
