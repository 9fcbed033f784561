//! The output folder (atomic commit, cleanup on drop, file writers) and `verify_report`.

mod common;

use quell_report::*;
use std::fs;
use std::path::Path;

fn tmp_siblings(parent: &Path) -> Vec<String> {
    fs::read_dir(parent)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp-"))
        .collect()
}

fn small_report(out: &OutputFolder) {
    let fig: Figure = common::convergence_figure().into();
    out.write_figure("conv", &fig).unwrap();
    out.write_html(&Report {
        title: "small".into(),
        sections: vec![Section {
            heading: "GA".into(),
            figures: vec![FigureRef::new("conv", "Convergence")],
            ..Section::default()
        }],
    })
    .unwrap();
}

#[test]
fn nothing_appears_at_the_final_path_until_commit() {
    let parent = common::scratch("atomic");
    let target = parent.join("result");
    let out = OutputFolder::create(&target).unwrap();
    assert_eq!(
        out.path().file_name().unwrap().to_string_lossy(),
        format!(".result.tmp-{}", std::process::id())
    );
    small_report(&out);
    assert!(!target.exists());
    let done = out.commit().unwrap();
    assert_eq!(done, target);
    assert!(target.join("report.html").is_file() && target.join("conv.png").is_file());
    assert!(tmp_siblings(&parent).is_empty());
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn commit_replaces_an_older_folder() {
    let parent = common::scratch("replace");
    let target = parent.join("result");
    fs::create_dir_all(&target).unwrap();
    fs::write(target.join("stale.txt"), "old").unwrap();
    let out = OutputFolder::create(&target).unwrap();
    out.write_json("summary", &serde_json::json!({"a": 1})).unwrap();
    out.commit().unwrap();
    assert!(!target.join("stale.txt").exists());
    assert!(target.join("summary.json").is_file());
    let names: Vec<_> = fs::read_dir(&parent)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("result")]);
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn dropping_without_commit_removes_the_temporary_folder() {
    let parent = common::scratch("drop");
    let target = parent.join("result");
    {
        let out = OutputFolder::create(&target).unwrap();
        small_report(&out);
        assert!(out.path().is_dir());
    }
    assert!(!target.exists());
    assert!(tmp_siblings(&parent).is_empty());
    // The name is free again afterwards.
    drop(OutputFolder::create(&target).unwrap());
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn a_second_live_folder_for_the_same_target_is_refused() {
    let parent = common::scratch("busy");
    let target = parent.join("result");
    let first = OutputFolder::create(&target).unwrap();
    assert!(matches!(
        OutputFolder::create(&target),
        Err(ReportError::FolderBusy { .. })
    ));
    drop(first);
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn csv_has_header_and_round_trip_numbers_and_rejects_ragged_columns() {
    let parent = common::scratch("csv");
    let out = OutputFolder::create(parent.join("r")).unwrap();
    let path = out
        .write_csv("data", &["t_s", "y_m"], &[&[0.0, 0.1], &[1e-7, 0.1 + 0.2]])
        .unwrap();
    let text = fs::read_to_string(&path).unwrap();
    assert_eq!(text, "t_s,y_m\n0,1e-7\n0.1,0.30000000000000004\n");
    let err = out
        .write_csv("bad", &["a", "b"], &[&[1.0], &[1.0, 2.0]])
        .unwrap_err();
    assert!(matches!(err, ReportError::CsvShape { .. }));
    let err = out.write_csv("bad", &["a"], &[&[1.0], &[2.0]]).unwrap_err();
    assert!(matches!(err, ReportError::CsvShape { .. }));
    assert!(matches!(
        out.write_json("../escape", &serde_json::json!(1)),
        Err(ReportError::InvalidFileName { .. })
    ));
    drop(out);
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn errors_name_the_path() {
    let parent = common::scratch("errpath");
    let file = parent.join("occupied");
    fs::write(&file, "x").unwrap();
    let err = OutputFolder::create(&file).unwrap_err();
    assert!(err.to_string().contains("occupied"), "{err}");
    let err = verify_report(parent.join("nowhere")).unwrap_err();
    assert!(err.to_string().contains("report.html"), "{err}");
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn verify_report_accepts_a_good_folder_and_catches_missing_and_corrupt_images() {
    let parent = common::scratch("verify");
    let out = OutputFolder::create(parent.join("r")).unwrap();
    small_report(&out);
    let dir = out.path().to_path_buf();
    verify_report(&dir).unwrap();

    let png = fs::read(dir.join("conv.png")).unwrap();
    fs::remove_file(dir.join("conv.png")).unwrap();
    assert!(matches!(
        verify_report(&dir),
        Err(ReportError::MissingAsset { .. })
    ));

    fs::write(dir.join("conv.png"), &png[..png.len() / 2]).unwrap();
    assert!(matches!(
        verify_report(&dir),
        Err(ReportError::CorruptAsset { .. })
    ));

    fs::write(dir.join("conv.png"), &png).unwrap();
    let svg = fs::read_to_string(dir.join("conv.svg")).unwrap();
    fs::write(dir.join("conv.svg"), &svg[..svg.len() / 2]).unwrap();
    assert!(matches!(
        verify_report(&dir),
        Err(ReportError::CorruptAsset { .. })
    ));

    fs::write(dir.join("conv.svg"), &svg).unwrap();
    verify_report(&dir).unwrap();
    let html = fs::read_to_string(dir.join("report.html")).unwrap();
    fs::write(dir.join("report.html"), html.replace("#sec-1", "#sec-9")).unwrap();
    assert!(matches!(
        verify_report(&dir),
        Err(ReportError::BrokenAnchor { .. })
    ));
    fs::write(dir.join("report.html"), html.replace("conv.svg", "../conv.svg")).unwrap();
    assert!(matches!(
        verify_report(&dir),
        Err(ReportError::UnsafeReference { .. })
    ));
    drop(out);
    fs::remove_dir_all(parent).unwrap();
}

#[test]
fn a_page_linking_subfolders_is_verified_relative_to_its_folder() {
    let parent = common::scratch("index");
    let out = OutputFolder::create(parent.join("run-a")).unwrap();
    small_report(&out);
    out.commit().unwrap();
    let index = Report {
        title: "index".into(),
        sections: vec![Section {
            heading: "Runs".into(),
            tables: vec![
                Table::new("Reports", vec!["Run".into()])
                    .with_row(vec![Cell::link("a", "run-a/report.html")]),
            ],
            ..Section::default()
        }],
    };
    let page = parent.join("index.html");
    write_file_atomically(&page, index.to_html().unwrap().as_bytes()).unwrap();
    assert!(tmp_siblings(&parent).is_empty());
    verify_page(&page).unwrap();
    // Replacing the page keeps it whole; a link to a missing report is caught.
    let html = fs::read_to_string(&page).unwrap().replace("run-a/", "run-b/");
    write_file_atomically(&page, html.as_bytes()).unwrap();
    assert!(matches!(
        verify_page(&page),
        Err(ReportError::MissingAsset { .. })
    ));
    assert!(matches!(
        write_file_atomically(parent.join("bad name.html"), b"x"),
        Err(ReportError::InvalidFileName { .. })
    ));
    fs::remove_dir_all(parent).unwrap();
}
