//! Records and identification: `read_record`, `identify`, `identify_record` (the fields of
//! `quell identify --json`) and `tune_tf` (the fields of `quell tune-tf --json`).

use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use quell_control::tune::tune_pid;
use quell_ident::record::{ChannelSelector, Format, Record, parse_record};
use quell_ident::{ErrorKind, FreeDecayConfig, IdentError, Polarity, identify_free_decay};
use quell_study::documents;
use quell_study::tune_inputs::{TuneInputNames, tune_inputs};
use serde_json::{Value, json};

use crate::convert::{array, json_to_py};
use crate::errors::{Failure, Outcome, to_py};

fn ident_failure(e: IdentError, context: &str, path: Option<&str>) -> Failure {
    let message = format!("{context}: {e}");
    match (e.kind(), path) {
        (ErrorKind::Input, Some(p)) => Failure::Record {
            message,
            path: Some(p.to_owned()),
        },
        (ErrorKind::Input, None) => Failure::value(message),
        (ErrorKind::NotIdentifiable, _) => Failure::numerical(message),
    }
}

fn read(path: &Path) -> Outcome<Record> {
    let shown = path.display().to_string();
    let record_error = |message: String| Failure::Record {
        message,
        path: Some(shown.clone()),
    };
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let format = Format::from_extension(ext).ok_or_else(|| {
        record_error(format!(
            "{shown}: unknown file type {ext:?}; use .csv, .txt, .lvm or .tdms"
        ))
    })?;
    let bytes = std::fs::read(path).map_err(|e| record_error(format!("{shown}: cannot read: {e}")))?;
    parse_record(&bytes, format).map_err(|e| ident_failure(e, &shown, Some(&shown)))
}

/// Reads a CSV/TXT, LabVIEW LVM or TDMS record: a dict with `channels` (a list of dicts `name`,
/// `group`, `sample_interval_s` [s] or None, `samples` ndarray), `time_s` (ndarray or None)
/// and `warnings`.
#[pyfunction]
pub fn read_record<'py>(py: Python<'py>, path: std::path::PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let record = to_py(py, py.detach(|| read(&path)))?;
    let out = PyDict::new(py);
    let channels = PyList::empty(py);
    for c in record.channels {
        let d = PyDict::new(py);
        d.set_item("name", c.name)?;
        d.set_item("group", c.group)?;
        d.set_item("sample_interval_s", c.sample_interval_s)?;
        d.set_item("samples", array(py, c.samples))?;
        channels.append(d)?;
    }
    out.set_item("path", path.display().to_string())?;
    out.set_item("channels", channels)?;
    out.set_item("time_s", record.time_s.map(|t| array(py, t)))?;
    out.set_item("warnings", record.warnings)?;
    Ok(out)
}

fn config(both_signs: bool) -> FreeDecayConfig {
    FreeDecayConfig {
        polarity: if both_signs {
            Polarity::Both
        } else {
            Polarity::Positive
        },
        ..FreeDecayConfig::default()
    }
}

fn positive_rate(sample_rate_hz: f64) -> Outcome<f64> {
    if sample_rate_hz.is_finite() && sample_rate_hz > 0.0 {
        Ok(sample_rate_hz)
    } else {
        Err(Failure::value(format!(
            "sample_rate_hz = {sample_rate_hz}: must be finite and > 0"
        )))
    }
}

/// Identifies ζ, f, ωₙ and H(s) of the free decay `y` sampled at `sample_rate_hz` [Hz]: the
/// fields of `quell identify --json` (without `file`, `channel`).
#[pyfunction]
#[pyo3(signature = (y, *, sample_rate_hz, both_signs = false))]
pub fn identify<'py>(
    py: Python<'py>,
    y: Vec<f64>,
    sample_rate_hz: f64,
    both_signs: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let doc = py.detach(|| -> Outcome<Value> {
        let fs = positive_rate(sample_rate_hz)?;
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(Failure::value(format!(
                "y[{i}] = {}: samples must be finite",
                y[i]
            )));
        }
        let d = identify_free_decay(&y, fs, &config(both_signs)).map_err(|e| ident_failure(e, "y", None))?;
        let mut doc = documents::free_decay(&d);
        doc["sample_rate_hz"] = json!(fs);
        doc["samples"] = json!(y.len());
        doc["warnings"] = json!(d.warnings);
        Ok(doc)
    });
    json_to_py(py, &to_py(py, doc)?)
}

/// `quell identify FILE --json` as a dict: the record's `channel` (a name, `GROUP/NAME` or a
/// 0-based index; default the first data channel), `sample_rate_hz` overriding the file's.
#[pyfunction]
#[pyo3(signature = (path, *, channel = None, sample_rate_hz = None, both_signs = false))]
pub fn identify_record<'py>(
    py: Python<'py>,
    path: std::path::PathBuf,
    channel: Option<String>,
    sample_rate_hz: Option<f64>,
    both_signs: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let doc = py.detach(|| -> Outcome<Value> {
        let shown = path.display().to_string();
        let record = read(&path)?;
        let selector = channel.as_deref().map(ChannelSelector::parse);
        let input = |e| ident_failure(e, &shown, Some(&shown));
        let ch = record.channel(selector.as_ref()).map_err(input)?;
        let samples = record.finite_samples(ch).map_err(input)?;
        let fs = match sample_rate_hz {
            Some(fs) => positive_rate(fs)?,
            None => record.sample_rate_hz(ch).map_err(input)?,
        };
        let context = format!("{shown}, channel {:?}", ch.name);
        let d = identify_free_decay(samples, fs, &config(both_signs))
            .map_err(|e| ident_failure(e, &context, Some(&shown)))?;
        let mut warnings = record.warnings.clone();
        warnings.extend(d.warnings.iter().cloned());
        let mut doc = documents::free_decay(&d);
        doc["file"] = json!(shown);
        doc["channel"] = json!(ch.name);
        doc["sample_rate_hz"] = json!(fs);
        doc["samples"] = json!(samples.len());
        doc["warnings"] = json!(warnings);
        Ok(doc)
    });
    json_to_py(py, &to_py(py, doc)?)
}

fn tuning(num: Vec<f64>, den: Vec<f64>, pm: f64, max_crossover: Option<f64>) -> Outcome<Value> {
    for (what, c) in [("num", &num), ("den", &den)] {
        if let Some(i) = c.iter().position(|v| !v.is_finite()) {
            return Err(Failure::value(format!("{what}[{i}] = {}: not finite", c[i])));
        }
    }
    let names = TuneInputNames {
        num: "num",
        den: "den",
        phase_margin: "phase_margin_deg",
        max_crossover: "max_crossover_rad_s",
    };
    let (plant, config) = tune_inputs(num, den, pm, max_crossover, &names).map_err(Failure::value)?;
    let t = tune_pid(&plant, &config).map_err(|e| match e.kind() {
        quell_control::ErrorKind::Input => Failure::value(format!("tuning failed: {e}")),
        _ => Failure::numerical(format!("tuning failed: {e}")),
    })?;
    Ok(documents::pid_tuning(&t))
}

/// PID auto-tuning on H(s) = num/den (coefficients highest power first) for a phase margin
/// [deg]: the fields of `quell tune-tf --json` (`kp` [V/unit], `ki` [1/s], `kd` [s], `n`
/// [rad/s], margins, closed-loop poles, step figures).
#[pyfunction]
#[pyo3(signature = (num, den, *, phase_margin_deg = 60.0, max_crossover_rad_s = None))]
pub fn tune_tf<'py>(
    py: Python<'py>,
    num: Vec<f64>,
    den: Vec<f64>,
    phase_margin_deg: f64,
    max_crossover_rad_s: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let doc = py.detach(|| tuning(num, den, phase_margin_deg, max_crossover_rad_s));
    json_to_py(py, &to_py(py, doc)?)
}
