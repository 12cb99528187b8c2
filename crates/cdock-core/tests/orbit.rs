//! Orbit conversions and Gauss equations against independent computations: round trips
//! over random orbits, Basilisk reference vectors, and a finite-difference Jacobian.

use std::f64::consts::PI;

use cdock_core::constants::MU_EARTH_M3_S2 as MU;
use cdock_core::math::wrap_pi;
use cdock_core::orbit::frames::rtn_axes;
use cdock_core::orbit::gauss::{gauss_matrix, relative_mee};
use cdock_core::orbit::{CartesianState, ClassicalElements, Mee, OrbitError};
use nalgebra::{Vector3, Vector6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

// Tolerances in units of the double epsilon EPS = 2.2e-16, each about ten times the worst
// error this file measures (so a change of formula that loses a few bits still passes, one
// that loses a digit fails):
/// Round trips over the random orbits (p relative; f, g absolute; L, rad; the Cartesian
/// position and velocity relative to their norms): measured worst 47 EPS (velocity of
/// rv -> MEE -> rv, e = 0.95), p 28 EPS, f, g, L 10 EPS.
const ROUND_TRIP_REL: f64 = 512.0 * f64::EPSILON;
/// Against Basilisk's `elem2rv` (tests/data/elements.csv, an independent code): r and v
/// relative to their norms, p relative, f, g and L absolute. Measured worst 4 EPS
/// (rv -> MEE of the rows; `Mee::from_classical` reproduces the file's MEE, which are
/// the same closed formulas, bit for bit).
const BASILISK_REL: f64 = 32.0 * f64::EPSILON;
/// h, k near the retrograde singularity: the conversion from a Cartesian state amplifies
/// round-off by the condition 1 + h^2 + k^2 = sec^2(i/2) (2.5e4 at i = 179 deg), so h and
/// k are checked to this times max(1, |h|, |k|) (1 + h^2 + k^2). Measured worst 2.3 EPS
/// (round trips; the Basilisk rows 0.12 EPS, the i = 170 deg row).
const HK_COND_REL: f64 = 32.0 * f64::EPSILON;
/// The classical round trip (a relative, e absolute, angles rad) of orbits with e >= 0.01
/// and 0.01 <= i <= 3.1 rad: measured worst 8 EPS (nu, two ulps of an angle near 2 pi).
const CLASSICAL_TOL: f64 = 64.0 * f64::EPSILON;

/// A random closed orbit: e up to 0.95, i up to 179 deg, with exactly circular,
/// near-circular, exactly equatorial and near-equatorial cases over-represented.
fn random_classical(rng: &mut ChaCha8Rng) -> ClassicalElements {
    let e = match rng.random_range(0..6) {
        0 => 0.0,
        1 => 10f64.powf(rng.random_range(-12.0..-4.0)),
        _ => rng.random_range(0.0..0.95),
    };
    let i_deg: f64 = match rng.random_range(0..6) {
        0 => 0.0,
        1 => 10f64.powf(rng.random_range(-10.0..-2.0)),
        _ => rng.random_range(0.0..179.0),
    };
    // Perigee above 6500 km, apogee up to ~ 4e8 m.
    let rp = rng.random_range(6.5e6..5e7);
    let a = rp / (1.0 - e);
    ClassicalElements::try_new(
        a,
        e,
        i_deg.to_radians(),
        rng.random_range(0.0..2.0 * PI),
        rng.random_range(0.0..2.0 * PI),
        rng.random_range(0.0..2.0 * PI),
    )
    .unwrap()
}

/// Asserts two element sets agree: p to `rel` relative, f, g and L (modulo 2 pi) to `rel`
/// absolute, h, k to [`HK_COND_REL`] max(1, |h|, |k|) (1 + h^2 + k^2) absolute.
fn assert_mee_close(a: &Mee, b: &Mee, rel: f64, what: &str) {
    let d = relative_mee(a, b);
    let hk_scale = 1f64.max(a.h().abs()).max(a.k().abs());
    let hk_tol = HK_COND_REL * hk_scale * (1.0 + a.h() * a.h() + a.k() * a.k());
    assert!(
        d[0].abs() <= rel * a.p_m(),
        "{what}: p {} vs {}",
        a.p_m(),
        b.p_m()
    );
    assert!(
        d[1].abs() <= rel && d[2].abs() <= rel,
        "{what}: f,g {a:?} vs {b:?}"
    );
    assert!(
        d[3].abs() <= hk_tol && d[4].abs() <= hk_tol,
        "{what}: h,k {a:?} vs {b:?}"
    );
    assert!(
        d[5].abs() <= rel,
        "{what}: L {} vs {}",
        a.l_rad(),
        b.l_rad()
    );
}

fn assert_vec_close(a: &Vector3<f64>, b: &Vector3<f64>, rel: f64, what: &str) {
    assert!((a - b).norm() <= rel * a.norm(), "{what}: {a:?} vs {b:?}");
}

#[test]
fn mee_cartesian_and_classical_round_trips_over_10000_orbits() {
    let mut rng = ChaCha8Rng::seed_from_u64(20261213);
    for n in 0..10_000 {
        let c = random_classical(&mut rng);
        let m = Mee::from_classical(&c).unwrap();

        let s = m.to_cartesian(MU).unwrap();
        let m2 = Mee::from_cartesian(&s, MU).unwrap();
        assert_mee_close(&m, &m2, ROUND_TRIP_REL, &format!("MEE->rv->MEE #{n} {c:?}"));

        let s2 = m2.to_cartesian(MU).unwrap();
        assert_vec_close(&s.r_m, &s2.r_m, ROUND_TRIP_REL, "rv->MEE->rv position");
        assert_vec_close(&s.v_mps, &s2.v_mps, ROUND_TRIP_REL, "rv->MEE->rv velocity");

        let c2 = m.to_classical().unwrap();
        let m3 = Mee::from_classical(&c2).unwrap();
        assert_mee_close(
            &m,
            &m3,
            ROUND_TRIP_REL,
            &format!("MEE->coe->MEE #{n} {c:?}"),
        );
    }
}

#[test]
fn classical_angles_survive_the_round_trip_where_defined() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..2000 {
        let c = ClassicalElements::try_new(
            rng.random_range(7e6..4e7),
            rng.random_range(0.01..0.9),
            rng.random_range(0.01..3.1),
            rng.random_range(0.0..2.0 * PI),
            rng.random_range(0.0..2.0 * PI),
            rng.random_range(0.0..2.0 * PI),
        )
        .unwrap();
        let back = Mee::from_classical(&c).unwrap().to_classical().unwrap();
        assert!((back.a_m - c.a_m).abs() <= CLASSICAL_TOL * c.a_m);
        assert!((back.e - c.e).abs() <= CLASSICAL_TOL);
        assert!((back.i_rad - c.i_rad).abs() <= CLASSICAL_TOL);
        for (x, y) in [
            (back.raan_rad, c.raan_rad),
            (back.argp_rad, c.argp_rad),
            (back.nu_rad, c.nu_rad),
        ] {
            assert!(wrap_pi(x - y).abs() <= CLASSICAL_TOL, "{c:?} -> {back:?}");
        }
    }
}

/// One row of `tests/data/elements.csv` (Basilisk 2.12.1 `elem2rv`; see its README).
#[derive(serde::Deserialize)]
struct ElementsRow {
    name: String,
    mu: f64,
    a: f64,
    e: f64,
    i: f64,
    #[serde(rename = "RAAN")]
    raan: f64,
    argp: f64,
    nu: f64,
    rx: f64,
    ry: f64,
    rz: f64,
    vx: f64,
    vy: f64,
    vz: f64,
    p: f64,
    f: f64,
    g: f64,
    h: f64,
    k: f64,
    #[serde(rename = "L")]
    l: f64,
}

fn reference_rows() -> Vec<ElementsRow> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/elements.csv");
    let rows: Vec<ElementsRow> = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(path)
        .unwrap()
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap();
    assert!(rows.len() >= 15, "reference file has {} rows", rows.len());
    rows
}

#[test]
fn conversions_reproduce_basilisk_reference_vectors() {
    for row in reference_rows() {
        let c =
            ClassicalElements::try_new(row.a, row.e, row.i, row.raan, row.argp, row.nu).unwrap();
        let m = Mee::from_classical(&c).unwrap();
        let reference = Mee::try_new(row.p, row.f, row.g, row.h, row.k, row.l).unwrap();
        assert_mee_close(&reference, &m, BASILISK_REL, &row.name);

        let s = m.to_cartesian(row.mu).unwrap();
        let r_ref = Vector3::new(row.rx, row.ry, row.rz);
        let v_ref = Vector3::new(row.vx, row.vy, row.vz);
        assert_vec_close(&r_ref, &s.r_m, BASILISK_REL, &format!("{} r", row.name));
        assert_vec_close(&v_ref, &s.v_mps, BASILISK_REL, &format!("{} v", row.name));

        let from_ref =
            Mee::from_cartesian(&CartesianState::try_new(r_ref, v_ref).unwrap(), row.mu).unwrap();
        assert_mee_close(
            &reference,
            &from_ref,
            BASILISK_REL,
            &format!("{} rv->MEE", row.name),
        );
    }
}

/// Column j of `A` is the rate of the elements per unit RTN acceleration along axis j,
/// i.e. d(Delta)/d(v) C e_j. Central differences of `Mee::from_cartesian` under velocity
/// kicks of 1e-3 m/s check it, to 4e-7 of the size of each row: the worst difference
/// measured over these 500 orbits is 4.3e-8 of the row (truncation and round-off of the
/// quotient: the kick is up to 1e-5 of the slow apogee speeds of e = 0.95 orbits), and the
/// bound is ten times that. Rows that (nearly) vanish, such as the L row of a
/// near-equatorial orbit, are below what a difference quotient resolves: there the bound
/// is the quotient's round-off floor, 16 ulp of the element's scale divided by the kick.
#[test]
fn gauss_matrix_is_the_jacobian_of_the_elements_under_rtn_velocity_kicks() {
    const KICK_MPS: f64 = 1e-3;
    const JACOBIAN_REL: f64 = 4e-7;
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    for _ in 0..500 {
        let m = Mee::from_classical(&random_classical(&mut rng)).unwrap();
        let s = m.to_cartesian(MU).unwrap();
        let axes = rtn_axes(&s).unwrap();
        let a = gauss_matrix(&m, MU).unwrap();
        for j in 0..3 {
            let dv = axes.column(j) * KICK_MPS;
            let plus =
                Mee::from_cartesian(&CartesianState::try_new(s.r_m, s.v_mps + dv).unwrap(), MU)
                    .unwrap();
            let minus =
                Mee::from_cartesian(&CartesianState::try_new(s.r_m, s.v_mps - dv).unwrap(), MU)
                    .unwrap();
            let fd: Vector6<f64> = relative_mee(&plus, &minus) / (2.0 * KICK_MPS);
            let hk_scale = 1f64.max(m.h().abs()).max(m.k().abs());
            let element_scale = [m.p_m(), 1.0, 1.0, hk_scale, hk_scale, 2.0 * PI];
            for i in 0..6 {
                // Each row has its own unit: compare against that row's size.
                let scale = a.row(i).norm();
                let floor = 16.0 * f64::EPSILON * element_scale[i] / KICK_MPS;
                assert!(
                    (fd[i] - a[(i, j)]).abs() <= (JACOBIAN_REL * scale).max(floor),
                    "A[{i},{j}] = {} vs finite difference {} for {m:?}",
                    a[(i, j)],
                    fd[i]
                );
            }
        }
    }
}

#[test]
fn bad_orbits_are_typed_errors() {
    assert!(matches!(
        Mee::try_new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        Err(OrbitError::NonPositiveSemiLatusRectum { .. })
    ));
    assert!(matches!(
        Mee::try_new(-7e6, 0.0, 0.0, 0.0, 0.0, 0.0),
        Err(OrbitError::NonPositiveSemiLatusRectum { .. })
    ));
    assert!(matches!(
        Mee::try_new(7e6, 0.8, 0.6, 0.0, 0.0, 0.0),
        Err(OrbitError::NotClosed { .. })
    ));
    assert!(matches!(
        Mee::try_new(7e6, f64::NAN, 0.0, 0.0, 0.0, 0.0),
        Err(OrbitError::NonFinite { .. })
    ));
    assert!(matches!(
        Mee::try_new(7e6, 0.0, 0.0, f64::INFINITY, 0.0, 0.0),
        Err(OrbitError::NonFinite { .. })
    ));
    assert!(matches!(
        ClassicalElements::try_new(7e6, 1.0, 0.1, 0.0, 0.0, 0.0),
        Err(OrbitError::NotClosed { .. })
    ));
    assert!(matches!(
        ClassicalElements::try_new(7e6, -0.1, 0.1, 0.0, 0.0, 0.0),
        Err(OrbitError::NotClosed { .. })
    ));
    assert!(matches!(
        ClassicalElements::try_new(-7e6, 0.1, 0.1, 0.0, 0.0, 0.0),
        Err(OrbitError::NonPositiveSemiMajorAxis { .. })
    ));
    assert!(matches!(
        ClassicalElements::try_new(7e6, 0.1, PI, 0.0, 0.0, 0.0),
        Err(OrbitError::InclinationOutOfRange { .. })
    ));
    assert!(matches!(
        ClassicalElements::try_new(7e6, 0.1, -0.1, 0.0, 0.0, 0.0),
        Err(OrbitError::InclinationOutOfRange { .. })
    ));

    // Retrograde equatorial (i = 180 deg): h and k are infinite.
    let retro =
        CartesianState::try_new(Vector3::new(7e6, 0.0, 0.0), Vector3::new(0.0, -7.5e3, 0.0))
            .unwrap();
    assert!(matches!(
        Mee::from_cartesian(&retro, MU),
        Err(OrbitError::InclinationOutOfRange { .. })
    ));
    // Hyperbolic and rectilinear states, zero radius, bad mu.
    let hyper =
        CartesianState::try_new(Vector3::new(7e6, 0.0, 0.0), Vector3::new(0.0, 12e3, 0.0)).unwrap();
    assert!(matches!(
        Mee::from_cartesian(&hyper, MU),
        Err(OrbitError::NotClosed { .. })
    ));
    let radial =
        CartesianState::try_new(Vector3::new(7e6, 0.0, 0.0), Vector3::new(1e3, 0.0, 0.0)).unwrap();
    assert!(matches!(
        Mee::from_cartesian(&radial, MU),
        Err(OrbitError::ZeroAngularMomentum { .. })
    ));
    assert!(matches!(
        CartesianState::try_new(Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)),
        Err(OrbitError::ZeroRadius { .. })
    ));
    assert!(matches!(
        CartesianState::try_new(Vector3::new(f64::NAN, 0.0, 0.0), Vector3::zeros()),
        Err(OrbitError::NonFinite { .. })
    ));
    let m = Mee::try_new(7e6, 0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    assert!(matches!(
        m.to_cartesian(-1.0),
        Err(OrbitError::NonPositiveMu { .. })
    ));
    assert!(matches!(
        gauss_matrix(&m, f64::NAN),
        Err(OrbitError::NonFinite { .. })
    ));

    // Messages name the value and the allowed range.
    let msg = Mee::try_new(7e6, 0.8, 0.6, 0.0, 0.0, 0.0)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("e = 1") && msg.contains("[0, 1)"), "{msg}");
}

/// `Mee::try_new` accepts exactly the elements its definition does: all six finite, `p >
/// 0` and `e = sqrt(f^2 + g^2) < 1` (the square root computed here, as the definition
/// states it), at the circle's edge to the last ulp and on random points around it; and
/// names the first failing check.
#[test]
fn try_new_accepts_exactly_its_definition_at_the_edge() {
    let below_one = 1.0 - f64::EPSILON / 2.0; // the largest double below 1
    let mut pairs = vec![
        (below_one, 0.0),
        (1.0, 0.0),
        (1.0 + f64::EPSILON, 0.0),
        (0.0, -below_one),
        (0.6, 0.8),
        (-0.6, 0.8),
        (0.8, 0.6),
        (
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ),
        (1e-300, below_one),
        (0.0, 0.0),
        (-0.0, -0.0),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for _ in 0..20_000 {
        // Points within a few ulps of the unit circle, and anywhere in the square.
        let angle = rng.random_range(-PI..PI);
        let radius = 1.0 + f64::EPSILON * f64::from(rng.random_range(-4_i32..=4));
        pairs.push((radius * angle.cos(), radius * angle.sin()));
        pairs.push((rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5)));
    }
    let (mut closed, mut open) = (0, 0);
    for (f, g) in pairs {
        let e = (f * f + g * g).sqrt();
        match Mee::try_new(7e6, f, g, 0.1, -0.2, 3.0) {
            Ok(m) => {
                assert!(e < 1.0, "accepted f = {f:e}, g = {g:e}, e = {e:e}");
                assert_eq!(m.to_vector(), Vector6::new(7e6, f, g, 0.1, -0.2, 3.0));
                closed += 1;
            }
            Err(OrbitError::NotClosed { e: reported }) => {
                assert!(!(e < 1.0), "refused f = {f:e}, g = {g:e}, e = {e:e}");
                assert_eq!(reported.to_bits(), e.to_bits());
                open += 1;
            }
            Err(other) => panic!("f = {f:e}, g = {g:e}: {other}"),
        }
    }
    assert!(
        closed > 5_000 && open > 5_000,
        "{closed} closed, {open} open"
    );
    // The first failing check names its value: non-finite ones in the order p, f, g, h,
    // k, L, before the sign of p and the eccentricity.
    let names = ["p (m)", "f", "g", "h", "k", "L (rad)"];
    for (i, name) in names.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = [-1.0, 2.0, 0.0, 0.0, 0.0, 0.0];
            x[i] = bad;
            match Mee::try_new(x[0], x[1], x[2], x[3], x[4], x[5]) {
                Err(OrbitError::NonFinite(n)) => assert_eq!(n.name, *name),
                other => panic!("{name} = {bad}: {other:?}"),
            }
        }
    }
    assert!(matches!(
        Mee::try_new(-0.0, 2.0, 0.0, 0.0, 0.0, 0.0),
        Err(OrbitError::NonPositiveSemiLatusRectum { .. })
    ));
}
