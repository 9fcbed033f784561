//! The rig's model of a scenario: the scenario's structure with its own loads removed, the
//! amplifier bias on every driven patch as constant voltage loads and, if the rig has gravity
//! (`[rig] gravity_m_s2`), a constant gravity load, so that the reduced model is linearised
//! about the same equilibrium the full model starts from (the full plant keeps these loads on). If that
//! linearisation fails (the static solve or the modal analysis at the biased state), the
//! reduced model falls back to the reference configuration and says so.
//!
//! Damping. The scenario's damping is applied modally: each of the lowest
//! [`DAMPED_MODES`] modes about the linearisation point (or the reduced model's count, if
//! larger; fewer if the eigensolver does not converge that many) gets its ratio ζᵢ (Rayleigh:
//! α/(2ωᵢ) + βωᵢ/2; `kind = "modal"`: the scenario's list, see
//! [`Damping::mode_ratio`]), with the rate 2ζᵢωᵢ capped at
//! [`MAX_DAMPING_RATE_PER_STEP`]/h (h the integration step): the modal force stays out of the
//! integrator's iteration matrix, and its share there, γh·2ζᵢωᵢ (γ ≤ ½), must stay small for
//! Newton to keep its rate. At h = 1 ms the cap is 2ζω ≤ 400 s⁻¹, reached near 80 Hz on the
//! boards (the reduced model's tenth mode); higher modes keep ζ ≥ 0.1 up to the thirtieth
//! mode, enough that the rig's controllers do not destabilise them. The rig's model itself carries no Rayleigh damping; the full model
//! adds the modal damping force of those modes ([`ModalDampingTerm`]: the fem's objective
//! Kelvin–Voigt form fails to converge at the DAQ step and a constant αM + βK damps the
//! second-order in-plane motion of the slope vectors, see `crate::fe_plant`), and the reduced
//! model takes ζᵢ plus the hinge dampers' share φᵢᵀC_hφᵢ/(2ωᵢ) (the full model has the hinge
//! dampers in its forces). The model's own linearised matrix αM + βK₀ is not used either: about
//! the biased, slightly bent equilibrium the modes carry in-plane components that K₀'s
//! membrane stiffness counts as strain (ten times ζ₁ on the single board). Also the actuator polarity from the first mode and the
//! frequency response the authority estimate uses.

use std::f64::consts::TAU;

use quell_dynamics::{Coordinates, MechanicalSystem, ModalDampingTerm};
use quell_fem::piezo::Role;

use super::JobError;
use crate::build::{BuiltModel, build_model};
use crate::reduced::{LinearizationPoint, ModalDamping, ReducedModel, ReducedModelConfig, reduced_model};
use quell_scenario::{Damping, Load, LoadKind, Scenario, TimeFunction, VoltageLoad};

/// The model on the rig and its reduced form.
#[derive(Debug, Clone)]
pub(crate) struct RigModel {
    /// The structure with the bias voltage loads, the scenario's loads and damping removed.
    pub built: BuiltModel,
    /// The scenario's damping as a modal force for the full model, if it has damping.
    pub damping: Option<ModalDampingTerm>,
    /// The reduced model of `built` with the modal damping of C_R.
    pub reduced: ReducedModel,
    /// Where the reduced model is linearised.
    pub linearization: String,
    /// The rig's gravity \[m/s²\], if any (one of `built`'s loads).
    pub gravity_m_s2: Option<[f64; 3]>,
}

/// The bias voltage loads: `actuator_bias_v` on every actuator, `exciter_bias_v` on the
/// exciter patches (zero biases are left out).
fn bias_loads(scenario: &Scenario, actuator_bias_v: f64, exciter_bias_v: f64) -> Vec<VoltageLoad> {
    scenario
        .patches
        .iter()
        .filter_map(|p| {
            let volts = match p.role {
                Role::Actuator => actuator_bias_v,
                Role::Exciter => exciter_bias_v,
                Role::Sensor => return None,
            };
            (volts != 0.0).then(|| VoltageLoad {
                label: Some(format!("bias {}", p.name)),
                patch: p.name.clone(),
                volts,
                time: TimeFunction::Constant,
            })
        })
        .collect()
}

/// The rig's gravity (`[rig] gravity_m_s2`) as a constant load on every panel, if it has any.
fn rig_gravity(scenario: &Scenario) -> Option<Load> {
    let acceleration_m_s2 = scenario.study.rig.gravity_m_s2?;
    Some(Load {
        label: Some("rig gravity".to_owned()),
        kind: LoadKind::Gravity { acceleration_m_s2 },
        time: TimeFunction::Constant,
    })
}

/// The rig's model with the amplifier biases (and the rig's gravity, if set); notes on fallbacks. `step_s` is the full model's
/// integration step [s].
pub(crate) fn rig_model(
    scenario: &Scenario,
    actuator_bias_v: f64,
    exciter_bias_v: f64,
    modes: usize,
    static_correction: bool,
    step_s: f64,
) -> Result<(RigModel, Vec<String>), JobError> {
    let mut s = scenario.clone();
    s.loads.clear();
    s.voltage_loads.clear();
    let damping = std::mem::take(&mut s.damping);
    s.voltage_loads = bias_loads(scenario, actuator_bias_v, exciter_bias_v);
    s.loads.extend(rig_gravity(scenario));
    let built = build_model(&s)?;
    let mut notes = Vec::new();
    let biased = !s.voltage_loads.is_empty() || !s.loads.is_empty();
    let about = LinearizationPoint::StaticEquilibrium {
        load_steps: scenario.analysis.load_steps,
    };
    let attempt = biased.then(|| damped_reduced(&built, &damping, modes, static_correction, about, step_s));
    let ((reduced, damping), linearization) = match attempt {
        Some(Ok(r)) => (r, "the biased static equilibrium".to_owned()),
        Some(Err(e)) => {
            notes.push(format!(
                "the reduced model could not be linearised about the biased equilibrium ({e}); it \
                 is linearised about the undeformed reference instead, so it misses the bias's \
                 effect on the stiffness that the full model has"
            ));
            let about = LinearizationPoint::Reference;
            let r = damped_reduced(&built, &damping, modes, static_correction, about, step_s)?;
            (r, "the undeformed reference (fallback)".to_owned())
        }
        None => {
            let about = LinearizationPoint::Reference;
            let r = damped_reduced(&built, &damping, modes, static_correction, about, step_s)?;
            (r, "the undeformed reference (no bias)".to_owned())
        }
    };
    Ok((
        RigModel {
            built,
            damping,
            reduced,
            linearization,
            gravity_m_s2: scenario.study.rig.gravity_m_s2,
        },
        notes,
    ))
}

/// Modes damped in the full model (or the reduced model's count, if larger).
pub const DAMPED_MODES: usize = 30;
/// Largest modal damping rate 2ζω times the integration step \[1\].
pub const MAX_DAMPING_RATE_PER_STEP: f64 = 0.4;

/// The reduced model of the undamped `built` about `about` with the scenario's ratios (plus the
/// hinge dampers) on its modes, and the full model's modal damping force (see the module
/// documentation); `step_s` is the full model's integration step [s].
fn damped_reduced(
    built: &BuiltModel,
    damping: &Damping,
    modes: usize,
    static_correction: bool,
    about: LinearizationPoint,
    step_s: f64,
) -> Result<(ReducedModel, Option<ModalDampingTerm>), JobError> {
    let config = |damping| ReducedModelConfig {
        modes,
        damping,
        static_correction,
        about,
    };
    if *damping == Damping::None {
        return Ok((reduced_model(built, &config(ModalDamping::FromRayleigh))?, None));
    }
    // The basis: the hinge dampers' share of ζ (FromRayleigh on the undamped model) and the
    // shapes of the damped modes.
    let available = built
        .model
        .free_dof()
        .saturating_sub(built.model.constraint_count());
    let basis = damping_basis(built, &config(ModalDamping::FromRayleigh), available)?;
    let max_rate = MAX_DAMPING_RATE_PER_STEP / step_s;
    let omega: Vec<f64> = basis.modes.iter().map(|m| m.omega_rad_per_s).collect();
    let structural_zeta: Vec<f64> = omega
        .iter()
        .enumerate()
        .map(|(i, &w)| match damping.mode_ratio(i, w) {
            Some(z) if w > 0.0 => z.min(max_rate / (2.0 * w)),
            _ => 0.0,
        })
        .collect();
    let shapes: Vec<&[f64]> = basis.modes.iter().map(|m| m.shape.as_slice()).collect();
    let force = ModalDampingTerm::new(built.model.mass_matrix(), &shapes, &omega, &structural_zeta);
    let zeta = structural_zeta
        .iter()
        .zip(&basis.damping_ratios)
        .take(modes)
        .map(|(r, h)| r + h)
        .collect();
    Ok((
        reduced_model(built, &config(ModalDamping::PerMode(zeta)))?,
        Some(force),
    ))
}

/// The modes of the damping basis: [`DAMPED_MODES`] (at least the reduced model's), or fewer
/// if the eigensolver does not converge that many, down to the reduced model's own count.
fn damping_basis(
    built: &BuiltModel,
    config: &ReducedModelConfig,
    available: usize,
) -> Result<ReducedModel, JobError> {
    let wanted = DAMPED_MODES.max(config.modes).min(available);
    let mut counts: Vec<usize> = [wanted, (wanted + config.modes) / 2, config.modes]
        .into_iter()
        .filter(|&n| n >= config.modes)
        .collect();
    counts.dedup();
    let mut last = None;
    for modes in counts {
        let c = ReducedModelConfig {
            modes,
            static_correction: false,
            ..config.clone()
        };
        match reduced_model(built, &c) {
            Ok(r) => return Ok(r),
            Err(e) => last = Some(e),
        }
    }
    Err(last.expect("at least one count was tried").into())
}

impl RigModel {
    /// First natural frequency of the rig's model [Hz].
    pub fn first_frequency_hz(&self) -> f64 {
        self.reduced.frequencies_hz[0]
    }

    /// Damping ratio of its first mode.
    pub fn first_damping_ratio(&self) -> f64 {
        self.reduced.damping_ratios[0]
    }

    /// Each actuator's sign (±1) such that a positive command moves the laser point in its
    /// positive direction in the first mode: sign(b₁ⱼ·c₁) of the first modal coordinate.
    pub fn first_mode_polarity(&self, laser_probe: &str) -> Vec<f64> {
        let s = &self.reduced.state_space;
        let n = s.states / 2;
        let Some(laser) = self.reduced.output_index(laser_probe) else {
            return Vec::new();
        };
        self.patches(Role::Actuator)
            .map(|name| {
                let j = self
                    .reduced
                    .input_index(name)
                    .expect("every actuator is an input");
                if s.b_at(n, j) * s.c_at(laser, 0) < 0.0 {
                    -1.0
                } else {
                    1.0
                }
            })
            .collect()
    }

    /// Names of the patches with `role`, in scenario order.
    pub fn patches(&self, role: Role) -> impl Iterator<Item = &str> {
        self.built
            .patches
            .iter()
            .filter(move |p| p.role == role)
            .map(|p| p.name.as_str())
    }

    /// |laser displacement per volt| [m/V] at f₁ from each actuator and from the exciter.
    pub fn gains_at_first_frequency(&self, laser_probe: &str) -> Result<(Vec<f64>, f64), JobError> {
        let (model, channels) = self.reduced.plant_model(laser_probe)?;
        let g = model
            .freq_response(TAU * self.first_frequency_hz())
            .map_err(crate::reduced::ReducedError::from)?;
        let m = channels.actuators.len();
        Ok(((0..m).map(|j| g[(0, j)].norm()).collect(), g[(0, m)].norm()))
    }
}
