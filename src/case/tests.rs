//! Parsing and validation of whole case texts: defaults, refusals and the fields they name.

use super::*;

const MINIMAL: &str = r#"{
    "name": "t",
    "geometry": {"outer": [[0,0],[1,0],[1,1],[0,1]],
                 "cracks": [{"points": [[0,0.5],[0.3,0.5]], "start": "mouth", "end": "tip"}]},
    "boundaries": {"bottom": {"edge": 0}, "top": {"edge": 2}},
    "thickness": 0.01,
    "material": {"model": "linear_elastic", "young_modulus": 1e9, "poisson_ratio": 0.3, "density": 1000},
    "cohesive": {"strength": 1e6, "fracture_energy": 100},
    "loads": [{"type": "fixed", "boundary": "bottom", "components": ["x", "y"]},
              {"type": "displacement", "boundary": "top", "component": "y", "velocity": 0.01, "ramp_time": 1e-3}],
    "mesh": {"size_tip": 0.01, "size_crack": 0.02, "size_far": 0.1}
}"#;

fn parse(s: &str) -> Result<Case> {
    Case::from_json(s, Path::new("t.json"))
}

#[test]
fn minimal_case_gets_documented_defaults() {
    let c = parse(MINIMAL).unwrap();
    assert_eq!(c.propagation.ring_radii, vec![0.04, 0.06, 0.08]);
    assert_eq!(c.propagation.trigger_radius, 0.04);
    assert!((c.propagation.theta_range_rad.to_degrees() - 70.5).abs() < 1e-12);
    assert_eq!(c.propagation.trigger, Trigger::Stress(1e6));
    assert_eq!(c.geometry.cracks[0].cohesive, vec![false]);
    assert!((c.cohesive.delta_f() - 2e-4).abs() < 1e-15);
}

#[test]
fn unknown_field_is_rejected_with_its_name() {
    let s = MINIMAL.replace("\"thickness\"", "\"thicknes\": 1, \"thickness\"");
    let e = parse(&s).unwrap_err().to_string();
    assert!(e.contains("unknown field `thicknes`"), "{e}");
}

#[test]
fn clockwise_outer_is_rejected() {
    let s = MINIMAL.replace("[[0,0],[1,0],[1,1],[0,1]]", "[[0,0],[0,1],[1,1],[1,0]]");
    let e = parse(&s).unwrap_err().to_string();
    assert!(
        e.contains("geometry.outer") && e.contains("counter-clockwise"),
        "{e}"
    );
}

#[test]
fn every_method_parses_by_its_name_and_an_unknown_one_is_named() {
    for m in [
        Method::Explicit,
        Method::QuasiStatic,
        Method::QuasiStaticCohesive,
    ] {
        let text = MINIMAL.replace(
            "\"mesh\":",
            &format!("\"solver\": {{\"method\": \"{}\"}}, \"mesh\":", m.name()),
        );
        assert_eq!(parse(&text).unwrap().solver.method, m);
        assert_eq!(m.is_static(), m != Method::Explicit);
    }
    let text = MINIMAL.replace(
        "\"mesh\":",
        "\"solver\": {\"method\": \"static\"}, \"mesh\":",
    );
    let e = parse(&text).unwrap_err().to_string();
    assert!(
        e.contains("static") && e.contains("quasi_static_cohesive"),
        "{e}"
    );
}

#[test]
fn mesh_smoothing_defaults_by_method_and_is_bounded() {
    let c = parse(MINIMAL).unwrap();
    assert_eq!(c.mesh.smoothing_for(Method::Explicit), 1);
    assert_eq!(c.mesh.smoothing_for(Method::QuasiStatic), 0);
    let set = |n: u32| MINIMAL.replace("\"mesh\": {", &format!("\"mesh\": {{\"smoothing\": {n}, "));
    let c = parse(&set(3)).unwrap();
    assert_eq!(c.mesh.smoothing_for(Method::QuasiStatic), 3);
    let e = parse(&set(11)).unwrap_err().to_string();
    assert!(
        e.contains("mesh.smoothing") && e.contains("found 11"),
        "{e}"
    );
}

#[test]
fn poisson_ratio_out_of_range_names_the_field() {
    let s = MINIMAL.replace("0.3", "0.5");
    let e = parse(&s).unwrap_err().to_string();
    assert!(e.contains("material.poisson_ratio"), "{e}");
}

#[test]
fn equilibrium_direction_state_is_the_default_and_accepted_for_both_materials() {
    let with = |model: &str, state: &str| {
        MINIMAL
            .replace("\"linear_elastic\"", &format!("\"{model}\""))
            .replace(
                "\"mesh\":",
                &format!("\"propagation\": {{\"direction_state\": \"{state}\"}}, \"mesh\":"),
            )
    };
    for model in ["linear_elastic", "neo_hookean"] {
        for (state, want) in [
            ("equilibrium", DirectionState::Equilibrium),
            ("explicit", DirectionState::Explicit),
        ] {
            let c = parse(&with(model, state)).unwrap();
            assert_eq!(c.propagation.direction_state, want, "{model} {state}");
        }
    }
    // Default: equilibrium for both.
    assert_eq!(
        parse(MINIMAL).unwrap().propagation.direction_state,
        DirectionState::Equilibrium
    );
    let neo = MINIMAL.replace("\"linear_elastic\"", "\"neo_hookean\"");
    assert_eq!(
        parse(&neo).unwrap().propagation.direction_state,
        DirectionState::Equilibrium
    );
    let e = parse(&with("neo_hookean", "static"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("direction_state") || e.contains("static"), "{e}");
}

#[test]
fn load_on_unknown_boundary_is_rejected() {
    let s = MINIMAL.replace("\"boundary\": \"top\"", "\"boundary\": \"lid\"");
    let e = parse(&s).unwrap_err().to_string();
    assert!(e.contains("loads[1].boundary") && e.contains("lid"), "{e}");
}

#[test]
fn a_boundary_fixed_and_moved_in_the_same_component_is_refused() {
    // the top fixed in y and pulled in y
    let s = MINIMAL.replace(
        "\"boundary\": \"bottom\", \"components\": [\"x\", \"y\"]",
        "\"boundary\": \"top\", \"components\": [\"y\"]",
    );
    let e = parse(&s).unwrap_err().to_string();
    assert!(
        e.contains("loads[1]") && e.contains("loads[0]") && e.contains("y displacement"),
        "{e}"
    );
    // fixed in x and pulled in y: no contradiction
    let ok = MINIMAL.replace(
        "\"boundary\": \"bottom\", \"components\": [\"x\", \"y\"]",
        "\"boundary\": \"top\", \"components\": [\"x\"]",
    );
    parse(&ok).unwrap();
    // moved twice
    let twice = MINIMAL.replace(
        "\"ramp_time\": 1e-3}]",
        "\"ramp_time\": 1e-3}, {\"type\": \"displacement\", \"boundary\": \"top\", \"component\": \"y\", \"velocity\": -0.01, \"ramp_time\": 1e-3}]",
    );
    let e = parse(&twice).unwrap_err().to_string();
    assert!(e.contains("loads[2]") && e.contains("moved twice"), "{e}");
}

#[test]
fn static_start_is_refused_for_a_neo_hookean_body() {
    let text = MINIMAL
        .replace("\"linear_elastic\"", "\"neo_hookean\"")
        .replace(
            "\"size_far\": 0.1}",
            "\"size_far\": 0.1}, \"solver\": {\"static_start\": true}",
        );
    let msg = parse(&text).expect_err("refused").to_string();
    assert!(msg.contains("solver.static_start"), "{msg}");
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let with_bom = format!("\u{feff}{MINIMAL}");
    assert_eq!(parse(&with_bom).unwrap(), parse(MINIMAL).unwrap());
}

#[test]
fn direction_fields_default_to_the_paper_and_rings_can_be_a_material_length() {
    let c = parse(MINIMAL).unwrap();
    assert_eq!(c.propagation.ring_rule, RingRule::Largest);
    assert!(!c.propagation.rings_from_critical_distance);
    // r_c = E' G_c / (2 pi sigma^2): 1e9 / 0.91 * 100 / (2 pi 1e12) = 1.7490e-5 m.
    let r_c = 1e9 / (1.0 - 0.09) * 100.0 / (2.0 * std::f64::consts::PI * 1e12);
    assert!((c.propagation.critical_distance / r_c - 1.0).abs() < 1e-12);
    let with = |extra: &str| {
        MINIMAL.replace(
            "\"mesh\":",
            &format!("\"propagation\": {{{extra}}}, \"mesh\":"),
        )
    };
    // Rings of 0.5-1 r_c = 0.04 m: the 0.01 m tip is refined to 0.02 / 4 = 0.005 m.
    let c = parse(&with(
        r#""critical_distance": 0.04, "ring_fractions": [0.5, 1.0], "ring_rule": "robust""#,
    ))
    .unwrap();
    assert_eq!(c.propagation.ring_radii, vec![0.02, 0.04]);
    assert_eq!(c.propagation.ring_rule, RingRule::Robust);
    assert!((c.mesh.size_tip - 0.005).abs() < 1e-15);
    // Refinement stops at 4x; the case then warns.
    let c = parse(&with(
        r#""critical_distance": 0.04, "ring_fractions": [0.1]"#,
    ))
    .unwrap();
    assert!((c.mesh.size_tip - 0.0025).abs() < 1e-15);
    let w = warnings::case_warnings(&c).join("\n");
    assert!(w.contains("innermost direction ring"), "{w}");
    let e = parse(&with(r#""ring_fractions": [0.5], "ring_radii": [0.04]"#))
        .unwrap_err()
        .to_string();
    assert!(e.contains("propagation.ring_fractions"), "{e}");
    let e = parse(&with(r#""ring_fractions": [0.5, 0.5]"#))
        .unwrap_err()
        .to_string();
    assert!(e.contains("strictly increasing"), "{e}");
    let e = parse(&MINIMAL.replace("linear_elastic", "neo_hookean").replace(
        "\"mesh\":",
        "\"propagation\": {\"criterion\": \"mts\"}, \"mesh\":",
    ))
    .unwrap_err()
    .to_string();
    assert!(e.contains("propagation.criterion"), "{e}");
}

/// MINIMAL with one tool: a wedge above the top edge's middle, moving down; `edit`
/// replaces a piece of its text.
fn with_tool(edit: (&str, &str)) -> String {
    let tool = r#""tools": [{"name": "w", "shape": {"type": "wedge", "tip": [0.5, 1.0], "axis": [0, -1], "angle": 30, "length": 0.5},
                  "motion": {"type": "velocity", "velocity": [0, -0.01], "ramp_time": 1e-3}}],
    "mesh""#;
    MINIMAL
        .replace("\"mesh\"", tool)
        .replace(
            "\"mesh\": {\"size_tip\": 0.01, \"size_crack\": 0.02, \"size_far\": 0.1}",
            "\"mesh\": {\"size_tip\": 0.01, \"size_crack\": 0.02, \"size_far\": 0.1}, \"solver\": {\"end_time\": 1.0}",
        )
        .replace(edit.0, edit.1)
}

#[test]
fn a_tool_gets_its_defaults_and_the_explicit_direction_state() {
    let c = parse(&with_tool(("", ""))).unwrap();
    let t = &c.tools[0];
    assert_eq!(t.friction, 0.0);
    let e_plane = 1e9 / (1.0 - 0.09);
    assert!((t.contact.penalty - 10.0 * e_plane / 0.01).abs() < 1e-3 * t.contact.penalty);
    assert_eq!(c.propagation.direction_state, DirectionState::Explicit);
    assert_eq!(t.axis, [0.0, -1.0]);
}

#[test]
fn bad_tools_are_refused_naming_the_field() {
    for (edit, field, what) in [
        (
            ("\"angle\": 30", "\"angle\": 190"),
            "tools[0].shape.angle",
            "(0, 180)",
        ),
        (
            ("\"tip\": [0.5, 1.0]", "\"tip\": [0.5, 0.8]"),
            "tools[0].shape",
            "inside the body",
        ),
        (
            ("\"velocity\": [0, -0.01]", "\"velocity\": [0, 0]"),
            "tools[0].motion.velocity",
            "non-zero",
        ),
        (
            ("\"name\": \"w\"", "\"name\": \"w w\""),
            "tools[0].name",
            "letters",
        ),
        (
            (
                "\"ramp_time\": 1e-3}}",
                "\"ramp_time\": 1e-3}, \"friction\": -1}",
            ),
            "tools[0].friction",
            ">= 0",
        ),
    ] {
        let e = parse(&with_tool(edit)).unwrap_err().to_string();
        assert!(e.contains(field) && e.contains(what), "{edit:?}: {e}");
    }
    let bevel = with_tool((
        "{\"type\": \"wedge\", \"tip\": [0.5, 1.0], \"axis\": [0, -1], \"angle\": 30, \"length\": 0.5}",
        "{\"type\": \"bevel_needle\", \"tip\": [0.5, 1.0], \"axis\": [0, -1], \"diameter\": 0.01, \"bevel_angle\": 90, \"bevel_side\": \"left\", \"length\": 0.5}",
    ));
    let e = parse(&bevel).unwrap_err().to_string();
    assert!(
        e.contains("tools[0].shape.bevel_angle") && e.contains("(0, 90)"),
        "{e}"
    );
    let eq = with_tool((
        "\"solver\": {",
        "\"propagation\": {\"direction_state\": \"equilibrium\"}, \"solver\": {",
    ));
    let e = parse(&eq).unwrap_err().to_string();
    assert!(e.contains("propagation.direction_state"), "{e}");
}
