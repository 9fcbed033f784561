//! The test figures (paper Figs. 13–21): per test the measured laser displacement and the
//! actuator voltage of every controller overlaid over time, the FFT amplitude spectrum and the
//! Welch PSD on log axes up to a few times the first frequency; and the residual amplitudes of
//! every test and controller as bars.

use crate::job::{ControllerId, Run, StudyResult};
use quell_report::{BarFigure, BarSeries, LineFigure, Series, SeriesColor, SeriesStyle};
use quell_rig::protocol::TestKind;

use super::names::Labels;
use super::{Fig, controller_title};

/// Spectra are drawn up to this multiple of the first frequency (at least `SPECTRUM_MIN_HZ`).
const SPECTRUM_F1_MULTIPLE: f64 = 10.0;
/// Smallest upper end of the spectrum plots [Hz].
const SPECTRUM_MIN_HZ: f64 = 25.0;
/// Decades of the FFT amplitude shown below its peak (PSD: twice as many).
const FFT_DECADES: f64 = 5.0;

/// Every per-test figure and the residual bars.
pub fn figures(r: &StudyResult, labels: &Labels) -> Vec<Fig> {
    let mut figs = Vec::new();
    for (index, _, label) in &labels.tests {
        let runs: Vec<(usize, &Run)> = r
            .runs
            .iter()
            .filter(|x| x.test_index == *index)
            .map(|x| (controller_position(labels, &x.controller), x))
            .collect();
        let Some((_, first)) = runs.first() else {
            continue;
        };
        let what = describe(&first.record.test, first.record.first_frequency_hz);
        figs.push(displacement(label, &what, &runs));
        if let Some(f) = control(label, &what, &runs) {
            figs.push(f);
        }
        let f_max = spectrum_limit(first);
        figs.extend(spectrum(label, &what, &runs, f_max, Spectrum::Fft));
        figs.extend(spectrum(label, &what, &runs, f_max, Spectrum::Psd));
    }
    figs.extend(residual_bars(r, labels));
    figs
}

fn controller_position(labels: &Labels, id: &ControllerId) -> usize {
    labels.controllers.iter().position(|(n, _)| n == id).unwrap_or(0)
}

/// The colour of controller `position`: no control in grey, then the palette.
fn style(position: usize) -> SeriesStyle {
    let color = if position == 0 {
        SeriesColor::Rgb(110, 110, 110)
    } else {
        SeriesColor::Palette(position)
    };
    SeriesStyle {
        color,
        width_px: if position == 0 { 1 } else { 2 },
        ..SeriesStyle::default()
    }
}

/// "free vibration (5 cycles at 2.361 Hz, released at 2.12 s)" and the like.
pub fn describe(test: &TestKind, f1_hz: f64) -> String {
    match *test {
        TestKind::Free { excite_cycles, .. } => format!(
            "free vibration ({excite_cycles} cycles at {f1_hz:.3} Hz, released at {:.2} s)",
            excite_cycles as f64 / f1_hz
        ),
        TestKind::Sine {
            drive_v,
            frequency_hz,
            ..
        } => format!("sine disturbance ({drive_v} V at {frequency_hz:.3} Hz)"),
        TestKind::Noise { rms_v, band_hz, .. } => format!(
            "noise disturbance ({rms_v} V RMS, {}–{} Hz)",
            band_hz.0, band_hz.1
        ),
    }
}

fn displacement(label: &str, what: &str, runs: &[(usize, &Run)]) -> Fig {
    let mut fig = LineFigure::new(
        format!("Laser displacement, {what}"),
        "Time (s)",
        "Displacement (mm)",
    );
    for &(k, run) in runs {
        fig.series.push(
            Series::new(
                controller_title(&run.controller),
                run.record.time_s.clone(),
                run.record.laser_mm.clone(),
            )
            .with_style(style(k)),
        );
    }
    Fig::new(
        format!("{label}_displacement"),
        fig.into(),
        format!(
            "{}: laser displacement as the DAQ measured it, every controller overlaid.",
            capitalise(what)
        ),
    )
}

fn control(label: &str, what: &str, runs: &[(usize, &Run)]) -> Option<Fig> {
    let mut fig = LineFigure::new(
        format!("Actuator voltage, {what}"),
        "Time (s)",
        "Voltage about the bias (V)",
    );
    for &(k, run) in runs.iter().filter(|(_, r)| r.controller != ControllerId::None) {
        fig.series.push(
            Series::new(
                controller_title(&run.controller),
                run.record.time_s.clone(),
                run.record.actuator_deviation_v.clone(),
            )
            .with_style(style(k)),
        );
    }
    (!fig.series.is_empty()).then(|| {
        Fig::new(
            format!("{label}_control"),
            fig.into(),
            format!(
                "{}: the first actuator's voltage about the amplifier bias (the rated window clamps it).",
                capitalise(what)
            ),
        )
    })
}

fn spectrum_limit(run: &Run) -> f64 {
    let nyquist = 0.5 * run.record.sample_rate_hz;
    let mut f = (SPECTRUM_F1_MULTIPLE * run.record.first_frequency_hz).max(SPECTRUM_MIN_HZ);
    if let TestKind::Noise { band_hz, .. } = run.record.test {
        f = f.max(1.25 * band_hz.1);
    }
    f.min(nyquist)
}

#[derive(Clone, Copy)]
enum Spectrum {
    Fft,
    Psd,
}

fn spectrum(label: &str, what: &str, runs: &[(usize, &Run)], f_max: f64, kind: Spectrum) -> Option<Fig> {
    let (title, y_label, suffix, decades) = match kind {
        Spectrum::Fft => ("FFT amplitude", "Amplitude (mm)", "fft", FFT_DECADES),
        Spectrum::Psd => ("Welch PSD", "PSD (mm²/Hz)", "psd", 2.0 * FFT_DECADES),
    };
    let mut fig = LineFigure::new(format!("{title}, {what}"), "Frequency (Hz)", y_label);
    fig.log_y = true;
    let mut peak = 0.0_f64;
    for &(k, run) in runs {
        let s = &run.spectra;
        let (f, v) = match kind {
            Spectrum::Fft => (&s.fft_frequency_hz, &s.fft_amplitude_mm),
            Spectrum::Psd => (&s.psd_frequency_hz, &s.psd_mm2_per_hz),
        };
        let (x, y): (Vec<f64>, Vec<f64>) = f
            .iter()
            .zip(v)
            .filter(|(f, v)| **f > 0.0 && **f <= f_max && **v > 0.0 && v.is_finite())
            .map(|(f, v)| (*f, *v))
            .unzip();
        if x.is_empty() {
            continue;
        }
        peak = y.iter().fold(peak, |a, &b| a.max(b));
        fig.series
            .push(Series::new(controller_title(&run.controller), x, y).with_style(style(k)));
    }
    if fig.series.is_empty() || !(peak > 0.0 && peak.is_finite()) {
        return None;
    }
    fig.x_range = Some((0.0, f_max));
    fig.y_range = Some((peak * 10f64.powf(-decades), 2.0 * peak));
    let caption = match kind {
        Spectrum::Fft => "Hann-windowed FFT amplitude spectrum of the measured laser displacement",
        Spectrum::Psd => "Welch power spectral density of the measured laser displacement",
    };
    let segment = if what.starts_with("free") {
        "the decay after the release"
    } else {
        "the whole record"
    };
    Some(Fig::new(
        format!("{label}_{suffix}"),
        fig.into(),
        format!("{}: {caption} over {segment}.", capitalise(what)),
    ))
}

fn residual_bars(r: &StudyResult, labels: &Labels) -> Option<Fig> {
    let categories: Vec<String> = labels.tests.iter().map(|(_, _, l)| l.clone()).collect();
    let series: Vec<BarSeries> = labels
        .controllers
        .iter()
        .enumerate()
        .map(|(k, (id, _))| {
            let values = labels
                .tests
                .iter()
                .map(|(i, _, _)| {
                    r.tests
                        .iter()
                        .find(|t| t.test_index == *i && &t.controller == id)
                        .map_or(0.0, |t| 1e3 * t.residual_amplitude_m)
                })
                .collect();
            BarSeries::new(controller_title(id), values).with_color(style(k).color)
        })
        .collect();
    if categories.is_empty() || series.is_empty() {
        return None;
    }
    let fig = BarFigure {
        title: "Residual vibration amplitude (mean of the peak envelope, last window)".into(),
        x_label: "Test".into(),
        y_label: "Residual amplitude (mm)".into(),
        categories,
        series,
        show_values: true,
        ..BarFigure::default()
    };
    Some(Fig::new(
        "residuals",
        fig.into(),
        "Residual amplitude of every test and controller (mean of the peak envelope over the last window of the record).",
    ))
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
