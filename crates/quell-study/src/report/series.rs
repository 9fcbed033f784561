//! The CSV files of a study: one time series per test and controller (`free_tuned_pid.csv`:
//! time, true and measured laser displacement, feedback, each MFC sensor's voltage, controller
//! command, the first actuator's and the exciter's deviations from their bias (columns
//! `control_v`, `exciter_v`, the names of files written before), power) and per test the FFT amplitude and the Welch
//! PSD of every controller on a shared frequency grid (`free_fft.csv`, `free_psd.csv`; one
//! file per run if the grids differ).

use crate::job::{Run, StudyResult};
use quell_report::{OutputFolder, ReportError};

use super::names::Labels;

/// The fixed leading columns of a time-series CSV.
pub const TIME_COLUMNS: [&str; 4] = ["t_s", "displacement_m", "laser_mm", "measurement_mm"];
/// The fixed trailing columns.
pub const DRIVE_COLUMNS: [&str; 4] = ["command_v", "control_v", "exciter_v", "power_w"];

/// Writes every CSV file; returns their names.
pub fn write(out: &OutputFolder, r: &StudyResult, labels: &Labels) -> Result<Vec<String>, ReportError> {
    let mut files = Vec::new();
    for run in &r.runs {
        let name = format!(
            "{}_{}",
            labels.test(run.test_index),
            labels.controller(&run.controller)
        );
        time_series(out, &name, run, &r.rig_model.sensors)?;
        files.push(format!("{name}.csv"));
    }
    for (index, _, label) in &labels.tests {
        let runs: Vec<&Run> = r.runs.iter().filter(|x| x.test_index == *index).collect();
        files.extend(spectra(out, label, &runs, labels)?);
    }
    Ok(files)
}

/// The header of a time series with `sensors` (names, or numbers if they do not match).
pub fn time_header(sensors: &[String], count: usize) -> Vec<String> {
    let mut header: Vec<String> = TIME_COLUMNS.iter().map(|s| (*s).to_owned()).collect();
    header.extend((0..count).map(|k| match sensors.get(k) {
        Some(name) if sensors.len() == count => format!("sensor_v_{name}"),
        _ => format!("sensor_v_{k}"),
    }));
    header.extend(DRIVE_COLUMNS.iter().map(|s| (*s).to_owned()));
    header
}

fn time_series(out: &OutputFolder, name: &str, run: &Run, sensors: &[String]) -> Result<(), ReportError> {
    let rec = &run.record;
    let header = time_header(sensors, rec.sensor_v.len());
    let mut columns: Vec<&[f64]> = vec![
        &rec.time_s,
        &rec.displacement_m,
        &rec.laser_mm,
        &rec.measurement_mm,
    ];
    columns.extend(rec.sensor_v.iter().map(Vec::as_slice));
    columns.extend([
        rec.command_v.as_slice(),
        &rec.actuator_deviation_v,
        &rec.exciter_deviation_v,
        &rec.power_w,
    ]);
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    out.write_csv(name, &header, &columns)?;
    Ok(())
}

/// The spectra of one test's runs.
fn spectra(
    out: &OutputFolder,
    label: &str,
    runs: &[&Run],
    labels: &Labels,
) -> Result<Vec<String>, ReportError> {
    let Some(first) = runs.first() else {
        return Ok(Vec::new());
    };
    type Pick = fn(&Run) -> (&[f64], &[f64]);
    let kinds: [(&str, &str, Pick); 2] = [
        ("fft", "fft_amplitude_mm", |r| {
            (&r.spectra.fft_frequency_hz, &r.spectra.fft_amplitude_mm)
        }),
        ("psd", "psd_mm2_per_hz", |r| {
            (&r.spectra.psd_frequency_hz, &r.spectra.psd_mm2_per_hz)
        }),
    ];
    let mut files = Vec::new();
    for (suffix, quantity, pick) in kinds {
        let grid = pick(first).0;
        let shared = runs.iter().all(|r| pick(r).0 == grid);
        if shared {
            let mut header = vec!["frequency_hz".to_owned()];
            let mut columns: Vec<&[f64]> = vec![grid];
            for r in runs {
                header.push(format!("{quantity}_{}", labels.controller(&r.controller)));
                columns.push(pick(r).1);
            }
            let header: Vec<&str> = header.iter().map(String::as_str).collect();
            let name = format!("{label}_{suffix}");
            out.write_csv(&name, &header, &columns)?;
            files.push(format!("{name}.csv"));
        } else {
            for r in runs {
                let (f, v) = pick(r);
                let name = format!("{label}_{}_{suffix}", labels.controller(&r.controller));
                out.write_csv(&name, &["frequency_hz", quantity], &[f, v])?;
                files.push(format!("{name}.csv"));
            }
        }
    }
    Ok(files)
}
