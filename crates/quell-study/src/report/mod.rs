//! The result folder of a study, composed from `crate::job::StudyResult` with the
//! generic `quell_report`: `summary.json` (the result's serialised form plus the quell version,
//! the command line and the overrides), the CSV time series and spectra (`series`), the
//! figures as SVG and PNG (`time_figures`, `model_figures`) and `report.html`
//! (`sections`, `tables`). Nothing here runs numerics; the folder is committed by the
//! caller.

mod closed_loop;
mod model_figures;
mod names;
pub mod placement;
mod sections;
mod series;
mod tables;
mod time_figures;

pub use model_figures::density_figure;
pub use names::Labels;

use std::time::Instant;

use crate::job::{ControllerId, JobConfig, StudyResult};
use quell_report::{Figure, OutputFolder, ReportError};
use rayon::prelude::*;
use serde::Serialize;

/// What the caller knows about the run.
#[derive(Debug, Clone, Serialize)]
pub struct Meta {
    /// `CARGO_PKG_VERSION`.
    pub quell_version: String,
    /// The command line as given.
    pub command_line: String,
    /// The scenario's description.
    pub description: Option<String>,
    /// The job's overrides.
    pub overrides: JobConfig,
    /// Worker threads, if set.
    pub threads: Option<usize>,
}

/// What was written.
#[derive(Debug, Clone, Default)]
pub struct Written {
    /// Figures (each as SVG and PNG).
    pub figures: usize,
    /// CSV files.
    pub csv_files: usize,
}

/// A figure with its file stem and caption.
pub struct Fig {
    /// File stem.
    pub name: String,
    /// The figure.
    pub figure: Figure,
    /// Caption in the report.
    pub caption: String,
}

impl Fig {
    fn new(name: impl Into<String>, figure: Figure, caption: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            figure,
            caption: caption.into(),
        }
    }
}

/// "no control", "initial PID", "tuned PID", or an extra law's own name.
pub fn controller_title(id: &ControllerId) -> String {
    match id {
        ControllerId::None => "no control".to_owned(),
        ControllerId::InitialPid => "initial PID".to_owned(),
        ControllerId::TunedPid => "tuned PID".to_owned(),
        ControllerId::Extra(name) => name.clone(),
    }
}

/// summary.json's content: the serialised result with the run's metadata.
pub fn summary(r: &StudyResult, meta: &Meta) -> Result<serde_json::Value, serde_json::Error> {
    let mut doc = serde_json::to_value(r)?;
    if let Some(map) = doc.as_object_mut() {
        map.insert("quell_version".into(), meta.quell_version.clone().into());
        map.insert("command_line".into(), meta.command_line.clone().into());
        map.insert("overrides".into(), serde_json::to_value(meta.overrides)?);
        map.insert("threads".into(), meta.threads.into());
    }
    Ok(doc)
}

/// Writes the whole folder into `out` (not committed); returns summary.json's content.
pub fn write(
    out: &OutputFolder,
    r: &StudyResult,
    meta: &Meta,
) -> Result<(serde_json::Value, Written), ReportError> {
    let started = Instant::now();
    let summary = summary(r, meta).map_err(|source| ReportError::Json {
        path: out.path().join("summary.json"),
        source,
    })?;
    out.write_json("summary", &summary)?;
    let labels = Labels::of(r);
    let csv_files = series::write(out, r, &labels)?;
    let mut model = model_figures::figures(r);
    model.extend(closed_loop::figure(r));
    let tests = time_figures::figures(r, &labels);
    let all: Vec<&Fig> = model.iter().chain(&tests).collect();
    all.par_iter()
        .map(|f| out.write_figure(&f.name, &f.figure).map(|_| ()))
        .collect::<Result<Vec<()>, ReportError>>()?;
    let figures = sections::Figures {
        model: model
            .iter()
            .filter(|f| f.name != "ga_convergence" && f.name != "closed_loop_damping")
            .collect(),
        tuning: model.iter().filter(|f| f.name == "ga_convergence").collect(),
        closed_loop: model.iter().filter(|f| f.name == "closed_loop_damping").collect(),
        tests: tests.iter().collect(),
    };
    let extra = sections::Extra {
        csv_files: csv_files.clone(),
        writing_s: started.elapsed().as_secs_f64(),
    };
    out.write_html(&sections::report(r, meta, &figures, &labels, &extra))?;
    Ok((
        summary,
        Written {
            figures: model.len() + tests.len(),
            csv_files: csv_files.len(),
        },
    ))
}
