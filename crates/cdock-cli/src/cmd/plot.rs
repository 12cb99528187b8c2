//! `cdock plot`: draw the figures of a results folder.

use crate::args::PlotArgs;
use crate::error::CliError;
use crate::figures;
use crate::output::{ResultsDir, foreign_file, lock_existing, read_manifest, write_manifest};

/// Draws every figure (PNG and SVG) into the results folder.
pub fn plot(args: &PlotArgs) -> Result<(), CliError> {
    let dir = &args.results;
    for f in [ResultsDir::TIMESERIES, ResultsDir::SUMMARY] {
        if !dir.join(f).is_file() {
            return Err(CliError::Input(format!(
                "{}: error: not a complete results folder (no {f}); run `cdock run` first",
                dir.display()
            )));
        }
    }
    // No run may swap the folder while the figures go into it.
    let _lock = lock_existing(dir)?;
    // A figure file cdock did not write there (not in the folder's list) is the user's.
    let manifest = read_manifest(dir)?;
    let listed = |n: &str| manifest.as_ref().is_some_and(|m| m.contains(n));
    if let Some(name) = figures::file_names()
        .into_iter()
        .find(|n| dir.join(n).exists() && !listed(n))
    {
        return Err(foreign_file(dir, name));
    }
    let drawn = figures::draw_all(dir)?;
    // A folder of a cdock without the list: its result files are cdock's.
    let mut list = manifest.unwrap_or_else(|| {
        [
            ResultsDir::TIMESERIES,
            ResultsDir::SUMMARY,
            ResultsDir::SCENARIO,
        ]
        .into_iter()
        .filter(|n| dir.join(n).is_file())
        .map(str::to_owned)
        .collect()
    });
    list.extend(
        drawn
            .iter()
            .flat_map(|f| [format!("{f}.png"), format!("{f}.svg")]),
    );
    write_manifest(dir, &list)?;
    println!(
        "figures: {} in {} (.png and .svg)",
        drawn.join(", "),
        dir.display()
    );
    Ok(())
}
