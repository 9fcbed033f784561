//! `quell demo [--out DIR] [--json]`: the paper's study on both embedded boards, with their
//! own settings: `single-board` into `DIR/single-board` and `double-board` into
//! `DIR/double-board` (as `quell run` writes them), then `DIR/index.html` linking both
//! reports with their headline numbers, and the wall time.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use quell_report::{Cell, Report, Section, Table};

use super::run::{Finished, Overrides, checks_outcome, execute};
use crate::exit::{Failure, Outcome};
use quell_study::job::ControllerId;
use quell_study::report::controller_title;

/// The boards of the demo, in order.
pub const BOARDS: [&str; 2] = ["single-board", "double-board"];

/// Arguments of `quell demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Folder of the two result folders and the index (default: `quell-out`).
    #[arg(long, default_value = "quell-out")]
    pub out: PathBuf,
    /// Quick-look overrides (the demo itself uses the scenarios' settings).
    #[command(flatten)]
    pub overrides: Overrides,
    /// Print one JSON document on stdout: both summaries, the index path and the wall time.
    #[arg(long)]
    pub json: bool,
}

/// Runs `quell demo`.
pub fn run(args: Args) -> Outcome {
    let started = Instant::now();
    let mut done = Vec::new();
    for name in BOARDS {
        let scenario = super::scenarios::load(name)?;
        let study = execute(&scenario, &args.overrides, &args.out.join(name))?;
        if !args.json {
            println!(
                "{name}: {} ({:.1} s)",
                study.path.join("report.html").display(),
                study.wall_s
            );
        }
        done.push(study);
    }
    let index = write_index(&args.out, &done)?;
    let wall_s = started.elapsed().as_secs_f64();
    if args.json {
        let doc = serde_json::json!({
            "index": index.display().to_string(),
            "wall_s": wall_s,
            "studies": done.iter().map(|s| &s.summary).collect::<Vec<_>>(),
        });
        let text = serde_json::to_string_pretty(&doc).map_err(Failure::numerical)?;
        println!("{text}");
    } else {
        for s in &done {
            println!("\n{}", headline(s));
        }
        println!("\nindex: {}\nwall time {wall_s:.1} s", index.display());
    }
    checks_outcome(done.iter().map(|s| &s.result), args.overrides.allow_failed_checks)
}

/// One line per board for the terminal.
fn headline(s: &Finished) -> String {
    let r = &s.result;
    let passed = r.checks.iter().filter(|c| c.passed).count();
    let free = |c: ControllerId| {
        r.tests
            .iter()
            .find(|t| t.test == "free" && t.controller == c)
            .and_then(|t| t.settling_time_s)
            .map_or_else(|| "not settled".to_owned(), |v| format!("{v:.2} s"))
    };
    format!(
        "{}: f1 {:.4} Hz, identified zeta {:.4}; free-decay settling {} without control, {} with the tuned PID; {passed}/{} checks pass",
        r.scenario,
        r.modes_hz.first().copied().unwrap_or(f64::NAN),
        r.identified.damping_ratio,
        free(ControllerId::None),
        free(ControllerId::TunedPid),
        r.checks.len()
    )
}

/// Writes `out/index.html` (atomically) and verifies it with the reports it links.
fn write_index(out: &Path, studies: &[Finished]) -> Result<PathBuf, Failure> {
    let mut table = Table::new(
        "The boards",
        [
            "Report",
            "f₁ (model)",
            "ζ identified",
            "Settling, no control",
            "Settling, tuned PID",
            "Checks passed",
            "Wall time",
        ]
        .iter()
        .map(|s| (*s).to_owned())
        .collect(),
    );
    for s in studies {
        let r = &s.result;
        let settling = |c: ControllerId| {
            r.tests
                .iter()
                .find(|t| t.test == "free" && t.controller == c)
                .map_or(Cell::Empty, |t| {
                    t.settling_time_s.map_or_else(
                        || Cell::text(format!("not settled ({})", controller_title(&c))),
                        |v| Cell::number(v, "s", 4),
                    )
                })
        };
        let passed = r.checks.iter().filter(|c| c.passed).count();
        table.rows.push(vec![
            Cell::link(&r.scenario, format!("{}/report.html", r.scenario)),
            Cell::number(r.modes_hz.first().copied().unwrap_or(f64::NAN), "Hz", 5),
            Cell::number(r.identified.damping_ratio, "", 4),
            settling(ControllerId::None),
            settling(ControllerId::TunedPid),
            Cell::text(format!("{passed} of {}", r.checks.len())),
            Cell::number(s.wall_s, "s", 3),
        ]);
    }
    let report = Report {
        title: "Quell demo: the paper's study on both boards".into(),
        sections: vec![Section {
            heading: "Reports".into(),
            paragraphs: vec![
                "Each board's study (model, identification, initial and GA-tuned PID, free / sine / noise tests, full-model confirmation) with its own scenario settings; each folder holds summary.json, the CSV time series, the figures and report.html.".into(),
            ],
            tables: vec![table],
            ..Section::default()
        }],
    };
    let html = report.to_html().map_err(Failure::numerical)?;
    let path = out.join("index.html");
    quell_report::write_file_atomically(&path, html.as_bytes()).map_err(Failure::input)?;
    quell_report::verify_page(&path)
        .map_err(|e| Failure::numerical(anyhow!("the index does not verify: {e}")))?;
    Ok(path)
}
