//! The tuner's copies of the protocol's continuous tests (sine and noise): each test runs
//! without control once, up to the last `window_s` of its record (the engagement); every
//! candidate then continues the same record from that state, engaged bumplessly (its filters
//! and integrator follow the feedback signal of the pre-roll with the output gated off, as in
//! the free test), for the window. The score is the residual amplitude of the laser
//! displacement over the window's second half, as the study's check measures it (the mean of
//! the peak envelope, [`crate::protocol::evaluate`]), relative to the uncontrolled residual
//! over the same samples.
//!
//! Why a window and not the whole test: the whole record (1.2 T_s + 10 s) costs per candidate
//! about as much as the closed-loop guard (single board: 22 k samples, 23 ms; double board:
//! 45 k samples, 57 ms on this machine), twice per candidate. The window starts from the
//! uncontrolled steady state, so a candidate that damps the structure weakly is still near
//! that state at the window's end and scores high: the shortening is conservative for the
//! weakly damped candidates and exact for those that settle within the first half.

use quell_control::controller::Controller;
use quell_signal::{peak_envelope, residual_amplitude};

use crate::plant::{ConfigError, Plant};
use crate::protocol::{TestKind, exciter_drive};
use crate::rig::{Rig, RigError};

/// A continuous test held at its engagement.
#[derive(Debug, Clone)]
pub(crate) struct Continued<P> {
    rig: Rig<P>,
    /// The feedback signal of the pre-roll \[mm\] (the bumpless engagement follows it).
    measurement_mm: Vec<f64>,
    /// The exciter drive over the window [V at the DAQ].
    drive_v: Vec<f64>,
    /// The uncontrolled residual over the window's second half \[mm\].
    pub baseline_mm: f64,
    /// Envelope peak spacing \[samples\].
    distance: usize,
}

impl<P: Plant + Clone> Continued<P> {
    /// Runs the sine or noise `test` on a reset copy of `rig` without control up to its last
    /// `window_s` \[s\] (the whole test if shorter) and the uncontrolled window once.
    pub fn engage(rig: &Rig<P>, test: &TestKind, window_s: f64) -> Result<Self, RigError> {
        let fs = rig.sample_rate_hz();
        let f1 = rig.config().exciter.frequency_hz;
        test.validate(fs, f1)?;
        ConfigError::positive("tuning.test_window_s", window_s)?;
        let n = test.samples(fs);
        let window = ((window_s * fs).round() as usize).clamp(2, n);
        let drive = drive(test, fs, n)?;
        let mut rig = rig.clone();
        rig.reset();
        let engage = n - window;
        let mut measurement_mm = Vec::with_capacity(engage);
        for &d in &drive[..engage] {
            measurement_mm.push(rig.step(None, d)?.measurement_mm);
        }
        let mut held = Self {
            rig,
            measurement_mm,
            drive_v: drive[engage..].to_vec(),
            baseline_mm: 0.0,
            distance: ((0.7 * fs / (2.0 * f1)).floor() as usize).max(1),
        };
        held.baseline_mm = held.run(None)?.0;
        if !(held.baseline_mm > 0.0 && held.baseline_mm.is_finite()) {
            return Err(ConfigError::new(
                format!("tests.{}", test.name()),
                held.baseline_mm,
                "the uncontrolled residual in the tuner's window is not positive",
            )
            .into());
        }
        Ok(held)
    }

    /// The residual \[mm\] over the window's second half with `controller` (reset, then
    /// engaged bumplessly), and the samples clamped by the actuator window.
    pub fn residual_mm(&self, controller: &mut dyn Controller) -> Result<(f64, u64), RigError> {
        self.rig.check_controller(controller)?;
        controller.reset();
        for &y in &self.measurement_mm {
            controller.update(0.0, y);
        }
        self.run(Some(controller))
    }

    fn run(&self, mut controller: Option<&mut dyn Controller>) -> Result<(f64, u64), RigError> {
        let mut rig = self.rig.clone();
        let before = rig.clamped_samples();
        let mut x = Vec::with_capacity(self.drive_v.len());
        for &d in &self.drive_v {
            x.push(rig.step(controller.as_deref_mut(), d)?.laser_mm);
        }
        let fs = rig.sample_rate_hz();
        let envelope = peak_envelope(&x, self.distance)?;
        let half_s = 0.5 * x.len() as f64 / fs;
        let residual = residual_amplitude(&x, &envelope, fs, half_s)?;
        Ok((residual.envelope_mean, rig.clamped_samples() - before))
    }
}

/// The exciter drive of a sine or noise test over its `n` samples [V at the DAQ] (the
/// protocol's own).
fn drive(test: &TestKind, fs: f64, n: usize) -> Result<Vec<f64>, RigError> {
    exciter_drive(test, fs, n)?.ok_or_else(|| {
        ConfigError::new(
            "test.kind",
            "free",
            "the tuner's window needs a sine or noise test",
        )
        .into()
    })
}
