//! `run_study`: the paper's whole study (`quell_study::job::run_study`) with its summary as
//! plain dicts (summary.json's content, as `quell run` writes it) and every run's time series as
//! NumPy arrays; with `out_dir`, the same result folder as `quell run --out` (written by
//! `quell_study::report`, committed only when complete, then verified).

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quell_report::OutputFolder;
use quell_scenario::Scenario;
use quell_study::job::{JobConfig, JobError, StudyResult, error_message, run_study as job_run_study};
use quell_study::report::{self, Meta};

use crate::convert::json_to_py;
use crate::errors::{Failure, Outcome};
use crate::scenario::PyScenario;
use crate::task::{self, Control};

/// A study-layer error as the Python exception the CLI's exit code corresponds to.
pub(crate) fn job_failure(e: JobError) -> Failure {
    if e.is_input() {
        Failure::value(e.message())
    } else {
        Failure::numerical(e.message())
    }
}

fn study(
    scenario: &Scenario,
    config: JobConfig,
    threads: Option<usize>,
    control: &Control,
) -> Outcome<StudyResult> {
    let progress = |p: quell_study::job::Progress| {
        // Stages weigh equally in the bar; each stage's own fraction moves within its fifth.
        let stage = p.stage as usize as f64;
        let within = if p.total > 0 {
            p.done as f64 / p.total as f64
        } else {
            0.0
        };
        control.report((stage + within.min(1.0)) / 5.0);
        control.stop_if_cancelled();
    };
    let job = || job_run_study(scenario, &config, &progress).map_err(job_failure);
    match threads {
        None => job(),
        Some(0) => Err(Failure::value("threads = 0: at least one thread is needed")),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| Failure::numerical(format!("cannot start {n} worker threads: {e}")))?
            .install(job),
    }
}

/// Runs the study: a dict with `summary` (summary.json's content as dicts and lists) and
/// `runs` (one dict per test × controller: `test_index`, `test`, `controller`, `time_s`,
/// `displacement_m`, `laser_mm`, `measurement_mm`, `command_v`, `control_v`, `exciter_v`,
/// `power_w`, `sensor_v` (sensors × N), `release_index`, `sample_rate_hz`).
/// With `out_dir`, also the folder `quell run --out` writes (summary.json, CSV, figures,
/// report.html), replaced if it exists; it appears only once complete.
#[pyfunction]
#[pyo3(signature = (scenario, out_dir = None, *, population = None, generations = None,
                    confirm = None, threads = None, progress = true))]
#[allow(clippy::too_many_arguments)]
pub fn run_study<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    out_dir: Option<std::path::PathBuf>,
    population: Option<usize>,
    generations: Option<usize>,
    confirm: Option<bool>,
    threads: Option<usize>,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let s = scenario.inner.clone();
    let config = JobConfig {
        population,
        generations,
        confirm,
        ..JobConfig::default()
    };
    // Claim the folder first: a path that cannot hold a result fails before the long job.
    let folder = out_dir
        .as_ref()
        .map(|dir| OutputFolder::create(dir).map_err(|e| Failure::value(error_message(&e)).into_py_err(py)))
        .transpose()?;
    let result = task::run(py, "study", progress, move |c| study(&s, config, threads, c))?;
    let meta = Meta {
        quell_version: env!("CARGO_PKG_VERSION").to_owned(),
        command_line: format!("quell.run_study({:?}, out_dir={out_dir:?})", scenario.inner.name),
        description: scenario.inner.description.clone(),
        overrides: config,
        threads,
    };
    let summary = match folder {
        Some(folder) => write_folder(py, folder, &result, &meta)?,
        None => report::summary(&result, &meta).map_err(|e| {
            Failure::numerical(format!("the summary does not serialise: {e}")).into_py_err(py)
        })?,
    };
    let out = PyDict::new(py);
    out.set_item("summary", json_to_py(py, &summary)?)?;
    let runs = PyList::empty(py);
    for run in result.runs {
        let r = run.record;
        let d = PyDict::new(py);
        d.set_item("test_index", run.test_index)?;
        d.set_item(
            "test",
            json_to_py(py, &serde_json::to_value(r.test).unwrap_or_default())?,
        )?;
        d.set_item("controller", run.controller.name())?;
        d.set_item("sample_rate_hz", r.sample_rate_hz)?;
        d.set_item("release_index", r.release_index)?;
        d.set_item("time_s", r.time_s.into_pyarray(py))?;
        d.set_item("displacement_m", r.displacement_m.into_pyarray(py))?;
        d.set_item("laser_mm", r.laser_mm.into_pyarray(py))?;
        d.set_item("measurement_mm", r.measurement_mm.into_pyarray(py))?;
        d.set_item("command_v", r.command_v.into_pyarray(py))?;
        d.set_item("control_v", r.actuator_deviation_v.into_pyarray(py))?;
        d.set_item("exciter_v", r.exciter_deviation_v.into_pyarray(py))?;
        d.set_item("power_w", r.power_w.into_pyarray(py))?;
        let sensors = PyList::empty(py);
        for s in r.sensor_v {
            sensors.append(s.into_pyarray(py))?;
        }
        d.set_item("sensor_v", sensors)?;
        runs.append(d)?;
    }
    out.set_item("runs", runs)?;
    Ok(out)
}

/// Writes and commits the result folder, verifies its report; summary.json's content.
fn write_folder(
    py: Python<'_>,
    folder: OutputFolder,
    result: &StudyResult,
    meta: &Meta,
) -> PyResult<serde_json::Value> {
    let fail = |e: &(dyn std::error::Error + 'static)| Failure::value(error_message(e)).into_py_err(py);
    let (summary, _written) = py
        .detach(|| report::write(&folder, result, meta))
        .map_err(|e| fail(&e))?;
    let path = folder.commit().map_err(|e| fail(&e))?;
    quell_report::verify_report(&path).map_err(|e| {
        Failure::numerical(format!("the written report does not verify: {e}")).into_py_err(py)
    })?;
    Ok(summary)
}
