//! `[[patches]]` and voltage loads: the values and defaults parsed, the round trip, and one
//! rejection per rule (unknown kinds and names, keys of another kind, non-positive sizes and
//! constants, the voltage window, non-finite numbers, unknown keys). Each error must name the
//! key path, the value and its line (from a plain text search of the edited source).

mod common;

use common::{accepts, assert_invalid, assert_missing, error, line_of};
use quell_scenario::{
    CatalogOverrides, PatchElectrode, PatchKind, Problem, Role, Scenario, ScenarioError, Side, TimeFunction,
};

/// A valid scenario with a catalog actuator, a custom d31 sensor, a custom interdigitated
/// exciter patch (spelled `disturbance`, the older name) and two voltage loads; tests edit one snippet of it.
const BASE: &str = r#"schema_version = 1
name = "patched"

[analysis]
modes = 4

[[materials]]
name = "canvas"
youngs_modulus_pa = 64.64e9
poisson_ratio = 0.3
density_kg_m3 = 1865.0

[[materials]]
name = "pzt"
youngs_modulus_pa = 62e9
poisson_ratio = 0.31
density_kg_m3 = 7800.0

[[panels]]
name = "board"
length_m = 0.66
width_m = 0.48
thickness_m = 0.00108
material = "canvas"
elements = [8, 6]

[[supports]]
panel = "board"
edge = "x-min"
kind = "clamped"

[[patches]]
name = "act-root-1"
kind = "M5628-P1"
role = "actuator"
panel = "board"
side = "top"
center_m = [0.040, 0.140]
angle_deg = 0.0

[[patches]]
name = "sense-root"
kind = "custom"
role = "sensor"
panel = "board"
side = "bottom"
center_m = [0.040, 0.340]
length_m = 0.03
width_m = 0.01
material = "pzt"
electrode = "through-thickness"
thickness_m = 0.0002
d31_m_per_v = 1.9e-10
capacitance_f = 12e-9

[[patches]]
name = "shaker"
kind = "custom"
role = "disturbance"
panel = "board"
side = "top"
center_m = [0.3, 0.24]
angle_deg = 90.0
length_m = 0.085
width_m = 0.057
material = "pzt"
electrode = "interdigitated"
thickness_m = 0.0003
d33_m_per_v = 4.6e-10
finger_spacing_m = 0.0005
capacitance_f = 46e-9
min_voltage_v = -200.0
max_voltage_v = 800.0

[[loads]]
label = "bias"
kind = "voltage"
patch = "act-root-1"
volts = 500.0

[[loads]]
kind = "voltage"
patch = "shaker"
volts = 150.0
time = { kind = "sine", frequency_hz = 2.36 }
"#;

/// `BASE` with its only occurrence of `old` replaced by `new`.
fn edit(old: &str, new: &str) -> String {
    common::edit_in(BASE, old, new)
}

/// The line of the `[[patches]]` header of the patch named `name`.
fn patch_header(source: &str, name: &str) -> usize {
    line_of(source, &format!("name = \"{name}\"")) - 1
}

// ---- values, defaults and round trip ----

#[test]
fn base_parses_to_the_values_written() {
    let s = accepts(BASE);
    assert_eq!(s.patches.len(), 3);
    let act = s.patch("act-root-1").expect("patch");
    assert_eq!(
        act.kind,
        PatchKind::Catalog {
            part: "M5628-P1".to_owned(),
            overrides: CatalogOverrides::default()
        }
    );
    assert_eq!((act.role, act.side), (Role::Actuator, Side::Top));
    assert_eq!(act.panel, "board");
    assert_eq!(act.center_m, [0.04, 0.14]);
    let PatchKind::Custom(sensor) = &s.patches[1].kind else {
        panic!("custom")
    };
    assert_eq!(s.patches[1].side, Side::Bottom);
    assert_eq!(
        (sensor.length_m, sensor.width_m, sensor.thickness_m),
        (0.03, 0.01, 0.0002)
    );
    assert_eq!(sensor.material, "pzt");
    assert_eq!(
        sensor.electrode,
        PatchElectrode::ThroughThickness { d31_m_per_v: 1.9e-10 }
    );
    assert_eq!(sensor.capacitance_f, 12e-9);
    let shaker = &s.patches[2];
    assert_eq!(shaker.role, Role::Exciter);
    assert_eq!(shaker.angle_deg, 90.0);
    assert_eq!((shaker.min_voltage_v, shaker.max_voltage_v), (-200.0, 800.0));
    let PatchKind::Custom(custom) = &shaker.kind else {
        panic!("custom")
    };
    assert_eq!(
        custom.electrode,
        PatchElectrode::Interdigitated {
            d33_m_per_v: 4.6e-10,
            finger_spacing_m: 0.0005
        }
    );
    assert_eq!(s.voltage_loads.len(), 2);
    assert!(s.loads.is_empty(), "voltage loads are not mechanical loads");
    assert_eq!(s.voltage_loads[0].label.as_deref(), Some("bias"));
    assert_eq!(
        (s.voltage_loads[0].patch.as_str(), s.voltage_loads[0].volts),
        ("act-root-1", 500.0)
    );
    assert_eq!(s.voltage_loads[0].time, TimeFunction::Constant);
    assert_eq!(
        s.voltage_loads[1].time,
        TimeFunction::Sine {
            frequency_hz: 2.36,
            phase_deg: 0.0,
            start_s: 0.0
        }
    );
}

#[test]
fn omitted_patch_keys_get_their_documented_defaults() {
    let s = accepts(BASE);
    let sensor = &s.patches[1];
    assert_eq!(sensor.angle_deg, 0.0);
    assert_eq!((sensor.min_voltage_v, sensor.max_voltage_v), (-500.0, 1500.0));
    assert_eq!(sensor.package_thickness_m, None);
}

#[test]
fn catalog_overrides_are_kept() {
    let s = accepts(&edit(
        "angle_deg = 0.0\n",
        "angle_deg = 0.0\nactive_thickness_m = 0.00018\npackage_thickness_m = 0.0003\n\
         d33_m_per_v = 4.0e-10\nfinger_spacing_m = 0.00052\ncapacitance_f = 4.7e-9\n",
    ));
    assert_eq!(
        s.patches[0].kind,
        PatchKind::Catalog {
            part: "M5628-P1".to_owned(),
            overrides: CatalogOverrides {
                active_thickness_m: Some(0.00018),
                d33_m_per_v: Some(4.0e-10),
                finger_spacing_m: Some(0.00052),
                capacitance_f: Some(4.7e-9),
            }
        }
    );
    assert_eq!(s.patches[0].package_thickness_m, Some(0.0003));
}

#[test]
fn the_second_catalog_part_is_accepted() {
    let s = accepts(&edit("kind = \"M5628-P1\"", "kind = \"M4312-P1\""));
    assert!(matches!(
        &s.patches[0].kind,
        PatchKind::Catalog { part, .. } if part == "M4312-P1"
    ));
}

#[test]
fn patches_and_voltage_loads_round_trip() {
    let s = accepts(&edit(
        "angle_deg = 0.0\n",
        "angle_deg = 0.0\nactive_thickness_m = 0.00018\npackage_thickness_m = 0.0003\n",
    ));
    let text = s.to_toml_string();
    let back = Scenario::from_toml_str(&text, "round-trip.toml").unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(back, s);
}

#[test]
fn exciter_and_its_older_name_disturbance_read_the_same() {
    let old = accepts(BASE);
    let new = accepts(&edit("role = \"disturbance\"", "role = \"exciter\""));
    assert_eq!(old.patches[2].role, Role::Exciter);
    assert_eq!(new, old);
    // Files are written with the canonical word only.
    let text = old.to_toml_string();
    assert!(text.contains("role = \"exciter\""), "{text}");
    assert!(!text.contains("disturbance"), "{text}");
}

// ---- names, kinds and references ----

#[test]
fn unknown_patch_kind_lists_the_accepted_ones() {
    let s = edit("kind = \"M5628-P1\"", "kind = \"M8557-P1\"");
    assert_invalid(
        &s,
        "patches[0].kind",
        "\"M8557-P1\"",
        "M8557",
        |p| matches!(p, Problem::UnknownChoice { expected } if *expected == ["M5628-P1", "M4312-P1", "custom"]),
    );
    assert!(
        error(&s)
            .to_string()
            .contains("\"M5628-P1\", \"M4312-P1\", \"custom\"")
    );
}

#[test]
fn unknown_role_is_rejected() {
    let s = edit("role = \"sensor\"", "role = \"observer\"");
    assert_invalid(
        &s,
        "patches[1].role",
        "\"observer\"",
        "observer",
        |p| matches!(p, Problem::UnknownChoice { expected } if *expected == ["actuator", "sensor", "exciter"]),
    );
}

#[test]
fn unknown_side_is_rejected() {
    let s = edit("side = \"bottom\"", "side = \"underneath\"");
    assert_invalid(
        &s,
        "patches[1].side",
        "\"underneath\"",
        "underneath",
        |p| matches!(p, Problem::UnknownChoice { expected } if *expected == ["top", "bottom"]),
    );
}

#[test]
fn unknown_electrode_is_rejected() {
    let s = edit("electrode = \"interdigitated\"", "electrode = \"ide\"");
    assert_invalid(
        &s,
        "patches[2].electrode",
        "\"ide\"",
        "\"ide\"",
        |p| matches!(p, Problem::UnknownChoice { expected } if *expected == ["interdigitated", "through-thickness"]),
    );
}

#[test]
fn patch_on_unknown_panel_is_rejected() {
    let s = edit(
        "name = \"act-root-1\"\nkind = \"M5628-P1\"\nrole = \"actuator\"\npanel = \"board\"",
        "name = \"act-root-1\"\nkind = \"M5628-P1\"\nrole = \"actuator\"\npanel = \"board-9\"",
    );
    assert_invalid(
        &s,
        "patches[0].panel",
        "\"board-9\"",
        "board-9",
        |p| matches!(p, Problem::UnknownPanel { known } if known == &["board"]),
    );
}

#[test]
fn custom_patch_of_unknown_material_is_rejected() {
    let s = edit(
        "material = \"pzt\"\nelectrode = \"through",
        "material = \"pvdf\"\nelectrode = \"through",
    );
    assert_invalid(
        &s,
        "patches[1].material",
        "\"pvdf\"",
        "pvdf",
        |p| matches!(p, Problem::UnknownMaterial { known } if known == &["canvas", "pzt"]),
    );
}

#[test]
fn duplicate_patch_name_points_at_the_first() {
    let s = edit("name = \"shaker\"", "name = \"act-root-1\"");
    let line = line_of(&s, "role = \"disturbance\"") - 2;
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, value, problem, line: Some(l), .. }
            if path == "patches[2].name" && value == "\"act-root-1\"" && *l == line
            && **problem == Problem::Duplicate { first: "patches[0].name".into() }),
        "{e:?}"
    );
}

#[test]
fn empty_patch_name_is_rejected() {
    let s = edit("name = \"shaker\"", "name = \"\"");
    assert_invalid(&s, "patches[2].name", "\"\"", "name = \"\"", |p| {
        *p == Problem::Empty
    });
}

#[test]
fn patch_centre_outside_its_panel_is_rejected() {
    // The board is 0.66 x 0.48 m; only the centre is checked here, the footprint in the FE.
    let s = edit("center_m = [0.3, 0.24]", "center_m = [0.3, 0.49]");
    assert_invalid(&s, "patches[2].center_m", "[0.3, 0.49]", "0.49", |p| {
        matches!(p, Problem::OutsidePanel { panel, length_m, width_m }
            if panel == "board" && *length_m == 0.66 && *width_m == 0.48)
    });
}

// ---- keys of the kind ----

#[test]
fn custom_patch_missing_a_required_key_names_it() {
    // Each required key of the two custom patches, removed in turn.
    let cases = [
        ("length_m = 0.03\n", "patches[1].length_m", "sense-root"),
        ("width_m = 0.01\n", "patches[1].width_m", "sense-root"),
        (
            "material = \"pzt\"\nelectrode = \"through",
            "patches[1].material",
            "sense-root",
        ),
        (
            "electrode = \"through-thickness\"\n",
            "patches[1].electrode",
            "sense-root",
        ),
        ("thickness_m = 0.0002\n", "patches[1].thickness_m", "sense-root"),
        ("d31_m_per_v = 1.9e-10\n", "patches[1].d31_m_per_v", "sense-root"),
        (
            "capacitance_f = 12e-9\n",
            "patches[1].capacitance_f",
            "sense-root",
        ),
        ("d33_m_per_v = 4.6e-10\n", "patches[2].d33_m_per_v", "shaker"),
        (
            "finger_spacing_m = 0.0005\n",
            "patches[2].finger_spacing_m",
            "shaker",
        ),
    ];
    for (snippet, path, name) in cases {
        let replacement = if snippet.starts_with("material") {
            "electrode = \"through"
        } else {
            ""
        };
        let s = edit(snippet, replacement);
        assert_missing(&s, path, patch_header(&s, name));
    }
}

#[test]
fn catalog_patch_with_a_custom_only_key_is_rejected() {
    let s = edit("angle_deg = 0.0\n", "angle_deg = 0.0\nlength_m = 0.056\n");
    assert_invalid(&s, "patches[0].length_m", "0.056", "0.056", |p| {
        *p == Problem::OnlyWith {
            condition: "kind = \"custom\"",
        }
    });
    assert!(
        error(&s)
            .to_string()
            .contains("only allowed with kind = \"custom\"")
    );
}

#[test]
fn catalog_patch_with_an_electrode_is_rejected() {
    let s = edit(
        "angle_deg = 0.0\n",
        "angle_deg = 0.0\nelectrode = \"interdigitated\"\n",
    );
    let line = line_of(&s, "angle_deg = 0.0") + 1;
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, problem, line: Some(l), .. }
            if path == "patches[0].electrode" && *l == line
            && matches!(**problem, Problem::OnlyWith { .. })),
        "{e:?}"
    );
}

#[test]
fn d31_on_an_interdigitated_patch_is_rejected() {
    let s = edit(
        "finger_spacing_m = 0.0005\n",
        "finger_spacing_m = 0.0005\nd31_m_per_v = 1e-10\n",
    );
    assert_invalid(
        &s,
        "patches[2].d31_m_per_v",
        "1e-10",
        "d31_m_per_v = 1e-10",
        |p| matches!(p, Problem::OnlyWith { condition } if condition.contains("through-thickness")),
    );
}

#[test]
fn d33_on_a_through_thickness_patch_is_rejected() {
    let s = edit(
        "d31_m_per_v = 1.9e-10\n",
        "d31_m_per_v = 1.9e-10\nd33_m_per_v = 3e-10\n",
    );
    assert_invalid(
        &s,
        "patches[1].d33_m_per_v",
        "3e-10",
        "3e-10",
        |p| matches!(p, Problem::OnlyWith { condition } if condition.contains("interdigitated")),
    );
}

#[test]
fn active_thickness_on_a_custom_patch_is_rejected() {
    let s = edit(
        "thickness_m = 0.0002\n",
        "thickness_m = 0.0002\nactive_thickness_m = 0.0002\n",
    );
    assert_invalid(
        &s,
        "patches[1].active_thickness_m",
        "0.0002",
        "active_thickness_m",
        |p| matches!(p, Problem::OnlyWith { condition } if condition.contains("thickness_m")),
    );
}

#[test]
fn unknown_key_in_a_patch_is_named_with_its_line() {
    let s = edit("angle_deg = 90.0\n", "angle_deg = 90.0\nfibre_angle = 45.0\n");
    let e = error(&s);
    let line = line_of(&s, "fibre_angle");
    assert!(
        matches!(&e, ScenarioError::UnknownKey { path, line: Some(l), expected, .. }
            if path == "patches[2].fibre_angle" && *l == line
            && expected.iter().any(|k| k == "angle_deg")),
        "{e:?}"
    );
    assert!(e.to_string().contains(&format!("(line {line})")), "{e}");
}

// ---- positive sizes and constants ----

#[test]
fn non_positive_sizes_thicknesses_and_constants_are_rejected() {
    // One key at a time, each set to zero or a negative value; the message names key and value.
    let cases = [
        (
            "length_m = 0.085",
            "length_m = -0.085",
            "patches[2].length_m",
            "-0.085",
        ),
        (
            "width_m = 0.057",
            "width_m = -0.057",
            "patches[2].width_m",
            "-0.057",
        ),
        (
            "thickness_m = 0.0003",
            "thickness_m = -0.0003",
            "patches[2].thickness_m",
            "-0.0003",
        ),
        (
            "d33_m_per_v = 4.6e-10",
            "d33_m_per_v = -4.6e-10",
            "patches[2].d33_m_per_v",
            "-4.6e-10",
        ),
        (
            "finger_spacing_m = 0.0005",
            "finger_spacing_m = 0.0",
            "patches[2].finger_spacing_m",
            "0.0",
        ),
        (
            "capacitance_f = 46e-9",
            "capacitance_f = 0.0",
            "patches[2].capacitance_f",
            "0.0",
        ),
        (
            "d31_m_per_v = 1.9e-10",
            "d31_m_per_v = 0.0",
            "patches[1].d31_m_per_v",
            "0.0",
        ),
    ];
    for (old, new, path, value) in cases {
        let s = edit(old, new);
        assert_invalid(&s, path, value, new, |p| *p == Problem::NotPositive);
    }
}

#[test]
fn non_positive_catalog_overrides_are_rejected() {
    let cases = [
        ("active_thickness_m = 0.0", "patches[0].active_thickness_m", "0.0"),
        (
            "package_thickness_m = -0.0003",
            "patches[0].package_thickness_m",
            "-0.0003",
        ),
        ("d33_m_per_v = 0.0", "patches[0].d33_m_per_v", "0.0"),
        (
            "finger_spacing_m = -0.0005",
            "patches[0].finger_spacing_m",
            "-0.0005",
        ),
        ("capacitance_f = 0.0", "patches[0].capacitance_f", "0.0"),
    ];
    for (line, path, value) in cases {
        let s = edit("angle_deg = 0.0\n", &format!("angle_deg = 0.0\n{line}\n"));
        assert_invalid(&s, path, value, line, |p| *p == Problem::NotPositive);
    }
}

#[test]
fn package_thinner_than_the_active_layer_is_rejected() {
    let s = edit(
        "capacitance_f = 12e-9\n",
        "capacitance_f = 12e-9\npackage_thickness_m = 0.0001\n",
    );
    assert_invalid(
        &s,
        "patches[1].package_thickness_m",
        "0.0001",
        "package_thickness_m",
        |p| {
            matches!(p, Problem::NotInOrder { relation: "at least", other_key, other }
            if other_key == "patches[1].thickness_m" && other == "0.0002")
        },
    );
    accepts(&edit(
        "capacitance_f = 12e-9\n",
        "capacitance_f = 12e-9\npackage_thickness_m = 0.0002\n",
    ));
}

// ---- non-finite numbers ----

#[test]
fn nan_centre_is_rejected() {
    let s = edit("center_m = [0.040, 0.140]", "center_m = [nan, 0.140]");
    assert_invalid(&s, "patches[0].center_m", "[nan, 0.14]", "nan", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn infinite_angle_is_rejected() {
    let s = edit("angle_deg = 90.0", "angle_deg = inf");
    assert_invalid(&s, "patches[2].angle_deg", "inf", "inf", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn nan_d31_is_rejected() {
    let s = edit("d31_m_per_v = 1.9e-10", "d31_m_per_v = nan");
    assert_invalid(&s, "patches[1].d31_m_per_v", "nan", "nan", |p| {
        *p == Problem::NotFinite
    });
}

#[test]
fn nan_volts_are_rejected() {
    let s = edit("volts = 500.0", "volts = nan");
    assert_invalid(&s, "loads[0].volts", "nan", "nan", |p| *p == Problem::NotFinite);
}

#[test]
fn infinite_voltage_limit_is_rejected() {
    let s = edit("max_voltage_v = 800.0", "max_voltage_v = inf");
    assert_invalid(&s, "patches[2].max_voltage_v", "inf", "inf", |p| {
        *p == Problem::NotFinite
    });
}

// ---- voltage window and voltage loads ----

#[test]
fn voltage_window_with_min_not_below_max_is_rejected() {
    let s = edit("min_voltage_v = -200.0", "min_voltage_v = 800.0");
    assert_invalid(&s, "patches[2].min_voltage_v", "800.0", "min_voltage_v", |p| {
        matches!(p, Problem::NotInOrder { relation: "less than", other_key, other }
            if other_key == "patches[2].max_voltage_v" && other == "800.0")
    });
}

#[test]
fn voltage_above_the_default_window_is_rejected() {
    // Default window of MFC P1: -500 ... +1500 V; 1500 V itself is accepted.
    let s = edit("volts = 500.0", "volts = 1500.1");
    assert_invalid(&s, "loads[0].volts", "1500.1", "1500.1", |p| {
        matches!(p, Problem::OutsideVoltageWindow { patch, reached_v, window_v }
            if patch == "act-root-1" && *reached_v == 1500.1 && *window_v == [-500.0, 1500.0])
    });
    accepts(&edit("volts = 500.0", "volts = 1500.0"));
}

#[test]
fn voltage_below_the_default_window_is_rejected() {
    let s = edit("volts = 500.0", "volts = -600.0");
    assert_invalid(
        &s,
        "loads[0].volts",
        "-600.0",
        "-600.0",
        |p| matches!(p, Problem::OutsideVoltageWindow { reached_v, .. } if *reached_v == -600.0),
    );
    accepts(&edit("volts = 500.0", "volts = -500.0"));
}

#[test]
fn voltage_outside_a_custom_window_is_rejected() {
    let s = edit("volts = 150.0", "volts = 900.0");
    assert_invalid(
        &s,
        "loads[1].volts",
        "900.0",
        "900.0",
        |p| matches!(p, Problem::OutsideVoltageWindow { window_v, .. } if *window_v == [-200.0, 800.0]),
    );
}

#[test]
fn sine_voltage_is_checked_at_both_extremes() {
    // 150 V x sin reaches -150 V, inside [-200, 800]; 300 V x sin reaches -300 V, outside.
    let s = edit("volts = 150.0", "volts = 300.0");
    assert_invalid(
        &s,
        "loads[1].volts",
        "300.0",
        "300.0",
        |p| matches!(p, Problem::OutsideVoltageWindow { reached_v, .. } if *reached_v == -300.0),
    );
    assert!(error(&s).to_string().contains("reaches -300.0 V"));
}

#[test]
fn table_voltage_is_checked_at_its_largest_factor() {
    // 500 V x factor 3.5 = 1750 V > 1500 V.
    let s = edit(
        "volts = 500.0",
        "volts = 500.0\ntime = { kind = \"table\", t_s = [0.0, 1.0], factor = [1.0, 3.5] }",
    );
    assert_invalid(
        &s,
        "loads[0].volts",
        "500.0",
        "volts = 500.0",
        |p| matches!(p, Problem::OutsideVoltageWindow { reached_v, .. } if *reached_v == 1750.0),
    );
}

#[test]
fn voltage_load_on_unknown_patch_is_rejected() {
    let s = edit("patch = \"shaker\"", "patch = \"shaker-2\"");
    assert_invalid(
        &s,
        "loads[1].patch",
        "\"shaker-2\"",
        "shaker-2",
        |p| matches!(p, Problem::UnknownPatch { known } if known == &["act-root-1", "sense-root", "shaker"]),
    );
    assert!(error(&s).to_string().contains("no such patch"));
}

#[test]
fn voltage_load_on_a_sensor_is_rejected() {
    let s = edit("patch = \"shaker\"", "patch = \"sense-root\"");
    assert_invalid(
        &s,
        "loads[1].patch",
        "\"sense-root\"",
        "patch = \"sense-root\"",
        |p| {
            *p == Problem::SensorDriven {
                patch: "sense-root".into(),
            }
        },
    );
}

#[test]
fn voltage_load_without_volts_is_rejected() {
    let s = edit("volts = 150.0\n", "");
    let header = line_of(&s, "patch = \"shaker\"") - 2;
    assert_missing(&s, "loads[1].volts", header);
}

#[test]
fn panel_key_on_a_voltage_load_is_rejected() {
    let s = edit("volts = 500.0\n", "volts = 500.0\npanel = \"wing\"\n");
    assert_invalid(&s, "loads[0].panel", "\"wing\"", "wing", |p| {
        matches!(
            p,
            Problem::NotForKind {
                kind: "voltage",
                item: "loads",
                ..
            }
        )
    });
}

#[test]
fn volts_on_a_gravity_load_are_rejected() {
    let s = edit(
        "[[loads]]\nlabel = \"bias\"",
        "[[loads]]\nkind = \"gravity\"\nacceleration_m_s2 = [0.0, 0.0, -9.81]\nvolts = 5.0\n\n\
         [[loads]]\nlabel = \"bias\"",
    );
    assert_invalid(&s, "loads[0].volts", "5.0", "volts = 5.0", |p| {
        matches!(p, Problem::NotForKind { kind: "gravity", .. })
    });
}

#[test]
fn labels_are_unique_across_mechanical_and_voltage_loads() {
    let s = edit(
        "[[loads]]\nlabel = \"bias\"",
        "[[loads]]\nlabel = \"bias\"\nkind = \"gravity\"\nacceleration_m_s2 = [0.0, 0.0, -9.81]\n\n\
         [[loads]]\nlabel = \"bias\"",
    );
    let e = error(&s);
    assert!(
        matches!(&e, ScenarioError::Invalid { path, problem, .. }
            if path == "loads[1].label"
            && **problem == Problem::Duplicate { first: "loads[0].label".into() }),
        "{e:?}"
    );
}
