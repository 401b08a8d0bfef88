//! The table of codes in docs/validate.md ("### Codes") is where users read what a code means:
//! it must list every code of `luz_shader::Code`, and no other.

use std::collections::BTreeSet;

use luz_shader::Code;

/// The codes in the first column of the table under `### Codes` (each in backticks; a row may
/// name several).
fn documented_codes(doc: &str) -> BTreeSet<String> {
    let section = doc
        .split_once("### Codes")
        .expect("docs/validate.md has a `### Codes` section")
        .1;
    let mut codes = BTreeSet::new();
    let mut in_table = false;
    for line in section.lines() {
        let line = line.trim();
        if line.starts_with('#') {
            break;
        }
        if !line.starts_with('|') {
            if in_table {
                break;
            }
            continue;
        }
        in_table = true;
        let first = line.trim_matches('|').split('|').next().unwrap_or("");
        if first.trim() == "code" || first.trim_start().starts_with("---") {
            continue;
        }
        for (i, part) in first.split('`').enumerate() {
            if i % 2 == 1 {
                codes.insert(part.to_string());
            }
        }
    }
    codes
}

#[test]
fn every_code_is_documented_and_every_documented_code_exists() {
    let path = luz_test_support::path("docs/validate.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let documented = documented_codes(&doc);
    let in_enum: BTreeSet<String> = Code::ALL.iter().map(|c| c.as_str().to_string()).collect();
    let undocumented: Vec<_> = in_enum.difference(&documented).collect();
    let unknown: Vec<_> = documented.difference(&in_enum).collect();
    assert!(
        undocumented.is_empty(),
        "codes missing from the table in {}: {undocumented:?}",
        path.display()
    );
    assert!(
        unknown.is_empty(),
        "codes in {} that luz_shader::Code does not have: {unknown:?}",
        path.display()
    );
}

#[test]
fn the_table_is_read_row_by_row() {
    let doc = "x\n### Codes\n\n| code | what |\n| --- | --- |\n| `a`, `b-c` | one `not-a-code` |\n| `d` | two |\n\nafter `e`\n";
    let codes: Vec<String> = documented_codes(doc).into_iter().collect();
    assert_eq!(codes, ["a", "b-c", "d"]);
}
