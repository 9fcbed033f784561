//! The plants of `[tuning.robust]`: the scenario perturbed per sample (thickness, moduli, hinge
//! springs, damping, DAQ delay; the draws of [`RobustSettings`]), each taken through the same
//! path as the nominal plant (scenario → rig model at the biased equilibrium → reduced plant on
//! the rig, with the nominal rig's settings, polarity and feedback calibration: a real rig is
//! calibrated once, on the panel it has) and handed to the GA with its closed-loop guard. The
//! draws happen in sample order from one ChaCha8 stream per sample and the builds are collected
//! in order, so the plants are the same for any thread count.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::JobError;
use super::plants::rig_model;
use crate::fe_plant::reduced_plant;
use quell_rig::plant::StateSpacePlant;
use quell_rig::rig::{Rig, loop_plant};
use quell_rig::tuning::{LoopGuard, LoopLimits, TuningPlant};
use quell_scenario::{Damping, Elasticity, JointKind, RobustSettings, Scenario};

/// One sample's factors and extra delay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleDraw {
    /// Factor on every panel's thickness.
    pub thickness: f64,
    /// Factor on every material's elastic moduli.
    pub modulus: f64,
    /// Factor on every hinge's rotational stiffness.
    pub hinge_stiffness: f64,
    /// Factor on the structural damping.
    pub damping: f64,
    /// Extra DAQ delay \[samples\].
    pub extra_delay_samples: usize,
}

/// The draws of sample `k` (0-based) of `settings`.
pub fn draw(settings: &RobustSettings, k: usize) -> SampleDraw {
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    rng.set_stream(k as u64);
    let mut factor = |spread: f64| 1.0 + spread * (2.0 * rng.random::<f64>() - 1.0);
    let thickness = factor(settings.thickness);
    let modulus = factor(settings.modulus);
    let hinge_stiffness = factor(settings.hinge_stiffness);
    let damping = factor(settings.damping);
    SampleDraw {
        thickness,
        modulus,
        hinge_stiffness,
        damping,
        extra_delay_samples: rng.random_range(0..=settings.delay_samples),
    }
}

/// `scenario` with the structural factors of `d` applied (the delay is the rig's).
pub fn perturbed(scenario: &Scenario, d: &SampleDraw) -> Scenario {
    let mut s = scenario.clone();
    for p in &mut s.panels {
        p.thickness_m *= d.thickness;
    }
    for m in &mut s.materials {
        m.elasticity = match m.elasticity {
            Elasticity::Isotropic {
                youngs_modulus_pa,
                poisson_ratio,
            } => Elasticity::Isotropic {
                youngs_modulus_pa: youngs_modulus_pa * d.modulus,
                poisson_ratio,
            },
            Elasticity::Orthotropic {
                e1_pa,
                e2_pa,
                nu12,
                g12_pa,
            } => Elasticity::Orthotropic {
                e1_pa: e1_pa * d.modulus,
                e2_pa: e2_pa * d.modulus,
                nu12,
                g12_pa: g12_pa * d.modulus,
            },
        };
    }
    for j in &mut s.joints {
        if let JointKind::Hinge {
            stiffness_n_m_per_rad,
            ..
        } = &mut j.kind
        {
            *stiffness_n_m_per_rad *= d.hinge_stiffness;
        }
    }
    s.damping = match std::mem::take(&mut s.damping) {
        Damping::None => Damping::None,
        Damping::RayleighRatio {
            zeta,
            frequency_hz,
            split,
        } => Damping::RayleighRatio {
            zeta: zeta * d.damping,
            frequency_hz,
            split,
        },
        Damping::RayleighCoefficients { alpha_per_s, beta_s } => Damping::RayleighCoefficients {
            alpha_per_s: alpha_per_s * d.damping,
            beta_s: beta_s * d.damping,
        },
        Damping::Modal { zeta_per_mode } => Damping::Modal {
            zeta_per_mode: zeta_per_mode.iter().map(|z| z * d.damping).collect(),
        },
    };
    s
}

/// The sampled plants of `scenario`'s `[tuning.robust]` on the rig `nominal` (its settings,
/// polarity and feedback), each with its guard held to `limits`.
pub(crate) fn sampled_plants(
    scenario: &Scenario,
    nominal: &Rig<StateSpacePlant>,
    limits: LoopLimits,
) -> Result<Vec<TuningPlant<StateSpacePlant>>, JobError> {
    let settings = &scenario.study.tuning.robust;
    (0..settings.samples)
        .into_par_iter()
        .map(|k| sampled_plant(scenario, nominal, limits, &draw(settings, k)))
        .collect()
}

fn sampled_plant(
    scenario: &Scenario,
    nominal: &Rig<StateSpacePlant>,
    limits: LoopLimits,
    d: &SampleDraw,
) -> Result<TuningPlant<StateSpacePlant>, JobError> {
    let s = perturbed(scenario, d);
    let study = &s.study;
    let mut config = nominal.config().clone();
    config.daq.delay_samples += d.extra_delay_samples;
    let (model, _) = rig_model(
        &s,
        study.rig.amplifier.bias_v,
        study.rig.exciter_amplifier.bias_v,
        study.plant.modes,
        study.plant.static_correction,
        study.plant.substep_s.unwrap_or(config.daq.sample_time_s()),
    )?;
    let probe = &study.rig.laser_probe;
    let plant = reduced_plant(
        &model.reduced,
        probe,
        config.daq.sample_time_s(),
        study.plant.substep_s,
    )?;
    let rig = Rig::new(plant, config)?;
    let (plant_model, _) = model.reduced.plant_model(probe)?;
    let guard = LoopGuard::new(
        loop_plant(rig.config(), &plant_model)?,
        rig.sample_time_s(),
        rig.config().daq.delay_samples,
        limits,
    )?;
    Ok(TuningPlant {
        rig,
        guard: Some(guard),
    })
}
