//! The figures of the motion: trajectory, distance to the docking point, mass, and
//! commanded acceleration.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axes::{
    TRAJ_MARGIN, TRAJ_X_LABELS, TRAJ_Y_LABELS, draw_legend, equal_aspect, guarantee_text,
    lin_range, lin_tick, log_range, padded, si_prefix, span, styled_mesh, thin, time_unit, title,
};
use super::data::RunData;
use super::{CAPTION, DrawResult, FONT, LABEL, TICK};

pub(super) fn error<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &RunData,
) -> DrawResult<DB> {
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
        .build_cartesian_2d(
            lin_range(0.0..t_max * 1.03 / tu),
            log_range(y_lo..y_hi).log_scale(),
        )?;
    styled_mesh(&mut chart, LABEL, true)
        .x_desc(format!("time ({tl})"))
        .y_desc("distance to the docking point (m, log scale)")
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            thin(
                t.iter()
                    .zip(e)
                    .map(|(t, e)| (t / tu, e.max(y_lo)))
                    .collect(),
            ),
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

pub(super) fn trajectory<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &RunData,
) -> DrawResult<DB> {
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
            .build_cartesian_2d(lin_range(xr), lin_range(yr))?;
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
                thin(tt.iter().copied().zip(y.iter().copied()).collect()),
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

pub(super) fn mass<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &RunData,
) -> DrawResult<DB> {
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
        .build_cartesian_2d(lin_range(0.0..t_max * 1.03 / tu), lin_range(y_lo..y_hi))?;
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
        .draw_series(LineSeries::new(thin(steps), BLUE.stroke_width(3)))?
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

pub(super) fn acceleration<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &RunData,
) -> DrawResult<DB> {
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
            .build_cartesian_2d(
                lin_range(0.0..t_max * 1.03 / tu),
                lin_range(padded(ys, 0.1)),
            )?;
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
                thin(t.iter().zip(dc).map(|(t, a)| (t / tu, a * f)).collect()),
                orange.stroke_width(5),
            ))?
            .label("demand (unsaturated)")
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 30, y)], orange.stroke_width(5))
            });
        chart
            .draw_series(LineSeries::new(
                thin(t.iter().zip(uc).map(|(t, a)| (t / tu, a * f)).collect()),
                BLUE.stroke_width(2),
            ))?
            .label("command (after the limit)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], BLUE.stroke_width(2)));
        if let Some(l) = show_limit {
            let upper: Vec<(f64, f64)> = thin(
                t.iter()
                    .zip(mass)
                    .map(|(t, m)| (t / tu, l[i] / m * f))
                    .collect(),
            );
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
