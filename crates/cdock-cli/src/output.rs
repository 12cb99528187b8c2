//! Writing results: atomic file writes and the results folder. What goes into the files
//! (the time-series columns, the number format, the run report) is the core's
//! (`cdock_core::results`), shared with the Python package.
//!
//! A command never writes into its results folder `--out` directly: [`NewResults::begin`]
//! takes a lock beside it (`.<name>.cdock-lock`, an advisory lock that the OS releases
//! when the process dies, so a second command into the same folder is refused with exit
//! 2) and makes a fresh staging folder beside it (`.<name>.cdock-new-<pid>`); the command
//! writes every file there, and [`NewResults::commit`] swaps the complete folder in
//! (`renameat2(RENAME_EXCHANGE)` on Linux: one atomic step; elsewhere two renames, the old
//! folder kept as `.<name>.cdock-old-<pid>` in between). The previous results stay
//! untouched and readable until the new ones are complete; a failing command removes its
//! staging folder, and a killed one's is removed (or, if it was killed between the two
//! renames, put back) by the next command into that folder.
//!
//! A folder that holds files the command did not write (the input scenario, the user's own
//! notes, the results of the other command) is never replaced: only the command's own
//! files are moved into it, its marker file (`summary.json`, `stats.json`) removed first
//! and put in last, so that the marker's presence still means a complete set.
//!
//! Every results folder lists the files cdock wrote into it in [`MANIFEST`]
//! (`.cdock-files`, one name a line). Only a file listed there is ever removed or
//! replaced by a later command (a figure the new run does not draw, say); a file of the
//! same name that is not listed is the user's: it stays, and a command that would write
//! over it is refused with exit 2 before anything is written. A folder written by a cdock
//! without the list counts as listing the command's own result files (`timeseries.csv`,
//! `summary.json`, `scenario.toml`; `cases.csv`, `stats.json`), never its figures.
//!
//! Within the staging folder every file is written to a temporary file (`.cdock-tmp-*`),
//! synced and renamed into place, so that no file is ever seen truncated.

use std::collections::BTreeSet;
use std::fs::File;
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

/// The list, inside a results folder, of the files cdock wrote there: one name a line.
pub const MANIFEST: &str = ".cdock-files";

/// The names listed in `dir`'s [`MANIFEST`], or `None` where there is none (a folder of
/// an older cdock, or none of cdock's).
///
/// # Errors
/// [`CliError::Internal`] if the list exists but cannot be read.
pub fn read_manifest(dir: &Path) -> Result<Option<BTreeSet<String>>, CliError> {
    let path = dir.join(MANIFEST);
    match std::fs::read(&path) {
        // cdock's names are UTF-8: a line that is not (a hand edit) lists none of them.
        Ok(bytes) => Ok(Some(
            String::from_utf8_lossy(&bytes)
                .lines()
                .filter(|l| !l.is_empty())
                .map(str::to_owned)
                .collect(),
        )),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(CliError::write(&path, e)),
    }
}

/// Writes `names` as `dir`'s [`MANIFEST`] (atomically).
///
/// # Errors
/// [`CliError::Internal`] if it cannot be written.
pub fn write_manifest(dir: &Path, names: &BTreeSet<String>) -> Result<(), CliError> {
    let text: String = names.iter().map(|n| format!("{n}\n")).collect();
    write_atomic(&dir.join(MANIFEST), text.as_bytes())
}

/// The files a command writes into its results folder.
#[derive(Debug, Clone, Default)]
pub struct Files {
    /// Written by every such command (`timeseries.csv`, `summary.json`, ...): the folder's
    /// own result files, also in a folder of an older cdock without a [`MANIFEST`].
    pub always: Vec<String>,
    /// Written only with an option (the figures of `--plot`): this command's when it
    /// writes them, and otherwise removed only where the manifest lists them.
    pub optional: Vec<String>,
    /// Whether this command writes `optional` too.
    pub with_optional: bool,
    /// Of `always`: the one written last (its presence means the set is complete).
    pub marker: String,
}

impl Files {
    /// `always` files with `marker` written last, nothing optional.
    #[must_use]
    pub fn new(always: &[&str], marker: &str) -> Self {
        Self {
            always: always.iter().map(|s| (*s).to_owned()).collect(),
            marker: marker.to_owned(),
            ..Self::default()
        }
    }

    /// With the optional files `names`, written by this command if `written`.
    #[must_use]
    pub fn with_optional(mut self, names: &[&str], written: bool) -> Self {
        self.optional = names.iter().map(|s| (*s).to_owned()).collect();
        self.with_optional = written;
        self
    }

    /// Every name this kind of command writes.
    fn names(&self) -> impl Iterator<Item = &String> {
        self.always.iter().chain(&self.optional)
    }

    /// The names this command writes.
    fn written(&self) -> impl Iterator<Item = &String> {
        let optional = if self.with_optional {
            &self.optional[..]
        } else {
            &[]
        };
        self.always.iter().chain(optional)
    }

    /// Whether cdock wrote the file `name` found in a folder with the list `manifest`.
    fn by_cdock(&self, manifest: Option<&BTreeSet<String>>, name: &str) -> bool {
        match manifest {
            Some(m) => m.contains(name),
            None => self.always.iter().any(|a| a == name),
        }
    }

    /// The first file of `dir` that this command would write over although cdock did not
    /// write it there.
    ///
    /// # Errors
    /// [`CliError::Internal`] if the folder's list cannot be read.
    pub fn foreign_in(&self, dir: &Path) -> Result<Option<String>, CliError> {
        let manifest = read_manifest(dir)?;
        Ok(self
            .written()
            .find(|n| dir.join(n).exists() && !self.by_cdock(manifest.as_ref(), n))
            .cloned())
    }
}

/// The refusal (exit 2) of a command that would write over `name` in the results folder
/// `dir`, a file cdock did not write there.
pub fn foreign_file(dir: &Path, name: &str) -> CliError {
    CliError::Input(format!(
        "{}: error: the results folder holds {name}, which cdock did not write there (it is \
         not listed in {MANIFEST}); cdock never writes over a file it did not write: move it \
         away, or choose another results folder",
        dir.display()
    ))
}

/// Where a command writes its results: a staging folder swapped in at the end (see the
/// module docs), under a lock held until it is dropped.
#[derive(Debug)]
pub struct NewResults {
    /// The results folder, absolute (symbolic links resolved).
    out: PathBuf,
    /// The staging folder beside it.
    staging: PathBuf,
    /// `.<name>`: the prefix of the lock, staging and old folders.
    hidden: String,
    /// The files this command writes into `out`.
    files: Files,
    /// Held until drop; the OS releases it if the process dies.
    _lock: Lock,
    committed: bool,
}

const NEW_TAG: &str = ".cdock-new-";
const OLD_TAG: &str = ".cdock-old-";
const LOCK_TAG: &str = ".cdock-lock";

/// `out` made absolute with its parent's links resolved: (parent, name). The parent is
/// created if missing. The name must be valid UTF-8: converted, two names that differ in
/// their invalid bytes would be one folder (`a\xfe` and `a\xff` both `a\u{FFFD}`), so
/// such a name is refused before anything is written.
fn resolve(out: &Path) -> Result<(PathBuf, String), CliError> {
    let bad = |why: &str| CliError::Input(format!("{}: error: --out {why}", out.display()));
    let utf8 = |name: &std::ffi::OsStr| {
        name.to_str().map(str::to_owned).ok_or_else(|| {
            bad(&format!(
                "names the folder {name:?}, which is not valid UTF-8; cdock writes results                  folders with UTF-8 names only (rename it, or choose another --out)"
            ))
        })
    };
    if out.exists() {
        if !out.is_dir() {
            return Err(bad("exists and is not a folder"));
        }
        let full = out.canonicalize().map_err(|e| CliError::write(out, e))?;
        let (Some(parent), Some(name)) = (full.parent(), full.file_name()) else {
            return Err(bad("is the root folder; give a folder inside it"));
        };
        return Ok((parent.to_path_buf(), utf8(name)?));
    }
    let name = match out.file_name() {
        Some(n) => utf8(n)?,
        None => return Err(bad("does not name a folder (it ends in `..`)")),
    };
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    // A file where a folder of the path should be is a bad argument, not a failed write.
    if let Some(file) = parent
        .ancestors()
        .find(|a| a.exists())
        .filter(|a| !a.is_dir())
    {
        return Err(bad(&format!(
            "cannot be made: {} is a file, not a folder",
            file.display()
        )));
    }
    std::fs::create_dir_all(parent).map_err(|e| CliError::write(parent, e))?;
    let parent = parent
        .canonicalize()
        .map_err(|e| CliError::write(parent, e))?;
    Ok((parent, name))
}

/// The lock of a results folder: an advisory lock on the file `.<name>.cdock-lock` beside
/// it, held while this value lives (the OS releases it if the process dies). Dropped, it
/// removes its file (on Unix), so no lock file outlives the command; a signal that ends
/// the process removes it too.
#[derive(Debug)]
pub struct Lock {
    file: File,
    path: PathBuf,
}

impl Lock {
    /// Takes the lock `parent/<hidden>.cdock-lock` of the results folder `out` without
    /// waiting. A lock file that its holder removed between this command's open and its
    /// lock is not the folder's lock any more: the command then tries again with the file
    /// now at that path (on Unix, by comparing the locked file with the path's).
    fn take(parent: &Path, hidden: &str, out: &Path) -> Result<Self, CliError> {
        let path = parent.join(format!("{hidden}{LOCK_TAG}"));
        for _ in 0..100 {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .write(true)
                .open(&path)
                .map_err(|e| CliError::write(&path, e))?;
            match fs4::FileExt::try_lock(&file) {
                Ok(()) => {}
                Err(fs4::TryLockError::WouldBlock) => {
                    return Err(CliError::Input(format!(
                        "{}: error: another cdock command is writing this results folder (it \
                         holds the lock {}); wait for it to finish or choose another --out",
                        out.display(),
                        path.display()
                    )));
                }
                Err(fs4::TryLockError::Error(e)) => return Err(CliError::write(&path, e)),
            }
            if Self::still_at(&file, &path) {
                crate::interrupt::remove_on_signal(&path);
                return Ok(Self { file, path });
            }
        }
        Err(CliError::Internal(format!(
            "error: cannot take the lock {}: it is removed and made again by other \
             commands all the time",
            path.display()
        )))
    }

    /// Whether `path` is still the file `file` (not removed by the lock's last holder).
    #[cfg(unix)]
    fn still_at(file: &File, path: &Path) -> bool {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), std::fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }

    #[cfg(not(unix))]
    fn still_at(_file: &File, _path: &Path) -> bool {
        true
    }
}

impl Drop for Lock {
    /// Removes the lock file while still holding the lock (on Unix; elsewhere an open
    /// file cannot be removed and the file stays), then releases it.
    fn drop(&mut self) {
        crate::interrupt::keep_on_signal(&self.path);
        if cfg!(unix) {
            let _ = std::fs::remove_file(&self.path);
        }
        let _ = fs4::FileExt::unlock(&self.file);
    }
}

/// Locks the existing results folder `dir` for a command that adds files to it in place
/// (`cdock plot`), so that no run swaps it meanwhile; the lock is held until the returned
/// value is dropped.
///
/// # Errors
/// As [`NewResults::begin`].
pub fn lock_existing(dir: &Path) -> Result<Lock, CliError> {
    crate::interrupt::install()?;
    let (parent, name) = resolve(dir)?;
    Lock::take(&parent, &format!(".{name}"), dir)
}

/// Whether `rest` (after `.<name>.cdock-new-`) is a process id: nothing else is ours.
fn is_pid(rest: &str) -> bool {
    !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit())
}

impl NewResults {
    /// Locks the results folder `out` (refused with exit 2 if another command holds it),
    /// cleans what killed commands left beside it, and makes the staging folder. `files`
    /// are the files the command writes.
    ///
    /// # Errors
    /// [`CliError::Input`] if `out` is not a folder name, another command is writing
    /// it, or it holds a file of a name the command writes that cdock did not write
    /// there; [`CliError::Internal`] if the lock or the staging folder cannot be made.
    pub fn begin(out: &Path, files: &Files) -> Result<Self, CliError> {
        let (parent, name) = resolve(out)?;
        cdock_core::check::names::check_folder_name(&name)
            .map_err(|e| CliError::Input(format!("{}: error: --out: {e}", out.display())))?;
        let hidden = format!(".{name}");
        // From here on a signal that ends the process removes what it made beside `out`.
        crate::interrupt::install()?;
        let lock = Lock::take(&parent, &hidden, out)?;
        let results = Self {
            out: parent.join(&name),
            staging: parent.join(format!("{hidden}{NEW_TAG}{}", std::process::id())),
            hidden,
            files: files.clone(),
            _lock: lock,
            committed: false,
        };
        results.recover(&parent)?;
        results.refuse_foreign()?;
        crate::interrupt::remove_on_signal(&results.staging);
        std::fs::create_dir(&results.staging).map_err(|e| CliError::write(&results.staging, e))?;
        Ok(results)
    }

    /// Under the lock, every staging or old folder of this name is a dead command's: an
    /// old folder without a results folder is the previous results of a command killed
    /// between its two renames (put back); the others are removed.
    fn recover(&self, parent: &Path) -> Result<(), CliError> {
        let entries = std::fs::read_dir(parent).map_err(|e| CliError::write(parent, e))?;
        let mut strays = Vec::new();
        for entry in entries.flatten() {
            // A name that is not UTF-8 is never one of ours (ours are UTF-8).
            let Ok(file) = entry.file_name().into_string() else {
                continue;
            };
            let Some(rest) = file.strip_prefix(self.hidden.as_str()) else {
                continue;
            };
            let old = rest.strip_prefix(OLD_TAG).is_some_and(is_pid);
            if old || rest.strip_prefix(NEW_TAG).is_some_and(is_pid) {
                strays.push((old, entry.path()));
            }
        }
        for (old, path) in strays {
            if old && !self.out.exists() {
                std::fs::rename(&path, &self.out).map_err(|e| CliError::write(&self.out, e))?;
            } else {
                std::fs::remove_dir_all(&path).map_err(|e| CliError::write(&path, e))?;
            }
        }
        Ok(())
    }

    /// Refuses a folder holding a file that this command would write over although cdock
    /// did not write it there.
    fn refuse_foreign(&self) -> Result<(), CliError> {
        if !self.out.is_dir() {
            return Ok(());
        }
        match self.files.foreign_in(&self.out)? {
            Some(name) => Err(foreign_file(&self.out, &name)),
            None => Ok(()),
        }
    }

    /// The folder to write the new results into.
    pub fn dir(&self) -> &Path {
        &self.staging
    }

    /// `dir()/name`.
    pub fn file(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Whether the results folder can be replaced whole: it holds only files of this
    /// command that cdock wrote (and stray temporary files, and its list), and it is not
    /// the current folder or above it (a shell there would be left in a removed folder).
    fn replaceable(&self) -> Result<bool, CliError> {
        if std::env::current_dir()
            .and_then(|d| d.canonicalize())
            .is_ok_and(|cwd| cwd.starts_with(&self.out))
        {
            return Ok(false);
        }
        let manifest = read_manifest(&self.out)?;
        let entries = std::fs::read_dir(&self.out).map_err(|e| CliError::write(&self.out, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| CliError::write(&self.out, e))?;
            let Ok(name) = entry.file_name().into_string() else {
                return Ok(false); // not UTF-8: not a name cdock writes
            };
            let file = entry.file_type().is_ok_and(|t| t.is_file());
            let ours = name.starts_with(TEMP_PREFIX)
                || name == MANIFEST
                || (self.files.names().any(|n| *n == name)
                    && self.files.by_cdock(manifest.as_ref(), &name));
            if !(file && ours) {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Puts the new results in place: the staging folder becomes the results folder (the
    /// previous one is removed), or, for a folder with files of others, the command's files
    /// are moved in (the marker last).
    ///
    /// # Errors
    /// [`CliError::Internal`] if a rename fails: the previous results are then still in
    /// place, and the message says where the new ones are kept. A previous
    /// folder that cannot be removed after the swap is only a warning (the next command
    /// into the folder removes it).
    pub fn commit(mut self) -> Result<(), CliError> {
        // A file the user put there while the command ran is not written over either.
        self.refuse_foreign()?;
        // From here on the staging folder is never removed on drop: it holds the new
        // results until they are in place, then the previous ones.
        self.committed = true;
        let whole = !self.out.exists() || self.replaceable()?;
        if whole {
            // The new folder lists what this command wrote into it.
            let written = self
                .files
                .written()
                .filter(|n| self.staging.join(n).is_file());
            write_manifest(&self.staging, &written.cloned().collect())?;
        }
        // A signal now waits for the swap: the folder holds one complete set.
        let swapped = crate::interrupt::uninterrupted(|| self.swap_in(whole));
        let leftover = swapped.map_err(|e| {
            if self.staging.is_dir() {
                CliError::Internal(format!(
                    "{e}; the new results not moved in are kept in {}",
                    self.staging.display()
                ))
            } else {
                e
            }
        })?;
        if let Some(old) = leftover {
            if let Err(e) = std::fs::remove_dir_all(&old) {
                eprintln!(
                    "warning: cannot remove the previous results in {}: {e}; the next \
                     command into {} removes them",
                    old.display(),
                    self.out.display()
                );
            }
        }
        Ok(())
    }

    /// The renames of [`NewResults::commit`]: the staging folder in place of the results
    /// folder (`whole`), or the files moved into it; returns the folder left to remove.
    fn swap_in(&self, whole: bool) -> Result<Option<PathBuf>, CliError> {
        let w = |p: &Path| {
            let p = p.to_path_buf();
            move |e: std::io::Error| CliError::write(&p, e)
        };
        if !self.out.exists() {
            std::fs::rename(&self.staging, &self.out).map_err(w(&self.out))?;
            return Ok(None);
        }
        if !whole {
            self.move_files_in()?;
            return Ok(Some(self.staging.clone()));
        }
        if exchange(&self.staging, &self.out) {
            // The staging folder now holds the previous results.
            return Ok(Some(self.staging.clone()));
        }
        let old =
            self.staging
                .with_file_name(format!("{}{OLD_TAG}{}", self.hidden, std::process::id()));
        std::fs::rename(&self.out, &old).map_err(w(&self.out))?;
        test_delay();
        if let Err(e) = std::fs::rename(&self.staging, &self.out) {
            // Put the previous results back.
            let _ = std::fs::rename(&old, &self.out);
            return Err(CliError::write(&self.out, e));
        }
        Ok(Some(old))
    }

    /// Moves the command's files from the staging folder into the results folder, the
    /// marker removed first and put in last; removes stale files of this command that the
    /// new run did not write (a figure no longer drawn) where the folder's list says cdock
    /// wrote them, and stray temporary files; updates the list.
    fn move_files_in(&self) -> Result<(), CliError> {
        let marker = &self.files.marker;
        let manifest = read_manifest(&self.out)?;
        let mut listed: BTreeSet<String> = manifest.clone().unwrap_or_default();
        let old_marker = self.out.join(marker);
        if old_marker.is_file() {
            std::fs::remove_file(&old_marker).map_err(|e| CliError::write(&old_marker, e))?;
        }
        let entries = std::fs::read_dir(&self.out).map_err(|e| CliError::write(&self.out, e))?;
        for entry in entries.flatten() {
            let Ok(name) = entry.file_name().into_string() else {
                continue;
            };
            let p = entry.path();
            if name.starts_with(TEMP_PREFIX) && p.is_file() {
                std::fs::remove_file(&p).map_err(|e| CliError::write(&p, e))?;
            }
        }
        let others = self.files.names().filter(|n| *n != marker);
        for name in others {
            let (new, old) = (self.staging.join(name), self.out.join(name));
            if new.is_file() {
                std::fs::rename(&new, &old).map_err(|e| CliError::write(&old, e))?;
                listed.insert(name.clone());
            } else if old.is_file() && self.files.by_cdock(manifest.as_ref(), name) {
                std::fs::remove_file(&old).map_err(|e| CliError::write(&old, e))?;
                listed.remove(name);
            }
        }
        listed.insert(marker.clone());
        write_manifest(&self.out, &listed)?;
        let new = self.staging.join(marker);
        std::fs::rename(&new, &old_marker).map_err(|e| CliError::write(&old_marker, e))?;
        Ok(())
    }
}

impl Drop for NewResults {
    /// A command that did not commit (it failed, or was stopped) removes its staging
    /// folder; the previous results are untouched.
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
        crate::interrupt::keep_on_signal(&self.staging);
    }
}

/// Swaps the folders `a` and `b` in one atomic step; `false` where the OS or the file
/// system cannot (the caller then renames twice).
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> bool {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE).is_ok()
}

#[cfg(not(target_os = "linux"))]
fn exchange(_a: &Path, _b: &Path) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A command killed between the two renames of a swap (where the atomic exchange is
    /// not available) leaves no results folder and the previous results in
    /// `.<name>.cdock-old-<pid>`: the next command puts them back before anything else,
    /// and a failing command removes its own staging folder.
    #[test]
    fn the_next_command_puts_back_results_left_aside_by_a_kill() {
        let tmp = tempfile::tempdir().unwrap();
        let old = tmp.path().join(".out.cdock-old-4242");
        std::fs::create_dir(&old).unwrap();
        std::fs::write(old.join("summary.json"), "{}").unwrap();
        // A staging folder of a dead run, and a folder of another results folder's name
        // that only starts alike.
        std::fs::create_dir(tmp.path().join(".out.cdock-new-77")).unwrap();
        let other = tmp.path().join(".out.cdock-new-1.cdock-new-5");
        std::fs::create_dir(&other).unwrap();
        let out = tmp.path().join("out");
        let files = Files::new(&["summary.json"], "summary.json");
        let new = NewResults::begin(&out, &files).unwrap();
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "{}"
        );
        assert!(!old.exists() && !tmp.path().join(".out.cdock-new-77").exists());
        assert!(other.exists(), "another folder's entry was removed");
        let staging = new.dir().to_path_buf();
        assert!(staging.is_dir());
        // A second command is refused while the first holds the lock.
        let e = NewResults::begin(&out, &files).unwrap_err();
        assert!(matches!(e, CliError::Input(_)), "{e}");
        drop(new);
        assert!(!staging.exists(), "the failing command's staging folder");
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "{}"
        );
        assert!(lock_existing(&out).is_ok(), "the lock is free again");
    }
}
