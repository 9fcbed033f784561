//! The study settings of a scenario as plain data: the rig around the model (`[rig]`), how the
//! model becomes the rig's plants (`[plant]`), extra control laws (`[[controllers]]`), the
//! tuning (`[tuning]`) and the test protocol (`[[tests]]`). Every setting has a default that
//! reproduces the paper's protocol (sections 3.1–3.4); the defaults that depend on the model
//! (first frequency, patch capacitances, settling-time estimate) are `None` here and resolved
//! by the study job from the built model, as documented on each field.

use quell_rig::rig::{
    AmplifierConfig, DaqConfig, ExciterConfig, LaserConfig, MfcSensorConfig, PidGains, RolloffSpec,
};
use quell_rig::tuning::{GaConfig, InitialPidConfig, LoopLimits};

/// All study settings (every table optional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Study {
    /// `[rig]`.
    pub rig: RigSettings,
    /// `[plant]`.
    pub plant: PlantSettings,
    /// `[[controllers]]`: laws run in every test besides no control, the initial PID and the
    /// tuned PID.
    pub controllers: Vec<ControllerSetting>,
    /// `[tuning]`.
    pub tuning: TuningSettings,
    /// `[[tests]]`; empty: the default protocol (free, sine, noise with default settings).
    pub tests: Vec<TestSetting>,
}

/// The controller's sensor.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum FeedbackSetting {
    /// The laser displacement (default).
    #[default]
    Laser,
    /// A calibrated MFC sensor patch.
    Mfc {
        /// Its name; `None`: the first sensor patch.
        sensor: Option<String>,
    },
}

impl FeedbackSetting {
    /// The spellings of `rig.feedback`.
    pub const NAMES: &'static [&'static str] = &["laser", "mfc"];

    /// The spelling in a scenario file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Laser => "laser",
            Self::Mfc { .. } => "mfc",
        }
    }
}

/// One amplifier channel (see `quell_rig::rig::AmplifierConfig` for the model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmplifierSettings {
    /// Gain [V/V] (default 200).
    pub gain_v_per_v: f64,
    /// Bias \[V\] (default +500).
    pub bias_v: f64,
    /// Lowest output \[V\] (default −500).
    pub min_output_v: f64,
    /// Highest output \[V\] (default +1500).
    pub max_output_v: f64,
    /// Power limit \[W\] (default 4).
    pub power_limit_w: f64,
    /// Driven capacitance \[F\]; `None`: the driven patch's capacitance.
    pub load_capacitance_f: Option<f64>,
}

impl AmplifierSettings {
    /// The rig's amplifier model, driving `patch_capacitance_f` \[F\] unless the settings fix
    /// the load capacitance.
    pub fn config(&self, patch_capacitance_f: f64) -> AmplifierConfig {
        AmplifierConfig {
            gain_v_per_v: self.gain_v_per_v,
            bias_v: self.bias_v,
            min_output_v: self.min_output_v,
            max_output_v: self.max_output_v,
            power_limit_w: self.power_limit_w,
            load_capacitance_f: self.load_capacitance_f.unwrap_or(patch_capacitance_f),
        }
    }
}

impl Default for AmplifierSettings {
    /// The rig's amplifier defaults ([`AmplifierConfig::default`]), with the driven patch's
    /// own capacitance.
    fn default() -> Self {
        let d = AmplifierConfig::default();
        Self {
            gain_v_per_v: d.gain_v_per_v,
            bias_v: d.bias_v,
            min_output_v: d.min_output_v,
            max_output_v: d.max_output_v,
            power_limit_w: d.power_limit_w,
            load_capacitance_f: None,
        }
    }
}

/// `[rig]`.
#[derive(Clone, Debug, PartialEq)]
pub struct RigSettings {
    /// Probe the laser points at (default `tip`).
    pub laser_probe: String,
    /// Feedback sensor (default the laser).
    pub feedback: FeedbackSetting,
    /// Sign (±1) of the command on each actuator patch, in patch order; `None`: each actuator
    /// is wired so that a positive command moves the laser point in its positive direction in
    /// the first mode (the sign of the actuator's first-mode coupling to the laser).
    pub actuator_polarity: Option<Vec<f64>>,
    /// Acceleration of gravity on the rig, in the model's global axes \[m/s²\]; `None` (the
    /// default): the rig's model has no gravity. Set, it acts on every panel's mass in the rig's
    /// model: the biased equilibrium, the reduced model's linearisation and the full model
    /// include it (a hanging test, with the panel's plane vertical, or a horizontal one).
    pub gravity_m_s2: Option<[f64; 3]>,
    /// `[rig.laser]`.
    pub laser: LaserConfig,
    /// `[rig.mfc_sensor]`: divider resistors \[Ω\] (defaults 1e6, 1e6).
    pub mfc_series_resistance_ohm: f64,
    /// Measuring resistor R₂ \[Ω\] (default 1e6).
    pub mfc_measuring_resistance_ohm: f64,
    /// Sensor capacitance \[F\]; `None`: the feedback (or first) sensor patch's.
    pub mfc_capacitance_f: Option<f64>,
    /// `[rig.daq]`.
    pub daq: DaqConfig,
    /// `[rig.amplifier]`: each actuator's channel.
    pub amplifier: AmplifierSettings,
    /// `[rig.exciter]` drive amplitude at the DAQ \[V\] (default 5).
    pub exciter_drive_v: f64,
    /// Excitation frequency \[Hz\]; `None`: the first natural frequency of the rig's model.
    pub exciter_frequency_hz: Option<f64>,
    /// `[rig.exciter.amplifier]`.
    pub exciter_amplifier: AmplifierSettings,
}

impl Default for RigSettings {
    /// The rig's own defaults ([`MfcSensorConfig`], [`ExciterConfig`], …), with the
    /// model-dependent ones left to the study.
    fn default() -> Self {
        let mfc = MfcSensorConfig::default();
        Self {
            laser_probe: Self::DEFAULT_LASER_PROBE.into(),
            feedback: FeedbackSetting::Laser,
            actuator_polarity: None,
            gravity_m_s2: None,
            laser: LaserConfig::default(),
            mfc_series_resistance_ohm: mfc.series_resistance_ohm,
            mfc_measuring_resistance_ohm: mfc.measuring_resistance_ohm,
            mfc_capacitance_f: None,
            daq: DaqConfig::default(),
            amplifier: AmplifierSettings::default(),
            exciter_drive_v: ExciterConfig::default().drive_v,
            exciter_frequency_hz: None,
            exciter_amplifier: AmplifierSettings::default(),
        }
    }
}

impl RigSettings {
    /// Default laser probe name.
    pub const DEFAULT_LASER_PROBE: &'static str = "tip";
}

/// `[plant]`: the reduced and the full model on the rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantSettings {
    /// Modes kept in the reduced model (default 10).
    pub modes: usize,
    /// Static correction of the reduced model (default false).
    pub static_correction: bool,
    /// Integration step \[s\], dividing the DAQ sample time; `None`: one step per sample.
    pub substep_s: Option<f64>,
    /// Spectral radius of generalized-α for the full model on the rig (default 0.6). Lower
    /// than the simulator's 0.9: every DAQ sample the noisy control command steps the
    /// patches' in-plane forces, which rings the membrane modes (far above the 500 Hz
    /// Nyquist frequency); at 0.9 they decay by only 10 % per step and the predictor misses
    /// by millimetres in the membrane coordinates, so the double board's full model needed
    /// several refactorizations per sample (> 12 min for its 22 s free test); at 0.6 it runs
    /// the test in about a minute and agrees with the reduced model to 0.9 %. Below 80 Hz
    /// (ωh ≤ 0.5) the numerical damping it adds stays small against the modes' own ζ.
    pub rho_inf: f64,
}

impl Default for PlantSettings {
    fn default() -> Self {
        Self {
            modes: 10,
            static_correction: false,
            substep_s: None,
            rho_inf: 0.6,
        }
    }
}

/// A named extra control law.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSetting {
    /// Unique name (not `none`, `initial_pid` or `tuned_pid`).
    pub name: String,
    /// The law.
    pub law: ControlLaw,
}

/// The laws `[[controllers]]` can name (units: feedback in mm, command in DAQ volts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControlLaw {
    /// PID on e = 0 − y.
    Pid {
        /// `kp` [V/mm], `ki` [V/(mm·s)], `kd` [V·s/mm].
        gains: PidGains,
        /// Derivative filter N [rad/s]; `None`: the initial PID's.
        filter_n_rad_s: Option<f64>,
    },
    /// Velocity feedback u = −g·ω_c s/(s + ω_c)·y.
    VelocityFeedback {
        /// g [V·s/mm].
        gain: f64,
        /// ω_c [rad/s]; `None`: 10 ω₁.
        cutoff_rad_s: Option<f64>,
    },
    /// Positive position feedback u = g ω_f²/(s² + 2ζ_f ω_f s + ω_f²)·y.
    Ppf {
        /// g [V/mm].
        gain: f64,
        /// ω_f [rad/s]; `None`: ω₁.
        frequency_rad_s: Option<f64>,
        /// ζ_f (default 0.3).
        damping_ratio: f64,
    },
}

impl ControlLaw {
    /// The spellings of `controllers[i].kind`.
    pub const NAMES: &'static [&'static str] = &["pid", "velocity-feedback", "ppf"];
    /// Names reserved for the runs every study makes.
    pub const RESERVED: &'static [&'static str] = &["none", "initial_pid", "tuned_pid"];

    /// The spelling in a scenario file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Pid { .. } => "pid",
            Self::VelocityFeedback { .. } => "velocity-feedback",
            Self::Ppf { .. } => "ppf",
        }
    }
}

/// `[tuning]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TuningSettings {
    /// The GA (population, generations, seed, bounds, objective, operators).
    pub ga: GaConfig,
    /// The closed-loop limits the GA holds its candidates to (`[tuning.loop]`).
    pub loop_limits: LoopLimits,
    /// The GA over sampled plants (`[tuning.robust]`; `samples = 0`, the default: the
    /// nominal plant only). Its `aggregate` is the GA's (`ga.aggregate`).
    pub robust: RobustSettings,
    /// The low-pass roll-off in series with the tuned PID (`[tuning.rolloff]`: `frequency_hz`,
    /// `damping_ratio` default 1/√2); `None` (no table): the paper's PID.
    pub rolloff: Option<RolloffSpec>,
    /// Initial-PID phase margin \[deg\] (default 60).
    pub phase_margin_deg: f64,
    /// Initial-PID derivative filter N = ratio·ω_c (default 10).
    pub filter_ratio: f64,
    /// Initial-PID integral corner ω_c/ratio (default 10).
    pub integral_ratio: f64,
    /// Excitation cycles of the free test the GA scores (default 5).
    pub excite_cycles: usize,
    /// Decay recorded after the release for the GA \[s\]; `None`: half the uncontrolled
    /// settling-time estimate ln(1/0.03)/(ζ₁ω₁).
    pub decay_s: Option<f64>,
    /// The controlled window of the GA's copies of the sine and noise tests \[s\] (their last
    /// part, engaged from the uncontrolled state; the residual is read over its second half);
    /// `None`: the GA's free decay (`decay_s` as resolved).
    pub test_window_s: Option<f64>,
    /// Confirm the tuned PID on the full nonlinear model (default true).
    pub confirm: bool,
    /// Excitation cycles of the confirmation (default: `excite_cycles`).
    pub confirm_excite_cycles: Option<usize>,
    /// Decay recorded in the confirmation \[s\]; `None`: 1.5 × the tuned PID's settling time on
    /// the reduced model + 1 s.
    pub confirm_decay_s: Option<f64>,
}

impl Default for TuningSettings {
    /// The paper's tuning; the initial PID's margin and ratios are the rig's
    /// ([`InitialPidConfig::default`]).
    fn default() -> Self {
        let initial = InitialPidConfig::default();
        Self {
            ga: GaConfig::default(),
            loop_limits: LoopLimits::default(),
            robust: RobustSettings::default(),
            rolloff: None,
            phase_margin_deg: initial.phase_margin_deg,
            filter_ratio: initial.filter_ratio,
            integral_ratio: initial.integral_ratio,
            excite_cycles: 5,
            decay_s: None,
            test_window_s: None,
            confirm: true,
            confirm_excite_cycles: None,
            confirm_decay_s: None,
        }
    }
}

/// `[tuning.robust]`: the plants the GA scores each candidate on besides the nominal one.
/// Sample k (0-based) draws, from the ChaCha8 stream k of `seed`, one factor 1 + s·(2u − 1)
/// (u uniform in [0, 1)) for each relative spread s, in this order: every panel's thickness,
/// every material's elastic moduli (E, or E₁, E₂, G₁₂), every hinge's rotational stiffness,
/// the structural damping (ζ, the Rayleigh coefficients or every modal ratio), then an extra
/// DAQ delay uniform in 0..=`delay_samples`. The study builds each sample's reduced model
/// before the GA, so the draws do not depend on the thread count.
///
/// Default: no samples (off). Each sample costs one more model build (static equilibrium,
/// modes, reduced model: about 3 s on the single board, 13 s on the double board on this
/// machine) and one more closed-loop analysis per candidate (about 90 ms, the GA's largest
/// cost), which the demo's two-minute budget does not allow; the spreads' defaults are what a
/// lab panel's tolerances suggest (thickness and modulus ±5 %, hinge springs ±20 %,
/// damping ±30 %, one sample of extra delay).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustSettings {
    /// Sampled plants besides the nominal one (default 0: off).
    pub samples: usize,
    /// Relative spread of the panels' thickness, in [0, 1) (default 0.05).
    pub thickness: f64,
    /// Relative spread of the materials' elastic moduli, in [0, 1) (default 0.05).
    pub modulus: f64,
    /// Relative spread of the hinges' rotational stiffness, in [0, 1) (default 0.2).
    pub hinge_stiffness: f64,
    /// Relative spread of the structural damping, in [0, 1) (default 0.3).
    pub damping: f64,
    /// Largest extra DAQ delay \[samples\] (default 1).
    pub delay_samples: usize,
    /// Seed of the draws (default 1).
    pub seed: u64,
}

impl Default for RobustSettings {
    fn default() -> Self {
        Self {
            samples: 0,
            thickness: 0.05,
            modulus: 0.05,
            hinge_stiffness: 0.2,
            damping: 0.3,
            delay_samples: 1,
            seed: 1,
        }
    }
}

/// One test of `[[tests]]` (durations default from the model's settling-time estimate
/// T_s = ln(1/0.03)/(ζ₁ω₁), see each field).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TestSetting {
    /// Free vibration.
    Free {
        /// Excitation cycles at the exciter frequency (default 5).
        excite_cycles: usize,
        /// Record length from the start \[s\]; `None`: release + 1.5 T_s.
        record_s: Option<f64>,
    },
    /// Continuous sine disturbance.
    Sine {
        /// Record length \[s\]; `None`: 1.2 T_s + 10 s.
        duration_s: Option<f64>,
        /// Amplitude at the DAQ \[V\]; `None`: the exciter drive.
        drive_v: Option<f64>,
        /// Frequency \[Hz\]; `None`: the exciter frequency.
        frequency_hz: Option<f64>,
    },
    /// Continuous band-limited white noise.
    Noise {
        /// Record length \[s\]; `None`: 1.2 T_s + 10 s.
        duration_s: Option<f64>,
        /// RMS at the DAQ \[V\] (default 1.5).
        rms_v: f64,
        /// Pass band \[Hz\] (default (0.1, 20)).
        band_hz: (f64, f64),
        /// Seed (default 1).
        seed: u64,
    },
}

impl TestSetting {
    /// The spellings of `tests[i].kind`.
    pub const NAMES: &'static [&'static str] = &["free", "sine", "noise"];
    /// Default excitation cycles of a free test.
    pub const DEFAULT_EXCITE_CYCLES: usize = 5;
    /// Default noise RMS \[V\].
    pub const DEFAULT_NOISE_RMS_V: f64 = 1.5;
    /// Default noise band \[Hz\].
    pub const DEFAULT_NOISE_BAND_HZ: (f64, f64) = (0.1, 20.0);

    /// The spelling in a scenario file.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Free { .. } => "free",
            Self::Sine { .. } => "sine",
            Self::Noise { .. } => "noise",
        }
    }

    /// The default protocol: free, sine, noise.
    pub fn defaults() -> Vec<TestSetting> {
        vec![
            Self::Free {
                excite_cycles: Self::DEFAULT_EXCITE_CYCLES,
                record_s: None,
            },
            Self::Sine {
                duration_s: None,
                drive_v: None,
                frequency_hz: None,
            },
            Self::Noise {
                duration_s: None,
                rms_v: Self::DEFAULT_NOISE_RMS_V,
                band_hz: Self::DEFAULT_NOISE_BAND_HZ,
                seed: 1,
            },
        ]
    }
}
