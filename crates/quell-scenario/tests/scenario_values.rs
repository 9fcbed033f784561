//! Semantic rejections after parsing: sizes, moduli, density and Poisson ratios out of range,
//! unresolved or duplicate names, points outside their panel, meshes out of range, non-finite
//! numbers, unknown edges and kinds, panel axes that are not orthonormal, and a scenario with
//! no panel. Each error must name the key path, the value and its line (from a plain text
//! search of the edited source); boundary cases just inside each rule are accepted.

mod common;

use common::{BASE, accepts, assert_invalid, error, line_of};
use quell_scenario::{Problem, ScenarioError};

/// `BASE` with its only occurrence of `old` replaced by `new`.
fn edit(old: &str, new: &str) -> String {
    common::edit_in(BASE, old, new)
}

#[test]
fn base_is_valid() {
    accepts(BASE);
}

#[test]
fn display_reads_file_path_value_rule_and_line() {
    let s = edit("thickness_m = 0.01", "thickness_m = -0.01");
    let line = line_of(&s, "-0.01");
    assert_eq!(
        error(&s).to_string(),
        format!("scenario.toml: panels[0].thickness_m = -0.01: must be positive (line {line})")
    );
}

#[test]
fn negative_thickness_is_rejected() {
    let s = edit("thickness_m = 0.002", "thickness_m = -0.002");
    assert_invalid(&s, "panels[1].thickness_m", "-0.002", "-0.002", |p| {
        *p == Problem::NotPositive
    });
}

#[test]
fn zero_length_is_rejected() {
    let s = edit("length_m = 1.0", "length_m = 0.0");
    assert_invalid(&s, "panels[0].length_m", "0.0", "length_m = 0.0", |p| {
        *p == Problem::NotPositive
    });
}

#[test]
fn negative_width_is_rejected() {
    let s = edit("width_m = 0.5", "width_m = -0.5");
    assert_invalid(&s, "panels[0].width_m", "-0.5", "-0.5", |p| {
        *p == Problem::NotPositive
    });
}

#[test]
fn zero_density_is_rejected() {
    let s = edit("density_kg_m3 = 7850.0", "density_kg_m3 = 0");
    assert_invalid(
        &s,
        "materials[0].density_kg_m3",
        "0.0",
        "density_kg_m3 = 0",
        |p| *p == Problem::NotPositive,
    );
}

#[test]
fn negative_youngs_modulus_is_rejected() {
    let s = edit("youngs_modulus_pa = 210e9", "youngs_modulus_pa = -210e9");
    assert_invalid(
        &s,
        "materials[0].youngs_modulus_pa",
        "-210000000000.0",
        "-210e9",
        |p| *p == Problem::NotPositive,
    );
}

#[test]
fn zero_orthotropic_modulus_is_rejected() {
    let s = edit("e2_pa = 15.857e9", "e2_pa = 0.0");
    assert_invalid(&s, "materials[1].e2_pa", "0.0", "e2_pa", |p| {
        *p == Problem::NotPositive
    });
}

#[test]
fn negative_shear_modulus_is_rejected() {
    let s = edit("g12_pa = 5.515e9", "g12_pa = -1.0");
    assert_invalid(&s, "materials[1].g12_pa", "-1.0", "g12_pa", |p| {
        *p == Problem::NotPositive
    });
}

#[test]
fn poisson_ratio_of_one_half_is_rejected() {
    // Isotropic stability: -1 < nu < 0.5, both ends excluded (bulk modulus E/(3(1-2nu))).
    let s = edit("poisson_ratio = 0.3", "poisson_ratio = 0.5");
    assert_invalid(&s, "materials[0].poisson_ratio", "0.5", "poisson_ratio", |p| {
        *p == Problem::PoissonRatioOutOfRange
    });
}

#[test]
fn poisson_ratio_of_minus_one_is_rejected() {
    let s = edit("poisson_ratio = 0.3", "poisson_ratio = -1.0");
    assert_invalid(&s, "materials[0].poisson_ratio", "-1.0", "poisson_ratio", |p| {
        *p == Problem::PoissonRatioOutOfRange
    });
}

#[test]
fn poisson_ratios_just_inside_the_range_are_accepted() {
    accepts(&edit("poisson_ratio = 0.3", "poisson_ratio = 0.4999"));
    accepts(&edit("poisson_ratio = 0.3", "poisson_ratio = -0.9999"));
}

#[test]
fn orthotropic_constants_must_be_positive_definite() {
    // 1 - nu12^2 E2/E1 with E2/E1 = 15.857/30.336 = 0.52271: nu12 = 1.5 gives -0.176 (rejected),
    // nu12 = 1.3 gives +0.117 (accepted below).
    let s = edit("nu12 = 0.31", "nu12 = 1.5");
    assert_invalid(
        &s,
        "materials[1].nu12",
        "1.5",
        "nu12",
        |p| matches!(p, Problem::NotPositiveDefinite { nu21 } if (nu21 - 1.5 * 15.857 / 30.336).abs() < 1e-12),
    );
    accepts(&edit("nu12 = 0.31", "nu12 = 1.3"));
}

#[test]
fn mixing_isotropic_and_orthotropic_keys_names_both() {
    let s = edit("poisson_ratio = 0.3\n", "poisson_ratio = 0.3\ng12_pa = 80e9\n");
    assert_invalid(&s, "materials[0].g12_pa", "80000000000.0", "80e9", |p| {
        *p == Problem::MixedForms {
            other_key: "youngs_modulus_pa",
        }
    });
}

#[test]
fn partial_orthotropic_form_names_the_missing_key() {
    let s = edit("g12_pa = 5.515e9\n", "");
    let e = error(&s);
    let header = line_of(&s, "name = \"mfc\"") - 1;
    assert!(
        matches!(&e, ScenarioError::MissingKey { path, line: Some(l), .. }
            if path == "materials[1].g12_pa" && *l == header),
        "{e:?}"
    );
}

#[test]
fn material_without_elastic_law_is_rejected() {
    let s = edit("youngs_modulus_pa = 210e9\npoisson_ratio = 0.3\n", "");
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::MissingKey { path, .. } if path == "materials[0].youngs_modulus_pa"),
        "{e:?}"
    );
    assert!(e.to_string().contains("e1_pa, e2_pa, nu12 and g12_pa"), "{e}");
}

#[test]
fn unknown_material_lists_the_materials() {
    let s = edit("material = \"mfc\"", "material = \"carbon\"");
    assert_invalid(
        &s,
        "panels[1].material",
        "\"carbon\"",
        "carbon",
        |p| matches!(p, Problem::UnknownMaterial { known } if known == &["steel", "mfc"]),
    );
    assert!(error(&s).to_string().contains("\"steel\", \"mfc\""));
}

#[test]
fn support_on_unknown_panel_is_rejected() {
    let s = edit(
        "[[supports]]\npanel = \"board\"",
        "[[supports]]\npanel = \"bord\"",
    );
    assert_invalid(
        &s,
        "supports[0].panel",
        "\"bord\"",
        "bord",
        |p| matches!(p, Problem::UnknownPanel { known } if known == &["board", "wall"]),
    );
}

#[test]
fn probe_on_unknown_panel_is_rejected() {
    let s = edit(
        "name = \"tip\"\npanel = \"board\"",
        "name = \"tip\"\npanel = \"roof\"",
    );
    assert_invalid(&s, "probes[0].panel", "\"roof\"", "roof", |p| {
        matches!(p, Problem::UnknownPanel { .. })
    });
}

#[test]
fn load_on_unknown_panel_is_rejected() {
    let s = edit("panel = \"wall\"", "panel = \"floor\"");
    assert_invalid(&s, "loads[1].panel", "\"floor\"", "floor", |p| {
        matches!(p, Problem::UnknownPanel { .. })
    });
}

#[test]
fn duplicate_material_name_points_at_the_first() {
    let s = edit("name = \"mfc\"", "name = \"steel\"");
    let needle_line = line_of(&s, "e1_pa") - 1;
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, value, problem, line: Some(l), .. }
            if path == "materials[1].name" && value == "\"steel\"" && *l == needle_line
            && **problem == Problem::Duplicate { first: "materials[0].name".into() }),
        "{e:?}"
    );
}

#[test]
fn duplicate_panel_name_is_rejected() {
    let s = edit("name = \"wall\"", "name = \"board\"");
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, problem, .. }
            if path == "panels[1].name"
            && **problem == Problem::Duplicate { first: "panels[0].name".into() }),
        "{e:?}"
    );
}

#[test]
fn duplicate_probe_name_is_rejected() {
    let s = edit(
        "at_m = [1.0, 0.25]\n\n[[loads]]",
        "at_m = [1.0, 0.25]\n\n[[probes]]\nname = \"tip\"\npanel = \"wall\"\nat_m = [0.0, 0.0]\n\n[[loads]]",
    );
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, problem, .. }
            if path == "probes[1].name"
            && **problem == Problem::Duplicate { first: "probes[0].name".into() }),
        "{e:?}"
    );
}

#[test]
fn duplicate_load_label_is_rejected() {
    let s = edit("kind = \"gravity\"", "label = \"tip-load\"\nkind = \"gravity\"");
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, problem, .. }
            if path == "loads[3].label"
            && **problem == Problem::Duplicate { first: "loads[0].label".into() }),
        "{e:?}"
    );
}

#[test]
fn empty_panel_name_is_rejected() {
    let s = edit("name = \"wall\"", "name = \"\"");
    assert_invalid(&s, "panels[1].name", "\"\"", "name = \"\"", |p| {
        *p == Problem::Empty
    });
}

#[test]
fn probe_beyond_the_free_edge_is_rejected() {
    let s = edit(
        "at_m = [1.0, 0.25]\n\n[[loads]]",
        "at_m = [1.01, 0.25]\n\n[[loads]]",
    );
    assert_invalid(&s, "probes[0].at_m", "[1.01, 0.25]", "1.01", |p| {
        matches!(p, Problem::OutsidePanel { panel, length_m, width_m }
            if panel == "board" && *length_m == 1.0 && *width_m == 0.5)
    });
}

#[test]
fn load_point_below_the_panel_is_rejected() {
    let s = edit("at_m = [1.0, 0.25]\nforce_n", "at_m = [1.0, -0.001]\nforce_n");
    assert_invalid(&s, "loads[0].at_m", "[1.0, -0.001]", "-0.001", |p| {
        matches!(p, Problem::OutsidePanel { .. })
    });
}

#[test]
fn points_within_a_nanometre_of_the_edge_are_accepted() {
    // Tolerance 1e-9 m: 0.5e-9 outside is accepted, 2e-9 outside is rejected.
    let inside = accepts(&edit(
        "at_m = [1.0, 0.25]\n\n[[loads]]",
        "at_m = [1.0000000005, -0.0000000005]\n\n[[loads]]",
    ));
    assert_eq!(inside.probes[0].at_m, [1.000_000_000_5, -0.000_000_000_5]);
    let s = edit(
        "at_m = [1.0, 0.25]\n\n[[loads]]",
        "at_m = [1.000000002, 0.25]\n\n[[loads]]",
    );
    assert!(matches!(error(&s), ScenarioError::Invalid { .. }));
}

#[test]
fn zero_elements_are_rejected() {
    let s = edit("elements = [2, 3]", "elements = [0, 3]");
    assert_invalid(&s, "panels[1].elements", "[0, 3]", "[0, 3]", |p| {
        *p == Problem::Zero
    });
}

#[test]
fn more_than_200_elements_per_side_are_rejected() {
    let s = edit("elements = [4, 2]", "elements = [4, 201]");
    assert_invalid(&s, "panels[0].elements", "[4, 201]", "201", |p| {
        *p == Problem::TooMany { max: 200 }
    });
    accepts(&edit("elements = [4, 2]", "elements = [200, 2]"));
}

#[test]
fn nan_is_rejected() {
    let s = edit("thickness_m = 0.01", "thickness_m = nan");
    assert_invalid(&s, "panels[0].thickness_m", "nan", "nan", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn nan_poisson_ratio_is_rejected() {
    let s = edit("poisson_ratio = 0.3", "poisson_ratio = nan");
    assert_invalid(&s, "materials[0].poisson_ratio", "nan", "nan", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn infinite_force_component_is_rejected() {
    let s = edit("force_n = [1.0, 0.0, 0.0]", "force_n = [1.0, inf, 0.0]");
    assert_invalid(&s, "loads[1].force_n", "[1.0, inf, 0.0]", "inf", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn infinite_origin_is_rejected() {
    let s = edit("origin_m = [1.0, 0.0, 0.0]", "origin_m = [1.0, 0.0, -inf]");
    assert_invalid(&s, "panels[1].origin_m", "[1.0, 0.0, -inf]", "-inf", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn nan_moment_is_rejected() {
    let s = edit("moment_n_m = 2.5", "moment_n_m = nan");
    assert_invalid(&s, "loads[2].moment_n_m", "nan", "nan", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn nan_gravity_is_rejected() {
    let s = edit("[0.0, 0.0, -9.81]", "[0.0, nan, -9.81]");
    assert_invalid(
        &s,
        "loads[3].acceleration_m_s2",
        "[0.0, nan, -9.81]",
        "nan",
        |p| *p == Problem::NotFinite,
    );
}

#[test]
fn unknown_edge_name_lists_the_edges() {
    let s = edit("edge = \"x-min\"", "edge = \"left\"");
    assert_invalid(
        &s,
        "supports[0].edge",
        "\"left\"",
        "left",
        |p| matches!(p, Problem::UnknownChoice { expected } if *expected == ["x-min", "x-max", "y-min", "y-max"]),
    );
}

#[test]
fn unknown_edge_on_a_load_is_rejected() {
    let s = edit("edge = \"y-max\"", "edge = \"z-max\"");
    assert_invalid(&s, "loads[2].edge", "\"z-max\"", "z-max", |p| {
        matches!(p, Problem::UnknownChoice { .. })
    });
}

#[test]
fn support_kind_other_than_clamped_is_rejected() {
    let s = edit("kind = \"clamped\"", "kind = \"pinned\"");
    assert_invalid(
        &s,
        "supports[0].kind",
        "\"pinned\"",
        "pinned",
        |p| matches!(p, Problem::UnknownChoice { expected } if *expected == ["clamped"]),
    );
}

#[test]
fn scenario_without_panels_is_rejected() {
    let s = "schema_version = 1\nname = \"empty\"\n\n[[materials]]\nname = \"steel\"\n\
             youngs_modulus_pa = 210e9\npoisson_ratio = 0.3\ndensity_kg_m3 = 7850.0\n";
    let e = error(s);
    assert_eq!(
        e,
        ScenarioError::NoPanels {
            origin: "scenario.toml".into()
        }
    );
    assert!(e.to_string().contains("at least one panel"), "{e}");
}

#[test]
fn axis_longer_than_one_by_more_than_1e9_is_rejected() {
    // |[1, 0, 1e-4]| = sqrt(1 + 1e-8) = 1 + 5e-9: beyond the 1e-9 tolerance; not normalised.
    let s = edit("x_axis = [1.0, 0.0, 0.0]", "x_axis = [1.0, 0.0, 1e-4]");
    assert_invalid(
        &s,
        "panels[1].x_axis",
        "[1.0, 0.0, 0.0001]",
        "x_axis",
        |p| matches!(p, Problem::NotUnit { norm } if (norm - 1.0 - 5e-9).abs() < 1e-12),
    );
}

#[test]
fn zero_axis_is_rejected() {
    let s = edit("y_axis = [0.0, 0.0, 1.0]", "y_axis = [0.0, 0.0, 0.0]");
    assert_invalid(
        &s,
        "panels[1].y_axis",
        "[0.0, 0.0, 0.0]",
        "y_axis",
        |p| matches!(p, Problem::NotUnit { norm } if *norm == 0.0),
    );
}

#[test]
fn non_orthogonal_axes_are_rejected() {
    // y = [0.6, 0, 0.8] is a unit vector with x·y = 0.6.
    let s = edit("y_axis = [0.0, 0.0, 1.0]", "y_axis = [0.6, 0.0, 0.8]");
    assert_invalid(
        &s,
        "panels[1].y_axis",
        "[0.6, 0.0, 0.8]",
        "y_axis",
        |p| matches!(p, Problem::NotOrthogonal { dot } if (dot - 0.6).abs() < 1e-15),
    );
}

#[test]
fn axes_orthogonal_within_1e9_are_accepted_unchanged() {
    let s = accepts(&edit("y_axis = [0.0, 0.0, 1.0]", "y_axis = [1e-10, 0.0, 1.0]"));
    assert_eq!(s.panels[1].y_axis, [1e-10, 0.0, 1.0]);
}

#[test]
fn zero_modes_are_rejected() {
    let s = edit("modes = 4", "modes = 0");
    assert_invalid(&s, "analysis.modes", "0", "modes", |p| *p == Problem::Zero);
}

#[test]
fn zero_load_steps_are_rejected() {
    let s = edit("load_steps = 2", "load_steps = 0");
    assert_invalid(&s, "analysis.load_steps", "0", "load_steps", |p| {
        *p == Problem::Zero
    });
}

#[test]
fn the_tuned_pids_rolloff_needs_a_positive_corner_and_damping_and_round_trips() {
    // `[tuning.rolloff]` (issue 13): frequency_hz is required and positive, damping_ratio
    // positive (default 1/√2); the table survives the scenario's own serialisation.
    let missing = format!("{BASE}\n[tuning.rolloff]\ndamping_ratio = 0.7\n");
    let message = error(&missing).to_string();
    assert!(message.contains("tuning.rolloff.frequency_hz"), "{message}");
    let negative = format!("{BASE}\n[tuning.rolloff]\nfrequency_hz = -5.0\n");
    let message = error(&negative).to_string();
    assert!(message.contains("tuning.rolloff.frequency_hz = -5"), "{message}");
    let zero_damping = format!("{BASE}\n[tuning.rolloff]\nfrequency_hz = 5.0\ndamping_ratio = 0.0\n");
    let message = error(&zero_damping).to_string();
    assert!(message.contains("tuning.rolloff.damping_ratio"), "{message}");
    let good = format!("{BASE}\n[tuning.rolloff]\nfrequency_hz = 5.88\n");
    let scenario = quell_scenario::Scenario::from_toml_str(&good, "scenario.toml").unwrap();
    let r = scenario.study.tuning.rolloff.expect("a roll-off");
    assert_eq!(r.frequency_hz, 5.88);
    assert_eq!(r.damping_ratio, std::f64::consts::FRAC_1_SQRT_2);
    let again = quell_scenario::Scenario::from_toml_str(&scenario.to_toml_string(), "again").unwrap();
    assert_eq!(again.study.tuning.rolloff, scenario.study.tuning.rolloff);
}
