//! `[[joints]]`, `[damping]`, `[simulation]` and a load's `time` as flat serde structs (the keys
//! of every kind optional, checked in `validate`), and their serialisation.

use serde::{Deserialize, Serialize};

use super::{DampingTag, InitialTag, JointTag, TimeTag, Word};
use crate::model::{Damping, InitialCondition, Joint, JointKind, Simulation, TimeFunction};

/// `[[joints]]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJoint {
    pub name: String,
    pub kind: String,
    pub panels: Vec<String>,
    pub at_m: Vec<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness_n_m_per_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_n_m_s_per_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axis: Option<[f64; 3]>,
}

/// `[damping]`: `kind` and which of the two Rayleigh forms (or, for modal damping, `zeta` or
/// `zeta_per_mode`) is given decide the keys.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDamping {
    pub kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zeta: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub zeta_per_mode: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha_per_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta_s: Option<f64>,
}

/// `[simulation]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSimulation {
    pub duration_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_inf: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub substeps: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_velocity_m_s: Option<f64>,
}

/// A load's `time = { kind = … }`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTime {
    pub kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phase_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_s: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factor: Option<Vec<f64>>,
}

impl From<&Joint> for RawJoint {
    fn from(j: &Joint) -> Self {
        let mut raw = RawJoint {
            name: j.name.clone(),
            kind: JointTag::of(&j.kind).word().to_owned(),
            panels: j.points.iter().map(|p| p.panel.clone()).collect(),
            at_m: j.points.iter().map(|p| p.at_m).collect(),
            mass_kg: Some(j.mass_kg),
            ..RawJoint::default()
        };
        if let JointKind::Hinge {
            axis,
            stiffness_n_m_per_rad,
            damping_n_m_s_per_rad,
        } = j.kind
        {
            raw.axis = Some(axis);
            raw.stiffness_n_m_per_rad = Some(stiffness_n_m_per_rad);
            raw.damping_n_m_s_per_rad = Some(damping_n_m_s_per_rad);
        }
        raw
    }
}

impl From<&Damping> for RawDamping {
    fn from(d: &Damping) -> Self {
        let mut raw = RawDamping {
            kind: DampingTag::of(d).word().to_owned(),
            ..RawDamping::default()
        };
        match d {
            Damping::None => {}
            Damping::Modal { zeta_per_mode } => match zeta_per_mode.as_slice() {
                [zeta] => raw.zeta = Some(*zeta),
                list => raw.zeta_per_mode = Some(list.to_vec()),
            },
            &Damping::RayleighRatio {
                zeta,
                frequency_hz,
                split,
            } => {
                raw.zeta = Some(zeta);
                raw.frequency_hz = Some(frequency_hz);
                raw.split = Some(split.word().to_owned());
            }
            &Damping::RayleighCoefficients { alpha_per_s, beta_s } => {
                raw.alpha_per_s = Some(alpha_per_s);
                raw.beta_s = Some(beta_s);
            }
        }
        raw
    }
}

impl From<&Simulation> for RawSimulation {
    fn from(s: &Simulation) -> Self {
        let mut raw = RawSimulation {
            duration_s: s.duration_s,
            dt_s: Some(s.dt_s),
            rho_inf: Some(s.rho_inf),
            substeps: Some(s.substeps),
            initial: Some(InitialTag::of(&s.initial).word().to_owned()),
            ..RawSimulation::default()
        };
        if let InitialCondition::Mode { mode, velocity_m_s } = s.initial {
            raw.mode = Some(mode);
            raw.mode_velocity_m_s = Some(velocity_m_s);
        }
        raw
    }
}

impl From<&TimeFunction> for RawTime {
    fn from(t: &TimeFunction) -> Self {
        let mut raw = RawTime {
            kind: TimeTag::of(t).word().to_owned(),
            ..RawTime::default()
        };
        match t {
            TimeFunction::Constant => {}
            TimeFunction::Step { start_s } => raw.start_s = Some(*start_s),
            TimeFunction::Sine {
                frequency_hz,
                phase_deg,
                start_s,
            } => {
                raw.frequency_hz = Some(*frequency_hz);
                raw.phase_deg = Some(*phase_deg);
                raw.start_s = Some(*start_s);
            }
            TimeFunction::Table { t_s, factor } => {
                raw.t_s = Some(t_s.clone());
                raw.factor = Some(factor.clone());
            }
        }
        raw
    }
}
