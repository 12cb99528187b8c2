//! The scenario build (`cdock_core::scenario::build`): every key reaches the runtime
//! object it configures, the shipped files build exactly the demo, and bad values name
//! their key.
#![cfg(feature = "scenario")]

use cdock_core::allocation::{AllocatorKind, Objective};
use cdock_core::control::{AnyController, Controller};
use cdock_core::coulomb::CoulombModel;
use cdock_core::demo::{demo, hybrid};
use cdock_core::scenario::build::*;
use cdock_core::scenario::spec::*;
use cdock_core::scenario::{BUILTIN_TOML, PER_AXIS_TOML};
use cdock_core::scenario::{ErrorKind, Scenario};
use cdock_core::sim::{Actuation, FinalPotentials};
use cdock_core::thruster::{Electrospray, GunKind};
use nalgebra::Vector3;

/// `scenarios/per_axis.toml` and `demo()` are the same scenario, bit for bit: the two
/// cannot drift.
#[test]
fn per_axis_toml_builds_exactly_the_demo() {
    let d = demo().unwrap();
    let built = Scenario::from_toml_str(PER_AXIS_TOML)
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(built.config, d.config);
    assert_eq!(built.limit, Some(d.limit));
    assert_eq!(
        built.controller,
        AnyController::Ptsmc(d.controller(true).unwrap())
    );
    match &built.controller {
        AnyController::Ptsmc(c) => assert_eq!(*c.params(), d.ptsmc),
        AnyController::Lyapunov(_) => panic!("the demo is PTSMC"),
    }
    assert_eq!(*built.controller.reference(), d.reference);
    assert!(built.warnings.is_empty(), "{:?}", built.warnings);
    let check = built.authority.unwrap();
    assert!(!check.exceeded);
}

/// The built-in scenario (`scenarios/hybrid.toml`) and `hybrid()` are the same scenario,
/// bit for bit: allocated actuation (the demo's `demo_actuation(20 kV)`, constructed
/// there by hand), the PTSMC unlimited (the allocator is the limit, so the pre-flight
/// check has no authority) and no warning.
#[test]
fn the_builtin_toml_builds_exactly_the_hybrid_demo() {
    let d = hybrid().unwrap();
    assert!(matches!(d.config.actuation, Actuation::Allocated(_)));
    let built = Scenario::from_toml_str(BUILTIN_TOML)
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(built.config, d.config);
    assert_eq!(built.limit, None);
    assert_eq!(
        built.controller,
        AnyController::Ptsmc(d.controller(false).unwrap())
    );
    assert_eq!(*built.controller.reference(), d.reference);
    assert!(built.warnings.is_empty(), "{:?}", built.warnings);
    let check = built.authority.unwrap();
    assert_eq!(check.authority_mps2, None);
    assert!(!check.exceeded);
}

/// The defaults are the paper's system: an empty file (or one with only a name) builds
/// the hybrid docking, `hybrid()`, with no warning; `actuator.limit = "thrusters"` alone
/// builds the per-axis demo, `demo()`.
#[test]
fn an_empty_scenario_is_the_hybrid_docking() {
    let h = hybrid().unwrap();
    for text in ["", "name = \"x\"\n"] {
        let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
        assert_eq!(built.config, h.config);
        assert_eq!(built.limit, None);
        assert_eq!(
            built.controller,
            AnyController::Ptsmc(h.controller(false).unwrap())
        );
        assert!(built.warnings.is_empty(), "{:?}", built.warnings);
    }
    let d = demo().unwrap();
    let text = "[actuator]\nlimit = \"thrusters\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert_eq!(built.config, d.config);
    assert_eq!(
        built.controller,
        AnyController::Ptsmc(d.controller(true).unwrap())
    );
}

#[test]
fn out_of_range_values_name_their_key() {
    for (text, path) in [
        ("[orbit.classical]\ne = 1.0", "orbit.classical.e"),
        (
            "[orbit.classical]\ninclination_deg = 180.0",
            "orbit.classical.inclination_deg",
        ),
        ("[chaser]\nmass_kg = -1.0", "chaser.mass_kg"),
        ("[controller.ptsmc]\nt1_s = 0.0", "controller.ptsmc.t1_s"),
        ("[controller.ptsmc]\nq1 = 2.0", "controller.ptsmc.q1"),
        ("[staging]\nstage_mass_kg = 60.0", "staging.stage_mass_kg"),
        ("[simulation]\nrecord_every = 0", "simulation.record_every"),
        (
            "[simulation.integrator]\nrtol = 2.0",
            "simulation.integrator.rtol",
        ),
        (
            "[perturbations.chaser.srp]\nenabled = true\nreflectivity = 3.0",
            "perturbations.chaser.srp.reflectivity",
        ),
        (
            "[target]\nmass_kg = 0.0\n[perturbations.target.drag]\nenabled = true",
            "target.mass_kg",
        ),
        (
            "[chaser]\noffset_lvlh_m = [0.0, -1.5, 0.0]",
            "chaser.offset_lvlh_m",
        ),
        ("[actuator]\nlimit = \"force\"", "actuator.force_max_n"),
        (
            "[orbit.mee]\np_m = 1.0\nf = 0.0\ng = 0.0\nh = 0.0\nk = 0.0\nl_deg = 0.0\n[orbit.classical]\n",
            "orbit.mee",
        ),
    ] {
        let err = Scenario::from_toml_str(text).unwrap_err();
        assert_eq!(err.path, path, "{text}: {err}");
        assert!(err.location.is_some(), "{text}: {err}");
    }
}

/// `actuator.limit = "allocated"` with the default `[allocation]` builds the hybrid
/// demo of `demo::demo_actuation(20e3)` (constructed there by hand, not from the
/// scenario), with the PTSMC unlimited: the allocator is the limit.
#[test]
fn allocated_defaults_are_the_hybrid_demo() {
    let d = demo().unwrap().allocated(20e3).unwrap();
    let text = "[actuator]\nlimit = \"allocated\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert_eq!(built.config, d.config);
    assert_eq!(built.limit, None);
    assert_eq!(
        built.controller,
        AnyController::Ptsmc(d.controller(false).unwrap())
    );
    assert!(built.warnings.is_empty(), "{:?}", built.warnings);
    // Thrusters only: zero potential limits.
    let text = "[actuator]\nlimit = \"allocated\"\n[allocation]\nchaser_voltage_max_v = 0.0\ntarget_voltage_max_v = 0.0\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    let d0 = demo().unwrap().allocated(0.0).unwrap();
    assert_eq!(built.config, d0.config);
}

#[test]
fn every_allocation_setting_reaches_the_allocator() {
    let text = r#"
[geometry]
radius_target_m = 1.5
[actuator]
limit = "allocated"
[actuator.thrusters]
current_max_a = 1e-3
directions_body = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.6, 0.8]]
[allocation]
allocator = "clarabel"
objective = "total_current"
chaser_voltage_max_v = 15e3
target_voltage_max_v = 10e3
gun_weight = 0.5
coulomb_model = "point"
truth_coulomb_model = "two_sphere"
final_distance_m = 4.0
safe_potential_difference_v = 50.0
final_potentials = "equal"
arcing_limit_v = 200.0
environment_current_a = 1e-6
[allocation.gun]
kind = "ion"
beam_energy_ev = 10e3
current_max_a = 1e-3
[allocation.search]
grid_points = 16
tolerance_v = 0.01
"#;
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("not allocated");
    };
    assert_eq!(a.kind, AllocatorKind::Clarabel);
    let c = &a.config;
    assert_eq!(c.objective, Objective::TotalCurrent);
    assert_eq!(c.chaser_voltage_max_v, 15e3);
    assert_eq!(c.target_voltage_max_v, 10e3);
    assert_eq!(c.gun_weight, 0.5);
    assert_eq!(c.coulomb.model(), CoulombModel::PointCharge);
    assert_eq!(a.truth_coulomb.model(), CoulombModel::TwoSphere);
    assert_eq!(c.coulomb.spheres().radius_target_m(), 1.5);
    let t = c.thrusters.as_slice();
    assert_eq!(t.len(), 7);
    assert_eq!(t[6].direction_body(), Vector3::new(0.0, 0.6, 0.8));
    assert!(t.iter().all(|e| e.current_max_a() == 1e-3));
    let g = c.gun.unwrap();
    assert_eq!(
        (g.kind(), g.beam_energy_ev(), g.current_max_a()),
        (GunKind::Ion, 10e3, 1e-3)
    );
    assert_eq!(c.search.grid_points, 16);
    assert_eq!(c.search.tolerance_v, 0.01);
    assert_eq!(
        (
            a.final_distance_m,
            a.safe_potential_difference_v,
            a.arcing_limit_v,
            a.environment_current_a
        ),
        (4.0, 50.0, 200.0, 1e-6)
    );
    assert_eq!(a.final_potentials, FinalPotentials::Equal);
    let none = "[actuator]\nlimit = \"allocated\"\n[allocation.gun]\nkind = \"none\"\n";
    let built = Scenario::from_toml_str(none).unwrap().build().unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("not allocated");
    };
    assert!(a.config.gun.is_none());
    let per = "[actuator]\nlimit = \"allocated\"\n[actuator.thrusters]\ncurrents_max_a = [1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4]\n";
    let built = Scenario::from_toml_str(per).unwrap().build().unwrap();
    let Actuation::Allocated(a) = built.config.actuation else {
        panic!("not allocated");
    };
    let i_max: Vec<f64> = a
        .config
        .thrusters
        .as_slice()
        .iter()
        .map(Electrospray::current_max_a)
        .collect();
    assert_eq!(i_max, [1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4]);
    let wrong =
        "[actuator]\nlimit = \"allocated\"\n[actuator.thrusters]\ncurrents_max_a = [1e-4, 2e-4]\n";
    let err = Scenario::from_toml_str(wrong).unwrap_err();
    assert_eq!(err.path, "actuator.thrusters.currents_max_a");
    assert_eq!(err.kind, ErrorKind::Conflict);
    assert!(
        err.to_string().contains("2 currents for 6 emitters"),
        "{err}"
    );
}

#[test]
fn bad_allocation_values_name_their_key() {
    let allocated = "[actuator]\nlimit = \"allocated\"\n";
    for (text, path) in [
        (
            "[allocation]\nchaser_voltage_max_v = -1.0",
            "allocation.chaser_voltage_max_v",
        ),
        (
            "[allocation]\ntarget_voltage_max_v = nan",
            "allocation.target_voltage_max_v",
        ),
        ("[allocation]\ngun_weight = 0.0", "allocation.gun_weight"),
        (
            "[allocation]\ndebye_length_m = 0.0",
            "allocation.debye_length_m",
        ),
        (
            "[allocation]\ntruth_debye_length_m = -5.0",
            "allocation.truth_debye_length_m",
        ),
        (
            "[allocation]\nfinal_distance_m = -1.0",
            "allocation.final_distance_m",
        ),
        (
            "[allocation]\nsafe_potential_difference_v = -1.0",
            "allocation.safe_potential_difference_v",
        ),
        (
            "[allocation]\narcing_limit_v = inf",
            "allocation.arcing_limit_v",
        ),
        (
            "[allocation]\nenvironment_current_a = nan",
            "allocation.environment_current_a",
        ),
        (
            "[allocation.gun]\ncurrent_max_a = 0.0",
            "allocation.gun.current_max_a",
        ),
        (
            "[allocation.gun]\nbeam_energy_ev = -1.0",
            "allocation.gun.beam_energy_ev",
        ),
        (
            "[allocation.search]\ngrid_points = 2",
            "allocation.search.grid_points",
        ),
        (
            "[allocation.search]\ntolerance_v = 0.0",
            "allocation.search.tolerance_v",
        ),
        (
            "[actuator.thrusters]\ndirections_body = [[1.0, 1.0, 0.0]]",
            "actuator.thrusters.directions_body",
        ),
        (
            "[actuator.thrusters]\ndirections_body = []",
            "actuator.thrusters.directions_body",
        ),
        (
            "[actuator.thrusters]\nv_th_v = 0.0",
            "actuator.thrusters.v_th_v",
        ),
        (
            "[actuator.thrusters]\ndirections_body = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]\n[allocation]\nallocator = \"simplified\"",
            "allocation.allocator",
        ),
    ] {
        let full = format!("{allocated}{text}\n");
        let err = Scenario::from_toml_str(&full).unwrap_err();
        assert_eq!(err.path, path, "{text}: {err}");
        assert_eq!(err.kind, ErrorKind::OutOfRange, "{text}: {err}");
        assert!(err.location.is_some(), "{text}: {err}");
    }
    let thirteen = format!(
        "{allocated}[actuator.thrusters]\ndirections_body = [{}]\n",
        vec!["[1.0, 0.0, 0.0]"; 13].join(", ")
    );
    let err = Scenario::from_toml_str(&thirteen).unwrap_err();
    assert_eq!(err.path, "actuator.thrusters.directions_body", "{err}");
    assert!(err.to_string().contains("13"), "{err}");
}

/// Issue 14 class 8: configurations that could never work are refused before the run,
/// naming the key and the numbers: thrusters that push one way and never back (all along
/// +T; five of the six axes; three orthogonal ones), and an environment current beyond
/// what the emitters and the gun can carry at any potential (with and without a gun).
/// On main each built (`check` said ok) and the run failed or saturated for hours: all
/// along +T ended in a controller failure at t = 52,640 s.
#[test]
fn configurations_that_can_never_work_are_refused_with_a_reason() {
    let allocated = "[actuator]\nlimit = \"allocated\"\n";
    for (text, path, says) in [
        (
            "[actuator.thrusters]\ndirections_body = [[0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]",
            "actuator.thrusters.directions_body",
            "thruster 1 pushes the chaser one way and no combination of the thrusters pushes back along [-0.000, -1.000, -0.000]",
        ),
        (
            "[actuator.thrusters]\ndirections_body = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]",
            "actuator.thrusters.directions_body",
            "thruster 5 pushes",
        ),
        (
            "[actuator.thrusters]\ndirections_body = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
            "actuator.thrusters.directions_body",
            "[-1.000, -0.000, -0.000]",
        ),
        (
            "[allocation]\nenvironment_current_a = 1e-2",
            "allocation.environment_current_a",
            "environment_current_a = 0.01 A must be within [-0.006, 0.003] A",
        ),
        (
            "[allocation]\nenvironment_current_a = -4e-3\n[allocation.gun]\nkind = \"none\"",
            "allocation.environment_current_a",
            "must be within [-0.003, 0.003] A",
        ),
    ] {
        let full = format!("{allocated}{text}\n");
        let err = Scenario::from_toml_str(&full).unwrap_err();
        assert_eq!(err.path, path, "{text}: {err}");
        assert_eq!(err.kind, ErrorKind::OutOfRange, "{text}: {err}");
        assert!(err.location.is_some(), "{text}: {err}");
        assert!(err.to_string().contains(says), "{text}: {err}");
    }
    // Balanced layouts and reachable currents still build: a planar triangle (it cannot
    // push out of its plane, which saturates but cannot run away one way), and the
    // ends of the reachable interval.
    for text in [
        "[actuator.thrusters]\ndirections_body = [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]]",
        "[allocation]\nenvironment_current_a = 3e-3",
        "[allocation]\nenvironment_current_a = -6e-3",
    ] {
        let full = format!("{allocated}{text}\n");
        Scenario::from_toml_str(&full).unwrap().build().unwrap();
    }
    // The simplified allocator ignores the charge balance: no refusal for it.
    let simplified = format!(
        "{allocated}[allocation]\nallocator = \"simplified\"\nenvironment_current_a = 1.0\n"
    );
    Scenario::from_toml_str(&simplified).unwrap();
}

#[test]
fn an_unused_allocation_table_is_a_warning() {
    let text = "[allocation]\nchaser_voltage_max_v = 1e4\n[actuator]\nlimit = \"thrusters\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert_eq!(built.config.actuation, Actuation::Ideal);
    assert!(
        built
            .warnings
            .iter()
            .any(|w| w.to_string().contains("[allocation]")),
        "{:?}",
        built.warnings
    );
}

#[test]
fn a_glide_starts_at_the_chaser_and_ends_at_the_docking_point() {
    let text = "[geometry]\napproach = \"glide\"\nglide_duration_s = 20000.0\n";
    let built = Built::try_from(&Scenario::from_toml_str(text).unwrap()).unwrap();
    let r = built.controller.reference();
    assert_eq!(r.at(0.0).position_m, Vector3::new(0.0, -50.0, 0.0));
    assert_eq!(r.at(20_000.0).position_m, r.geometry().docking_point_m());
    let err = Scenario::from_toml_str("[geometry]\napproach = \"glide\"\n").unwrap_err();
    assert_eq!(err.path, "geometry.glide_duration_s");
    assert_eq!(err.kind, ErrorKind::MissingKey);
}

#[test]
fn conflicting_keys_are_reported() {
    for (text, path) in [
        (
            "[staging]\ninterval_s = 1.0\nmission_duration_s = 2.0",
            "staging.mission_duration_s",
        ),
        (
            "[controller]\nkind = \"lyapunov\"\n[controller.lyapunov]\ntime_constant_s = 1.0\ngains_per_s = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
            "controller.lyapunov.gains_per_s",
        ),
        ("[staging]\ndirection = \"fixed\"", "staging.direction_rtn"),
        (
            "[perturbations.chaser.drag]\nenabled = true\natmosphere = \"single_layer\"",
            "perturbations.chaser.drag.layer_base_altitude_m",
        ),
    ] {
        let err = Scenario::from_toml_str(text).unwrap_err();
        assert_eq!(err.path, path, "{text}: {err}");
    }
}

#[test]
fn lyapunov_and_mee_scenarios_build() {
    let text = "[orbit.mee]\np_m = 42164e3\nf = 0.0\ng = 0.0\nh = 0.0\nk = 0.0\nl_deg = 10.0\n[controller]\nkind = \"lyapunov\"\n[controller.lyapunov]\ntime_constant_s = 1000.0\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert!(matches!(built.controller, AnyController::Lyapunov(_)));
    assert_eq!(built.config.duration_s, LYAPUNOV_DEFAULT_DURATION_S);
    assert!(built.authority.is_none());
}

/// The build's warnings, in their order, and their text: a regression pin of the text
/// itself (the CLI prints it, Python returns it, `summary.json` lists it, so it may not
/// drift), with the numbers it shows computed here: `m1 q1 = 1 x 0.8`, and the demand
/// and authority of the pre-flight check printed to 4 significant digits.
#[test]
fn the_warnings_come_in_order_with_their_text() {
    // Three tables another table's choice leaves unused (thrusters limit, not allocated).
    let text = "[target]\nreaction = \"free\"\n[environment.plasma]\npreset = \"geo_moderate\"\n\
                [allocation]\nchaser_voltage_max_v = 1e4\n[actuator]\nlimit = \"thrusters\"\n";
    let built = Scenario::from_toml_str(text).unwrap().build().unwrap();
    assert_eq!(
        built.warnings,
        [
            Warning::FreeTargetWithoutCoulomb,
            Warning::PlasmaNotUsed,
            Warning::AllocationNotUsed
        ]
    );
    let texts: Vec<String> = built.warnings.iter().map(ToString::to_string).collect();
    assert_eq!(
        texts,
        [
            "target.reaction = \"free\" but actuator.limit is not \"allocated\": there is no Coulomb force, the target keeps its natural orbit",
            "the [environment.plasma] table sets a plasma but actuator.limit is not \"allocated\": no potentials are commanded, it is not used",
            "the [allocation] table is set but actuator.limit is not \"allocated\": it is not used",
        ]
    );

    // A PTSMC unbounded at its settling instant (m1 q1 = 0.8 > 1/2).
    let built = Scenario::from_toml_str("[controller.ptsmc]\nq1 = 0.8\n")
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(
        built.warnings[0],
        Warning::UnboundedAtSettling { m1_q1: 0.8 }
    );
    assert_eq!(
        built.warnings[0].to_string(),
        "controller.ptsmc: m1 q1 = 0.8 > 1/2: the control is unbounded at the settling instant (docs/model.md section 8)"
    );

    // A demand above the per-axis authority of emitters of 1 uA.
    let built = Scenario::from_toml_str(
        "[actuator]\nlimit = \"thrusters\"\n[actuator.thrusters]\ncurrent_max_a = 1e-6\n",
    )
    .unwrap()
    .build()
    .unwrap();
    let check = built.authority.unwrap();
    assert!(check.exceeded, "{check:?}");
    let (demand, authority) = (check.initial_demand_mps2, check.authority_mps2.unwrap());
    assert_eq!(
        built.warnings,
        [Warning::DemandAboveAuthority {
            initial_demand_mps2: demand,
            authority_mps2: authority
        }]
    );
    assert_eq!(
        built.warnings[0].to_string(),
        format!(
            "the closed-form demand at t = 0, {demand:.3e} m/s^2, exceeds the actuator authority {authority:.3e} m/s^2 (smallest axis at m_0): the run will saturate, the T1 + T2 guarantee is void and the run may diverge; lengthen controller.ptsmc.t1_s / t2_s or raise the authority"
        )
    );
}
