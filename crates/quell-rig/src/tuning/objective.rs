//! The tuning objective: a PID with given gains (on a fixed template: filter, discretisation,
//! limits) runs the free-vibration test on the rig from the common release state; the score is
//!
//! - [`Objective::Itae`] (default): ITAE = ∫₀^{T_d} t·|y(t)| dt [mm·s²] of the laser
//!   displacement y over the decay (the structure's motion, also with MFC feedback), t from
//!   the release (trapezoidal rule on the samples), or
//! - [`Objective::SettlingTime`]: the settling time of the laser displacement after the release
//!   [s] ([`crate::protocol::SETTLING_DEFINITION`], 3 %); a run that does not settle scores
//!   (record after release) + (final envelope / threshold), above every settled run and still
//!   ranking by how far from settled it ended,
//!
//! plus `saturation_penalty` × (samples in which the actuator window clamped the command),
//! plus, with a [`LoopGuard`], its penalty for an unstable loop, lost modal damping or margins
//! below the limits ([`super::guard`]).

use quell_control::analysis::itae;
use quell_control::controller::{Pid, PidConfig, PidGains};
use serde::{Deserialize, Serialize};

use super::LoopGuard;
use crate::plant::{ConfigError, Plant};
use crate::protocol::{Released, TestKind, excite_free, settling_at_release};
use crate::rig::{Rig, RigError};

/// What the GA minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// ITAE of the laser displacement over the decay [mm·s²].
    #[default]
    Itae,
    /// Settling time after the release \[s\].
    SettlingTime,
}

/// One evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObjectiveValue {
    /// The score: `base` + penalty.
    pub value: f64,
    /// ITAE [mm·s²] or settling score \[s\].
    pub base: f64,
    /// Samples clamped by the actuator window.
    pub clamped_samples: u64,
    /// The closed-loop guard's penalty (0 without a guard).
    pub loop_penalty: f64,
}

/// The free-test objective with its shared excitation.
#[derive(Debug, Clone)]
pub struct PidObjective<P> {
    released: Released<P>,
    template: PidConfig,
    objective: Objective,
    saturation_penalty: f64,
    guard: Option<LoopGuard>,
}

/// Settling fraction of the settling-time objective (the metrics' 3 %).
const SETTLING_FRACTION: f64 = quell_signal::DEFAULT_SETTLING_FRACTION;

impl<P: Plant + Clone> PidObjective<P> {
    /// Runs the excitation of the free `test` once. `template` fixes everything but the gains
    /// and must build a valid PID at the rig's sample time; `saturation_penalty` ≥ 0 is in
    /// objective units per clamped sample (key `tuning.saturation_penalty`).
    pub fn new(
        rig: &Rig<P>,
        test: &TestKind,
        template: &PidConfig,
        objective: Objective,
        saturation_penalty: f64,
    ) -> Result<Self, RigError> {
        ConfigError::non_negative("tuning.saturation_penalty", saturation_penalty)?;
        rig.check_controller(&Pid::new(template)?)?;
        Ok(Self {
            released: excite_free(rig, test)?,
            template: *template,
            objective,
            saturation_penalty,
            guard: None,
        })
    }

    /// The objective with the closed-loop guard's penalty added.
    pub fn with_guard(mut self, guard: Option<LoopGuard>) -> Self {
        self.guard = guard;
        self
    }

    /// The template with these gains.
    pub fn pid_config(&self, gains: &PidGains) -> PidConfig {
        self.template.with_gains(*gains)
    }

    /// The rig at the release and the excitation record.
    pub fn released(&self) -> &Released<P> {
        &self.released
    }

    /// Scores the gains.
    pub fn evaluate(&self, gains: &PidGains) -> Result<ObjectiveValue, RigError> {
        let mut pid = Pid::new(&self.pid_config(gains))?;
        let (y, clamped) = self.released.decay_laser_mm(&mut pid)?;
        let record = &self.released.record;
        let fs = record.sample_rate_hz;
        let base = match self.objective {
            Objective::Itae => itae(&y, 1.0 / fs),
            Objective::SettlingTime => {
                let release = record.laser_mm.len();
                let mut x = record.laser_mm.clone();
                x.extend_from_slice(&y);
                let s = settling_at_release(&x, release, fs, record.first_frequency_hz, SETTLING_FRACTION)?;
                match s.time_s {
                    Some(t) => t,
                    None => s.record_after_release_s + s.final_envelope_mm / s.threshold_mm,
                }
            }
        };
        let loop_penalty = self
            .guard
            .as_ref()
            .map_or(0.0, |g| g.penalty(&self.pid_config(gains)));
        Ok(ObjectiveValue {
            value: base + self.saturation_penalty * clamped as f64 + loop_penalty,
            base,
            clamped_samples: clamped,
            loop_penalty,
        })
    }

    /// The score, or +∞ if the run failed or is not finite (what the GA ranks).
    pub fn value(&self, gains: &PidGains) -> f64 {
        match self.evaluate(gains) {
            Ok(v) if v.value.is_finite() => v.value,
            _ => f64::INFINITY,
        }
    }
}
