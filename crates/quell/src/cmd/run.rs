//! `quell run SCENARIO [--out DIR] [--population N] [--generations N] [--no-confirm]
//! [--threads N] [--json]`: the whole study of a scenario (`quell_study::job::run_study`) with
//! a progress bar per stage on stderr, written as a result folder (summary.json, CSV time
//! series and spectra, figures as SVG and PNG, report.html; see `quell_study::report`) that
//! appears only once complete and is verified offline; then a human-readable summary on stdout
//! (or summary.json's content with `--json`).

mod progress;
mod summary;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use quell_report::{OutputFolder, ReportError};
use quell_scenario::Scenario;
use quell_study::job::{JobConfig, JobError, StudyResult, run_study};

use crate::exit::{Failure, Outcome};
use quell_study::report::{self, Written};

/// The study overrides shared by `quell run` and `quell demo`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Overrides {
    /// GA individuals per generation (default: the scenario's `tuning.population`).
    #[arg(long)]
    pub population: Option<usize>,
    /// GA generations, the initial one included (default: `tuning.generations`).
    #[arg(long)]
    pub generations: Option<usize>,
    /// Skip the confirmation of the tuned PID on the full nonlinear model.
    #[arg(long)]
    pub no_confirm: bool,
    /// Worker threads (default: one per core); the results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Exit 0 even if some of the study's checks fail (default: exit 4).
    #[arg(long)]
    pub allow_failed_checks: bool,
}

/// Exit 4 (unless allowed) naming every failed check of `results`.
pub fn checks_outcome<'a>(results: impl IntoIterator<Item = &'a StudyResult>, allow: bool) -> Outcome {
    let failed: Vec<String> = results
        .into_iter()
        .flat_map(|r| {
            r.checks
                .iter()
                .filter(|c| !c.passed)
                .map(move |c| format!("{}: {} ({})", r.scenario, c.name, c.detail))
        })
        .collect();
    if failed.is_empty() || allow {
        return Ok(());
    }
    Err(Failure::Checks(anyhow!(
        "{} check(s) failed (the result folder is written; --allow-failed-checks exits 0): {}",
        failed.len(),
        failed.join("; ")
    )))
}

impl Overrides {
    /// The job's overrides.
    pub fn job_config(&self) -> JobConfig {
        JobConfig {
            population: self.population,
            generations: self.generations,
            confirm: self.no_confirm.then_some(false),
            ..JobConfig::default()
        }
    }
}

/// Arguments of `quell run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario file, or the name of an embedded scenario (`quell scenarios` lists them).
    pub scenario: String,
    /// Result folder (default: `quell-out/<scenario name>`); replaced if it exists.
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Print summary.json's content on stdout instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `quell run`.
pub fn run(args: Args) -> Outcome {
    let scenario = super::scenarios::load(&args.scenario)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("quell-out").join(&scenario.name));
    let study = execute(&scenario, &args.overrides, &out)?;
    if args.json {
        let text = serde_json::to_string_pretty(&study.summary).map_err(Failure::numerical)?;
        println!("{text}");
    } else {
        print!("{}", summary::text(&study.result));
        println!(
            "\n{} figures (SVG + PNG), {} CSV files; report: {}",
            study.written.figures,
            study.written.csv_files,
            study.path.join("report.html").display()
        );
    }
    checks_outcome([&study.result], args.overrides.allow_failed_checks)
}

/// A finished, committed and verified study.
pub struct Finished {
    /// What the job found.
    pub result: StudyResult,
    /// The content of summary.json.
    pub summary: serde_json::Value,
    /// Where the folder is.
    pub path: PathBuf,
    /// What was written.
    pub written: Written,
    /// Wall time of the job and the writing \[s\].
    pub wall_s: f64,
}

/// Runs the study of `scenario` and writes its result folder at `out`.
pub fn execute(scenario: &Scenario, overrides: &Overrides, out: &Path) -> Result<Finished, Failure> {
    let started = Instant::now();
    let config = overrides.job_config();
    // Claim the folder first: a path that cannot hold a result fails before the long job.
    let folder = OutputFolder::create(out).map_err(Failure::input)?;
    let bars = progress::StageBars::new();
    let outcome = in_pool(overrides.threads, || {
        run_study(scenario, &config, &|p| bars.update(p))
    })?;
    bars.finish();
    let result = outcome.map_err(job_failure)?;
    eprintln!("{}", progress::stage_line(&scenario.name, &result));
    let meta = report::Meta {
        quell_version: env!("CARGO_PKG_VERSION").to_owned(),
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
        description: scenario.description.clone(),
        overrides: config,
        threads: overrides.threads,
    };
    let (summary, written) = report::write(&folder, &result, &meta).map_err(report_failure)?;
    let path = folder.commit().map_err(Failure::input)?;
    quell_report::verify_report(&path)
        .map_err(|e| Failure::numerical(anyhow!("the written report does not verify: {e}")))?;
    Ok(Finished {
        result,
        summary,
        path,
        written,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Runs `job` on a pool of `threads` workers (the global pool when `None`).
pub(crate) fn in_pool<T: Send>(threads: Option<usize>, job: impl FnOnce() -> T + Send) -> Result<T, Failure> {
    match threads {
        None => Ok(job()),
        Some(0) => Err(Failure::input(anyhow!(
            "--threads 0: at least one thread is needed"
        ))),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Failure::numerical(anyhow!("cannot start {n} worker threads: {e}")))?;
            Ok(pool.install(job))
        }
    }
}

/// The job's input errors (settings naming their key, missing patches) exit 2, the numerics 3.
pub(crate) fn job_failure(e: JobError) -> Failure {
    let message = anyhow!(e.message());
    if e.is_input() {
        Failure::input(message)
    } else {
        Failure::numerical(message)
    }
}

/// Writing the folder fails on the file system (the user's path: 2) or on figure data (3).
fn report_failure(e: ReportError) -> Failure {
    match e {
        ReportError::Io { .. } | ReportError::NotADirectory { .. } | ReportError::FolderBusy { .. } => {
            Failure::input(e)
        }
        _ => Failure::numerical(e),
    }
}
