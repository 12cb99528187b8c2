//! The columns of a run's time series: one table that every writer iterates over.
//!
//! `cdock run` writes `timeseries.csv` from it (one CSV column per component, named in
//! [`Column::components`]) and the Python package builds `SimResult.series` from it (one
//! numpy array per [`Column::key`], shape `(N,)` for a scalar column and `(N, k)` for a
//! vector column). A new [`Record`] field becomes a new output column in both by adding
//! one entry to [`COLUMNS`].
//!
//! A run with allocated actuation (`sim::Actuation::Allocated`) also writes
//! [`ACTUATOR_COLUMNS`] (voltages, gun and thruster currents, Coulomb force and thrust),
//! after the others; [`columns_for`] gives the columns of a run's records.

use alloc::vec::Vec;

use super::{ActuatorRecord, Record};
use crate::allocation::MAX_THRUSTERS;

/// What a column's values are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    /// `f64`.
    Float,
    /// A flag, written `0`/`1` in CSV (a bool array in Python).
    Bool,
    /// A count, written as an integer in CSV (int64 in Python).
    Integer,
}

/// One column of the time series (a scalar or a vector quantity).
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Its name in Python's `SimResult.series`, with the unit (`rho_m`, `u_rtn_mps2`).
    pub key: &'static str,
    /// The value type.
    pub ty: ColumnType,
    /// The CSV name of each component, with the unit; one name for a scalar column.
    pub components: &'static [&'static str],
    /// The CSV names under the Lyapunov law, where they differ (the `xi` error is an MEE
    /// error there).
    pub lyapunov_components: Option<&'static [&'static str]>,
    /// Unit and frame (`m, target LVLH`).
    pub unit: &'static str,
    /// What it is.
    pub doc: &'static str,
    /// Whether the components are `[I+, I-]` pairs, one per thruster slot, of which a run
    /// writes only its layout's (`2 n` of the listed names; Python shape `(N, n, 2)`).
    pub per_thruster: bool,
    /// Appends the column's components of one record (flags as 0/1, counts exactly; a
    /// per-thruster column appends its layout's `2 n` currents).
    pub values: fn(&Record, &mut Vec<f64>),
}

impl Column {
    /// Number of components (1 for a scalar column).
    #[must_use]
    pub fn width(&self) -> usize {
        self.components.len()
    }

    /// Whether the column is a vector (Python shape `(N, k)`) rather than a scalar (`(N,)`).
    #[must_use]
    pub fn is_vector(&self) -> bool {
        self.components.len() > 1
    }

    /// The CSV names for controller `kind` (`ptsmc` or `lyapunov`).
    #[must_use]
    pub fn csv_names(&self, kind: &str) -> &'static [&'static str] {
        match (kind, self.lyapunov_components) {
            ("lyapunov", Some(names)) => names,
            _ => self.components,
        }
    }
}

/// Every column, in the order of `timeseries.csv`.
pub const COLUMNS: &[Column] = &[
    Column {
        key: "t_s",
        ty: ColumnType::Float,
        components: &["t_s"],
        lyapunov_components: None,
        unit: "s",
        doc: "time since the start",
        per_thruster: false,
        values: |r, v| v.push(r.t_s),
    },
    Column {
        key: "rho_m",
        ty: ColumnType::Float,
        components: &["rho_r_m", "rho_t_m", "rho_n_m"],
        lyapunov_components: None,
        unit: "m, target LVLH",
        doc: "chaser position relative to the target (radial, transverse = V-bar, normal)",
        per_thruster: false,
        values: |r, v| v.extend(r.rho_m),
    },
    Column {
        key: "rho_dot_mps",
        ty: ColumnType::Float,
        components: &["rho_dot_r_mps", "rho_dot_t_mps", "rho_dot_n_mps"],
        lyapunov_components: None,
        unit: "m/s, target LVLH",
        doc: "chaser velocity relative to the target, seen in the rotating LVLH frame",
        per_thruster: false,
        values: |r, v| v.extend(r.rho_dot_mps),
    },
    Column {
        key: "dock_error_m",
        ty: ColumnType::Float,
        components: &["dock_error_m"],
        lyapunov_components: None,
        unit: "m",
        doc: "distance to the docking point",
        per_thruster: false,
        values: |r, v| v.push(r.dock_error_m),
    },
    Column {
        key: "u_rtn_mps2",
        ty: ColumnType::Float,
        components: &["u_r_mps2", "u_t_mps2", "u_n_mps2"],
        lyapunov_components: None,
        unit: "m/s^2, chaser RTN",
        doc: "commanded acceleration after the actuator limit",
        per_thruster: false,
        values: |r, v| v.extend(r.u_rtn_mps2),
    },
    Column {
        key: "demand_rtn_mps2",
        ty: ColumnType::Float,
        components: &["demand_r_mps2", "demand_t_mps2", "demand_n_mps2"],
        lyapunov_components: None,
        unit: "m/s^2, chaser RTN",
        doc: "the controller's unsaturated demand",
        per_thruster: false,
        values: |r, v| v.extend(r.demand_rtn_mps2),
    },
    Column {
        key: "saturated",
        ty: ColumnType::Bool,
        components: &["saturated"],
        lyapunov_components: None,
        unit: "0/1",
        doc: "whether the limit clipped the demand at this step",
        per_thruster: false,
        values: |r, v| v.push(f64::from(u8::from(r.saturated))),
    },
    Column {
        key: "mass_kg",
        ty: ColumnType::Float,
        components: &["mass_kg"],
        lyapunov_components: None,
        unit: "kg",
        doc: "chaser mass",
        per_thruster: false,
        values: |r, v| v.push(r.mass_kg),
    },
    Column {
        key: "stage",
        ty: ColumnType::Integer,
        components: &["stage"],
        lyapunov_components: None,
        unit: "-",
        doc: "stage separations so far",
        per_thruster: false,
        values: |r, v| v.push(f64::from(r.stage)),
    },
    Column {
        key: "sigma",
        ty: ColumnType::Float,
        components: &["sigma_r_per_s", "sigma_t_per_s", "sigma_n_per_s"],
        lyapunov_components: None,
        unit: "1/s, target LVLH",
        doc: "PTSMC sliding variable (zeros for the Lyapunov law)",
        per_thruster: false,
        values: |r, v| v.extend(r.sigma),
    },
    Column {
        key: "xi",
        ty: ColumnType::Float,
        components: &[
            "xi_p_r",
            "xi_p_t",
            "xi_p_n",
            "xi_v_r_per_s",
            "xi_v_t_per_s",
            "xi_v_n_per_s",
        ],
        lyapunov_components: Some(&["xi_p_m", "xi_f", "xi_g", "xi_h", "xi_k", "xi_l_rad"]),
        unit: "PTSMC: -, 1/s (target LVLH); Lyapunov: MEE error p [m], f, g, h, k, L [rad]",
        doc: "tracking error: PTSMC position error / length scale and its rate; Lyapunov MEE error",
        per_thruster: false,
        values: |r, v| v.extend(r.xi),
    },
    Column {
        key: "target_mee",
        ty: ColumnType::Float,
        components: &[
            "target_p_m",
            "target_f",
            "target_g",
            "target_h",
            "target_k",
            "target_l_rad",
        ],
        lyapunov_components: None,
        unit: "p [m], f, g, h, k, L [rad]",
        doc: "target MEE (L continuous, not wrapped)",
        per_thruster: false,
        values: |r, v| v.extend(r.target_mee),
    },
    Column {
        key: "chaser_mee",
        ty: ColumnType::Float,
        components: &[
            "chaser_p_m",
            "chaser_f",
            "chaser_g",
            "chaser_h",
            "chaser_k",
            "chaser_l_rad",
        ],
        lyapunov_components: None,
        unit: "p [m], f, g, h, k, L [rad]",
        doc: "chaser MEE (L continuous, not wrapped)",
        per_thruster: false,
        values: |r, v| v.extend(r.chaser_mee),
    },
];

/// Names of the per-thruster current components, `[I+, I-]` for each slot in layout order
/// (1-based), as many as [`MAX_THRUSTERS`] allows.
const THRUSTER_CURRENT_NAMES: [&str; 2 * MAX_THRUSTERS] = [
    "i_plus_1_a",
    "i_minus_1_a",
    "i_plus_2_a",
    "i_minus_2_a",
    "i_plus_3_a",
    "i_minus_3_a",
    "i_plus_4_a",
    "i_minus_4_a",
    "i_plus_5_a",
    "i_minus_5_a",
    "i_plus_6_a",
    "i_minus_6_a",
    "i_plus_7_a",
    "i_minus_7_a",
    "i_plus_8_a",
    "i_minus_8_a",
    "i_plus_9_a",
    "i_minus_9_a",
    "i_plus_10_a",
    "i_minus_10_a",
    "i_plus_11_a",
    "i_minus_11_a",
    "i_plus_12_a",
    "i_minus_12_a",
];

/// An actuator record's value, or NaN for a record without one (never written: see
/// [`columns_for`]).
fn actuator<const K: usize>(r: &Record, v: &mut Vec<f64>, f: fn(&ActuatorRecord) -> [f64; K]) {
    v.extend(r.actuator.as_ref().map_or([f64::NAN; K], f));
}

/// The columns of allocated runs only (from [`Record::actuator`]), in CSV order after
/// [`COLUMNS`].
pub const ACTUATOR_COLUMNS: &[Column] = &[
    Column {
        key: "potentials_v",
        ty: ColumnType::Float,
        components: &["chaser_potential_v", "target_potential_v"],
        lyapunov_components: None,
        unit: "V",
        doc: "allocated chaser and target potentials V_c, V_t",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| [a.chaser_potential_v, a.target_potential_v]),
    },
    Column {
        key: "gun_current_a",
        ty: ColumnType::Float,
        components: &["gun_current_a"],
        lyapunov_components: None,
        unit: "A",
        doc: "chaser charge-gun current (0 without a gun)",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| [a.gun_current_a]),
    },
    Column {
        key: "thruster_currents_a",
        ty: ColumnType::Float,
        components: &THRUSTER_CURRENT_NAMES,
        lyapunov_components: None,
        unit: "A",
        doc: "emitter currents [I+, I-] per thruster, layout order (six-axis: +R, -R, +T, -T, +N, -N)",
        per_thruster: true,
        values: |r, v| {
            if let Some(a) = &r.actuator {
                let n = a.thruster_count.min(MAX_THRUSTERS);
                v.extend(a.thruster_currents_a.iter().take(n).flatten());
            }
        },
    },
    Column {
        key: "coulomb_force_rtn_n",
        ty: ColumnType::Float,
        components: &["coulomb_r_n", "coulomb_t_n", "coulomb_n_n"],
        lyapunov_components: None,
        unit: "N, chaser RTN",
        doc: "Coulomb force on the chaser (truth model at the actual geometry)",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| a.coulomb_force_rtn_n),
    },
    Column {
        key: "thrust_force_rtn_n",
        ty: ColumnType::Float,
        components: &["thrust_r_n", "thrust_t_n", "thrust_n_n"],
        lyapunov_components: None,
        unit: "N, chaser RTN",
        doc: "total electrospray thrust on the chaser",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| a.thrust_force_rtn_n),
    },
    Column {
        key: "charge_residual_a",
        ty: ColumnType::Float,
        components: &["charge_residual_a"],
        lyapunov_components: None,
        unit: "A",
        doc: "net current into the chaser left by the allocation (0 = charge balanced)",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| [a.charge_residual_a]),
    },
    Column {
        key: "force_residual_n",
        ty: ColumnType::Float,
        components: &["force_residual_n"],
        lyapunov_components: None,
        unit: "N",
        doc: "norm of the demanded force the allocation could not meet (0 when feasible)",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| [a.force_residual_n]),
    },
    Column {
        key: "mass_flow_kg_s",
        ty: ColumnType::Float,
        components: &["mass_flow_kg_s"],
        lyapunov_components: None,
        unit: "kg/s",
        doc: "propellant flow of all thrusters",
        per_thruster: false,
        values: |r, v| actuator(r, v, |a| [a.mass_flow_kg_s]),
    },
];

/// A plasma record's value, or NaN for a record without one (never written: see
/// [`columns_for`]).
fn plasma<const K: usize>(
    r: &Record,
    v: &mut Vec<f64>,
    f: fn(&super::record::PlasmaRecord) -> [f64; K],
) {
    v.extend(r.plasma.as_ref().map_or([f64::NAN; K], f));
}

/// The columns of allocated runs in a plasma only (from [`Record::plasma`]), in CSV
/// order after [`ACTUATOR_COLUMNS`].
pub const PLASMA_COLUMNS: &[Column] = &[
    Column {
        key: "actual_potentials_v",
        ty: ColumnType::Float,
        components: &["actual_chaser_potential_v", "actual_target_potential_v"],
        lyapunov_components: None,
        unit: "V",
        doc: "potentials the chaser and target settle at in the plasma with the commanded currents (root of each craft's total current)",
        per_thruster: false,
        values: |r, v| plasma(r, v, |p| [p.settled.chaser_v, p.settled.target_v]),
    },
    Column {
        key: "environment_currents_a",
        ty: ColumnType::Float,
        components: &["chaser_environment_a", "target_environment_a"],
        lyapunov_components: None,
        unit: "A",
        doc: "total plasma and photoelectron current on the chaser and the target at their actual potentials (positive raises the potential)",
        per_thruster: false,
        values: |r, v| {
            plasma(r, v, |p| {
                [
                    p.settled.chaser_environment_a,
                    p.settled.target_environment_a,
                ]
            })
        },
    },
    Column {
        key: "target_gun_currents_a",
        ty: ColumnType::Float,
        components: &["target_gun_required_a", "target_gun_current_a"],
        lyapunov_components: None,
        unit: "A",
        doc: "current into the target that holds the commanded V_t against the plasma's, -I_env(V_t) (positive: electrons must leave), and the current its guns emit",
        per_thruster: false,
        values: |r, v| plasma(r, v, |p| [p.target_gun.required_a, p.target_gun.emitted_a]),
    },
    Column {
        key: "gun_powers_w",
        ty: ColumnType::Float,
        components: &["gun_power_w", "target_gun_power_w"],
        lyapunov_components: None,
        unit: "W",
        doc: "beam power I_g E_g of the chaser's gun and of the target's guns",
        per_thruster: false,
        values: |r, v| plasma(r, v, |p| [p.gun_power_w, p.target_gun.power_w]),
    },
];

/// The columns of runs with `[uncertainty]` only (from [`Record::knowledge`]): what the
/// loop knew and planned beside the truth, in CSV order after the others.
pub const KNOWLEDGE_COLUMNS: &[Column] = &[
    Column {
        key: "nav_rho_m",
        ty: ColumnType::Float,
        components: &["nav_rho_x_m", "nav_rho_y_m", "nav_rho_z_m"],
        lyapunov_components: None,
        unit: "m, target LVLH",
        doc: "navigation solution of the relative position (the truth is rho_m)",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.nav_rho_m),
    },
    Column {
        key: "nav_rho_dot_mps",
        ty: ColumnType::Float,
        components: &[
            "nav_rho_dot_x_mps",
            "nav_rho_dot_y_mps",
            "nav_rho_dot_z_mps",
        ],
        lyapunov_components: None,
        unit: "m/s, target LVLH",
        doc: "navigation solution of the relative velocity (the truth is rho_dot_mps)",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.nav_rho_dot_mps),
    },
    Column {
        key: "planned_force_rtn_n",
        ty: ColumnType::Float,
        components: &[
            "planned_force_r_n",
            "planned_force_t_n",
            "planned_force_n_n",
        ],
        lyapunov_components: None,
        unit: "N, chaser RTN",
        doc: "force the step planned (allocated: Coulomb + thrust of its allocation; ideal: mass x command)",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.planned_force_rtn_n),
    },
    Column {
        key: "actual_force_rtn_n",
        ty: ColumnType::Float,
        components: &["actual_force_r_n", "actual_force_t_n", "actual_force_n_n"],
        lyapunov_components: None,
        unit: "N, chaser RTN",
        doc: "force that acted at the control instant, after the delay and the actuator and sensing errors",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.actual_force_rtn_n),
    },
    Column {
        key: "planned_coulomb_force_rtn_n",
        ty: ColumnType::Float,
        components: &[
            "planned_coulomb_force_r_n",
            "planned_coulomb_force_t_n",
            "planned_coulomb_force_n_n",
        ],
        lyapunov_components: None,
        unit: "N, chaser RTN",
        doc: "Coulomb force the step planned (zero for ideal actuation; the actual one is coulomb_force_rtn_n)",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.planned_coulomb_force_rtn_n),
    },
    Column {
        key: "sensed_potentials_v",
        ty: ColumnType::Float,
        components: &["sensed_target_potential_v", "sensed_chaser_potential_v"],
        lyapunov_components: None,
        unit: "V",
        doc: "potentials of the acting command as the loop senses them (target, chaser)",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.sensed_potentials_v),
    },
    Column {
        key: "true_potentials_v",
        ty: ColumnType::Float,
        components: &["true_target_potential_v", "true_chaser_potential_v"],
        lyapunov_components: None,
        unit: "V",
        doc: "potentials the craft actually held (target, chaser)",
        per_thruster: false,
        values: |r, v| knowledge(r, v, |k| k.actual_potentials_v),
    },
];

/// Appends `f` of the record's knowledge (NaN without one).
fn knowledge<const N: usize>(
    r: &Record,
    v: &mut Vec<f64>,
    f: fn(&super::KnowledgeRecord) -> [f64; N],
) {
    v.extend(r.knowledge.as_ref().map_or([f64::NAN; N], f));
}

/// One column of a particular run: the column and how many values it has per record.
#[derive(Debug, Clone, Copy)]
pub struct RunColumn {
    /// The column.
    pub column: &'static Column,
    /// Values per record: the column's width, or `2 n` for a per-thruster column.
    pub width: usize,
}

impl RunColumn {
    /// The CSV names for controller `kind` (`ptsmc` or `lyapunov`), `width` of them.
    #[must_use]
    pub fn csv_names(&self, kind: &str) -> &'static [&'static str] {
        let names = self.column.csv_names(kind);
        names.get(..self.width).unwrap_or(names)
    }

    /// The array shape of the column over `n` records (`(n,)`, `(n, k)`, or `(n, thrusters, 2)`).
    #[must_use]
    pub fn shape(&self, n: usize) -> Vec<usize> {
        if self.column.per_thruster {
            alloc::vec![n, self.width / 2, 2]
        } else if self.column.is_vector() {
            alloc::vec![n, self.width]
        } else {
            alloc::vec![n]
        }
    }
}

/// The columns a run's records fill, in CSV order: [`COLUMNS`], then [`ACTUATOR_COLUMNS`]
/// when every record carries an actuator record (an allocated run; the per-thruster
/// currents cut to the first record's layout). `None` records, or an ideal run, give
/// [`COLUMNS`] only.
#[must_use]
pub fn columns_for(records: &[Record]) -> Vec<RunColumn> {
    let fixed = |column: &'static Column| RunColumn {
        column,
        width: column.width(),
    };
    let mut out: Vec<RunColumn> = COLUMNS.iter().map(fixed).collect();
    let thrusters = match records.first().and_then(|r| r.actuator) {
        Some(a)
            if records.iter().all(|r| {
                r.actuator
                    .is_some_and(|b| b.thruster_count == a.thruster_count)
            }) =>
        {
            Some(a.thruster_count.min(MAX_THRUSTERS))
        }
        _ => None,
    };
    if let Some(thrusters) = thrusters {
        out.extend(ACTUATOR_COLUMNS.iter().map(|column| RunColumn {
            column,
            width: if column.per_thruster {
                2 * thrusters
            } else {
                column.width()
            },
        }));
        if !records.is_empty() && records.iter().all(|r| r.plasma.is_some()) {
            out.extend(PLASMA_COLUMNS.iter().map(fixed));
        }
    }
    if !records.is_empty() && records.iter().all(|r| r.knowledge.is_some()) {
        out.extend(KNOWLEDGE_COLUMNS.iter().map(fixed));
    }
    out
}

/// The column whose [`Column::key`] is `key` (any table).
#[must_use]
pub fn column(key: &str) -> Option<&'static Column> {
    COLUMNS
        .iter()
        .chain(ACTUATOR_COLUMNS)
        .chain(PLASMA_COLUMNS)
        .chain(KNOWLEDGE_COLUMNS)
        .find(|c| c.key == key)
}

/// The values of every column of one record, in the order of `columns` (one CSV row).
#[must_use]
pub fn row(r: &Record, columns: &[RunColumn]) -> Vec<f64> {
    let mut v = Vec::with_capacity(columns.iter().map(|c| c.width).sum());
    for c in columns {
        (c.column.values)(r, &mut v);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record() -> Record {
        Record {
            t_s: 1.0,
            target_mee: [2.0; 6],
            chaser_mee: [3.0; 6],
            rho_m: [4.0; 3],
            rho_dot_mps: [5.0; 3],
            dock_error_m: 6.0,
            xi: [7.0; 6],
            sigma: [8.0; 3],
            u_rtn_mps2: [9.0; 3],
            demand_rtn_mps2: [10.0; 3],
            saturated: true,
            mass_kg: 11.0,
            stage: 12,
            actuator: None,
            plasma: None,
            knowledge: None,
        }
    }

    fn allocated(thrusters: usize) -> Record {
        let mut currents = [[0.0; 2]; MAX_THRUSTERS];
        for (k, c) in currents.iter_mut().enumerate().take(thrusters) {
            *c = [1e-4 * (k as f64 + 1.0), -2e-4 * (k as f64 + 1.0)];
        }
        Record {
            actuator: Some(ActuatorRecord {
                chaser_potential_v: 20e3,
                target_potential_v: -15e3,
                gun_current_a: 1e-3,
                thruster_currents_a: currents,
                thruster_count: thrusters,
                coulomb_force_rtn_n: [1.0, 2.0, 3.0],
                thrust_force_rtn_n: [4.0, 5.0, 6.0],
                charge_residual_a: 1e-13,
                force_residual_n: 0.0,
                mass_flow_kg_s: 7e-10,
            }),
            ..record()
        }
    }

    #[test]
    fn each_column_gives_as_many_values_as_it_has_components() {
        let r = record();
        let columns = columns_for(&[r, r]);
        assert_eq!(
            columns.len(),
            COLUMNS.len(),
            "an ideal run has no actuator columns"
        );
        for c in &columns {
            let mut v = Vec::new();
            (c.column.values)(&r, &mut v);
            assert_eq!(v.len(), c.width, "{}", c.column.key);
            assert_eq!(c.csv_names("lyapunov").len(), c.width, "{}", c.column.key);
        }
        assert_eq!(row(&r, &columns).len(), 38);
        let keys: Vec<&str> = COLUMNS
            .iter()
            .chain(ACTUATOR_COLUMNS)
            .map(|c| c.key)
            .collect();
        let mut unique = keys.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), keys.len(), "duplicate keys");
        assert_eq!(column("stage").map(|c| c.ty), Some(ColumnType::Integer));
        assert!(column("potentials_v").is_some());
    }

    #[test]
    fn allocated_runs_add_the_actuator_columns_cut_to_their_layout() {
        for n in [1, 6, MAX_THRUSTERS] {
            let r = allocated(n);
            let columns = columns_for(&[r, r]);
            assert_eq!(columns.len(), COLUMNS.len() + ACTUATOR_COLUMNS.len());
            let values = row(&r, &columns);
            // 38 fixed, 2 potentials, gun, 2n currents, 3 + 3 forces, 3 scalars.
            assert_eq!(values.len(), 38 + 2 + 1 + 2 * n + 6 + 3, "n = {n}");
            let names: Vec<&str> = columns
                .iter()
                .flat_map(|c| c.csv_names("ptsmc").iter().copied())
                .collect();
            assert_eq!(names.len(), values.len());
            let at = |name: &str| names.iter().position(|x| *x == name).map(|i| values[i]);
            assert_eq!(at("chaser_potential_v"), Some(20e3));
            assert_eq!(at("target_potential_v"), Some(-15e3));
            assert_eq!(at("i_plus_1_a"), Some(1e-4));
            assert_eq!(at(&alloc::format!("i_minus_{n}_a")), Some(-2e-4 * n as f64));
            assert_eq!(at(&alloc::format!("i_plus_{}_a", n + 1)), None);
            assert_eq!(at("coulomb_n_n"), Some(3.0));
            assert_eq!(at("thrust_r_n"), Some(4.0));
            assert_eq!(at("mass_flow_kg_s"), Some(7e-10));
            let currents = columns
                .iter()
                .find(|c| c.column.per_thruster)
                .map(|c| c.shape(5));
            assert_eq!(currents, Some(alloc::vec![5, n, 2]));
        }
        // A mix of records with and without allocation (or of layouts) is not an
        // allocated run: the fixed columns only, never a ragged row.
        assert_eq!(columns_for(&[allocated(6), record()]).len(), COLUMNS.len());
        assert_eq!(
            columns_for(&[allocated(6), allocated(4)]).len(),
            COLUMNS.len()
        );
    }
}
