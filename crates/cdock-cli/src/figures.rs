//! Figures of a results folder, drawn with plotters into PNG and SVG from the same code.
//!
//! Text uses DejaVu Sans embedded in the binary (the `dejavu` crate, through plotters'
//! `ab_glyph` feature): no system fonts or fontconfig are needed.
//!
//! Each figure lists the time-series columns it needs and is skipped when they are
//! missing. That is the hook for the figures that come with allocation (chaser and target
//! voltages, thruster and gun currents, Coulomb force): add a [`Figure`] variant with its
//! columns and a drawing function.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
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
    // Allocation adds: Voltages, Currents, CoulombForce.
}

impl Figure {
    /// Every figure, in drawing order.
    pub const ALL: [Self; 4] = [
        Self::Trajectory,
        Self::Error,
        Self::Mass,
        Self::Acceleration,
    ];

    /// File stem.
    pub fn name(self) -> &'static str {
        match self {
            Self::Trajectory => "trajectory",
            Self::Error => "error",
            Self::Mass => "mass",
            Self::Acceleration => "acceleration",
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
    chart
        .configure_mesh()
        .x_desc(format!("time ({tl})"))
        .y_desc("distance to the docking point (m, log scale)")
        .axis_desc_style((FONT, LABEL))
        .label_style((FONT, TICK))
        .x_label_formatter(&|v| lin_tick(*v))
        .y_label_formatter(&|v| log_tick(*v))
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
        chart
            .configure_mesh()
            .x_desc("along-track T (m)")
            .y_desc(ylabel)
            .axis_desc_style((FONT, LABEL))
            .label_style((FONT, TICK))
            .x_label_formatter(&|v| lin_tick(*v))
            .y_label_formatter(&|v| lin_tick(*v))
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
    chart
        .configure_mesh()
        .x_desc(format!("time ({tl})"))
        .y_desc("chaser mass (kg)")
        .axis_desc_style((FONT, LABEL))
        .label_style((FONT, TICK))
        .x_label_formatter(&|v| lin_tick(*v))
        .y_label_formatter(&|v| lin_tick(*v))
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
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(y_desc)
            .axis_desc_style((FONT, TICK))
            .label_style((FONT, TICK))
            .x_label_formatter(&|v| lin_tick(*v))
            .y_label_formatter(&|v| lin_tick(*v))
            .y_labels(5);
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
}
