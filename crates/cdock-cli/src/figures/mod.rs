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

mod actuation;
mod axes;
mod data;
pub mod dispersion;
mod motion;

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::error::CliError;
use crate::output::{write_atomic, write_atomic_with};
use actuation::{currents, forces, voltages};
use data::RunData;
use motion::{acceleration, error, mass, trajectory};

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
    let data = RunData::read(dir)?;
    // Every column a figure will use is checked before any figure is written.
    let figures: Vec<Figure> = Figure::ALL
        .into_iter()
        .filter(|f| data.has(f.needs()))
        .collect();
    if figures.is_empty() {
        return Err(CliError::Input(format!(
            "{}: error: no figure can be drawn: timeseries.csv lacks the columns of every \
             figure (the error figure needs t_s and dock_error_m)",
            dir.display()
        )));
    }
    for fig in &figures {
        data.check(fig.needs())?;
    }
    if figures.contains(&Figure::Currents) {
        data.check(&data.current_columns())?;
    }
    let mut drawn = Vec::new();
    for fig in figures {
        write_figure(dir, fig.name(), &RunFigure(fig, &data))?;
        drawn.push(fig.name());
    }
    Ok(drawn)
}

/// A figure that draws itself on any backend (on a white page [`write_figure`] fills).
trait Draw {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// Writes `fig` as `dir/NAME.png` ([`SIZE`] pixels) and `dir/NAME.svg`, each atomically.
fn write_figure(dir: &Path, name: &str, fig: &impl Draw) -> Result<(), CliError> {
    register_fonts();
    let png = dir.join(format!("{name}.png"));
    write_atomic_with(&png, |tmp| {
        let root = BitMapBackend::new(tmp, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        fig.draw(&root).map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())
    })?;
    let svg = dir.join(format!("{name}.svg"));
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| CliError::write(&svg, e))?;
        fig.draw(&root).map_err(|e| CliError::write(&svg, e))?;
        root.present().map_err(|e| CliError::write(&svg, e))?;
    }
    write_atomic(&svg, text.as_bytes())
}

/// A figure of a run with its data.
struct RunFigure<'a>(Figure, &'a RunData);

impl Draw for RunFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw(self.0, root, self.1)
    }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(
    fig: Figure,
    root: &DrawingArea<DB, Shift>,
    d: &RunData,
) -> DrawResult<DB> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
