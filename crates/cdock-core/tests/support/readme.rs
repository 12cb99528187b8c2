//! The README's figures are the tests' results: a test that computes a figure the README
//! quotes checks that the README says it, rendered as the README prints it, so a change
//! to the figure's source fails until the README is updated.

/// Fails unless the README's section headed `## {title}...` says `figure` (line breaks
/// read as spaces).
pub fn readme_says(title: &str, figure: &str) {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md"))
        .expect("README.md");
    let start = readme
        .find(&format!("\n## {title}"))
        .unwrap_or_else(|| panic!("README.md has no section `## {title}`"));
    let end = readme[start + 1..]
        .find("\n## ")
        .map_or(readme.len(), |e| start + 1 + e);
    let flat = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        flat(&readme[start..end]).contains(&flat(figure)),
        "README.md does not say `{figure}` in `## {title}`: it must quote what the test computes"
    );
}

/// `n` with its thousands set apart by a space, as the README prints integers.
#[allow(dead_code)] // not every test crate that includes this module prints an integer
pub fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(' ');
        }
        out.push(c);
    }
    out
}
