//! A results folder read back: its time series (the CSV file) by column and its summary.

use std::collections::HashMap;
use std::path::Path;

use cdock_core::scenario::RunReport;

use crate::error::CliError;
use crate::output::ResultsDir;

/// A results folder read back: the time series by column and the summary.
pub struct RunData {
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
        let sp = dir.join(ResultsDir::SUMMARY);
        let text = std::fs::read_to_string(&sp).map_err(|e| bad(&sp, &e))?;
        let summary: RunReport = serde_json::from_str(&text).map_err(|e| bad(&sp, &e))?;
        Ok(Self { cols, summary })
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

impl RunData {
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
