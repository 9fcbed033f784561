//! Metrics of a recorded test, as plain serialisable data for `summary.json`. Every metric is
//! computed on the laser displacement as the DAQ measured it \[mm\] (the paper's reference
//! sensor), so sensor noise and quantisation count as they would on the rig.
//!
//! - Settling time (free test): see [`SETTLING_DEFINITION`].
//! - Residual amplitude over the last `residual_window_s` of the record: the mean of the peak
//!   envelope and √2·RMS (the amplitude of a sinusoid of that RMS).
//! - Peak control voltage (largest |deviation from the bias| of the first actuator) and peak
//!   power into the actuator patches.
//! - Spectra of the analysed segment (the decay after the release for the free test, the whole
//!   record otherwise): Hann-windowed FFT amplitude spectrum \[mm\] and Welch PSD [mm²/Hz]; the
//!   first-mode peak is the interpolated largest bin within ±`first_mode_band` of f₁.
//! - Reductions of a controlled run against a baseline: 100·(1 − controlled/baseline) [%] for
//!   settling and residuals, 20·log₁₀(baseline/controlled) \[dB\] for the first-mode peak.

use quell_signal::{
    DEFAULT_SETTLING_FRACTION, Detrend, Settling, WelchConfig, Window, amplitude_spectrum, interpolated_peak,
    peak_envelope, reduction_db, reduction_percent, residual_amplitude, settling_time, welch,
};
use serde::Serialize;

use super::TestRecord;
use crate::plant::ConfigError;
use crate::rig::RigError;

/// The settling-time definition used by [`settling_at_release`], as reported.
pub const SETTLING_DEFINITION: &str = "settling time = t_s − t_r, where t_r is the release (exciter \
switched off) and t_s the last time at which the peak envelope of the measured laser displacement \
exceeds the fraction (3 %) of A_r; the peak envelope joins the parabola-refined peaks of |x|, at \
least 0.7 half-periods of the first frequency apart, by straight lines over the whole record \
(excitation and decay), A_r is its value at t_r (interpolated between the last peak before and the \
first peak after the release), and the crossing is interpolated linearly between samples; 'not \
settled' if the envelope still exceeds the threshold at the end of the record";

/// Metric settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MetricsConfig {
    /// Settling fraction of the amplitude at release (default
    /// `quell_signal::DEFAULT_SETTLING_FRACTION`, 0.03).
    pub settling_fraction: f64,
    /// Trailing window of the residual amplitude \[s\] (default 5).
    pub residual_window_s: f64,
    /// Welch segment length \[s\] (default 4.096; clamped to the segment).
    pub welch_segment_s: f64,
    /// Half-width of the first-mode search band as a fraction of f₁ (default 0.2).
    pub first_mode_band: f64,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        Self {
            settling_fraction: DEFAULT_SETTLING_FRACTION,
            residual_window_s: 5.0,
            welch_segment_s: 4.096,
            first_mode_band: 0.2,
        }
    }
}

impl MetricsConfig {
    fn validate(&self) -> Result<(), ConfigError> {
        let f = self.settling_fraction;
        if !(f > 0.0 && f < 1.0) {
            return Err(ConfigError::new(
                "metrics.settling_fraction",
                f,
                "must be in (0, 1)",
            ));
        }
        ConfigError::positive("metrics.residual_window_s", self.residual_window_s)?;
        ConfigError::positive("metrics.welch_segment_s", self.welch_segment_s)?;
        let b = self.first_mode_band;
        if !(b > 0.0 && b < 1.0) {
            return Err(ConfigError::new(
                "metrics.first_mode_band",
                b,
                "must be in (0, 1)",
            ));
        }
        Ok(())
    }
}

/// Settling after the release.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettlingMetric {
    /// Settling time from the release \[s\]; `None` if not settled within the record.
    pub time_s: Option<f64>,
    /// Release time t_r \[s\].
    pub release_time_s: f64,
    /// Envelope at the release A_r \[mm\].
    pub reference_amplitude_mm: f64,
    /// Threshold fraction·A_r \[mm\].
    pub threshold_mm: f64,
    /// The fraction.
    pub fraction: f64,
    /// Envelope at the end of the record \[mm\].
    pub final_envelope_mm: f64,
    /// Record length after the release \[s\].
    pub record_after_release_s: f64,
    /// [`SETTLING_DEFINITION`].
    pub definition: String,
}

/// Residual vibration over the trailing window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResidualMetric {
    /// Window length used \[s\].
    pub window_s: f64,
    /// Mean of the peak envelope \[mm\].
    pub envelope_mean_mm: f64,
    /// √2·RMS \[mm\].
    pub rms_sqrt2_mm: f64,
}

/// The first-mode peak of the amplitude spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FirstModePeak {
    /// Interpolated peak frequency \[Hz\].
    pub frequency_hz: f64,
    /// Interpolated peak amplitude \[mm\].
    pub amplitude_mm: f64,
}

/// The metrics of one test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TestMetrics {
    /// `free`, `sine` or `noise`.
    pub test: &'static str,
    /// Free test only.
    pub settling: Option<SettlingMetric>,
    /// Residual amplitude.
    pub residual: ResidualMetric,
    /// Largest |first actuator's deviation| (voltage at the patch minus the bias) \[V\].
    /// Serialised as `peak_control_v`, the key of the files written before the rename.
    #[serde(rename = "peak_control_v")]
    pub peak_actuator_deviation_v: f64,
    /// Largest power into the actuator patches \[W\].
    pub peak_power_w: f64,
    /// Samples with an actuator command clamped to the window.
    pub clamped_samples: u64,
    /// Samples with the exciter command clamped.
    pub exciter_clamped_samples: u64,
    /// Samples in which an MFC sensor input clipped at the DAQ's ±range.
    pub sensor_clipped_samples: u64,
    /// First-mode spectral peak.
    pub first_mode: FirstModePeak,
}

/// Spectra of the analysed segment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectra {
    /// FFT bin frequencies \[Hz\].
    pub fft_frequency_hz: Vec<f64>,
    /// Hann-windowed amplitude spectrum \[mm\].
    pub fft_amplitude_mm: Vec<f64>,
    /// Welch bin frequencies \[Hz\].
    pub psd_frequency_hz: Vec<f64>,
    /// Welch PSD [mm²/Hz].
    pub psd_mm2_per_hz: Vec<f64>,
}

/// A controlled run against its uncontrolled baseline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comparison {
    /// Settling-time reduction [%] (both runs settled).
    pub settling_reduction_percent: Option<f64>,
    /// Residual envelope-mean reduction [%].
    pub residual_envelope_reduction_percent: f64,
    /// Residual √2·RMS reduction [%].
    pub residual_rms_reduction_percent: f64,
    /// First-mode peak reduction \[dB\].
    pub first_mode_peak_reduction_db: f64,
}

fn envelope_distance(sample_rate_hz: f64, first_frequency_hz: f64) -> usize {
    ((0.7 * sample_rate_hz / (2.0 * first_frequency_hz)).floor() as usize).max(1)
}

/// Settling of `x_mm` after `release_index` (see [`SETTLING_DEFINITION`]).
pub fn settling_at_release(
    x_mm: &[f64],
    release_index: usize,
    sample_rate_hz: f64,
    first_frequency_hz: f64,
    fraction: f64,
) -> Result<SettlingMetric, RigError> {
    assert!(release_index < x_mm.len(), "release inside the record");
    let envelope = peak_envelope(x_mm, envelope_distance(sample_rate_hz, first_frequency_hz))?;
    let after = &envelope[release_index..];
    let reference = after[0];
    let threshold = fraction * reference;
    let time_s = match settling_time(after, sample_rate_hz, reference, fraction)? {
        Settling::Settled { time_s } => Some(time_s),
        Settling::NotSettled { .. } => None,
    };
    Ok(SettlingMetric {
        time_s,
        release_time_s: release_index as f64 / sample_rate_hz,
        reference_amplitude_mm: reference,
        threshold_mm: threshold,
        fraction,
        final_envelope_mm: after[after.len() - 1],
        record_after_release_s: (after.len() - 1) as f64 / sample_rate_hz,
        definition: SETTLING_DEFINITION.to_string(),
    })
}

/// The metrics of `record`.
pub fn evaluate(record: &TestRecord, config: &MetricsConfig) -> Result<TestMetrics, RigError> {
    config.validate()?;
    let (fs, f1) = (record.sample_rate_hz, record.first_frequency_hz);
    let x = &record.laser_mm;
    let settling = match record.release_index {
        Some(r) => Some(settling_at_release(x, r, fs, f1, config.settling_fraction)?),
        None => None,
    };
    let envelope = peak_envelope(x, envelope_distance(fs, f1))?;
    let window_s = config.residual_window_s.min(x.len() as f64 / fs);
    let residual = residual_amplitude(x, &envelope, fs, window_s)?;
    let spectrum = amplitude_spectrum(segment(record), fs, Window::Hann)?;
    let (frequency_hz, amplitude_mm) = interpolated_peak(
        &spectrum,
        f1 * (1.0 - config.first_mode_band),
        f1 * (1.0 + config.first_mode_band),
    )?;
    let max_abs = |v: &[f64]| v.iter().fold(0.0_f64, |m, a| m.max(a.abs()));
    Ok(TestMetrics {
        test: record.test.name(),
        settling,
        residual: ResidualMetric {
            window_s,
            envelope_mean_mm: residual.envelope_mean,
            rms_sqrt2_mm: residual.rms_sqrt2,
        },
        peak_actuator_deviation_v: max_abs(&record.actuator_deviation_v),
        peak_power_w: max_abs(&record.power_w),
        clamped_samples: record.clamped_samples,
        exciter_clamped_samples: record.exciter_clamped_samples,
        sensor_clipped_samples: record.sensor_clipped_samples,
        first_mode: FirstModePeak {
            frequency_hz,
            amplitude_mm,
        },
    })
}

/// The analysed segment: the decay of a free test, the whole record otherwise.
fn segment(record: &TestRecord) -> &[f64] {
    &record.laser_mm[record.release_index.unwrap_or(0)..]
}

/// FFT amplitude spectrum and Welch PSD of the analysed segment.
pub fn spectra(record: &TestRecord, config: &MetricsConfig) -> Result<Spectra, RigError> {
    config.validate()?;
    let fs = record.sample_rate_hz;
    let x = segment(record);
    let spectrum = amplitude_spectrum(x, fs, Window::Hann)?;
    let segment_len = ((config.welch_segment_s * fs).round() as usize).clamp(2, x.len().max(2));
    let psd = welch(
        x,
        fs,
        &WelchConfig {
            segment_len,
            overlap: segment_len / 2,
            window: Window::Hann,
            detrend: Detrend::Mean,
        },
    )?;
    Ok(Spectra {
        fft_frequency_hz: spectrum.frequency_hz,
        fft_amplitude_mm: spectrum.amplitude,
        psd_frequency_hz: psd.frequency_hz,
        psd_mm2_per_hz: psd.density,
    })
}

/// Reductions of `controlled` against `baseline`.
pub fn compare(baseline: &TestMetrics, controlled: &TestMetrics) -> Result<Comparison, RigError> {
    let settling = match (&baseline.settling, &controlled.settling) {
        (Some(b), Some(c)) => match (b.time_s, c.time_s) {
            (Some(tb), Some(tc)) => Some(reduction_percent(tb, tc)?),
            _ => None,
        },
        _ => None,
    };
    let (b, c) = (&baseline.residual, &controlled.residual);
    Ok(Comparison {
        settling_reduction_percent: settling,
        residual_envelope_reduction_percent: reduction_percent(b.envelope_mean_mm, c.envelope_mean_mm)?,
        residual_rms_reduction_percent: reduction_percent(b.rms_sqrt2_mm, c.rms_sqrt2_mm)?,
        first_mode_peak_reduction_db: reduction_db(
            baseline.first_mode.amplitude_mm,
            controlled.first_mode.amplitude_mm,
        )?,
    })
}
