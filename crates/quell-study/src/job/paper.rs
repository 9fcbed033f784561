//! What the paper measured of the structural damping. The paper
//! identifies ζ = 0.023 (single board) and ζ = 0.033 (double board) from free decays (section
//! 3.2, Eqs. 71–79; erratum 5). The embedded boards carry it in their `[damping]` table;
//! [`with_damping_ratio`] gives any scenario such a ζ at its model's first frequency f₁ as
//! Rayleigh damping split between mass and stiffness (α = ζω₁, β = ζ/ω₁, so ζ(ω) = ζ(ω₁/ω + ω/ω₁)/2 rises for the higher modes, as
//! in real panels; a mass-only damping leaves them so lightly damped that the rig's delayed
//! derivative feedback destabilises them).

use quell_fem::Model;

use super::JobError;
use crate::analysis::solve_modes;
use crate::build::build_model;
use crate::scenario::{Damping, RayleighSplit, Scenario};

/// The paper's identified damping ratio of an embedded board, by scenario name.
pub fn measured_damping_ratio(scenario: &str) -> Option<f64> {
    match scenario {
        "single-board" => Some(0.023),
        "double-board" => Some(0.033),
        _ => None,
    }
}

/// `scenario` with Rayleigh damping of ratio `zeta` at its first natural frequency.
pub fn with_damping_ratio(scenario: &Scenario, zeta: f64) -> Result<Scenario, JobError> {
    let built = build_model(scenario)?;
    let mut s = scenario.clone();
    s.damping = Damping::RayleighRatio {
        zeta,
        frequency_hz: first_frequency_hz(&built.model)?,
        split: RayleighSplit::MassAndStiffness,
    };
    Ok(s)
}

fn first_frequency_hz(model: &Model) -> Result<f64, JobError> {
    let modes = solve_modes(model, &model.reference_coordinates(), 1, 0.0)?;
    Ok(modes[0].frequency_hz)
}
