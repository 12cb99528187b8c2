//! What a run leaves behind, as the CLI writes it and the Python package returns it: the
//! time series as CSV text (columns from [`crate::sim::COLUMNS`]), the run report
//! (`summary.json`: the core's [`Summary`] plus what a reader needs to draw the run), and
//! the run report of a [`Loaded`] scenario. The scenario layer ([`crate::scenario`]) is the
//! input side; this is the output side (the names a results folder may have are checked by
//! [`crate::check::names`]).
//!
//! Floats are written in the shortest text that reads back to the same `f64` ([`fmt_f64`];
//! serde_json does the same for the report), so a reader gets the simulation's values bit
//! for bit.

use serde::{Deserialize, Serialize};

use crate::scenario::{Built, Loaded};
use crate::sim::columns::{RunColumn, columns_for};
use crate::sim::{
    ACTUATOR_COLUMNS, Actuation, AllocatorKind, COLUMNS, ColumnType, FinalPotentials,
    KNOWLEDGE_COLUMNS, Outcome, PLASMA_COLUMNS, Record, SimResult, Summary,
};
use crate::thruster::Electrospray;

/// A float in the shortest text that reads back to the same value: plain for
/// `1e-4 <= |x| < 1e15` and zero, scientific otherwise (`inf`, `-inf`, `NaN` for the
/// others). The same value always gives the same text (results are byte-reproducible).
#[must_use]
pub fn fmt_f64(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The `timeseries.csv` header of a run with these records, for controller `kind`
/// (`ptsmc` or `lyapunov`): [`COLUMNS`], then the actuator columns of an allocated run.
#[must_use]
pub fn timeseries_header(records: &[Record], kind: &str) -> Vec<&'static str> {
    columns_for(records)
        .iter()
        .flat_map(|c| c.csv_names(kind).iter().copied())
        .collect()
}

/// Every column name a run can write (for documentation checks); the per-thruster
/// currents as the patterns `i_plus_<k>_a`, `i_minus_<k>_a`.
#[must_use]
pub fn all_timeseries_names() -> Vec<&'static str> {
    let mut names = Vec::new();
    for kind in ["ptsmc", "lyapunov"] {
        for c in COLUMNS
            .iter()
            .chain(ACTUATOR_COLUMNS)
            .chain(PLASMA_COLUMNS)
            .chain(KNOWLEDGE_COLUMNS)
        {
            let these: &[&'static str] = if c.per_thruster {
                &["i_plus_<k>_a", "i_minus_<k>_a"]
            } else {
                c.csv_names(kind)
            };
            for n in these {
                if !names.contains(n) {
                    names.push(*n);
                }
            }
        }
    }
    names
}

/// The cells of one CSV row.
fn row_cells(r: &Record, columns: &[RunColumn], out: &mut Vec<String>) {
    let mut v = Vec::new();
    for c in columns {
        v.clear();
        (c.column.values)(r, &mut v);
        out.extend(v.iter().map(|x| match c.column.ty {
            ColumnType::Float => fmt_f64(*x),
            ColumnType::Bool => u8::from(*x != 0.0).to_string(),
            // Counts are small non-negative integers, exact in f64.
            ColumnType::Integer => format!("{x:.0}"),
        }));
    }
}

/// The whole `timeseries.csv` text: the header and one line per record, `\n`-terminated.
/// No cell needs quoting (names and numbers only).
#[must_use]
pub fn timeseries_csv(records: &[Record], kind: &str) -> String {
    let columns = columns_for(records);
    let mut s = timeseries_header(records, kind).join(",");
    s.push('\n');
    let mut cells = Vec::new();
    for r in records {
        cells.clear();
        row_cells(r, &columns, &mut cells);
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// The `preflight` block of the report: the closed-form demand at t = 0 against the
/// authority (docs/model.md section 9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Preflight {
    /// Closed-form demand at t = 0, m/s^2.
    pub initial_demand_mps2: f64,
    /// Smallest per-axis authority at the initial mass, m/s^2 (null: no limit).
    pub authority_mps2: Option<f64>,
    /// Whether the demand exceeds the authority.
    pub exceeded: bool,
}

/// The `actuation` block of the report for an allocated run: what the figures draw the
/// limits from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActuationInfo {
    /// `active_set`, `clarabel` or `simplified`.
    pub allocator: String,
    /// Thrusters in the layout.
    pub thruster_count: usize,
    /// Thrust direction of each thruster, chaser body frame (= chaser RTN).
    pub thruster_directions_body: Vec<[f64; 3]>,
    /// Maximum current of each emitter polarity, A.
    pub thruster_current_max_a: Vec<f64>,
    /// Chaser potential limit in use, V (`V_c,max`, or `min V_th` without a gun).
    pub chaser_voltage_limit_v: f64,
    /// Target potential limit `V_t,max`, V.
    pub target_voltage_max_v: f64,
    /// Maximum gun current, A (null: no gun).
    pub gun_current_max_a: Option<f64>,
    /// Centre distance inside which the potentials are brought together, m.
    pub final_distance_m: f64,
    /// Largest `|V_t - V_c|` inside it, V.
    pub safe_potential_difference_v: f64,
    /// `zero` (both potentials to zero inside the final distance) or `equal`.
    pub final_potentials: String,
    /// Contact above this `|V_t - V_c|` is arcing, V.
    pub arcing_limit_v: f64,
}

impl ActuationInfo {
    /// The block for `actuation` (`None` for ideal actuation).
    #[must_use]
    pub fn of(actuation: &Actuation) -> Option<Self> {
        let Actuation::Allocated(a) = actuation else {
            return None;
        };
        let thrusters = a.config.thrusters.as_slice();
        Some(Self {
            allocator: a.kind.name().to_owned(),
            thruster_count: thrusters.len(),
            thruster_directions_body: thrusters
                .iter()
                .map(|t| t.direction_body().into())
                .collect(),
            thruster_current_max_a: thrusters.iter().map(Electrospray::current_max_a).collect(),
            chaser_voltage_limit_v: a.config.chaser_voltage_limit_v(),
            target_voltage_max_v: a.config.target_voltage_max_v,
            gun_current_max_a: a.config.gun.map(|g| g.current_max_a()),
            final_distance_m: a.final_distance_m,
            safe_potential_difference_v: a.safe_potential_difference_v,
            final_potentials: match a.final_potentials {
                FinalPotentials::Zero => "zero",
                FinalPotentials::Equal => "equal",
            }
            .to_owned(),
            arcing_limit_v: a.arcing_limit_v,
        })
    }
}

/// The warnings a finished run adds to the pre-flight ones of [`Built::warnings`] (the CLI
/// prints them on stderr after the run; [`RunReport::warnings`] holds both).
///
/// One today: the eq 71 mode (`allocator = "simplified"`) keeps no charge balance by
/// design, so its chaser potential (the `V_c` limit, +20 kV in the demo) is not one the
/// craft could hold; the warning names the largest charge-balance residual of the run
/// ([`Summary::max_charge_residual_a`], A, in the shortest text that reads back to it).
#[must_use]
pub fn run_warnings(actuation: &Actuation, summary: &Summary) -> Vec<String> {
    match actuation {
        Actuation::Allocated(a) if a.kind == AllocatorKind::Simplified => vec![format!(
            "allocator = \"simplified\" (the paper's eq 71) keeps no charge balance: the largest charge-balance residual of this run is {} A, so its chaser potential (limit {} V) is not one the craft could hold; allocator = \"active_set\" keeps the charge balanced",
            fmt_f64(summary.max_charge_residual_a),
            fmt_f64(a.config.chaser_voltage_limit_v()),
        )],
        _ => Vec::new(),
    }
}

/// Where a run came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioInfo {
    /// Scenario name.
    pub name: String,
    /// File it was read from, or `<built-in demo>` (Python: `<string>`, `<dict>`).
    pub source: String,
    /// `ptsmc` or `lyapunov`.
    pub controller: String,
}

/// The run report (`summary.json`): the core's run summary plus what the figures and
/// readers need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Version of cdock that wrote it.
    pub cdock_version: String,
    /// The scenario.
    pub scenario: ScenarioInfo,
    /// Whether the chaser docked.
    pub docked: bool,
    /// Docking time, s (null if it did not dock).
    pub docking_time_s: Option<f64>,
    /// `T1 + T2`, s (null for the Lyapunov law).
    pub guarantee_time_s: Option<f64>,
    /// Docking point, m, target LVLH.
    pub docking_point_lvlh_m: [f64; 3],
    /// Target sphere radius, m.
    pub radius_target_m: f64,
    /// Chaser sphere radius, m.
    pub radius_chaser_m: f64,
    /// Docking position tolerance, m.
    pub position_tolerance_m: f64,
    /// Per-axis actuator force limit, N, chaser RTN (null: none).
    pub force_max_n: Option<[f64; 3]>,
    /// The pre-flight check (PTSMC only).
    pub preflight: Option<Preflight>,
    /// The allocation's limits (null: ideal actuation).
    pub actuation: Option<ActuationInfo>,
    /// Warnings: the pre-flight ones printed before the run ([`Built::warnings`]), then
    /// those of the finished run ([`run_warnings`]: the eq 71 mode's charge balance).
    pub warnings: Vec<String>,
    /// The core's summary (outcome, times, delta-v, saturation, guarantee, separations).
    pub summary: Summary,
}

impl RunReport {
    /// The report of a run of `built` named `name`, read from `source`.
    #[must_use]
    pub fn new(name: &str, source: &str, built: &Built, result: &SimResult) -> Self {
        let s = &result.summary;
        let geometry = &built.config.geometry;
        let docked = s.outcome == Outcome::Docked;
        Self {
            cdock_version: env!("CARGO_PKG_VERSION").to_owned(),
            scenario: ScenarioInfo {
                name: name.to_owned(),
                source: source.to_owned(),
                controller: built.controller.kind().to_owned(),
            },
            docked,
            docking_time_s: docked.then_some(s.end_time_s),
            guarantee_time_s: s.guarantee_time_s,
            docking_point_lvlh_m: geometry.docking_point_m().into(),
            radius_target_m: geometry.radius_target_m(),
            radius_chaser_m: geometry.radius_chaser_m(),
            position_tolerance_m: built.config.docking.position_m,
            force_max_n: built.limit.map(|l| l.force_max_n().into()),
            preflight: built.authority.map(|a| Preflight {
                initial_demand_mps2: a.initial_demand_mps2,
                authority_mps2: a.authority_mps2,
                exceeded: a.exceeded,
            }),
            actuation: ActuationInfo::of(&built.config.actuation),
            warnings: built
                .warnings
                .iter()
                .map(ToString::to_string)
                .chain(run_warnings(&built.config.actuation, s))
                .collect(),
            summary: s.clone(),
        }
    }

    /// The report as pretty JSON with a final newline (the text of `summary.json`).
    ///
    /// # Errors
    /// Only if serde_json fails (not expected for these types).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        let mut s = serde_json::to_string_pretty(self)?;
        s.push('\n');
        Ok(s)
    }
}

impl Loaded {
    /// The run report (`summary.json`) of a run of this scenario.
    #[must_use]
    pub fn report(&self, result: &SimResult) -> RunReport {
        RunReport::new(self.name(), &self.label, &self.built, result)
    }
}
