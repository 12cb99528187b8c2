//! Closed-loop runs of the demo scenario (docs/model.md section 12): PTSMC with ideal and with
//! limited actuators, the Lyapunov law, stage separations and determinism.

use cdock_core::control::{Controller, Lyapunov, LyapunovParams};
use cdock_core::demo::{DEMO_T_S, demo};
use cdock_core::perturbation::{BoundedDisturbance, DisturbanceParams};
use cdock_core::sim::{Guarantee, Outcome, SimConfig, simulate};
use nalgebra::Vector3;
use rayon::prelude::*;

/// `T1 + T2` of the demo, s.
const GUARANTEE_S: f64 = 2.0 * DEMO_T_S;

#[path = "support/readme.rs"]
mod readme;
use readme::{grouped, readme_says};

/// The README's section of these runs.
const SECTION: &str = "What the controllers achieve";

/// `x > 0` rounded up to two significant digits (an upper bound), as `7.2e-8`.
fn two_digits_up(x: f64) -> String {
    let e = x.log10().floor() as i32;
    let m = (x / 10_f64.powi(e - 1)).ceil() / 10.0;
    format!("{m:.1}e{e}")
}

fn with_disturbance(config: &SimConfig, seed: u64, bound_mps2: f64) -> SimConfig {
    let mut c = *config;
    let params = DisturbanceParams {
        seed,
        bound_m_s2: bound_mps2,
        ..DisturbanceParams::default()
    };
    c.chaser_perturbations.disturbance = Some(BoundedDisturbance::try_new(&params).unwrap());
    c
}

/// Issue 3: with ideal (unlimited) actuators and a disturbance bounded below gamma, the
/// position error is below the docking tolerance before T1 + T2, for 100 seeds.
#[test]
fn ptsmc_ideal_actuators_dock_before_t1_plus_t2_for_100_disturbances() {
    let demo = demo().unwrap();
    let gamma = demo.ptsmc.gamma_mps2;
    let results: Vec<_> = (0..100_u64)
        .into_par_iter()
        .map(|seed| {
            let config = with_disturbance(&demo.config, seed, 0.5 * gamma);
            let mut ctrl = demo.controller(false).unwrap();
            (seed, simulate(&config, &mut ctrl).unwrap().summary)
        })
        .collect();
    let mut latest = 0.0_f64;
    for (seed, s) in &results {
        assert_eq!(s.outcome, Outcome::Docked, "seed {seed}: {s:?}");
        assert!(
            s.end_time_s < GUARANTEE_S,
            "seed {seed}: docked at {} s",
            s.end_time_s
        );
        // The docking event is located where the error crosses the tolerance. rho is the
        // difference of two ECI positions of 4.2e7 m (ulp 7.5e-9 m), so the crossing is
        // resolved to ~1e-8 m: allow 1e-7 m.
        assert!(
            s.final_position_error_m <= demo.config.docking.position_m + 1e-7,
            "seed {seed}: {s:?}"
        );
        assert_eq!(s.guarantee, Guarantee::Held, "seed {seed}");
        latest = latest.max(s.end_time_s);
    }
    println!("ideal PTSMC, 100 disturbances: latest docking {latest:.0} s of {GUARANTEE_S} s");
    readme_says(
        SECTION,
        &format!(
            "100 seeded disturbances of half `gamma`, all dock by {} s",
            grouped(latest.ceil() as u64)
        ),
    );
}

/// Issue 3: with the actuator limit of docs/model.md section 12 (one boosted thruster per
/// axis) and the demo's T1 = T2 = 10 h, the demand is feasible: docks, no collision, the
/// summary says the guarantee held.
#[test]
fn ptsmc_with_actuator_limit_docks_and_the_guarantee_holds() {
    let demo = demo().unwrap();
    let mut ctrl = demo.controller(true).unwrap();
    // The closed-form initial demand is within the authority at the initial mass.
    let a0 = ctrl.initial_demand_mps2(1.0).unwrap();
    let a_max = demo.limit.force_max_n().x / demo.config.chaser_mass_kg;
    assert!(a0 < a_max, "initial demand {a0} vs authority {a_max}");
    let s = simulate(&demo.config, &mut ctrl).unwrap().summary;
    assert_eq!(s.outcome, Outcome::Docked, "{s:?}");
    assert_eq!(s.saturated_steps, 0);
    assert_eq!(s.guarantee, Guarantee::Held);
    assert!(
        s.min_distance_m > 2.0,
        "closest approach {} m",
        s.min_distance_m
    );
    println!(
        "limited PTSMC: docked at {:.0} s, dv {:.3e} m/s, peak demand {:.3e} m/s^2",
        s.end_time_s, s.delta_v_mps, s.peak_demand_mps2
    );
}

/// With T1 = T2 = 1 h the same limit saturates: the run must say the bound is void.
#[test]
fn saturation_is_detected_and_voids_the_guarantee() {
    let demo = demo().unwrap();
    let mut d = demo.clone();
    d.ptsmc = cdock_core::control::PtsmcParams::new(3_600.0, 3_600.0, demo.ptsmc.length_scale_m);
    d.config.duration_s = 7_200.0;
    let mut ctrl = d.controller(true).unwrap();
    let s = simulate(&d.config, &mut ctrl).unwrap().summary;
    assert!(s.saturated_steps > 0);
    assert!(s.saturated_fraction > 0.0 && s.saturated_fraction <= 1.0);
    assert_eq!(s.guarantee, Guarantee::VoidSaturated);
}

/// A run cut short before T1 + T2 (a timeout, never saturated) cannot tell whether the
/// guarantee holds: undecided, not missed. Past T1 + T2 undocked it is missed.
#[test]
fn a_run_shorter_than_the_horizon_leaves_the_guarantee_undecided() {
    let demo = demo().unwrap();
    let mut short = demo.clone();
    short.config.duration_s = 3_600.0;
    let s = simulate(&short.config, &mut short.controller(true).unwrap())
        .unwrap()
        .summary;
    assert_eq!(s.outcome, Outcome::Timeout);
    assert_eq!(s.saturated_steps, 0);
    assert_eq!(s.guarantee, Guarantee::Undecided);
    // The same controller with its horizon shorter than this run, made unable to dock by
    // a position tolerance no trajectory can meet: past T1 + T2 undocked is missed.
    let mut long = demo.clone();
    long.ptsmc = cdock_core::control::PtsmcParams::new(1_000.0, 1_000.0, demo.ptsmc.length_scale_m);
    long.config.duration_s = 3_000.0;
    long.config.docking.position_m = 1e-12;
    let s = simulate(&long.config, &mut long.controller(false).unwrap())
        .unwrap()
        .summary;
    assert_ne!(s.outcome, Outcome::Docked);
    assert_eq!(s.saturated_steps, 0);
    assert_eq!(s.guarantee, Guarantee::Missed, "{s:?}");
}

/// Stage separations happen at exactly n t_s with the mass drop of eq 30 and the
/// separation impulse dv = (m_s / m_after) v_sep toward the target.
#[test]
fn stage_separations_at_exactly_n_ts_with_mass_and_velocity_jumps() {
    let demo = demo().unwrap();
    let mut config = demo.config;
    // A larger v_sep makes the jump stand out from 1 s of control (~1e-6 m/s).
    config.staging.as_mut().unwrap().v_sep_mps = 1e-2;
    config.record_every = 1;
    config.duration_s = 30_000.0;
    let mut ctrl = demo.controller(true).unwrap();
    let r = simulate(&config, &mut ctrl).unwrap();
    let seps = &r.summary.separations;
    assert_eq!(seps.len(), 3);
    for (i, sep) in seps.iter().enumerate() {
        let n = i as u32 + 1;
        assert_eq!(sep.n, n);
        assert_eq!(sep.t_s, f64::from(n) * 9_000.0, "separation {n} time");
        let m_after = 150.0 - 10.0 * f64::from(n);
        assert_eq!(sep.mass_after_kg, m_after);
        let dv = Vector3::from(sep.dv_rtn_mps);
        assert!(
            (dv.norm() - 10.0 * 1e-2 / m_after).abs() < 1e-15,
            "dv {}",
            dv.norm()
        );
        // Recorded instants: the one before the separation and the one at it (after).
        let before = r.records.iter().find(|x| x.t_s == sep.t_s - 1.0).unwrap();
        let after = r.records.iter().find(|x| x.t_s == sep.t_s).unwrap();
        assert_eq!(before.mass_kg, m_after + 10.0);
        assert_eq!(after.mass_kg, m_after);
        assert_eq!(after.stage, n);
        let jump = Vector3::from(after.rho_dot_mps) - Vector3::from(before.rho_dot_mps);
        // Toward the target: rho points from the target to the chaser.
        let toward = -Vector3::from(after.rho_m).normalize();
        assert!(
            (jump - toward * dv.norm()).norm() < 0.02 * dv.norm(),
            "jump {jump} vs {}",
            dv.norm()
        );
    }
}

/// The Lyapunov law of eq 33 with the right pseudo-inverse on the demo: the actuated
/// elements (p, f, g, h, k) converge; the L error is what remains (reported in README).
#[test]
fn lyapunov_converges_in_p_f_g_h_k_and_leaves_l() {
    let demo = demo().unwrap();
    let mut config = demo.config;
    config.staging = None;
    config.duration_s = 5.0 * 86_164.0;
    config.record_every = 3_600;
    // The demo chaser is on the target's circular orbit (a rigid rotation of it), so only
    // L differs. Add an insertion error in the other elements for the law to remove.
    let c = config.chaser.to_vector();
    config.chaser = cdock_core::orbit::Mee::try_new(
        c[0] + 100.0,
        c[1] + 1e-6,
        c[2] - 1e-6,
        c[3] + 1e-6,
        c[4] + 1e-6,
        c[5],
    )
    .unwrap();
    let mut ctrl = Lyapunov::try_new(LyapunovParams::new(2_000.0), demo.reference, None).unwrap();
    let r = simulate(&config, &mut ctrl).unwrap();
    let first = r.records.first().unwrap();
    let last = r.records.last().unwrap();
    let p_scale = first.chaser_mee[0];
    let actuated = |xi: &[f64; 6]| {
        (xi[0] / p_scale)
            .abs()
            .max(xi[1].abs())
            .max(xi[2].abs())
            .max(xi[3].abs())
            .max(xi[4].abs())
    };
    let (e0, e1) = (actuated(&first.xi), actuated(&last.xi));
    println!(
        "Lyapunov: actuated error {e0:.3e} -> {e1:.3e}; L error {:.3e} -> {:.3e} rad; dock error {:.2} -> {:.2} m",
        first.xi[5], last.xi[5], first.dock_error_m, last.dock_error_m
    );
    assert!(e0 > 1e-7, "the run starts with an element error ({e0})");
    // Least squares shares u1, u2 between p, f and g, so they converge over orbits, not
    // at the 2000 s time constant: after five GEO days the error is ~3 % of its start.
    assert!(
        e1 < 0.05 * e0,
        "p, f, g, h, k errors must converge: {e0} -> {e1}"
    );
    let p_err: Vec<f64> = r.records.iter().map(|x| x.xi[0].abs()).collect();
    assert!(
        p_err.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-9)),
        "p error decreases monotonically"
    );
    // L is not actuated (row 6 of A is ~tan(i/2) ~ 4e-4 of the others): the along-track
    // error grows with the residual p error and the chaser never reaches the dock.
    assert!(last.xi[5].abs() > 10.0 * first.xi[5].abs());
    assert_eq!(r.summary.outcome, Outcome::Timeout);
    assert_eq!(r.summary.guarantee, Guarantee::NotApplicable);
    let _ = ctrl.guarantee_time_s();
    let fghk = last.xi[1..5].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    readme_says(
        SECTION,
        &format!(
            "the `p` error is {:.1} m (from {:.0} m) and `f, g, h, k` errors are below {}",
            last.xi[0].abs(),
            first.xi[0].abs(),
            two_digits_up(fghk)
        ),
    );
    readme_says(
        SECTION,
        &format!(
            "the `L` error grows from {:.2e} rad to {:.2e} rad, the chaser drifts to **{:.2} km**",
            first.xi[5].abs(),
            last.xi[5].abs(),
            last.dock_error_m / 1e3
        ),
    );
}

/// Same scenario and seed, same bits.
#[test]
fn runs_are_bit_identical() {
    let demo = demo().unwrap();
    let config = with_disturbance(&demo.config, 7, 5e-9);
    let mut config = config;
    config.duration_s = 5_000.0;
    let a = simulate(&config, &mut demo.controller(true).unwrap()).unwrap();
    let b = simulate(&config, &mut demo.controller(true).unwrap()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_simulation_settings_are_typed_errors() {
    let demo = demo().unwrap();
    for (what, change) in [
        (
            "control period",
            (|c: &mut SimConfig| c.control_period_s = 0.0) as fn(&mut SimConfig),
        ),
        ("duration", |c| c.duration_s = f64::NAN),
        ("record_every", |c| c.record_every = 0),
        ("docking position tolerance", |c| {
            c.docking.position_m = -1.0
        }),
        ("mu", |c| c.mu_m3_s2 = 0.0),
    ] {
        let mut c = demo.config;
        change(&mut c);
        let err = simulate(&c, &mut demo.controller(true).unwrap()).unwrap_err();
        assert!(err.to_string().contains(what), "{what}: {err}");
    }
}

/// A run records at most `MAX_RECORDS` instants: `simulate` refuses a configuration that
/// would record more before its first step (f0c9851 ran it, holding every record in
/// memory), and takes one at the limit.
#[test]
fn runs_that_would_record_more_than_max_records_are_refused() {
    use cdock_core::sim::{MAX_RECORDS, SimError, check_records, record_bound};
    let demo = demo().unwrap();
    let mut c = demo.config;
    c.record_every = 1;
    c.duration_s = 1e6;
    assert_eq!(record_bound(c.duration_s, c.control_period_s, 1), 1e6 + 2.0);
    let err = simulate(&c, &mut demo.controller(true).unwrap()).unwrap_err();
    assert_eq!(
        err,
        SimError::TooManyRecords {
            records: 1e6 + 2.0,
            duration_s: 1e6,
            control_period_s: 1.0,
            record_every: 1,
        }
        .into()
    );
    assert_eq!(MAX_RECORDS, 1_000_000);
    assert!(check_records(999_998.0, 1.0, 1).is_ok());
    assert!(check_records(999_999.0, 1.0, 1).is_err());
    assert!(check_records(59_999_880.0, 1.0, 60).is_ok());
    assert!(check_records(72_000.0, 1e-300, u32::MAX).is_err());
}

/// PTSMC tracking a glide reference (rather than holding the docking point) docks too,
/// before T1 + T2 plus the glide.
#[test]
fn ptsmc_tracking_a_glide_reference_docks() {
    use cdock_core::control::{Approach, Reference};
    let demo = demo().unwrap();
    let mut d = demo.clone();
    let start = Vector3::from(cdock_core::demo::DEMO_OFFSET_LVLH_M);
    d.reference = Reference::try_new(
        *demo.reference.geometry(),
        Approach::Glide {
            start_lvlh_m: start,
            duration_s: 30_000.0,
        },
    )
    .unwrap();
    let mut ctrl = d.controller(true).unwrap();
    let s = simulate(&d.config, &mut ctrl).unwrap().summary;
    assert_eq!(s.outcome, Outcome::Docked, "{s:?}");
    assert_eq!(s.saturated_steps, 0);
    println!(
        "glide: docked at {:.0} s, dv {:.3e} m/s",
        s.end_time_s, s.delta_v_mps
    );
}

/// The run measures docking against its own truth geometry, not the controller's
/// reference: with the truth docking point moved 0.3 m farther out along the axis, every
/// record's docking error is the distance from its `rho` to the moved point (computed here
/// from the record), which differs from the distance to the controller's point.
#[test]
fn records_measure_the_truth_geometry_not_the_controllers() {
    use cdock_core::control::DockingGeometry;
    let d = demo().unwrap();
    let g = *d.reference.geometry();
    let truth = DockingGeometry::try_new(
        g.radius_target_m(),
        g.radius_chaser_m(),
        g.margin_m() + 0.3,
        g.axis_lvlh(),
    )
    .unwrap();
    let config = SimConfig {
        geometry: truth,
        duration_s: 600.0,
        ..d.config
    };
    let r = simulate(&config, &mut d.controller(false).unwrap()).unwrap();
    let (p_truth, p_ctrl) = (truth.docking_point_m(), g.docking_point_m());
    assert!((p_truth - p_ctrl).norm() > 0.29);
    for rec in &r.records {
        let rho = Vector3::from(rec.rho_m);
        let to_truth = (rho - p_truth).norm();
        assert!((rec.dock_error_m - to_truth).abs() <= 1e-12 * to_truth.max(1.0));
        assert!((rec.dock_error_m - (rho - p_ctrl).norm()).abs() > 1e-3);
    }
    let last = r.records.last().unwrap();
    let rho_end = Vector3::from(last.rho_m);
    assert_eq!(r.summary.final_position_error_m, (rho_end - p_truth).norm());
}

/// Allocated actuation: the truth Coulomb model's spheres must be the truth geometry's;
/// a chaser radius that differs is rejected by name, the demo's own passes.
#[test]
fn truth_coulomb_spheres_must_match_the_geometry() {
    use cdock_core::control::DockingGeometry;
    use cdock_core::sim::SimError;
    let h = cdock_core::demo::hybrid().unwrap();
    h.config.validate().unwrap();
    let g = h.config.geometry;
    let other = DockingGeometry::try_new(
        g.radius_target_m(),
        1.5 * g.radius_chaser_m(),
        g.margin_m(),
        g.axis_lvlh(),
    )
    .unwrap();
    let bad = SimConfig {
        geometry: other,
        ..h.config
    };
    match bad.validate() {
        Err(SimError::BadSetting { name, value, .. }) => {
            assert_eq!(name, "truth Coulomb chaser radius");
            assert_eq!(value, g.radius_chaser_m());
        }
        other => panic!("expected a radius mismatch, got {other:?}"),
    }
    // Ideal actuation has no Coulomb model to disagree with.
    let d = demo().unwrap();
    SimConfig {
        geometry: other,
        ..d.config
    }
    .validate()
    .unwrap();
}

/// A controller that raises `flag` at its control step at `at_s` (s): a stand-in for a
/// Ctrl-C watcher that sets the flag at a known step, so the test is deterministic.
struct RaiseAt<'a, C> {
    inner: C,
    flag: &'a std::sync::atomic::AtomicBool,
    at_s: f64,
}

impl<C: Controller> Controller for RaiseAt<'_, C> {
    fn step(
        &mut self,
        input: &cdock_core::control::ControlInput,
    ) -> Result<cdock_core::control::ControlOutput, cdock_core::control::ControlError> {
        if input.t_s >= self.at_s {
            self.flag.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        self.inner.step(input)
    }
    fn reference(&self) -> &cdock_core::control::Reference {
        self.inner.reference()
    }
    fn guarantee_time_s(&self) -> Option<f64> {
        self.inner.guarantee_time_s()
    }
}

/// Issue 14 (class 3): a run polls its cancellation flag before every control step and
/// stops with the typed `SimError::Cancelled` at the next step; main had no way to stop a
/// run (`simulate` ran to its end, 72 000 s of simulated time here). Unset, the flag
/// changes nothing, to the bit.
#[test]
fn a_cancelled_run_stops_at_the_next_control_step_and_an_unset_flag_changes_nothing() {
    use cdock_core::sim::{SimError, simulate_cancellable};
    use std::sync::atomic::AtomicBool;
    let demo = demo().unwrap();
    let mut config = with_disturbance(&demo.config, 3, 5e-9);
    config.duration_s = 3_000.0;
    let never = AtomicBool::new(false);
    let plain = simulate(&config, &mut demo.controller(true).unwrap()).unwrap();
    let polled =
        simulate_cancellable(&config, &mut demo.controller(true).unwrap(), &never).unwrap();
    assert_eq!(plain, polled);

    for at_s in [0.0, 1.0, 250.0, 1234.0] {
        let flag = AtomicBool::new(false);
        let mut ctrl = RaiseAt {
            inner: demo.controller(true).unwrap(),
            flag: &flag,
            at_s,
        };
        let err = simulate_cancellable(&config, &mut ctrl, &flag).unwrap_err();
        let dt = config.control_period_s;
        let expected = (at_s / dt).ceil() * dt + dt;
        assert_eq!(
            err,
            SimError::Cancelled { t_s: expected }.into(),
            "raised at {at_s} s"
        );
    }
    // Set before the start: no step runs.
    let set = AtomicBool::new(true);
    let err = simulate_cancellable(&config, &mut demo.controller(true).unwrap(), &set).unwrap_err();
    assert_eq!(err, SimError::Cancelled { t_s: 0.0 }.into());
    assert!(err.to_string().contains("cancelled at t = 0 s"), "{err}");
}
