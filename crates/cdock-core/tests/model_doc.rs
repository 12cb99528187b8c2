//! The model in the repository: `docs/model.md` and what cites it.
//!
//! The code, the docs, the tests and the scenario files cite the model's sections by
//! number. This test scans every text source of the repository (`crates/`, `python/`,
//! `docs/`, `tests/`, `scenarios/`, `examples/`, `scripts/`, `benches/`, `.ci/` and the
//! top-level README, ARCHITECTURE and manifests; never `target/`, virtual environments or
//! binary files) and fails when
//! - a citation names a section that `docs/model.md` has no heading for. The forms read are
//!   the document's path followed by `section N`, `sections N-M`, `sections N and M`,
//!   `sections N, M, ...`, `section N.M`, `§N` or a bare number, also where a comment
//!   wraps the citation over a line break (`//!`, `///`, `//`, `#`, `*`, `>` continue it);
//!   a range `N-M` of whole sections names every section in it;
//! - anything still cites the model notes file that was never in the repository (its
//!   upper-case name with `.md`, or the short form of that name followed by a section
//!   number);
//! - a code path `path::item` that `docs/model.md` gives for an equation or as evidence
//!   does not exist: the file, and the item declared in it (`fn`, `const`, `struct`,
//!   `enum`, `trait`, `type`, `mod`, `static`, `def`, `class`).
//!
//! The parser is checked on fixed strings first, a citation of a section that does not
//! exist among them, so that the scan can fail.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The model's path as the citations spell it.
const DOC: &str = "docs/model.md";

/// Directories of the repository whose text files are scanned.
const ROOTS: [&str; 9] = [
    "crates",
    "python",
    "docs",
    "tests",
    "scenarios",
    "examples",
    "scripts",
    "benches",
    ".ci",
];

/// Top-level files that are scanned.
const ROOT_FILES: [&str; 4] = [
    "README.md",
    "ARCHITECTURE.md",
    "Cargo.toml",
    "pyproject.toml",
];

/// Directories never scanned: build output, environments, caches, run results.
const SKIP_DIRS: [&str; 10] = [
    "target",
    ".git",
    ".venv",
    "venv",
    "__pycache__",
    "node_modules",
    ".mypy_cache",
    ".pytest_cache",
    ".ruff_cache",
    "results",
];

/// How far after the document's name a citation's numbers may run, in characters.
const WINDOW: usize = 240;

/// The repository root.
fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The old notes file's name, built here so that this file does not cite it.
fn old_name() -> String {
    ["MODEL", ".md"].concat()
}

/// One citation: its 1-based line and the sections it names (`"9"`, `"10.4"`).
#[derive(Debug, Clone, PartialEq)]
struct Citation {
    line: usize,
    sections: Vec<String>,
}

/// The text after a citation's document name, up to [`WINDOW`] characters, with the
/// line breaks of a wrapped comment or paragraph joined into single spaces (the comment
/// markers of the next line dropped); it ends at a blank line.
fn joined_window(rest: &str) -> String {
    let mut out = String::new();
    let mut chars = rest.chars().peekable();
    while let Some(c) = chars.next() {
        if out.chars().count() >= WINDOW {
            break;
        }
        if c != '\n' {
            out.push(c);
            continue;
        }
        let mut line: String = chars.clone().take_while(|&c| c != '\n').collect();
        let trimmed = line.trim_start();
        if trimmed.is_empty() {
            break; // a blank line ends the paragraph
        }
        let mut skip = line.len() - trimmed.len();
        for marker in ["//!", "///", "//", "#", "*", ">"] {
            if trimmed.starts_with(marker) {
                skip += marker.len();
                break;
            }
        }
        line = line.chars().skip(skip).collect();
        let kept = line.trim_start().len();
        let drop = line.len() - kept;
        for _ in 0..(skip + drop) {
            chars.next();
        }
        out.push(' ');
    }
    out
}

/// A section number at the start of `s` (`9`, `10.4`; a trailing `.` is not part of it)
/// and the rest.
fn number(s: &str) -> Option<(String, &str)> {
    let digits = |t: &str| t.bytes().take_while(u8::is_ascii_digit).count();
    let n = digits(s);
    if n == 0 {
        return None;
    }
    let mut end = n;
    while s[end..].starts_with('.') && digits(&s[end + 1..]) > 0 {
        end += 1 + digits(&s[end + 1..]);
    }
    Some((s[..end].to_owned(), &s[end..]))
}

/// `s` without a leading `§` and the spaces after it.
fn strip_mark(s: &str) -> &str {
    s.strip_prefix('§').map_or(s, str::trim_start)
}

/// The sections of `lo`-`hi`: every section between two whole sections of the same
/// parent (`1-9`, `10.1-10.3`), else the two ends.
fn range(lo: &str, hi: &str) -> Vec<String> {
    fn split(s: &str) -> (&str, &str) {
        s.rsplit_once('.').unwrap_or(("", s))
    }
    let ((p_lo, l_lo), (p_hi, l_hi)) = (split(lo), split(hi));
    match (l_lo.parse::<u32>(), l_hi.parse::<u32>()) {
        (Ok(a), Ok(b)) if p_lo == p_hi && a <= b && b - a <= 100 => (a..=b)
            .map(|k| {
                if p_lo.is_empty() {
                    k.to_string()
                } else {
                    format!("{p_lo}.{k}")
                }
            })
            .collect(),
        _ => vec![lo.to_owned(), hi.to_owned()],
    }
}

/// The sections a citation names, from the text right after the document's name.
fn sections_after(window: &str) -> Vec<String> {
    // Close what the name sits in: code spans, emphasis, quotes, a Markdown link.
    let mut s = window;
    loop {
        if let Some(t) = s.strip_prefix("](") {
            s = t.find(')').map_or("", |k| &t[k + 1..]);
        } else if let Some(t) = s.strip_prefix(['`', '*', '_', '"', ')', ']']) {
            s = t;
        } else if let Some(t) = s.strip_prefix('#') {
            s = t.find(char::is_whitespace).map_or("", |k| &t[k..]);
        } else {
            break;
        }
    }
    let s = s.trim_start();
    let s = if let Some(t) = s
        .strip_prefix("sections")
        .or_else(|| s.strip_prefix("Sections"))
        .or_else(|| s.strip_prefix("section"))
        .or_else(|| s.strip_prefix("Section"))
    {
        if !t.starts_with(char::is_whitespace) {
            return Vec::new();
        }
        t.trim_start()
    } else {
        s
    };
    let mut s = strip_mark(s.strip_prefix('§').unwrap_or(s));
    let mut found = Vec::new();
    while let Some((first, rest)) = number(s) {
        let after = rest.trim_start();
        let dash = after
            .strip_prefix('-')
            .or_else(|| after.strip_prefix('–'))
            .or_else(|| after.strip_prefix("to "));
        let mut rest = rest;
        match dash.and_then(|t| number(strip_mark(t.trim_start()))) {
            Some((last, tail)) => {
                found.extend(range(&first, &last));
                rest = tail;
            }
            None => found.push(first),
        }
        let next = [", and ", ", ", " and ", " or ", "/"]
            .iter()
            .find_map(|sep| rest.strip_prefix(sep))
            .map(|t| strip_mark(t.trim_start()));
        match next {
            Some(t) if t.starts_with(|c: char| c.is_ascii_digit()) => s = t,
            _ => break,
        }
    }
    found
}

/// Every citation of the model in `text`.
fn citations(text: &str) -> Vec<Citation> {
    text.match_indices(DOC)
        .map(|(at, _)| Citation {
            line: text[..at].matches('\n').count() + 1,
            sections: sections_after(&joined_window(&text[at + DOC.len()..])),
        })
        .filter(|c| !c.sections.is_empty())
        .collect()
}

/// The section numbers of `doc`'s headings (`## 9. The ...` gives `9`, `### 10.4 The ...`
/// gives `10.4`).
fn headings(doc: &str) -> BTreeSet<String> {
    doc.lines()
        .filter_map(|line| {
            let t = line.trim_start_matches('#');
            if t.len() == line.len() || !t.starts_with(' ') {
                return None;
            }
            let (n, rest) = number(t.trim_start())?;
            let rest = rest.strip_prefix('.').unwrap_or(rest);
            rest.starts_with(' ').then_some(n)
        })
        .collect()
}

/// The citations of `text` (a file named `name`) that name a section `sections` lacks, as
/// messages.
fn missing(name: &str, text: &str, sections: &BTreeSet<String>) -> Vec<String> {
    citations(text)
        .into_iter()
        .flat_map(|c| {
            c.sections
                .into_iter()
                .filter(|s| !sections.contains(s))
                .map(move |s| {
                    format!(
                        "{name}:{}: cites {DOC} section {s}, which has no such heading",
                        c.line
                    )
                })
        })
        .collect()
}

/// The 1-based lines of `text` that cite the old notes file, by name or short form.
fn stale_lines(text: &str) -> Vec<usize> {
    let old = old_name();
    let short = old.trim_end_matches(".md");
    text.lines()
        .enumerate()
        .filter(|(_, line)| {
            line.contains(&old)
                || line.match_indices(short).any(|(at, _)| {
                    let rest = &line[at + short.len()..];
                    rest.strip_prefix(' ')
                        .is_some_and(|t| t.starts_with(|c: char| c.is_ascii_digit()))
                })
        })
        .map(|(k, _)| k + 1)
        .collect()
}

/// Every text file under the scanned roots, sorted, as (path relative to the repository,
/// contents). Files that are not UTF-8 or hold a NUL byte are binary and skipped.
fn sources() -> Vec<(String, String)> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if path.is_dir() {
                if !SKIP_DIRS.contains(&name.as_ref()) && !name.ends_with(".egg-info") {
                    walk(&path, out);
                }
            } else {
                out.push(path);
            }
        }
    }
    let root = repo();
    let mut paths = Vec::new();
    for dir in ROOTS {
        walk(&root.join(dir), &mut paths);
    }
    paths.extend(ROOT_FILES.iter().map(|f| root.join(f)));
    paths.sort();
    paths
        .into_iter()
        .filter_map(|p| {
            let bytes = std::fs::read(&p).ok()?;
            let text = String::from_utf8(bytes).ok()?;
            if text.contains('\0') {
                return None;
            }
            let rel = p.strip_prefix(&root).unwrap_or(&p).to_string_lossy();
            Some((rel.replace('\\', "/"), text))
        })
        .collect()
}

/// The model document's text.
fn model_doc() -> String {
    std::fs::read_to_string(repo().join(DOC)).expect("docs/model.md exists")
}

/// Whether `text` declares `name` (`fn name`, `const name`, ...) as a whole word.
fn declares(text: &str, name: &str) -> bool {
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    [
        "fn", "const", "struct", "enum", "trait", "type", "mod", "static", "def", "class",
    ]
    .iter()
    .any(|kw| {
        let needle = format!("{kw} {name}");
        text.match_indices(&needle).any(|(at, _)| {
            let before = text[..at].chars().next_back();
            let after = text[at + needle.len()..].chars().next();
            !before.is_some_and(ident) && !after.is_some_and(ident)
        })
    })
}

/// Whether `name` occurs in `text` as a whole word.
fn mentions(text: &str, name: &str) -> bool {
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    text.match_indices(name).any(|(at, _)| {
        let before = text[..at].chars().next_back();
        let after = text[at + name.len()..].chars().next();
        !before.is_some_and(ident) && !after.is_some_and(ident)
    })
}

/// The code references of `doc`: code spans that start with a repository directory and
/// hold no space, split at `::` into the path and the names after it.
fn code_references(doc: &str) -> Vec<(String, Vec<String>)> {
    const DIRS: [&str; 8] = [
        "crates/",
        "tests/",
        "python/",
        "scripts/",
        "scenarios/",
        "benches/",
        "examples/",
        "docs/",
    ];
    doc.split('`')
        .skip(1)
        .step_by(2)
        .filter(|span| DIRS.iter().any(|d| span.starts_with(d)) && !span.contains(' '))
        .map(|span| {
            let mut parts = span.split("::");
            let path = parts.next().unwrap_or_default().to_owned();
            (path, parts.map(str::to_owned).collect())
        })
        .collect()
}

#[test]
fn the_parser_reads_every_citation_form_and_reports_a_missing_section() {
    let doc = concat!("docs/model", ".md");
    let sections = headings(
        "# Title\n## 1. One\n### 1.1 One one\n## 2. Two\n## 3. Three\n### 10.4 Search\n## Notation\n#### 11 Eleven\n",
    );
    let want: BTreeSet<String> = ["1", "1.1", "2", "3", "10.4", "11"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    assert_eq!(sections, want);

    let cases: [(String, &[&str]); 12] = [
        (format!("see {doc} section 2."), &["2"]),
        (format!("({doc} sections 1-3, 11)"), &["1", "2", "3", "11"]),
        (format!("{doc} sections 1 and 3"), &["1", "3"]),
        (format!("{doc} section 10.4: the search"), &["10.4"]),
        (format!("| {doc} §1-2, §11 | x |"), &["1", "2", "11"]),
        (
            format!("//! How it moves ({doc} sections 1, 2,\n//! 3, and 11).\n"),
            &["1", "2", "3", "11"],
        ),
        (format!("/// the gun ({doc}\n    /// section 3)"), &["3"]),
        (format!("# TOML ({doc} section\n# 2)"), &["2"]),
        (format!("[{doc}]({doc}) section 1"), &["1", "1"]),
        (format!("{doc} section 1, last item; section 99"), &["1"]),
        (format!("{doc}'s corrections, and section 99"), &[]),
        (format!("{doc} section 2\n\nsection 99"), &["2"]),
    ];
    for (text, expected) in &cases {
        let got: Vec<String> = citations(text)
            .into_iter()
            .flat_map(|c| c.sections)
            .collect();
        assert_eq!(got, *expected, "{text:?}");
        assert!(missing("t", text, &sections).is_empty(), "{text:?}");
    }

    // A citation of a section that does not exist is reported, with its line, also when
    // the comment wraps it.
    let wrong = format!("fn f() {{}}\n/// As in {doc} sections 2 and\n/// 12.\n");
    let reported = missing("src/x.rs", &wrong, &sections);
    assert_eq!(
        reported,
        [format!(
            "src/x.rs:2: cites {doc} section 12, which has no such heading"
        )]
    );
    let wrong = format!("{doc} §10.5");
    assert_eq!(missing("a.md", &wrong, &sections).len(), 1);

    // The old file's name, and its short form with a section number.
    let old = old_name();
    let short = old.trim_end_matches(".md");
    let text = format!("ok\nsee {old} section 3\n| {short} 9 | x |\n{short}S are fine\n");
    assert_eq!(stale_lines(&text), [2, 3]);

    // Code references: a span that starts with a directory and has no space, split at `::`.
    let refs = code_references(&format!(
        "`crates/x.rs::Mee::to_cartesian`, `{doc} section 9`, `tests/y.py`, `a.b = 1`"
    ));
    assert_eq!(
        refs,
        [
            (
                "crates/x.rs".to_owned(),
                vec!["Mee".to_owned(), "to_cartesian".to_owned()]
            ),
            ("tests/y.py".to_owned(), vec![])
        ]
    );
    let code =
        "impl Mee {\n    pub fn to_cartesian(&self) {}\n    fn aux_with() {}\n}\ndef test_x():";
    assert!(declares(code, "to_cartesian") && declares(code, "test_x"));
    assert!(!declares(code, "aux") && !declares(code, "Mee") && mentions(code, "Mee"));
}

#[test]
fn every_cited_section_exists() {
    let sections = headings(&model_doc());
    for n in 1..=16 {
        assert!(
            sections.contains(&n.to_string()),
            "{DOC} has no section {n}: {sections:?}"
        );
    }
    let mut failures = Vec::new();
    let mut count = 0;
    for (name, text) in sources() {
        count += citations(&text).len();
        failures.extend(missing(&name, &text, &sections));
    }
    assert!(
        failures.is_empty(),
        "citations of sections {DOC} does not have:\n{}",
        failures.join("\n")
    );
    // The scan reached the code's citations (some 180 of them), so an empty scan fails.
    assert!(count > 100, "only {count} citations of {DOC} found");
}

#[test]
fn nothing_cites_the_absent_notes_file() {
    let failures: Vec<String> = sources()
        .iter()
        .flat_map(|(name, text)| {
            stale_lines(text)
                .into_iter()
                .map(move |line| format!("{name}:{line}"))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "these lines cite {}, which is not in the repository: cite {DOC} instead\n{}",
        old_name(),
        failures.join("\n")
    );
}

#[test]
fn every_code_path_and_name_of_the_model_exists() {
    let doc = model_doc();
    let references = code_references(&doc);
    assert!(references.len() > 100, "{} references", references.len());
    let root = repo();
    let mut failures = Vec::new();
    for (path, names) in &references {
        let file = root.join(path);
        if names.is_empty() {
            if !file.exists() {
                failures.push(format!("{path} does not exist"));
            }
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&file) else {
            failures.push(format!("{path} does not exist"));
            continue;
        };
        let Some((last, outer)) = names.split_last() else {
            continue;
        };
        for name in outer {
            if !mentions(&text, name) {
                failures.push(format!("{path}: no {name}"));
            }
        }
        if !declares(&text, last) {
            failures.push(format!("{path}: declares no {last}"));
        }
    }
    assert!(
        failures.is_empty(),
        "{DOC} names code that does not exist:\n{}",
        failures.join("\n")
    );
}
