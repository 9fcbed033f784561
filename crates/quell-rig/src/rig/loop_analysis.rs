//! The rig's feedback loop as a linear sampled system, and its closed-loop analysis with a
//! controller over every plant mode. Owns [`loop_plant`] (the continuous path from the DAQ
//! command [V] to the feedback signal [mm]) and [`analyze_controller`] (its closed loop with a
//! [`ControllerSpec`] through the DAQ's delay and zero-order hold, summarised as
//! [`LoopSummary`]).
//!
//! The path, from the module documentation of [`super`]: the command `u` [V at the DAQ] reaches
//! actuator j as `polarity_j·gain·u` [V] (the amplifier's gain, its window, slew and power
//! limits and the DAQ's quantisation left out: the loop is the small-signal one), the plant
//! moves the laser point by `y` [m] and the controller sees `1000·y` [mm] (laser feedback) or
//! the sensor's open-circuit voltage through the divider's high-pass `r·sτ/(1 + sτ)` times the
//! calibration's mm/V (MFC feedback). The command waits `daq.delay_samples` samples and is
//! held over each sample; [`quell_control::analysis::analyze_loop`] samples the path by a
//! zero-order hold, adds the delay and closes the loop with u = C(z)·(0 − y).
//!
//! Sign convention: the rig's PID acts on e = 0 − y, so its C(z) is the PID's own; velocity
//! feedback and PPF act on the measurement (u = law·y), so their C(z) is minus the law.

use nalgebra::DMatrix;
use quell_control::analysis::{ClosedLoopAnalysis, analyze_loop};
use quell_control::controller::OutputLimits;
use quell_control::controller::{PpfConfig, VelocityFeedbackConfig};
use quell_control::lti::{StateSpace, TransferFunction};
use serde::{Deserialize, Serialize};

use super::{ControllerSpec, Feedback, RigConfig, RigError};
use crate::plant::ConfigError;

/// One plant mode before and after closing the loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModeDamping {
    /// Open-loop natural frequency \[Hz\] (the sampled plant pole).
    pub open_frequency_hz: f64,
    /// Open-loop damping ratio \[1\].
    pub open_damping_ratio: f64,
    /// Closed-loop natural frequency \[Hz\] (the continuation of that pole).
    pub closed_frequency_hz: f64,
    /// Closed-loop damping ratio \[1\] (negative: unstable).
    pub closed_damping_ratio: f64,
}

impl ModeDamping {
    /// Closed- minus open-loop damping ratio (negative: the controller removes damping).
    pub fn damping_change(&self) -> f64 {
        self.closed_damping_ratio - self.open_damping_ratio
    }
}

/// The closed loop of one controller on the rig's linear loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopSummary {
    /// Whether every closed-loop pole lies inside the unit circle.
    pub stable: bool,
    /// Largest closed-loop pole modulus \[1\].
    pub spectral_radius: f64,
    /// Gain margin \[dB\] closest to 0 dB; `None`: the phase never reaches −180° (infinite).
    pub gain_margin_db: Option<f64>,
    /// Phase margin \[deg\] closest to 0°; `None`: |L| never crosses 1.
    pub phase_margin_deg: Option<f64>,
    /// Every oscillatory plant mode, by open-loop frequency.
    pub modes: Vec<ModeDamping>,
}

impl LoopSummary {
    /// The summary of an analysed loop.
    pub fn of(analysis: &ClosedLoopAnalysis) -> Self {
        Self {
            stable: analysis.is_stable(),
            spectral_radius: analysis.spectral_radius(),
            gain_margin_db: analysis.margins.gain_margin_db(),
            phase_margin_deg: analysis.margins.phase_margin_deg(),
            modes: analysis
                .modes
                .iter()
                .map(|m| ModeDamping {
                    open_frequency_hz: m.open_loop.frequency_hz,
                    open_damping_ratio: m.open_loop.damping_ratio,
                    closed_frequency_hz: m.closed_loop.frequency_hz,
                    closed_damping_ratio: m.closed_loop.damping_ratio,
                })
                .collect(),
        }
    }

    /// The modes whose damping ratio the loop lowers by more than `tolerance` (spillover).
    pub fn spillover(&self, tolerance: f64) -> impl Iterator<Item = &ModeDamping> {
        self.modes.iter().filter(move |m| m.damping_change() < -tolerance)
    }

    /// "mode k (f Hz: ζ open → closed)" for every mode that loses damping (k from 1).
    pub fn damping_losses(&self) -> Vec<String> {
        self.modes
            .iter()
            .enumerate()
            .filter(|(_, m)| m.damping_change() < 0.0)
            .map(|(k, m)| {
                format!(
                    "mode {} ({:.2} Hz: ζ {:.4} → {:.4})",
                    k + 1,
                    m.open_frequency_hz,
                    m.open_damping_ratio,
                    m.closed_damping_ratio
                )
            })
            .collect()
    }

    /// The smallest closed- minus open-loop damping ratio over the modes (0 without modes).
    pub fn worst_damping_change(&self) -> f64 {
        self.modes
            .iter()
            .map(ModeDamping::damping_change)
            .fold(0.0, f64::min)
    }
}

/// The continuous SISO path from the DAQ command \[V\] to the controller's feedback signal \[mm\]
/// of `plant` on a rig configured by `config` (see the module documentation). `plant` is the
/// rig's continuous plant model: inputs [actuators…, the exciter] \[V\], outputs [laser \[m\],
/// sensors… \[V\]].
pub fn loop_plant(config: &RigConfig, plant: &StateSpace) -> Result<StateSpace, RigError> {
    let actuators = plant.n_inputs().saturating_sub(1);
    let polarity = |j: usize| config.actuator_polarity.get(j).copied().unwrap_or(1.0);
    let gain = config.amplifier.gain_v_per_v;
    let mut b = DMatrix::zeros(plant.n_states(), 1);
    let mut d = DMatrix::zeros(plant.n_outputs(), 1);
    for j in 0..actuators {
        b += plant.b().column(j) * (polarity(j) * gain);
        d += plant.d().column(j) * (polarity(j) * gain);
    }
    let (row, sensor_chain) = match config.feedback {
        Feedback::Laser => (0, TransferFunction::gain(1e3, plant.domain())?),
        Feedback::Mfc { sensor, calibration } => {
            let tau = config.mfc_sensor.time_constant_s();
            let k = config.mfc_sensor.divider_ratio() * calibration.mm_per_v;
            (
                1 + sensor,
                TransferFunction::continuous(vec![k * tau, 0.0], vec![tau, 1.0])?,
            )
        }
    };
    if row >= plant.n_outputs() {
        return Err(ConfigError::new(
            "rig.feedback.sensor",
            row - 1,
            format!("the plant model has {} sensor outputs", plant.n_outputs() - 1),
        )
        .into());
    }
    let c = plant.c().rows(row, 1).into_owned();
    let d = d.rows(row, 1).into_owned();
    let path = StateSpace::new(plant.a().clone(), b, c, d, plant.domain())?;
    Ok(path.series(&sensor_chain.to_ss()?)?)
}

impl ControllerSpec {
    /// The controller's discrete transfer function C(z) at `sample_time_s` \[s\] in the loop
    /// convention u = C(z)·(0 − y) (see the module documentation); `None` for no control.
    pub fn loop_tf(&self, sample_time_s: f64) -> Result<Option<TransferFunction>, RigError> {
        let t = sample_time_s;
        let negated = |tf: TransferFunction| -> Result<TransferFunction, RigError> {
            let num = tf.num().iter().map(|c| -c).collect();
            Ok(TransferFunction::new(num, tf.den().to_vec(), tf.domain())?)
        };
        Ok(match *self {
            Self::None => None,
            Self::Pid(p) => Some(p.config(t).discrete_tf()?),
            Self::VelocityFeedback { gain, cutoff_rad_s } => {
                let law = quell_control::controller::VelocityFeedback::new(&VelocityFeedbackConfig {
                    gain,
                    cutoff_rad_s,
                    sample_time_s: t,
                    limits: OutputLimits::UNLIMITED,
                })?;
                Some(negated(law.discrete_tf()?)?)
            }
            Self::Ppf {
                gain,
                frequency_rad_s,
                damping_ratio,
            } => {
                let law = quell_control::controller::Ppf::new(&PpfConfig {
                    gain,
                    frequency_rad_s,
                    damping_ratio,
                    sample_time_s: t,
                    limits: OutputLimits::UNLIMITED,
                })?;
                Some(negated(law.discrete_tf()?)?)
            }
        })
    }
}

/// The closed loop of `spec` on `plant` (the rig's continuous plant model, as for
/// [`loop_plant`]) on a rig configured by `config`; `None` for no control.
pub fn analyze_controller(
    config: &RigConfig,
    plant: &StateSpace,
    spec: &ControllerSpec,
) -> Result<Option<LoopSummary>, RigError> {
    let t = config.daq.sample_time_s();
    let Some(c) = spec.loop_tf(t)? else {
        return Ok(None);
    };
    let path = loop_plant(config, plant)?;
    let analysis = analyze_loop(&path, &c.to_ss()?, config.daq.delay_samples)?;
    Ok(Some(LoopSummary::of(&analysis)))
}
