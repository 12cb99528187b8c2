//! The Python docstrings of the extension have one home, the stub `python/cdock/_cdock.pyi`
//! (where editors show them too): this writes each to `OUT_DIR/doc/ITEM.txt`, `ITEM` being
//! `name` for a function or class and `Class.name` for a method or property, which the
//! item's `#[doc = py_doc!("ITEM")]` includes (lib.rs). A `py_doc!` whose item has no
//! docstring in the stub fails to compile, naming the file, hence the item.
//!
//! The stub's shape is simple: `def name` and `class Name` at the start of a line (`def`
//! four spaces in inside a class), the docstring first in the body, a `"""` string whose
//! lines after the first are indented as the body; `__doc__` is its text without that
//! indentation and without the line of the closing quotes (what `inspect.cleandoc` gives).

use std::collections::BTreeMap;
use std::path::Path;

/// The item a `def` or `class` line declares, with the indentation of its body.
fn header(line: &str, class: Option<&str>) -> Option<(String, usize)> {
    let name = |rest: &str| -> String {
        rest.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    if let Some(rest) = line.strip_prefix("class ") {
        Some((name(rest), 4))
    } else if let Some(rest) = line.strip_prefix("def ") {
        Some((name(rest), 4))
    } else {
        let rest = line.strip_prefix("    def ")?;
        Some((format!("{}.{}", class?, name(rest)), 8))
    }
}

/// The docstrings of the stub, by item.
fn docstrings(stub: &str) -> Result<BTreeMap<String, String>, String> {
    let mut docs = BTreeMap::new();
    let mut class: Option<String> = None;
    let mut pending: Option<(String, usize)> = None;
    let mut lines = stub.lines().enumerate();
    while let Some((n, line)) = lines.next() {
        if let Some(item) = header(line, class.as_deref()) {
            if line.starts_with("class ") {
                class = Some(item.0.clone());
            } else if line.starts_with("def ") {
                class = None;
            }
            pending = Some(item);
            continue;
        }
        let Some((item, indent)) = &pending else {
            continue;
        };
        let Some(first) = line
            .strip_prefix(&" ".repeat(*indent))
            .and_then(|l| l.strip_prefix("\"\"\""))
        else {
            continue;
        };
        let at = |what: &str| format!("_cdock.pyi:{}: the docstring of {item}: {what}", n + 1);
        let mut text = vec![];
        if let Some(one) = first.strip_suffix("\"\"\"") {
            text.push(one.to_owned());
        } else {
            text.push(first.to_owned());
            loop {
                let Some((_, l)) = lines.next() else {
                    return Err(at("no closing quotes"));
                };
                let body = if l.is_empty() {
                    ""
                } else {
                    l.strip_prefix(&" ".repeat(*indent))
                        .ok_or_else(|| at("a line indented less than the body"))?
                };
                if let Some(last) = body.strip_suffix("\"\"\"") {
                    if !last.is_empty() {
                        text.push(last.to_owned());
                    }
                    break;
                }
                text.push(body.to_owned());
            }
        }
        let text = text.join("\n");
        if text.contains(['\\', '\0']) || text.contains("\"\"\"") {
            return Err(at(
                "a backslash, NUL or triple quote (write them otherwise)",
            ));
        }
        if docs.insert(item.clone(), text).is_some() {
            return Err(at("a second docstring (give an overloaded function one)"));
        }
        pending = None;
    }
    Ok(docs)
}

fn main() {
    let stub = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/cdock/_cdock.pyi");
    println!("cargo::rerun-if-changed={}", stub.display());
    let out = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("doc");
    let written = std::fs::read_to_string(&stub)
        .map_err(|e| format!("{}: {e}", stub.display()))
        .and_then(|text| docstrings(&text))
        .and_then(|docs| {
            // Afresh, so that a docstring taken out of the stub is missed at once.
            let _ = std::fs::remove_dir_all(&out);
            std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
            for (item, text) in docs {
                let path = out.join(format!("{item}.txt"));
                std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            }
            Ok(())
        });
    if let Err(e) = written {
        panic!("{e}");
    }
}
