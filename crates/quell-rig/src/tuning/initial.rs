//! The initial PID, as the paper obtains it (section 3.2): a free decay recorded through the
//! rig's feedback sensor without control is identified as one second-order mode (ζ, f, ωₙ;
//! quell-ident's all-peaks fit), H(s) = ωₙ²/(s² + 2ζωₙs + ωₙ²) (Eq. 67, unit static gain: the
//! actuator path gain is not identified, as in the paper's Simulink model), and a PID is
//! designed on H(s) by quell-control's tuner for a 60° phase margin at the highest feasible
//! crossover below a cap.
//!
//! The units. The paper's Simulink loop works in millimetres: the set point is r = 125 mm
//! (Eq. 80, half the laser's 250 mm range), the §3.2 decay figure's ordinate is mm, and
//! Eq. 67's unit static gain is that of the loop's signal, mm of displacement per unit of
//! controller output. The rig's controllers read the laser displacement in mm and write the
//! DAQ command in V, so the design plant is H(s) as identified, with unit static gain in mm
//! per DAQ volt, and the gains come out as K_p [V/mm], K_i [V/(mm·s)], K_d [V·s/mm] at the
//! DAQ; each DAQ volt reaches the patches as the amplifier's gain in V (the study's report
//! states the mapping and the rig model's actual static gain). The identification sees only
//! the shape of the decay, not the actuator path's gain, exactly as the paper's design.
//!
//! The cap. On a lightly damped H(s) the phase-margin design is feasible up to any
//! crossover, with gains growing like (ω_c/ωₙ)², so the cap sets the gains. The study's
//! default, [`CrossoverCap::NaturalFrequencyMultiple`] with ratio 2, caps the crossover at
//! 2ωₙ: the identified H(s) knows only the first mode, and a higher crossover puts loop gain
//! on the unmodelled second and third modes (7.3 and 14.5 Hz on the single board), where
//! the rig's delay turns it into a limit cycle (with [`CrossoverCap::WithinBounds`], the
//! largest cap keeping the gains inside the GA's bounds, the single board's initial PID
//! saturated the amplifier in a 4 mm oscillation). Either way the cap is lowered, if needed,
//! until the gains lie inside the bounds, by a descending scan (20 caps per decade) and 20
//! bisections in log ω.

use quell_control::controller::{PidConfig, PidGains};
use quell_control::lti::TransferFunction;
use quell_control::tune::{PidTuneConfig, PidTuning, tune_pid};
use quell_ident::{FreeDecayConfig, identify_free_decay};
use serde::{Deserialize, Serialize};

use super::GainBounds;
use crate::plant::{ConfigError, Plant};
use crate::protocol::{TestKind, excite_free};
use crate::rig::{Rig, RigError};

/// How the highest design crossover is limited.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum CrossoverCap {
    /// A fixed cap [rad/s].
    Fixed {
        /// Highest crossover [rad/s].
        rad_s: f64,
    },
    /// The largest cap keeping every gain inside the bounds.
    WithinBounds,
    /// `ratio` × the identified ωₙ, lowered further if needed to keep the gains inside the
    /// bounds (the study's default, ratio 2: see the module documentation).
    NaturalFrequencyMultiple {
        /// Cap / ωₙ \[1\].
        ratio: f64,
    },
}

/// Initial-PID settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialPidConfig {
    /// Target phase margin \[deg\] (default 60).
    pub phase_margin_deg: f64,
    /// Derivative filter N = ratio·ω_c (default 10).
    pub filter_ratio: f64,
    /// Integral corner ω_c/ratio (default 10).
    pub integral_ratio: f64,
    /// Crossover cap (default within bounds).
    pub cap: CrossoverCap,
    /// Bounds the gains must respect with [`CrossoverCap::WithinBounds`] (default: the GA's).
    pub bounds: GainBounds,
}

impl Default for InitialPidConfig {
    /// The tuner's own defaults ([`PidTuneConfig::default`]), capped within the GA's bounds.
    fn default() -> Self {
        let tune = PidTuneConfig::default();
        Self {
            phase_margin_deg: tune.phase_margin_deg,
            filter_ratio: tune.filter_ratio,
            integral_ratio: tune.integral_ratio,
            cap: CrossoverCap::WithinBounds,
            bounds: GainBounds::default(),
        }
    }
}

/// The identified mode as the initial-PID design uses and reports it: the all-peaks fit of
/// the free decay (`quell_ident::FreeDecay`: ζ with its standard error, the damped frequency
/// from the peak spacing, ωₙ, the fit's warnings) and the design plant H(s) built from it.
/// Not `quell_ident::DampedMode`, the matrix-pencil fit of one component of a multi-mode
/// record (amplitude and phase at t = 0, no standard error, no transfer function, no
/// warnings): a different estimator with different outputs. This is the design record of
/// one free decay, kept in the study's summary beside the gains it produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IdentifiedMode {
    /// ζ from the all-peaks fit.
    pub damping_ratio: f64,
    /// Its standard error.
    pub damping_ratio_std_error: f64,
    /// Damped frequency from the peak spacing \[Hz\].
    pub frequency_hz: f64,
    /// ωₙ [rad/s].
    pub natural_frequency_rad_s: f64,
    /// H(s) numerator, highest power first (the design plant: mm of laser displacement per DAQ
    /// volt, unit static gain).
    pub transfer_num: Vec<f64>,
    /// H(s) denominator.
    pub transfer_den: Vec<f64>,
    /// The identification's warnings.
    pub warnings: Vec<String>,
}

/// The initial PID with its design data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InitialPid {
    /// The identified mode.
    pub identified: IdentifiedMode,
    /// K_p, K_i, K_d.
    pub gains: PidGains,
    /// Derivative filter N [rad/s].
    pub filter_n_rad_s: f64,
    /// Design crossover [rad/s].
    pub crossover_rad_s: f64,
    /// Cap used [rad/s].
    pub cap_rad_s: f64,
    /// Phase margin achieved on H(s) \[deg\].
    pub phase_margin_deg: Option<f64>,
    /// The discrete controller (trapezoidal integrator and filter, no limits) at the rig's
    /// sample time; also the template for the GA.
    #[serde(skip)]
    pub config: PidConfig,
}

/// Identifies the free decay of `test` (no control) and designs the initial PID.
pub fn initial_pid<P: Plant + Clone>(
    rig: &Rig<P>,
    test: &TestKind,
    config: &InitialPidConfig,
) -> Result<InitialPid, RigError> {
    let released = excite_free(rig, test)?;
    let record = released.finish(None)?;
    let release = record.release_index.unwrap_or(0);
    let fs = record.sample_rate_hz;
    let decay = identify_free_decay(&record.measurement_mm[release..], fs, &FreeDecayConfig::default())?;
    let second_order = decay.second_order();
    let (transfer_num, transfer_den) = (second_order.numerator(), second_order.denominator());
    // Eq. 67 in the paper's Simulink units (see the module documentation): unit static gain in
    // mm of laser displacement per DAQ volt.
    let h = TransferFunction::continuous(transfer_num.clone(), transfer_den.clone())?;
    let wn = decay.natural_frequency_rad_s;
    let (tuning, cap) = design(&h, wn, config)?;
    Ok(InitialPid {
        identified: IdentifiedMode {
            damping_ratio: decay.damping_ratio,
            damping_ratio_std_error: decay.damping_ratio_std_error,
            frequency_hz: decay.frequency_hz,
            natural_frequency_rad_s: wn,
            transfer_num,
            transfer_den,
            warnings: decay.warnings,
        },
        gains: tuning.gains,
        filter_n_rad_s: tuning.n_rad_s,
        crossover_rad_s: tuning.crossover_rad_s,
        cap_rad_s: cap,
        phase_margin_deg: tuning.margins.phase_margin_deg(),
        config: tuning.pid_config(1.0 / fs),
    })
}

/// The tuning and the cap used.
fn design(h: &TransferFunction, wn: f64, config: &InitialPidConfig) -> Result<(PidTuning, f64), RigError> {
    let (lo, top) = (1e-3 * wn, 10.0 * wn);
    let tune_below = |cap: f64| {
        tune_pid(
            h,
            &PidTuneConfig {
                phase_margin_deg: config.phase_margin_deg,
                filter_ratio: config.filter_ratio,
                integral_ratio: config.integral_ratio,
                crossover_range_rad_s: Some((lo, cap)),
            },
        )
    };
    match config.cap {
        CrossoverCap::Fixed { rad_s } => {
            let cap = ConfigError::positive("tuning.initial.cap.rad_s", rad_s)?;
            if cap <= lo {
                return Err(ConfigError::new(
                    "tuning.initial.cap.rad_s",
                    cap,
                    format!("must exceed the lowest searched crossover {lo} rad/s"),
                )
                .into());
            }
            Ok((tune_below(cap)?, cap))
        }
        CrossoverCap::NaturalFrequencyMultiple { ratio } => {
            let ratio = ConfigError::positive("tuning.initial.cap.ratio", ratio)?;
            within_bounds(config, ratio * wn, lo, &tune_below)
        }
        CrossoverCap::WithinBounds => within_bounds(config, top, lo, &tune_below),
    }
}

/// The tuning at the largest cap ≤ `top` whose gains lie inside the bounds, and that cap.
fn within_bounds(
    config: &InitialPidConfig,
    top: f64,
    lo: f64,
    tune_below: &dyn Fn(f64) -> Result<PidTuning, quell_control::ControlError>,
) -> Result<(PidTuning, f64), RigError> {
    config.bounds.validate(super::SearchScale::Linear)?;
    let inside = |cap: f64| tune_below(cap).ok().filter(|t| config.bounds.contains(&t.gains));
    let step = 10f64.powf(1.0 / 20.0);
    let (mut good, mut bad) = (top, top);
    let mut found = inside(top);
    while found.is_none() && good / step > 10.0 * lo {
        bad = good;
        good /= step;
        found = inside(good);
    }
    let Some(mut best) = found else {
        return Err(ConfigError::new(
            "tuning.initial.cap",
            "within-bounds",
            "no crossover cap gives gains inside the bounds",
        )
        .into());
    };
    if bad > good {
        for _ in 0..20 {
            let mid = (good * bad).sqrt();
            match inside(mid) {
                Some(t) => {
                    good = mid;
                    best = t;
                }
                None => bad = mid,
            }
        }
    }
    Ok((best, good))
}
