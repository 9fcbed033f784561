//! The confirmation of the tuned PID on the full nonlinear model: the same free test on the
//! reduced and on the full model (same rig, same controller), compared by their settling
//! times. Unless fixed, the decay recorded is 1.5 × the tuned PID's settling time on the
//! reduced model + 1 s (measured first over a long decay), which keeps the slow full-model run
//! as short as the comparison allows.

use std::time::Instant;

use quell_control::controller::{Pid, PidConfig};
use quell_dynamics::integrator::StepNewtonConfig;

use super::JobError;
use super::plants::RigModel;
use super::progress::{Observed, ProgressFn};
use super::result::Confirmation;
use crate::fe_plant::{FullFePlant, FullPlantConfig};
use quell_rig::plant::StateSpacePlant;
use quell_rig::protocol::{MetricsConfig, TestKind, evaluate, run_test};
use quell_rig::rig::{Rig, RigConfig, RigError};
use quell_scenario::PlantSettings;

/// Settings of one confirmation.
pub(crate) struct ConfirmSettings<'a> {
    /// Excitation cycles.
    pub excite_cycles: usize,
    /// Decay [s], if fixed.
    pub decay_s: Option<f64>,
    /// Exciter frequency [Hz].
    pub frequency_hz: f64,
    /// Uncontrolled settling estimate [s] (the long decay of the sizing run).
    pub settling_estimate_s: f64,
    /// Laser probe.
    pub laser_probe: &'a str,
    /// `[plant]`.
    pub plant: &'a PlantSettings,
}

/// Runs the confirmation of `tuned` on `rig` (reduced) and on the full model of `model`.
pub(crate) fn confirm(
    rig: &Rig<StateSpacePlant>,
    model: &RigModel,
    tuned: &PidConfig,
    s: &ConfirmSettings<'_>,
    progress: ProgressFn<'_>,
) -> Result<Confirmation, JobError> {
    let release_s = s.excite_cycles as f64 / s.frequency_hz;
    let metrics = MetricsConfig::default();
    let decay_s = match s.decay_s {
        Some(d) => d,
        None => {
            let long = TestKind::Free {
                excite_cycles: s.excite_cycles,
                record_s: release_s + s.settling_estimate_s,
            };
            let record = run_test(&mut rig.clone(), &long, Some(&mut pid(tuned)?))?;
            let settled = evaluate(&record, &metrics)?.settling.and_then(|m| m.time_s);
            settled.map_or(0.5 * s.settling_estimate_s, |t| 1.5 * t + 1.0)
        }
    };
    let test = TestKind::Free {
        excite_cycles: s.excite_cycles,
        record_s: release_s + decay_s,
    };
    let fs = rig.sample_rate_hz();
    test.validate(fs, s.frequency_hz)?;
    let reduced_record = run_test(&mut rig.clone(), &test, Some(&mut pid(tuned)?))?;
    let full = full_plant(model, rig.config(), s.laser_probe, s.plant)?;
    let total = test.samples(fs) as u64;
    let observed = Observed {
        plant: full,
        progress,
        total,
        every: 100,
        count: 0,
    };
    let mut full_rig = Rig::new(observed, rig.config().clone())?;
    let started = Instant::now();
    let full_record = run_test(&mut full_rig, &test, Some(&mut pid(tuned)?))?;
    let wall = started.elapsed().as_secs_f64();
    let (reduced, full) = (
        evaluate(&reduced_record, &metrics)?,
        evaluate(&full_record, &metrics)?,
    );
    let (tr, tf) = (
        reduced.settling.as_ref().and_then(|m| m.time_s),
        full.settling.as_ref().and_then(|m| m.time_s),
    );
    let max_abs = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0_f64, |m, x| m.max(x.abs()));
    Ok(Confirmation {
        test,
        reduced_settling_time_s: tr,
        full_settling_time_s: tf,
        settling_difference_percent: tr.zip(tf).map(|(r, f)| 100.0 * (f - r) / r),
        reduced,
        full,
        max_displacement_difference_m: max_abs(
            &mut reduced_record
                .displacement_m
                .iter()
                .zip(&full_record.displacement_m)
                .map(|(a, b)| a - b),
        ),
        peak_displacement_m: max_abs(&mut full_record.displacement_m.iter().copied()),
        full_model_wall_s: wall,
    })
}

/// The full nonlinear model of `model` at rest in its biased equilibrium, as a plant for a
/// rig configured as `rig` (its DAQ rate, its amplifiers' biases), read by `laser_probe`.
pub(crate) fn full_plant<'a>(
    model: &'a RigModel,
    rig: &RigConfig,
    laser_probe: &str,
    plant: &PlantSettings,
) -> Result<FullFePlant<'a>, JobError> {
    let config = FullPlantConfig {
        laser_probe: laser_probe.to_owned(),
        sample_time_s: rig.daq.sample_time_s(),
        substep_s: plant.substep_s,
        rho_inf: plant.rho_inf,
        newton: rig_newton(),
        ..FullPlantConfig::default()
    };
    Ok(match &model.damping {
        Some(d) => FullFePlant::with_modal_damping(&model.built, d.clone(), &config)?,
        None => FullFePlant::new(&model.built, &config)?,
    })
}

/// Newton tolerances of the full model on the rig: increments below 10 nm + 1e-6·|q|, 2 500
/// times below the laser's 25 µm noise, instead of the integrator's default 0.1 nm + 1e-8·|q|
/// (made for the conservation tests). Under the noisy PID command every sample jumps the
/// patches' in-plane forces, the predictor misses by millimetres in the membrane
/// coordinates, and the default tolerance costs about four extra iterations per sample.
fn rig_newton() -> StepNewtonConfig {
    StepNewtonConfig {
        relative_tolerance: 1e-6,
        absolute_tolerance: 1e-8,
        ..StepNewtonConfig::default()
    }
}

fn pid(config: &PidConfig) -> Result<Pid, JobError> {
    Ok(Pid::new(config).map_err(RigError::from)?)
}
