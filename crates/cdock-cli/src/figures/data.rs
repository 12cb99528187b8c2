//! A results folder read back: its time series (the CSV file) by column and its summary.

use std::collections::{HashMap, HashSet};
use std::io::Read;
use std::path::Path;

use cdock_core::allocation::MAX_THRUSTERS;
use cdock_core::check::Num;
use cdock_core::check::names::MAX_NAME_BYTES;
use cdock_core::results::RunReport;
use cdock_core::sim::MAX_RECORDS;
use cdock_core::staging::MAX_SEPARATIONS;

use super::Figure;
use crate::error::CliError;
use crate::output::ResultsDir;

/// Largest magnitude of a plotted value. `cdock run` writes finite values far below it; a
/// value beyond it (or not finite) means an edited or damaged file, and its column is
/// refused: the figures' padding, log decades and products of two columns stay finite
/// below it.
pub const PLOT_LIMIT: f64 = 1e100;

/// Most bytes of a `summary.json` that `cdock plot` reads. A run writes a few kB (2 kB
/// for the hybrid docking; 26 kB with [`MAX_SEPARATIONS`] separations and 12 thrusters,
/// under 40 kB with long warnings); a larger file was not written by cdock and is refused before
/// it is parsed.
pub const MAX_SUMMARY_BYTES: u64 = 1 << 20;

/// A results folder read back: the time series by column and the summary.
pub struct RunData {
    /// `timeseries.csv`, for messages.
    file: std::path::PathBuf,
    /// The columns a figure draws (the others are checked and dropped).
    cols: HashMap<String, Vec<f64>>,
    pub(super) summary: RunReport,
}

/// The columns some figure draws: those of [`Figure::needs`] and the emitter currents of
/// up to [`MAX_THRUSTERS`] thrusters.
fn plotted_columns() -> HashSet<String> {
    let mut names: HashSet<String> = Figure::ALL
        .iter()
        .flat_map(|f| f.needs().iter().map(|n| (*n).to_owned()))
        .collect();
    for k in 1..=MAX_THRUSTERS {
        names.insert(format!("i_plus_{k}_a"));
        names.insert(format!("i_minus_{k}_a"));
    }
    names
}

impl RunData {
    /// Reads `dir/timeseries.csv` and `dir/summary.json`, refusing what no run writes:
    /// more than [`MAX_RECORDS`] rows, a summary above [`MAX_SUMMARY_BYTES`], more than
    /// [`MAX_SEPARATIONS`] separations or [`MAX_THRUSTERS`] thrusters, a name longer than
    /// [`MAX_NAME_BYTES`]; the work of the figures is bounded by these.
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
        let plotted = plotted_columns();
        let mut values: Vec<Option<Vec<f64>>> = header
            .iter()
            .map(|h| plotted.contains(h).then(Vec::new))
            .collect();
        let mut rows: u64 = 0;
        let mut rec = csv::StringRecord::new();
        while rdr.read_record(&mut rec).map_err(|e| bad(&ts, &e))? {
            if rows == MAX_RECORDS {
                let line = rec.position().map_or(0, csv::Position::line);
                return Err(CliError::Input(format!(
                    "{}:{line}: error: more than {MAX_RECORDS} rows after the header; a run \
                     records at most {MAX_RECORDS} instants (cdock_core::sim::MAX_RECORDS), \
                     so this file was not written by cdock run",
                    ts.display()
                )));
            }
            rows += 1;
            for (k, (v, slot)) in rec.iter().zip(values.iter_mut()).enumerate() {
                let x: f64 = v
                    .parse()
                    .map_err(|_| not_a_number(&ts, &rec, &header, k, v))?;
                if let Some(col) = slot {
                    col.push(x);
                }
            }
        }
        if rows == 0 {
            return Err(CliError::Input(format!(
                "{}: error: no rows after the header: nothing to plot (was the run stopped \
                 before its first record?)",
                ts.display()
            )));
        }
        let mut cols = HashMap::new();
        for (h, v) in header.into_iter().zip(values) {
            if let Some(v) = v {
                // A name given twice: the first column counts.
                cols.entry(h).or_insert(v);
            }
        }
        let sp = dir.join(ResultsDir::SUMMARY);
        let text = read_bounded(&sp, MAX_SUMMARY_BYTES)?;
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
        check_sizes(&sp, &summary)?;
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

/// Longest part of a CSV value a message shows, in characters.
const SHOWN_CHARS: usize = 40;

/// The refusal of value `v` of field `k` (from 0) of record `rec` of `file`: the line,
/// the column by name and number, the value (its first [`SHOWN_CHARS`] characters).
fn not_a_number(
    file: &Path,
    rec: &csv::StringRecord,
    header: &[String],
    k: usize,
    v: &str,
) -> CliError {
    let line = rec.position().map_or(0, csv::Position::line);
    let name = header.get(k).map_or("", String::as_str);
    let value = if v.is_empty() {
        "an empty value".to_owned()
    } else {
        let head: String = v.chars().take(SHOWN_CHARS).collect();
        let more = if head.len() < v.len() {
            format!("... ({} bytes)", v.len())
        } else {
            String::new()
        };
        format!("`{}`{more}", head.escape_debug())
    };
    CliError::Input(format!(
        "{}:{line}: error: column `{name}` (field {}): {value} is not a number",
        file.display(),
        k + 1
    ))
}

/// The text of `path`, refused (exit 2, naming the file and the limit) when it has more
/// than `max` bytes: what is read stops there.
fn read_bounded(path: &Path, max: u64) -> Result<String, CliError> {
    let bad =
        |e: &dyn std::fmt::Display| CliError::Input(format!("{}: error: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| bad(&e))?;
    let mut text = String::new();
    file.take(max + 1)
        .read_to_string(&mut text)
        .map_err(|e| bad(&e))?;
    if text.len() as u64 > max {
        return Err(bad(&format_args!(
            "more than {max} bytes; a run writes a summary of a few kB and cdock plot reads \
             at most {max} bytes, so this file was not written by cdock run"
        )));
    }
    Ok(text)
}

/// Refuses a summary with more separations, thrusters or name bytes than a run writes
/// (each is drawn: a marked line and label, a panel, every title).
fn check_sizes(path: &Path, s: &RunReport) -> Result<(), CliError> {
    let refuse = |what: String| {
        Err(CliError::Input(format!(
            "{}: error: {what}, so this file was not written by cdock run",
            path.display()
        )))
    };
    let seps = s.summary.separations.len();
    if seps > MAX_SEPARATIONS as usize {
        return refuse(format!(
            "`summary.separations` lists {seps} separations; a run makes at most \
             {MAX_SEPARATIONS} (staging.separations)"
        ));
    }
    if let Some(a) = &s.actuation {
        let n = a.thruster_count.max(a.thruster_directions_body.len());
        if n > MAX_THRUSTERS {
            return refuse(format!(
                "`actuation` has {n} thrusters; a layout has at most {MAX_THRUSTERS}"
            ));
        }
    }
    let name = s.scenario.name.len();
    if name > MAX_NAME_BYTES {
        return refuse(format!(
            "`scenario.name` has {name} bytes; a scenario name has at most {MAX_NAME_BYTES}"
        ));
    }
    Ok(())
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
