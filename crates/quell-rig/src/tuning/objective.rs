//! The tuning objective: a PID with given gains (on a fixed template: filter, roll-off,
//! discretisation, limits) is scored on each plant the tuner is given (the nominal one, or a
//! set of sampled plants, [`TuningPlant`]) by
//!
//!   J = w_free·F/F₀ + w_sine·S/S₀ + w_noise·N/N₀ + w_spill·Σᵢ max(lᵢ, 0)
//!       + `saturation_penalty`·(clamped samples) + the [`LoopGuard`]'s penalty,
//!
//! every term dimensionless:
//!
//! - F: the free test's score from the common release state, [`Objective::Itae`] (default:
//!   ITAE = ∫₀^{T_d} t·|y(t)| dt [mm·s²] of the laser displacement y over the decay, t from the
//!   release, trapezoidal rule) or [`Objective::SettlingTime`] (the settling time after the
//!   release \[s\], [`crate::protocol::SETTLING_DEFINITION`], 3 %; a run that does not settle
//!   scores (record after release) + (final envelope / threshold)); F₀ the same score without
//!   control;
//! - S, N: the residual amplitude of the laser displacement in the tuner's copies of the
//!   protocol's sine and noise tests (their last `window_s`, engaged from the uncontrolled
//!   state, see [`super::continued`]), S₀, N₀ without control: the spillover a controller
//!   causes in the noise test raises N/N₀ above 1, so it costs directly, not only through the
//!   guard's modal damping;
//! - lᵢ: the relative loss of closed-loop mode i's damping ratio against open loop (the guard's
//!   [`super::GuardScore::damping_loss`]; a mode's resonant response scales as 1/ζ, so lᵢ is
//!   about the relative rise of that mode's resonant amplitude, the residual ratios' currency),
//!   charged continuously also below the guard's tolerance;
//! - the clamped samples of all three runs;
//! - the guard's penalty for an unstable loop, lost modal damping or margins below the limits
//!   ([`super::guard`]).
//!
//! The weights are `tuning.free_weight`, `tuning.sine_weight`, `tuning.noise_weight`,
//! `tuning.spillover_weight` (default 1 each: a controller that halves the noise residual
//! gains as much as one that halves the free-decay score); a zero test weight leaves its test
//! out (it is not simulated). Over several
//! plants the scores are aggregated by [`Aggregate`] (mean or worst case).

use quell_control::analysis::itae;
use quell_control::controller::{Pid, PidConfig, PidGains};
use serde::{Deserialize, Serialize};

use super::LoopGuard;
use super::continued::Continued;
use crate::plant::{ConfigError, Plant};
use crate::protocol::{Released, TestKind, excite_free, settling_at_release};
use crate::rig::{Rig, RigError};

/// What the free-test term scores.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// ITAE of the laser displacement over the decay [mm·s²].
    #[default]
    Itae,
    /// Settling time after the release \[s\].
    SettlingTime,
}

/// How the scores over several plants are combined (`tuning.robust.aggregate`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Aggregate {
    /// The mean over the plants (default).
    #[default]
    Mean,
    /// The largest (worst) score.
    Worst,
}

/// The weights of the objective's terms (keys `tuning.free_weight`, `tuning.sine_weight`,
/// `tuning.noise_weight`, `tuning.spillover_weight`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ObjectiveWeights {
    /// Weight of F/F₀ (default 1).
    pub free: f64,
    /// Weight of S/S₀ (default 1; 0: the sine test is left out).
    pub sine: f64,
    /// Weight of N/N₀ (default 1; 0: the noise test is left out).
    pub noise: f64,
    /// Weight of the total relative damping loss Σᵢ max(lᵢ, 0) (default 1).
    pub spillover: f64,
}

impl Default for ObjectiveWeights {
    fn default() -> Self {
        Self {
            free: 1.0,
            sine: 1.0,
            noise: 1.0,
            spillover: 1.0,
        }
    }
}

impl ObjectiveWeights {
    /// Each weight finite and ≥ 0, their sum > 0.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::non_negative("tuning.free_weight", self.free)?;
        ConfigError::non_negative("tuning.sine_weight", self.sine)?;
        ConfigError::non_negative("tuning.noise_weight", self.noise)?;
        ConfigError::non_negative("tuning.spillover_weight", self.spillover)?;
        if self.free + self.sine + self.noise == 0.0 {
            return Err(ConfigError::new(
                "tuning.free_weight",
                0.0,
                "at least one of free_weight, sine_weight, noise_weight must be positive",
            ));
        }
        Ok(())
    }
}

/// One plant the tuner scores a candidate on: the rig (with that plant) and, optionally, the
/// closed-loop guard of its linear loop.
#[derive(Debug, Clone)]
pub struct TuningPlant<P> {
    /// The rig with this plant.
    pub rig: Rig<P>,
    /// Its guard (`None`: no closed-loop penalty).
    pub guard: Option<LoopGuard>,
}

/// The tests the objective runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TuningTests {
    /// The free test (its excitation is shared by every candidate).
    pub free: TestKind,
    /// The protocol's sine test, if scored.
    pub sine: Option<TestKind>,
    /// The protocol's noise test, if scored.
    pub noise: Option<TestKind>,
    /// The controlled window of the sine and noise copies \[s\] (`tuning.test_window_s`).
    pub window_s: f64,
}

impl TuningTests {
    /// Only the free test.
    pub fn free(test: TestKind) -> Self {
        Self {
            free: test,
            sine: None,
            noise: None,
            window_s: 1.0,
        }
    }
}

/// One evaluation on one plant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ObjectiveValue {
    /// The score J.
    pub value: f64,
    /// The free-test score F [mm·s² or s].
    pub base: f64,
    /// F/F₀.
    pub free_ratio: f64,
    /// S/S₀, if the sine test is scored.
    pub sine_ratio: Option<f64>,
    /// N/N₀, if the noise test is scored.
    pub noise_ratio: Option<f64>,
    /// Samples clamped by the actuator window (all runs).
    pub clamped_samples: u64,
    /// Σᵢ max(lᵢ, 0), the total relative damping loss (0 without a guard).
    pub damping_loss: f64,
    /// The closed-loop guard's penalty (0 without a guard).
    pub loop_penalty: f64,
}

/// One plant's shared excitations and uncontrolled scores.
#[derive(Debug, Clone)]
struct Case<P> {
    released: Released<P>,
    free_baseline: f64,
    sine: Option<Continued<P>>,
    noise: Option<Continued<P>>,
    guard: Option<LoopGuard>,
}

/// The objective with its shared excitations on every plant.
#[derive(Debug, Clone)]
pub struct PidObjective<P> {
    cases: Vec<Case<P>>,
    template: PidConfig,
    objective: Objective,
    weights: ObjectiveWeights,
    saturation_penalty: f64,
    aggregate: Aggregate,
}

/// Settling fraction of the settling-time objective (the metrics' 3 %).
const SETTLING_FRACTION: f64 = quell_signal::DEFAULT_SETTLING_FRACTION;

/// The settings of the objective (a part of the GA's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectiveConfig {
    /// The free-test score.
    pub objective: Objective,
    /// The weights.
    pub weights: ObjectiveWeights,
    /// Objective units per clamped sample (≥ 0).
    pub saturation_penalty: f64,
    /// Over several plants.
    pub aggregate: Aggregate,
}

impl<P: Plant + Clone> PidObjective<P> {
    /// Runs the excitations and the uncontrolled references on every plant once. `template`
    /// fixes everything but the gains and must build a valid PID at the rigs' sample time.
    pub fn new(
        plants: &[TuningPlant<P>],
        tests: &TuningTests,
        template: &PidConfig,
        config: &ObjectiveConfig,
    ) -> Result<Self, RigError> {
        ConfigError::non_negative("tuning.saturation_penalty", config.saturation_penalty)?;
        config.weights.validate()?;
        if plants.is_empty() {
            return Err(ConfigError::new("tuning.robust.samples", 0, "the tuner needs a plant").into());
        }
        let pid = Pid::new(template)?;
        let mut cases = Vec::with_capacity(plants.len());
        for p in plants {
            p.rig.check_controller(&pid)?;
            if let Some(g) = &p.guard {
                g.limits.validate()?;
            }
            let continued = |test: Option<TestKind>, weight: f64| {
                test.filter(|_| weight > 0.0)
                    .map(|t| Continued::engage(&p.rig, &t, tests.window_s))
                    .transpose()
            };
            let released = excite_free(&p.rig, &tests.free)?;
            let uncontrolled = released.finish(None)?;
            let release = uncontrolled.release_index.unwrap_or(0);
            let free_baseline = free_score(config.objective, &released, &uncontrolled.laser_mm[release..])?;
            if !(free_baseline > 0.0 && free_baseline.is_finite()) {
                return Err(ConfigError::new(
                    "tuning.decay_s",
                    free_baseline,
                    "the uncontrolled free decay scores no positive value to compare with",
                )
                .into());
            }
            cases.push(Case {
                sine: continued(tests.sine, config.weights.sine)?,
                noise: continued(tests.noise, config.weights.noise)?,
                released,
                free_baseline,
                guard: p.guard.clone(),
            });
        }
        Ok(Self {
            cases,
            template: *template,
            objective: config.objective,
            weights: config.weights,
            saturation_penalty: config.saturation_penalty,
            aggregate: config.aggregate,
        })
    }

    /// The template with these gains.
    pub fn pid_config(&self, gains: &PidGains) -> PidConfig {
        self.template.with_gains(*gains)
    }

    /// The first (nominal) plant's rig at the release and the excitation record.
    pub fn released(&self) -> &Released<P> {
        &self.cases[0].released
    }

    /// Plants scored.
    pub fn plants(&self) -> usize {
        self.cases.len()
    }

    /// Scores the gains on every plant.
    pub fn evaluate(&self, gains: &PidGains) -> Result<Vec<ObjectiveValue>, RigError> {
        let config = self.pid_config(gains);
        self.cases
            .iter()
            .map(|c| self.evaluate_case(c, &config))
            .collect()
    }

    fn evaluate_case(&self, case: &Case<P>, config: &PidConfig) -> Result<ObjectiveValue, RigError> {
        let mut pid = Pid::new(config)?;
        let (y, mut clamped) = case.released.decay_laser_mm(&mut pid)?;
        let base = free_score(self.objective, &case.released, &y)?;
        let free_ratio = base / case.free_baseline;
        let mut value = self.weights.free * free_ratio;
        let mut ratio = |held: &Option<Continued<P>>, weight: f64| -> Result<Option<f64>, RigError> {
            let Some(h) = held else { return Ok(None) };
            let (r, c) = h.residual_mm(&mut pid)?;
            clamped += c;
            value += weight * r / h.baseline_mm;
            Ok(Some(r / h.baseline_mm))
        };
        let sine_ratio = ratio(&case.sine, self.weights.sine)?;
        let noise_ratio = ratio(&case.noise, self.weights.noise)?;
        let guard = case.guard.as_ref().map(|g| g.score(config)).unwrap_or_default();
        value += self.weights.spillover * guard.damping_loss;
        let loop_penalty = guard.penalty;
        Ok(ObjectiveValue {
            value: value + self.saturation_penalty * clamped as f64 + loop_penalty,
            base,
            free_ratio,
            sine_ratio,
            noise_ratio,
            clamped_samples: clamped,
            damping_loss: guard.damping_loss,
            loop_penalty,
        })
    }

    /// The aggregated score, or +∞ if a run failed or a score is not finite (what the GA
    /// ranks).
    pub fn value(&self, gains: &PidGains) -> f64 {
        let config = self.pid_config(gains);
        let mut total = 0.0_f64;
        for case in &self.cases {
            let v = match self.evaluate_case(case, &config) {
                Ok(v) if v.value.is_finite() => v.value,
                _ => return f64::INFINITY,
            };
            total = match self.aggregate {
                Aggregate::Mean => total + v / self.cases.len() as f64,
                Aggregate::Worst => total.max(v),
            };
        }
        total
    }
}

/// The free-test score of the decay `y` [mm] after `released`'s excitation.
fn free_score<P>(objective: Objective, released: &Released<P>, y: &[f64]) -> Result<f64, RigError> {
    let record = &released.record;
    let fs = record.sample_rate_hz;
    Ok(match objective {
        Objective::Itae => itae(y, 1.0 / fs),
        Objective::SettlingTime => {
            let release = record.laser_mm.len();
            let mut x = record.laser_mm.clone();
            x.extend_from_slice(y);
            let s = settling_at_release(&x, release, fs, record.first_frequency_hz, SETTLING_FRACTION)?;
            match s.time_s {
                Some(t) => t,
                None => s.record_after_release_s + s.final_envelope_mm / s.threshold_mm,
            }
        }
    })
}
