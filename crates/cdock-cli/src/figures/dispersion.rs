//! The figures of a sweep (`cdock sweep --plot`): how its cases are dispersed.
//!
//! Drawn from the cases' summaries ([`CaseRun`]), PNG and SVG as the figures of a run
//! ([`super::write_figure`]), into the sweep's results folder before it is swapped in:
//!
//! - `docking_time_histogram`: docking time of the docked cases (s, min or h);
//! - `propellant_histogram`: propellant of the docked cases, mg;
//! - `docking_time_vs_propellant`: the time of each completed case's end (docking,
//!   contact, stop or timeout) against its propellant, coloured by outcome;
//! - `closest_approach_ecdf`: the empirical distribution function of the closest approach
//!   between the centres (`min_distance_m`) of the completed cases, with the contact
//!   distance `R_t + R_c` of the cases' scenarios marked;
//! - `saturated_fraction_per_case`: the saturated fraction of each case against its
//!   index, coloured by the predefined-time guarantee's verdict.
//!
//! Histograms have `ceil(sqrt(n))` bins (at most [`MAX_BINS`]) of equal width from the
//! smallest to the largest value, the last bin closed (numpy's `histogram`, and
//! `cdock.plot`'s dispersion figures); equal values get one unit either side. A figure
//! without data (no case docked, none completed) is skipped and the reason printed.
//! Invalid and failed cases are counted in the legends and marked in the last figure.
//! The work and the files are bounded for any number of cases: the scatter draws one dot
//! per 3-pixel cell and outcome, the last figure at most [`MAX_STEMS`] stems.

use std::collections::HashSet;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use cdock_core::scenario::sweep::{Case, CaseRun};
use cdock_core::scenario::{CaseOutcome, Scenario, Sweep};
use cdock_core::sim::{Guarantee, Outcome};

use super::axes::{
    GREEN, Key, ORANGE, PURPLE, Stroke, beside_key, key, lin_range, lin_tick, line, padded,
    side_legend, span, styled_mesh, time_unit,
};
use super::{CAPTION, Draw, DrawResult, FONT, LABEL, TICK, write_figure};
use crate::error::CliError;

/// Most bins of a histogram.
pub const MAX_BINS: usize = 50;
/// Most stems of the saturated-fraction figure: beyond, each stem is the largest of
/// consecutive cases.
pub const MAX_STEMS: usize = 1500;
/// Side of the pixel cells of the scatter: one dot per cell and outcome.
const CELL_PX: i32 = 3;
const GREY: RGBColor = RGBColor(120, 120, 120);

/// The figures of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepFigure {
    /// Histogram of the docking time of the docked cases.
    DockingTime,
    /// Histogram of the propellant of the docked cases.
    Propellant,
    /// End time against propellant per completed case, coloured by outcome.
    TimePropellant,
    /// ECDF of the closest approach, with the contact distance.
    ClosestApproach,
    /// Saturated fraction per case, coloured by the guarantee's verdict.
    Saturation,
}

impl SweepFigure {
    /// Every figure, in drawing order.
    pub const ALL: [Self; 5] = [
        Self::DockingTime,
        Self::Propellant,
        Self::TimePropellant,
        Self::ClosestApproach,
        Self::Saturation,
    ];

    /// File stem.
    pub fn name(self) -> &'static str {
        match self {
            Self::DockingTime => "docking_time_histogram",
            Self::Propellant => "propellant_histogram",
            Self::TimePropellant => "docking_time_vs_propellant",
            Self::ClosestApproach => "closest_approach_ecdf",
            Self::Saturation => "saturated_fraction_per_case",
        }
    }

    /// Whether it needs docked cases (else completed ones).
    fn needs_docked(self) -> bool {
        matches!(self, Self::DockingTime | Self::Propellant)
    }
}

/// Every file name the sweep figures can have (the optional files of `cdock sweep`).
pub fn file_names() -> Vec<&'static str> {
    vec![
        "docking_time_histogram.png",
        "docking_time_histogram.svg",
        "propellant_histogram.png",
        "propellant_histogram.svg",
        "docking_time_vs_propellant.png",
        "docking_time_vs_propellant.svg",
        "closest_approach_ecdf.png",
        "closest_approach_ecdf.svg",
        "saturated_fraction_per_case.png",
        "saturated_fraction_per_case.svg",
    ]
}

/// One completed case as the figures draw it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Completed {
    /// Case index, from 0.
    pub index: usize,
    /// How it ended.
    pub outcome: Outcome,
    /// The predefined-time guarantee's verdict.
    pub guarantee: Guarantee,
    /// Time of the ending event (docking, contact, stop) or of the timeout, s.
    pub end_time_s: f64,
    /// Propellant used, kg (0 for ideal actuation).
    pub propellant_kg: f64,
    /// Smallest centre distance over the run, m.
    pub min_distance_m: f64,
    /// Saturated control steps / control steps.
    pub saturated_fraction: f64,
    /// `R_t + R_c` of the case's scenario, m (`None`: its geometry could not be read).
    pub contact_m: Option<f64>,
}

/// A sweep's cases as the figures draw them.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepData {
    /// The sweep's name (the titles).
    pub name: String,
    /// Every case.
    pub cases: usize,
    /// The completed cases, in case order.
    pub completed: Vec<Completed>,
    /// Indices of the cases whose scenario is invalid.
    pub invalid: Vec<usize>,
    /// Indices of the cases whose simulation failed (or that were cancelled).
    pub failed: Vec<usize>,
}

/// `R_t + R_c` of a case's scenario, m: its `[geometry]` with the defaults, read from the
/// case's table (not built again).
fn contact_distance(sweep: &Sweep, case: &Case) -> Option<f64> {
    let s: Scenario = toml::Value::Table(sweep.case_table(case)).try_into().ok()?;
    Some(s.geometry.radius_target_m + s.geometry.radius_chaser_m)
}

impl SweepData {
    /// The cases of `sweep` and what became of them.
    pub fn new(sweep: &Sweep, runs: &[CaseRun]) -> Self {
        let mut d = Self {
            name: sweep.name.clone(),
            cases: runs.len(),
            completed: Vec::new(),
            invalid: Vec::new(),
            failed: Vec::new(),
        };
        for r in runs {
            let index = r.case.index;
            match &r.outcome {
                CaseOutcome::Ran(s) => d.completed.push(Completed {
                    index,
                    outcome: s.outcome,
                    guarantee: s.guarantee,
                    end_time_s: s.end_time_s,
                    propellant_kg: s.propellant_kg,
                    min_distance_m: s.min_distance_m,
                    saturated_fraction: s.saturated_fraction,
                    contact_m: contact_distance(sweep, &r.case),
                }),
                CaseOutcome::Invalid(_) => d.invalid.push(index),
                _ => d.failed.push(index),
            }
        }
        d
    }

    fn docked(&self) -> impl Iterator<Item = &Completed> {
        self.completed
            .iter()
            .filter(|c| c.outcome == Outcome::Docked)
    }

    fn title(&self, what: &str) -> String {
        format!("{}: {what}", self.name)
    }

    /// The distinct contact distances `R_t + R_c` of the completed cases, m, ascending.
    pub fn contacts(&self) -> Vec<f64> {
        let mut c: Vec<f64> = self
            .completed
            .iter()
            .filter_map(|c| c.contact_m)
            .filter(|x| x.is_finite())
            .collect();
        c.sort_by(f64::total_cmp);
        c.dedup();
        c
    }
}

/// A histogram: `counts[i]` values in `[edges[i], edges[i + 1])`, the last bin closed.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// Bin edges, ascending (one more than the bins).
    pub edges: Vec<f64>,
    /// Values per bin.
    pub counts: Vec<usize>,
}

/// Bins of a histogram of `n` values: `ceil(sqrt(n))`, 1 to [`MAX_BINS`].
pub fn bins_for(n: usize) -> usize {
    ((n as f64).sqrt().ceil() as usize).clamp(1, MAX_BINS)
}

impl Histogram {
    /// The histogram of the finite `values` with [`bins_for`] bins of equal width from
    /// the smallest to the largest (one unit either side if they are equal), as numpy's
    /// `histogram(values, bins)`; `None` without a finite value.
    pub fn of(values: &[f64]) -> Option<Self> {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let (lo, hi) = span(v.iter().copied());
        if v.is_empty() {
            return None;
        }
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, hi + 0.5)
        };
        let k = bins_for(v.len());
        let step = (hi - lo) / k as f64;
        let mut edges: Vec<f64> = (0..=k).map(|i| i as f64 * step + lo).collect();
        edges[k] = hi;
        let mut counts = vec![0; k];
        for x in v {
            let mut i = (((x - lo) / (hi - lo) * k as f64) as usize).min(k - 1);
            // The rounding of the division can put a value next to its bin.
            if i > 0 && x < edges[i] {
                i -= 1;
            } else if i + 1 < k && x >= edges[i + 1] {
                i += 1;
            }
            counts[i] += 1;
        }
        Some(Self { edges, counts })
    }
}

/// The empirical distribution function of the finite `values`: the sorted values, each
/// with the fraction of values at or below it (`i / N` for the `i`-th, the last 1).
pub fn ecdf(values: &[f64]) -> Vec<(f64, f64)> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    v.into_iter()
        .enumerate()
        .map(|(i, x)| (x, (i + 1) as f64 / n))
        .collect()
}

/// The docking times of the docked cases in the unit of the axis: (values, seconds per
/// unit, unit).
pub fn docking_times(d: &SweepData) -> (Vec<f64>, f64, &'static str) {
    let t: Vec<f64> = d.docked().map(|c| c.end_time_s).collect();
    let (tu, tl) = time_unit(span(t.iter().copied()).1.max(1.0));
    (t.iter().map(|t| t / tu).collect(), tu, tl)
}

/// The propellant of the docked cases, mg.
pub fn propellants_mg(d: &SweepData) -> Vec<f64> {
    d.docked().map(|c| c.propellant_kg * 1e6).collect()
}

/// The points of the scatter, one per completed case in case order: (outcome, propellant
/// in mg, end time in the unit), with the seconds per unit and the unit.
pub fn scatter_points(d: &SweepData) -> (Vec<(Outcome, f64, f64)>, f64, &'static str) {
    let t_max = span(d.completed.iter().map(|c| c.end_time_s)).1.max(1.0);
    let (tu, tl) = time_unit(t_max);
    let points = d
        .completed
        .iter()
        .map(|c| (c.outcome, c.propellant_kg * 1e6, c.end_time_s / tu))
        .collect();
    (points, tu, tl)
}

/// A stem of the saturated-fraction figure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stem {
    /// Where it stands: the case index (the middle of its cases when grouped).
    pub x: f64,
    /// Saturated fraction in percent (the largest of its cases).
    pub percent: f64,
    /// The verdict (the worst of its cases: void, missed, undecided, not applicable,
    /// held); `None` for cases that did not complete.
    pub verdict: Option<Guarantee>,
}

/// How bad a verdict is, for a stem of several cases.
fn severity(g: Option<Guarantee>) -> u8 {
    match g {
        None => 0,
        Some(Guarantee::Held) => 1,
        Some(Guarantee::NotApplicable) => 2,
        Some(Guarantee::Undecided) => 3,
        Some(Guarantee::Missed) => 4,
        Some(Guarantee::VoidSaturated) => 5,
    }
}

/// The stems of the saturated-fraction figure and the cases per stem: one per case up
/// to [`MAX_STEMS`] cases, else one per group of consecutive cases.
pub fn stems(d: &SweepData) -> (Vec<Stem>, usize) {
    let mut per_case: Vec<Option<(f64, Guarantee)>> = vec![None; d.cases];
    for c in &d.completed {
        if let Some(slot) = per_case.get_mut(c.index) {
            *slot = Some((100.0 * c.saturated_fraction, c.guarantee));
        }
    }
    let group = d.cases.div_ceil(MAX_STEMS).max(1);
    let stems = per_case
        .chunks(group)
        .enumerate()
        .map(|(k, cases)| {
            let first = (k * group) as f64;
            let percent = cases.iter().flatten().map(|c| c.0).fold(0.0, f64::max);
            let verdict = cases
                .iter()
                .map(|c| c.map(|c| c.1))
                .max_by_key(|g| severity(*g))
                .flatten();
            Stem {
                x: first + (cases.len() - 1) as f64 / 2.0,
                percent,
                verdict,
            }
        })
        .collect();
    (stems, group)
}

/// Colour of an outcome in the scatter.
fn outcome_colour(o: Outcome) -> RGBColor {
    match o {
        Outcome::Docked => GREEN,
        Outcome::Timeout => ORANGE,
        Outcome::Collision => RED,
        Outcome::SoftContact => PURPLE,
        Outcome::Arcing => BLUE,
        Outcome::StoppedSaturated => BLACK,
    }
}

/// Colour of a verdict (`None`: not completed).
fn verdict_colour(g: Option<Guarantee>) -> RGBColor {
    match g {
        Some(Guarantee::Held) => GREEN,
        Some(Guarantee::VoidSaturated) => RED,
        Some(Guarantee::Missed) => ORANGE,
        Some(Guarantee::Undecided) => PURPLE,
        Some(Guarantee::NotApplicable) => BLUE,
        None => GREY,
    }
}

/// A verdict in words, for the legend.
fn verdict_text(g: Option<Guarantee>) -> &'static str {
    match g {
        Some(Guarantee::Held) => "guarantee held",
        Some(Guarantee::VoidSaturated) => "guarantee void: saturated",
        Some(Guarantee::Missed) => "guarantee missed",
        Some(Guarantee::Undecided) => "undecided: ended before T1 + T2",
        Some(Guarantee::NotApplicable) => "no guarantee: Lyapunov law",
        None => "not run: invalid or failed",
    }
}

/// The legend lines counting the cases that did not dock or did not run.
fn breakdown(d: &SweepData) -> Vec<Key> {
    let others: Vec<String> = Outcome::ALL
        .into_iter()
        .filter(|o| *o != Outcome::Docked)
        .filter_map(|o| {
            let n = d.completed.iter().filter(|c| c.outcome == o).count();
            (n > 0).then(|| format!("{n} {}", o.name()))
        })
        .collect();
    let mut keys = Vec::new();
    if !others.is_empty() {
        keys.push(key(
            Stroke::Text,
            format!("not docked: {}", two_a_line(&others)),
        ));
    }
    keys.extend(not_run(d));
    keys
}

/// The legend line counting the cases that did not run, if any.
fn not_run(d: &SweepData) -> Option<Key> {
    (!d.invalid.is_empty() || !d.failed.is_empty()).then(|| {
        key(
            Stroke::Text,
            format!(
                "not run: {} invalid,\n{} failed",
                d.invalid.len(),
                d.failed.len()
            ),
        )
    })
}

/// `items` joined by commas, two a line (the legend strip is narrow).
fn two_a_line(items: &[String]) -> String {
    items
        .chunks(2)
        .map(|c| c.join(", "))
        .collect::<Vec<_>>()
        .join(",\n")
}

/// What `cdock sweep --plot` drew.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Drawn {
    /// The figures written (`.png` and `.svg` each).
    pub names: Vec<&'static str>,
    /// The figures skipped, each with the reason.
    pub skipped: Vec<String>,
}

impl Drawn {
    /// Prints what was drawn and what was skipped (stdout, after the sweep's summary).
    pub fn print(&self) {
        if !self.names.is_empty() {
            println!("  figures: {} (.png and .svg)", self.names.join(", "));
        }
        for s in &self.skipped {
            println!("  figure skipped: {s}");
        }
    }
}

/// Draws every sweep figure that has data into `dir`; returns what was drawn and skipped.
///
/// # Errors
/// [`CliError::Internal`] if a file cannot be written.
pub fn draw_all(dir: &Path, sweep: &Sweep, runs: &[CaseRun]) -> Result<Drawn, CliError> {
    draw_data(dir, &SweepData::new(sweep, runs))
}

fn draw_data(dir: &Path, d: &SweepData) -> Result<Drawn, CliError> {
    let mut drawn = Drawn::default();
    let docked = d.docked().count();
    for fig in SweepFigure::ALL {
        let why = if d.completed.is_empty() {
            Some(format!(
                "no case completed ({} invalid, {} failed)",
                d.invalid.len(),
                d.failed.len()
            ))
        } else if fig.needs_docked() && docked == 0 {
            Some("no case docked".to_owned())
        } else {
            None
        };
        if let Some(why) = why {
            drawn.skipped.push(format!("{}: {why}", fig.name()));
            continue;
        }
        write_figure(dir, fig.name(), &Plot(fig, d))?;
        drawn.names.push(fig.name());
    }
    Ok(drawn)
}

/// A sweep figure with its data.
struct Plot<'a>(SweepFigure, &'a SweepData);

impl Draw for Plot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let d = self.1;
        match self.0 {
            SweepFigure::DockingTime => {
                let (t, _, tl) = docking_times(d);
                let what = "docking time of the docked cases";
                histogram(
                    root,
                    d,
                    &t,
                    &format!("docking time ({tl})"),
                    tl,
                    what,
                    vec![],
                )
            }
            SweepFigure::Propellant => {
                let p = propellants_mg(d);
                let note = if span(p.iter().copied()).1 == 0.0 {
                    vec![key(
                        Stroke::Text,
                        "every case used 0 mg: ideal\nactuation models no propellant",
                    )]
                } else {
                    vec![]
                };
                let what = "propellant of the docked cases";
                histogram(root, d, &p, "propellant (mg)", "mg", what, note)
            }
            SweepFigure::TimePropellant => scatter(root, d),
            SweepFigure::ClosestApproach => closest_approach(root, d),
            SweepFigure::Saturation => saturation(root, d),
        }
    }
}

/// A range that is not empty: one unit either side of equal ends.
fn widened((lo, hi): (f64, f64)) -> (f64, f64) {
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// Tick labels of a count axis: whole numbers only.
fn count_label(v: &f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        String::new()
    }
}

fn histogram<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &SweepData,
    values: &[f64],
    x_desc: &str,
    unit: &str,
    what: &str,
    notes: Vec<Key>,
) -> DrawResult<DB> {
    let Some(h) = Histogram::of(values) else {
        return Ok(());
    };
    let root = root.titled(&d.title(what), (FONT, CAPTION))?;
    let (area, key_area) = beside_key(&root);
    let (lo, hi) = (h.edges[0], h.edges[h.edges.len() - 1]);
    let top = h.counts.iter().copied().max().unwrap_or(0).max(1) as f64;
    let mut chart = ChartBuilder::on(&area)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(lin_range(padded((lo, hi), 0.03)), 0.0..top * 1.15)?;
    styled_mesh(&mut chart, LABEL, false)
        .x_desc(x_desc)
        .y_desc("cases")
        .y_label_formatter(&count_label)
        .draw()?;
    let fill = BLUE.mix(0.55).filled();
    let label = TextStyle::from((FONT, TICK).into_font()).pos(Pos::new(HPos::Center, VPos::Bottom));
    for (e, &n) in h.edges.windows(2).zip(&h.counts) {
        if n == 0 {
            continue;
        }
        let c = n as f64;
        chart.draw_series([
            Rectangle::new([(e[0], 0.0), (e[1], c)], fill),
            Rectangle::new([(e[0], 0.0), (e[1], c)], BLUE.stroke_width(1)),
        ])?;
        chart.draw_series(std::iter::once(Text::new(
            n.to_string(),
            (0.5 * (e[0] + e[1]), c),
            label.clone(),
        )))?;
    }
    let n: usize = h.counts.iter().sum();
    let mut keys = vec![
        key(Stroke::Solid(BLUE, 10), "cases per bin"),
        key(Stroke::Text, format!("docked: {n} of {} cases", d.cases)),
        key(
            Stroke::Text,
            format!(
                "{} bins of {} {unit}",
                h.counts.len(),
                lin_tick(h.edges[1] - h.edges[0])
            ),
        ),
    ];
    keys.extend(breakdown(d));
    keys.extend(notes);
    side_legend(&key_area, &keys, 40)
}

fn scatter<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &SweepData) -> DrawResult<DB> {
    let (points, _, tl) = scatter_points(d);
    let root = root.titled(
        &d.title("time against propellant, by outcome"),
        (FONT, CAPTION),
    )?;
    let (area, key_area) = beside_key(&root);
    let xs = widened(span(points.iter().map(|p| p.1)));
    let ys = widened(span(points.iter().map(|p| p.2)));
    let mut chart = ChartBuilder::on(&area)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(lin_range(padded(xs, 0.05)), lin_range(padded(ys, 0.05)))?;
    styled_mesh(&mut chart, LABEL, false)
        .x_desc("propellant (mg)")
        .y_desc(format!("time of the end ({tl})"))
        .draw()?;
    let mut keys = Vec::new();
    for o in Outcome::ALL {
        let colour = outcome_colour(o);
        let mut cells = HashSet::new();
        let mut n = 0;
        let mut dots = Vec::new();
        for p in points.iter().filter(|p| p.0 == o) {
            n += 1;
            let (px, py) = chart.backend_coord(&(p.1, p.2));
            if cells.insert((px.div_euclid(CELL_PX), py.div_euclid(CELL_PX))) {
                dots.push(Circle::new((p.1, p.2), 5, colour.mix(0.8).filled()));
            }
        }
        if n > 0 {
            chart.draw_series(dots)?;
            keys.push(key(Stroke::Dot(colour), format!("{} ({n})", o.name())));
        }
    }
    keys.push(key(
        Stroke::Text,
        "one dot per completed case;\ntime: docking, contact,\nstop or end of the run",
    ));
    keys.extend(not_run(d));
    side_legend(&key_area, &keys, 40)
}

/// Most contact distances marked one by one; beyond, the smallest only.
const MAX_CONTACT_LINES: usize = 4;

fn closest_approach<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &SweepData,
) -> DrawResult<DB> {
    let steps = ecdf(
        &d.completed
            .iter()
            .map(|c| c.min_distance_m)
            .collect::<Vec<_>>(),
    );
    let contacts = d.contacts();
    let marked: &[f64] = if contacts.len() <= MAX_CONTACT_LINES {
        &contacts
    } else {
        &contacts[..1]
    };
    let root = root.titled(
        &d.title("distribution of the closest approach"),
        (FONT, CAPTION),
    )?;
    let (area, key_area) = beside_key(&root);
    let xs = widened(span(
        steps.iter().map(|p| p.0).chain(marked.iter().copied()),
    ));
    let x = lin_range(padded(xs, 0.05));
    let mut chart = ChartBuilder::on(&area)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(x.clone(), -0.02..1.05)?;
    styled_mesh(&mut chart, LABEL, false)
        .x_desc("closest approach between the centres (m)")
        .y_desc("fraction of the completed cases at or below")
        .draw()?;
    // The step function: 0 left of the smallest value, up by 1/N at each value.
    let mut path = vec![(x.start, 0.0)];
    let mut below = 0.0;
    for &(v, f) in &steps {
        path.push((v, below));
        path.push((v, f));
        below = f;
    }
    path.push((x.end, below));
    let ecdf_stroke = Stroke::Solid(BLUE, 3);
    line(&mut chart, path, ecdf_stroke)?;
    let contact_stroke = Stroke::Dashed(RED, 2, 10, 6);
    for &c in marked {
        line(&mut chart, vec![(c, -0.02), (c, 1.05)], contact_stroke)?;
    }
    let n = steps.len();
    let mut keys = vec![key(
        ecdf_stroke,
        format!("empirical distribution\n({n} completed cases,\nsteps of 1/{n})"),
    )];
    let m = |x: f64| format!("{} m", lin_tick(x));
    let contact_text = match (contacts.as_slice(), marked.len()) {
        ([], _) => "contact R_t + R_c unknown".to_owned(),
        ([c], _) => format!("contact R_t + R_c = {}", m(*c)),
        (all, k) if k == all.len() => format!(
            "contact R_t + R_c of the cases:\n{}",
            two_a_line(&all.iter().map(|c| m(*c)).collect::<Vec<_>>())
        ),
        (all, _) => format!(
            "contact R_t + R_c: the smallest,\n{} (of {} values up to {})",
            m(all[0]),
            all.len(),
            m(all[all.len() - 1])
        ),
    };
    keys.push(key(
        if marked.is_empty() {
            Stroke::Text
        } else {
            contact_stroke
        },
        contact_text,
    ));
    keys.extend(breakdown(d));
    side_legend(&key_area, &keys, 40)
}

fn saturation<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &SweepData) -> DrawResult<DB> {
    let (stems, group) = stems(d);
    let root = root.titled(
        &d.title("saturated fraction per case and the guarantee"),
        (FONT, CAPTION),
    )?;
    let (area, key_area) = beside_key(&root);
    let top = span(stems.iter().map(|s| s.percent)).1;
    let top = if top > 0.0 { top * 1.12 } else { 1.0 };
    let x_end = (d.cases.max(1) as f64) - 0.5;
    let mut chart = ChartBuilder::on(&area)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(lin_range(-0.5..x_end), lin_range(-0.03 * top..top))?;
    styled_mesh(&mut chart, LABEL, false)
        .x_desc("case")
        .y_desc("saturated control steps (%)")
        .x_label_formatter(&count_label)
        .draw()?;
    let mut counts = [0usize; 6];
    for s in &stems {
        let colour = verdict_colour(s.verdict);
        counts[usize::from(severity(s.verdict))] += 1;
        if s.verdict.is_none() {
            chart.draw_series(std::iter::once(Cross::new(
                (s.x, 0.0),
                5,
                colour.stroke_width(2),
            )))?;
            continue;
        }
        chart.draw_series([PathElement::new(
            vec![(s.x, 0.0), (s.x, s.percent)],
            colour.stroke_width(2),
        )])?;
        chart.draw_series(std::iter::once(Circle::new(
            (s.x, s.percent),
            4,
            colour.filled(),
        )))?;
    }
    let mut keys = Vec::new();
    let what = |n: usize| match (group > 1, n == 1) {
        (true, true) => "stem",
        (true, false) => "stems",
        (false, true) => "case",
        (false, false) => "cases",
    };
    for g in [
        Some(Guarantee::Held),
        Some(Guarantee::VoidSaturated),
        Some(Guarantee::Missed),
        Some(Guarantee::Undecided),
        Some(Guarantee::NotApplicable),
        None,
    ] {
        let n = counts[usize::from(severity(g))];
        if n > 0 {
            keys.push(key(
                Stroke::Dot(verdict_colour(g)),
                format!(
                    "{}\n{n} {}{}",
                    verdict_text(g),
                    what(n),
                    if g.is_none() { ", crosses at 0" } else { "" }
                ),
            ));
        }
    }
    let void = d
        .completed
        .iter()
        .filter(|c| c.guarantee == Guarantee::VoidSaturated)
        .count();
    keys.push(key(
        Stroke::Text,
        format!(
            "guarantee void (saturated > 0)\nin {void} of {} completed cases",
            d.completed.len()
        ),
    ));
    if group > 1 {
        keys.push(key(
            Stroke::Text,
            format!("each stem: the largest of\n{group} consecutive cases,\nits worst verdict"),
        ));
    }
    side_legend(&key_area, &keys, 40)
}

#[cfg(test)]
mod tests;
