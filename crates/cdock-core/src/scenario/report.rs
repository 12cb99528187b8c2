//! The dispersion report of a sweep: rates with their one-sided lower confidence bounds
//! (exact binomial, Clopper-Pearson) and the statistics of each figure of merit over the
//! cases. One implementation for `cdock sweep` (`stats.json`, the printed report),
//! `cdock design` and the Python package.
//!
//! The figures of merit are one table, [`METRICS`]: a row names the metric, its unit, the
//! cases it is taken over and how to read it from a run's [`Summary`]; a metric that no
//! case has (its accessor gives `None` for every case) is left out of the report.

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

pub use super::confidence::{BoundError, checked_lower_bound, lower_bound};
use crate::scenario::sweep::{CaseOutcome, CaseRun};
use crate::sim::{Guarantee, Outcome, Summary};

/// The confidence levels of the report's lower bounds ([`Rate::lower_90`],
/// [`Rate::lower_95`]).
pub const CONFIDENCES: [f64; 2] = [0.90, 0.95];

/// Percentile `p` (in [0, 100]) of `sorted` (ascending, finite), linear interpolation
/// between closest ranks: numpy's default method (`numpy.percentile(x, p)`, `"linear"`),
/// at the virtual index `p / 100 * (n - 1)`. In the unit of the values; NaN for an empty
/// slice.
#[must_use]
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let pos = p / 100.0 * sorted.len().saturating_sub(1) as f64;
    let lo = pos.floor() as usize;
    let hi = pos.ceil() as usize;
    let (a, b) = (
        sorted.get(lo).copied().unwrap_or(f64::NAN),
        sorted.get(hi).copied().unwrap_or(f64::NAN),
    );
    a + (b - a) * (pos - lo as f64)
}

/// The statistics of a sample of one metric, in the metric's unit: what a GN&C review
/// reads off a Monte Carlo (the 0.135 and 99.865 percentiles are the +-3 sigma points of a
/// normal distribution).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Statistics {
    /// Values in the sample (finite ones only).
    pub count: usize,
    /// Arithmetic mean (the sum of the values in ascending order, over `count`).
    pub mean: f64,
    /// Sample standard deviation (divisor `count - 1`, numpy's `ddof = 1`); 0 for one
    /// value.
    pub std: f64,
    /// `mean + 3 std`.
    pub mean_plus_3sigma: f64,
    /// The 0.135 percentile ([`percentile`]).
    pub p0_135: f64,
    /// The 99.865 percentile ([`percentile`]).
    pub p99_865: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Statistics {
    /// The statistics of the finite values of `values` (NaN and infinities are left out:
    /// `count` says how many were used); `None` when no value is finite.
    #[must_use]
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let (&min, &max) = (v.first()?, v.last()?);
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let std = if v.len() > 1 {
            (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0)).sqrt()
        } else {
            0.0
        };
        Some(Self {
            count: v.len(),
            mean,
            std,
            mean_plus_3sigma: mean + 3.0 * std,
            p0_135: percentile(&v, 0.135),
            p99_865: percentile(&v, 99.865),
            min,
            max,
        })
    }
}

/// A rate over the cases with its one-sided lower confidence bounds ([`lower_bound`] at
/// [`CONFIDENCES`]). Dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    /// Cases that succeeded.
    pub successes: u64,
    /// All cases.
    pub cases: u64,
    /// `successes / cases` (0 with no case).
    pub rate: f64,
    /// The lower bound at 90 % confidence.
    pub lower_90: f64,
    /// The lower bound at 95 % confidence.
    pub lower_95: f64,
}

impl Rate {
    /// `successes` of `cases` (`successes <= cases`; more gives NaN bounds).
    #[must_use]
    pub fn new(successes: u64, cases: u64) -> Self {
        let [c90, c95] = CONFIDENCES;
        Self {
            successes,
            cases,
            rate: if cases == 0 {
                0.0
            } else {
                successes as f64 / cases as f64
            },
            lower_90: lower_bound(successes, cases, c90),
            lower_95: lower_bound(successes, cases, c95),
        }
    }
}

/// Which cases a metric is taken over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Over {
    /// The docked cases.
    Docked,
    /// Every case that ran to its end (any outcome; not the invalid or failed ones).
    Completed,
}

impl Over {
    /// Whether a completed run with `summary` is in the sample.
    #[must_use]
    pub fn includes(self, summary: &Summary) -> bool {
        match self {
            Self::Docked => summary.outcome == Outcome::Docked,
            Self::Completed => true,
        }
    }

    /// `"docked"` or `"completed"` (as in `stats.json`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Docked => "docked",
            Self::Completed => "completed",
        }
    }
}

/// One row of the metrics table: a figure of merit of a run.
#[derive(Debug, Clone, Copy)]
pub struct MetricRow {
    /// Its name (the `cases.csv` column where it has one).
    pub name: &'static str,
    /// Its unit (`"1"`: dimensionless).
    pub unit: &'static str,
    /// The cases it is taken over.
    pub over: Over,
    /// Its value in a run (`None`: the run does not have it, e.g. an optional part of the
    /// summary).
    pub value: fn(&Summary) -> Option<f64>,
}

/// The figures of merit of the report, in report order. One line adds a metric.
pub const METRICS: &[MetricRow] = &[
    MetricRow {
        name: "docking_time_s",
        unit: "s",
        over: Over::Docked,
        value: |s| Some(s.end_time_s),
    },
    MetricRow {
        name: "propellant_kg",
        unit: "kg",
        over: Over::Docked,
        value: |s| Some(s.propellant_kg),
    },
    MetricRow {
        name: "delta_v_mps",
        unit: "m/s",
        over: Over::Docked,
        value: |s| Some(s.delta_v_mps),
    },
    MetricRow {
        name: "final_position_error_m",
        unit: "m",
        over: Over::Completed,
        value: |s| Some(s.final_position_error_m),
    },
    MetricRow {
        name: "min_distance_m",
        unit: "m",
        over: Over::Completed,
        value: |s| Some(s.min_distance_m),
    },
    MetricRow {
        name: "peak_current_a",
        unit: "A",
        over: Over::Completed,
        value: |s| Some(s.peak_current_a),
    },
    MetricRow {
        name: "saturated_fraction",
        unit: "1",
        over: Over::Completed,
        value: |s| Some(s.saturated_fraction),
    },
    MetricRow {
        name: "max_navigation_position_error_m",
        unit: "m",
        over: Over::Completed,
        value: |s| knowledge(s).map(|k| k.max_navigation_position_error_m),
    },
    MetricRow {
        name: "max_navigation_velocity_error_mps",
        unit: "m/s",
        over: Over::Completed,
        value: |s| knowledge(s).map(|k| k.max_navigation_velocity_error_mps),
    },
    MetricRow {
        name: "max_potential_sensing_error_v",
        unit: "V",
        over: Over::Completed,
        value: |s| knowledge(s).map(|k| k.max_potential_sensing_error_v),
    },
    MetricRow {
        name: "max_force_error_n",
        unit: "N",
        over: Over::Completed,
        value: |s| knowledge(s).map(|k| k.max_force_error_n),
    },
];

/// The knowledge errors of a run with `[uncertainty]`.
fn knowledge(s: &Summary) -> Option<&crate::sim::KnowledgeSummary> {
    s.uncertainty.as_ref().map(|u| &u.knowledge)
}

/// A metric of the report: its row's name, unit and cases, and its statistics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Metric {
    /// The row's name (the key of the metric in `stats.json`).
    #[serde(skip)]
    pub name: &'static str,
    /// The unit.
    pub unit: &'static str,
    /// The cases it is taken over.
    pub over: Over,
    /// The statistics (flattened into the metric's object in `stats.json`).
    #[serde(flatten)]
    pub stats: Statistics,
}

/// What became of one case, as the report counts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CaseResult<'a> {
    /// It ran to its end.
    Ran(&'a Summary),
    /// Its scenario is invalid.
    Invalid,
    /// Its simulation failed.
    Failed,
    /// It was not run (cancelled).
    Cancelled,
}

impl<'a> From<&'a CaseOutcome> for CaseResult<'a> {
    fn from(o: &'a CaseOutcome) -> Self {
        match o {
            CaseOutcome::Ran(s) => Self::Ran(s),
            CaseOutcome::Invalid(_) => Self::Invalid,
            CaseOutcome::Failed(_) => Self::Failed,
            CaseOutcome::Cancelled => Self::Cancelled,
        }
    }
}

/// The dispersion report of a set of cases (a sweep's): the docking and guarantee-held
/// rates with their lower confidence bounds over every case (an invalid, failed or
/// cancelled case counts as neither docked nor held), and the statistics of each metric
/// of [`METRICS`] that some case has. `stats.json["report"]` of `cdock sweep`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DispersionReport {
    /// Every case.
    pub cases: u64,
    /// Cases that ran to their end.
    pub completed: u64,
    /// Cases whose scenario is invalid.
    pub invalid: u64,
    /// Cases whose simulation failed.
    pub failed: u64,
    /// Cases not run (cancelled).
    pub cancelled: u64,
    /// Docked cases (outcome `docked`) of all.
    pub docked: Rate,
    /// Cases whose predefined-time guarantee held (`held`) of all.
    pub guarantee_held: Rate,
    /// The metrics, in [`METRICS`] order (an object keyed by name in `stats.json`).
    #[serde(serialize_with = "metrics_by_name")]
    pub metrics: Vec<Metric>,
}

fn metrics_by_name<S: Serializer>(metrics: &[Metric], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(metrics.len()))?;
    for m in metrics {
        map.serialize_entry(m.name, m)?;
    }
    map.end()
}

impl DispersionReport {
    /// The report of a sweep's runs.
    #[must_use]
    pub fn new(runs: &[CaseRun]) -> Self {
        Self::from_results(runs.iter().map(|r| CaseResult::from(&r.outcome)))
    }

    /// The report of any list of cases, with the metrics of [`METRICS`].
    #[must_use]
    pub fn from_results<'a>(results: impl IntoIterator<Item = CaseResult<'a>>) -> Self {
        Self::with_metrics(results, METRICS)
    }

    /// The report with the metrics of `table` (a metric no case has is left out).
    #[must_use]
    pub fn with_metrics<'a>(
        results: impl IntoIterator<Item = CaseResult<'a>>,
        table: &[MetricRow],
    ) -> Self {
        let mut summaries = Vec::new();
        let (mut cases, mut invalid, mut failed, mut cancelled) = (0, 0, 0, 0);
        for r in results {
            cases += 1;
            match r {
                CaseResult::Ran(s) => summaries.push(s),
                CaseResult::Invalid => invalid += 1,
                CaseResult::Failed => failed += 1,
                CaseResult::Cancelled => cancelled += 1,
            }
        }
        let count = |f: fn(&Summary) -> bool| summaries.iter().filter(|s| f(s)).count() as u64;
        let docked = count(|s| s.outcome == Outcome::Docked);
        let held = count(|s| s.guarantee == Guarantee::Held);
        let metrics = table
            .iter()
            .filter_map(|row| {
                let values: Vec<f64> = summaries
                    .iter()
                    .filter(|s| row.over.includes(s))
                    .filter_map(|s| (row.value)(s))
                    .collect();
                Statistics::of(&values).map(|stats| Metric {
                    name: row.name,
                    unit: row.unit,
                    over: row.over,
                    stats,
                })
            })
            .collect();
        Self {
            cases,
            completed: summaries.len() as u64,
            invalid,
            failed,
            cancelled,
            docked: Rate::new(docked, cases),
            guarantee_held: Rate::new(held, cases),
            metrics,
        }
    }

    /// The metric named `name`, if the report has it.
    #[must_use]
    pub fn metric(&self, name: &str) -> Option<&Metric> {
        self.metrics.iter().find(|m| m.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::sweep::Case;
    use crate::scenario::{ErrorKind, ScenarioError};

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }

    /// A sample whose statistics are worked out by hand: 2, 4, 4, 4, 5, 5, 7, 9 (given out
    /// of order, with a NaN and an infinity that are left out).
    #[test]
    fn statistics_of_a_small_sample_by_hand() {
        let s = Statistics::of(&[
            9.0,
            4.0,
            f64::NAN,
            2.0,
            5.0,
            4.0,
            f64::INFINITY,
            7.0,
            4.0,
            5.0,
        ])
        .unwrap();
        assert_eq!(s.count, 8);
        // Sum 40 over 8.
        assert_eq!(s.mean, 5.0);
        // Squared deviations 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32, over n - 1 = 7.
        let std = (32.0_f64 / 7.0).sqrt();
        assert!(close(s.std, 2.138_089_935_299_395, 1e-15));
        assert!(close(s.std, std, 1e-15));
        assert!(close(s.mean_plus_3sigma, 5.0 + 3.0 * std, 1e-15));
        // Virtual index 0.00135 * 7 = 0.00945 between 2 and 4: 2 + 2 * 0.00945.
        assert!(close(s.p0_135, 2.0189, 1e-14), "{}", s.p0_135);
        // 0.99865 * 7 = 6.99055 between 7 and 9: 7 + 2 * 0.99055.
        assert!(close(s.p99_865, 8.9811, 1e-14), "{}", s.p99_865);
        assert_eq!((s.min, s.max), (2.0, 9.0));
    }

    #[test]
    fn statistics_of_one_value_and_of_none() {
        let s = Statistics::of(&[3.5]).unwrap();
        assert_eq!(
            s,
            Statistics {
                count: 1,
                mean: 3.5,
                std: 0.0,
                mean_plus_3sigma: 3.5,
                p0_135: 3.5,
                p99_865: 3.5,
                min: 3.5,
                max: 3.5,
            }
        );
        assert_eq!(Statistics::of(&[]), None);
        assert_eq!(Statistics::of(&[f64::NAN, f64::NEG_INFINITY]), None);
    }

    /// `numpy.percentile(x, p)` of three samples (numpy 2.4.6, default method "linear"),
    /// printed by `[repr(float(np.percentile(x, p))) for p in PS]`.
    const NUMPY_PERCENTILES: [(&[f64], [f64; 7]); 3] = [
        (
            &[0.5, -1.25, 3.0, 10.0, 2.5],
            [
                -1.25,
                -1.24055,
                -0.8999999999999999,
                1.5,
                2.5,
                9.962199999999998,
                10.0,
            ],
        ),
        (
            &[1e-6, 3e-6, 2e-6, 7e-6],
            [
                1e-06,
                1.00405e-06,
                1.15e-06,
                2.125e-06,
                2.4999999999999998e-06,
                6.983799999999998e-06,
                7e-06,
            ],
        ),
        (
            &[
                31820.5, 32146.9, 56146.7, 31930.8, 32257.1, 49012.6, 35000.0,
            ],
            [
                31820.5,
                31821.39343,
                31853.59,
                32174.45,
                32257.1,
                56088.91378999999,
                56146.7,
            ],
        ),
    ];

    #[test]
    fn percentile_is_numpys_default() {
        const PS: [f64; 7] = [0.0, 0.135, 5.0, 37.5, 50.0, 99.865, 100.0];
        for (x, expected) in NUMPY_PERCENTILES {
            let mut v = x.to_vec();
            v.sort_by(f64::total_cmp);
            for (p, e) in PS.iter().zip(expected) {
                let got = percentile(&v, *p);
                assert!(
                    close(got, e, 4.0 * f64::EPSILON),
                    "{x:?} p{p}: {got} vs numpy {e}"
                );
            }
        }
        assert!(percentile(&[], 50.0).is_nan());
    }

    fn summary(outcome: Outcome, guarantee: Guarantee, t: f64, miss: f64) -> Summary {
        Summary {
            outcome,
            end_time_s: t,
            final_position_error_m: miss,
            final_velocity_error_mps: 0.0,
            min_distance_m: miss + 2.0,
            delta_v_mps: 0.01,
            control_steps: 100,
            saturated_steps: 0,
            saturated_fraction: 0.0,
            peak_demand_mps2: 1e-6,
            guarantee_time_s: Some(72_000.0),
            guarantee,
            separations: Vec::new(),
            propellant_kg: t * 1e-9,
            thruster_delta_v_mps: 0.0,
            coulomb_impulse_ns: 0.0,
            peak_current_a: 0.0,
            max_charge_residual_a: 0.0,
            final_mass_kg: 150.0,
            plasma: None,
            uncertainty: None,
        }
    }

    fn run(index: usize, outcome: CaseOutcome) -> CaseRun {
        CaseRun {
            case: Case {
                index,
                values: Vec::new(),
            },
            outcome,
        }
    }

    /// Ten cases: four docked with the guarantee held, one docked with it void, a timeout,
    /// a collision, and an invalid, a failed and a cancelled case.
    fn ten_runs() -> Vec<CaseRun> {
        use Guarantee::{Held, Missed, VoidSaturated};
        use Outcome::{Collision, Docked, Timeout};
        let ran = |s: Summary| CaseOutcome::Ran(Box::new(s));
        let error = || ScenarioError::new(ErrorKind::OutOfRange, "chaser.mass_kg", "negative");
        let outcomes = vec![
            ran(summary(Docked, Held, 1000.0, 0.01)),
            ran(summary(Docked, Held, 2000.0, 0.02)),
            CaseOutcome::Invalid(error()),
            ran(summary(Docked, Held, 4000.0, 0.03)),
            ran(summary(Docked, VoidSaturated, 3000.0, 0.04)),
            ran(summary(Timeout, Missed, 72_000.0, 10.0)),
            CaseOutcome::Failed(error()),
            ran(summary(Docked, Held, 5000.0, 0.05)),
            ran(summary(Collision, Missed, 500.0, 2.0)),
            CaseOutcome::Cancelled,
        ];
        outcomes
            .into_iter()
            .enumerate()
            .map(|(i, o)| run(i, o))
            .collect()
    }

    #[test]
    fn rates_count_every_case() {
        let r = DispersionReport::new(&ten_runs());
        assert_eq!(
            (r.cases, r.completed, r.invalid, r.failed, r.cancelled),
            (10, 7, 1, 1, 1)
        );
        assert_eq!(
            (r.docked.successes, r.docked.cases, r.docked.rate),
            (5, 10, 0.5)
        );
        let held = r.guarantee_held;
        assert_eq!((held.successes, held.cases, held.rate), (4, 10, 0.4));
        // The bounds solve P(X >= s | 10, p) = 1 - C: summed here term by term.
        for (rate, s) in [(r.docked, 5_u64), (held, 4)] {
            for (p, c) in [(rate.lower_90, 0.9), (rate.lower_95, 0.95)] {
                let choose = |k: u64| {
                    (0..k)
                        .map(|i| (10 - i) as f64 / (k - i) as f64)
                        .product::<f64>()
                };
                let tail: f64 = (s..=10)
                    .map(|k| choose(k) * p.powi(k as i32) * (1.0 - p).powi(10 - k as i32))
                    .sum();
                assert!((tail - (1.0 - c)).abs() < 1e-9, "{s}/10 at {c}: {tail}");
            }
        }
        // No case: rate and bounds 0.
        let none = DispersionReport::from_results([]);
        assert_eq!(none.docked, Rate::new(0, 0));
        assert_eq!((none.docked.rate, none.docked.lower_90), (0.0, 0.0));
        assert!(none.metrics.is_empty());
    }

    /// The rows of runs with `[uncertainty]` only.
    const KNOWLEDGE_ROWS: [&str; 4] = [
        "max_navigation_position_error_m",
        "max_navigation_velocity_error_mps",
        "max_potential_sensing_error_v",
        "max_force_error_n",
    ];

    #[test]
    fn metrics_take_their_cases() {
        let r = DispersionReport::new(&ten_runs());
        let names: Vec<&str> = r.metrics.iter().map(|m| m.name).collect();
        // Runs without [uncertainty] have no knowledge errors: those rows are left out.
        let table: Vec<&str> = METRICS
            .iter()
            .map(|m| m.name)
            .filter(|n| !KNOWLEDGE_ROWS.contains(n))
            .collect();
        assert_eq!(names, table);
        // Docking time over the five docked cases: 1000, 2000, 4000, 3000, 5000 s.
        let t = r.metric("docking_time_s").unwrap();
        assert_eq!((t.unit, t.over), ("s", Over::Docked));
        assert_eq!(
            (t.stats.count, t.stats.mean, t.stats.max),
            (5, 3000.0, 5000.0)
        );
        // Squared deviations 4 + 1 + 1 + 0 + 4 (x 1e6) over 4.
        assert!(close(t.stats.std, 2.5e6_f64.sqrt(), 1e-15));
        // Final miss over the seven completed cases.
        let m = r.metric("final_position_error_m").unwrap();
        assert_eq!((m.stats.count, m.stats.max, m.stats.min), (7, 10.0, 0.01));
        assert!(close(m.stats.mean, 12.15 / 7.0, 1e-15));
    }

    #[test]
    fn a_metric_no_case_has_is_absent() {
        let table = [
            MetricRow {
                name: "nowhere",
                unit: "m",
                over: Over::Completed,
                value: |_| None,
            },
            MetricRow {
                name: "long_runs",
                unit: "s",
                over: Over::Completed,
                value: |s| (s.end_time_s > 4500.0).then_some(s.end_time_s),
            },
        ];
        let runs = ten_runs();
        let r = DispersionReport::with_metrics(runs.iter().map(|r| (&r.outcome).into()), &table);
        assert_eq!(r.metrics.len(), 1);
        let m = r.metric("long_runs").unwrap();
        assert_eq!(
            (m.stats.count, m.stats.min, m.stats.max),
            (2, 5000.0, 72_000.0)
        );
        assert!(r.metric("nowhere").is_none());
    }

    #[test]
    fn report_serialises_its_metrics_by_name_in_table_order() {
        let r = DispersionReport::new(&ten_runs());
        let text = serde_json::to_string(&r).unwrap();
        let keys = [
            "\"cases\":10",
            "\"docked\":{\"successes\":5,\"cases\":10,\"rate\":0.5,\"lower_90\":",
            "\"metrics\":{\"docking_time_s\":{\"unit\":\"s\",\"over\":\"docked\",\"count\":5,\"mean\":3000.0,\"std\":",
        ];
        for k in keys {
            assert!(text.contains(k), "{k} not in {text}");
        }
        let order: Vec<usize> = METRICS
            .iter()
            .filter(|m| !KNOWLEDGE_ROWS.contains(&m.name))
            .map(|m| text.find(&format!("\"{}\":{{", m.name)).unwrap())
            .collect();
        for k in KNOWLEDGE_ROWS {
            assert!(!text.contains(k), "{k} in {text}");
        }
        assert!(order.windows(2).all(|w| w[0] < w[1]), "{text}");
    }

    /// docs/cli.md lists every metric of the table with its unit and cases.
    #[test]
    fn docs_list_every_metric() {
        let docs = include_str!("../../../../docs/cli.md");
        for m in METRICS {
            let row = format!("| `{}` | {} | {} |", m.name, m.unit, m.over.name());
            assert!(docs.contains(&row), "docs/cli.md lacks the row {row}");
        }
    }
}
