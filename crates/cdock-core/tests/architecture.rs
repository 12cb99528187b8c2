//! The import direction of cdock-core, checked on its source text, at every level of the
//! module tree.
//!
//! The scanner reads every `src/**.rs` file as one module (`src/orbit/mee.rs` is
//! `orbit::mee`, `src/orbit/mod.rs` is `orbit`, `src/param/strict.rs` is
//! `param::strict`) and collects what each names of the crate:
//! - every path of its `use` declarations, grouped ones leaf by leaf
//!   (`use crate::{Error, math::sqrt};` names `crate::Error` and `crate::math::sqrt`);
//! - the paths in code that start with `crate::`, `$crate::` (macros), `super::` or
//!   `self::` (`crate::param::Settings::validate(..)`, `super::problem::Var::Gun`).
//!
//! Each path is resolved to the module it names: segments that are modules are followed,
//! and a name a module binds with `use` (a re-export such as `pub use error::Error` in
//! `lib.rs` or `pub use active_set::ActiveSetAllocator` in `allocation/mod.rs`, or a
//! private `use` its submodules may reach through `super::`) is followed to the module it
//! binds; the first name that is neither is an item of the module reached. A path through
//! a re-export depends on both the module it is written through and the one the name
//! comes from. At the crate root, a name after `crate::` that is no module nor a name
//! `lib.rs` binds fails the test as unresolved.
//!
//! A reference from module `F` to module `W` is an edge between the two children of
//! their deepest common ancestor that hold them: `allocation::search` naming
//! `allocation::bound::Cut` is the edge `search -> bound` among the modules of
//! `allocation`; naming `crate::coulomb` it is `allocation -> coulomb` among the
//! top-level modules. A module naming its own ancestor or descendant adds no edge (a
//! parent declares its children, and children use their parent's shared items).
//!
//! What it does not count, by decision:
//! - comments and doc comments (line, block, `///`, `//!`): a doc link
//!   `[crate::sim::Foo]` is documentation, not an import;
//! - string and character literals;
//! - items under `#[cfg(test)]` (the crate's own unit-test modules): they are compiled
//!   only for `cargo test` and may use any module (a test of `sim` may build the `demo`
//!   scenario), so they are not part of the library's import graph;
//! - the references of `lib.rs`, the crate root, which declares every module (its `use`
//!   bindings are read, to resolve `crate::Error`);
//! - paths that start with a plain name (`nalgebra::Vector3`, or `search::run` after
//!   `use super::search;`, whose `use` line is the reference).
//!
//! The crate has no inline (non-test) `mod name { ... }` blocks; the test fails if one
//! appears, since the scanner reads one module per file.
//!
//! Rules:
//! 1. a physics module imports none of control, allocation, sim, scenario, error;
//! 2. `check` imports no module of the crate;
//! 3. no cycle between top-level modules, nor between the children of any module
//!    (the files of `allocation/`, of `sim/`, of `sim/engine/`, ...); a cycle is printed
//!    with the reference behind each of its edges.
//!
//! `onboard` and `demo` sit above the physics (they may import control and allocation).

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt::Write as _;
use std::path::Path;

/// The physics modules (rule 1).
const PHYSICS: [&str; 11] = [
    "orbit",
    "perturbation",
    "coulomb",
    "thruster",
    "staging",
    "integrate",
    "charging",
    "check",
    "param",
    "math",
    "constants",
];

/// What a physics module must not import.
const ABOVE_PHYSICS: [&str; 6] = [
    "control",
    "allocation",
    "sim",
    "scenario",
    "results",
    "error",
];

/// A module's path from the crate root (`[]` is the root, `[allocation, search]` is
/// `allocation::search`).
type ModPath = Vec<String>;

/// One path of the crate named in a source file.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Reference {
    /// The module of the file that names it.
    from: ModPath,
    /// File, relative to `src/`.
    file: String,
    /// 1-based line.
    line: usize,
    /// The path as written, e.g. `crate::sim::Foo` or `super::bound::Cut`.
    text: String,
    /// The path from the crate root (`super::` and `self::` resolved).
    path: Vec<String>,
}

/// What a name a module binds with `use` stands for.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Binding {
    /// A path of the crate, from its root.
    Crate(Vec<String>),
    /// Something outside the crate (`nalgebra::Vector3`).
    External,
}

/// The source text with comments, string and char literals replaced by spaces (newlines
/// kept, so line numbers stay right).
fn strip_comments_and_literals(src: &str) -> String {
    let chars: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let blank = |c: char| if c == '\n' { '\n' } else { ' ' };
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            // Block comments nest in Rust.
            let mut depth = 0usize;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
        } else if c == 'r' && (next == Some('"') || next == Some('#')) && !ident_before(&chars, i) {
            // Raw string r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while chars.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if chars.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            loop {
                match chars.get(j) {
                    None => break,
                    Some('"') if (1..=hashes).all(|k| chars.get(j + k) == Some(&'#')) => {
                        j += 1 + hashes;
                        break;
                    }
                    Some(_) => j += 1,
                }
            }
            for &ch in &chars[i..j.min(chars.len())] {
                out.push(blank(ch));
            }
            i = j;
        } else if c == '"' {
            out.push(' ');
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < chars.len() {
                    out.push(blank(chars[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c == '\'' {
            // A char literal ('x', '\n', '\u{..}') or a lifetime ('a): only the former is
            // blanked.
            let end = if next == Some('\\') {
                (i + 2..chars.len()).find(|&j| chars[j] == '\'')
            } else if chars.get(i + 2) == Some(&'\'') {
                Some(i + 2)
            } else {
                None
            };
            match end {
                Some(e) => {
                    for _ in i..=e {
                        out.push(' ');
                    }
                    i = e + 1;
                }
                None => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

fn ident_before(chars: &[char], i: usize) -> bool {
    i > 0 && is_ident(chars[i - 1])
}

/// Blanks every item compiled for tests only (under `#[cfg(test)]` or
/// `#[cfg(all(test, ...))]`: a `mod name { ... }` block, or an item up to its `;` or its
/// braced body) in stripped text.
fn strip_cfg_test(code: &str) -> String {
    let mut chars: Vec<char> = code.chars().collect();
    let pattern: Vec<char> = "#[cfg(".chars().collect();
    let mut i = 0;
    while i + pattern.len() <= chars.len() {
        if chars[i..i + pattern.len()] != pattern[..] {
            i += 1;
            continue;
        }
        // The attribute, to its closing `]`, without spaces.
        let close = (i..chars.len())
            .find(|&k| chars[k] == ']')
            .unwrap_or(chars.len());
        let attribute: String = chars[i..close]
            .iter()
            .filter(|c| !c.is_whitespace())
            .collect();
        if attribute != "#[cfg(test)" && !attribute.starts_with("#[cfg(all(test,") {
            i += 1;
            continue;
        }
        // The item ends at the first `;` at brace depth 0, or at the `}` closing its
        // first brace.
        let mut j = close + 1;
        let mut depth = 0usize;
        while j < chars.len() {
            match chars[j] {
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        break;
                    }
                }
                ';' if depth == 0 => break,
                _ => {}
            }
            j += 1;
        }
        let len = chars.len();
        for ch in chars.iter_mut().take((j + 1).min(len)).skip(i) {
            if *ch != '\n' {
                *ch = ' ';
            }
        }
        i = j + 1;
    }
    chars.into_iter().collect()
}

/// Module path of a file relative to `src/` (`orbit/mee.rs` -> `[orbit, mee]`,
/// `orbit/mod.rs` -> `[orbit]`, `lib.rs` -> `[]`).
fn module_path(file: &str) -> ModPath {
    if file == "lib.rs" {
        return Vec::new();
    }
    let mut parts: Vec<String> = file
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_owned)
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// A token of a `use` declaration, with the index of its first character.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Token {
    Ident(String),
    /// `::`
    Sep,
    Open,
    Close,
    Comma,
    Star,
}

fn tokens(chars: &[char], start: usize, end: usize) -> Vec<(Token, usize)> {
    let mut out = Vec::new();
    let mut i = start;
    while i < end {
        let c = chars[i];
        if c == ':' && chars.get(i + 1) == Some(&':') {
            out.push((Token::Sep, i));
            i += 2;
            continue;
        }
        let simple = match c {
            '{' => Some(Token::Open),
            '}' => Some(Token::Close),
            ',' => Some(Token::Comma),
            '*' => Some(Token::Star),
            _ => None,
        };
        if let Some(t) = simple {
            out.push((t, i));
            i += 1;
        } else if is_ident(c) || c == '$' {
            let begin = i;
            i += 1;
            while i < end && is_ident(chars[i]) {
                i += 1;
            }
            let word: String = chars[begin..i].iter().collect();
            out.push((
                Token::Ident(word.trim_start_matches("r#").to_owned()),
                begin,
            ));
        } else {
            i += 1;
        }
    }
    out
}

/// A leaf of a `use` tree: its full path as written, the name it binds (`None` for a
/// glob or `as _`) and where its last segment starts.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Leaf {
    path: Vec<String>,
    name: Option<String>,
    at: usize,
}

/// Parses one use tree from `toks[*i..]` under `prefix` into its leaves. A leading `::`
/// (an external crate) is the empty segment.
fn parse_tree(toks: &[(Token, usize)], i: &mut usize, prefix: &[String], out: &mut Vec<Leaf>) {
    let mut path = prefix.to_vec();
    loop {
        match toks.get(*i) {
            Some((Token::Sep, _)) => {
                if path.is_empty() {
                    path.push(String::new());
                }
                *i += 1;
            }
            Some((Token::Open, _)) => {
                *i += 1;
                loop {
                    match toks.get(*i) {
                        None => return,
                        Some((Token::Close, _)) => {
                            *i += 1;
                            return;
                        }
                        Some((Token::Comma, _)) => *i += 1,
                        Some(_) => {
                            let before = *i;
                            parse_tree(toks, i, &path, out);
                            if *i == before {
                                *i += 1;
                            }
                        }
                    }
                }
            }
            Some((Token::Star, at)) => {
                *i += 1;
                out.push(Leaf {
                    path,
                    name: None,
                    at: *at,
                });
                return;
            }
            Some((Token::Ident(word), at)) => {
                *i += 1;
                path.push(word.clone());
                if matches!(toks.get(*i), Some((Token::Sep, _))) {
                    continue;
                }
                let mut name = Some(word.clone());
                if matches!(toks.get(*i), Some((Token::Ident(w), _)) if w == "as") {
                    name = match toks.get(*i + 1) {
                        Some((Token::Ident(alias), _)) if alias != "_" => Some(alias.clone()),
                        _ => None,
                    };
                    *i += 2;
                }
                if word == "self" {
                    path.pop();
                    if name.as_deref() == Some("self") {
                        name = path.last().cloned();
                    }
                }
                out.push(Leaf {
                    path,
                    name,
                    at: *at,
                });
                return;
            }
            _ => return,
        }
    }
}

/// The `use` declarations of stripped code: their leaves, and the code with every `use`
/// declaration blanked (newlines kept).
fn use_declarations(code: &str) -> (Vec<Leaf>, String) {
    let mut chars: Vec<char> = code.chars().collect();
    let mut leaves = Vec::new();
    let mut i = 0;
    while i + 3 < chars.len() {
        let is_use = chars[i..i + 3] == ['u', 's', 'e']
            && !ident_before(&chars, i)
            && chars
                .get(i + 3)
                .is_some_and(|c| c.is_whitespace() || *c == '{' || *c == ':');
        if !is_use {
            i += 1;
            continue;
        }
        let end = (i..chars.len())
            .find(|&k| chars[k] == ';')
            .unwrap_or(chars.len());
        let toks = tokens(&chars, i + 3, end);
        let mut k = 0;
        parse_tree(&toks, &mut k, &[], &mut leaves);
        for ch in chars.iter_mut().take(end).skip(i) {
            if *ch != '\n' {
                *ch = ' ';
            }
        }
        i = end;
    }
    (leaves, chars.into_iter().collect())
}

/// The paths in code that start with `crate::`, `$crate::`, `super::` or `self::`: their
/// segments and where they start.
fn code_paths(code: &str) -> Vec<(Vec<String>, usize)> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts_word = i == 0 || !(is_ident(chars[i - 1]) || chars[i - 1] == ':');
        let head = ["$crate::", "crate::", "super::", "self::"]
            .into_iter()
            .find(|h| {
                let n = h.chars().count();
                chars
                    .get(i..i + n)
                    .is_some_and(|s| s.iter().copied().eq(h.chars()))
            });
        let Some(head) = head.filter(|_| starts_word) else {
            i += 1;
            continue;
        };
        let start = i;
        let mut segs = vec![head.trim_end_matches("::").to_owned()];
        i += head.chars().count();
        loop {
            while i < chars.len() && chars[i].is_whitespace() {
                i += 1;
            }
            let begin = i;
            while i < chars.len() && is_ident(chars[i]) {
                i += 1;
            }
            if begin == i {
                break;
            }
            segs.push(chars[begin..i].iter().collect());
            if chars.get(i) == Some(&':') && chars.get(i + 1) == Some(&':') {
                i += 2;
            } else {
                break;
            }
        }
        out.push((segs, start));
    }
    out
}

/// Non-test inline module blocks (`mod name {`) of stripped code: their names.
fn inline_modules(code: &str) -> Vec<String> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    for i in 0..chars.len().saturating_sub(4) {
        if chars[i..i + 3] == ['m', 'o', 'd']
            && !ident_before(&chars, i)
            && chars[i + 3].is_whitespace()
        {
            let mut j = i + 3;
            while j < chars.len() && chars[j].is_whitespace() {
                j += 1;
            }
            let begin = j;
            while j < chars.len() && is_ident(chars[j]) {
                j += 1;
            }
            while j < chars.len() && chars[j].is_whitespace() {
                j += 1;
            }
            if chars.get(j) == Some(&'{') && j > begin {
                out.push(chars[begin..j].iter().collect::<String>().trim().to_owned());
            }
        }
    }
    out
}

/// The crate as the scanner sees it: its modules, what each binds with `use`, and every
/// reference.
struct Scan {
    modules: BTreeSet<ModPath>,
    bindings: BTreeMap<ModPath, BTreeMap<String, Binding>>,
    references: Vec<Reference>,
    /// Problems found while reading (inline modules).
    errors: Vec<String>,
}

/// `segs` (a path as written in module `module`) from the crate root; `None` for a path
/// outside the crate.
fn absolute(module: &ModPath, segs: &[String], modules: &BTreeSet<ModPath>) -> Option<Vec<String>> {
    let first = segs.first()?;
    match first.as_str() {
        "crate" | "$crate" => Some(segs[1..].to_vec()),
        "super" => {
            let ups = segs.iter().take_while(|s| *s == "super").count();
            let keep = module.len().checked_sub(ups)?;
            Some(module[..keep].iter().chain(&segs[ups..]).cloned().collect())
        }
        "self" => Some(module.iter().chain(&segs[1..]).cloned().collect()),
        "" => None,
        name => {
            let mut child = module.clone();
            child.push(name.to_owned());
            modules
                .contains(&child)
                .then(|| module.iter().chain(segs).cloned().collect())
        }
    }
}

impl Scan {
    fn new(files: &[(String, String)]) -> Self {
        let modules: BTreeSet<ModPath> = files.iter().map(|(f, _)| module_path(f)).collect();
        let mut bindings: BTreeMap<ModPath, BTreeMap<String, Binding>> = BTreeMap::new();
        let mut references = Vec::new();
        let mut errors = Vec::new();
        for (file, text) in files {
            let module = module_path(file);
            let code = strip_cfg_test(&strip_comments_and_literals(text));
            for name in inline_modules(&code) {
                errors.push(format!(
                    "src/{file}: inline module `{name}` outside tests: the scanner reads one \
                     module per file (move it to its own file)"
                ));
            }
            let chars: Vec<char> = code.chars().collect();
            let line_of = |i: usize| {
                chars[..i.min(chars.len())]
                    .iter()
                    .filter(|&&c| c == '\n')
                    .count()
                    + 1
            };
            let (leaves, rest) = use_declarations(&code);
            let mut found: Vec<(Vec<String>, usize)> = Vec::new();
            for leaf in &leaves {
                let target = absolute(&module, &leaf.path, &modules);
                if let Some(name) = &leaf.name {
                    bindings.entry(module.clone()).or_default().insert(
                        name.clone(),
                        target.clone().map_or(Binding::External, Binding::Crate),
                    );
                }
                found.push((leaf.path.clone(), leaf.at));
            }
            found.extend(code_paths(&rest));
            if module.is_empty() {
                // lib.rs declares every module: its bindings count, not its references.
                continue;
            }
            for (segs, at) in found {
                let Some(path) = absolute(&module, &segs, &modules) else {
                    continue;
                };
                references.push(Reference {
                    from: module.clone(),
                    file: file.clone(),
                    line: line_of(at),
                    text: segs.join("::"),
                    path,
                });
            }
        }
        Self {
            modules,
            bindings,
            references,
            errors,
        }
    }

    /// The modules a path from the crate root names: every module it passes through or
    /// reaches through a binding, the last one being where its item lives; and the first
    /// name after `crate::` if it is no module nor a name the root binds.
    fn resolve(&self, path: &[String]) -> (Vec<ModPath>, Option<String>) {
        let mut named = Vec::new();
        let mut path = path.to_vec();
        let mut cur: ModPath = Vec::new();
        let mut i = 0;
        let mut jumps = 0;
        while i < path.len() {
            let s = &path[i];
            let mut next = cur.clone();
            next.push(s.clone());
            if self.modules.contains(&next) {
                named.push(next.clone());
                cur = next;
                i += 1;
                continue;
            }
            match self.bindings.get(&cur).and_then(|b| b.get(s)) {
                Some(Binding::Crate(target)) if jumps < 16 => {
                    jumps += 1;
                    path = target.iter().chain(&path[i + 1..]).cloned().collect();
                    cur = Vec::new();
                    i = 0;
                }
                Some(_) => break,
                None => {
                    if cur.is_empty() {
                        return (named, Some(s.clone()));
                    }
                    break;
                }
            }
        }
        (named, None)
    }
}

/// The edges between the children of each module, with the first reference of each edge
/// as its witness: parent -> (child -> (child -> reference)).
type Graphs<'a> = BTreeMap<ModPath, BTreeMap<String, BTreeMap<String, &'a Reference>>>;

/// The sibling edges of every reference (module docs).
fn graphs(scan: &Scan) -> Graphs<'_> {
    let mut graphs: Graphs<'_> = BTreeMap::new();
    for r in &scan.references {
        for w in scan.resolve(&r.path).0 {
            let depth = r.from.iter().zip(&w).take_while(|(a, b)| a == b).count();
            if r.from.len() > depth && w.len() > depth {
                graphs
                    .entry(r.from[..depth].to_vec())
                    .or_default()
                    .entry(r.from[depth].clone())
                    .or_default()
                    .entry(w[depth].clone())
                    .or_insert(r);
            }
        }
    }
    graphs
}

/// The violations of the three rules in `files` (path relative to `src/`, text), one
/// message per line; a cycle prints the reference behind each of its edges.
fn check_sources(files: &[(String, String)]) -> Vec<String> {
    let scan = Scan::new(files);
    let mut errors = scan.errors.clone();
    for r in &scan.references {
        let at = format!("src/{}:{}: `{}`", r.file, r.line, r.text);
        let (named, unresolved) = scan.resolve(&r.path);
        if let Some(name) = unresolved {
            errors.push(format!("{at}: `{name}` is no module nor root re-export"));
            continue;
        }
        let from = &r.from[0];
        let tops: BTreeSet<&String> = named.iter().map(|w| &w[0]).collect();
        for to in tops.into_iter().filter(|t| *t != from) {
            if from == "check" {
                errors.push(format!(
                    "{at}: `check` is the leaf of checks and imports nothing of the crate (imports `{to}`)"
                ));
            } else if PHYSICS.contains(&from.as_str()) && ABOVE_PHYSICS.contains(&to.as_str()) {
                errors.push(format!("{at}: physics module `{from}` imports `{to}`"));
            }
        }
    }
    for (parent, edges) in &graphs(&scan) {
        let name = if parent.is_empty() {
            "crate".to_owned()
        } else {
            parent.join("::")
        };
        for cycle in cycles(edges) {
            let mut msg = format!("import cycle in {name}: {}", cycle.join(" -> "));
            for pair in cycle.windows(2) {
                let r = edges[&pair[0]][&pair[1]];
                let _ = write!(
                    msg,
                    "\n    {} -> {}: src/{}:{}: `{}`",
                    pair[0], pair[1], r.file, r.line, r.text
                );
            }
            errors.push(msg);
        }
    }
    errors
}

/// One cycle per strongly connected component of more than one module (a shortest cycle
/// through its smallest module), each listed as `a -> b -> ... -> a`.
fn cycles<T>(edges: &BTreeMap<String, BTreeMap<String, T>>) -> Vec<Vec<String>> {
    let succ = |n: &str| -> Vec<String> {
        edges
            .get(n)
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default()
    };
    let reach = |start: &str| -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![start.to_owned()];
        while let Some(n) = stack.pop() {
            for s in succ(&n) {
                if seen.insert(s.clone()) {
                    stack.push(s);
                }
            }
        }
        seen
    };
    let nodes: BTreeSet<String> = edges
        .iter()
        .flat_map(|(a, m)| std::iter::once(a.clone()).chain(m.keys().cloned()))
        .collect();
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for n in &nodes {
        if done.contains(n) {
            continue;
        }
        let forward = reach(n);
        if !forward.contains(n) {
            continue;
        }
        // The component of `n`: the modules it reaches that reach it back.
        let component: BTreeSet<String> = forward
            .iter()
            .filter(|m| reach(m).contains(n))
            .cloned()
            .collect();
        done.extend(component.iter().cloned());
        // Shortest cycle through `n`, by breadth-first search back to it.
        let mut parent: BTreeMap<String, String> = BTreeMap::new();
        let mut queue = VecDeque::from([n.clone()]);
        'bfs: while let Some(u) = queue.pop_front() {
            for s in succ(&u) {
                if &s == n {
                    let mut path = vec![n.clone(), u.clone()];
                    let mut cur = u.clone();
                    while let Some(p) = parent.get(&cur) {
                        path.push(p.clone());
                        cur = p.clone();
                    }
                    path.pop();
                    path.reverse();
                    path.insert(0, n.clone());
                    path.push(n.clone());
                    path.dedup();
                    out.push(path);
                    break 'bfs;
                }
                if component.contains(&s) && !parent.contains_key(&s) && &s != n {
                    parent.insert(s.clone(), u.clone());
                    queue.push_back(s);
                }
            }
        }
    }
    out
}

/// Every `.rs` file under `dir`, as (path relative to `root`, text).
fn read_sources(root: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            read_sources(root, &p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            out.push((rel, std::fs::read_to_string(&p).unwrap()));
        }
    }
}

fn synthetic(files: &[(&str, &str)]) -> Vec<(String, String)> {
    files
        .iter()
        .map(|(f, t)| ((*f).to_owned(), (*t).to_owned()))
        .collect()
}

fn path(segments: &[&str]) -> ModPath {
    segments.iter().map(|s| (*s).to_owned()).collect()
}

#[test]
fn core_imports_follow_the_layering() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    read_sources(&root, &root, &mut files);
    // The scan saw the crate: every module of the layering, the root re-export and the
    // modules inside the directories.
    let names: BTreeSet<String> = files
        .iter()
        .filter_map(|(f, _)| module_path(f).first().cloned())
        .collect();
    for m in PHYSICS.iter().chain(ABOVE_PHYSICS.iter()) {
        assert!(names.contains(*m), "module `{m}` not found under src/");
    }
    let scan = Scan::new(&files);
    assert_eq!(
        scan.resolve(&path(&["Error"])),
        (vec![path(&["error"])], None)
    );
    let graphs = graphs(&scan);
    for dir in ["allocation", "sim", "scenario", "charging", "uncertainty"] {
        let edges = graphs
            .get(&path(&[dir]))
            .map_or(0, |g| g.values().map(BTreeMap::len).sum());
        assert!(edges > 0, "no edge seen between the modules of `{dir}`");
    }
    assert!(
        graphs[&path(&["allocation"])]
            .get("search")
            .is_some_and(|to| to.contains_key("bound")),
        "allocation::search names allocation::bound"
    );
    let errors = check_sources(&files);
    assert!(errors.is_empty(), "{}", errors.join("\n"));
}

#[test]
fn scanner_finds_forbidden_imports_and_cycles() {
    let lib = "pub mod a;\npub mod orbit;\npub mod sim;\npub mod check;\npub mod error;\npub use error::Error;\n";
    let files = synthetic(&[
        ("lib.rs", lib),
        // A physics module importing sim (grouped, on line 2) and, inline, the error.
        (
            "orbit/mod.rs",
            "pub mod mee;\nuse crate::{check::finite, sim::Foo};\nfn f() -> crate::Error { todo!() }\n",
        ),
        // `super::super` from orbit/mee.rs climbs to the root and names `a`.
        ("orbit/mee.rs", "use super::super::a::X;\nuse super::Y;\n"),
        // `a` and `sim` import each other: a cycle a -> sim -> a.
        ("a.rs", "use crate::sim::Z;\n"),
        ("sim/mod.rs", "pub fn g() { let _ = crate::a::X; }\n"),
        // The leaf importing a module, once in code; comments, strings and test modules
        // are not imports.
        (
            "check.rs",
            "/// See [crate::sim::Foo].\n//! crate::sim\n/* crate::sim */\nconst S: &str = \"crate::sim\";\nconst R: &str = r#\"crate::a\"#;\nfn h<'a>(x: &'a str) -> char { '{' }\nuse crate::a::W;\n#[cfg(test)]\nmod tests {\n    use crate::sim::Z;\n}\n#[cfg(all(test, feature = \"x\"))]\nmod more {\n    use crate::sim::Z;\n}\n",
        ),
        (
            "error.rs",
            "use crate::orbit::OrbitError;\nuse crate::Nope;\n",
        ),
        // Second level: x and y of `alloc` import each other (a use line, a path in
        // code); z reaches y through the parent's re-export, w reaches x through the
        // parent's private `use self::...`.
        (
            "alloc/mod.rs",
            "mod w;\nmod x;\nmod y;\nmod z;\npub use y::Y;\nuse self::x::Hidden;\nuse nalgebra::Vector3;\n",
        ),
        ("alloc/x.rs", "use super::y::Thing;\nuse super::Vector3;\n"),
        ("alloc/y.rs", "pub fn f() {\n    crate::alloc::x::g();\n}\n"),
        ("alloc/z.rs", "use super::Y;\n"),
        (
            "alloc/w.rs",
            "pub fn h() -> super::Hidden {\n    todo!()\n}\n",
        ),
        // Third level: p and q of `deep::inner`.
        ("deep/mod.rs", "pub mod inner;\n"),
        ("deep/inner/mod.rs", "mod p;\nmod q;\n"),
        ("deep/inner/p.rs", "use super::{q::A, q};\n"),
        ("deep/inner/q.rs", "pub fn a() {\n    super::p::b();\n}\n"),
        // An inline module outside tests.
        ("inline.rs", "pub mod hidden {\n}\n"),
    ]);
    let errors = check_sources(&files);
    let text = errors.join("\n");
    let expected = [
        "src/orbit/mod.rs:2: `crate::sim::Foo`: physics module `orbit` imports `sim`",
        "src/orbit/mod.rs:3: `crate::Error`: physics module `orbit` imports `error`",
        "src/check.rs:7: `crate::a::W`: `check` is the leaf of checks and imports nothing of the crate (imports `a`)",
        "src/error.rs:2: `crate::Nope`: `Nope` is no module nor root re-export",
        "src/inline.rs: inline module `hidden` outside tests: the scanner reads one module per file (move it to its own file)",
    ];
    for e in expected {
        assert!(errors.iter().any(|x| x == e), "missing `{e}` in:\n{text}");
    }
    // Comments, doc links, strings and the test module gave nothing more from check.rs.
    assert_eq!(
        errors
            .iter()
            .filter(|e| e.starts_with("src/check.rs"))
            .count(),
        1,
        "{text}"
    );
    // The cycles: a <-> sim and orbit -> error -> orbit at the root (orbit -> a -> sim
    // -> a is not a cycle through orbit), x <-> y in alloc, p <-> q in deep::inner.
    let cycle_msgs: Vec<&String> = errors
        .iter()
        .filter(|e| e.starts_with("import cycle"))
        .collect();
    assert_eq!(cycle_msgs.len(), 4, "{text}");
    let has = |head: &str, witnesses: &[&str]| {
        cycle_msgs
            .iter()
            .any(|e| e.starts_with(head) && witnesses.iter().all(|w| e.contains(w)))
    };
    assert!(
        has(
            "import cycle in crate: a -> sim -> a\n",
            &[
                "a -> sim: src/a.rs:1: `crate::sim::Z`",
                "sim -> a: src/sim/mod.rs:1: `crate::a::X`"
            ]
        ),
        "{text}"
    );
    assert!(
        has(
            "import cycle in crate: error -> orbit -> error\n",
            &["orbit -> error: src/orbit/mod.rs:3: `crate::Error`"]
        ),
        "{text}"
    );
    assert!(
        has(
            "import cycle in alloc: x -> y -> x\n",
            &[
                "x -> y: src/alloc/x.rs:1: `super::y::Thing`",
                "y -> x: src/alloc/y.rs:2: `crate::alloc::x::g`"
            ]
        ),
        "{text}"
    );
    assert!(
        has(
            "import cycle in deep::inner: p -> q -> p\n",
            &[
                "p -> q: src/deep/inner/p.rs:1: `super::q::A`",
                "q -> p: src/deep/inner/q.rs:2: `super::p::b`"
            ]
        ),
        "{text}"
    );
    // The edges behind them: `super::super::a` is an import of `a` by `orbit` (plain
    // `super::Y` stays inside); the parent's re-export and private `use` lead z to y and
    // w to x; a parent's external `use` leads nowhere.
    let scan = Scan::new(&files);
    let graphs = graphs(&scan);
    let edges = |parent: &[&str]| -> BTreeSet<(String, String)> {
        graphs
            .get(&path(parent))
            .map(|g| {
                g.iter()
                    .flat_map(|(a, to)| to.keys().map(move |b| (a.clone(), b.clone())))
                    .collect()
            })
            .unwrap_or_default()
    };
    let pairs = |list: &[(&str, &str)]| -> BTreeSet<(String, String)> {
        list.iter()
            .map(|(a, b)| ((*a).to_owned(), (*b).to_owned()))
            .collect()
    };
    assert_eq!(
        edges(&["alloc"]),
        pairs(&[("w", "x"), ("x", "y"), ("y", "x"), ("z", "y")])
    );
    assert_eq!(edges(&["deep", "inner"]), pairs(&[("p", "q"), ("q", "p")]));
    assert_eq!(edges(&["deep"]), BTreeSet::new());
    assert_eq!(
        edges(&[]),
        pairs(&[
            ("a", "sim"),
            ("check", "a"),
            ("error", "orbit"),
            ("orbit", "a"),
            ("orbit", "check"),
            ("orbit", "error"),
            ("orbit", "sim"),
            ("sim", "a"),
        ])
    );

    // A clean layering gives no error at all, at any level.
    let clean = synthetic(&[
        ("lib.rs", lib),
        ("check.rs", "pub fn finite() {}\n"),
        ("orbit/mod.rs", "use crate::check::finite;\n"),
        ("sim/mod.rs", "use crate::orbit::Mee;\nuse crate::Error;\n"),
        ("error.rs", "use crate::orbit::OrbitError;\n"),
        ("a.rs", "use crate::sim::Z;\n"),
        (
            "alloc/mod.rs",
            "mod x;\nmod y;\npub use y::Y;\npub struct Shared;\n",
        ),
        (
            "alloc/x.rs",
            "use super::y::Thing;\nuse super::{Shared, Y};\n",
        ),
        (
            "alloc/y.rs",
            "use super::Shared;\nfn f() -> super::super::a::Z { todo!() }\n",
        ),
    ]);
    assert_eq!(check_sources(&clean), Vec::<String>::new());
}
