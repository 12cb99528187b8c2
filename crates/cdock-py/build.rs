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

/// The docstrings of the stub, by item.
fn docstrings(stub: &str) -> Result<BTreeMap<String, String>, String> {
    let name = |rest: &str| -> String {
        let end = rest.find(|c: char| !c.is_alphanumeric() && c != '_');
        rest[..end.unwrap_or(rest.len())].to_owned()
    };
    let (mut docs, mut class, mut item) = (BTreeMap::new(), String::new(), None);
    let mut lines = stub.lines().enumerate();
    while let Some((n, line)) = lines.next() {
        if let Some(rest) = line.strip_prefix("class ") {
            class = name(rest);
            item = Some((class.clone(), "    "));
        } else if let Some(rest) = line.strip_prefix("def ") {
            item = Some((name(rest), "    "));
        } else if let Some(rest) = line.strip_prefix("    def ") {
            item = Some((format!("{class}.{}", name(rest)), "        "));
        }
        let Some((key, indent)) = &item else { continue };
        let Some(first) = (line.strip_prefix(indent)).and_then(|l| l.strip_prefix("\"\"\"")) else {
            continue;
        };
        let at = |what: &str| format!("_cdock.pyi:{}: the docstring of {key}: {what}", n + 1);
        let mut text = vec![first.strip_suffix("\"\"\"").unwrap_or(first)];
        while !line.ends_with("\"\"\"") || line.len() == indent.len() + 3 {
            let Some((_, l)) = lines.next() else {
                return Err(at("no closing quotes"));
            };
            let body = match l.strip_prefix(indent) {
                Some(body) => body,
                None if l.is_empty() => "",
                None => return Err(at("a line indented less than the body")),
            };
            if let Some(last) = body.strip_suffix("\"\"\"") {
                text.extend(Some(last).filter(|l| !l.is_empty()));
                break;
            }
            text.push(body);
        }
        let text = text.join("\n");
        if text.contains(['\\', '\0']) || text.contains("\"\"\"") {
            return Err(at(
                "a backslash, NUL or triple quote (write them otherwise)",
            ));
        }
        if docs.insert(key.clone(), text).is_some() {
            return Err(at("a second docstring (give an overloaded function one)"));
        }
        item = None;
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
