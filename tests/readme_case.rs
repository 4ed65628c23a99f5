//! The README's minimal case file is a valid case (issue 18: the README is short and right).
//!
//! Reference: the README's own text; the case must validate exactly like a case file and
//! describe what the README says of it (a 10 x 10 mm block, a 2 mm notch, the defaults the
//! README lists).

use std::path::Path;

use tearpath::case::Case;

#[test]
fn the_readme_minimal_case_validates_with_the_defaults_it_states() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    let start = readme.find("```json\n").expect("a JSON block") + 8;
    let end = start + readme[start..].find("```").expect("closed");
    let case = Case::from_json(&readme[start..end], Path::new("README.md")).expect("valid case");
    let t = case.mesh.size_tip;
    assert!(
        (case.propagation.increment_length - 4.0 * t).abs() < 1e-12,
        "da = 4 tip sizes"
    );
    let rings: Vec<f64> = case.propagation.ring_radii.iter().map(|r| r / t).collect();
    assert_eq!(rings.len(), 3);
    for (r, want) in rings.iter().zip([4.0, 6.0, 8.0]) {
        assert!(
            (r - want).abs() < 1e-9,
            "rings at 4, 6, 8 tip sizes: {rings:?}"
        );
    }
    assert_eq!(case.geometry.outer.len(), 4);
    assert!(readme.lines().count() <= 200, "README at most 200 lines");
}
