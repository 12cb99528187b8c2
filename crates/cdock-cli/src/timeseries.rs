//! timeseries.csv: one row per recorded control instant. Header names carry the unit
//! (`_m`, `_mps`, `_mps2`, `_per_s`, `_kg`, `_rad`; no suffix = dimensionless); frames:
//! `rho_*` are the chaser relative to the target in target LVLH (r radial, t transverse,
//! n normal), `u_*` / `demand_*` in the chaser RTN frame (docs/cli.md lists every column).

use cdock_core::sim::Record;

use crate::output::fmt_f64;

/// Columns common to both controllers, before the controller's error columns.
const HEAD: &[&str] = &[
    "t_s",
    "rho_r_m",
    "rho_t_m",
    "rho_n_m",
    "rho_dot_r_mps",
    "rho_dot_t_mps",
    "rho_dot_n_mps",
    "dock_error_m",
    "u_r_mps2",
    "u_t_mps2",
    "u_n_mps2",
    "demand_r_mps2",
    "demand_t_mps2",
    "demand_n_mps2",
    "saturated",
    "mass_kg",
    "stage",
    "sigma_r_per_s",
    "sigma_t_per_s",
    "sigma_n_per_s",
];

/// PTSMC error: scaled position error (dimensionless) and its rate (1/s), target LVLH.
const XI_PTSMC: &[&str] = &[
    "xi_p_r",
    "xi_p_t",
    "xi_p_n",
    "xi_v_r_per_s",
    "xi_v_t_per_s",
    "xi_v_n_per_s",
];

/// Lyapunov error: the MEE error `delta - delta_r`.
const XI_LYAPUNOV: &[&str] = &["xi_p_m", "xi_f", "xi_g", "xi_h", "xi_k", "xi_l_rad"];

/// Both craft's MEE.
const TAIL: &[&str] = &[
    "target_p_m",
    "target_f",
    "target_g",
    "target_h",
    "target_k",
    "target_l_rad",
    "chaser_p_m",
    "chaser_f",
    "chaser_g",
    "chaser_h",
    "chaser_k",
    "chaser_l_rad",
];

/// The header for controller `kind` (`ptsmc` or `lyapunov`).
pub fn header(kind: &str) -> Vec<&'static str> {
    let xi = if kind == "lyapunov" {
        XI_LYAPUNOV
    } else {
        XI_PTSMC
    };
    HEAD.iter().chain(xi).chain(TAIL).copied().collect()
}

/// Every column name either controller can write (for the documentation test).
#[cfg(test)]
fn all_columns() -> Vec<&'static str> {
    HEAD.iter()
        .chain(XI_PTSMC)
        .chain(XI_LYAPUNOV)
        .chain(TAIL)
        .copied()
        .collect()
}

fn row(r: &Record) -> Vec<String> {
    let mut v: Vec<f64> = Vec::with_capacity(38);
    v.push(r.t_s);
    v.extend(r.rho_m);
    v.extend(r.rho_dot_mps);
    v.push(r.dock_error_m);
    v.extend(r.u_rtn_mps2);
    v.extend(r.demand_rtn_mps2);
    let mut out: Vec<String> = v.iter().map(|x| fmt_f64(*x)).collect();
    out.push(u8::from(r.saturated).to_string());
    out.push(fmt_f64(r.mass_kg));
    out.push(r.stage.to_string());
    let rest = r
        .sigma
        .iter()
        .chain(&r.xi)
        .chain(&r.target_mee)
        .chain(&r.chaser_mee);
    out.extend(rest.map(|x| fmt_f64(*x)));
    out
}

/// The whole CSV text.
pub fn to_csv(records: &[Record], kind: &str) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header(kind))?;
    for r in records {
        w.write_record(row(r))?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_have_as_many_fields_as_the_header() {
        let r = Record {
            t_s: 0.0,
            target_mee: [1.0; 6],
            chaser_mee: [2.0; 6],
            rho_m: [0.0; 3],
            rho_dot_mps: [0.0; 3],
            dock_error_m: 1.0,
            xi: [0.0; 6],
            sigma: [0.0; 3],
            u_rtn_mps2: [0.0; 3],
            demand_rtn_mps2: [0.0; 3],
            saturated: true,
            mass_kg: 150.0,
            stage: 0,
            actuator: None,
        };
        assert_eq!(row(&r).len(), header("ptsmc").len());
        assert_eq!(row(&r).len(), header("lyapunov").len());
    }

    /// docs/cli.md documents every column (with its unit and frame).
    #[test]
    fn every_column_is_documented() {
        let docs = include_str!("../../../docs/cli.md");
        for c in all_columns() {
            assert!(
                docs.contains(&format!("| `{c}` |")),
                "docs/cli.md lacks column `{c}`"
            );
        }
    }
}
