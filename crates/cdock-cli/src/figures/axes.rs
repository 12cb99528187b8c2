//! The chart toolkit of the figures: time units, SI prefixes, ranges, tick labels, the
//! mesh and legend styles, equal-aspect ranges, and the legend strip of the allocation
//! figures.

use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use cdock_core::results::RunReport;

use super::data::RunData;
use super::{DrawResult, FONT, LABEL, TICK};

/// Time axis unit for a run of `t_max_s`: (seconds per unit, label).
pub(super) fn time_unit(t_max_s: f64) -> (f64, &'static str) {
    if t_max_s > 3.0 * 3600.0 {
        (3600.0, "h")
    } else if t_max_s > 180.0 {
        (60.0, "min")
    } else {
        (1.0, "s")
    }
}

/// An SI prefix for values up to `max_abs`: (factor, prefix).
pub(super) fn si_prefix(max_abs: f64) -> (f64, &'static str) {
    for (f, p) in [(1.0, ""), (1e3, "m"), (1e6, "µ"), (1e9, "n"), (1e12, "p")] {
        if max_abs * f >= 1.0 {
            return (f, p);
        }
    }
    (1e12, "p")
}

pub(super) fn span(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    values
        .into_iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}

pub(super) fn padded((lo, hi): (f64, f64), frac: f64) -> std::ops::Range<f64> {
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * frac).max(1e-9);
    (lo - pad)..(hi + pad)
}

/// Largest magnitude of an axis end: data are refused beyond [`super::data::PLOT_LIMIT`]
/// (1e100); this bounds what the summary's numbers (tolerances, limits, times) and the
/// padding can make of a range.
const AXIS_LIMIT: f64 = 1e250;
/// Most decades a log axis spans: below that the data are drawn at the floor.
const MAX_DECADES: f64 = 60.0;

/// A linear axis range plotters can always draw with a bounded number of ticks: finite,
/// within +-[`AXIS_LIMIT`], increasing and wider than the rounding of its ends (a
/// non-finite or empty range becomes `0..1`, a too narrow one is widened about its
/// middle). A sane range is returned unchanged.
pub(super) fn lin_range(r: std::ops::Range<f64>) -> std::ops::Range<f64> {
    let clamp = |x: f64| x.clamp(-AXIS_LIMIT, AXIS_LIMIT);
    let (lo, hi) = (clamp(r.start), clamp(r.end));
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let min_width = (1e-9 * lo.abs().max(hi.abs())).max(1e-12);
    if hi - lo >= min_width {
        return lo..hi;
    }
    let c = 0.5 * (lo + hi);
    (c - min_width)..(c + min_width)
}

/// A log axis range plotters can always draw: positive, finite, increasing, at most
/// [`MAX_DECADES`] decades (the floor raised if needed) and within 1e-250..1e250.
pub(super) fn log_range(r: std::ops::Range<f64>) -> std::ops::Range<f64> {
    let ok = |x: f64| x.is_finite() && x > 0.0;
    let hi = if ok(r.end) { r.end } else { 1.0 }.clamp(1.0 / AXIS_LIMIT, AXIS_LIMIT);
    let lo = if ok(r.start) { r.start } else { hi / 1e3 }.clamp(1.0 / AXIS_LIMIT, AXIS_LIMIT);
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let lo = lo.max(hi / 10f64.powf(MAX_DECADES));
    if hi > lo * (1.0 + 1e-9) {
        lo..hi
    } else {
        (lo / 10.0)..(hi * 10.0)
    }
}

/// Tick label for a linear axis: at most 4 decimals, trailing zeros and `-0` removed.
pub(super) fn lin_tick(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Tick label for a log axis: plain for 1e-3..1e4, else scientific.
pub(super) fn log_tick(v: f64) -> String {
    if (1e-3..1e4).contains(&v) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        format!("{v:.0e}")
    }
}

pub(super) fn lin_label(v: &f64) -> String {
    lin_tick(*v)
}

pub(super) fn log_label(v: &f64) -> String {
    log_tick(*v)
}

/// The mesh of every chart: axis descriptions at `desc_size`, ticks at [`TICK`], linear x
/// tick labels, linear or (`log_y`) logarithmic y tick labels. Callers add the
/// descriptions and draw.
pub(super) fn styled_mesh<'a, 'b, DB, X, Y>(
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

pub(super) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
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
pub(super) fn guarantee_text(s: &RunReport) -> String {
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

pub(super) fn title(d: &RunData, what: &str) -> String {
    format!("{}: {what}", d.summary.scenario.name)
}

pub(super) const TRAJ_MARGIN: u32 = 20;
pub(super) const TRAJ_X_LABELS: u32 = 60;
pub(super) const TRAJ_Y_LABELS: u32 = 90;

/// Ranges that contain `xs` and `ys` (padded) with the same metres per pixel on both axes
/// of the plotting area of `panel`, so that the geometry is not distorted.
pub(super) fn equal_aspect<DB: DrawingBackend>(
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

/// Samples up to which a line is drawn through every one of them ([`thin`]).
pub(super) const LINE_SAMPLES: usize = 4000;
/// Runs of consecutive samples a longer line is drawn from: more than the pixel columns
/// of any panel (the figures are 1400 px wide).
const LINE_RUNS: usize = 1500;

/// The points a line through `points` (in their order) is drawn through: every one up to
/// [`LINE_SAMPLES`]; beyond, the samples are cut into [`LINE_RUNS`] runs of consecutive
/// samples, each giving its first and last point and those of its smallest and largest x
/// and y, in their order. Along a time axis a run spans less than a pixel column, so the
/// line still reaches every extreme of every column (the M4 aggregation of line charts)
/// and looks as it would through all samples; a trajectory keeps each run's bounding box.
/// A figure then holds at most 6 points per run whatever the number of records.
pub(super) fn thin(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= LINE_SAMPLES {
        return points;
    }
    let mut out = Vec::with_capacity(6 * LINE_RUNS);
    for r in 0..LINE_RUNS {
        let Some(run) = points.get(r * n / LINE_RUNS..(r + 1) * n / LINE_RUNS) else {
            continue;
        };
        let mut keep: Vec<usize> = [
            Some(0),
            run.len().checked_sub(1),
            extreme(run, |p| p.0, false),
            extreme(run, |p| p.0, true),
            extreme(run, |p| p.1, false),
            extreme(run, |p| p.1, true),
        ]
        .into_iter()
        .flatten()
        .collect();
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep.into_iter().filter_map(|i| run.get(i).copied()));
    }
    out
}

/// The index of the smallest (or `largest`) `key` of `run`.
fn extreme(run: &[(f64, f64)], key: fn(&(f64, f64)) -> f64, largest: bool) -> Option<usize> {
    let keys = run.iter().map(key).enumerate();
    if largest {
        keys.max_by(|a, b| a.1.total_cmp(&b.1)).map(|(i, _)| i)
    } else {
        keys.min_by(|a, b| a.1.total_cmp(&b.1)).map(|(i, _)| i)
    }
}

/// Width of the legend strip to the right of the panels of the allocation figures, px.
pub(super) const KEY_W: i32 = 330;
/// Line height of the legend text, px.
pub(super) const KEY_LINE: i32 = 22;
pub(super) const ORANGE: RGBColor = RGBColor(230, 120, 0);
pub(super) const GREEN: RGBColor = RGBColor(0, 140, 0);
pub(super) const PURPLE: RGBColor = RGBColor(130, 40, 170);

/// How a series is drawn, and its sample in the legend.
#[derive(Debug, Clone, Copy)]
pub(super) enum Stroke {
    /// Solid line: colour, width.
    Solid(RGBColor, u32),
    /// Dashed line: colour, width, dash and gap lengths (px).
    Dashed(RGBColor, u32, u32, u32),
    /// A filled dot of this colour (a marker series; [`line`] draws nothing for it).
    Dot(RGBColor),
    /// No line: a legend entry of text only.
    Text,
}

/// A legend entry: its sample and its text (lines split at `\n`).
pub(super) struct Key {
    stroke: Stroke,
    label: String,
}

pub(super) fn key(stroke: Stroke, label: impl Into<String>) -> Key {
    Key {
        stroke,
        label: label.into(),
    }
}

/// Draws a line through `points` in `stroke` (nothing for [`Stroke::Dot`] and
/// [`Stroke::Text`]), [`thin`]ned.
pub(super) fn line<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    points: Vec<(f64, f64)>,
    stroke: Stroke,
) -> DrawResult<DB> {
    let points = thin(points);
    match stroke {
        Stroke::Solid(c, w) => {
            chart.draw_series(LineSeries::new(points, c.stroke_width(w)))?;
        }
        Stroke::Dashed(c, w, dash, gap) => {
            chart.draw_series(DashedLineSeries::new(points, dash, gap, c.stroke_width(w)))?;
        }
        Stroke::Dot(_) | Stroke::Text => {}
    }
    Ok(())
}

/// Splits `panel` into its chart area and the legend strip to its right.
pub(super) fn beside_key<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
) -> (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>) {
    let w = i32::try_from(panel.dim_in_pixel().0).unwrap_or(i32::MAX);
    panel.split_horizontally((w - KEY_W).max(1))
}

/// Draws `keys` top-down in a legend strip, from `top` px.
pub(super) fn side_legend<DB: DrawingBackend>(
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
            Stroke::Dot(c) => area.draw(&Circle::new(((x0 + x1) / 2, y), 7, c.filled()))?,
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

    /// A line of up to LINE_SAMPLES samples is drawn through all of them; a longer one
    /// through at most 6 points a run, in order, with every run's first and last point
    /// and its extremes: a spike of one sample among a million is kept, and so are the
    /// ends and the range of the line.
    #[test]
    fn long_lines_are_thinned_to_their_extremes() {
        let short: Vec<(f64, f64)> = (0..LINE_SAMPLES).map(|k| (k as f64, 1.0)).collect();
        assert_eq!(thin(short.clone()), short);
        let n = 1_000_000;
        let mut long: Vec<(f64, f64)> = (0..n)
            .map(|k| (k as f64, (k as f64 * 0.01).sin()))
            .collect();
        long[123_457].1 = 7.0;
        long[654_321].1 = -9.0;
        let kept_points = thin(long.clone());
        assert!(kept_points.len() <= 6 * LINE_RUNS, "{}", kept_points.len());
        assert!(kept_points.len() >= 2 * LINE_RUNS, "{}", kept_points.len());
        assert_eq!(kept_points.first(), long.first());
        assert_eq!(kept_points.last(), long.last());
        assert!(kept_points.windows(2).all(|w| w[0].0 < w[1].0), "in order");
        assert!(kept_points.contains(&long[123_457]) && kept_points.contains(&long[654_321]));
        // Every point is one of the samples, and each run's extremes are kept.
        for r in 0..LINE_RUNS {
            let run = &long[r * n / LINE_RUNS..(r + 1) * n / LINE_RUNS];
            let (lo, hi) = span(run.iter().map(|p| p.1));
            let kept: Vec<f64> = kept_points
                .iter()
                .filter(|p| p.0 >= run[0].0 && p.0 <= run[run.len() - 1].0)
                .map(|p| p.1)
                .collect();
            assert_eq!(span(kept), (lo, hi), "run {r}");
        }
        // A closed trajectory keeps its bounding box.
        let circle: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / n as f64;
                (a.cos(), a.sin())
            })
            .collect();
        let c = thin(circle.clone());
        assert_eq!(
            span(c.iter().map(|p| p.0)),
            span(circle.iter().map(|p| p.0))
        );
        assert_eq!(
            span(c.iter().map(|p| p.1)),
            span(circle.iter().map(|p| p.1))
        );
    }

    /// Hostile ends (non-finite, 1e307, equal, reversed, far apart): every range is
    /// finite and increasing, and plotters' tick computation for it ends with a bounded
    /// count. On main (a23fc64) the figures built their ranges from such ends directly, and
    /// the tick loop of a range with an infinite end never ended.
    #[test]
    fn ranges_from_hostile_ends_give_bounded_ticks() {
        use plotters::coord::combinators::LogCoord;
        use plotters::coord::types::RangedCoordf64;
        let ends = [
            0.0,
            1.0,
            -1.0,
            1e-300,
            1e307,
            -1e307,
            3e307,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e16,
            1e16 + 2.0,
        ];
        for &a in &ends {
            for &b in &ends {
                let r = lin_range(a..b);
                assert!(
                    r.start.is_finite() && r.end.is_finite() && r.start < r.end,
                    "{a}..{b}"
                );
                let c: RangedCoordf64 = r.clone().into();
                // The mesh asks for up to 10 labels and 10 light lines between them.
                for hint in [10, 100] {
                    let n = c.key_points(hint).len();
                    assert!(n <= hint + 1, "{a}..{b}: {n} ticks for {hint}");
                }
                let r = log_range(a..b);
                assert!(
                    r.start > 0.0 && r.end.is_finite() && r.start < r.end,
                    "{a}..{b}"
                );
                assert!(r.end / r.start <= 1.0001e60, "{a}..{b}: {r:?}");
                let c: LogCoord<f64> = r.clone().log_scale().into();
                for hint in [10, 100] {
                    let n = c.key_points(hint).len();
                    assert!(n <= 10 * hint, "{a}..{b}: {n} log ticks for {hint}");
                }
            }
        }
        // Sane ranges are kept as they are.
        assert_eq!(lin_range(-2.5..7.0), -2.5..7.0);
        assert_eq!(log_range(1e-3..40.0), 1e-3..40.0);
    }
}
