//! Writing results: atomic file writes and the results folder. What goes into the files
//! (the time-series columns, the number format, the run report) is the core's
//! (`cdock_core::scenario::output`), shared with the Python package.
//!
//! Every results file is written to a temporary file in the same folder (`.cdock-tmp-*`)
//! and renamed into place, so an interrupted command leaves each file either complete or
//! absent, never truncated. A kill can leave a stray `.cdock-tmp-*` file behind; the next
//! command writing to that folder removes it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::Serialize;

use crate::error::CliError;

/// Prefix of the temporary files.
pub const TEMP_PREFIX: &str = ".cdock-tmp-";

/// Test hook (not for users): milliseconds to sleep after a temporary file is written and
/// before it is renamed into place, so that a test can kill the process in between.
pub const TEST_DELAY_ENV: &str = "CDOCK_TEST_DELAY_BEFORE_RENAME_MS";

fn test_delay() {
    if let Some(ms) = std::env::var(TEST_DELAY_ENV)
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        std::thread::sleep(Duration::from_millis(ms));
    }
}

fn temp_in(path: &Path) -> Result<tempfile::NamedTempFile, CliError> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let suffix = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let mut b = tempfile::Builder::new();
    b.prefix(TEMP_PREFIX).suffix(&suffix);
    // Results are ordinary files (tempfile's default is owner-only).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o644));
    }
    b.tempfile_in(dir).map_err(|e| CliError::write(path, e))
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    let mut tmp = temp_in(path)?;
    tmp.write_all(bytes)
        .and_then(|()| tmp.as_file().sync_all())
        .map_err(|e| CliError::write(path, e))?;
    test_delay();
    tmp.persist(path).map_err(|e| CliError::write(path, e))?;
    Ok(())
}

/// Lets `write` fill a temporary file (by its path, with the same extension as `path`),
/// then renames it to `path`: for writers that want a path, such as the PNG encoder.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), CliError> {
    let tmp = temp_in(path)?;
    write(tmp.path()).map_err(|e| CliError::write(path, e))?;
    std::fs::File::open(tmp.path())
        .and_then(|f| f.sync_all())
        .map_err(|e| CliError::write(path, e))?;
    test_delay();
    tmp.persist(path).map_err(|e| CliError::write(path, e))?;
    Ok(())
}

/// Creates `dir` and removes what an earlier command left there: the files `names` and
/// any stray temporary file, so that the folder never mixes two runs.
pub fn prepare_dir(dir: &Path, names: &[&str]) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| CliError::write(dir, e))?;
    let entries = std::fs::read_dir(dir).map_err(|e| CliError::write(dir, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with(TEMP_PREFIX) || names.contains(&name.as_str()) {
            let p = entry.path();
            if p.is_file() {
                std::fs::remove_file(&p).map_err(|e| CliError::write(&p, e))?;
            }
        }
    }
    Ok(())
}

/// Serialises `value` as pretty JSON and writes it atomically.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), CliError> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(|e| CliError::write(path, e))?;
    bytes.push(b'\n');
    write_atomic(path, &bytes)
}

/// Paths of the files of a results folder.
pub struct ResultsDir {
    /// The folder.
    pub dir: PathBuf,
}

impl ResultsDir {
    /// The time series.
    pub const TIMESERIES: &'static str = "timeseries.csv";
    /// The run summary (written last: its presence means the run's files are complete).
    pub const SUMMARY: &'static str = "summary.json";
    /// A copy of the scenario text the run used.
    pub const SCENARIO: &'static str = "scenario.toml";

    /// `dir/name`.
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}
