//! `include/cdock_onboard.h` is what cbindgen generates from the crate today: the test
//! fails while the committed header is stale and says how to regenerate it
//! (`CDOCK_BLESS=1` writes it). It also checks that the header's status enumerators are
//! the crate's codes, each with its documented name.

use std::path::PathBuf;

use cdock_onboard::cdock_status;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The header cbindgen generates from `src/` with `cbindgen.toml`.
fn generated() -> String {
    let dir = crate_dir();
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    // From the crate root, cbindgen follows the `mod` declarations.
    let builder = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src").join("lib.rs"));
    let mut out = Vec::new();
    builder
        .generate()
        .expect("cbindgen generates the header")
        .write(&mut out);
    String::from_utf8(out).expect("UTF-8 header")
}

fn header_path() -> PathBuf {
    crate_dir().join("include").join("cdock_onboard.h")
}

#[test]
fn the_committed_header_is_current() {
    let want = generated();
    let path = header_path();
    if std::env::var_os("CDOCK_BLESS").is_some() {
        std::fs::write(&path, &want).expect("write the header");
        return;
    }
    let got = std::fs::read_to_string(&path).unwrap_or_default();
    if got != want {
        let line = got
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .map_or(got.lines().count().min(want.lines().count()), |i| i)
            + 1;
        panic!(
            "crates/cdock-onboard/include/cdock_onboard.h is stale (first difference at line \
             {line}): regenerate it with `CDOCK_BLESS=1 cargo test -p cdock-onboard --test \
             header` and commit it"
        );
    }
}

/// Every `CDOCK_*` enumerator of `enum cdock_status` in the header, with its value, is a
/// code of the crate with that name and value, and every code is in the header.
#[test]
fn the_header_lists_every_status_code() {
    let header = std::fs::read_to_string(header_path()).expect("header");
    let start = header.find("enum cdock_status").expect("enum cdock_status");
    let body = &header[start..start + header[start..].find("};").expect("end of enum")];
    let mut listed = Vec::new();
    for line in body.lines() {
        let line = line.trim().trim_end_matches(',');
        if let Some((name, value)) = line.split_once(" = ") {
            if name.starts_with("CDOCK_") {
                listed.push((name.to_owned(), value.parse::<i32>().expect("code value")));
            }
        }
    }
    let codes: Vec<(String, i32)> = cdock_status::ALL
        .iter()
        .map(|s| (s.name().to_str().expect("ASCII").to_owned(), *s as i32))
        .collect();
    assert_eq!(listed, codes);
    for (name, code) in &codes {
        // The name is what cdock_status_name returns for the code.
        let p = cdock_onboard::cdock_status_name(*code);
        // SAFETY: cdock_status_name returns a static NUL-terminated string.
        #[allow(unsafe_code)]
        let got = unsafe { std::ffi::CStr::from_ptr(p) };
        assert_eq!(got.to_str().expect("ASCII"), name);
    }
}
