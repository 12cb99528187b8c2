//! `target.reaction`: the target cancels the Coulomb reaction (the paper's assumption,
//! the default) or, `"free"`, feels `-F` with its own mass. Checked against an
//! independent computation: the point-charge force written here from docs/model.md section 3,
//! and each craft's MEE rates against a finite-difference Jacobian `d(MEE)/d(v)` of the
//! Cartesian-to-MEE conversion times its expected acceleration (not the Gauss equations
//! the dynamics use).

use cdock_core::coulomb::{CoulombInteraction, CoulombModel, SpherePair};
use cdock_core::orbit::{CartesianState, Mee};
use cdock_core::scenario::*;
use cdock_core::sim::{Actuation, Dynamics, HeldCommand, STATE_DIM};
use nalgebra::{Matrix6x3, SVector, Vector3, Vector6};

const K_C: f64 = 8.987_551_792_3e9;

/// `d(MEE)/d(v)` at `s` by central differences of the conversion, 1/(m/s) per element.
fn jacobian(s: &CartesianState, mu: f64) -> Matrix6x3<f64> {
    let h = 1e-3;
    let mut j = Matrix6x3::zeros();
    for k in 0..3 {
        let kick = |sign: f64| {
            let mut v = s.v_mps;
            v[k] += sign * h;
            Mee::from_cartesian(
                &CartesianState {
                    r_m: s.r_m,
                    v_mps: v,
                },
                mu,
            )
            .unwrap()
            .to_vector()
        };
        let mut d = kick(1.0) - kick(-1.0);
        // The true longitude wraps; the kicks are tiny, so a jump is 2 pi.
        d[5] =
            (d[5] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        j.set_column(k, &(d / (2.0 * h)));
    }
    j
}

#[test]
fn a_free_target_feels_the_reaction_and_the_relative_acceleration_is_f_over_the_reduced_mass() {
    let (m_c, m_t) = (150.0, 80.0);
    let text = format!(
        "[actuator]\nlimit = \"allocated\"\n[target]\nmass_kg = {m_t}\nreaction = \"free\"\n[chaser]\nmass_kg = {m_c}\noffset_lvlh_m = [3.0, -20.0, 4.0]\n"
    );
    let built = Scenario::from_toml_str(&text).unwrap().build().unwrap();
    let config = built.config;
    let Actuation::Allocated(a) = config.actuation else {
        panic!("allocated")
    };
    assert_eq!(a.target_reaction_mass_kg, Some(m_t));
    let mu = config.mu_m3_s2;
    let (ts, cs) = (
        config.target.to_cartesian(mu).unwrap(),
        config.chaser.to_cartesian(mu).unwrap(),
    );
    let (v_t, v_c) = (-18e3, 12e3);
    let point = CoulombInteraction::try_new(
        SpherePair::try_new(1.0, 1.0).unwrap(),
        CoulombModel::PointCharge,
    )
    .unwrap();
    let dynamics = |reaction: Option<f64>| Dynamics {
        mu,
        target: config.target_perturbations,
        chaser: config.chaser_perturbations,
        command: HeldCommand::Forces {
            thrust_rtn_n: Vector3::zeros(),
            target_potential_v: v_t,
            chaser_potential_v: v_c,
            coulomb: point,
            mass_kg: m_c,
            mass_flow_kg_s: 0.0,
            t_start_s: 0.0,
            target_reaction_mass_kg: reaction,
        },
    };
    let idle = Dynamics {
        command: HeldCommand::Acceleration(Vector3::zeros()),
        ..dynamics(None)
    };
    let mut y = SVector::<f64, STATE_DIM>::zeros();
    y.fixed_rows_mut::<6>(0)
        .copy_from(&config.target.to_vector());
    y.fixed_rows_mut::<6>(6)
        .copy_from(&config.chaser.to_vector());
    let rate = |d: &Dynamics| d.rate(0.0, &y).unwrap();
    let (free, cancelled, none) = (
        rate(&dynamics(Some(m_t))),
        rate(&dynamics(None)),
        rate(&idle),
    );

    // The force on the chaser, from docs/model.md section 3: q = R V / k_c, like signs repel.
    let (q_t, q_c) = (v_t / K_C, v_c / K_C);
    let r = cs.r_m - ts.r_m;
    let f = K_C * q_t * q_c * r / r.norm().powi(3);
    assert!(f.norm() > 1e-6, "{f}");

    let rows = |x: &SVector<f64, STATE_DIM>, at: usize| -> Vector6<f64> {
        x.fixed_rows::<6>(at).into_owned()
    };
    // Each craft's MEE rate change is the Jacobian image of its acceleration: -F/m_t on
    // the target, F/m_c on the chaser, so the relative acceleration is
    // F (1/m_c + 1/m_t). Row by row, to 1e-7 of the row's scale |J_i| |a|, for p, f, g,
    // h, k (rank 3: they fix the whole acceleration); the L row is left out, its only
    // velocity term is the normal one through h sin L - k cos L (~1e-8 of the others
    // here), below what the difference quotient of the conversion resolves.
    let check = |s: &CartesianState, got: Vector6<f64>, a: Vector3<f64>| {
        let j = jacobian(s, mu);
        let want = j * a;
        for i in 0..5 {
            let scale = j.row(i).norm() * a.norm();
            if (got[i] - want[i]).abs() > 1e-7 * scale {
                return Err(format!(
                    "row {i}: {} vs {} (scale {scale:e})",
                    got[i], want[i]
                ));
            }
        }
        Ok(())
    };
    let (a_t, a_c) = (-f / m_t, f / m_c);
    check(&ts, rows(&free, 0) - rows(&none, 0), a_t).unwrap();
    check(&cs, rows(&free, 6) - rows(&none, 6), a_c).unwrap();
    // A reaction with the chaser's mass fails the check: it is not loose.
    assert!(check(&ts, rows(&free, 0) - rows(&none, 0), -f / m_c).is_err());
    // Cancelled (the default): the target keeps its natural orbit, bit for bit.
    assert_eq!(rows(&cancelled, 0), rows(&none, 0));
    assert_eq!(rows(&cancelled, 6), rows(&free, 6));
    println!(
        "|F| = {:.4e} N: |a_t| = {:.4e} m/s^2, relative {:.4e} m/s^2 (cancelled: {:.4e})",
        f.norm(),
        a_t.norm(),
        (a_c - a_t).norm(),
        a_c.norm()
    );
}

#[test]
fn target_reaction_keys_are_checked() {
    let e = Loaded::from_text("[target]\nreaction = \"loose\"\n", "t.toml", "t").unwrap_err();
    assert_eq!(
        (e.kind, e.path.as_str()),
        (ErrorKind::WrongType, "target.reaction")
    );
    // The target mass is checked whatever uses it.
    for text in [
        "[target]\nmass_kg = -1.0\n",
        "[actuator]\nlimit = \"allocated\"\n[target]\nmass_kg = -1.0\nreaction = \"free\"\n",
    ] {
        let e = Loaded::from_text(text, "t.toml", "t").unwrap_err();
        assert_eq!(
            (e.kind, e.path.as_str()),
            (ErrorKind::OutOfRange, "target.mass_kg"),
            "{text}"
        );
    }
    // The default is the paper's, and builds today's run.
    let built = Scenario::from_toml_str(BUILTIN_TOML)
        .unwrap()
        .build()
        .unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("allocated")
    };
    assert_eq!(a.target_reaction_mass_kg, None);
    // A file with a free target and no other key: the defaults are allocated actuation,
    // so the target feels the Coulomb force, without a warning.
    let built = Scenario::from_toml_str("[target]\nreaction = \"free\"\n")
        .unwrap()
        .build()
        .unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("the default actuation is allocated")
    };
    assert!(a.target_reaction_mass_kg.is_some());
    assert!(built.warnings.is_empty(), "{:?}", built.warnings);
    // Without allocated actuation there is no Coulomb force: it says so.
    let built = Scenario::from_toml_str(
        "[target]\nreaction = \"free\"\n[actuator]\nlimit = \"thrusters\"\n",
    )
    .unwrap()
    .build()
    .unwrap();
    assert!(
        built
            .warnings
            .iter()
            .any(|w| w.to_string().contains("target.reaction")),
        "{:?}",
        built.warnings
    );
}
