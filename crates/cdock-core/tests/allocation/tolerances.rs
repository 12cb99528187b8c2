//! The solvers' tolerances ([`Tolerances`]): every field is checked against its stated
//! range with an error naming it, and a changed value reaches the solvers.

use cdock_core::allocation::Tolerances;

use crate::common::*;

/// The defaults pass, and so does the configuration that holds them.
#[test]
fn the_defaults_validate() {
    assert_eq!(Tolerances::default(), Tolerances::DEFAULT);
    Tolerances::DEFAULT.validate().unwrap();
    let config = demo_config();
    assert_eq!(config.tolerances, Tolerances::DEFAULT);
    config.validate().unwrap();
}

/// Each field set outside its documented range (NaN for every float; zero or negative
/// where it must be positive; 1 for the current ratio, below 1 for the demand cap; zero
/// for every count) fails `validate` and the allocators' constructors with
/// `BadParameter` naming the field, its value and the range.
#[test]
fn every_field_out_of_range_is_named() {
    type Set = fn(&mut Tolerances, f64);
    let floats: [(&str, Set, f64, &str); 28] = [
        (
            "negligible_current_ratio",
            |t, v| t.negligible_current_ratio = v,
            1.0,
            "in [0, 1)",
        ),
        (
            "max_scaled_demand",
            |t, v| t.max_scaled_demand = v,
            0.5,
            ">= 1",
        ),
        (
            "charge_reach_slack",
            |t, v| t.charge_reach_slack = v,
            -1e-12,
            ">= 0",
        ),
        (
            "open_limit_margin_v",
            |t, v| t.open_limit_margin_v = v,
            0.0,
            "> 0",
        ),
        ("gap_rel", |t, v| t.gap_rel = v, -1e-7, ">= 0"),
        ("gap_abs", |t, v| t.gap_abs = v, -1e-18, ">= 0"),
        (
            "unreachable_residual",
            |t, v| t.unreachable_residual = v,
            -1.0,
            ">= 0",
        ),
        ("end_probe_steps", |t, v| t.end_probe_steps = v, 0.0, "> 0"),
        (
            "least_residual_weight",
            |t, v| t.least_residual_weight = v,
            0.0,
            "> 0",
        ),
        ("polish_done", |t, v| t.polish_done = v, 0.0, "> 0"),
        (
            "polish_regularisation",
            |t, v| t.polish_regularisation = v,
            -1.0,
            "> 0",
        ),
        ("qp_feasibility", |t, v| t.qp_feasibility = v, 0.0, "> 0"),
        ("qp_dependence", |t, v| t.qp_dependence = v, 0.0, "> 0"),
        ("qp_zero_row", |t, v| t.qp_zero_row = v, 0.0, "> 0"),
        ("proximal_weight", |t, v| t.proximal_weight = v, 0.0, "> 0"),
        (
            "proximal_tolerance",
            |t, v| t.proximal_tolerance = v,
            0.0,
            "> 0",
        ),
        ("hot_primal", |t, v| t.hot_primal = v, 0.0, "> 0"),
        ("hot_dual", |t, v| t.hot_dual = v, 0.0, "> 0"),
        ("hot_active", |t, v| t.hot_active = v, 0.0, "> 0"),
        (
            "clarabel_tolerance",
            |t, v| t.clarabel_tolerance = v,
            0.0,
            "> 0",
        ),
        (
            "clarabel_residual_weight",
            |t, v| t.clarabel_residual_weight = v,
            0.0,
            "> 0",
        ),
        (
            "clarabel_residual_slack",
            |t, v| t.clarabel_residual_slack = v,
            -1.0,
            ">= 0",
        ),
        (
            "clarabel_residual_floor",
            |t, v| t.clarabel_residual_floor = v,
            -1.0,
            ">= 0",
        ),
        (
            "clarabel_polished",
            |t, v| t.clarabel_polished = v,
            0.0,
            "> 0",
        ),
        ("clarabel_met", |t, v| t.clarabel_met = v, 0.0, "> 0"),
        ("valley_margin", |t, v| t.valley_margin = v, -0.1, ">= 0"),
        ("cone_tolerance", |t, v| t.cone_tolerance = v, 0.0, "> 0"),
        ("cone_residual", |t, v| t.cone_residual = v, 0.0, "> 0"),
    ];
    let expect = |t: Tolerances, field: &str, value: f64, range: &str| {
        let name = format!("tolerances.{field}");
        for err in [t.validate().unwrap_err(), {
            let mut config = demo_config();
            config.tolerances = t;
            ActiveSetAllocator::try_new(config).unwrap_err()
        }] {
            match err {
                AllocationError::BadParameter {
                    name: n,
                    value: v,
                    range: r,
                    ..
                } => {
                    assert_eq!(n, name);
                    assert!(v == value || (v.is_nan() && value.is_nan()), "{n}: {v}");
                    assert_eq!(r, range, "{n}");
                }
                other => panic!("{name}: {other:?}"),
            }
        }
    };
    for (field, set, bad, range) in floats {
        for value in [bad, f64::NAN, f64::INFINITY] {
            let mut t = Tolerances::DEFAULT;
            set(&mut t, value);
            expect(t, field, value, range);
        }
    }
    type SetCount = fn(&mut Tolerances);
    let counts: [(&str, SetCount); 6] = [
        ("max_visits", |t| t.max_visits = 0),
        ("max_brent_iterations", |t| t.max_brent_iterations = 0),
        ("polish_rounds", |t| t.polish_rounds = 0),
        ("proximal_max_iterations", |t| t.proximal_max_iterations = 0),
        ("clarabel_max_iterations", |t| t.clarabel_max_iterations = 0),
        ("golden_max_iterations", |t| t.golden_max_iterations = 0),
    ];
    for (field, set) in counts {
        let mut t = Tolerances::DEFAULT;
        set(&mut t);
        expect(t, field, 0.0, ">= 1");
    }
    // The message names the key, the value and the range.
    let mut t = Tolerances::DEFAULT;
    t.gap_rel = -1e-7;
    assert_eq!(
        t.validate().unwrap_err().to_string(),
        "allocation parameter tolerances.gap_rel = -1e-7 (dimensionless) must be >= 0"
    );
}

/// A changed tolerance reaches the solvers. Without a gun, issue 10's held-back demand
/// has its optimum where a valley runs into an open limit at `|V_c| = V_th`: the search
/// returns the end of that segment, `|V_c| = V_th - margin`, for margins of 1 V (the
/// default), 5 V and 20 V, and no potential of a 10 V grid of fixed-`V_c` solves up to
/// the ends (clarabel's and the active set's own `allocate_at`) does better.
#[test]
fn the_open_limit_margin_moves_the_segment_end() {
    let demand = Demand::new(
        Vector3::new(
            -4.501_085_781_977_423_6e-5,
            4.338_239_926_517_170_5e-5,
            -7.179_262_031_424_73e-6,
        ),
        Vector3::new(
            3.943_457_675_519_837_4,
            1.520_704_890_767_470_3,
            -9.865_190_703_208_485,
        ),
    );
    for margin in [1.0, 5.0, 20.0] {
        let mut config = demo_config();
        config.gun = None;
        config.tolerances.open_limit_margin_v = margin;
        for (name, mut allocator) in allocators(config) {
            let best = allocator.allocate(&demand).unwrap();
            assert_eq!(best.status, AllocationStatus::Feasible, "{name}");
            assert_eq!(
                best.chaser_potential_v.abs(),
                V_TH_V - margin,
                "{name}, {margin} V"
            );
            let end = V_TH_V - margin;
            let (rel, _) = accuracy(name);
            for i in 0..=((2.0 * end / 10.0) as usize) {
                let v = -end + 10.0 * i as f64;
                let a = allocator.allocate_at(&demand, v).unwrap();
                if a.status == AllocationStatus::Feasible {
                    assert!(
                        best.objective <= a.objective * (1.0 + rel),
                        "{name}, {margin} V: {} at {v} V below {}",
                        a.objective,
                        best.objective
                    );
                }
            }
        }
    }
}

/// A thruster counts where its `I_max` is at least the ratio times the largest one
/// ([`AllocatorConfig::carries`]): with the default 1e-9 a thruster of 0.4 times the
/// largest counts, with 0.5 it does not, nor does it carry current then.
#[test]
fn the_negligible_current_ratio_decides_what_counts() {
    let mut config = demo_config();
    assert!(config.carries(0.4 * I_MAX_A));
    config.tolerances.negligible_current_ratio = 0.5;
    assert!(!config.carries(0.4 * I_MAX_A));
    assert!(config.carries(0.5 * I_MAX_A));
    // Six-axis emitters of which the -R one is weak: left out at 0.5, it carries nothing.
    let mut thrusters = Electrospray::six_axis(I_MAX_A, V_TH_V, Q_OVER_M).unwrap();
    thrusters[1] = Electrospray::try_new(-Vector3::x(), 0.4 * I_MAX_A, V_TH_V, Q_OVER_M).unwrap();
    config.thrusters = ThrusterLayout::try_new(&thrusters).unwrap();
    let demand = Demand::new(Vector3::new(-1e-5, 0.0, 0.0), Vector3::new(0.0, -10.0, 0.0));
    for ratio in [Tolerances::DEFAULT.negligible_current_ratio, 0.5] {
        config.tolerances.negligible_current_ratio = ratio;
        let mut allocator = ActiveSetAllocator::try_new(config).unwrap();
        let a = allocator.allocate(&demand).unwrap();
        let weak = a.thruster_currents()[1];
        assert_eq!(
            weak.positive_a + weak.negative_a > 0.0,
            ratio < 0.4,
            "ratio {ratio}: {weak:?}"
        );
    }
}
