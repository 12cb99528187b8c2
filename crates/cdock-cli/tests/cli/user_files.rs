//! Issue 24, classes 1 and 2: what the user has is never lost to a name. A results folder
//! name that is not valid UTF-8 is refused (converted, two names became one folder), and a
//! file cdock did not write into a results folder is never deleted or written over (it
//! is not in the folder's list `.cdock-files`).

use crate::common::*;

/// A short per-axis scenario without a `name` key (its folder is named by the stem).
const NAMELESS: &str = "[simulation]\nduration_s = 600.0\n";
/// The same with a name.
const NAMED: &str = "name = \"named\"\n[simulation]\nduration_s = 600.0\n";

/// `cdock ARGS` in `cwd`, the arguments as raw bytes (Unix).
#[cfg(unix)]
fn cdock_raw(args: &[&[u8]], cwd: &Path) -> std::process::Output {
    use std::os::unix::ffi::OsStrExt;
    Command::new(BIN)
        .args(args.iter().map(|a| std::ffi::OsStr::from_bytes(a)))
        .current_dir(cwd)
        .output()
        .unwrap()
}

/// The entries of `dir`, sorted, as raw bytes.
#[cfg(unix)]
fn entries(dir: &Path) -> Vec<Vec<u8>> {
    use std::os::unix::ffi::OsStrExt;
    let mut v: Vec<Vec<u8>> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().as_bytes().to_vec())
        .collect();
    v.sort();
    v
}

/// Output names that are not valid UTF-8 are refused with exit 2, naming the cause,
/// before anything is written: `--out a\xfe` and `--out a\xff` (on main both wrote
/// `a\u{FFFD}`, the second over the first's results with exit 0), the stems of
/// `s\xfe.toml` and `s\xff.toml` without a `name` key (both wrote `results/s\u{FFFD}`), an
/// existing folder `ex\xfe` (ignored on main, `ex\u{FFFD}` made beside it) and a sweep
/// file's stem (refused with or without `--out`, as `check` refuses it: the stem is
/// checked where the file is read). A file with a `name` key runs whatever its stem.
#[cfg(unix)]
#[test]
fn names_that_are_not_utf8_are_refused_not_converted() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), NAMED).unwrap();
    std::fs::create_dir(d.join(b"ex\xfe".as_slice().to_os())).unwrap();
    std::fs::write(
        d.join(b"ex\xfe".as_slice().to_os()).join("mine.txt"),
        "mine",
    )
    .unwrap();
    for stem in [b"s\xfe".as_slice(), b"s\xff"] {
        let mut file = stem.to_vec();
        file.extend_from_slice(b".toml");
        std::fs::write(d.join(file.as_slice().to_os()), NAMELESS).unwrap();
    }
    std::fs::write(
        d.join(b"w\xfe.toml".as_slice().to_os()),
        "[sweep]\nbase = \"a.toml\"\n[[parameter]]\npath = \"simulation.duration_s\"\nvalues = [60.0]\n",
    )
    .unwrap();
    let before = entries(d);

    let refused: [(&[&[u8]], &str); 7] = [
        (&[b"run", b"a.toml", b"--out", b"a\xfe"], "--out"),
        (&[b"run", b"a.toml", b"--out", b"a\xff"], "--out"),
        (&[b"run", b"a.toml", b"--out", b"ex\xfe"], "--out"),
        (&[b"run", b"s\xfe.toml"], "stem"),
        (&[b"run", b"s\xff.toml"], "stem"),
        (&[b"check", b"s\xfe.toml"], "stem"),
        (&[b"sweep", b"w\xfe.toml"], "stem"),
    ];
    for (args, what) in refused {
        let o = cdock_raw(args, d);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("not valid UTF-8"), "{args:?}: {err}");
        assert!(err.contains(what), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(entries(d), before, "{args:?} wrote something");
    }
    assert_eq!(
        std::fs::read_to_string(d.join(b"ex\xfe".as_slice().to_os()).join("mine.txt")).unwrap(),
        "mine"
    );
    // A file whose `name` key names its folder runs, whatever its stem.
    std::fs::write(d.join(b"n\xfe.toml".as_slice().to_os()), NAMED).unwrap();
    let o = cdock_raw(&[b"run", b"n\xfe.toml"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(d.join("results/named/summary.json").is_file());
}

/// Bytes as an `OsStr` path component (Unix).
#[cfg(unix)]
trait ToOs {
    fn to_os(&self) -> &std::ffi::OsStr;
}

#[cfg(unix)]
impl ToOs for [u8] {
    fn to_os(&self) -> &std::ffi::OsStr {
        use std::os::unix::ffi::OsStrExt;
        std::ffi::OsStr::from_bytes(self)
    }
}

/// The names in a results folder's list of what cdock wrote.
fn listed(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join(".cdock-files"))
        .unwrap_or_default()
        .lines()
        .map(str::to_owned)
        .collect()
}

/// A folder of the user's own files (notes, and figures of their own that share names
/// with cdock's) loses none of them: `cdock run --out .` without `--plot` keeps every one
/// (on main it deleted `error.png` and `trajectory.svg`, exit 0); with `--plot`, or
/// `cdock plot` on it, the command is refused with exit 2 naming the file and writes
/// nothing; a folder holding only a user's figure is not replaced whole (on main it was,
/// and the figure was gone). Once the user's figures are moved away, `--plot` draws
/// cdock's, and a later run without `--plot` removes those (they are in the list), still
/// keeping the notes.
#[test]
fn files_cdock_did_not_write_are_never_deleted_or_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), NAMED).unwrap();
    let out = d.join("out");
    std::fs::create_dir(&out).unwrap();
    let mine = [
        ("notes.txt", "my notes"),
        ("error.png", "my error figure"),
        ("trajectory.svg", "my trajectory figure"),
    ];
    for (f, body) in mine {
        std::fs::write(out.join(f), body).unwrap();
    }
    let kept = |what: &str| {
        for (f, body) in mine {
            assert_eq!(
                std::fs::read_to_string(out.join(f)).unwrap_or_default(),
                body,
                "{what}: {f}"
            );
        }
    };
    let scenario = d.join("a.toml");
    let scenario = scenario.to_str().unwrap();

    let o = cdock(&["run", scenario, "--out", "."], &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    kept("run --out .");
    assert!(out.join("summary.json").is_file());
    assert_eq!(
        listed(&out),
        ["scenario.toml", "summary.json", "timeseries.csv"]
    );
    let results = std::fs::read(out.join("summary.json")).unwrap();

    for args in [
        vec!["run", scenario, "--out", ".", "--plot"],
        vec!["plot", "."],
    ] {
        let o = cdock(&args, &out);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("trajectory.svg") && err.contains("cdock did not write"),
            "{args:?}: {err}"
        );
        kept(&format!("{args:?}"));
        assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), results);
        assert!(
            !out.join("trajectory.png").exists(),
            "{args:?} drew a figure"
        );
    }

    // A folder holding only a figure of the user's is not replaced whole.
    let lone = d.join("lone");
    std::fs::create_dir(&lone).unwrap();
    std::fs::write(lone.join("mass.svg"), "my mass figure").unwrap();
    let o = cdock(&["run", "a.toml", "--out", "lone"], d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(lone.join("mass.svg")).unwrap(),
        "my mass figure"
    );
    assert!(lone.join("summary.json").is_file());

    // The user moves their figures away: cdock's are drawn, listed, and removed by a
    // later run that draws none; the notes stay throughout.
    std::fs::remove_file(out.join("error.png")).unwrap();
    std::fs::remove_file(out.join("trajectory.svg")).unwrap();
    let o = cdock(&["run", scenario, "--out", ".", "--plot"], &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.join("error.png").is_file() && out.join("trajectory.svg").is_file());
    assert!(listed(&out).contains(&"error.png".to_owned()));
    let o = cdock(&["plot", "."], &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = cdock(&["run", scenario, "--out", "."], &out);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        !out.join("error.png").exists(),
        "cdock's stale figure stayed"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "my notes"
    );
    assert_eq!(
        listed(&out),
        ["scenario.toml", "summary.json", "timeseries.csv"]
    );
}

/// Issue 24 (class 10): `--out afile/sub` where `afile` is a regular file is a bad
/// argument (exit 2, saying which part is a file), not a failed write (on main: exit 1,
/// "cannot write afile: File exists (os error 17)"); nothing is written.
#[test]
fn an_out_path_through_a_file_is_a_bad_argument() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("a.toml"), NAMED).unwrap();
    std::fs::write(d.join("afile"), "mine").unwrap();
    for out in ["afile/sub", "afile/sub/deeper"] {
        let o = cdock(&["run", "a.toml", "--out", out], d);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{out}: {err}");
        assert!(
            err.contains("afile is a file, not a folder"),
            "{out}: {err}"
        );
    }
    assert_eq!(std::fs::read_to_string(d.join("afile")).unwrap(), "mine");
    let mut left: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["a.toml", "afile"]);
}
