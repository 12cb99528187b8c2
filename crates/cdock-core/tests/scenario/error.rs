//! Tests of `cdock_core::scenario::error`.

#[allow(unused_imports)]
use cdock_core::scenario::error::*;
#[allow(unused_imports)]
use cdock_core::scenario::*;

#[test]
fn locations_are_one_based_in_characters() {
    let text = "a = 1\nbé = 2\n";
    let l = Location::in_text(text, 12..13);
    assert_eq!((l.line, l.column), (2, 6));
    let l = Location::in_text(text, 0..1);
    assert_eq!((l.line, l.column), (1, 1));
}

#[test]
fn nearest_finds_typos_and_refuses_strangers() {
    let c = ["inclination_deg", "raan_deg", "argp_deg"];
    assert_eq!(
        nearest("inclinaton_deg", c.iter().copied()),
        Some("inclination_deg")
    );
    assert_eq!(nearest("incl", c.iter().copied()), Some("inclination_deg"));
    assert_eq!(nearest("zzzzzz", c.iter().copied()), None);
}

#[test]
fn positions_name_the_innermost_key_and_locate_the_deepest_part_of_a_path() {
    let text = "[a]\nx = 1\n[a.b]\ny = [1, 2]\n[[c]]\nz = 3\n";
    let doc = toml::de::DeTable::parse(text).unwrap();
    let p = Positions::new(text, doc.get_ref());
    let at = |needle: &str| text.find(needle).unwrap();
    assert_eq!(p.path_at(at("x")), "a.x");
    assert_eq!(p.path_at(at("y")), "a.b.y");
    assert_eq!(p.path_at(at("2]")), "a.b.y");
    assert_eq!(p.path_at(at("z")), "c[0].z");
    let line_col = |path: &str| p.locate(path).map(|l| (l.line, l.column));
    // A value: where the value starts.
    assert_eq!(line_col("a.b.y"), Some((4, 5)));
    // A missing key: its table's header; a missing table: nothing.
    assert_eq!(line_col("a.b.nope").map(|(l, _)| l), Some(3));
    assert_eq!(line_col("a.q").map(|(l, _)| l), Some(1));
    assert_eq!(line_col("nope"), None);
}
