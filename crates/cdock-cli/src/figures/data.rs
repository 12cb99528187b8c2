//! A results folder read back: its time series (the CSV file) by column and its summary.

use std::collections::HashMap;
use std::path::Path;

use cdock_core::check::Num;
use cdock_core::results::RunReport;

use crate::error::CliError;
use crate::output::ResultsDir;

/// Largest magnitude of a plotted value. `cdock run` writes finite values far below it; a
/// value beyond it (or not finite) means an edited or damaged file, and its column is
/// refused: the figures' padding, log decades and products of two columns stay finite
/// below it.
pub const PLOT_LIMIT: f64 = 1e100;

/// A results folder read back: the time series by column and the summary.
pub struct RunData {
    /// `timeseries.csv`, for messages.
    file: std::path::PathBuf,
    cols: HashMap<String, Vec<f64>>,
    pub(super) summary: RunReport,
}

impl RunData {
    /// Reads `dir/timeseries.csv` and `dir/summary.json`.
    pub fn read(dir: &Path) -> Result<Self, CliError> {
        let bad = |p: &Path, e: &dyn std::fmt::Display| {
            CliError::Input(format!("{}: error: {e}", p.display()))
        };
        let ts = dir.join(ResultsDir::TIMESERIES);
        let mut rdr = csv::Reader::from_path(&ts).map_err(|e| bad(&ts, &e))?;
        let header: Vec<String> = rdr
            .headers()
            .map_err(|e| bad(&ts, &e))?
            .iter()
            .map(str::to_owned)
            .collect();
        let mut cols: HashMap<String, Vec<f64>> =
            header.iter().map(|h| (h.clone(), Vec::new())).collect();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| bad(&ts, &e))?;
            for (h, v) in header.iter().zip(rec.iter()) {
                let x: f64 = v.parse().map_err(|e| bad(&ts, &e))?;
                cols.entry(h.clone()).or_default().push(x);
            }
        }
        if cols.values().all(Vec::is_empty) {
            return Err(CliError::Input(format!(
                "{}: error: no rows after the header: nothing to plot (was the run stopped \
                 before its first record?)",
                ts.display()
            )));
        }
        let sp = dir.join(ResultsDir::SUMMARY);
        let text = std::fs::read_to_string(&sp).map_err(|e| bad(&sp, &e))?;
        let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(&sp, &e))?;
        if let Some((path, x)) = too_large(&value, String::new()) {
            return Err(CliError::Input(format!(
                "{}: error: `{path}` = {} cannot be plotted; the figures need values within \
                 +-{}",
                sp.display(),
                Num(x),
                Num(PLOT_LIMIT)
            )));
        }
        let summary: RunReport = serde_json::from_value(value).map_err(|e| bad(&sp, &e))?;
        Ok(Self {
            file: ts,
            cols,
            summary,
        })
    }

    /// Checks that every column of `names` that is present can be plotted: each value
    /// finite and within +-[`PLOT_LIMIT`].
    ///
    /// # Errors
    /// [`CliError::Input`] naming the file, the column, the line and the value.
    pub(super) fn check(&self, names: &[&str]) -> Result<(), CliError> {
        for name in names {
            let Some(v) = self.cols.get(*name) else {
                continue;
            };
            if let Some((k, x)) = v
                .iter()
                .enumerate()
                .find(|(_, x)| !(x.is_finite() && x.abs() <= PLOT_LIMIT))
            {
                let nan = v.iter().filter(|x| x.is_nan()).count();
                let all_nan = if nan == v.len() {
                    " (every value is NaN)"
                } else {
                    ""
                };
                return Err(CliError::Input(format!(
                    "{}:{}: error: column `{name}`: {} cannot be plotted{all_nan}; the \
                     figures need finite values within +-{}",
                    self.file.display(),
                    k + 2,
                    Num(*x),
                    Num(PLOT_LIMIT)
                )));
            }
        }
        Ok(())
    }

    pub(super) fn col(&self, name: &str) -> &[f64] {
        self.cols.get(name).map_or(&[], Vec::as_slice)
    }

    pub(super) fn has(&self, names: &[&str]) -> bool {
        names
            .iter()
            .all(|n| self.cols.get(*n).is_some_and(|v| !v.is_empty()))
    }
}

/// The first number of `v` beyond +-[`PLOT_LIMIT`], with its path (`summary.end_time_s`,
/// `force_max_n[1]`).
fn too_large(v: &serde_json::Value, path: String) -> Option<(String, f64)> {
    match v {
        serde_json::Value::Number(n) => n
            .as_f64()
            .filter(|x| !(x.abs() <= PLOT_LIMIT))
            .map(|x| (path, x)),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .find_map(|(i, x)| too_large(x, format!("{path}[{i}]"))),
        serde_json::Value::Object(o) => o.iter().find_map(|(k, x)| {
            let p = if path.is_empty() {
                k.clone()
            } else {
                format!("{path}.{k}")
            };
            too_large(x, p)
        }),
        _ => None,
    }
}

impl RunData {
    /// The emitter current columns (`i_plus_K_a`, `i_minus_K_a`) present.
    pub(super) fn current_columns(&self) -> Vec<&str> {
        let mut c: Vec<&str> = self
            .cols
            .keys()
            .map(String::as_str)
            .filter(|c| c.starts_with("i_plus_") || c.starts_with("i_minus_"))
            .collect();
        c.sort_unstable();
        c
    }

    /// Thrusters of an allocated run: the summary's count, else the currents written.
    pub(super) fn thruster_count(&self) -> usize {
        let written = (1..)
            .take_while(|k| self.has(&[&format!("i_plus_{k}_a"), &format!("i_minus_{k}_a")]))
            .count();
        self.summary
            .actuation
            .as_ref()
            .map_or(written, |a| a.thruster_count.min(written))
    }
}
