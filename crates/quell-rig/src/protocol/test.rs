//! The three tests and how they drive the rig. The free test is split at the release
//! ([`excite_free`] → [`Released`]) so that a tuner can run the identical excitation once and
//! each candidate controller only over the decay.

use std::f64::consts::PI;

use quell_control::controller::Controller;
use quell_signal::{NoiseSpec, band_limited_noise};
use serde::{Deserialize, Serialize};

use super::TestRecord;
use crate::plant::{ConfigError, Plant};
use crate::rig::{Rig, RigError};

/// A test of the protocol.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TestKind {
    /// Free vibration: the exciter drives its configured amplitude at the first frequency f₁
    /// for `excite_cycles` whole cycles, then is switched off (the release at
    /// t_r = excite_cycles/f₁, rounded to a sample); the record lasts `record_s` from the start
    /// of the excitation (so it must exceed t_r). Control is engaged bumplessly at the
    /// release: during the excitation the controller is updated with the feedback signal but
    /// its output is gated off (no derivative kick from a state reset at the release).
    Free {
        /// Whole excitation cycles at f₁.
        excite_cycles: usize,
        /// Record length from the start of the excitation \[s\].
        record_s: f64,
    },
    /// A sine disturbance through the exciter for the whole record.
    Sine {
        /// Record length \[s\].
        duration_s: f64,
        /// Amplitude at the DAQ output \[V\].
        drive_v: f64,
        /// Frequency \[Hz\].
        frequency_hz: f64,
    },
    /// Band-limited Gaussian noise through the exciter for the whole record.
    Noise {
        /// Record length \[s\].
        duration_s: f64,
        /// RMS at the DAQ output \[V\].
        rms_v: f64,
        /// Pass band (low, high) \[Hz\].
        band_hz: (f64, f64),
        /// Noise seed.
        seed: u64,
    },
}

impl TestKind {
    /// `free`, `sine` or `noise`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Free { .. } => "free",
            Self::Sine { .. } => "sine",
            Self::Noise { .. } => "noise",
        }
    }

    /// Samples in the record at `sample_rate_hz`.
    pub fn samples(&self, sample_rate_hz: f64) -> usize {
        let duration = match *self {
            Self::Free { record_s, .. } => record_s,
            Self::Sine { duration_s, .. } | Self::Noise { duration_s, .. } => duration_s,
        };
        (duration * sample_rate_hz).round() as usize
    }

    /// The release sample of a free test with first frequency `first_frequency_hz`.
    pub fn release_index(&self, sample_rate_hz: f64, first_frequency_hz: f64) -> Option<usize> {
        match *self {
            Self::Free { excite_cycles, .. } => {
                Some((excite_cycles as f64 * sample_rate_hz / first_frequency_hz).round() as usize)
            }
            _ => None,
        }
    }

    /// Checks the settings (keys `free.*`, `sine.*`, `noise.*`).
    pub fn validate(&self, sample_rate_hz: f64, first_frequency_hz: f64) -> Result<(), ConfigError> {
        let nyquist = sample_rate_hz / 2.0;
        match *self {
            Self::Free {
                excite_cycles,
                record_s,
            } => {
                if excite_cycles == 0 {
                    return Err(ConfigError::new("free.excite_cycles", 0, "must be at least 1"));
                }
                ConfigError::positive("free.record_s", record_s)?;
                let release_s = excite_cycles as f64 / first_frequency_hz;
                let release = self
                    .release_index(sample_rate_hz, first_frequency_hz)
                    .unwrap_or(0);
                if record_s <= release_s || self.samples(sample_rate_hz) < release + 2 {
                    return Err(ConfigError::new(
                        "free.record_s",
                        record_s,
                        format!(
                            "the test is shorter than its release time {release_s} s \
                             ({excite_cycles} cycles at {first_frequency_hz} Hz)"
                        ),
                    ));
                }
            }
            Self::Sine {
                duration_s,
                drive_v,
                frequency_hz,
            } => {
                ConfigError::positive("sine.duration_s", duration_s)?;
                ConfigError::finite("sine.drive_v", drive_v)?;
                let f = ConfigError::positive("sine.frequency_hz", frequency_hz)?;
                if f >= nyquist {
                    return Err(ConfigError::new(
                        "sine.frequency_hz",
                        f,
                        format!("must be below {nyquist} Hz"),
                    ));
                }
            }
            Self::Noise {
                duration_s,
                rms_v,
                band_hz: (lo, hi),
                ..
            } => {
                ConfigError::positive("noise.duration_s", duration_s)?;
                ConfigError::positive("noise.rms_v", rms_v)?;
                if !(lo >= 0.0 && hi > lo && hi <= nyquist) {
                    return Err(ConfigError::new(
                        "noise.band_hz",
                        format!("[{lo}, {hi}]"),
                        format!("needs 0 <= low < high <= {nyquist} Hz"),
                    ));
                }
            }
        }
        if self.samples(sample_rate_hz) < 2 {
            return Err(ConfigError::new(
                format!("{}.duration_s", self.name()),
                self.samples(sample_rate_hz),
                "the record needs at least 2 samples",
            ));
        }
        Ok(())
    }
}

/// Runs `test` on `rig` from rest (the rig and the controller are reset first).
pub fn run_test<P: Plant>(
    rig: &mut Rig<P>,
    test: &TestKind,
    mut controller: Option<&mut (dyn Controller + '_)>,
) -> Result<TestRecord, RigError> {
    let (fs, f1) = prepare(rig, test, controller.as_deref())?;
    if let Some(c) = controller.as_deref_mut() {
        c.reset();
    }
    let n = test.samples(fs);
    let mut record = TestRecord::new(*test, fs, f1, rig.plant().channels().sensors.len());
    match *test {
        TestKind::Free { .. } => {
            let release = test.release_index(fs, f1).unwrap_or(0);
            let drive = rig.config().exciter.drive_v;
            run_samples(rig, &mut record, release, |k| free_drive(drive, f1, fs, k), None)?;
            record.release_index = Some(release);
            if let Some(c) = controller.as_deref_mut() {
                track(c, &record.measurement_mm);
            }
            run_samples(rig, &mut record, n - release, |_| 0.0, controller)?;
        }
        TestKind::Sine { .. } | TestKind::Noise { .. } => {
            let drive = exciter_drive(test, fs, n)?.unwrap_or_default();
            run_samples(rig, &mut record, n, |k| drive[k], controller)?;
        }
    }
    Ok(record)
}

/// A free test stopped at its release: the rig's state then and the record so far.
#[derive(Debug, Clone)]
pub struct Released<P> {
    /// The rig at the release.
    pub rig: Rig<P>,
    /// The excitation part of the record.
    pub record: TestRecord,
    /// Samples from the release to the end of the record.
    pub decay_samples: usize,
}

/// Runs the excitation of the free test `Free { excite_cycles, record_s }` on a reset copy of
/// `rig` (no control).
pub fn excite_free<P: Plant + Clone>(rig: &Rig<P>, test: &TestKind) -> Result<Released<P>, RigError> {
    if !matches!(test, TestKind::Free { .. }) {
        return Err(ConfigError::new("test.kind", test.name(), "excite_free needs a free test").into());
    }
    let mut rig = rig.clone();
    let (fs, f1) = prepare(&mut rig, test, None)?;
    let release = test.release_index(fs, f1).unwrap_or(0);
    let mut record = TestRecord::new(*test, fs, f1, rig.plant().channels().sensors.len());
    let drive = rig.config().exciter.drive_v;
    run_samples(
        &mut rig,
        &mut record,
        release,
        |k| free_drive(drive, f1, fs, k),
        None,
    )?;
    record.release_index = Some(release);
    Ok(Released {
        decay_samples: test.samples(fs) - release,
        rig,
        record,
    })
}

impl<P: Plant + Clone> Released<P> {
    /// The complete record with `controller` (reset first) acting from the release.
    pub fn finish(&self, mut controller: Option<&mut (dyn Controller + '_)>) -> Result<TestRecord, RigError> {
        let mut rig = self.rig.clone();
        if let Some(c) = controller.as_deref_mut() {
            rig.check_controller(&*c)?;
            c.reset();
            track(c, &self.record.measurement_mm);
        }
        let mut record = self.record.clone();
        run_samples(&mut rig, &mut record, self.decay_samples, |_| 0.0, controller)?;
        Ok(record)
    }

    /// Only the laser displacement as measured \[mm\] over the decay with `controller` (reset
    /// first), and the number of samples clamped by the actuator window: what a tuning
    /// objective needs. The laser is the structure's motion whatever the controller feeds back
    /// (with MFC feedback the controller sees the sensor, the score the tip).
    pub fn decay_laser_mm(&self, controller: &mut dyn Controller) -> Result<(Vec<f64>, u64), RigError> {
        let mut rig = self.rig.clone();
        rig.check_controller(controller)?;
        controller.reset();
        track(controller, &self.record.measurement_mm);
        let before = rig.clamped_samples();
        let mut x = Vec::with_capacity(self.decay_samples);
        for _ in 0..self.decay_samples {
            x.push(rig.step(Some(&mut *controller), 0.0)?.laser_mm);
        }
        Ok((x, rig.clamped_samples() - before))
    }
}

/// Validates the test and the controller's sample time, resets the rig; returns (fs, f₁).
fn prepare<P: Plant>(
    rig: &mut Rig<P>,
    test: &TestKind,
    controller: Option<&dyn Controller>,
) -> Result<(f64, f64), RigError> {
    let fs = rig.sample_rate_hz();
    let f1 = rig.config().exciter.frequency_hz;
    test.validate(fs, f1)?;
    if let Some(c) = controller {
        rig.check_controller(c)?;
    }
    rig.reset();
    Ok((fs, f1))
}

/// Bumpless engagement: the controller follows the feedback signal of the excitation with
/// its output gated off, so its filters and integrator are warm at the release.
fn track(controller: &mut dyn Controller, measurement_mm: &[f64]) {
    for &y in measurement_mm {
        controller.update(0.0, y);
    }
}

/// The exciter's drive of a sine or noise `test` over its first `n` samples at `fs` [Hz]
/// [V at the DAQ]; `None` for the free test (its drive ends at the release).
pub(crate) fn exciter_drive(test: &TestKind, fs: f64, n: usize) -> Result<Option<Vec<f64>>, RigError> {
    match *test {
        TestKind::Free { .. } => Ok(None),
        TestKind::Sine {
            drive_v,
            frequency_hz,
            ..
        } => Ok(Some(
            (0..n).map(|k| free_drive(drive_v, frequency_hz, fs, k)).collect(),
        )),
        TestKind::Noise {
            rms_v,
            band_hz: (low_hz, high_hz),
            seed,
            ..
        } => Ok(Some(band_limited_noise(&NoiseSpec {
            rms: rms_v,
            low_hz,
            high_hz,
            sample_rate_hz: fs,
            samples: n,
            seed,
        })?)),
    }
}

fn free_drive(amplitude_v: f64, frequency_hz: f64, fs: f64, k: usize) -> f64 {
    amplitude_v * (2.0 * PI * frequency_hz * k as f64 / fs).sin()
}

fn run_samples<P: Plant>(
    rig: &mut Rig<P>,
    record: &mut TestRecord,
    n: usize,
    drive: impl Fn(usize) -> f64,
    mut controller: Option<&mut (dyn Controller + '_)>,
) -> Result<(), RigError> {
    let offset = record.len();
    for k in 0..n {
        let sample = rig.step(controller.as_deref_mut(), drive(offset + k))?;
        record.push(&sample, rig.sensor_v());
    }
    Ok(())
}
