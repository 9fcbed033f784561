//! Valid scenarios: the schema example, the embedded scenarios and a file using every optional
//! key parse to the values written, get their documented defaults, and round-trip through
//! `to_toml_string`.

use quell_scenario::{Analysis, Edge, Elasticity, LoadKind, Scenario, SupportKind, embedded};

/// The schema example of the design brief, verbatim.
const SCHEMA_EXAMPLE: &str = r#"
schema_version = 1
name = "square-cantilever"

[[materials]]
name = "steel"
youngs_modulus_pa = 210e9        # isotropic; orthotropic layers use e1_pa, e2_pa, nu12, g12_pa
poisson_ratio = 0.3
density_kg_m3 = 7850.0

[[panels]]
name = "board"
length_m = 1.0                   # along x, away from the clamp
width_m = 1.0                    # along y
thickness_m = 0.01
material = "steel"
elements = [8, 8]                # along x, along y
origin_m = [0.0, 0.0, 0.0]       # optional

[[supports]]
panel = "board"
edge = "x-min"                   # x-min | x-max | y-min | y-max
kind = "clamped"

[[probes]]
name = "tip"
panel = "board"
at_m = [1.0, 0.5]                # panel coordinates

[[loads]]
kind = "point-force"             # point-force | edge-force | edge-moment | gravity
panel = "board"
at_m = [1.0, 0.5]
force_n = [0.0, 0.0, -1.0]
"#;

/// Every optional key and extension: orthotropic material, a panel in the XZ plane, a tilted
/// panel, `[analysis]`, labels and all four load kinds.
const FULL: &str = r#"
schema_version = 1
name = "everything"
description = "uses every key"

[analysis]
modes = 6
load_steps = 25

[[materials]]
name = "steel"
youngs_modulus_pa = 210e9
poisson_ratio = 0.3
density_kg_m3 = 7850.0

[[materials]]
name = "mfc"
e1_pa = 30.336e9
e2_pa = 15.857e9
nu12 = 0.31
g12_pa = 5.515e9
density_kg_m3 = 5440.0

[[panels]]
name = "board"
length_m = 1.0
width_m = 0.5
thickness_m = 0.01
material = "steel"
elements = [4, 2]

[[panels]]
name = "wall"
length_m = 0.4
width_m = 0.2
thickness_m = 0.002
material = "mfc"
elements = [2, 3]
origin_m = [1.0, 0.0, 0.0]
x_axis = [1.0, 0.0, 0.0]
y_axis = [0.0, 0.0, 1.0]

[[panels]]
name = "tilted"
length_m = 0.3
width_m = 0.3
thickness_m = 0.003
material = "steel"
elements = [3, 3]
x_axis = [0.6, 0.0, 0.8]
y_axis = [0.0, 1.0, 0.0]

[[supports]]
panel = "board"
edge = "x-min"
kind = "clamped"

[[supports]]
panel = "wall"
edge = "y-max"
kind = "clamped"

[[probes]]
name = "tip"
panel = "board"
at_m = [1.0, 0.25]

[[loads]]
label = "tip-load"
kind = "point-force"
panel = "board"
at_m = [1.0, 0.25]
force_n = [0.0, 0.0, -1.0]

[[loads]]
kind = "edge-force"
panel = "wall"
edge = "x-max"
force_n = [1.0, 0.0, 0.0]

[[loads]]
label = "bend"
kind = "edge-moment"
panel = "board"
edge = "y-max"
moment_n_m = 2.5

[[loads]]
kind = "gravity"
acceleration_m_s2 = [0.0, 0.0, -9.81]
"#;

fn parse(source: &str) -> Scenario {
    Scenario::from_toml_str(source, "test.toml").unwrap_or_else(|e| panic!("{e}"))
}

fn round_trip(s: &Scenario) -> Scenario {
    let text = s.to_toml_string();
    Scenario::from_toml_str(&text, "round-trip.toml").unwrap_or_else(|e| panic!("{e}\n--- written:\n{text}"))
}

#[test]
fn schema_example_parses_to_the_values_written() {
    let s = parse(SCHEMA_EXAMPLE);
    assert_eq!(s.name, "square-cantilever");
    assert_eq!(s.description, None);
    assert_eq!(s.materials.len(), 1);
    assert_eq!(
        s.materials[0].elasticity,
        Elasticity::Isotropic {
            youngs_modulus_pa: 210e9,
            poisson_ratio: 0.3
        }
    );
    assert_eq!(s.materials[0].density_kg_m3, 7850.0);
    let board = &s.panels[0];
    assert_eq!((board.length_m, board.width_m), (1.0, 1.0));
    assert_eq!(board.thickness_m, 0.01);
    assert_eq!(board.elements, [8, 8]);
    assert_eq!(s.supports[0].edge, Edge::XMin);
    assert_eq!(s.supports[0].kind, SupportKind::Clamped);
    assert_eq!(s.probe("tip").map(|p| p.at_m), Some([1.0, 0.5]));
    assert_eq!(
        s.loads[0].kind,
        LoadKind::PointForce {
            panel: "board".into(),
            at_m: [1.0, 0.5],
            force_n: [0.0, 0.0, -1.0]
        }
    );
    assert_eq!(s.loads[0].label, None);
}

#[test]
fn omitted_keys_get_their_documented_defaults() {
    let s = parse(SCHEMA_EXAMPLE);
    assert_eq!(
        s.analysis,
        Analysis {
            modes: 10,
            load_steps: 10
        }
    );
    let board = &s.panels[0];
    assert_eq!(board.origin_m, [0.0, 0.0, 0.0]);
    assert_eq!(board.x_axis, [1.0, 0.0, 0.0]);
    assert_eq!(board.y_axis, [0.0, 1.0, 0.0]);
}

#[test]
fn schema_example_round_trips() {
    let s = parse(SCHEMA_EXAMPLE);
    assert_eq!(round_trip(&s), s);
}

#[test]
fn every_optional_key_parses() {
    let s = parse(FULL);
    assert_eq!(s.description.as_deref(), Some("uses every key"));
    assert_eq!(
        s.analysis,
        Analysis {
            modes: 6,
            load_steps: 25
        }
    );
    assert_eq!(
        s.material("mfc").map(|m| m.elasticity),
        Some(Elasticity::Orthotropic {
            e1_pa: 30.336e9,
            e2_pa: 15.857e9,
            nu12: 0.31,
            g12_pa: 5.515e9
        })
    );
    let wall = s.panel("wall").expect("wall");
    assert_eq!(wall.origin_m, [1.0, 0.0, 0.0]);
    assert_eq!(wall.y_axis, [0.0, 0.0, 1.0]);
    assert_eq!(s.panel("tilted").map(|p| p.x_axis), Some([0.6, 0.0, 0.8]));
    let kinds: Vec<&str> = s
        .loads
        .iter()
        .map(|l| match l.kind {
            LoadKind::PointForce { .. } => "point-force",
            LoadKind::EdgeForce { .. } => "edge-force",
            LoadKind::EdgeMoment { .. } => "edge-moment",
            LoadKind::Gravity { .. } => "gravity",
        })
        .collect();
    assert_eq!(kinds, ["point-force", "edge-force", "edge-moment", "gravity"]);
    assert_eq!(s.loads[0].label.as_deref(), Some("tip-load"));
    assert_eq!(
        s.loads[2].kind,
        LoadKind::EdgeMoment {
            panel: "board".into(),
            edge: Edge::YMax,
            moment_n_m: 2.5
        }
    );
    assert_eq!(s.loads[3].kind.panel(), None);
}

#[test]
fn every_optional_key_round_trips() {
    let s = parse(FULL);
    assert_eq!(round_trip(&s), s);
}

#[test]
fn a_changed_value_survives_the_round_trip() {
    let mut s = parse(FULL);
    s.panels[0].thickness_m = 0.001_234_567_890_123_4;
    s.loads[1].label = Some("pull".into());
    assert_eq!(round_trip(&s), s);
}

#[test]
fn embedded_lists_the_five_scenarios() {
    assert_eq!(
        embedded::names(),
        [
            "single-board",
            "double-board",
            "square-cantilever",
            "strip",
            "wing"
        ]
    );
    assert!(embedded::get("nope").is_none());
}

#[test]
fn every_embedded_scenario_parses_and_is_named_as_listed() {
    for &name in embedded::names() {
        let source = embedded::get(name).expect("listed names resolve");
        let s = Scenario::from_toml_str(source, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.name, name);
        assert!(s.description.is_some(), "{name} has a description");
    }
}

#[test]
fn every_embedded_scenario_round_trips() {
    for &name in embedded::names() {
        let s = parse(embedded::get(name).expect("listed"));
        assert_eq!(round_trip(&s), s, "{name}");
    }
}

#[test]
fn single_board_is_table_1() {
    // Paper Table 1: 660 x 480 mm, 1865 kg/m^3, 64.64 GPa; clamped along the 480 mm edge.
    let s = parse(embedded::get("single-board").expect("embedded"));
    let board = &s.panels[0];
    assert_eq!((board.length_m, board.width_m), (0.66, 0.48));
    // The thickness is not in the paper (erratum 7): it is calibrated so that the model's first
    // frequency is Table 2's 2.3605 Hz, which crates/quell/tests/analysis_cli.rs checks.
    assert!(board.thickness_m > 0.9e-3 && board.thickness_m < 1.2e-3);
    assert_eq!(board.elements, [8, 6]);
    let material = s.material(&board.material).expect("material");
    assert_eq!(material.density_kg_m3, 1865.0);
    assert_eq!(
        material.elasticity,
        Elasticity::Isotropic {
            youngs_modulus_pa: 64.64e9,
            poisson_ratio: 0.3
        }
    );
    assert_eq!(s.supports.len(), 1);
    assert_eq!(s.supports[0].edge, Edge::XMin);
    assert_eq!(s.probe("tip").map(|p| p.at_m), Some([0.66, 0.24]));
    assert_eq!(s.probe("tip-corner").map(|p| p.at_m), Some([0.66, 0.0]));
    assert!(s.loads.is_empty());
}

#[test]
fn strip_is_an_aluminium_beam_with_a_tip_edge_force() {
    let s = parse(embedded::get("strip").expect("embedded"));
    let strip = &s.panels[0];
    assert_eq!(
        (strip.length_m, strip.width_m, strip.thickness_m),
        (1.0, 0.05, 0.005)
    );
    assert_eq!(strip.elements, [16, 1]);
    assert_eq!(
        s.materials[0].elasticity,
        Elasticity::Isotropic {
            youngs_modulus_pa: 70e9,
            poisson_ratio: 0.0
        }
    );
    assert_eq!(s.materials[0].density_kg_m3, 2700.0);
    assert!(matches!(
        s.loads[0].kind,
        LoadKind::EdgeForce { edge: Edge::XMax, force_n: [0.0, 0.0, f], .. } if f < 0.0
    ));
}

#[test]
fn square_cantilever_is_the_schema_example_with_a_description_and_label() {
    let embedded = parse(embedded::get("square-cantilever").expect("embedded"));
    let mut example = parse(SCHEMA_EXAMPLE);
    example.description = embedded.description.clone();
    example.loads[0].label = embedded.loads[0].label.clone();
    assert_eq!(embedded, example);
}
