//! `quell calibrate SCENARIO --target TARGET [--out UPDATED.toml] [--json]`: fits the target's
//! parameters (scenario key paths with bounds) to its measured modes and static deflections
//! (`quell_study::calibrate`; the target schema is documented in
//! `quell_study::calibrate::target`), printing each accepted step on stderr, then the fitted
//! values with standard errors and correlation, the residual of every measured mode with the
//! MAC of its pairing, the residual of every static deflection, and the work done. Free-decay records named by the target are read
//! (relative to the target file) and identified first. `--out` writes the scenario with the fitted values
//! (comments at its head say so). TARGET is a file or the name of an embedded target (one per
//! embedded board, the paper's measured modes). Exit 2 for invalid input and problems that
//! cannot be identified (naming the parameters), 3 when the modal analysis or a static solution
//! fails or the solver does not converge.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, anyhow};
use quell_study::calibrate::target::{embedded, embedded_names};
use quell_study::calibrate::{ModelCalibration, Target, calibrate};

use crate::exit::{Failure, Outcome};

/// Arguments of `quell calibrate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file, or the name of an embedded scenario.
    pub scenario: String,
    /// Target file (TOML), or the name of an embedded target (`single-board`, `double-board`).
    #[arg(long)]
    pub target: String,
    /// Write the scenario with the fitted values here.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON document on stdout.
    #[arg(long)]
    pub json: bool,
}

/// (origin, text) of the target named by `arg`: a file, else an embedded target.
fn target_text(arg: &str) -> Result<(String, String), Failure> {
    let path = std::path::Path::new(arg);
    if path.is_file() {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read target file {arg}"))
            .map_err(Failure::input)?;
        return Ok((arg.to_owned(), text));
    }
    match embedded(arg) {
        Some(text) => Ok((format!("{arg} (embedded target)"), text.to_owned())),
        None => Err(Failure::input(anyhow!(
            "no target file {arg:?} and no embedded target of that name; embedded targets: {}",
            embedded_names().join(", ")
        ))),
    }
}

/// Runs `quell calibrate`.
pub fn run(args: Args) -> Outcome {
    let scenario = super::scenarios::load(&args.scenario)?;
    let (target_origin, text) = target_text(&args.target)?;
    // Records named in the target are read relative to the target file's folder.
    let folder = std::path::Path::new(&args.target)
        .parent()
        .filter(|_| std::path::Path::new(&args.target).is_file())
        .map(std::path::Path::to_path_buf)
        .unwrap_or_default();
    let mut read = |file: &str| {
        std::fs::read(folder.join(file))
            .map_err(|e| format!("cannot read {}: {e}", folder.join(file).display()))
    };
    let target =
        Target::from_toml_str_with_records(&text, &target_origin, &mut read).map_err(Failure::input)?;
    let started = Instant::now();
    let mut progress = |p: &quell_study::calibrate::Progress| {
        let values: Vec<String> = p.values.iter().map(|v| format!("{v:.6e}")).collect();
        eprintln!(
            "calibrate: step {} ({} evaluations): cost {:.3e}, values [{}]",
            p.iteration,
            p.evaluations,
            p.cost,
            values.join(", ")
        );
    };
    let fit = calibrate(&scenario, &target, &args.scenario, &mut progress).map_err(|e| {
        if e.is_input() {
            Failure::input(e)
        } else {
            Failure::numerical(e)
        }
    })?;
    let wall_s = started.elapsed().as_secs_f64();
    if let Some(out) = &args.out {
        let text = fit.updated_toml(&args.scenario, &args.target);
        quell_report::write_file_atomically(out, text.as_bytes()).map_err(Failure::input)?;
    }
    if args.json {
        let mut doc = serde_json::to_value(&fit).expect("a calibration serialises");
        doc["wall_s"] = wall_s.into();
        println!("{doc}");
    } else {
        print!("{}", text_summary(&fit, wall_s));
    }
    if fit.converged {
        Ok(())
    } else {
        Err(Failure::numerical(anyhow!(
            "the fit did not converge in {} steps ({} evaluations); the values above are the last point",
            fit.iterations,
            fit.evaluations
        )))
    }
}

fn text_summary(fit: &ModelCalibration, wall_s: f64) -> String {
    let mut s = format!(
        "calibrated against \"{}\": {} steps, {} evaluations ({} eigen-solutions, {} static solutions, {} model builds) in {:.2} s\n",
        fit.target,
        fit.iterations,
        fit.evaluations,
        fit.counts.eigen_solutions,
        fit.counts.static_solves,
        fit.counts.builds,
        wall_s
    );
    s.push_str(&format!(
        "{:<36} {:>14} {:>14} {:>12}\n",
        "parameter", "start", "fitted", "std error"
    ));
    for p in &fit.parameters {
        let error = p.std_error.map_or("-".to_owned(), |e| format!("{e:.4e}"));
        let bound = if p.at_bound { " (at a bound)" } else { "" };
        s.push_str(&format!(
            "{:<36} {:>14.6e} {:>14.6e} {:>12}{bound}\n",
            p.key, p.start, p.value, error
        ));
    }
    s.push_str(&format!("standard errors from {}\n", fit.uncertainty));
    if let Some(c) = fit.correlation.as_ref().filter(|c| c.len() > 1) {
        s.push_str("correlation:\n");
        for row in c {
            let cells: Vec<String> = row.iter().map(|x| format!("{x:>7.3}")).collect();
            s.push_str(&format!("  {}\n", cells.join(" ")));
        }
    }
    if !fit.modes.is_empty() {
        s.push_str(&format!(
            "{:>6} {:>6} {:>12} {:>12} {:>9} {:>8} {:>8} {:>7}\n",
            "target", "mode", "measured Hz", "model Hz", "error %", "zeta", "model", "MAC"
        ));
    }
    for m in &fit.modes {
        let zeta = m.measured_zeta.map_or("-".to_owned(), |z| format!("{z:.4}"));
        let mac = m.mac.map_or("-".to_owned(), |x| format!("{x:.4}"));
        s.push_str(&format!(
            "{:>6} {:>6} {:>12.6} {:>12.6} {:>9.4} {:>8} {:>8.4} {:>7}\n",
            m.target + 1,
            m.model_mode,
            m.measured_hz,
            m.model_hz,
            100.0 * (m.model_hz - m.measured_hz) / m.measured_hz,
            zeta,
            m.model_zeta,
            mac
        ));
    }
    if !fit.statics.is_empty() {
        s.push_str(&format!(
            "{:>6} {:<16} {:>14} {:>14} {:>9}\n",
            "static", "probe", "measured m", "model m", "error %"
        ));
    }
    for w in &fit.statics {
        s.push_str(&format!(
            "{:>6} {:<16} {:>14.6e} {:>14.6e} {:>9.4}\n",
            w.target + 1,
            w.probe,
            w.measured_m,
            w.model_m,
            100.0 * (w.model_m - w.measured_m) / w.measured_m.abs()
        ));
    }
    s
}
