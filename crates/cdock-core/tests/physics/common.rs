//! Shared helpers, limits and imports of the physics tests.

pub use std::collections::HashMap;

pub use cdock_core::coulomb::{
    CoulombError, CoulombForce, CoulombInteraction, CoulombModel, SpherePair, self_capacitance_f,
};
pub use cdock_core::orbit::CartesianState;
pub use cdock_core::staging::{
    SeparationDirection, StageSchedule, StagingError, interval_from_mission_duration,
};
pub use cdock_core::thruster::{
    ChargeGun, Electrospray, GunKind, Polarity, ThrusterError, charge_balance_residual_a,
    charge_rate_a, net_emitted_current_a, potential_settling_time_s,
};
pub use nalgebra::Vector3;

/// Basilisk's hard-coded Coulomb constant, N m^2/C^2 (tests/data/README.md).
pub const K_C_BASILISK: f64 = 8.99e9;
/// CODATA Coulomb constant, N m^2/C^2, typed from docs/model.md.
pub const K_C_CODATA: f64 = 8.987_551_792_3e9;
/// Agreement with the Basilisk file (msmForceTorque, an independent code), relative:
/// measured worst 8 EPS (q1 of the two-sphere solve, whose d V_t - R_c V_c and
/// d^2 - R_t R_c cancel near contact; the codata columns 2.7 EPS); 64 EPS is eight times
/// that.
pub const REL_TOL_REFERENCE: f64 = 64.0 * f64::EPSILON;
/// Agreement of two floating-point evaluations of the same closed form (a few operations
/// in another order), relative: measured worst 2.3 EPS.
pub const REL_TOL_FORMULA: f64 = 16.0 * f64::EPSILON;

pub fn rel_err(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

pub fn assert_rel(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        rel_err(got, want) <= tol,
        "{what}: got {got:e}, want {want:e}, relative error {:e} > {tol:e}",
        rel_err(got, want)
    );
}

pub const FORCE_CSV: &str = include_str!("../../../../tests/data/electrostatic_force.csv");

/// One data row of the CSV, by column name.
pub struct Row<'a>(pub HashMap<&'a str, &'a str>);

impl Row<'_> {
    pub fn f(&self, column: &str) -> f64 {
        let text = self
            .0
            .get(column)
            .unwrap_or_else(|| panic!("no column {column}"));
        text.parse()
            .unwrap_or_else(|e| panic!("column {column}: {text:?}: {e}"))
    }
    pub fn flag(&self, column: &str) -> bool {
        self.f(column) != 0.0
    }
}

pub fn reference_rows() -> Vec<Row<'static>> {
    let mut lines = FORCE_CSV
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = lines.next().expect("header row").split(',').collect();
    lines
        .map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            assert_eq!(fields.len(), header.len(), "ragged row {line}");
            Row(header.iter().copied().zip(fields).collect())
        })
        .collect()
}

/// Body 1 (target) at the origin, body 2 (chaser) at d u: positions, ECI, m.
pub fn geometry(row: &Row) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let u = Vector3::new(row.f("ux"), row.f("uy"), row.f("uz"));
    (Vector3::zeros(), u * row.f("d"), u)
}

pub fn interaction(r_t: f64, r_c: f64, k_c: f64, model: CoulombModel) -> CoulombInteraction {
    let spheres = SpherePair::try_new(r_t, r_c)
        .and_then(|s| s.with_coulomb_constant(k_c))
        .expect("valid spheres");
    CoulombInteraction::try_new(spheres, model).expect("valid model")
}

pub fn force_of(row: &Row, k_c: f64, model: CoulombModel) -> Result<CoulombForce, CoulombError> {
    let (r_t, r_c, _) = geometry(row);
    interaction(row.f("R1"), row.f("R2"), k_c, model).force(&r_t, &r_c, row.f("V1"), row.f("V2"))
}

/// The demo emitter of docs/model.md section 12: I_max = 0.5 mA, V_th = 1.5 kV, q/m = 5e5 C/kg.
pub fn demo_emitter() -> Electrospray {
    Electrospray::try_new(Vector3::x(), 0.5e-3, 1500.0, 5e5).expect("valid emitter")
}
