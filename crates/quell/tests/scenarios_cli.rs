//! `quell scenarios` and `quell show`, run as the real binary: listing, JSON output, printing
//! embedded TOML verbatim, scenario files, and exit code 2 for unknown names and invalid files.

use std::path::PathBuf;
use std::process::{Command, Output};

use quell_scenario::{Scenario, embedded};

const NAMES: [&str; 5] = [
    "single-board",
    "double-board",
    "square-cantilever",
    "strip",
    "wing",
];

fn quell(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quell"))
        .args(args)
        .output()
        .expect("the quell binary runs")
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).expect("UTF-8 stdout")
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).expect("UTF-8 stderr")
}

/// A file in the temp dir, unique to this test process and `tag`, removed on drop.
struct TempFile(PathBuf);

impl TempFile {
    fn new(tag: &str, contents: &str) -> Self {
        let path =
            std::env::temp_dir().join(format!("quell-scenarios-cli-{}-{tag}.toml", std::process::id()));
        std::fs::write(&path, contents).expect("temp file written");
        Self(path)
    }

    fn arg(&self) -> &str {
        self.0.to_str().expect("UTF-8 temp path")
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

#[test]
fn scenarios_lists_every_embedded_one_with_descriptions() {
    let out = quell(&["scenarios"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), NAMES.len(), "{text}");
    for (line, name) in lines.iter().zip(NAMES) {
        assert!(line.starts_with(name), "{line}");
        let description = line[name.len()..].trim();
        assert!(!description.is_empty(), "{line}");
    }
}

#[test]
fn scenarios_json_is_one_document_with_names_and_descriptions() {
    let out = quell(&["scenarios", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&out)).expect("valid JSON");
    let list = doc["scenarios"].as_array().expect("a scenarios array");
    let names: Vec<&str> = list.iter().filter_map(|s| s["name"].as_str()).collect();
    assert_eq!(names, NAMES);
    assert!(
        list.iter()
            .all(|s| s["description"].as_str().is_some_and(|d| !d.is_empty()))
    );
}

#[test]
fn show_single_board_prints_the_stored_toml_which_parses() {
    let out = quell(&["show", "single-board"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert_eq!(Some(text.as_str()), embedded::get("single-board"));
    assert!(text.contains("# "), "comments are kept");
    let s = Scenario::from_toml_str(&text, "stdout").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.name, "single-board");
}

#[test]
fn show_every_listed_scenario_succeeds() {
    for name in NAMES {
        let out = quell(&["show", name]);
        assert!(out.status.success(), "{name}: {}", stderr(&out));
    }
}

#[test]
fn show_unknown_name_exits_2_naming_the_embedded_scenarios() {
    let out = quell(&["show", "nope"]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("nope"), "{err}");
    for name in NAMES {
        assert!(err.contains(name), "{err}");
    }
    assert!(stdout(&out).is_empty());
}

#[test]
fn show_a_valid_file_prints_it() {
    let source = embedded::get("strip")
        .expect("embedded")
        .replace("0.005", "0.006");
    let file = TempFile::new("valid", &source);
    let out = quell(&["show", file.arg()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert_eq!(stdout(&out), source);
}

#[test]
fn show_an_invalid_file_exits_2_naming_file_key_value_and_line() {
    let source = embedded::get("strip")
        .expect("embedded")
        .replace("thickness_m = 0.005", "thickness_m = -0.005");
    let file = TempFile::new("invalid", &source);
    let out = quell(&["show", file.arg()]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    let line = 1 + source
        .lines()
        .position(|l| l.contains("-0.005"))
        .expect("edited line");
    for part in [
        file.arg().to_owned(),
        "panels[0].thickness_m = -0.005".to_owned(),
        format!("(line {line})"),
    ] {
        assert!(err.contains(&part), "{part:?} missing from {err}");
    }
}
