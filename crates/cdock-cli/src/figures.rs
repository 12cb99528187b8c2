//! Figures of a results folder, drawn with plotters into PNG and SVG from the same code.
//!
//! Text uses DejaVu Sans embedded in the binary (the `dejavu` crate, through plotters'
//! `ab_glyph` feature): no system fonts or fontconfig are needed.
//!
//! Each figure lists the time-series columns it needs and is skipped when they are
//! missing: the allocation figures (potentials, currents, Coulomb force against thrust)
//! are drawn only for runs with allocated actuation, whose time series has their columns.
//! Their limits come from the `actuation` block of `summary.json`; their legends stand in
//! a strip to the right of the panels, so that they never cover data.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Once;

use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

use crate::error::CliError;
use cdock_core::scenario::RunReport;

use crate::output::{ResultsDir, write_atomic, write_atomic_with};

/// Pixel size of every figure.
const SIZE: (u32, u32) = (1400, 900);
const FONT: &str = "sans-serif";
const CAPTION: u32 = 30;
const LABEL: u32 = 22;
const TICK: u32 = 18;

/// The figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Figure {
    /// LVLH trajectory in the in-plane (T, R) and out-of-plane (T, N) views.
    Trajectory,
    /// Distance to the docking point on a log axis, with the T1 + T2 line.
    Error,
    /// Chaser mass with the stage separations.
    Mass,
    /// Commanded acceleration per chaser RTN axis, with the demand and the limit.
    Acceleration,
    /// Chaser and target potentials with their limits, and `|V_t - V_c|` with the arcing
    /// limit; the time the centre distance falls below the final distance is marked.
    Voltages,
    /// Emitter currents of each thruster with `I_max`, and the gun current with its maximum.
    Currents,
    /// Coulomb force against thrust per chaser RTN axis, and their norms.
    Forces,
}

impl Figure {
    /// Every figure, in drawing order.
    pub const ALL: [Self; 7] = [
        Self::Trajectory,
        Self::Error,
        Self::Mass,
        Self::Acceleration,
        Self::Voltages,
        Self::Currents,
        Self::Forces,
    ];

    /// File stem.
    pub fn name(self) -> &'static str {
        match self {
            Self::Trajectory => "trajectory",
            Self::Error => "error",
            Self::Mass => "mass",
            Self::Acceleration => "acceleration",
            Self::Voltages => "voltages",
            Self::Currents => "currents",
            Self::Forces => "forces",
        }
    }

    /// Time-series columns the figure needs.
    pub fn needs(self) -> &'static [&'static str] {
        match self {
            Self::Trajectory => &["rho_r_m", "rho_t_m", "rho_n_m"],
            Self::Error => &["t_s", "dock_error_m"],
            Self::Mass => &["t_s", "mass_kg"],
            Self::Acceleration => &[
                "t_s",
                "u_r_mps2",
                "u_t_mps2",
                "u_n_mps2",
                "demand_r_mps2",
                "demand_t_mps2",
                "demand_n_mps2",
                "mass_kg",
            ],
            Self::Voltages => &[
                "t_s",
                "rho_r_m",
                "rho_t_m",
                "rho_n_m",
                "chaser_potential_v",
                "target_potential_v",
            ],
            Self::Currents => &["t_s", "gun_current_a", "i_plus_1_a", "i_minus_1_a"],
            Self::Forces => &[
                "t_s",
                "coulomb_r_n",
                "coulomb_t_n",
                "coulomb_n_n",
                "thrust_r_n",
                "thrust_t_n",
                "thrust_n_n",
            ],
        }
    }
}

/// Every file name the figures can have (for cleaning a results folder).
pub fn file_names() -> Vec<&'static str> {
    vec![
        "trajectory.png",
        "trajectory.svg",
        "error.png",
        "error.svg",
        "mass.png",
        "mass.svg",
        "acceleration.png",
        "acceleration.svg",
        "voltages.png",
        "voltages.svg",
        "currents.png",
        "currents.svg",
        "forces.png",
        "forces.svg",
    ]
}

/// A results folder read back: the time series by column and the summary.
pub struct RunData {
    cols: HashMap<String, Vec<f64>>,
    summary: RunReport,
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

    fn col(&self, name: &str) -> &[f64] {
        self.cols.get(name).map_or(&[], Vec::as_slice)
    }

    fn has(&self, names: &[&str]) -> bool {
        names
            .iter()
            .all(|n| self.cols.get(*n).is_some_and(|v| !v.is_empty()))
    }
}

fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid TTF; a failure would only lose the text.
        let _ = register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// Draws every figure whose columns are present into `dir` as PNG and SVG; returns the
/// names drawn.
pub fn draw_all(dir: &Path) -> Result<Vec<&'static str>, CliError> {
    register_fonts();
    let data = RunData::read(dir)?;
    let mut drawn = Vec::new();
    for fig in Figure::ALL {
        if !data.has(fig.needs()) {
            continue;
        }
        let png = dir.join(format!("{}.png", fig.name()));
        write_atomic_with(&png, |tmp| {
            let root = BitMapBackend::new(tmp, SIZE).into_drawing_area();
            draw(fig, &root, &data).map_err(|e| e.to_string())?;
            root.present().map_err(|e| e.to_string())
        })?;
        let svg = dir.join(format!("{}.svg", fig.name()));
        let mut text = String::new();
        {
            let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
            draw(fig, &root, &data).map_err(|e| CliError::write(&svg, e))?;
            root.present().map_err(|e| CliError::write(&svg, e))?;
        }
        write_atomic(&svg, text.as_bytes())?;
        drawn.push(fig.name());
    }
    Ok(drawn)
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(
    fig: Figure,
    root: &DrawingArea<DB, Shift>,
    d: &RunData,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    match fig {
        Figure::Trajectory => trajectory(root, d),
        Figure::Error => error(root, d),
        Figure::Mass => mass(root, d),
        Figure::Acceleration => acceleration(root, d),
        Figure::Voltages => voltages(root, d),
        Figure::Currents => currents(root, d),
        Figure::Forces => forces(root, d),
    }
}

/// Time axis unit for a run of `t_max_s`: (seconds per unit, label).
fn time_unit(t_max_s: f64) -> (f64, &'static str) {
    if t_max_s > 3.0 * 3600.0 {
        (3600.0, "h")
    } else if t_max_s > 180.0 {
        (60.0, "min")
    } else {
        (1.0, "s")
    }
}

/// An SI prefix for values up to `max_abs`: (factor, prefix).
fn si_prefix(max_abs: f64) -> (f64, &'static str) {
    for (f, p) in [(1.0, ""), (1e3, "m"), (1e6, "µ"), (1e9, "n"), (1e12, "p")] {
        if max_abs * f >= 1.0 {
            return (f, p);
        }
    }
    (1e12, "p")
}

fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}

fn padded((lo, hi): (f64, f64), frac: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * frac).max(1e-9);
    (lo - pad)..(hi + pad)
}

/// Tick label for a linear axis: at most 4 decimals, trailing zeros and `-0` removed.
fn lin_tick(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Tick label for a log axis: plain for 1e-3..1e4, else scientific.
fn log_tick(v: f64) -> String {
    if (1e-3..1e4).contains(&v) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.0e}")
    }
}

fn lin_label(v: &f64) -> String {
    lin_tick(*v)
}

fn log_label(v: &f64) -> String {
    log_tick(*v)
}

/// The mesh of every chart: axis descriptions at `desc_size`, ticks at [`TICK`], linear x
/// tick labels, linear or (`log_y`) logarithmic y tick labels. Callers add the
/// descriptions and draw.
fn styled_mesh<'a, 'b, DB, X, Y>(
    chart: &'b mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    desc_size: u32,
    log_y: bool,
) -> MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut mesh = chart.configure_mesh();
    mesh.axis_desc_style((FONT, desc_size))
        .label_style((FONT, TICK))
        .x_label_formatter(&lin_label)
        .y_label_formatter(if log_y { &log_label } else { &lin_label });
    mesh
}

fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FONT, TICK))
        .position(position)
        .legend_area_size(45)
        .draw()
}

/// The predefined-time guarantee in words, for the legend.
fn guarantee_text(s: &RunReport) -> String {
    use cdock_core::sim::Guarantee;
    match s.summary.guarantee {
        Guarantee::Held => "guarantee held".to_owned(),
        Guarantee::Missed => "guarantee missed".to_owned(),
        Guarantee::VoidSaturated => format!(
            "guarantee void: saturated {:.1} % of steps",
            100.0 * s.summary.saturated_fraction
        ),
        Guarantee::NotApplicable => "no guarantee".to_owned(),
        Guarantee::Undecided => "guarantee undecided (run ended before T1 + T2)".to_owned(),
    }
}

fn title(d: &RunData, what: &str) -> String {
    format!("{}: {what}", d.summary.scenario.name)
}

fn error<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let t = d.col("t_s");
    let e = d.col("dock_error_m");
    let s = &d.summary;
    let t_end = t.last().copied().unwrap_or(1.0);
    let t_max = t_end.max(s.guarantee_time_s.unwrap_or(0.0)).max(1.0);
    let (tu, tl) = time_unit(t_max);
    let tol = s.position_tolerance_m;
    let (lo, hi) = span(e.iter().copied());
    let y_lo = lo.min(tol).max(1e-9) / 3.0;
    let y_hi = hi.max(tol) * 3.0;
    let mut chart = ChartBuilder::on(root)
        .caption(title(d, "distance to the docking point"), (FONT, CAPTION))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..t_max * 1.03 / tu, (y_lo..y_hi).log_scale())?;
    styled_mesh(&mut chart, LABEL, true)
        .x_desc(format!("time ({tl})"))
        .y_desc("distance to the docking point (m, log scale)")
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            t.iter().zip(e).map(|(t, e)| (t / tu, e.max(y_lo))),
            BLUE.stroke_width(3),
        ))?
        .label("|rho - rho_dock|")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], BLUE.stroke_width(3)));
    let green = RGBColor(0, 140, 0);
    chart
        .draw_series(DashedLineSeries::new(
            vec![(0.0, tol), (t_max * 1.03 / tu, tol)],
            10,
            6,
            green.stroke_width(2),
        ))?
        .label(format!("position tolerance {tol} m"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], green.stroke_width(2)));
    if let Some(g) = s.guarantee_time_s {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(g / tu, y_lo), (g / tu, y_hi)],
                12,
                6,
                RED.stroke_width(3),
            ))?
            .label(format!(
                "T1 + T2 = {} {tl} ({})",
                lin_tick(g / tu),
                guarantee_text(s)
            ))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], RED.stroke_width(3)));
    }
    if let Some(td) = s.docking_time_s {
        chart
            .draw_series(DashedLineSeries::new(
                vec![(td / tu, y_lo), (td / tu, y_hi)],
                4,
                4,
                BLACK.stroke_width(2),
            ))?
            .label(format!(
                "docked at {} {tl}",
                lin_tick((td / tu * 100.0).round() / 100.0)
            ))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], BLACK.stroke_width(2)));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    Ok(())
}

const TRAJ_MARGIN: u32 = 20;
const TRAJ_X_LABELS: u32 = 60;
const TRAJ_Y_LABELS: u32 = 90;

/// Ranges that contain `xs` and `ys` (padded) with the same metres per pixel on both axes
/// of the plotting area of `panel`, so that the geometry is not distorted.
fn equal_aspect<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    xs: (f64, f64),
    ys: (f64, f64),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (w, h) = panel.dim_in_pixel();
    // Plotting area: the panel less the margins, the label areas and the caption.
    let pw = f64::from(w.saturating_sub(2 * TRAJ_MARGIN + TRAJ_Y_LABELS).max(1));
    let ph = f64::from(
        h.saturating_sub(2 * TRAJ_MARGIN + TRAJ_X_LABELS + LABEL + 10)
            .max(1),
    );
    let (x, y) = (padded(xs, 0.05), padded(ys, 0.05));
    let scale = ((x.end - x.start) / pw).max((y.end - y.start) / ph);
    let grow = |r: std::ops::Range<f64>, px: f64| {
        let c = 0.5 * (r.start + r.end);
        let half = 0.5 * scale * px;
        (c - half)..(c + half)
    };
    (grow(x, pw), grow(y, ph))
}

fn trajectory<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let s = &d.summary;
    let root = root.titled(
        &title(d, "trajectory in the target LVLH frame"),
        (FONT, CAPTION),
    )?;
    let panels = root.split_evenly((1, 2));
    let r = d.col("rho_r_m");
    let tt = d.col("rho_t_m");
    let n = d.col("rho_n_m");
    let dock = s.docking_point_lvlh_m;
    let rt = s.radius_target_m;
    let views = [
        (
            r,
            dock[0],
            "radial R (m)",
            "in-plane: V-bar (T) and R-bar (R)",
        ),
        (n, dock[2], "normal N (m)", "out-of-plane: V-bar (T) and N"),
    ];
    for (i, (panel, (y, dock_y, ylabel, caption))) in panels.iter().zip(views).enumerate() {
        let xs = span(tt.iter().copied().chain([dock[1], -rt, rt]));
        let ys = span(y.iter().copied().chain([dock_y, -rt, rt]));
        let (xr, yr) = equal_aspect(panel, xs, ys);
        let mut chart = ChartBuilder::on(panel)
            .caption(caption, (FONT, LABEL))
            .margin(TRAJ_MARGIN)
            .x_label_area_size(TRAJ_X_LABELS)
            .y_label_area_size(TRAJ_Y_LABELS)
            .build_cartesian_2d(xr, yr)?;
        styled_mesh(&mut chart, LABEL, false)
            .x_desc("along-track T (m)")
            .y_desc(ylabel)
            .draw()?;
        let circle: Vec<(f64, f64)> = (0..=72)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::PI / 36.0;
                (rt * a.cos(), rt * a.sin())
            })
            .collect();
        let grey = RGBColor(150, 150, 150);
        chart
            .draw_series(std::iter::once(Polygon::new(
                circle,
                grey.mix(0.5).filled(),
            )))?
            .label(format!("target sphere (R_t = {rt} m)"))
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], grey.filled()));
        chart
            .draw_series(LineSeries::new(
                tt.iter().copied().zip(y.iter().copied()),
                BLUE.stroke_width(3),
            ))?
            .label("chaser trajectory")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], BLUE.stroke_width(3)));
        if let (Some(&x0), Some(&y0)) = (tt.first(), y.first()) {
            let green = RGBColor(0, 140, 0);
            chart
                .draw_series(std::iter::once(Circle::new((x0, y0), 9, green.filled())))?
                .label("start")
                .legend(move |(x, y)| Circle::new((x + 10, y), 7, green.filled()));
        }
        chart
            .draw_series(std::iter::once(Cross::new(
                (dock[1], dock_y),
                12,
                RED.stroke_width(4),
            )))?
            .label("docking point")
            .legend(|(x, y)| Cross::new((x + 10, y), 7, RED.stroke_width(3)));
        if i == 0 {
            draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
        }
    }
    Ok(())
}

fn mass<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let t = d.col("t_s");
    let m = d.col("mass_kg");
    let seps = &d.summary.summary.separations;
    let t_max = t.last().copied().unwrap_or(1.0).max(1.0);
    let (tu, tl) = time_unit(t_max);
    let (lo, hi) = span(m.iter().copied());
    let pad = ((hi - lo) * 0.15).max(1.0);
    let (y_lo, y_hi) = (lo - pad, hi + pad);
    let mut chart = ChartBuilder::on(root)
        .caption(
            title(d, "chaser mass and stage separations"),
            (FONT, CAPTION),
        )
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(0.0..t_max * 1.03 / tu, y_lo..y_hi)?;
    styled_mesh(&mut chart, LABEL, false)
        .x_desc(format!("time ({tl})"))
        .y_desc("chaser mass (kg)")
        .draw()?;
    // The mass is piecewise constant: draw it as steps.
    let mut steps = Vec::with_capacity(2 * t.len());
    for (k, (&ti, &mi)) in t.iter().zip(m).enumerate() {
        if k > 0 {
            steps.push((ti / tu, m[k - 1]));
        }
        steps.push((ti / tu, mi));
    }
    chart
        .draw_series(LineSeries::new(steps, BLUE.stroke_width(3)))?
        .label("chaser mass")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], BLUE.stroke_width(3)));
    let orange = RGBColor(230, 120, 0);
    for (k, sep) in seps.iter().enumerate() {
        let x = sep.t_s / tu;
        let series = chart.draw_series(DashedLineSeries::new(
            vec![(x, y_lo), (x, y_hi)],
            10,
            6,
            orange.stroke_width(2),
        ))?;
        if k == 0 {
            series.label("stage separation").legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 30, y)], orange.stroke_width(2))
            });
        }
        chart.draw_series(std::iter::once(Text::new(
            format!("sep. {} -> {:.1} kg", sep.n, sep.mass_after_kg),
            (
                x + 0.006 * t_max / tu,
                y_hi - 0.04 * (y_hi - y_lo) * (1.0 + k as f64 % 2.0),
            ),
            (FONT, TICK).into_font().color(&orange),
        )))?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
    Ok(())
}

fn acceleration<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let t = d.col("t_s");
    let mass = d.col("mass_kg");
    let t_max = t.last().copied().unwrap_or(1.0).max(1.0);
    let (tu, tl) = time_unit(t_max);
    let axes = [
        ("u_r_mps2", "demand_r_mps2", "radial R"),
        ("u_t_mps2", "demand_t_mps2", "transverse T"),
        ("u_n_mps2", "demand_n_mps2", "normal N"),
    ];
    let limit = d.summary.force_max_n;
    let max_abs = axes
        .iter()
        .flat_map(|(u, dm, _)| d.col(u).iter().chain(d.col(dm)))
        .fold(0.0_f64, |a, x| a.max(x.abs()));
    let (f, prefix) = si_prefix(max_abs.max(1e-30));
    let root = root.titled(
        &title(d, "commanded acceleration per chaser RTN axis"),
        (FONT, CAPTION),
    )?;
    let panels = root.split_evenly((3, 1));
    let mut limit_drawn = false;
    for (i, (panel, (u, dm, axis))) in panels.iter().zip(axes).enumerate() {
        let uc = d.col(u);
        let dc = d.col(dm);
        // At least +-5 % of the largest value of all axes, so that a quiet axis reads
        // as "near zero" on the same scale rather than as amplified noise.
        let floor = 0.05 * max_abs * f;
        let ys = span(uc.iter().chain(dc).map(|x| x * f));
        let mut ys = (ys.0.min(-floor), ys.1.max(floor));
        // Show the limit if the command comes within a factor 3 of it.
        let show_limit = limit.filter(|l| {
            let a_max = span(mass.iter().map(|m| l[i] / m * f)).1;
            a_max < 3.0 * ys.1.abs().max(ys.0.abs())
        });
        if let Some(l) = show_limit {
            let a_max = span(mass.iter().map(|m| l[i] / m * f)).1;
            ys = (ys.0.min(-a_max), ys.1.max(a_max));
        }
        let mut chart = ChartBuilder::on(panel)
            .margin(12)
            .x_label_area_size(if i == 2 { 55 } else { 30 })
            .y_label_area_size(110)
            .build_cartesian_2d(0.0..t_max * 1.03 / tu, padded(ys, 0.1))?;
        let y_desc = format!("{axis} ({prefix}m/s²)");
        let mut mesh = styled_mesh(&mut chart, TICK, false);
        mesh.y_desc(y_desc).y_labels(5);
        if i == 2 {
            mesh.x_desc(format!("time ({tl})"));
        }
        mesh.draw()?;
        let orange = RGBColor(230, 120, 0);
        chart
            .draw_series(LineSeries::new(
                t.iter().zip(dc).map(|(t, a)| (t / tu, a * f)),
                orange.stroke_width(5),
            ))?
            .label("demand (unsaturated)")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 30, y)], orange.stroke_width(5))
            });
        chart
            .draw_series(LineSeries::new(
                t.iter().zip(uc).map(|(t, a)| (t / tu, a * f)),
                BLUE.stroke_width(2),
            ))?
            .label("command (after the limit)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], BLUE.stroke_width(2)));
        if let Some(l) = show_limit {
            let upper: Vec<(f64, f64)> = t
                .iter()
                .zip(mass)
                .map(|(t, m)| (t / tu, l[i] / m * f))
                .collect();
            let lower: Vec<(f64, f64)> = upper.iter().map(|(t, a)| (*t, -a)).collect();
            chart
                .draw_series(DashedLineSeries::new(upper, 10, 6, RED.stroke_width(2)))?
                .label("limit +-F_max/m")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], RED.stroke_width(2)));
            chart.draw_series(DashedLineSeries::new(lower, 10, 6, RED.stroke_width(2)))?;
            limit_drawn = true;
        } else if i == 2 && limit_drawn {
            // The legend is in this panel: name the limit drawn in the others.
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label("limit +-F_max/m")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], RED.stroke_width(2)));
        }
        // In the normal-axis panel, usually the quietest for an in-plane approach.
        if i == 2 {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
    }
    Ok(())
}

// ---- The allocation figures -------------------------------------------------------------

/// Width of the legend strip to the right of the panels of the allocation figures, px.
const KEY_W: i32 = 330;
/// Line height of the legend text, px.
const KEY_LINE: i32 = 22;
const ORANGE: RGBColor = RGBColor(230, 120, 0);
const GREEN: RGBColor = RGBColor(0, 140, 0);
const PURPLE: RGBColor = RGBColor(130, 40, 170);

/// How a series is drawn, and its sample in the legend.
#[derive(Debug, Clone, Copy)]
enum Stroke {
    /// Solid line: colour, width.
    Solid(RGBColor, u32),
    /// Dashed line: colour, width, dash and gap lengths (px).
    Dashed(RGBColor, u32, u32, u32),
    /// No line: a legend entry of text only.
    Text,
}

/// A legend entry: its sample and its text (lines split at `\n`).
struct Key {
    stroke: Stroke,
    label: String,
}

fn key(stroke: Stroke, label: impl Into<String>) -> Key {
    Key {
        stroke,
        label: label.into(),
    }
}

/// Draws a line through `points` in `stroke` (nothing for [`Stroke::Text`]).
fn line<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    points: Vec<(f64, f64)>,
    stroke: Stroke,
) -> DrawResult<DB> {
    match stroke {
        Stroke::Solid(c, w) => {
            chart.draw_series(LineSeries::new(points, c.stroke_width(w)))?;
        }
        Stroke::Dashed(c, w, dash, gap) => {
            chart.draw_series(DashedLineSeries::new(points, dash, gap, c.stroke_width(w)))?;
        }
        Stroke::Text => {}
    }
    Ok(())
}

/// Splits `panel` into its chart area and the legend strip to its right.
fn beside_key<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let w = i32::try_from(panel.dim_in_pixel().0).unwrap_or(i32::MAX);
    panel.split_horizontally((w - KEY_W).max(1))
}

/// Draws `keys` top-down in a legend strip, from `top` px.
fn side_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    keys: &[Key],
    top: i32,
) -> DrawResult<DB> {
    let style = TextStyle::from((FONT, TICK).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let (x0, x1) = (14, 58);
    let mut y = top;
    for k in keys {
        let sample = vec![(x0, y), (x1, y)];
        match k.stroke {
            Stroke::Solid(c, w) => area.draw(&PathElement::new(sample, c.stroke_width(w)))?,
            Stroke::Dashed(c, w, dash, gap) => area.draw(&DashedPathElement::new(
                sample,
                dash.min(12),
                gap.min(8),
                c.stroke_width(w),
            ))?,
            Stroke::Text => {}
        }
        let x_text = if matches!(k.stroke, Stroke::Text) {
            x0
        } else {
            x1 + 10
        };
        let mut lines = 0;
        for (i, text) in k.label.lines().enumerate() {
            let dy = KEY_LINE * i32::try_from(i).unwrap_or(0);
            area.draw(&Text::new(text.to_owned(), (x_text, y + dy), style.clone()))?;
            lines += 1;
        }
        y += KEY_LINE * lines.max(1) + 10;
    }
    Ok(())
}

/// Distance between the centres of the chaser and the target at each record, m.
fn centre_distance(r: &[f64], t: &[f64], n: &[f64]) -> Vec<f64> {
    r.iter()
        .zip(t)
        .zip(n)
        .map(|((r, t), n)| (r * r + t * t + n * n).sqrt())
        .collect()
}

/// The first time `d` falls below `limit`, interpolated linearly between the record
/// before and the first record below (the first time itself when `d` starts below);
/// `None` if it never does.
fn first_below(t: &[f64], d: &[f64], limit: f64) -> Option<f64> {
    let k = d.iter().position(|&x| x < limit)?;
    if k == 0 {
        return t.first().copied();
    }
    let (t0, t1, d0, d1) = (t[k - 1], *t.get(k)?, d[k - 1], d[k]);
    Some(t0 + (d0 - limit) / (d0 - d1) * (t1 - t0))
}

/// Integral of `y` over `t` by the trapezoidal rule.
fn integral(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(t, y)| 0.5 * (y[0] + y[1]) * (t[1] - t[0]))
        .sum()
}

/// A thrust direction in the chaser RTN frame as text: `+R`, `-T`, ... for an axis, else
/// its components.
fn direction_label(d: [f64; 3]) -> String {
    const EPS: f64 = 1e-9;
    for (i, axis) in ["R", "T", "N"].into_iter().enumerate() {
        let others_zero = (0..3).filter(|&j| j != i).all(|j| d[j].abs() < EPS);
        if others_zero && (d[i].abs() - 1.0).abs() < EPS {
            return format!("{}{axis}", if d[i] > 0.0 { "+" } else { "-" });
        }
    }
    let c = |x: f64| lin_tick((x * 100.0).round() / 100.0);
    format!("({}, {}, {}) RTN", c(d[0]), c(d[1]), c(d[2]))
}

/// Columns and rows of the grid of `n` thruster panels.
fn thruster_grid(n: usize) -> (usize, usize) {
    let cols = match n {
        0 | 1 => 1,
        2..=8 => 2,
        _ => 3,
    };
    (cols, n.max(1).div_ceil(cols))
}

/// A time in the axis unit, rounded for a legend.
fn time_text(t_s: f64, tu: f64, tl: &str) -> String {
    format!("{} {tl}", lin_tick((t_s / tu * 100.0).round() / 100.0))
}

impl RunData {
    /// Thrusters of an allocated run: the summary's count, else the currents written.
    fn thruster_count(&self) -> usize {
        let written = (1..)
            .take_while(|k| self.has(&[&format!("i_plus_{k}_a"), &format!("i_minus_{k}_a")]))
            .count();
        self.summary
            .actuation
            .as_ref()
            .map_or(written, |a| a.thruster_count.min(written))
    }
}

fn voltages<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let t = d.col("t_s");
    let vc = d.col("chaser_potential_v");
    let vt = d.col("target_potential_v");
    let act = d.summary.actuation.as_ref();
    let t_max = t.last().copied().unwrap_or(1.0).max(1.0);
    let (tu, tl) = time_unit(t_max);
    let x_end = t_max * 1.03 / tu;
    let dist = centre_distance(d.col("rho_r_m"), d.col("rho_t_m"), d.col("rho_n_m"));
    let t_final = act.and_then(|a| first_below(t, &dist, a.final_distance_m).map(|x| (a, x)));
    let final_stroke = Stroke::Dashed(BLACK, 2, 4, 4);
    let final_key = |keys: &mut Vec<Key>| match (act, t_final) {
        (_, Some((a, x))) => keys.push(key(
            final_stroke,
            format!(
                "centre distance < {} m\nfrom {}",
                lin_tick(a.final_distance_m),
                time_text(x, tu, tl)
            ),
        )),
        (Some(a), None) => keys.push(key(
            Stroke::Text,
            format!(
                "centre distance stays\nabove {} m",
                lin_tick(a.final_distance_m)
            ),
        )),
        (None, None) => {}
    };
    let root = root.titled(&title(d, "chaser and target potentials"), (FONT, CAPTION))?;
    let panels = root.split_evenly((2, 1));

    // The potentials, kV, with the limits +-V_c,max and +-V_t,max.
    let (area, key_area) = beside_key(&panels[0]);
    let limits = act.map(|a| (a.chaser_voltage_limit_v, a.target_voltage_max_v));
    let ys = span(
        vc.iter()
            .chain(vt)
            .copied()
            .chain(limits.into_iter().flat_map(|(c, t)| [c, -c, t, -t]))
            .map(|v| v / 1e3),
    );
    let y = padded(ys, 0.08);
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(30)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..x_end, y.clone())?;
    styled_mesh(&mut chart, TICK, false)
        .y_desc("potential (kV)")
        .y_labels(7)
        .draw()?;
    // V_c wide under V_t narrow: both stay visible where they are equal (near contact).
    let (c_stroke, t_stroke) = (Stroke::Solid(BLUE, 6), Stroke::Solid(ORANGE, 2));
    let mut keys = vec![key(c_stroke, "V_c chaser"), key(t_stroke, "V_t target")];
    if let Some((c_max, t_max_v)) = limits {
        let c_lim = Stroke::Dashed(BLUE, 2, 12, 8);
        let t_lim = Stroke::Dashed(ORANGE, 2, 5, 8);
        for (lim, stroke) in [(c_max, c_lim), (t_max_v, t_lim)] {
            for sign in [1.0, -1.0] {
                let v = sign * lim / 1e3;
                line(&mut chart, vec![(0.0, v), (x_end, v)], stroke)?;
            }
        }
        keys.push(key(
            c_lim,
            format!("±V_c,max = {} kV", lin_tick(c_max / 1e3)),
        ));
        keys.push(key(
            t_lim,
            format!("±V_t,max = {} kV", lin_tick(t_max_v / 1e3)),
        ));
    }
    line(
        &mut chart,
        t.iter().zip(vc).map(|(t, v)| (t / tu, v / 1e3)).collect(),
        c_stroke,
    )?;
    line(
        &mut chart,
        t.iter().zip(vt).map(|(t, v)| (t / tu, v / 1e3)).collect(),
        t_stroke,
    )?;
    if let Some((_, x)) = t_final {
        line(
            &mut chart,
            vec![(x / tu, y.start), (x / tu, y.end)],
            final_stroke,
        )?;
    }
    final_key(&mut keys);
    side_legend(&key_area, &keys, 24)?;

    // |V_t - V_c| on a log axis, with the arcing limit and the safe difference.
    let (area, key_area) = beside_key(&panels[1]);
    let diff: Vec<f64> = vc.iter().zip(vt).map(|(c, t)| (t - c).abs()).collect();
    let (lo, hi) = span(diff.iter().copied().filter(|x| *x > 0.0));
    let floor = match act {
        Some(a) if a.arcing_limit_v > 0.0 => a.arcing_limit_v / 100.0,
        _ if lo.is_finite() => lo / 3.0,
        _ => 1.0,
    };
    let marks = act.map_or(0.0, |a| a.arcing_limit_v.max(a.safe_potential_difference_v));
    let y_hi = if hi.is_finite() { hi } else { floor }
        .max(marks)
        .max(floor)
        * 3.0;
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(55)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..x_end, (floor..y_hi).log_scale())?;
    styled_mesh(&mut chart, TICK, true)
        .x_desc(format!("time ({tl})"))
        .y_desc("|V_t - V_c| (V, log scale)")
        .draw()?;
    let d_stroke = Stroke::Solid(PURPLE, 3);
    let mut keys = vec![
        key(d_stroke, "|V_t - V_c|"),
        key(
            Stroke::Text,
            format!(
                "(below {} V drawn at {} V)",
                log_tick(floor),
                log_tick(floor)
            ),
        ),
    ];
    if let Some(a) = act {
        let arc = Stroke::Dashed(RED, 2, 12, 8);
        let v = a.arcing_limit_v;
        line(&mut chart, vec![(0.0, v), (x_end, v)], arc)?;
        keys.push(key(arc, format!("arcing limit {} V", lin_tick(v))));
        let s = a.safe_potential_difference_v;
        let fd = lin_tick(a.final_distance_m);
        if s > floor {
            let safe = Stroke::Dashed(GREEN, 2, 5, 8);
            line(&mut chart, vec![(0.0, s), (x_end, s)], safe)?;
            keys.push(key(
                safe,
                format!("safe difference {} V\n(inside {fd} m)", lin_tick(s)),
            ));
        } else {
            keys.push(key(
                Stroke::Text,
                format!("safe difference {} V\n(inside {fd} m)", lin_tick(s)),
            ));
        }
    }
    line(
        &mut chart,
        t.iter()
            .zip(&diff)
            .map(|(t, v)| (t / tu, v.max(floor)))
            .collect(),
        d_stroke,
    )?;
    if let Some((_, x)) = t_final {
        line(
            &mut chart,
            vec![(x / tu, floor), (x / tu, y_hi)],
            final_stroke,
        )?;
    }
    final_key(&mut keys);
    side_legend(&key_area, &keys, 24)?;
    Ok(())
}

fn currents<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let t = d.col("t_s");
    let act = d.summary.actuation.as_ref();
    let n = d.thruster_count();
    let t_max = t.last().copied().unwrap_or(1.0).max(1.0);
    let (tu, tl) = time_unit(t_max);
    let x_end = t_max * 1.03 / tu;
    // Currents in mA throughout (emitters and gun are sub-mA to mA devices).
    let ma = 1e3;
    let i_max: Vec<Option<f64>> = (0..n)
        .map(|k| act.and_then(|a| a.thruster_current_max_a.get(k).copied()))
        .collect();
    let labels: Vec<String> = (0..n)
        .map(|k| {
            act.and_then(|a| a.thruster_directions_body.get(k).copied())
                .map_or_else(|| format!("thruster {}", k + 1), direction_label)
        })
        .collect();
    let plus: Vec<&[f64]> = (1..=n).map(|k| d.col(&format!("i_plus_{k}_a"))).collect();
    let minus: Vec<&[f64]> = (1..=n).map(|k| d.col(&format!("i_minus_{k}_a"))).collect();
    let peak = plus
        .iter()
        .chain(&minus)
        .flat_map(|c| c.iter())
        .chain(i_max.iter().flatten())
        .fold(0.0_f64, |a, x| a.max(x.abs()));
    let y_top = if peak > 0.0 { peak * ma * 1.12 } else { 1.0 };
    let y = -0.04 * y_top..y_top;
    let has_gun = act.is_none_or(|a| a.gun_current_max_a.is_some());

    let what = if has_gun {
        "emitter currents per thruster and gun current"
    } else {
        "emitter currents per thruster"
    };
    let root = root.titled(&title(d, what), (FONT, CAPTION))?;
    let (cols, rows) = thruster_grid(n);
    let h = i32::try_from(root.dim_in_pixel().1).unwrap_or(i32::MAX);
    let rows_i = i32::try_from(rows).unwrap_or(1);
    let (grid_area, gun_area) = if has_gun {
        let (a, b) = root.split_vertically(h * rows_i / (rows_i + 1));
        (a, Some(b))
    } else {
        (root.clone(), None)
    };
    let (cells_area, key_area) = beside_key(&grid_area);
    let cells = cells_area.split_evenly((rows, cols));
    let (p_stroke, m_stroke) = (Stroke::Solid(BLUE, 2), Stroke::Dashed(ORANGE, 2, 8, 4));
    let lim_stroke = Stroke::Dashed(RED, 2, 12, 8);
    for (k, cell) in cells.iter().enumerate().take(n) {
        let bottom = !has_gun && k + cols >= n;
        let mut chart = ChartBuilder::on(cell)
            .caption(format!("thruster {}: {}", k + 1, labels[k]), (FONT, TICK))
            .margin(8)
            .x_label_area_size(if bottom { 55 } else { 28 })
            .y_label_area_size(85)
            .build_cartesian_2d(0.0..x_end, y.clone())?;
        let mut mesh = styled_mesh(&mut chart, TICK, false);
        mesh.y_desc("current (mA)")
            .y_labels(4)
            .x_labels(if cols > 2 { 6 } else { 10 });
        if bottom {
            mesh.x_desc(format!("time ({tl})"));
        }
        mesh.draw()?;
        if let Some(m) = i_max[k] {
            line(&mut chart, vec![(0.0, m * ma), (x_end, m * ma)], lim_stroke)?;
        }
        line(
            &mut chart,
            t.iter()
                .zip(plus[k])
                .map(|(t, i)| (t / tu, i * ma))
                .collect(),
            p_stroke,
        )?;
        line(
            &mut chart,
            t.iter()
                .zip(minus[k])
                .map(|(t, i)| (t / tu, i * ma))
                .collect(),
            m_stroke,
        )?;
    }
    let mut keys = vec![
        key(p_stroke, "I+ emitter current"),
        key(m_stroke, "I- emitter current"),
    ];
    let known: Vec<f64> = i_max.iter().flatten().copied().collect();
    if let Some(&first) = known.first() {
        let text = if known
            .iter()
            .all(|m| (m - first).abs() <= 1e-12 * first.abs())
        {
            format!("I_max = {} mA", lin_tick(first * ma))
        } else {
            "I_max of each thruster".to_owned()
        };
        keys.push(key(lim_stroke, text));
    }
    keys.push(key(
        Stroke::Text,
        "panel titles: thrust direction\nin the chaser RTN frame",
    ));
    side_legend(&key_area, &keys, 40)?;

    let Some(gun_area) = gun_area else {
        return Ok(());
    };
    let gun = d.col("gun_current_a");
    let gun_max = act.and_then(|a| a.gun_current_max_a);
    let g_peak = span(gun.iter().map(|x| x.abs())).1.max(0.0);
    // The maximum is drawn if the current comes within a factor 3 of it.
    let show_max = gun_max.filter(|m| g_peak > 0.0 && *m < 3.0 * g_peak);
    let top = g_peak.max(show_max.unwrap_or(0.0)) * ma;
    let top = if top > 0.0 { top * 1.12 } else { 1.0 };
    let (area, key_area) = beside_key(&gun_area);
    let mut chart = ChartBuilder::on(&area)
        .caption("charge gun", (FONT, TICK))
        .margin(8)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(0.0..x_end, -0.04 * top..top)?;
    styled_mesh(&mut chart, TICK, false)
        .x_desc(format!("time ({tl})"))
        .y_desc("current (mA)")
        .y_labels(4)
        .draw()?;
    let g_stroke = Stroke::Solid(GREEN, 2);
    let mut keys = vec![key(g_stroke, "I_gun gun current")];
    if let Some(m) = show_max {
        line(&mut chart, vec![(0.0, m * ma), (x_end, m * ma)], lim_stroke)?;
        keys.push(key(
            lim_stroke,
            format!("I_gun,max = {} mA", lin_tick(m * ma)),
        ));
    } else if let Some(m) = gun_max {
        keys.push(key(
            Stroke::Text,
            format!("I_gun,max = {} mA\n(above the axis)", lin_tick(m * ma)),
        ));
    }
    line(
        &mut chart,
        t.iter().zip(gun).map(|(t, i)| (t / tu, i * ma)).collect(),
        g_stroke,
    )?;
    side_legend(&key_area, &keys, 40)?;
    Ok(())
}

fn forces<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &RunData) -> DrawResult<DB> {
    let t = d.col("t_s");
    let t_max = t.last().copied().unwrap_or(1.0).max(1.0);
    let (tu, tl) = time_unit(t_max);
    let x_end = t_max * 1.03 / tu;
    let axes = [
        ("coulomb_r_n", "thrust_r_n", "radial R"),
        ("coulomb_t_n", "thrust_t_n", "transverse T"),
        ("coulomb_n_n", "thrust_n_n", "normal N"),
    ];
    let norm = |cols: [&str; 3]| -> Vec<f64> {
        let [a, b, c] = cols.map(|n| d.col(n));
        centre_distance(a, b, c)
    };
    let coulomb = norm(["coulomb_r_n", "coulomb_t_n", "coulomb_n_n"]);
    let thrust = norm(["thrust_r_n", "thrust_t_n", "thrust_n_n"]);
    let total: Vec<f64> = (0..t.len())
        .map(|k| {
            axes.iter()
                .map(|(c, th, _)| {
                    let f = d.col(c).get(k).copied().unwrap_or(0.0)
                        + d.col(th).get(k).copied().unwrap_or(0.0);
                    f * f
                })
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let max_abs = axes
        .iter()
        .flat_map(|(c, th, _)| d.col(c).iter().chain(d.col(th)))
        .chain(&total)
        .fold(0.0_f64, |a, x| a.max(x.abs()));
    let (f, prefix) = si_prefix(max_abs.max(1e-30));
    let root = root.titled(
        &title(d, "Coulomb force and thrust on the chaser (chaser RTN)"),
        (FONT, CAPTION),
    )?;
    let panels = root.split_evenly((4, 1));
    let (c_stroke, th_stroke) = (Stroke::Solid(BLUE, 3), Stroke::Solid(ORANGE, 2));
    for (i, (panel, (c, th, axis))) in panels.iter().zip(axes).enumerate() {
        let (area, key_area) = beside_key(panel);
        let cc = d.col(c);
        let tc = d.col(th);
        // At least +-5 % of the largest value, as in the acceleration figure.
        let floor = 0.05 * max_abs * f;
        let ys = span(cc.iter().chain(tc).map(|x| x * f));
        let ys = (ys.0.min(-floor), ys.1.max(floor));
        let mut chart = ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(28)
            .y_label_area_size(100)
            .build_cartesian_2d(0.0..x_end, padded(ys, 0.1))?;
        styled_mesh(&mut chart, TICK, false)
            .y_desc(format!("{axis} ({prefix}N)"))
            .y_labels(5)
            .draw()?;
        line(
            &mut chart,
            t.iter().zip(tc).map(|(t, x)| (t / tu, x * f)).collect(),
            th_stroke,
        )?;
        line(
            &mut chart,
            t.iter().zip(cc).map(|(t, x)| (t / tu, x * f)).collect(),
            c_stroke,
        )?;
        if i == 0 {
            side_legend(
                &key_area,
                &[
                    key(c_stroke, "F_C Coulomb force"),
                    key(th_stroke, "F_thr thrust"),
                ],
                24,
            )?;
        }
    }
    let (area, key_area) = beside_key(&panels[3]);
    let top = span(coulomb.iter().chain(&thrust).chain(&total).map(|x| x * f))
        .1
        .max(1e-9);
    let mut chart = ChartBuilder::on(&area)
        .margin(10)
        .x_label_area_size(55)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..x_end, -0.04 * top..top * 1.1)?;
    styled_mesh(&mut chart, TICK, false)
        .x_desc(format!("time ({tl})"))
        .y_desc(format!("norm ({prefix}N)"))
        .y_labels(5)
        .draw()?;
    let sum_stroke = Stroke::Solid(BLACK, 1);
    for (values, stroke) in [
        (&thrust, th_stroke),
        (&coulomb, c_stroke),
        (&total, sum_stroke),
    ] {
        line(
            &mut chart,
            t.iter().zip(values).map(|(t, x)| (t / tu, x * f)).collect(),
            stroke,
        )?;
    }
    let mut keys = vec![
        key(c_stroke, "|F_C|"),
        key(th_stroke, "|F_thr|"),
        key(sum_stroke, "|F_C + F_thr|"),
    ];
    let (ic, it) = (integral(t, &coulomb), integral(t, &thrust));
    if ic + it > 0.0 {
        let share = 100.0 * ic / (ic + it);
        keys.push(key(
            Stroke::Text,
            format!(
                "share of ∫|F| dt:\nCoulomb {share:.0} %, thrust {:.0} %",
                100.0 - share
            ),
        ));
    }
    side_legend(&key_area, &keys, 16)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefixes_and_ticks() {
        assert_eq!(si_prefix(3e-7), (1e9, "n"));
        assert_eq!(si_prefix(2e-4), (1e6, "µ"));
        assert_eq!(si_prefix(2e-3), (1e3, "m"));
        assert_eq!(log_tick(0.1), "0.1");
        assert_eq!(log_tick(10.0), "10");
        assert_eq!(log_tick(1e-5), "1e-5");
        assert_eq!(time_unit(72_000.0).1, "h");
    }

    #[test]
    fn first_time_below_the_final_distance_is_interpolated() {
        let t = [0.0, 10.0, 20.0, 30.0];
        let d = [8.0, 6.0, 4.0, 3.0];
        // 6 m at 10 s, 4 m at 20 s: 5 m at 15 s.
        assert_eq!(first_below(&t, &d, 5.0), Some(15.0));
        // Exactly at the limit is not below it: the crossing starts from that record.
        assert_eq!(first_below(&t, &d, 4.0), Some(20.0));
        assert_eq!(first_below(&t, &d, 3.5), Some(25.0));
        assert_eq!(first_below(&t, &d, 9.0), Some(0.0));
        assert_eq!(first_below(&t, &d, 3.0), None);
        assert_eq!(first_below(&[], &[], 5.0), None);
        // The first crossing counts, not a later one.
        assert_eq!(first_below(&t, &[6.0, 4.0, 7.0, 2.0], 5.0), Some(5.0));
        let dist = centre_distance(&[3.0, 0.0], &[4.0, 0.0], &[0.0, 2.0]);
        assert_eq!(dist, vec![5.0, 2.0]);
    }

    #[test]
    fn thruster_labels_grids_and_integrals() {
        assert_eq!(direction_label([1.0, 0.0, 0.0]), "+R");
        assert_eq!(direction_label([-0.0, -1.0, -0.0]), "-T");
        assert_eq!(direction_label([0.0, 0.0, -1.0]), "-N");
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert_eq!(direction_label([s, s, 0.0]), "(0.71, 0.71, 0) RTN");
        assert_eq!(thruster_grid(1), (1, 1));
        assert_eq!(thruster_grid(6), (2, 3));
        assert_eq!(thruster_grid(7), (2, 4));
        assert_eq!(thruster_grid(12), (3, 4));
        for n in 1..=12 {
            let (c, r) = thruster_grid(n);
            assert!(c * r >= n && c * (r - 1) < n, "{n}: {c} x {r}");
        }
        assert!((integral(&[0.0, 1.0, 3.0], &[0.0, 2.0, 2.0]) - 5.0).abs() < 1e-12);
        assert_eq!(integral(&[1.0], &[4.0]), 0.0);
    }

    #[test]
    fn every_figure_has_its_file_names() {
        let names = file_names();
        for fig in Figure::ALL {
            for ext in ["png", "svg"] {
                let f = format!("{}.{ext}", fig.name());
                assert!(names.contains(&f.as_str()), "{f}");
            }
        }
        assert_eq!(names.len(), 2 * Figure::ALL.len());
    }
}
