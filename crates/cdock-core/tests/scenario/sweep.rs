//! Tests of `cdock_core::scenario::sweep`.

use cdock_core::scenario::paths::lookup;
#[allow(unused_imports)]
use cdock_core::scenario::sweep::*;
#[allow(unused_imports)]
use cdock_core::scenario::*;

fn no_base(_: &str) -> Result<(String, String), String> {
    Err("no base files here".to_owned())
}

const SWEEP: &str = r#"
[sweep]
seed = 7
samples = 3
[[parameter]]
paths = ["controller.ptsmc.t1_s", "controller.ptsmc.t2_s"]
values = [36000, 54000.0]
[[parameter]]
path = "chaser.offset_lvlh_m"
distribution = "normal"
mean = [0.0, -50.0, 0.0]
std = 1.0
[[parameter]]
path = "perturbations.chaser.disturbance.seed"
distribution = "seed"
[[parameter]]
path = "chaser.offset_lvlh_m[2]"
values = [0.5, 1.0]
"#;

#[test]
fn cases_are_a_pure_function_of_the_index() {
    let s = Sweep::parse(SWEEP, "s.toml", "s", no_base).unwrap();
    assert_eq!(s.case_count(), Some(2 * 2 * 3));
    let a: Vec<_> = (0..12).map(|i| s.case(i).values).collect();
    let b: Vec<_> = (0..12).rev().map(|i| s.case(i).values).collect();
    let b: Vec<_> = b.into_iter().rev().collect();
    assert_eq!(a, b);
    // Grid: first parameter slowest.
    assert_eq!(a[0][0], toml::Value::Float(36000.0));
    assert_eq!(a[6][0], toml::Value::Float(54000.0));
    assert_eq!(a[0][3], toml::Value::Float(0.5));
    assert_eq!(a[3][3], toml::Value::Float(1.0));
    // Different cases draw different values.
    assert_ne!(a[0][1], a[1][1]);
    let t = s.case_table(&s.case(4));
    let offset = lookup(&t, "chaser.offset_lvlh_m")
        .unwrap()
        .as_array()
        .unwrap();
    assert_eq!(offset[2], toml::Value::Float(1.0));
    let cells = s.case_cells(&s.case(4));
    assert_eq!(cells.len(), s.parameter_columns().len());
    let drawn = s.case(4).values[1].as_array().unwrap().clone();
    assert_eq!(cells[2..5], drawn);
    assert_eq!(cells[6], toml::Value::Float(1.0));
    assert_eq!(
        s.case_scenario(&s.case(4)).unwrap().chaser.offset_lvlh_m[2],
        1.0
    );
    assert_eq!(
        s.parameter_columns()[2..5],
        [
            "chaser.offset_lvlh_m[0]",
            "chaser.offset_lvlh_m[1]",
            "chaser.offset_lvlh_m[2]"
        ]
    );
}

#[test]
fn unknown_parameter_paths_are_located_and_suggested() {
    let text = "[sweep]\n[[parameter]]\npath = \"controller.ptsmc.t1\"\nvalues = [1.0]\n";
    let err = Sweep::parse(text, "s.toml", "s", no_base).unwrap_err();
    let msg = err.display_in("s.toml");
    assert!(msg.starts_with("s.toml:3:8: error:"), "{msg}");
    assert!(
        msg.contains("did you mean `controller.ptsmc.t1_s`?"),
        "{msg}"
    );
    let err = Sweep::parse("[sweep]\nbase = \"x.toml\"\n", "s.toml", "s", no_base).unwrap_err();
    assert_eq!(err, SweepError::Read("no base files here".to_owned()));
}
