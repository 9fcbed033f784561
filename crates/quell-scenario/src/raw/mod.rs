//! The file format as serde structs: one struct per TOML table, every table rejecting unknown
//! keys. Loads and materials are flat (every key of every form optional) so that unknown keys
//! keep their exact source position; which keys a form needs is checked in `validate`, from the
//! one list of each kind's keys in [`words`] (which also spells every closed choice).
//! Serialisation goes model → raw → TOML, so the written file uses exactly these keys. Patches
//! ([`patch`]), the joints, damping, simulation and time functions ([`dynamics`]) and the study
//! tables ([`study`]) follow the same pattern.
//!
//! Why not serde's tagged enums (`#[serde(tag = "kind")]`) for the kind-tagged tables: measured
//! with toml 1.2.3, an internally tagged enum buffers the table before it reads `kind`, so an
//! unknown key inside `[[loads]]` is reported at the `[[loads]]` header line ("unknown field
//! `bogus`, expected `panel` or `force_n`") and a value of the wrong type also points at the
//! header without naming the key path. The flat structs keep both: the key's own line and path,
//! and the value.

mod dynamics;
mod patch;
mod study;
mod words;

use serde::{Deserialize, Serialize};

pub(super) use dynamics::{RawDamping, RawJoint, RawSimulation, RawTime};
pub(super) use patch::RawPatch;
pub(super) use study::{
    RawAmplifier, RawBounds, RawController, RawDaq, RawLaser, RawLoopLimits, RawPlant, RawRig, RawRobust,
    RawRolloff, RawTest, RawTuning,
};
pub(crate) use words::{DampingTag, ElectrodeTag, InitialTag, JointTag, LoadTag, Tag, TimeTag, Word};

use crate::model::{Elasticity, LoadKind, Scenario, TimeFunction, VoltageLoad};

/// The whole document.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub schema_version: i64,
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<RawAnalysis>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<RawDamping>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<RawSimulation>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rig: Option<RawRig>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<RawPlant>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<RawTuning>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub materials: Vec<RawMaterial>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub panels: Vec<RawPanel>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub supports: Vec<RawSupport>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<RawProbe>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<RawLoad>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub patches: Vec<RawPatch>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joints: Vec<RawJoint>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub controllers: Vec<RawController>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tests: Vec<RawTest>,
}

/// Only the version, read before the rest so that a future schema is reported as such.
#[derive(Debug, Deserialize)]
pub(super) struct RawVersion {
    pub schema_version: Option<i64>,
}

/// `[analysis]`.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAnalysis {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_steps: Option<usize>,
}

/// `[[materials]]`: the isotropic or the orthotropic keys.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawMaterial {
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub youngs_modulus_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e1_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e2_pa: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nu12: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub g12_pa: Option<f64>,
    pub density_kg_m3: f64,
}

/// `[[panels]]`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPanel {
    pub name: String,
    pub length_m: f64,
    pub width_m: f64,
    pub thickness_m: f64,
    pub material: String,
    pub elements: [usize; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub origin_m: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_axis: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y_axis: Option<[f64; 3]>,
}

/// `[[supports]]`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSupport {
    pub panel: String,
    pub edge: String,
    pub kind: String,
}

/// `[[probes]]`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProbe {
    pub name: String,
    pub panel: String,
    pub at_m: [f64; 2],
}

/// `[[loads]]`: `kind` decides which of the optional keys are required or allowed.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawLoad {
    pub kind: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub panel: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub at_m: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub edge: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub force_n: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub moment_n_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub acceleration_m_s2: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patch: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub volts: Option<f64>,
    // A table: last, since TOML writes plain keys before tables.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<RawTime>,
}

impl From<&Scenario> for RawScenario {
    fn from(s: &Scenario) -> Self {
        Self {
            schema_version: crate::SCHEMA_VERSION,
            name: s.name.clone(),
            description: s.description.clone(),
            analysis: Some(RawAnalysis {
                modes: Some(s.analysis.modes),
                load_steps: Some(s.analysis.load_steps),
            }),
            damping: Some(RawDamping::from(&s.damping)),
            simulation: s.simulation.as_ref().map(RawSimulation::from),
            rig: Some(RawRig::from(&s.study.rig)),
            plant: Some(RawPlant::from(&s.study.plant)),
            tuning: Some(RawTuning::from(&s.study.tuning)),
            materials: s.materials.iter().map(raw_material).collect(),
            panels: s.panels.iter().map(raw_panel).collect(),
            supports: s.supports.iter().map(raw_support).collect(),
            probes: s.probes.iter().map(raw_probe).collect(),
            loads: s
                .loads
                .iter()
                .map(raw_load)
                .chain(s.voltage_loads.iter().map(raw_voltage_load))
                .collect(),
            patches: s.patches.iter().map(RawPatch::from).collect(),
            joints: s.joints.iter().map(RawJoint::from).collect(),
            controllers: s.study.controllers.iter().map(RawController::from).collect(),
            tests: s.study.tests.iter().map(RawTest::from).collect(),
        }
    }
}

fn raw_material(m: &crate::Material) -> RawMaterial {
    let mut raw = RawMaterial {
        name: m.name.clone(),
        youngs_modulus_pa: None,
        poisson_ratio: None,
        e1_pa: None,
        e2_pa: None,
        nu12: None,
        g12_pa: None,
        density_kg_m3: m.density_kg_m3,
    };
    match m.elasticity {
        Elasticity::Isotropic {
            youngs_modulus_pa,
            poisson_ratio,
        } => {
            raw.youngs_modulus_pa = Some(youngs_modulus_pa);
            raw.poisson_ratio = Some(poisson_ratio);
        }
        Elasticity::Orthotropic {
            e1_pa,
            e2_pa,
            nu12,
            g12_pa,
        } => {
            raw.e1_pa = Some(e1_pa);
            raw.e2_pa = Some(e2_pa);
            raw.nu12 = Some(nu12);
            raw.g12_pa = Some(g12_pa);
        }
    }
    raw
}

fn raw_panel(p: &crate::Panel) -> RawPanel {
    RawPanel {
        name: p.name.clone(),
        length_m: p.length_m,
        width_m: p.width_m,
        thickness_m: p.thickness_m,
        material: p.material.clone(),
        elements: p.elements,
        origin_m: Some(p.origin_m),
        x_axis: Some(p.x_axis),
        y_axis: Some(p.y_axis),
    }
}

fn raw_support(s: &crate::Support) -> RawSupport {
    RawSupport {
        panel: s.panel.clone(),
        edge: s.edge.word().to_owned(),
        kind: s.kind.word().to_owned(),
    }
}

fn raw_probe(p: &crate::Probe) -> RawProbe {
    RawProbe {
        name: p.name.clone(),
        panel: p.panel.clone(),
        at_m: p.at_m,
    }
}

fn raw_load(l: &crate::Load) -> RawLoad {
    let mut raw = RawLoad {
        kind: LoadTag::of(&l.kind).word().to_owned(),
        label: l.label.clone(),
        time: raw_time(&l.time),
        ..RawLoad::default()
    };
    match &l.kind {
        LoadKind::PointForce { panel, at_m, force_n } => {
            raw.panel = Some(panel.clone());
            raw.at_m = Some(*at_m);
            raw.force_n = Some(*force_n);
        }
        LoadKind::EdgeForce { panel, edge, force_n } => {
            raw.panel = Some(panel.clone());
            raw.edge = Some(edge.word().to_owned());
            raw.force_n = Some(*force_n);
        }
        LoadKind::EdgeMoment {
            panel,
            edge,
            moment_n_m,
        } => {
            raw.panel = Some(panel.clone());
            raw.edge = Some(edge.word().to_owned());
            raw.moment_n_m = Some(*moment_n_m);
        }
        LoadKind::Gravity { acceleration_m_s2 } => {
            raw.acceleration_m_s2 = Some(*acceleration_m_s2);
        }
    }
    raw
}

fn raw_voltage_load(l: &VoltageLoad) -> RawLoad {
    RawLoad {
        kind: LoadTag::Voltage.word().to_owned(),
        label: l.label.clone(),
        patch: Some(l.patch.clone()),
        volts: Some(l.volts),
        time: raw_time(&l.time),
        ..RawLoad::default()
    }
}

/// Every time function is written out, the default `constant` included.
fn raw_time(t: &TimeFunction) -> Option<RawTime> {
    Some(RawTime::from(t))
}
