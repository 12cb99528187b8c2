//! The cold allocation's worst case on the boards (issue 23 item 5; README "Flight reuse",
//! "The cold allocation on the boards"): the seeded sample of allocation inputs from the
//! whole hybrid docking (`cdock_core::demo::allocation_sample`, the one
//! `crates/cdock-core/tests/allocation/worst_case.rs` checks on the host), a subset of
//! [`BOARD_INPUTS`] of it evenly spread over its order, its three layouts as `cdock_config`s
//! (the exported hybrid configuration with the Coulomb model and the gun changed), the C
//! initialiser `demands.h` the board's program allocates, the statistics of the measured
//! instructions, and the bound on one cold allocation's instructions derived from the
//! search's fixed limits ([`CostModel`]).

use std::collections::BTreeMap;
use std::fmt::Write as _;

use cdock_core::allocation::{AllocatorConfig, SearchStats, search_work_bound};
use cdock_core::demo::{SampleInput, SampleKind, SampleLayout, allocation_sample, sample_configs};
use cdock_onboard::config::{CDOCK_COULOMB_POINT, CDOCK_GUN_NONE};
use cdock_onboard::export::{c_fields, hex_float, hex_floats};
use cdock_onboard::io::{CDOCK_POTENTIAL_DIFFERENCE_FREE, CDOCK_POTENTIAL_DIFFERENCE_LIMITED};
use cdock_onboard::{cdock_config, cdock_demand};
use nalgebra::{SMatrix, SVector};

use crate::protocol::SampleDemand;

/// Seed of the sample (as `worst_case.rs`).
pub const SEED: u64 = 23;
/// Dispersed starts of the sample (as `worst_case.rs`).
pub const DISPERSED: u32 = 2;
/// Open-limit demands of the sample (as `worst_case.rs`).
pub const OPEN_LIMIT: usize = 200;
/// Inputs of the sample the boards allocate: the inputs at `floor(i n / BOARD_INPUTS)` of
/// the `n` of the sample, `i = 0, 1, ...` (every kind and layout of the sample keeps its
/// share).
pub const BOARD_INPUTS: usize = 1000;

/// The layouts in the order of their index on the board (`SampleLayout as u32`).
pub const LAYOUTS: [(SampleLayout, &str); 3] = [
    (SampleLayout::Hybrid, "hybrid (Debye, electron gun)"),
    (SampleLayout::PointCharge, "point charges, electron gun"),
    (SampleLayout::NoGun, "point charges, no gun"),
];

/// The boards' part of the sample.
pub struct Sample {
    /// Inputs in the whole sample.
    pub total: usize,
    /// The inputs the boards allocate, with their index in the sample, ordered by layout,
    /// then index.
    pub inputs: Vec<(usize, SampleInput)>,
    /// The three layouts' configurations, by layout index.
    pub layouts: [cdock_config; 3],
    /// What the boards are given, in the order of `inputs`.
    pub demands: Vec<SampleDemand>,
    /// `search_work_bound` of the layouts (the same for all three: it depends on the
    /// objective and the solver's limits, which they share).
    pub bound: SearchStats,
}

fn layout_index(l: SampleLayout) -> u32 {
    match l {
        SampleLayout::Hybrid => 0,
        SampleLayout::PointCharge => 1,
        SampleLayout::NoGun => 2,
    }
}

/// The sample's layouts as `cdock_config`s: `hybrid` (the exported configuration of the
/// hybrid scenario) itself, with point charges, and with point charges and no gun. Fails
/// unless `cdock_config::parts` gives exactly the allocator configuration the sample
/// allocates each layout with.
fn layouts(hybrid: &cdock_config) -> Result<[cdock_config; 3], String> {
    let mut point = *hybrid;
    point.coulomb.model = CDOCK_COULOMB_POINT;
    point.coulomb.debye_length_m = 0.0;
    let mut no_gun = point;
    no_gun.allocator.gun_kind = CDOCK_GUN_NONE;
    no_gun.allocator.gun_beam_energy_ev = 0.0;
    no_gun.allocator.gun_current_max_a = 0.0;
    let out = [*hybrid, point, no_gun];
    let configs = sample_configs().map_err(|e| format!("the sample's configurations: {e}"))?;
    for (layout, config) in configs {
        let k = layout_index(layout) as usize;
        let got = out
            .get(k)
            .ok_or("layout index")?
            .parts()
            .map_err(|c| format!("layout {k}: the configuration is refused: {c:?}"))?;
        let want: AllocatorConfig = config;
        if got.allocator != want {
            return Err(format!(
                "layout {k} ({:?}): cdock_config::parts gives\n{:?}\nwhere the sample allocates with\n{want:?}",
                layout, got.allocator
            ));
        }
    }
    Ok(out)
}

/// The C demand of a sample input.
fn demand(s: &SampleInput) -> cdock_demand {
    let d = &s.demand;
    cdock_demand {
        force_rtn_n: d.force_rtn_n.into(),
        target_from_chaser_rtn_m: d.target_from_chaser_rtn_m.into(),
        environment_current_a: d.environment_current_a,
        max_potential_difference_v: d.max_potential_difference_v.unwrap_or(0.0),
        use_potential_difference_limit: if d.max_potential_difference_v.is_some() {
            CDOCK_POTENTIAL_DIFFERENCE_LIMITED
        } else {
            CDOCK_POTENTIAL_DIFFERENCE_FREE
        },
        reserved: 0,
    }
}

/// What an input stands for, in words (the classes the coverage check counts).
fn classes(s: &SampleInput) -> Vec<String> {
    let mut c = vec![format!("layout {:?}", s.layout)];
    match s.kind {
        SampleKind::Trajectory { run, stage } => {
            c.push(if run == 0 {
                "nominal start".into()
            } else {
                "dispersed start".into()
            });
            c.push(format!("stage {stage}"));
        }
        SampleKind::OpenLimit => c.push("open-limit demand".into()),
    }
    c.push(if s.demand.environment_current_a == 0.0 {
        "no plasma current".into()
    } else {
        "plasma current".into()
    });
    c.push(if s.demand.max_potential_difference_v.is_some() {
        "potential-difference limit (inside the final distance)".into()
    } else {
        "no potential-difference limit".into()
    });
    c
}

/// How many of `inputs` fall in each class ([`classes`]).
fn class_counts<'a>(inputs: impl Iterator<Item = &'a SampleInput>) -> BTreeMap<String, usize> {
    let mut m = BTreeMap::new();
    for s in inputs {
        for c in classes(s) {
            *m.entry(c).or_default() += 1;
        }
    }
    m
}

impl Sample {
    /// Builds the sample (three hybrid dockings on the host), takes the boards' inputs and
    /// the layouts of `hybrid`, the exported configuration; fails unless the boards' part
    /// keeps every class of input the whole sample has.
    pub fn build(hybrid: &cdock_config) -> Result<Self, String> {
        let all = allocation_sample(SEED, DISPERSED, OPEN_LIMIT)
            .map_err(|e| format!("the allocation sample: {e}"))?;
        let total = all.len();
        if total < BOARD_INPUTS {
            return Err(format!(
                "the sample has {total} inputs, fewer than {BOARD_INPUTS}"
            ));
        }
        let mut inputs: Vec<(usize, SampleInput)> = (0..BOARD_INPUTS)
            .filter_map(|i| {
                let k = i * total / BOARD_INPUTS;
                all.get(k).map(|s| (k, *s))
            })
            .collect();
        inputs.sort_by_key(|(k, s)| (layout_index(s.layout), *k));
        let whole = class_counts(all.iter());
        let part = class_counts(inputs.iter().map(|(_, s)| s));
        for class in whole.keys() {
            if !part.contains_key(class) {
                return Err(format!(
                    "the boards' {BOARD_INPUTS} inputs have no input of the sample's class {class:?}"
                ));
            }
        }
        let layouts = layouts(hybrid)?;
        let demands = inputs
            .iter()
            .map(|(k, s)| SampleDemand {
                layout: layout_index(s.layout),
                index: u32::try_from(*k).unwrap_or(u32::MAX),
                demand: demand(s),
            })
            .collect();
        let bound = search_work_bound(&inputs.first().ok_or("no inputs")?.1.config);
        for (_, s) in &inputs {
            if search_work_bound(&s.config) != bound {
                return Err("the layouts' search work bounds differ".into());
            }
        }
        Ok(Self {
            total,
            inputs,
            layouts,
            demands,
            bound,
        })
    }

    /// The classes of the boards' inputs with their counts, in words.
    pub fn coverage(&self) -> String {
        class_counts(self.inputs.iter().map(|(_, s)| s))
            .iter()
            .map(|(c, n)| format!("{n} {c}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// Whether the input at `i` (of `inputs`) is in the calibration part of the bound's
    /// derivation: the records of the nominal docking. The dispersed dockings and the
    /// open-limit demands are the part it is checked on.
    pub fn calibration(&self, i: usize) -> bool {
        matches!(
            self.inputs.get(i).map(|(_, s)| s.kind),
            Some(SampleKind::Trajectory { run: 0, .. })
        )
    }

    /// The C initialiser `demands.h` of the board's program: `CDOCK_LAYOUTS` and
    /// `CDOCK_DEMANDS` (`cdock_firmware_demand`, declared by `c/firmware.c` before it
    /// includes this file), every double exact.
    pub fn demands_h(&self) -> String {
        let mut s = format!(
            "/*\n * {} inputs of the allocation sample of cdock_core::demo::allocation_sample({SEED}, \
             {DISPERSED}, {OPEN_LIMIT}) ({} inputs; those at floor(i {} / {BOARD_INPUTS})), written \
             by\n * cdock-firmware-host: the three layouts (the exported configuration of \
             scenarios/hybrid.toml,\n * with point charges, and with point charges and no gun) \
             and per input its layout, its index\n * in the sample and its cdock_demand (force N \
             and target position m in chaser RTN, environment\n * current A, \
             potential-difference limit V). Every double is exact.\n */\n\nstatic const \
             cdock_config CDOCK_LAYOUTS[3] = {{\n",
            self.inputs.len(),
            self.total,
            self.total
        );
        for (k, c) in self.layouts.iter().enumerate() {
            let _ = writeln!(s, "    [{k}] = {{");
            s.push_str(&c_fields(c, 2));
            s.push_str("    },\n");
        }
        s.push_str("};\n\nstatic const cdock_firmware_demand CDOCK_DEMANDS[] = {\n");
        for d in &self.demands {
            let x = &d.demand;
            let _ = writeln!(
                s,
                "    {{{}u, {}u, {{{}, {}, {}, {}, {}u, 0u}}}},",
                d.layout,
                d.index,
                hex_floats(&x.force_rtn_n),
                hex_floats(&x.target_from_chaser_rtn_m),
                hex_float(x.environment_current_a),
                hex_float(x.max_potential_difference_v),
                x.use_potential_difference_limit
            );
        }
        s.push_str("};\n");
        s
    }

    /// The layouts file of the host reference: the three configurations' bytes.
    pub fn layouts_bin(&self) -> Vec<u8> {
        self.layouts
            .iter()
            .flat_map(|c| c.as_bytes().iter().copied())
            .collect()
    }
}

/// Number of terms of the cost model: a constant and five counters.
pub const TERMS: usize = 6;

/// The cost model's terms, in words (the counters of `SearchStats`).
pub const TERM_NAMES: [&str; TERMS] = [
    "per allocation",
    "per fixed-V_c solve",
    "per piece visited",
    "per lower bound",
    "per QP solve",
    "per active-set step",
];

/// The model's terms of an allocation's counters (`protocol::WORK_COUNTERS` order): 1,
/// evaluations, visits, bounds, QP solves, QP steps.
#[must_use]
pub fn terms(counters: &[u64; 10]) -> [f64; TERMS] {
    [
        1.0,
        counters[0] as f64,
        counters[1] as f64,
        counters[2] as f64,
        counters[5] as f64,
        counters[6] as f64,
    ]
}

/// The terms of `search_work_bound`: each counter at its limit.
#[must_use]
pub fn bound_terms(b: &SearchStats) -> [f64; TERMS] {
    [
        1.0,
        b.evaluations as f64,
        b.visits as f64,
        b.bounds as f64,
        b.solver.qp_solves as f64,
        b.solver.qp_steps as f64,
    ]
}

/// A cost model of one cold allocation: instructions at most `sum_k cost[k] term[k]`,
/// with per-unit costs (instructions) of the constant and of each counter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostModel {
    /// Instructions per unit of each term.
    pub cost: [f64; TERMS],
}

impl CostModel {
    /// The model's instructions for `terms`.
    #[must_use]
    pub fn predict(&self, terms: &[f64; TERMS]) -> f64 {
        self.cost.iter().zip(terms).map(|(c, t)| c * t).sum()
    }

    /// Per-unit costs fitted on `(terms, instructions)`: the non-negative least-squares fit
    /// of the relative error (every subset of the terms solved by its normal equations, the
    /// best one whose costs are all >= 0: the non-negative optimum), then scaled so that
    /// no input of `data` lies above it. `None` with no data or no non-negative solution.
    #[must_use]
    pub fn fit(data: &[([f64; TERMS], f64)]) -> Option<Self> {
        if data.is_empty() {
            return None;
        }
        // Columns scaled by their largest value, rows by 1/y (the relative error).
        let mut scale = [0.0_f64; TERMS];
        for (t, _) in data {
            for (s, x) in scale.iter_mut().zip(t) {
                *s = s.max(x.abs());
            }
        }
        let mut best: Option<(f64, [f64; TERMS])> = None;
        for mask in 1_u32..(1 << TERMS) {
            let on = |k: usize| mask & (1 << k) != 0 && scale[k] > 0.0;
            let mut a = SMatrix::<f64, TERMS, TERMS>::zeros();
            let mut b = SVector::<f64, TERMS>::zeros();
            for (t, y) in data {
                let row: [f64; TERMS] =
                    core::array::from_fn(|k| if on(k) { t[k] / scale[k] / y } else { 0.0 });
                for i in 0..TERMS {
                    b[i] += row[i];
                    for j in 0..TERMS {
                        a[(i, j)] += row[i] * row[j];
                    }
                }
            }
            for k in 0..TERMS {
                if !on(k) {
                    a[(k, k)] = 1.0;
                }
            }
            let Some(x) = a.lu().solve(&b) else {
                continue;
            };
            if x.iter().any(|v| !v.is_finite() || *v < 0.0) {
                continue;
            }
            let cost: [f64; TERMS] =
                core::array::from_fn(|k| if on(k) { x[k] / scale[k] } else { 0.0 });
            let sse: f64 = data
                .iter()
                .map(|(t, y)| {
                    let p: f64 = cost.iter().zip(t).map(|(c, x)| c * x).sum();
                    ((y - p) / y).powi(2)
                })
                .sum();
            if best.is_none_or(|(s, _)| sse < s) {
                best = Some((sse, cost));
            }
        }
        let (_, cost) = best?;
        let model = Self { cost };
        let worst = data
            .iter()
            .map(|(t, y)| y / model.predict(t))
            .fold(0.0_f64, f64::max);
        (worst.is_finite() && worst > 0.0).then(|| Self {
            cost: cost.map(|c| c * worst),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Instructions made by hand from known per-unit costs: the fit finds them (the data lie
    /// on the model, so the scale is 1), and with one input raised by 10 % the model is
    /// scaled to lie on or above every input.
    #[test]
    fn the_fit_recovers_known_costs_and_covers_its_data() {
        let cost = [5000.0, 300.0, 0.0, 40.0, 1200.0, 90.0];
        let data: Vec<([f64; TERMS], f64)> = (0..40)
            .map(|i| {
                let f = f64::from(i);
                let t = [
                    1.0,
                    1.0 + (i % 7) as f64,
                    3.0 + f,
                    f * f,
                    2.0 + (i % 5) as f64,
                    10.0 + 3.0 * f + (i % 3) as f64,
                ];
                let y: f64 = cost.iter().zip(&t).map(|(c, x)| c * x).sum();
                (t, y)
            })
            .collect();
        let m = CostModel::fit(&data).unwrap();
        for (got, want) in m.cost.iter().zip(cost) {
            assert!((got - want).abs() <= 1e-6 * want.max(1.0), "{got} {want}");
        }
        let mut raised = data.clone();
        raised[17].1 *= 1.1;
        let m = CostModel::fit(&raised).unwrap();
        for (t, y) in &raised {
            assert!(m.predict(t) >= *y * (1.0 - 1e-12));
        }
        assert!(CostModel::fit(&[]).is_none());
    }

    #[test]
    fn bound_terms_are_the_counters_at_their_limits() {
        let b = SearchStats {
            evaluations: 96,
            visits: 4338,
            bounds: 416_448,
            solver: cdock_core::allocation::SolverWork {
                qp_solves: 192,
                qp_steps: 192 * 38_084,
                max_qp_steps: 38_084,
                hot_tries: 96,
            },
            ..SearchStats::ZERO
        };
        assert_eq!(
            bound_terms(&b),
            [1.0, 96.0, 4338.0, 416_448.0, 192.0, 7_312_128.0]
        );
        let counters = [96, 4338, 416_448, 192, 2, 192, 7_312_128, 38_084, 96, 1];
        assert_eq!(terms(&counters), bound_terms(&b));
    }
}
