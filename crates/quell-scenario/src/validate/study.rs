//! The study tables: `[rig]` (the feedback kind, ±1 polarities, and every device setting by the
//! rig's own rules; what they name in the model — the laser's probe, the feedback sensor patch,
//! one polarity per actuator — is resolved by the study when it runs, so that a model
//! description without a study is valid whatever its probes are called), `[plant]`
//! (modes ≥ 1, ρ∞ in [0, 1], a substep that divides the DAQ sample time), `[[controllers]]`
//! (unique, unreserved names, a known kind and only its keys), `[tuning]` (the GA's rules,
//! bounds min < max) and `[[tests]]` (a known kind, only its keys, positive lengths). The
//! rules that need the model (a free test longer than its release) are checked by the job.

use super::Checker;
use crate::error::{Problem, ScenarioError, number, numbers, string};
use crate::model::{
    AmplifierSettings, ControlLaw, ControllerSetting, FeedbackSetting, PlantSettings, RigSettings,
    RobustSettings, TestSetting, TuningSettings,
};
use crate::raw::{
    RawAmplifier, RawBounds, RawController, RawDaq, RawLaser, RawLoopLimits, RawPlant, RawRig, RawRobust,
    RawRolloff, RawTest, RawTuning,
};
use quell_rig::plant::ConfigError;
use quell_rig::rig::{DaqConfig, ExciterConfig, LaserConfig, MfcSensorConfig, PidGains, RolloffSpec};
use quell_rig::tuning::{
    Aggregate, GaConfig, GainBounds, LoopLimits, Objective, ObjectiveWeights, SearchScale,
};

/// Capacitance standing in for a patch's own while the amplifier rules are checked [F].
const PLACEHOLDER_CAPACITANCE_F: f64 = 1e-9;

impl Checker<'_> {
    /// A setting rejected by a rig, plant or tuning rule, at its key.
    fn setting(&self, e: ConfigError) -> ScenarioError {
        self.invalid(&e.key, e.value, Problem::Setting { reason: e.reason })
    }
}

pub(super) fn rig(c: &Checker<'_>, raw: Option<RawRig>) -> Result<RigSettings, ScenarioError> {
    let d = RigSettings::default();
    let r = raw.unwrap_or_default();
    let laser_probe = r.laser_probe.unwrap_or(d.laser_probe);
    let feedback = feedback(c, r.feedback, r.feedback_sensor)?;
    if let Some(p) = &r.actuator_polarity
        && p.iter().any(|s| s.abs() != 1.0)
    {
        return Err(c.invalid(
            "rig.actuator_polarity",
            numbers(p),
            Problem::Setting {
                reason: "needs entries of 1 or -1, one per actuator patch".to_owned(),
            },
        ));
    }
    let gravity_m_s2 = r
        .gravity_m_s2
        .map(|g| c.finite_all("rig.gravity_m_s2", g))
        .transpose()?;
    let laser = laser(r.laser.unwrap_or_default());
    laser.validate().map_err(|e| c.setting(e))?;
    let mfc = r.mfc_sensor.unwrap_or_default();
    let mfc_config = MfcSensorConfig {
        capacitance_f: mfc.capacitance_f.unwrap_or(PLACEHOLDER_CAPACITANCE_F),
        series_resistance_ohm: mfc.series_resistance_ohm.unwrap_or(d.mfc_series_resistance_ohm),
        measuring_resistance_ohm: mfc
            .measuring_resistance_ohm
            .unwrap_or(d.mfc_measuring_resistance_ohm),
    };
    mfc_config.validate().map_err(|e| c.setting(e))?;
    let daq = daq(r.daq.unwrap_or_default());
    daq.validate().map_err(|e| c.setting(e))?;
    let amplifier = amplifier_settings(r.amplifier.unwrap_or_default());
    amplifier
        .config(PLACEHOLDER_CAPACITANCE_F)
        .validate("rig.amplifier")
        .map_err(|e| c.setting(e))?;
    let exciter = r.exciter.unwrap_or_default();
    let exciter_amplifier = amplifier_settings(exciter.amplifier.unwrap_or_default());
    let exciter_config = ExciterConfig {
        drive_v: exciter.drive_v.unwrap_or(d.exciter_drive_v),
        frequency_hz: exciter.frequency_hz.unwrap_or(1.0),
        amplifier: exciter_amplifier.config(PLACEHOLDER_CAPACITANCE_F),
    };
    exciter_config
        .validate(daq.sample_rate_hz)
        .map_err(|e| c.setting(e))?;
    Ok(RigSettings {
        laser_probe,
        feedback,
        actuator_polarity: r.actuator_polarity,
        gravity_m_s2,
        laser,
        mfc_series_resistance_ohm: mfc_config.series_resistance_ohm,
        mfc_measuring_resistance_ohm: mfc_config.measuring_resistance_ohm,
        mfc_capacitance_f: mfc.capacitance_f,
        daq,
        amplifier,
        exciter_drive_v: exciter_config.drive_v,
        exciter_frequency_hz: exciter.frequency_hz,
        exciter_amplifier,
    })
}

fn feedback(
    c: &Checker<'_>,
    kind: Option<String>,
    sensor: Option<String>,
) -> Result<FeedbackSetting, ScenarioError> {
    let kind = kind.unwrap_or_else(|| "laser".to_owned());
    let from_name = |n: &str| match n {
        "laser" => Some(false),
        "mfc" => Some(true),
        _ => None,
    };
    let mfc = c.choice("rig.feedback", &kind, from_name, FeedbackSetting::NAMES)?;
    match (mfc, sensor) {
        (true, sensor) => Ok(FeedbackSetting::Mfc { sensor }),
        (false, None) => Ok(FeedbackSetting::Laser),
        (false, Some(s)) => Err(c.invalid(
            "rig.feedback_sensor",
            string(&s),
            Problem::OnlyWith {
                condition: "feedback = \"mfc\"",
            },
        )),
    }
}

fn laser(r: RawLaser) -> LaserConfig {
    let d = LaserConfig::default();
    LaserConfig {
        range_start_m: r.range_start_m.unwrap_or(d.range_start_m),
        range_m: r.range_m.unwrap_or(d.range_m),
        standoff_m: r.standoff_m.unwrap_or(d.standoff_m),
        output_low_v: r.output_low_v.unwrap_or(d.output_low_v),
        output_high_v: r.output_high_v.unwrap_or(d.output_high_v),
        noise_rms_m: r.noise_rms_m.unwrap_or(d.noise_rms_m),
        noise_seed: r.noise_seed.unwrap_or(d.noise_seed),
    }
}

fn daq(r: RawDaq) -> DaqConfig {
    let d = DaqConfig::default();
    DaqConfig {
        sample_rate_hz: r.sample_rate_hz.unwrap_or(d.sample_rate_hz),
        resolution_bits: r.resolution_bits.unwrap_or(d.resolution_bits),
        input_range_v: r.input_range_v.unwrap_or(d.input_range_v),
        output_range_v: r.output_range_v.unwrap_or(d.output_range_v),
        delay_samples: r.delay_samples.unwrap_or(d.delay_samples),
    }
}

fn amplifier_settings(r: RawAmplifier) -> AmplifierSettings {
    let d = AmplifierSettings::default();
    AmplifierSettings {
        gain_v_per_v: r.gain_v_per_v.unwrap_or(d.gain_v_per_v),
        bias_v: r.bias_v.unwrap_or(d.bias_v),
        min_output_v: r.min_output_v.unwrap_or(d.min_output_v),
        max_output_v: r.max_output_v.unwrap_or(d.max_output_v),
        power_limit_w: r.power_limit_w.unwrap_or(d.power_limit_w),
        load_capacitance_f: r.load_capacitance_f,
    }
}

pub(super) fn plant(
    c: &Checker<'_>,
    raw: Option<RawPlant>,
    daq: &DaqConfig,
) -> Result<PlantSettings, ScenarioError> {
    let d = PlantSettings::default();
    let r = raw.unwrap_or_default();
    let rho_inf = c.finite("plant.rho_inf", r.rho_inf.unwrap_or(d.rho_inf))?;
    if !(0.0..=1.0).contains(&rho_inf) {
        return Err(c.invalid(
            "plant.rho_inf",
            number(rho_inf),
            Problem::OutOfRange {
                min: 0.0,
                max: 1.0,
                closed: true,
            },
        ));
    }
    let substep_s = c.positive_opt("plant.substep_s", r.substep_s)?;
    if let Some(h) = substep_s {
        let t = daq.sample_time_s();
        let ratio = t / h;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio {
            return Err(c.invalid(
                "plant.substep_s",
                number(h),
                Problem::Setting {
                    reason: format!(
                        "must divide the DAQ sample time {t} s (1/rig.daq.sample_rate_hz) into a \
                         whole number of steps"
                    ),
                },
            ));
        }
    }
    Ok(PlantSettings {
        modes: c.count("plant.modes", r.modes.unwrap_or(d.modes))?,
        static_correction: r.static_correction.unwrap_or(d.static_correction),
        substep_s,
        rho_inf,
    })
}

const PID_KEYS: &[&str] = &["name", "kind", "kp", "ki", "kd", "filter_n_rad_s"];
const VELOCITY_KEYS: &[&str] = &["name", "kind", "gain", "cutoff_rad_s"];
const PPF_KEYS: &[&str] = &["name", "kind", "gain", "frequency_rad_s", "damping_ratio"];

pub(super) fn controllers(
    c: &Checker<'_>,
    raw: Vec<RawController>,
) -> Result<Vec<ControllerSetting>, ScenarioError> {
    let mut out: Vec<ControllerSetting> = Vec::with_capacity(raw.len());
    for (i, r) in raw.into_iter().enumerate() {
        let base = format!("controllers[{i}]");
        let name_path = format!("{base}.name");
        c.name(&name_path, &r.name)?;
        if ControlLaw::RESERVED.contains(&r.name.as_str()) {
            return Err(c.invalid(
                &name_path,
                string(&r.name),
                Problem::Setting {
                    reason: format!(
                        "reserved for the runs every study makes ({})",
                        ControlLaw::RESERVED.join(", ")
                    ),
                },
            ));
        }
        c.unique(&name_path, &r.name, out.iter().map(|c| c.name.as_str()), |j| {
            format!("controllers[{j}].name")
        })?;
        let law = law(c, &base, &r)?;
        out.push(ControllerSetting { name: r.name, law });
    }
    Ok(out)
}

fn law(c: &Checker<'_>, base: &str, r: &RawController) -> Result<ControlLaw, ScenarioError> {
    let path = |key: &str| format!("{base}.{key}");
    let from_name = |n: &str| ControlLaw::NAMES.iter().position(|&k| k == n);
    let kind = c.choice(&path("kind"), &r.kind, from_name, ControlLaw::NAMES)?;
    let (name, allowed) = [
        ("pid", PID_KEYS),
        ("velocity-feedback", VELOCITY_KEYS),
        ("ppf", PPF_KEYS),
    ][kind];
    let written = [
        ("kp", r.kp),
        ("ki", r.ki),
        ("kd", r.kd),
        ("filter_n_rad_s", r.filter_n_rad_s),
        ("gain", r.gain),
        ("cutoff_rad_s", r.cutoff_rad_s),
        ("frequency_rad_s", r.frequency_rad_s),
        ("damping_ratio", r.damping_ratio),
    ];
    for (key, value) in written {
        if let Some(v) = value {
            let p = path(key);
            if !allowed.contains(&key) {
                return Err(c.invalid(
                    &p,
                    number(v),
                    Problem::NotForKind {
                        kind: name,
                        item: "controllers",
                        allowed,
                    },
                ));
            }
            c.finite(&p, v)?;
        }
    }
    let need = |key: &str, v: Option<f64>| v.ok_or_else(|| c.missing(base, key, None));
    Ok(match kind {
        0 => ControlLaw::Pid {
            gains: PidGains {
                kp: c.non_negative(&path("kp"), need("kp", r.kp)?)?,
                ki: c.non_negative(&path("ki"), need("ki", r.ki)?)?,
                kd: c.non_negative(&path("kd"), need("kd", r.kd)?)?,
            },
            filter_n_rad_s: c.positive_opt(&path("filter_n_rad_s"), r.filter_n_rad_s)?,
        },
        1 => ControlLaw::VelocityFeedback {
            gain: need("gain", r.gain)?,
            cutoff_rad_s: c.positive_opt(&path("cutoff_rad_s"), r.cutoff_rad_s)?,
        },
        _ => ControlLaw::Ppf {
            gain: need("gain", r.gain)?,
            frequency_rad_s: c.positive_opt(&path("frequency_rad_s"), r.frequency_rad_s)?,
            damping_ratio: c.positive(&path("damping_ratio"), r.damping_ratio.unwrap_or(0.3))?,
        },
    })
}

const OBJECTIVES: &[&str] = &["itae", "settling-time"];
const AGGREGATES: &[&str] = &["mean", "worst"];
const SCALES: &[&str] = &["log", "linear"];

pub(super) fn tuning(c: &Checker<'_>, raw: Option<RawTuning>) -> Result<TuningSettings, ScenarioError> {
    let d = TuningSettings::default();
    let g = d.ga;
    let r = raw.unwrap_or_default();
    let objective = match r.objective.as_deref() {
        Some(name) => c.choice(
            "tuning.objective",
            name,
            |n| match n {
                "itae" => Some(Objective::Itae),
                "settling-time" => Some(Objective::SettlingTime),
                _ => None,
            },
            OBJECTIVES,
        )?,
        None => g.objective,
    };
    let scale = match r.scale.as_deref() {
        Some(name) => c.choice(
            "tuning.scale",
            name,
            |n| match n {
                "log" => Some(SearchScale::Log),
                "linear" => Some(SearchScale::Linear),
                _ => None,
            },
            SCALES,
        )?,
        None => g.scale,
    };
    let ga = GaConfig {
        population: r.population.unwrap_or(g.population),
        generations: r.generations.unwrap_or(g.generations),
        seed: r.seed.unwrap_or(g.seed),
        bounds: bounds(c, r.bounds.unwrap_or_default())?,
        scale,
        objective,
        weights: ObjectiveWeights {
            free: c.finite("tuning.free_weight", r.free_weight.unwrap_or(g.weights.free))?,
            sine: c.finite("tuning.sine_weight", r.sine_weight.unwrap_or(g.weights.sine))?,
            noise: c.finite("tuning.noise_weight", r.noise_weight.unwrap_or(g.weights.noise))?,
            spillover: c.finite(
                "tuning.spillover_weight",
                r.spillover_weight.unwrap_or(g.weights.spillover),
            )?,
        },
        aggregate: match r.robust.as_ref().and_then(|b| b.aggregate.as_deref()) {
            Some(name) => c.choice(
                "tuning.robust.aggregate",
                name,
                |n| match n {
                    "mean" => Some(Aggregate::Mean),
                    "worst" => Some(Aggregate::Worst),
                    _ => None,
                },
                AGGREGATES,
            )?,
            None => g.aggregate,
        },
        saturation_penalty: c.finite(
            "tuning.saturation_penalty",
            r.saturation_penalty.unwrap_or(g.saturation_penalty),
        )?,
        elite: r.elite.unwrap_or(g.elite),
        crossover_probability: r.crossover_probability.unwrap_or(g.crossover_probability),
        mutation_probability: r.mutation_probability.unwrap_or(g.mutation_probability),
        crossover_eta: r.crossover_eta.unwrap_or(g.crossover_eta),
        mutation_eta: r.mutation_eta.unwrap_or(g.mutation_eta),
    };
    ga.validate().map_err(|e| c.setting(e))?;
    let phase_margin_deg = c.positive(
        "tuning.phase_margin_deg",
        r.phase_margin_deg.unwrap_or(d.phase_margin_deg),
    )?;
    if phase_margin_deg >= 90.0 {
        return Err(c.invalid(
            "tuning.phase_margin_deg",
            number(phase_margin_deg),
            Problem::OutOfRange {
                min: 0.0,
                max: 90.0,
                closed: false,
            },
        ));
    }
    Ok(TuningSettings {
        ga,
        loop_limits: loop_limits(c, r.loop_limits.unwrap_or_default())?,
        robust: robust(c, r.robust.unwrap_or_default())?,
        rolloff: r.rolloff.map(|raw| rolloff(c, raw)).transpose()?,
        phase_margin_deg,
        filter_ratio: c.positive("tuning.filter_ratio", r.filter_ratio.unwrap_or(d.filter_ratio))?,
        integral_ratio: c.positive(
            "tuning.integral_ratio",
            r.integral_ratio.unwrap_or(d.integral_ratio),
        )?,
        excite_cycles: c.count("tuning.excite_cycles", r.excite_cycles.unwrap_or(d.excite_cycles))?,
        decay_s: c.positive_opt("tuning.decay_s", r.decay_s)?,
        test_window_s: c.positive_opt("tuning.test_window_s", r.test_window_s)?,
        confirm: r.confirm.unwrap_or(d.confirm),
        confirm_excite_cycles: r
            .confirm_excite_cycles
            .map(|n| c.count("tuning.confirm_excite_cycles", n))
            .transpose()?,
        confirm_decay_s: c.positive_opt("tuning.confirm_decay_s", r.confirm_decay_s)?,
    })
}

/// `[tuning.rolloff]`: a positive corner (required; the DAQ's Nyquist limit is checked with the
/// rig) and a positive damping ratio (default 1/√2, Butterworth).
fn rolloff(c: &Checker<'_>, r: RawRolloff) -> Result<RolloffSpec, ScenarioError> {
    let Some(frequency_hz) = r.frequency_hz else {
        return Err(c.missing("tuning.rolloff", "frequency_hz", None));
    };
    Ok(RolloffSpec {
        frequency_hz: c.positive("tuning.rolloff.frequency_hz", frequency_hz)?,
        damping_ratio: c.positive(
            "tuning.rolloff.damping_ratio",
            r.damping_ratio.unwrap_or(std::f64::consts::FRAC_1_SQRT_2),
        )?,
    })
}

/// `[tuning.robust]` (its `aggregate` is read with the GA's settings): every spread in
/// [0, 1).
fn robust(c: &Checker<'_>, r: RawRobust) -> Result<RobustSettings, ScenarioError> {
    let d = RobustSettings::default();
    let spread = |key: &str, v: Option<f64>, default: f64| -> Result<f64, ScenarioError> {
        let path = format!("tuning.robust.{key}");
        let x = c.non_negative(&path, v.unwrap_or(default))?;
        if x >= 1.0 {
            return Err(c.invalid(
                &path,
                number(x),
                Problem::OutOfRange {
                    min: 0.0,
                    max: 1.0,
                    closed: false,
                },
            ));
        }
        Ok(x)
    };
    Ok(RobustSettings {
        samples: r.samples.unwrap_or(d.samples),
        thickness: spread("thickness", r.thickness, d.thickness)?,
        modulus: spread("modulus", r.modulus, d.modulus)?,
        hinge_stiffness: spread("hinge_stiffness", r.hinge_stiffness, d.hinge_stiffness)?,
        damping: spread("damping", r.damping, d.damping)?,
        delay_samples: r.delay_samples.unwrap_or(d.delay_samples),
        seed: r.seed.unwrap_or(d.seed),
    })
}

/// `[tuning.loop]`: each key finite, then the limits' own rules.
fn loop_limits(c: &Checker<'_>, r: RawLoopLimits) -> Result<LoopLimits, ScenarioError> {
    let d = LoopLimits::default();
    let key = |k: &str| format!("tuning.loop.{k}");
    let limits = LoopLimits {
        min_gain_margin_db: c.finite(
            &key("min_gain_margin_db"),
            r.min_gain_margin_db.unwrap_or(d.min_gain_margin_db),
        )?,
        min_phase_margin_deg: c.finite(
            &key("min_phase_margin_deg"),
            r.min_phase_margin_deg.unwrap_or(d.min_phase_margin_deg),
        )?,
        damping_loss_tolerance: c.finite(
            &key("damping_loss_tolerance"),
            r.damping_loss_tolerance.unwrap_or(d.damping_loss_tolerance),
        )?,
        penalty: c.finite(&key("penalty"), r.penalty.unwrap_or(d.penalty))?,
    };
    limits.validate().map_err(|e| c.setting(e))?;
    Ok(limits)
}

fn bounds(c: &Checker<'_>, r: RawBounds) -> Result<GainBounds, ScenarioError> {
    let d = GainBounds::default();
    let one = |key: &str, v: Option<[f64; 2]>, default: (f64, f64)| -> Result<(f64, f64), ScenarioError> {
        match v {
            Some(pair) => {
                let [lo, hi] = c.finite_all(&format!("tuning.bounds.{key}"), pair)?;
                Ok((lo, hi))
            }
            None => Ok(default),
        }
    };
    Ok(GainBounds {
        kp: one("kp", r.kp, d.kp)?,
        ki: one("ki", r.ki, d.ki)?,
        kd: one("kd", r.kd, d.kd)?,
    })
}

const FREE_KEYS: &[&str] = &["kind", "excite_cycles", "record_s"];
const SINE_KEYS: &[&str] = &["kind", "duration_s", "drive_v", "frequency_hz"];
const NOISE_KEYS: &[&str] = &["kind", "duration_s", "rms_v", "band_hz", "seed"];

pub(super) fn tests(
    c: &Checker<'_>,
    raw: Vec<RawTest>,
    daq: &DaqConfig,
) -> Result<Vec<TestSetting>, ScenarioError> {
    raw.into_iter()
        .enumerate()
        .map(|(i, r)| test(c, &format!("tests[{i}]"), r, daq))
        .collect()
}

fn test(c: &Checker<'_>, base: &str, r: RawTest, daq: &DaqConfig) -> Result<TestSetting, ScenarioError> {
    let path = |key: &str| format!("{base}.{key}");
    let from_name = |n: &str| TestSetting::NAMES.iter().position(|&k| k == n);
    let kind = c.choice(&path("kind"), &r.kind, from_name, TestSetting::NAMES)?;
    let (name, allowed) = [("free", FREE_KEYS), ("sine", SINE_KEYS), ("noise", NOISE_KEYS)][kind];
    let written = [
        ("excite_cycles", r.excite_cycles.map(|n| n.to_string())),
        ("record_s", r.record_s.map(number)),
        ("duration_s", r.duration_s.map(number)),
        ("drive_v", r.drive_v.map(number)),
        ("frequency_hz", r.frequency_hz.map(number)),
        ("rms_v", r.rms_v.map(number)),
        ("band_hz", r.band_hz.map(|b| numbers(&b))),
        ("seed", r.seed.map(|s| s.to_string())),
    ];
    if let Some((key, value)) = written
        .into_iter()
        .find_map(|(k, v)| v.filter(|_| !allowed.contains(&k)).map(|v| (k, v)))
    {
        return Err(c.invalid(
            &path(key),
            value,
            Problem::NotForKind {
                kind: name,
                item: "tests",
                allowed,
            },
        ));
    }
    let nyquist = daq.sample_rate_hz / 2.0;
    Ok(match kind {
        0 => TestSetting::Free {
            excite_cycles: c.count(
                &path("excite_cycles"),
                r.excite_cycles.unwrap_or(TestSetting::DEFAULT_EXCITE_CYCLES),
            )?,
            record_s: c.positive_opt(&path("record_s"), r.record_s)?,
        },
        1 => TestSetting::Sine {
            duration_s: c.positive_opt(&path("duration_s"), r.duration_s)?,
            drive_v: r.drive_v.map(|v| c.finite(&path("drive_v"), v)).transpose()?,
            frequency_hz: below(c, &path("frequency_hz"), r.frequency_hz, nyquist)?,
        },
        _ => {
            let (lo, hi) = r
                .band_hz
                .map(|[lo, hi]| (lo, hi))
                .unwrap_or(TestSetting::DEFAULT_NOISE_BAND_HZ);
            if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo && hi <= nyquist) {
                return Err(c.invalid(
                    &path("band_hz"),
                    numbers(&[lo, hi]),
                    Problem::Setting {
                        reason: format!("needs 0 <= low < high <= {nyquist} Hz (the Nyquist frequency)"),
                    },
                ));
            }
            TestSetting::Noise {
                duration_s: c.positive_opt(&path("duration_s"), r.duration_s)?,
                rms_v: c.positive(
                    &path("rms_v"),
                    r.rms_v.unwrap_or(TestSetting::DEFAULT_NOISE_RMS_V),
                )?,
                band_hz: (lo, hi),
                seed: r.seed.unwrap_or(1),
            }
        }
    })
}

/// A positive frequency below `limit`, if given.
fn below(c: &Checker<'_>, path: &str, f: Option<f64>, limit: f64) -> Result<Option<f64>, ScenarioError> {
    let Some(f) = c.positive_opt(path, f)? else {
        return Ok(None);
    };
    if f >= limit {
        return Err(c.invalid(
            path,
            number(f),
            Problem::Setting {
                reason: format!("must be below the Nyquist frequency {limit} Hz"),
            },
        ));
    }
    Ok(Some(f))
}
