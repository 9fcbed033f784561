//! From the scenario's study tables (and the caller's [`JobConfig`] overrides) to the concrete
//! settings of one run: the rig configuration with the model-dependent defaults filled in
//! (first frequency, patch capacitances, polarity), the tests with their durations, the GA's
//! free test and the initial-PID design. Every rejected value names its key as the scenario
//! spells it (`tests[0].record_s`, `tuning.decay_s`).

use std::f64::consts::TAU;

use quell_fem::piezo::Role;
use serde::Serialize;

use super::JobError;
use super::plants::RigModel;
use quell_rig::plant::ConfigError;
use quell_rig::protocol::{MetricsConfig, TestKind};
use quell_rig::rig::{
    AmplifierConfig, ControllerSpec, DaqConfig, ExciterConfig, Feedback, MfcSensorConfig, PidSpec, RigConfig,
    RolloffSpec,
};
use quell_rig::tuning::{CrossoverCap, GaConfig, InitialPidConfig, LoopLimits, TuningTests};
use quell_scenario::{ControlLaw, FeedbackSetting, Scenario, TestSetting};

/// Overrides of the scenario's study settings by the caller (e.g. the demo's time budget).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct JobConfig {
    /// GA individuals per generation (default: `tuning.population`).
    pub population: Option<usize>,
    /// GA generations (default: `tuning.generations`).
    pub generations: Option<usize>,
    /// Run the full-model confirmation (default: `tuning.confirm`).
    pub confirm: Option<bool>,
    /// Excitation cycles of the confirmation (default: `tuning.confirm_excite_cycles`).
    pub confirm_excite_cycles: Option<usize>,
    /// Decay recorded by the confirmation \[s\] (default: `tuning.confirm_decay_s`).
    pub confirm_decay_s: Option<f64>,
}

/// Everything a run needs, resolved.
#[derive(Debug, Clone)]
pub(crate) struct Settings {
    /// The rig (laser feedback; the MFC feedback is set after the calibration).
    pub rig: RigConfig,
    /// The MFC feedback sensor (index among the sensors), if configured.
    pub mfc_feedback: Option<usize>,
    /// Exciter (and first) frequency [Hz].
    pub exciter_frequency_hz: f64,
    /// Uncontrolled settling estimate T_s [s].
    pub settling_estimate_s: f64,
    /// The protocol's tests.
    pub tests: Vec<TestKind>,
    /// The free test identified for the initial PID.
    pub identification: TestKind,
    /// The free test the GA scores.
    pub tuning_test: TestKind,
    /// The tests the GA scores: the free test, the protocol's first sine and noise tests
    /// (shortened to `tuning.test_window_s`).
    pub tuning_tests: TuningTests,
    /// The GA.
    pub ga: GaConfig,
    /// The closed-loop limits the GA holds its candidates to.
    pub loop_limits: LoopLimits,
    /// The roll-off in series with the tuned PID (`[tuning.rolloff]`), if any.
    pub rolloff: Option<RolloffSpec>,
    /// The initial-PID design.
    pub initial: InitialPidConfig,
    /// Confirmation: (excitation cycles, decay [s] if fixed); `None`: no confirmation.
    pub confirm: Option<(usize, Option<f64>)>,
    /// Extra laws by name (PID filters still to take the initial PID's N).
    pub extra: Vec<(String, ControlLaw)>,
}

/// T_s = ln(1/fraction)/(ζω) [s] with the settling fraction of the metrics the study runs (the
/// paper's 3 %), or 60 periods without damping.
fn settling_estimate(f_hz: f64, zeta: f64) -> f64 {
    if zeta > 0.0 {
        (1.0 / MetricsConfig::default().settling_fraction).ln() / (zeta * TAU * f_hz)
    } else {
        60.0 / f_hz
    }
}

/// Capacitance of the first patch with `role` named `name` (or any, when `None`) [F].
fn capacitance(model: &RigModel, role: Role, name: Option<&str>) -> Option<f64> {
    model
        .built
        .patches
        .iter()
        .find(|p| p.role == role && name.is_none_or(|n| p.name == n))
        .map(|p| p.capacitance_f)
}

/// Checks that the rig model has what the protocol drives.
pub(crate) fn check_patches(scenario: &Scenario, model: &RigModel) -> Result<(), JobError> {
    let count = |role| model.patches(role).count();
    let reason = if count(Role::Actuator) == 0 {
        Some("the study needs at least one actuator patch".to_owned())
    } else if count(Role::Exciter) != 1 {
        Some(format!(
            "the study needs exactly one exciter patch (role = \"exciter\"), found {}",
            count(Role::Exciter)
        ))
    } else {
        None
    };
    match reason {
        Some(reason) => Err(JobError::Incomplete {
            scenario: scenario.name.clone(),
            reason,
        }),
        None => Ok(()),
    }
}

/// The resolved settings of `scenario` on `model` with the caller's overrides.
pub(crate) fn resolve(
    scenario: &Scenario,
    config: &JobConfig,
    model: &RigModel,
) -> Result<Settings, JobError> {
    let study = &scenario.study;
    let r = &study.rig;
    let f1 = r.exciter_frequency_hz.unwrap_or(model.first_frequency_hz());
    let t_s = settling_estimate(model.first_frequency_hz(), model.first_damping_ratio());
    let (mfc_feedback, sensor_name) = match &r.feedback {
        FeedbackSetting::Laser => (None, None),
        FeedbackSetting::Mfc { sensor } => {
            let names: Vec<&str> = model.patches(Role::Sensor).collect();
            let index = sensor
                .as_deref()
                .map_or(Some(0), |s| names.iter().position(|n| *n == s));
            (index, index.map(|i| names[i].to_owned()))
        }
    };
    let exciter_c = capacitance(model, Role::Exciter, None)
        .unwrap_or(ExciterConfig::default().amplifier.load_capacitance_f);
    let rig = RigConfig {
        laser: r.laser,
        mfc_sensor: MfcSensorConfig {
            capacitance_f: r
                .mfc_capacitance_f
                .or_else(|| capacitance(model, Role::Sensor, sensor_name.as_deref()))
                .unwrap_or(MfcSensorConfig::default().capacitance_f),
            series_resistance_ohm: r.mfc_series_resistance_ohm,
            measuring_resistance_ohm: r.mfc_measuring_resistance_ohm,
        },
        daq: DaqConfig { ..r.daq },
        amplifier: r.amplifier.config(
            capacitance(model, Role::Actuator, None).unwrap_or(AmplifierConfig::default().load_capacitance_f),
        ),
        exciter: ExciterConfig {
            drive_v: r.exciter_drive_v,
            frequency_hz: f1,
            amplifier: r.exciter_amplifier.config(exciter_c),
        },
        feedback: Feedback::Laser,
        actuator_polarity: r
            .actuator_polarity
            .clone()
            .unwrap_or_else(|| model.first_mode_polarity(&r.laser_probe)),
    };
    let fs = rig.daq.sample_rate_hz;
    let settings = if study.tests.is_empty() {
        TestSetting::defaults()
    } else {
        study.tests.clone()
    };
    let tests = settings
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let kind = test_kind(t, f1, t_s, r.exciter_drive_v);
            validate(&kind, fs, f1, &format!("tests[{i}]"))?;
            Ok(kind)
        })
        .collect::<Result<Vec<_>, JobError>>()?;
    let identification = tests
        .iter()
        .find(|t| matches!(t, TestKind::Free { .. }))
        .copied()
        .unwrap_or_else(|| test_kind(&TestSetting::defaults()[0], f1, t_s, r.exciter_drive_v));
    let tuning = &study.tuning;
    let cycles = tuning.excite_cycles;
    let tuning_test = TestKind::Free {
        excite_cycles: cycles,
        record_s: cycles as f64 / f1 + tuning.decay_s.unwrap_or(0.5 * t_s),
    };
    validate(&tuning_test, fs, f1, "tuning")?;
    let first = |name: &str| tests.iter().find(|t| t.name() == name).copied();
    let tuning_tests = TuningTests {
        free: tuning_test,
        sine: first("sine"),
        noise: first("noise"),
        window_s: tuning
            .test_window_s
            .unwrap_or(tuning_test.samples(fs) as f64 / fs - cycles as f64 / f1),
    };
    let ga = GaConfig {
        population: config.population.unwrap_or(tuning.ga.population),
        generations: config.generations.unwrap_or(tuning.ga.generations),
        ..tuning.ga
    };
    ga.validate()?;
    tuning.loop_limits.validate()?;
    if let Some(r) = &tuning.rolloff {
        r.validate("tuning.rolloff", rig.daq.sample_time_s())?;
    }
    let confirm = config.confirm.unwrap_or(tuning.confirm).then(|| {
        (
            config
                .confirm_excite_cycles
                .or(tuning.confirm_excite_cycles)
                .unwrap_or(cycles),
            config.confirm_decay_s.or(tuning.confirm_decay_s),
        )
    });
    Ok(Settings {
        rig,
        mfc_feedback,
        exciter_frequency_hz: f1,
        settling_estimate_s: t_s,
        tests,
        identification,
        tuning_test,
        tuning_tests,
        initial: InitialPidConfig {
            phase_margin_deg: tuning.phase_margin_deg,
            filter_ratio: tuning.filter_ratio,
            integral_ratio: tuning.integral_ratio,
            cap: CrossoverCap::NaturalFrequencyMultiple { ratio: 2.0 },
            bounds: ga.bounds,
        },
        ga,
        loop_limits: tuning.loop_limits,
        rolloff: tuning.rolloff,
        confirm,
        extra: study
            .controllers
            .iter()
            .map(|c| (c.name.clone(), c.law))
            .collect(),
    })
}

/// The test of a setting with its model-dependent defaults.
fn test_kind(t: &TestSetting, f1: f64, t_s: f64, drive_v: f64) -> TestKind {
    let continuous = 1.2 * t_s + 10.0;
    match *t {
        TestSetting::Free {
            excite_cycles,
            record_s,
        } => TestKind::Free {
            excite_cycles,
            record_s: record_s.unwrap_or(excite_cycles as f64 / f1 + 1.5 * t_s),
        },
        TestSetting::Sine {
            duration_s,
            drive_v: v,
            frequency_hz,
        } => TestKind::Sine {
            duration_s: duration_s.unwrap_or(continuous),
            drive_v: v.unwrap_or(drive_v),
            frequency_hz: frequency_hz.unwrap_or(f1),
        },
        TestSetting::Noise {
            duration_s,
            rms_v,
            band_hz,
            seed,
        } => TestKind::Noise {
            duration_s: duration_s.unwrap_or(continuous),
            rms_v,
            band_hz,
            seed,
        },
    }
}

/// The protocol's checks of `test`, with its keys under `prefix` (`tests[0].record_s`; the
/// GA's test reports `tuning.decay_s`).
fn validate(test: &TestKind, fs: f64, f1: f64, prefix: &str) -> Result<(), ConfigError> {
    test.validate(fs, f1).map_err(|mut e| {
        let field = e.key.rsplit('.').next().unwrap_or_default().to_owned();
        e.key = if prefix == "tuning" {
            match field.as_str() {
                "record_s" => "tuning.decay_s".to_owned(),
                other => format!("tuning.{other}"),
            }
        } else {
            format!("{prefix}.{field}")
        };
        e
    })
}

/// The controller spec of an extra law, with its model-dependent defaults.
pub(crate) fn extra_spec(law: &ControlLaw, f1: f64, filter_n_rad_s: f64) -> ControllerSpec {
    let w1 = TAU * f1;
    match *law {
        ControlLaw::Pid {
            gains,
            filter_n_rad_s: n,
        } => ControllerSpec::Pid(PidSpec {
            gains,
            filter_n_rad_s: n.unwrap_or(filter_n_rad_s),
            rolloff: None,
        }),
        ControlLaw::VelocityFeedback { gain, cutoff_rad_s } => ControllerSpec::VelocityFeedback {
            gain,
            cutoff_rad_s: cutoff_rad_s.unwrap_or(10.0 * w1),
        },
        ControlLaw::Ppf {
            gain,
            frequency_rad_s,
            damping_ratio,
        } => ControllerSpec::Ppf {
            gain,
            frequency_rad_s: frequency_rad_s.unwrap_or(w1),
            damping_ratio,
        },
    }
}
