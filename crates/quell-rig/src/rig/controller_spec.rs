//! Controllers named in a configuration: a closed choice of kinds ([`ControllerKind`], parsed
//! from its name with an error naming `controller.kind`) and their parameters
//! ([`ControllerSpec`]), built into a boxed [`Controller`] at the DAQ's sample time. Units: the
//! measurement is the feedback signal in millimetres, the output the DAQ command in volts.

use std::str::FromStr;

use quell_control::controller::{
    Controller, OutputLimits, Pid, PidConfig, PidGains, Ppf, PpfConfig, Rolloff, VelocityFeedback,
    VelocityFeedbackConfig,
};
use serde::{Deserialize, Serialize};

use super::RigError;
use crate::plant::ConfigError;

/// The kinds of controller a configuration can name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// No control (`none`).
    None,
    /// PID (`pid`).
    Pid,
    /// Direct velocity feedback (`velocity-feedback`).
    VelocityFeedback,
    /// Positive position feedback (`ppf`).
    Ppf,
}

impl ControllerKind {
    /// The accepted names.
    pub const NAMES: [&'static str; 4] = ["none", "pid", "velocity-feedback", "ppf"];
}

impl FromStr for ControllerKind {
    type Err = ConfigError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "none" => Ok(Self::None),
            "pid" => Ok(Self::Pid),
            "velocity-feedback" => Ok(Self::VelocityFeedback),
            "ppf" => Ok(Self::Ppf),
            other => Err(ConfigError::new(
                "controller.kind",
                format!("\"{other}\""),
                format!(
                    "unknown controller kind; expected one of {}",
                    Self::NAMES.join(", ")
                ),
            )),
        }
    }
}

/// The optional second-order low-pass roll-off in series with a PID, on its error:
/// R(s) = ω_r²/(s² + 2ζ_r·ω_r·s + ω_r²) with ω_r = 2π·`frequency_hz`
/// ([`quell_control::controller::Rolloff`]). Without it a PID is the paper's
/// P + I/s + D·N·s/(s + N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RolloffSpec {
    /// Corner f_r \[Hz\], below the DAQ's Nyquist frequency.
    pub frequency_hz: f64,
    /// Damping ratio ζ_r \[1\], > 0 (1/√2: Butterworth).
    pub damping_ratio: f64,
}

impl RolloffSpec {
    /// The filter in quell-control's terms.
    pub fn law(&self) -> Rolloff {
        Rolloff {
            frequency_rad_s: std::f64::consts::TAU * self.frequency_hz,
            damping_ratio: self.damping_ratio,
        }
    }

    /// Checks f_r > 0 below the Nyquist frequency 1/(2T) and ζ_r > 0; keys `{prefix}.frequency_hz`
    /// and `{prefix}.damping_ratio`.
    pub fn validate(&self, prefix: &str, sample_time_s: f64) -> Result<(), ConfigError> {
        let nyquist_hz = 0.5 / sample_time_s;
        if !(self.frequency_hz.is_finite() && self.frequency_hz > 0.0 && self.frequency_hz < nyquist_hz) {
            return Err(ConfigError::new(
                format!("{prefix}.frequency_hz"),
                self.frequency_hz,
                format!("must lie in (0, {nyquist_hz}) Hz, below the DAQ's Nyquist frequency"),
            ));
        }
        ConfigError::positive(&format!("{prefix}.damping_ratio"), self.damping_ratio)?;
        Ok(())
    }
}

/// A PID as the rig runs it: Simulink-form P + I/s + D·N·s/(s + N) on e = 0 − y, with
/// trapezoidal integrator and filter (as the tuner's controllers), no output limits (the DAQ
/// and the amplifier limit), and, if given, the roll-off R(s) on e ahead of it. Serialized flat
/// (`kp`, `ki`, `kd`, `filter_n_rad_s`, `rolloff`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PidSpec {
    /// K_p [V/mm], K_i [V/(mm·s)], K_d [V·s/mm].
    #[serde(flatten)]
    pub gains: PidGains,
    /// Derivative filter coefficient N [rad/s].
    pub filter_n_rad_s: f64,
    /// The low-pass roll-off on the error, if any (absent: the paper's PID).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolloff: Option<RolloffSpec>,
}

impl PidSpec {
    /// The PID configuration with its roll-off at `sample_time_s` \[s\].
    pub fn config(&self, sample_time_s: f64) -> PidConfig {
        PidConfig {
            rolloff: self.rolloff.map(|r| r.law()),
            ..PidConfig::trapezoidal(self.gains, self.filter_n_rad_s, sample_time_s)
        }
    }
}

/// A controller with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ControllerSpec {
    /// No control.
    None,
    /// A PID ([`PidSpec`]).
    Pid(PidSpec),
    /// u = −g·ω_c·s/(s + ω_c)·y.
    VelocityFeedback {
        /// g [V·s/mm].
        gain: f64,
        /// Differentiator cut-off ω_c [rad/s].
        cutoff_rad_s: f64,
    },
    /// u = +g·ω_f²/(s² + 2ζ_fω_f s + ω_f²)·y.
    Ppf {
        /// g [V/mm].
        gain: f64,
        /// ω_f [rad/s].
        frequency_rad_s: f64,
        /// ζ_f [-].
        damping_ratio: f64,
    },
}

impl ControllerSpec {
    /// The kind.
    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::None => ControllerKind::None,
            Self::Pid(_) => ControllerKind::Pid,
            Self::VelocityFeedback { .. } => ControllerKind::VelocityFeedback,
            Self::Ppf { .. } => ControllerKind::Ppf,
        }
    }

    /// The controller at `sample_time_s` \[s\] (`None` for no control).
    pub fn build(&self, sample_time_s: f64) -> Result<Option<Box<dyn Controller>>, RigError> {
        let t = sample_time_s;
        Ok(match *self {
            Self::None => None,
            Self::Pid(p) => Some(Box::new(Pid::new(&p.config(t))?)),
            Self::VelocityFeedback { gain, cutoff_rad_s } => {
                Some(Box::new(VelocityFeedback::new(&VelocityFeedbackConfig {
                    gain,
                    cutoff_rad_s,
                    sample_time_s: t,
                    limits: OutputLimits::UNLIMITED,
                })?))
            }
            Self::Ppf {
                gain,
                frequency_rad_s,
                damping_ratio,
            } => Some(Box::new(Ppf::new(&PpfConfig {
                gain,
                frequency_rad_s,
                damping_ratio,
                sample_time_s: t,
                limits: OutputLimits::UNLIMITED,
            })?)),
        })
    }
}
