//! `[rig]`, `[plant]`, `[[controllers]]`, `[tuning]` and `[[tests]]` as flat serde structs
//! (every key optional, checked in `validate`), and their serialisation with every default
//! written out except the model-dependent ones, which stay absent.

use serde::{Deserialize, Serialize};

use crate::model::{
    AmplifierSettings, ControlLaw, ControllerSetting, FeedbackSetting, PlantSettings, RigSettings,
    TestSetting, TuningSettings,
};
use quell_rig::rig::{DaqConfig, LaserConfig};
use quell_rig::tuning::{Aggregate, Objective, SearchScale};

/// `[rig]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRig {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub laser_probe: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feedback: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub feedback_sensor: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub actuator_polarity: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gravity_m_s2: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub laser: Option<RawLaser>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mfc_sensor: Option<RawMfcSensor>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub daq: Option<RawDaq>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplifier: Option<RawAmplifier>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exciter: Option<RawExciter>,
}

/// `[rig.laser]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLaser {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_start_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub standoff_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output_low_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output_high_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_rms_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_seed: Option<u64>,
}

/// `[rig.mfc_sensor]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMfcSensor {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capacitance_f: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub series_resistance_ohm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measuring_resistance_ohm: Option<f64>,
}

/// `[rig.daq]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDaq {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_rate_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub resolution_bits: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub input_range_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub output_range_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delay_samples: Option<usize>,
}

/// `[rig.amplifier]` and `[rig.exciter.amplifier]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAmplifier {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain_v_per_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bias_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_output_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_output_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power_limit_w: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_capacitance_f: Option<f64>,
}

/// `[rig.exciter]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawExciter {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplifier: Option<RawAmplifier>,
}

/// `[plant]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPlant {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_correction: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub substep_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_inf: Option<f64>,
}

/// `[[controllers]]`: `kind` decides the keys.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawController {
    pub name: String,
    pub kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ki: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub filter_n_rad_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cutoff_rad_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_rad_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
}

/// `[tuning]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTuning {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub population: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub generations: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub objective: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub saturation_penalty: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elite: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossover_probability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mutation_probability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crossover_eta: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mutation_eta: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phase_margin_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub filter_ratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub integral_ratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excite_cycles: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decay_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub test_window_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub free_weight: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sine_weight: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub noise_weight: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spillover_weight: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub confirm: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub confirm_excite_cycles: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub confirm_decay_s: Option<f64>,
    // Tables: last, since TOML writes plain keys before tables.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bounds: Option<RawBounds>,
    #[serde(rename = "loop", skip_serializing_if = "Option::is_none")]
    pub loop_limits: Option<RawLoopLimits>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robust: Option<RawRobust>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolloff: Option<RawRolloff>,
}

/// `[tuning.rolloff]`: the low-pass roll-off in series with the tuned PID.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRolloff {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
}

/// `[tuning.robust]`: the GA over sampled plants.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRobust {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modulus: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hinge_stiffness: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delay_samples: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aggregate: Option<String>,
}

/// `[tuning.loop]`: the closed-loop limits of the GA's candidates.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLoopLimits {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_gain_margin_db: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_phase_margin_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_loss_tolerance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub penalty: Option<f64>,
}

/// `[tuning.bounds]`: [min, max] of each gain.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBounds {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kp: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ki: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<[f64; 2]>,
}

/// `[[tests]]`: `kind` decides the keys.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTest {
    pub kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excite_cycles: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_hz: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl From<&RigSettings> for RawRig {
    fn from(r: &RigSettings) -> Self {
        let LaserConfig {
            range_start_m,
            range_m,
            standoff_m,
            output_low_v,
            output_high_v,
            noise_rms_m,
            noise_seed,
        } = r.laser;
        let DaqConfig {
            sample_rate_hz,
            resolution_bits,
            input_range_v,
            output_range_v,
            delay_samples,
        } = r.daq;
        Self {
            laser_probe: Some(r.laser_probe.clone()),
            feedback: Some(r.feedback.as_str().to_owned()),
            feedback_sensor: match &r.feedback {
                FeedbackSetting::Mfc { sensor } => sensor.clone(),
                FeedbackSetting::Laser => None,
            },
            actuator_polarity: r.actuator_polarity.clone(),
            gravity_m_s2: r.gravity_m_s2,
            laser: Some(RawLaser {
                range_start_m: Some(range_start_m),
                range_m: Some(range_m),
                standoff_m: Some(standoff_m),
                output_low_v: Some(output_low_v),
                output_high_v: Some(output_high_v),
                noise_rms_m: Some(noise_rms_m),
                noise_seed: Some(noise_seed),
            }),
            mfc_sensor: Some(RawMfcSensor {
                capacitance_f: r.mfc_capacitance_f,
                series_resistance_ohm: Some(r.mfc_series_resistance_ohm),
                measuring_resistance_ohm: Some(r.mfc_measuring_resistance_ohm),
            }),
            daq: Some(RawDaq {
                sample_rate_hz: Some(sample_rate_hz),
                resolution_bits: Some(resolution_bits),
                input_range_v: Some(input_range_v),
                output_range_v: Some(output_range_v),
                delay_samples: Some(delay_samples),
            }),
            amplifier: Some(RawAmplifier::from(&r.amplifier)),
            exciter: Some(RawExciter {
                drive_v: Some(r.exciter_drive_v),
                frequency_hz: r.exciter_frequency_hz,
                amplifier: Some(RawAmplifier::from(&r.exciter_amplifier)),
            }),
        }
    }
}

impl From<&AmplifierSettings> for RawAmplifier {
    fn from(a: &AmplifierSettings) -> Self {
        Self {
            gain_v_per_v: Some(a.gain_v_per_v),
            bias_v: Some(a.bias_v),
            min_output_v: Some(a.min_output_v),
            max_output_v: Some(a.max_output_v),
            power_limit_w: Some(a.power_limit_w),
            load_capacitance_f: a.load_capacitance_f,
        }
    }
}

impl From<&PlantSettings> for RawPlant {
    fn from(p: &PlantSettings) -> Self {
        Self {
            modes: Some(p.modes),
            static_correction: Some(p.static_correction),
            substep_s: p.substep_s,
            rho_inf: Some(p.rho_inf),
        }
    }
}

impl From<&ControllerSetting> for RawController {
    fn from(c: &ControllerSetting) -> Self {
        let mut raw = RawController {
            name: c.name.clone(),
            kind: c.law.as_str().to_owned(),
            ..RawController::default()
        };
        match c.law {
            ControlLaw::Pid {
                gains,
                filter_n_rad_s,
            } => {
                (raw.kp, raw.ki, raw.kd) = (Some(gains.kp), Some(gains.ki), Some(gains.kd));
                raw.filter_n_rad_s = filter_n_rad_s;
            }
            ControlLaw::VelocityFeedback { gain, cutoff_rad_s } => {
                raw.gain = Some(gain);
                raw.cutoff_rad_s = cutoff_rad_s;
            }
            ControlLaw::Ppf {
                gain,
                frequency_rad_s,
                damping_ratio,
            } => {
                raw.gain = Some(gain);
                raw.frequency_rad_s = frequency_rad_s;
                raw.damping_ratio = Some(damping_ratio);
            }
        }
        raw
    }
}

impl From<&TuningSettings> for RawTuning {
    fn from(t: &TuningSettings) -> Self {
        let ga = &t.ga;
        Self {
            population: Some(ga.population),
            generations: Some(ga.generations),
            seed: Some(ga.seed),
            objective: Some(objective_name(ga.objective).to_owned()),
            scale: Some(scale_name(ga.scale).to_owned()),
            saturation_penalty: Some(ga.saturation_penalty),
            elite: Some(ga.elite),
            crossover_probability: Some(ga.crossover_probability),
            mutation_probability: Some(ga.mutation_probability),
            crossover_eta: Some(ga.crossover_eta),
            mutation_eta: Some(ga.mutation_eta),
            phase_margin_deg: Some(t.phase_margin_deg),
            filter_ratio: Some(t.filter_ratio),
            integral_ratio: Some(t.integral_ratio),
            excite_cycles: Some(t.excite_cycles),
            decay_s: t.decay_s,
            test_window_s: t.test_window_s,
            free_weight: Some(ga.weights.free),
            sine_weight: Some(ga.weights.sine),
            noise_weight: Some(ga.weights.noise),
            spillover_weight: Some(ga.weights.spillover),
            confirm: Some(t.confirm),
            confirm_excite_cycles: t.confirm_excite_cycles,
            confirm_decay_s: t.confirm_decay_s,
            bounds: Some(RawBounds {
                kp: Some([ga.bounds.kp.0, ga.bounds.kp.1]),
                ki: Some([ga.bounds.ki.0, ga.bounds.ki.1]),
                kd: Some([ga.bounds.kd.0, ga.bounds.kd.1]),
            }),
            loop_limits: Some(RawLoopLimits {
                min_gain_margin_db: Some(t.loop_limits.min_gain_margin_db),
                min_phase_margin_deg: Some(t.loop_limits.min_phase_margin_deg),
                damping_loss_tolerance: Some(t.loop_limits.damping_loss_tolerance),
                penalty: Some(t.loop_limits.penalty),
            }),
            robust: Some(RawRobust {
                samples: Some(t.robust.samples),
                thickness: Some(t.robust.thickness),
                modulus: Some(t.robust.modulus),
                hinge_stiffness: Some(t.robust.hinge_stiffness),
                damping: Some(t.robust.damping),
                delay_samples: Some(t.robust.delay_samples),
                seed: Some(t.robust.seed),
                aggregate: Some(aggregate_name(ga.aggregate).to_owned()),
            }),
            rolloff: t.rolloff.map(|r| RawRolloff {
                frequency_hz: Some(r.frequency_hz),
                damping_ratio: Some(r.damping_ratio),
            }),
        }
    }
}

/// The spelling of a GA objective in a scenario file.
pub(crate) fn objective_name(o: Objective) -> &'static str {
    match o {
        Objective::Itae => "itae",
        Objective::SettlingTime => "settling-time",
    }
}

/// The spelling of a robust aggregate in a scenario file.
pub(crate) fn aggregate_name(a: Aggregate) -> &'static str {
    match a {
        Aggregate::Mean => "mean",
        Aggregate::Worst => "worst",
    }
}

/// The spelling of a gene scale in a scenario file.
pub(crate) fn scale_name(s: SearchScale) -> &'static str {
    match s {
        SearchScale::Log => "log",
        SearchScale::Linear => "linear",
    }
}

impl From<&TestSetting> for RawTest {
    fn from(t: &TestSetting) -> Self {
        let mut raw = RawTest {
            kind: t.as_str().to_owned(),
            ..RawTest::default()
        };
        match *t {
            TestSetting::Free {
                excite_cycles,
                record_s,
            } => {
                raw.excite_cycles = Some(excite_cycles);
                raw.record_s = record_s;
            }
            TestSetting::Sine {
                duration_s,
                drive_v,
                frequency_hz,
            } => {
                (raw.duration_s, raw.drive_v, raw.frequency_hz) = (duration_s, drive_v, frequency_hz);
            }
            TestSetting::Noise {
                duration_s,
                rms_v,
                band_hz,
                seed,
            } => {
                raw.duration_s = duration_s;
                raw.rms_v = Some(rms_v);
                raw.band_hz = Some([band_hz.0, band_hz.1]);
                raw.seed = Some(seed);
            }
        }
        raw
    }
}
