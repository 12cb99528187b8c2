//! The sweep file: a base scenario, the parameters to vary, and the cases they make
//! (`cdock sweep`, and `cdock.SweepPlan` in Python: one implementation, so a case is the
//! same scenario in both).
//!
//! ```toml
//! [sweep]
//! name = "demo-dispersion"   # results/<name> by default (else the file's stem)
//! base = "per_axis.toml"     # base scenario, relative to this file; or an inline
//!                            # [scenario] table; neither = the built-in demo
//!                            # (hybrid.toml, as `cdock run` without a file)
//! seed = 1                   # master seed of the Monte Carlo draws
//! samples = 16               # Monte Carlo draws per grid point (default 1)
//!
//! [[parameter]]              # a grid: every value, crossed with the other grids
//! paths = ["controller.ptsmc.t1_s", "controller.ptsmc.t2_s"]   # set together
//! values = [36000.0, 54000.0]
//!
//! [[parameter]]              # a distribution: one draw per case
//! path = "chaser.offset_lvlh_m"
//! distribution = "normal"    # "uniform" (low, high), "normal" (mean, std),
//! mean = [0.0, -50.0, 0.0]   # "integer" (low, high inclusive), "seed"
//! std = [0.5, 2.0, 0.5]
//! ```
//!
//! Cases: `grid points x samples`, grid parameters in file order with the first varying
//! slowest, samples fastest. Case `c` draws its random values from a ChaCha8 generator
//! seeded with the master seed on stream `c`, parameters in file order, so every case is
//! the same whatever the number of threads or the order in which cases run. Parameter
//! paths mean what they mean everywhere ([`super::paths`]).
//!
//! [`Sweep::run`] runs every case on a [`Runner`] (each case built once, from its table).
//! No file I/O happens here: [`Sweep::parse`] takes a callback that reads a `base` file.

use core::fmt;
use std::sync::atomic::AtomicBool;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::design_plan::{DesignPlan, DesignSettings, T1_PATH, T2_PATH};
use super::paths::set_path;
use super::runner::{Hooks, Runner};
use super::spec::ControllerKind;
use super::{
    BUILTIN_LABEL, BUILTIN_TOML, ErrorKind, Loaded, Location, Positions, Scenario, ScenarioError,
};
use crate::check::Num;
use crate::sim::Summary;

mod parameter;

pub use parameter::{Distribution, ParamKind, Parameter, ParameterSpec};

/// Why a sweep file was refused.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum SweepError {
    /// A problem in the sweep file itself, where it is (if known).
    Sweep {
        /// What is wrong.
        message: String,
        /// Where in the sweep file's text.
        location: Option<Location>,
    },
    /// The base scenario (named `label`: its file, or the inline table) is invalid.
    Base {
        /// The base's name in messages.
        label: String,
        /// What is wrong with it (located in the base file's text, when it has one).
        error: ScenarioError,
    },
    /// The base scenario file could not be read: the reader's message.
    Read(String),
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Sweep {
                message,
                location: Some(l),
            } => write!(f, "{}:{}: {message}", l.line, l.column),
            Self::Sweep {
                message,
                location: None,
            } => f.write_str(message),
            Self::Base { label, error } => write!(f, "{}", error.display_in(label)),
            Self::Read(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for SweepError {}

impl SweepError {
    /// The error as `file:line:column: error: message` (`file` names the sweep file; an
    /// error in the base scenario names the base instead).
    #[must_use]
    pub fn display_in(&self, file: &str) -> String {
        match self {
            Self::Sweep {
                message,
                location: Some(l),
            } => format!("{file}:{}:{}: error: {message}", l.line, l.column),
            Self::Sweep {
                message,
                location: None,
            } => format!("{file}: error: {message}"),
            Self::Base { label, error } => error.display_in(label),
            Self::Read(m) => m.clone(),
        }
    }
}

/// The whole sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Settings.
    pub sweep: SweepSection,
    /// Inline base scenario (instead of `sweep.base`).
    #[serde(default)]
    pub scenario: Option<toml::Table>,
    /// The parameters to vary.
    #[serde(default, rename = "parameter")]
    pub parameters: Vec<ParameterSpec>,
    /// The horizon design of `cdock design` ([`super::design`]).
    #[serde(default)]
    pub design: DesignSettings,
}

/// `[sweep]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// Name (default: the file's stem).
    pub name: Option<String>,
    /// Base scenario file, relative to the sweep file.
    pub base: Option<String>,
    /// Master seed.
    #[serde(default)]
    pub seed: u64,
    /// Monte Carlo draws per grid point.
    #[serde(default = "one")]
    pub samples: u32,
}

fn one() -> u32 {
    1
}

/// A validated sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Name.
    pub name: String,
    /// Base scenario as a table.
    pub base: toml::Table,
    /// What the base was (for messages).
    pub base_label: String,
    /// Master seed.
    pub seed: u64,
    /// Draws per grid point.
    pub samples: u32,
    /// Parameters in file order.
    pub parameters: Vec<Parameter>,
    /// The `[design]` plan, or why this sweep cannot be designed on (located).
    design: Result<DesignPlan, SweepError>,
}

/// One case: its index and the value of every parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Case index, from 0.
    pub index: usize,
    /// One value per parameter.
    pub values: Vec<toml::Value>,
}

/// What became of one case of a sweep run.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CaseOutcome {
    /// The run completed: its summary (the time series is not kept).
    Ran(Box<Summary>),
    /// The case's scenario is invalid (e.g. a dispersed mass below zero).
    Invalid(ScenarioError),
    /// The simulation failed: the key behind it and the time ([`Loaded::run`]).
    Failed(ScenarioError),
    /// Not run: the sweep was cancelled first.
    Cancelled,
}

/// A case and its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseRun {
    /// The case.
    pub case: Case,
    /// What became of it.
    pub outcome: CaseOutcome,
}

fn bad(text: &str, span: Option<core::ops::Range<usize>>, msg: &str) -> SweepError {
    SweepError::Sweep {
        message: msg.to_owned(),
        location: span.map(|s| Location::in_text(text, s)),
    }
}

/// The most cases a sweep may have (grid points x samples): its cases and their results
/// are held in memory.
pub const MAX_CASES: usize = 1_000_000;

/// A sweep-file error about the key at `path`, located in the file.
fn at_key(positions: &Positions, kind: ErrorKind, path: &str, message: String) -> SweepError {
    from_scenario_error(ScenarioError::new(kind, path, message).located(positions))
}

fn from_scenario_error(e: ScenarioError) -> SweepError {
    SweepError::Sweep {
        message: e.describe(),
        location: e.location.clone(),
    }
}

/// The sweep file's syntax, keys and types, every error naming its key path
/// (`sweep.samples`, `parameter[1].valus`) with its line and column.
fn read_file(text: &str) -> Result<(SweepFile, Positions), SweepError> {
    let doc = toml::de::DeTable::parse(text)
        .map_err(|e| from_scenario_error(ScenarioError::syntax(text, &e)))?;
    let positions = Positions::new(text, doc.get_ref());
    let spec = SweepFile::deserialize(toml::de::Deserializer::from(doc)).map_err(|e| {
        let mut e = ScenarioError::from_document(&positions, &e);
        // serde names the Rust types of `samples` and `seed`.
        e.message = e
            .message
            .replace("expected u32", "expected an integer >= 1");
        e.message = e
            .message
            .replace("expected u64", "expected an integer >= 0");
        // `[design]` keys: their documented type and range in place of serde's.
        if let Some(x) = super::design_plan::expected_text(&e.path) {
            if let Some((head, _)) = e.message.split_once(", expected ") {
                e.message = head.to_owned();
            }
            e.expected = Some(x);
        }
        from_scenario_error(e)
    })?;
    Ok((spec, positions))
}

/// Refuses two parameters (or two paths of one) on the same path, where the later would
/// silently win (a whole array and then one of its elements is a way to vary them
/// differently, and stays allowed).
fn check_distinct_paths(
    parameters: &[ParameterSpec],
    positions: &Positions,
) -> Result<(), SweepError> {
    let mut seen: Vec<(usize, &str)> = Vec::new();
    for (i, p) in parameters.iter().enumerate() {
        let (key, paths) = match (&p.path, &p.paths) {
            (Some(one), _) => ("path", core::slice::from_ref(one)),
            (None, Some(many)) => ("paths", many.as_slice()),
            (None, None) => continue,
        };
        for path in paths {
            if let Some((j, _)) = seen.iter().find(|(_, q)| q == path) {
                let msg = format!(
                    "`{path}` is already set by parameter {} (each key may be varied once)",
                    j + 1
                );
                let key = format!("parameter[{i}].{key}");
                return Err(at_key(positions, ErrorKind::Conflict, &key, msg));
            }
            seen.push((i, path));
        }
    }
    Ok(())
}

/// Refuses `samples = 0` and more than [`MAX_CASES`] cases, before any case is made.
fn check_case_count(
    samples: u32,
    parameters: &[Parameter],
    positions: &Positions,
) -> Result<(), SweepError> {
    if samples == 0 {
        return Err(at_key(
            positions,
            ErrorKind::OutOfRange,
            "sweep.samples",
            "0 samples: must be >= 1".to_owned(),
        ));
    }
    // Grid sizes as u128: no product of u32 samples and grids below 2^64 values overflows.
    let grid = parameters.iter().fold(1_u128, |n, p| match &p.kind {
        ParamKind::Grid(v) => n.saturating_mul(v.len() as u128),
        _ => n,
    });
    let cases = grid.saturating_mul(u128::from(samples));
    if cases > MAX_CASES as u128 {
        let key = if samples > 1 {
            "sweep.samples"
        } else {
            "parameter"
        };
        return Err(at_key(
            positions,
            ErrorKind::OutOfRange,
            key,
            format!(
                "{cases} cases ({grid} grid point(s) x {samples} sample(s)): a sweep may have at most {MAX_CASES} cases; split it into several sweeps"
            ),
        ));
    }
    Ok(())
}

impl Sweep {
    /// Reads and validates a sweep file. `file` names it in labels (`FILE [scenario]` for
    /// an inline base), `stem` names the sweep when the file gives no `name`; `read_base` reads the file named by `sweep.base` (as written in the sweep
    /// file, typically relative to it) and returns its text and its name for messages.
    ///
    /// # Errors
    /// [`SweepError`]: the sweep file's problem with its location, an invalid base
    /// scenario, or the reader's error.
    pub fn parse(
        text: &str,
        file: &str,
        stem: &str,
        read_base: impl FnOnce(&str) -> Result<(String, String), String>,
    ) -> Result<Self, SweepError> {
        let (spec, positions) = read_file(text)?;
        let (base, base_label) = match (&spec.sweep.base, &spec.scenario) {
            (Some(_), Some(_)) => {
                return Err(at_key(
                    &positions,
                    ErrorKind::Conflict,
                    "scenario",
                    "give either sweep.base or an inline [scenario] table, not both".to_owned(),
                ));
            }
            (Some(b), None) => {
                let (t, label) = read_base(b).map_err(SweepError::Read)?;
                // Validate the base with locations in its own file.
                Scenario::from_toml_str(&t).map_err(|error| SweepError::Base {
                    label: label.clone(),
                    error,
                })?;
                let table: toml::Table = toml::from_str(&t).map_err(|e| SweepError::Base {
                    label: label.clone(),
                    error: ScenarioError::new(super::ErrorKind::Syntax, "", e.message()),
                })?;
                (table, label)
            }
            (None, Some(t)) => {
                let label = format!("{file} [scenario]");
                Scenario::from_toml_table(t).map_err(|error| SweepError::Base {
                    label: file.to_owned(),
                    error: error.nested("scenario", &positions),
                })?;
                (t.clone(), label)
            }
            (None, None) => {
                let table: toml::Table = toml::from_str(BUILTIN_TOML)
                    .map_err(|e| bad(text, None, &format!("the built-in demo: {}", e.message())))?;
                (table, BUILTIN_LABEL.to_owned())
            }
        };
        let mut parameters = Vec::new();
        for (i, p) in spec.parameters.iter().enumerate() {
            parameters.push(Parameter::parse(p, i, text, &base)?);
        }
        check_distinct_paths(&spec.parameters, &positions)?;
        check_case_count(spec.sweep.samples, &parameters, &positions)?;
        let name = spec.sweep.name.clone().unwrap_or_else(|| stem.to_owned());
        // `[design]`: its keys refuse the file; what only `cdock design` needs is kept.
        let located = |e: ScenarioError| from_scenario_error(e.located(&positions));
        let base_spec = Scenario::deserialize(toml::Value::Table(base.clone()))
            .map_err(|e| bad(text, None, &format!("the base scenario: {}", e.message())))?;
        let plan = spec.design.resolve(&base_spec).map_err(located)?;
        let mut sweep = Self {
            name,
            base,
            base_label,
            seed: spec.sweep.seed,
            samples: spec.sweep.samples,
            parameters,
            design: Ok(plan),
        };
        let cases = sweep.case_count().unwrap_or(0);
        let designable = check_designable(
            &plan,
            &base_spec,
            &sweep.base_label,
            spec.scenario.is_some(),
            &sweep.parameters,
            &spec.parameters,
            cases,
        );
        if let Err(e) = designable {
            sweep.design = Err(located(e));
        }
        Ok(sweep)
    }

    /// The horizon design's plan (`[design]` with its defaults resolved), or why this
    /// sweep cannot be designed on: a Lyapunov base, a parameter varying `t1_s` or `t2_s`,
    /// fewer cases than the target can be shown with (located in the sweep file).
    ///
    /// # Errors
    /// That reason.
    pub fn design(&self) -> Result<&DesignPlan, &SweepError> {
        self.design.as_ref()
    }

    /// Number of grid points.
    fn grid_points(&self) -> Option<usize> {
        self.parameters
            .iter()
            .try_fold(1_usize, |n, p| match &p.kind {
                ParamKind::Grid(v) => n.checked_mul(v.len()),
                _ => Some(n),
            })
    }

    /// Number of cases: grid points x samples.
    pub fn case_count(&self) -> Option<usize> {
        self.grid_points()?.checked_mul(self.samples as usize)
    }

    /// Case `index` (deterministic: see the module docs).
    pub fn case(&self, index: usize) -> Case {
        let samples = self.samples as usize;
        let mut grid = index / samples;
        // Mixed radix, first grid parameter slowest.
        let sizes: Vec<usize> = self
            .parameters
            .iter()
            .map(|p| match &p.kind {
                ParamKind::Grid(v) => v.len(),
                _ => 1,
            })
            .collect();
        let mut digits = vec![0_usize; sizes.len()];
        for (d, s) in digits.iter_mut().zip(&sizes).rev() {
            *d = grid % s;
            grid /= s;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(index as u64);
        let values = self
            .parameters
            .iter()
            .zip(&digits)
            .map(|(p, &d)| p.value(d, &mut rng))
            .collect();
        Case { index, values }
    }

    /// The scenario table of a case: the base with every parameter set.
    pub fn case_table(&self, case: &Case) -> toml::Table {
        let mut t = self.base.clone();
        for (p, v) in self.parameters.iter().zip(&case.values) {
            for path in &p.paths {
                set_path(&mut t, path, v.clone());
            }
        }
        t
    }

    /// The validated scenario of a case.
    ///
    /// # Errors
    /// [`ScenarioError`] if the case's values make an invalid scenario (for instance a
    /// dispersed mass below zero): the sweep's `invalid` outcome.
    pub fn case_scenario(&self, case: &Case) -> Result<Scenario, ScenarioError> {
        self.case_loaded(case, "").map(|l| l.scenario)
    }

    /// The loaded (validated and built) scenario of a case, named `label` in messages; its
    /// default name is the sweep's.
    ///
    /// # Errors
    /// As [`Sweep::case_scenario`].
    pub fn case_loaded(&self, case: &Case, label: &str) -> Result<Loaded, ScenarioError> {
        Loaded::from_table(self.case_table(case), label, self.name.as_str())
    }

    /// Runs one case: builds its scenario once and simulates it.
    #[must_use]
    pub fn run_case(&self, case: &Case) -> CaseOutcome {
        self.run_case_cancellable(case, None)
    }

    /// [`Sweep::run_case`] that stops when `cancel` becomes `true` (polled before every
    /// control step): the case is then [`CaseOutcome::Cancelled`].
    #[must_use]
    pub fn run_case_cancellable(&self, case: &Case, cancel: Option<&AtomicBool>) -> CaseOutcome {
        let loaded = match self.case_loaded(case, "") {
            Ok(l) => l,
            Err(e) => return CaseOutcome::Invalid(e),
        };
        let result = match cancel {
            Some(c) => loaded.run_cancellable(c),
            None => loaded.run(),
        };
        match result {
            Ok(r) => CaseOutcome::Ran(Box::new(r.summary)),
            Err(e) if e.is_cancelled() => CaseOutcome::Cancelled,
            Err(e) => CaseOutcome::Failed(e),
        }
    }

    /// Runs every case on `runner` (see the module docs: the outcomes, in case order, are
    /// the same for any number of threads); a case skipped after a cancellation is
    /// [`CaseOutcome::Cancelled`], and so is a running case, which stops at its next
    /// control step once `hooks.cancel` is set.
    #[must_use]
    pub fn run(&self, runner: &Runner, hooks: Hooks<'_>) -> Vec<CaseRun> {
        let cases: Vec<Case> = (0..self.case_count().unwrap_or(0))
            .map(|i| self.case(i))
            .collect();
        let outcomes = runner.map(
            &cases,
            |_, c| self.run_case_cancellable(c, hooks.cancel),
            hooks,
        );
        cases
            .into_iter()
            .zip(outcomes)
            .map(|(case, outcome)| CaseRun {
                case,
                outcome: outcome.unwrap_or(CaseOutcome::Cancelled),
            })
            .collect()
    }

    /// The parameter values of a case, one per column of [`Sweep::parameter_columns`]
    /// (arrays one element per column).
    #[must_use]
    pub fn case_cells(&self, case: &Case) -> Vec<toml::Value> {
        fn flat(v: &toml::Value, out: &mut Vec<toml::Value>) {
            match v {
                toml::Value::Array(a) => a.iter().for_each(|x| flat(x, out)),
                other => out.push(other.clone()),
            }
        }
        let mut out = Vec::new();
        for (p, v) in self.parameters.iter().zip(&case.values) {
            for _ in &p.paths {
                flat(v, &mut out);
            }
        }
        out
    }

    /// cases.csv column names of the parameters.
    pub fn parameter_columns(&self) -> Vec<String> {
        let mut out = Vec::new();
        for p in &self.parameters {
            for path in &p.paths {
                if p.width == 1 {
                    out.push(path.clone());
                } else {
                    out.extend((0..p.width).map(|i| format!("{path}[{i}]")));
                }
            }
        }
        out
    }
}

/// The checks of a sweep that only the design needs, on the resolved `plan`: a PTSMC base,
/// `t1_s` and `t2_s` not varied by a parameter (the design sets them), and enough cases
/// to show the target even if every case holds. Errors name the key path in the sweep file
/// (`parameter[1].paths`, `design.target`, `scenario.controller.kind` or `sweep.base`).
///
/// # Errors
/// [`ScenarioError`] of kind [`ErrorKind::Conflict`] or [`ErrorKind::OutOfRange`].
pub fn check_designable(
    plan: &DesignPlan,
    base: &Scenario,
    base_label: &str,
    inline_base: bool,
    parameters: &[Parameter],
    specs: &[ParameterSpec],
    cases: usize,
) -> Result<(), ScenarioError> {
    if base.controller.kind != ControllerKind::Ptsmc {
        let path = if inline_base {
            "scenario.controller.kind"
        } else {
            "sweep.base"
        };
        return Err(ScenarioError::new(
            ErrorKind::Conflict,
            path,
            format!(
                "the horizon design needs the predefined-time controller: the base scenario \
                 {base_label} has controller.kind = \"lyapunov\", which has no horizon T1 + T2"
            ),
        ));
    }
    for (i, (p, spec)) in parameters.iter().zip(specs).enumerate() {
        if let Some(path) = p.paths.iter().find(|q| *q == T1_PATH || *q == T2_PATH) {
            let key = if spec.path.is_some() { "path" } else { "paths" };
            return Err(ScenarioError::new(
                ErrorKind::Conflict,
                format!("parameter[{i}].{key}"),
                format!(
                    "parameter {} varies `{path}`, which the horizon design sets on every \
                     case itself (T1 + T2 at design.ratio); remove this parameter for \
                     `cdock design`",
                    i + 1
                ),
            ));
        }
    }
    let needed = plan.cases_needed();
    let cases = cases as u64;
    if cases < needed {
        let (best, _) = plan.judge(cases, cases);
        return Err(ScenarioError::new(
            ErrorKind::OutOfRange,
            "design.target",
            format!(
                "{cases} case(s) cannot show {} at {} confidence: even with every case held \
                 the lower bound is {}; at least {needed} cases are needed (more \
                 sweep.samples, or a lower design.target)",
                Num(plan.target),
                Num(plan.confidence),
                Num(best)
            ),
        ));
    }
    Ok(())
}
