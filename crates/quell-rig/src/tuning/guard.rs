//! The closed-loop guard of the tuning objective: a candidate PID's loop on the rig's linear
//! plant ([`crate::rig::loop_plant`], the DAQ delay and hold) over every plant mode, and the
//! penalty for what a controller one would put on a real panel must not do: lose stability,
//! take damping from any mode (spillover), or leave less than the configured gain and phase
//! margins. The violation is
//!
//!   v = [unstable]·(1 + 100·(ρ − 1)) + Σᵢ step(lᵢ − tol)
//!       + step((GM_min − GM)/GM_min) + step((PM_min − PM)/PM_min),   step(x) = [x > 0]·(1 + x),
//!
//! with lᵢ = (ζᵢ,open − ζᵢ,closed)/ζᵢ,open the relative damping loss of mode i, ρ the closed
//! loop's spectral radius, tol the relative damping loss allowed, GM in dB and PM in degrees
//! (no phase crossover: infinite GM; no gain crossover: no PM shortfall); the objective adds
//! `penalty`·v. The unit step makes each limit a hard constraint for the GA: without it the
//! best candidate sits on a limit and misses it by round-off.
//!
//! Below the tolerance the guard also reports the total loss Σᵢ max(lᵢ, 0)
//! ([`GuardScore::damping_loss`]), which the objective charges continuously with its
//! `spillover_weight`: a mode's resonant amplitude scales as 1/ζ, so a relative loss lᵢ raises
//! that mode's resonant response by about lᵢ, the currency of the objective's residual ratios.
//! A continuous charge at the guard's penalty (1000 per unit of loss) was tried and drives the
//! GA to gains at their lower bounds without reaching zero loss on the single board (the
//! 31 Hz mode still lost 0.05 %): no PID with a roll-off can add damping to every mode of a
//! non-collocated loop whose modal signs alternate (see the study's notes).

use quell_control::analysis::{SampledPlant, analyze_loop};
use quell_control::controller::PidConfig;
use quell_control::lti::StateSpace;
use serde::{Deserialize, Serialize};

use crate::plant::ConfigError;
use crate::rig::{LoopSummary, RigError};

/// Limits on the closed loop (keys `tuning.loop.*`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoopLimits {
    /// Smallest gain margin \[dB\] (default 6).
    pub min_gain_margin_db: f64,
    /// Smallest phase margin \[deg\] (default 30).
    pub min_phase_margin_deg: f64,
    /// Largest loss of any mode's damping ratio relative to its open-loop value, in [0, 1]
    /// (0: no mode may lose any damping; 1: spillover is not penalised, only reported).
    /// Default 0.05: a mode may lose at most 5 % of its open-loop ratio. Not 0, because a
    /// non-collocated loop with finite bandwidth always moves some higher mode a little: with
    /// the roll-off ([`crate::rig::RolloffSpec`]) the embedded boards' opposite-sign modes
    /// (single board 14.6 Hz, double board 2.83 Hz) gain damping, while same-sign modes above
    /// the corner (single board 31 and 41 Hz) lose 1–2 % of theirs, which no design on one
    /// laser loop removes. Without a roll-off the opposite-sign mode loses damping in
    /// proportion to what the first mode gains, so a plain PID meets this limit only with a
    /// weak derivative gain.
    pub damping_loss_tolerance: f64,
    /// Objective units added per unit of violation (default 1000; 0 switches the guard off).
    pub penalty: f64,
}

impl Default for LoopLimits {
    fn default() -> Self {
        Self {
            min_gain_margin_db: 6.0,
            min_phase_margin_deg: 30.0,
            damping_loss_tolerance: 0.05,
            penalty: 1000.0,
        }
    }
}

impl LoopLimits {
    /// Checks every setting; keys `tuning.loop.*`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::non_negative("tuning.loop.min_gain_margin_db", self.min_gain_margin_db)?;
        ConfigError::non_negative("tuning.loop.min_phase_margin_deg", self.min_phase_margin_deg)?;
        ConfigError::non_negative("tuning.loop.penalty", self.penalty)?;
        let tol = self.damping_loss_tolerance;
        if !(tol.is_finite() && (0.0..=1.0).contains(&tol)) {
            return Err(ConfigError::new(
                "tuning.loop.damping_loss_tolerance",
                tol,
                "must be in [0, 1]",
            ));
        }
        Ok(())
    }

    /// The violation v of a loop (see the module documentation; 0: within every limit).
    pub fn violation(&self, s: &LoopSummary) -> f64 {
        let mut v = 0.0;
        if !s.stable {
            v += 1.0 + 100.0 * (s.spectral_radius - 1.0).max(0.0);
        }
        let spillover_penalised = self.damping_loss_tolerance < 1.0;
        for m in s.modes.iter().filter(|_| spillover_penalised) {
            if m.open_damping_ratio > 0.0 {
                let loss = (m.open_damping_ratio - m.closed_damping_ratio) / m.open_damping_ratio;
                v += step(loss - self.damping_loss_tolerance);
            }
        }
        if let Some(gm) = s.gain_margin_db
            && self.min_gain_margin_db > 0.0
        {
            v += step((self.min_gain_margin_db - gm) / self.min_gain_margin_db);
        }
        if let Some(pm) = s.phase_margin_deg
            && self.min_phase_margin_deg > 0.0
        {
            v += step((self.min_phase_margin_deg - pm) / self.min_phase_margin_deg);
        }
        v
    }
}

/// [x > 0]·(1 + x): a limit missed by x (relative) costs at least one unit of violation.
fn step(x: f64) -> f64 {
    if x > 0.0 { 1.0 + x } else { 0.0 }
}

/// The rig's linear loop path with the limits the tuner holds a candidate to.
#[derive(Debug, Clone)]
pub struct LoopGuard {
    path: StateSpace,
    delay_samples: usize,
    sampled: SampledPlant,
    /// The limits.
    pub limits: LoopLimits,
}

impl LoopGuard {
    /// The guard of `path` (the continuous path from the DAQ command \[V\] to the feedback
    /// signal \[mm\], [`crate::rig::loop_plant`]) sampled at `sample_time_s` \[s\] behind the DAQ's
    /// `delay_samples`.
    pub fn new(
        path: StateSpace,
        sample_time_s: f64,
        delay_samples: usize,
        limits: LoopLimits,
    ) -> Result<Self, RigError> {
        Ok(Self {
            sampled: SampledPlant::new(&path, sample_time_s, delay_samples)?,
            path,
            delay_samples,
            limits,
        })
    }

    /// The closed loop of the PID `config` on the path.
    pub fn summary(&self, config: &PidConfig) -> Result<LoopSummary, RigError> {
        let c = config.discrete_tf()?.to_ss()?;
        Ok(LoopSummary::of(&analyze_loop(
            &self.path,
            &c,
            self.delay_samples,
        )?))
    }

    /// The loop as the penalty needs it, with the margins on the sampled plant's cached grid:
    /// with every mode followed if a damping loss below 1 is penalised, else only its poles
    /// and margins (a mode losing all its damping is an unstable loop, which the poles show).
    fn penalised_summary(&self, config: &PidConfig) -> Result<LoopSummary, RigError> {
        if self.limits.damping_loss_tolerance < 1.0 {
            return Ok(LoopSummary::of(&self.sampled.analyze(&config.discrete_tf()?)?));
        }
        let (poles, margins) = self.sampled.poles_and_margins(&config.discrete_tf()?)?;
        let spectral_radius = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
        Ok(LoopSummary {
            stable: spectral_radius < 1.0,
            spectral_radius,
            gain_margin_db: margins.gain_margin_db(),
            phase_margin_deg: margins.phase_margin_deg(),
            modes: Vec::new(),
        })
    }

    /// `penalty`·v of the PID `config` (+∞ if the loop cannot be analysed).
    pub fn penalty(&self, config: &PidConfig) -> f64 {
        self.score(config).penalty
    }

    /// The penalty and the total damping loss of the PID `config` (+∞ both if the loop
    /// cannot be analysed).
    pub fn score(&self, config: &PidConfig) -> GuardScore {
        if self.limits.penalty == 0.0 {
            return GuardScore::default();
        }
        match self.penalised_summary(config) {
            Ok(s) => GuardScore {
                penalty: self.limits.penalty * self.limits.violation(&s),
                damping_loss: damping_loss(&s),
            },
            Err(_) => GuardScore {
                penalty: f64::INFINITY,
                damping_loss: f64::INFINITY,
            },
        }
    }
}

/// What the guard charges a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GuardScore {
    /// `penalty`·v (objective units).
    pub penalty: f64,
    /// Σᵢ max(lᵢ, 0) over the followed modes \[1\] (0 when spillover is not penalised).
    pub damping_loss: f64,
}

/// Σᵢ max(lᵢ, 0): every mode's relative loss of damping ratio.
fn damping_loss(s: &LoopSummary) -> f64 {
    s.modes
        .iter()
        .filter(|m| m.open_damping_ratio > 0.0)
        .map(|m| ((m.open_damping_ratio - m.closed_damping_ratio) / m.open_damping_ratio).max(0.0))
        .sum()
}
