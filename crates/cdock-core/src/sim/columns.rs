//! The columns of a run's time series: one table that every writer iterates over.
//!
//! `cdock run` writes `timeseries.csv` from it (one CSV column per component, named in
//! [`Column::components`]) and the Python package builds `SimResult.series` from it (one
//! numpy array per [`Column::key`], shape `(N,)` for a scalar column and `(N, k)` for a
//! vector column). A new [`Record`] field becomes a new output column in both by adding
//! one entry to [`COLUMNS`].

use alloc::vec::Vec;

use super::Record;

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
    /// Appends the column's components of one record (flags as 0/1, counts exactly).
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
        values: |r, v| v.push(r.t_s),
    },
    Column {
        key: "rho_m",
        ty: ColumnType::Float,
        components: &["rho_r_m", "rho_t_m", "rho_n_m"],
        lyapunov_components: None,
        unit: "m, target LVLH",
        doc: "chaser position relative to the target (radial, transverse = V-bar, normal)",
        values: |r, v| v.extend(r.rho_m),
    },
    Column {
        key: "rho_dot_mps",
        ty: ColumnType::Float,
        components: &["rho_dot_r_mps", "rho_dot_t_mps", "rho_dot_n_mps"],
        lyapunov_components: None,
        unit: "m/s, target LVLH",
        doc: "chaser velocity relative to the target, seen in the rotating LVLH frame",
        values: |r, v| v.extend(r.rho_dot_mps),
    },
    Column {
        key: "dock_error_m",
        ty: ColumnType::Float,
        components: &["dock_error_m"],
        lyapunov_components: None,
        unit: "m",
        doc: "distance to the docking point",
        values: |r, v| v.push(r.dock_error_m),
    },
    Column {
        key: "u_rtn_mps2",
        ty: ColumnType::Float,
        components: &["u_r_mps2", "u_t_mps2", "u_n_mps2"],
        lyapunov_components: None,
        unit: "m/s^2, chaser RTN",
        doc: "commanded acceleration after the actuator limit",
        values: |r, v| v.extend(r.u_rtn_mps2),
    },
    Column {
        key: "demand_rtn_mps2",
        ty: ColumnType::Float,
        components: &["demand_r_mps2", "demand_t_mps2", "demand_n_mps2"],
        lyapunov_components: None,
        unit: "m/s^2, chaser RTN",
        doc: "the controller's unsaturated demand",
        values: |r, v| v.extend(r.demand_rtn_mps2),
    },
    Column {
        key: "saturated",
        ty: ColumnType::Bool,
        components: &["saturated"],
        lyapunov_components: None,
        unit: "0/1",
        doc: "whether the limit clipped the demand at this step",
        values: |r, v| v.push(f64::from(u8::from(r.saturated))),
    },
    Column {
        key: "mass_kg",
        ty: ColumnType::Float,
        components: &["mass_kg"],
        lyapunov_components: None,
        unit: "kg",
        doc: "chaser mass",
        values: |r, v| v.push(r.mass_kg),
    },
    Column {
        key: "stage",
        ty: ColumnType::Integer,
        components: &["stage"],
        lyapunov_components: None,
        unit: "-",
        doc: "stage separations so far",
        values: |r, v| v.push(f64::from(r.stage)),
    },
    Column {
        key: "sigma",
        ty: ColumnType::Float,
        components: &["sigma_r_per_s", "sigma_t_per_s", "sigma_n_per_s"],
        lyapunov_components: None,
        unit: "1/s, target LVLH",
        doc: "PTSMC sliding variable (zeros for the Lyapunov law)",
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
        values: |r, v| v.extend(r.chaser_mee),
    },
];

/// The column whose [`Column::key`] is `key`.
#[must_use]
pub fn column(key: &str) -> Option<&'static Column> {
    COLUMNS.iter().find(|c| c.key == key)
}

/// The values of every column of one record, in [`COLUMNS`] order (one CSV row).
#[must_use]
pub fn row(r: &Record) -> Vec<f64> {
    let mut v = Vec::with_capacity(COLUMNS.iter().map(Column::width).sum());
    for c in COLUMNS {
        (c.values)(r, &mut v);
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
        }
    }

    #[test]
    fn each_column_gives_as_many_values_as_it_has_components() {
        let r = record();
        for c in COLUMNS {
            let mut v = Vec::new();
            (c.values)(&r, &mut v);
            assert_eq!(v.len(), c.width(), "{}", c.key);
            assert_eq!(c.csv_names("lyapunov").len(), c.width(), "{}", c.key);
        }
        assert_eq!(row(&r).len(), 38);
        let keys: Vec<&str> = COLUMNS.iter().map(|c| c.key).collect();
        let mut unique = keys.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), keys.len(), "duplicate keys");
        assert_eq!(column("stage").map(|c| c.ty), Some(ColumnType::Integer));
    }
}
