//! Tests of `cdock_core::results`.

#[allow(unused_imports)]
use cdock_core::results::*;
#[allow(unused_imports)]
use cdock_core::scenario::*;
use cdock_core::sim::Record;

#[test]
fn floats_round_trip_bit_for_bit() {
    let mut x = 1.234_567_890_123_456_7e-300_f64;
    let mut values = vec![
        0.0,
        -0.0,
        1e-4,
        9.999_999_999_999_999e-5,
        1e15,
        999_999_999_999_999.9,
        0.1 + 0.2,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        -f64::MAX,
        31_820.460_492_846_33,
    ];
    while x < 1e300 {
        values.push(x);
        values.push(-x * 1.000_000_1);
        x *= 7.77;
    }
    for v in values {
        let s = fmt_f64(v);
        let back: f64 = s.parse().unwrap();
        assert_eq!(back.to_bits(), v.to_bits(), "{v:e} -> {s}");
    }
    assert_eq!(fmt_f64(1.5e-7), "1.5e-7");
    assert_eq!(fmt_f64(60.0), "60");
    assert_eq!(fmt_f64(f64::INFINITY), "inf");
}

#[test]
fn header_and_rows_agree() {
    let r = Record {
        t_s: 60.0,
        target_mee: [1.0; 6],
        chaser_mee: [2.0; 6],
        rho_m: [0.0, -50.0, 1e-20],
        rho_dot_mps: [0.0; 3],
        dock_error_m: 1.0,
        xi: [0.0; 6],
        sigma: [0.0; 3],
        u_rtn_mps2: [0.0; 3],
        demand_rtn_mps2: [0.0; 3],
        saturated: true,
        mass_kg: 150.0,
        stage: 2,
        actuator: None,
        plasma: None,
        knowledge: None,
    };
    let csv = timeseries_csv(&[r, r], "ptsmc");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    let n = lines[0].split(',').count();
    assert_eq!(n, 38);
    assert!(lines[1].starts_with("60,0,-50,1e-20,"), "{}", lines[1]);
    assert!(lines[1].contains(",1,150,2,"), "{}", lines[1]);
    assert_eq!(lines[1].split(',').count(), n);
    assert_eq!(timeseries_header(&[r], "lyapunov").len(), n);
    // 38 + 6 Lyapunov names + 2 + 1 + 2 current patterns + 6 + 3 actuator names + 8
    // plasma names (actual potentials, environment currents, target gun, gun powers) + 19
    // knowledge names (navigation 3 + 3, planned, actual and planned Coulomb force 3 each,
    // sensed and true potentials 2 each).
    assert_eq!(all_timeseries_names().len(), n + 6 + 14 + 8 + 19);
}

/// A short run of `actuator.limit = "allocated"` with `allocator = ALLOCATOR`, every
/// control step recorded.
fn short_allocated_run(allocator: &str) -> (RunReport, Vec<Record>) {
    let text = format!(
        "[actuator]\nlimit = \"allocated\"\n[allocation]\nallocator = \"{allocator}\"\n\
         [simulation]\nduration_s = 30.0\nrecord_every = 1\n"
    );
    let loaded = cdock_core::scenario::Loaded::from_text(&text, "<string>", "short").unwrap();
    let result = loaded.run().unwrap();
    (loaded.report(&result), result.records)
}

/// The eq 71 mode warns with the run's largest charge-balance residual, which is the
/// largest `|charge_residual_a|` of the records (every step recorded: an independent
/// path from the records rather than the summary's running maximum), far from zero.
#[test]
fn the_simplified_allocator_warns_with_its_largest_charge_residual() {
    let (report, records) = short_allocated_run("simplified");
    assert_eq!(report.warnings.len(), 1, "{:?}", report.warnings);
    let w = &report.warnings[0];
    assert!(w.contains("keeps no charge balance"), "{w}");
    let from_records = records
        .iter()
        .filter_map(|r| r.actuator)
        .map(|a| a.charge_residual_a.abs())
        .fold(0.0, f64::max);
    assert!(from_records > 1e-5, "residual {from_records} A");
    assert_eq!(report.summary.max_charge_residual_a, from_records);
    let shown = w
        .split("residual of this run is ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .unwrap();
    assert_eq!(shown.parse::<f64>().unwrap(), from_records, "{w}");
    assert!(w.contains("(limit 20000 V)"), "{w}");
}

/// Charge-balanced allocators do not warn (their residual is round-off).
#[test]
fn balanced_allocators_do_not_warn() {
    for allocator in ["active_set", "clarabel"] {
        let (report, _) = short_allocated_run(allocator);
        assert!(
            report.warnings.is_empty(),
            "{allocator}: {:?}",
            report.warnings
        );
        assert!(report.summary.max_charge_residual_a < 1e-9, "{allocator}");
    }
}

/// docs/cli.md documents every column (with its unit and frame).
#[test]
fn every_column_is_documented() {
    let docs = include_str!("../../../../docs/cli.md");
    for c in all_timeseries_names() {
        assert!(
            docs.contains(&format!("| `{c}` |")),
            "docs/cli.md lacks column `{c}`"
        );
    }
}
