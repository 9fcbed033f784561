//! `quell simulate` and patch scenarios end to end: outputs, invalid input (exit 2, naming the
//! key and value) and numerical failure (exit 3, naming the time).

use std::process::{Command, Output};

fn quell(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quell"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn single_board_with(extra: &str, file: &str) -> std::path::PathBuf {
    let base = String::from_utf8(quell(&["show", "single-board"]).stdout).unwrap();
    let dir = std::env::temp_dir().join(format!("quell-dyn-piezo-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(file);
    std::fs::write(&path, format!("{base}\n{extra}")).unwrap();
    path
}

fn assert_exit(args: &[&str], code: i32, needles: &[&str]) {
    let out = quell(args);
    let msg = stderr(&out);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {msg}");
    for n in needles {
        assert!(msg.contains(n), "{args:?}: {msg:?} lacks {n:?}");
    }
    assert!(!msg.contains("panicked"), "{msg}");
}

/// Reference: the sensor voltage is linear in the actuator voltage at small deflection
/// (reciprocity and linear piezoelectricity): doubling the volts doubles the reading within 1 %.
#[test]
fn static_json_reports_sensor_voltages_linear_in_volts() {
    let reading = |volts: f64| {
        let path = single_board_with(
            &format!("[[loads]]\nkind = \"voltage\"\npatch = \"act-root-1\"\nvolts = {volts:.1}\n"),
            &format!("volts-{volts}.toml"),
        );
        let out = quell(&["static", path.to_str().unwrap(), "--steps", "1", "--json"]);
        assert!(out.status.success(), "{}", stderr(&out));
        let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        doc["steps"][0]["sensors"]["sens-root"]["voltage_v"]
            .as_f64()
            .unwrap()
    };
    let (v1, v2) = (reading(200.0), reading(400.0));
    assert!(v1.abs() > 1e-3, "the collocated sensor sees the actuator: {v1}");
    assert!((v2 / v1 - 2.0).abs() < 0.02, "{v1} {v2}");
}

#[test]
fn simulate_records_time_probes_sensors_and_energy() {
    let out = quell(&[
        "simulate",
        "single-board",
        "--duration",
        "0.05",
        "--mode",
        "1",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["t_s"].as_array().unwrap().len(), 51);
    assert_eq!(
        doc["probes"]["tip"]["displacement_m"].as_array().unwrap().len(),
        51
    );
    assert_eq!(
        doc["sensors"]["sens-root"]["voltage_v"].as_array().unwrap().len(),
        51
    );
    assert_eq!(doc["energy_j"]["kinetic"].as_array().unwrap().len(), 51);
}

#[test]
fn simulate_rejects_nonpositive_duration_and_step() {
    assert_exit(
        &["simulate", "single-board", "--duration", "0"],
        2,
        &["duration_s", "0"],
    );
    assert_exit(
        &["simulate", "single-board", "--duration", "1", "--dt=-0.001"],
        2,
        &["dt_s", "-0.001"],
    );
}

#[test]
fn patch_off_its_panel_is_invalid() {
    let text = "[[patches]]\nname = \"edge\"\nkind = \"M5628-P1\"\nrole = \"actuator\"\npanel = \"board\"\nside = \"top\"\ncenter_m = [0.65, 0.3]\n";
    let path = single_board_with(text, "off-panel.toml");
    assert_exit(&["modal", path.to_str().unwrap()], 2, &["edge"]);
}

#[test]
fn overlapping_patches_on_one_face_are_invalid() {
    let text = "[[patches]]\nname = \"twin\"\nkind = \"M5628-P1\"\nrole = \"actuator\"\npanel = \"board\"\nside = \"top\"\ncenter_m = [0.05, 0.15]\n";
    let path = single_board_with(text, "overlap.toml");
    assert_exit(&["modal", path.to_str().unwrap()], 2, &["twin"]);
}

#[test]
fn voltage_outside_the_window_is_invalid() {
    let path = single_board_with(
        "[[loads]]\nkind = \"voltage\"\npatch = \"act-root-1\"\nvolts = 1600.0\n",
        "window.toml",
    );
    assert_exit(&["static", path.to_str().unwrap()], 2, &["1600"]);
}

#[test]
fn unknown_patch_kind_is_invalid() {
    let text = "[[patches]]\nname = \"odd\"\nkind = \"M9999-P1\"\nrole = \"actuator\"\npanel = \"board\"\nside = \"top\"\ncenter_m = [0.3, 0.24]\n";
    let path = single_board_with(text, "kind.toml");
    assert_exit(&["modal", path.to_str().unwrap()], 2, &["M9999-P1"]);
}

#[test]
fn nan_in_a_load_is_invalid() {
    let path = single_board_with(
        "[[loads]]\nkind = \"point-force\"\npanel = \"board\"\nat_m = [0.66, 0.24]\nforce_n = [0.0, 0.0, nan]\n",
        "nan.toml",
    );
    assert_exit(
        &["simulate", path.to_str().unwrap(), "--duration", "0.01"],
        2,
        &["force_n"],
    );
}

#[test]
fn hinge_points_that_do_not_meet_are_invalid() {
    let base = String::from_utf8(quell(&["show", "double-board"]).stdout).unwrap();
    let text = base.replacen(
        "at_m = [[0.66, 0.06], [0.0, 0.06]]",
        "at_m = [[0.66, 0.06], [0.0, 0.20]]",
        1,
    );
    let dir = std::env::temp_dir().join(format!("quell-dyn-piezo-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hinge.toml");
    std::fs::write(&path, text).unwrap();
    assert_exit(
        &["simulate", path.to_str().unwrap(), "--duration", "0.01"],
        2,
        &["joints[0].at_m", "0.14 m apart"],
    );
}

/// A sudden 10 kN tip load on a 1 mm board cannot be followed with 1 ms steps: the solver
/// fails and says when.
#[test]
fn divergence_is_a_numerical_failure_naming_the_time() {
    let path = single_board_with(
        "[[loads]]\nkind = \"point-force\"\npanel = \"board\"\nat_m = [0.66, 0.24]\nforce_n = [0.0, 0.0, -1e4]\n",
        "diverge.toml",
    );
    assert_exit(
        &["simulate", path.to_str().unwrap(), "--duration", "0.05"],
        3,
        &["t ="],
    );
}

/// A 2 kN tip load suddenly applied to the 1 mm board with 10 ms steps: Newton cannot follow
/// (the step is far outside the elastic range), so the run fails numerically (exit 3) and the
/// message names the time and the coordinate on the mesh where the iteration does not settle.
#[test]
fn divergence_names_the_time_and_the_coordinate() {
    let path = single_board_with(
        "[[loads]]\nkind = \"point-force\"\npanel = \"board\"\nat_m = [0.66, 0.24]\nforce_n = [0.0, 0.0, -2000.0]\n",
        "diverge-2kn.toml",
    );
    assert_exit(
        &[
            "simulate",
            path.to_str().unwrap(),
            "--duration",
            "0.2",
            "--dt",
            "0.01",
        ],
        3,
        &["t = ", "panel 'board', node (", "free coordinate"],
    );
}
