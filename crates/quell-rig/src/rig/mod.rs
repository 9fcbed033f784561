//! The ground test rig around a [`Plant`]: the laser probe and the MFC sensor chains, the DAQ
//! (input and output quantisation, one sample of computation delay, zero-order hold), the
//! piezo amplifiers (gain, bias, window, power limit) and the exciter, with plain config
//! structs whose defaults come from the paper and `reference/README.md`. Owns the closed-loop
//! sample [`Rig::step`], the sensor calibration and the named controller kinds.
//!
//! One sample at t_k = k·T:
//! 1. sensors read the plant's outputs at t_k: laser → volts (+ noise, clipped 0–10 V); each
//!    MFC open-circuit voltage → high-pass and divider;
//! 2. DAQ inputs quantise them (±10 V, 16 bit; a sensor outside the range is clipped and counted);
//! 3. the feedback signal in millimetres: the laser volts mapped back to displacement, or a
//!    calibrated sensor's volts × mm/V;
//! 4. the controller (any [`Controller`]) gets setpoint 0 and that measurement, so a PID acts
//!    on e = 0 − y \[mm\] as in the paper's Simulink model; its output u is the DAQ command \[V\];
//! 5. the command waits `delay_samples` (1) samples, then the DAQ output quantises it (±10 V,
//!    16 bit) and holds it;
//! 6. each actuator amplifier (its command times the channel's polarity) and the exciter
//!    amplifier (the exciter drive, quantised by the second analog output) clamp to the window
//!    (counted), slew-limit and give the deviations from the bias \[V\];
//! 7. the plant is stepped with those deviations held to t_{k+1}.

mod amplifier;
mod calibration;
mod controller_spec;
mod daq;
mod error;
mod exciter;
mod laser;
mod loop_analysis;
mod mfc;

pub use amplifier::AmplifierConfig;
pub use calibration::{ModalCoupling, SensorCalibration, SensorCalibrationConfig, calibrate_sensor};
pub use controller_spec::{ControllerKind, ControllerSpec, PidSpec, RolloffSpec};
pub use daq::{DaqConfig, quantize};
pub use error::RigError;
pub use exciter::ExciterConfig;
pub use laser::LaserConfig;
pub use loop_analysis::{LoopSummary, ModeDamping, analyze_controller, loop_plant};
pub use mfc::MfcSensorConfig;
/// The PID gains a [`PidSpec`] holds (quell-control's type, re-exported for the configurations
/// that name a PID).
pub use quell_control::controller::PidGains;

use quell_control::controller::Controller;
use serde::{Deserialize, Serialize};

use crate::plant::{ConfigError, Plant};
use amplifier::Amplifier;
use laser::Laser;
use mfc::MfcChain;

/// Which sensor the controller sees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Feedback {
    /// The laser displacement \[mm\] (default).
    Laser,
    /// An MFC sensor's DAQ volts scaled to millimetres by its calibration.
    Mfc {
        /// Sensor index (0-based).
        sensor: usize,
        /// Its calibration against the laser.
        calibration: SensorCalibration,
    },
}

/// Everything around the plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RigConfig {
    /// The laser probe.
    pub laser: LaserConfig,
    /// Every MFC sensor's chain (the same patch type and divider for all).
    pub mfc_sensor: MfcSensorConfig,
    /// The DAQ.
    pub daq: DaqConfig,
    /// Each actuator's amplifier channel.
    pub amplifier: AmplifierConfig,
    /// The exciter and its amplifier.
    pub exciter: ExciterConfig,
    /// The controller's sensor.
    pub feedback: Feedback,
    /// Sign of the command on each actuator channel (±1; empty: all +1), e.g. −1 for a patch
    /// on the opposite face wired to bend the same way.
    pub actuator_polarity: Vec<f64>,
}

impl Default for RigConfig {
    fn default() -> Self {
        Self {
            laser: LaserConfig::default(),
            mfc_sensor: MfcSensorConfig::default(),
            daq: DaqConfig::default(),
            amplifier: AmplifierConfig::default(),
            exciter: ExciterConfig::default(),
            feedback: Feedback::Laser,
            actuator_polarity: Vec::new(),
        }
    }
}

/// What one [`Rig::step`] saw and did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigSample {
    /// t_k \[s\].
    pub time_s: f64,
    /// True laser-point displacement at t_k \[m\].
    pub displacement_m: f64,
    /// Laser output read by the DAQ \[V\].
    pub laser_v: f64,
    /// Laser displacement as measured \[mm\].
    pub laser_mm: f64,
    /// The feedback signal given to the controller \[mm\].
    pub measurement_mm: f64,
    /// The command: the controller's output at t_k, before the computation delay and the DAQ
    /// output's quantisation [V at the DAQ output] (0 without a controller).
    pub command_v: f64,
    /// First actuator's deviation: its actuator voltage (the voltage at the patch) minus the
    /// amplifier's bias, held over [t_k, t_{k+1}) \[V\] (0 without actuators).
    pub actuator_deviation_v: f64,
    /// The exciter's deviation: the voltage at the exciter patch minus its bias, held over the
    /// sample \[V\].
    pub exciter_deviation_v: f64,
    /// Power into all actuator patches over the sample \[W\].
    pub power_w: f64,
    /// Whether any actuator command was clamped to the window.
    pub clamped: bool,
    /// Whether the exciter command was clamped.
    pub exciter_clamped: bool,
    /// Whether any MFC sensor's divider output lay outside the DAQ input's span (clipped).
    pub sensor_clipped: bool,
}

/// A plant on the rig, with the state of every device.
#[derive(Debug, Clone)]
pub struct Rig<P> {
    plant: P,
    config: RigConfig,
    polarity: Vec<f64>,
    laser: Laser,
    chains: Vec<MfcChain>,
    actuators: Vec<Amplifier>,
    exciter: Amplifier,
    delay: Vec<f64>,
    delay_pos: usize,
    outputs: Vec<f64>,
    /// The plant's inputs: each actuator's deviation, then the exciter's \[V\].
    deviation_v: Vec<f64>,
    sensor_v: Vec<f64>,
    samples: u64,
    clamped_samples: u64,
    exciter_clamped_samples: u64,
    sensor_clipped_samples: u64,
}

impl<P: Plant> Rig<P> {
    /// A validated rig at rest. The plant's sample time must equal the DAQ's (key
    /// `rig.daq.sample_rate_hz`); the plant is reset.
    pub fn new(plant: P, config: RigConfig) -> Result<Self, RigError> {
        validate(&plant, &config)?;
        let t = config.daq.sample_time_s();
        let channels = plant.channels();
        let (n_act, n_sens) = (channels.actuators.len(), channels.sensors.len());
        let polarity = if config.actuator_polarity.is_empty() {
            vec![1.0; n_act]
        } else {
            config.actuator_polarity.clone()
        };
        let mut rig = Self {
            laser: Laser::new(config.laser),
            chains: vec![MfcChain::new(&config.mfc_sensor, t); n_sens],
            actuators: vec![Amplifier::new(config.amplifier, t); n_act],
            exciter: Amplifier::new(config.exciter.amplifier, t),
            delay: vec![0.0; config.daq.delay_samples],
            delay_pos: 0,
            outputs: vec![0.0; 1 + n_sens],
            deviation_v: vec![0.0; n_act + 1],
            sensor_v: vec![0.0; n_sens],
            samples: 0,
            clamped_samples: 0,
            exciter_clamped_samples: 0,
            sensor_clipped_samples: 0,
            polarity,
            plant,
            config,
        };
        rig.reset();
        Ok(rig)
    }

    /// The configuration.
    pub fn config(&self) -> &RigConfig {
        &self.config
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The plant, e.g. to set an initial state after [`reset`](Self::reset).
    pub fn plant_mut(&mut self) -> &mut P {
        &mut self.plant
    }

    /// The plant, giving up the rig (to rebuild it with another configuration).
    pub fn into_plant(self) -> P {
        self.plant
    }

    /// Changes the feedback sensor (validated like [`new`](Self::new)).
    pub fn set_feedback(&mut self, feedback: Feedback) -> Result<(), RigError> {
        let mut config = self.config.clone();
        config.feedback = feedback;
        validate(&self.plant, &config)?;
        self.config = config;
        Ok(())
    }

    /// Sample time T \[s\].
    pub fn sample_time_s(&self) -> f64 {
        self.config.daq.sample_time_s()
    }

    /// Sample rate \[Hz\].
    pub fn sample_rate_hz(&self) -> f64 {
        self.config.daq.sample_rate_hz
    }

    /// Samples stepped since the last reset.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Every sensor's DAQ voltage \[V\] read at the last step.
    pub fn sensor_v(&self) -> &[f64] {
        &self.sensor_v
    }

    /// Samples with an actuator command clamped to the window since the reset.
    pub fn clamped_samples(&self) -> u64 {
        self.clamped_samples
    }

    /// Samples with the exciter command clamped since the reset.
    pub fn exciter_clamped_samples(&self) -> u64 {
        self.exciter_clamped_samples
    }

    /// Samples in which some MFC sensor's input clipped at the DAQ's ±range since the reset.
    pub fn sensor_clipped_samples(&self) -> u64 {
        self.sensor_clipped_samples
    }

    /// Everything back to rest at the biased equilibrium, time 0; the laser noise restarts.
    pub fn reset(&mut self) {
        self.plant.reset();
        self.laser.reset();
        self.chains.iter_mut().for_each(MfcChain::reset);
        self.actuators.iter_mut().for_each(Amplifier::reset);
        self.exciter.reset();
        self.delay.fill(0.0);
        self.delay_pos = 0;
        self.outputs.fill(0.0);
        self.deviation_v.fill(0.0);
        self.sensor_v.fill(0.0);
        self.samples = 0;
        self.clamped_samples = 0;
        self.exciter_clamped_samples = 0;
        self.sensor_clipped_samples = 0;
    }

    /// Error unless the controller runs at the DAQ's sample time (key `controller.sample_time_s`).
    pub fn check_controller(&self, controller: &dyn Controller) -> Result<(), RigError> {
        let (tc, t) = (controller.sample_time_s(), self.sample_time_s());
        if (tc - t).abs() > 1e-9 * t {
            return Err(ConfigError::new(
                "controller.sample_time_s",
                tc,
                format!("must equal the DAQ sample time {t} s"),
            )
            .into());
        }
        Ok(())
    }

    /// One closed-loop sample (see the module documentation) with the exciter drive
    /// `exciter_drive_v` [V at the DAQ] and, if given, the controller.
    ///
    /// # Example
    /// One mode at 2.36 Hz on the default rig: a 1 V exciter drive at the DAQ reaches the
    /// exciter patch as 200 V above its bias (amplifier gain 200 V/V, to the DAQ output's
    /// 16-bit step), and without a controller the command is zero.
    /// ```
    /// use quell_rig::plant::{ModalModel, ModeSpec, PlantChannels, StateSpacePlant};
    /// use quell_rig::rig::{Rig, RigConfig};
    ///
    /// let mode = ModeSpec {
    ///     frequency_hz: 2.36,
    ///     damping_ratio: 0.023,
    ///     input_gain: vec![2e-4, 2e-4], // one actuator, then the exciter [(m/s²)/V]
    ///     laser_gain_m: 1.0,
    ///     sensor_gain_v: vec![200.0],
    /// };
    /// let model = ModalModel { modes: vec![mode] }.to_state_space()?;
    /// let plant = StateSpacePlant::new(&model, PlantChannels::numbered(1, 1), 1e-3, None)?;
    /// let mut rig = Rig::new(plant, RigConfig::default())?;
    /// let sample = rig.step(None, 1.0)?;
    /// assert_eq!(sample.time_s, 0.0);
    /// assert_eq!(sample.command_v, 0.0);
    /// assert!((sample.exciter_deviation_v - 200.0).abs() < 0.1);
    /// assert_eq!(rig.samples(), 1);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn step(
        &mut self,
        controller: Option<&mut (dyn Controller + '_)>,
        exciter_drive_v: f64,
    ) -> Result<RigSample, RigError> {
        let time_s = self.samples as f64 * self.sample_time_s();
        let daq = self.config.daq;
        let displacement_m = self.outputs[0];
        let laser_v = daq.read(self.laser.measure(displacement_m));
        let laser_mm = 1e3 * self.config.laser.to_displacement_m(laser_v);
        let mut sensor_clipped = false;
        for (i, chain) in self.chains.iter_mut().enumerate() {
            let analog_v = chain.filter(self.outputs[1 + i]);
            sensor_clipped |= daq.input_clips(analog_v);
            self.sensor_v[i] = daq.read(analog_v);
        }
        let measurement_mm = match self.config.feedback {
            Feedback::Laser => laser_mm,
            Feedback::Mfc { sensor, calibration } => self.sensor_v[sensor] * calibration.mm_per_v,
        };
        let command_v = match controller {
            Some(c) => c.update(0.0, measurement_mm),
            None => 0.0,
        };
        for (what, value) in [
            ("controller output", command_v),
            ("exciter drive", exciter_drive_v),
        ] {
            if !value.is_finite() {
                return Err(RigError::NonFiniteCommand { what, time_s, value });
            }
        }
        let delayed_command_v = daq.write(self.delayed(command_v));
        let (mut power_w, mut clamped) = (0.0, false);
        for (j, amp) in self.actuators.iter_mut().enumerate() {
            let drive = amp.drive(self.polarity[j] * delayed_command_v);
            self.deviation_v[j] = drive.deviation_v;
            power_w += drive.power_w;
            clamped |= drive.clamped;
        }
        let excitation = self.exciter.drive(daq.write(exciter_drive_v));
        let n_act = self.actuators.len();
        self.deviation_v[n_act] = excitation.deviation_v;
        self.plant.step(&self.deviation_v, &mut self.outputs)?;
        self.samples += 1;
        self.clamped_samples += u64::from(clamped);
        self.exciter_clamped_samples += u64::from(excitation.clamped);
        self.sensor_clipped_samples += u64::from(sensor_clipped);
        Ok(RigSample {
            time_s,
            displacement_m,
            laser_v,
            laser_mm,
            measurement_mm,
            command_v,
            actuator_deviation_v: if n_act > 0 { self.deviation_v[0] } else { 0.0 },
            exciter_deviation_v: excitation.deviation_v,
            power_w,
            clamped,
            exciter_clamped: excitation.clamped,
            sensor_clipped,
        })
    }

    /// Pushes the new command into the computation-delay line and returns the one due now.
    fn delayed(&mut self, command_v: f64) -> f64 {
        if self.delay.is_empty() {
            return command_v;
        }
        let due = std::mem::replace(&mut self.delay[self.delay_pos], command_v);
        self.delay_pos = (self.delay_pos + 1) % self.delay.len();
        due
    }
}

fn validate<P: Plant>(plant: &P, config: &RigConfig) -> Result<(), RigError> {
    config.laser.validate()?;
    config.mfc_sensor.validate()?;
    config.daq.validate()?;
    config.amplifier.validate("rig.amplifier")?;
    config.exciter.validate(config.daq.sample_rate_hz)?;
    let t = config.daq.sample_time_s();
    if (plant.sample_time_s() - t).abs() > 1e-9 * t {
        return Err(ConfigError::new(
            "rig.daq.sample_rate_hz",
            config.daq.sample_rate_hz,
            format!("the plant steps every {} s", plant.sample_time_s()),
        )
        .into());
    }
    let channels = plant.channels();
    let n_act = channels.actuators.len();
    let polarity = &config.actuator_polarity;
    if !polarity.is_empty() && (polarity.len() != n_act || polarity.iter().any(|p| p.abs() != 1.0)) {
        return Err(ConfigError::new(
            "rig.actuator_polarity",
            format!("{polarity:?}"),
            format!("needs {n_act} entries of +1 or −1 (or none)"),
        )
        .into());
    }
    if let Feedback::Mfc { sensor, calibration } = config.feedback {
        let n = channels.sensors.len();
        if sensor >= n {
            return Err(ConfigError::new(
                "rig.feedback.sensor",
                sensor,
                format!("the plant has {n} sensors"),
            )
            .into());
        }
        ConfigError::finite("rig.feedback.calibration.mm_per_v", calibration.mm_per_v)?;
    }
    Ok(())
}
