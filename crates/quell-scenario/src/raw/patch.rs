//! `[[patches]]` as a flat serde struct (every key of every kind optional, so that unknown keys
//! keep their source position; `validate` decides which a kind needs), and its serialisation.

use serde::{Deserialize, Serialize};

use super::{ElectrodeTag, Word};
use crate::model::{Patch, PatchElectrode, PatchKind};

/// `[[patches]]`: `kind` (and for `custom`, `electrode`) decide which keys are required.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPatch {
    pub name: String,
    pub kind: String,
    pub role: String,
    pub panel: String,
    pub side: String,
    pub center_m: [f64; 2],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub electrode: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thickness_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub active_thickness_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub package_thickness_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d33_m_per_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub finger_spacing_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d31_m_per_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub capacitance_f: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_voltage_v: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_voltage_v: Option<f64>,
}

impl From<&Patch> for RawPatch {
    fn from(p: &Patch) -> Self {
        let mut raw = RawPatch {
            name: p.name.clone(),
            kind: p.kind.as_str().to_owned(),
            role: p.role.word().to_owned(),
            panel: p.panel.clone(),
            side: p.side.word().to_owned(),
            center_m: p.center_m,
            angle_deg: Some(p.angle_deg),
            package_thickness_m: p.package_thickness_m,
            min_voltage_v: Some(p.min_voltage_v),
            max_voltage_v: Some(p.max_voltage_v),
            ..RawPatch::default()
        };
        match &p.kind {
            PatchKind::Catalog { overrides, .. } => {
                raw.active_thickness_m = overrides.active_thickness_m;
                raw.d33_m_per_v = overrides.d33_m_per_v;
                raw.finger_spacing_m = overrides.finger_spacing_m;
                raw.capacitance_f = overrides.capacitance_f;
            }
            PatchKind::Custom(c) => {
                raw.length_m = Some(c.length_m);
                raw.width_m = Some(c.width_m);
                raw.material = Some(c.material.clone());
                raw.thickness_m = Some(c.thickness_m);
                raw.capacitance_f = Some(c.capacitance_f);
                raw.electrode = Some(ElectrodeTag::of(&c.electrode).word().to_owned());
                match c.electrode {
                    PatchElectrode::Interdigitated {
                        d33_m_per_v,
                        finger_spacing_m,
                    } => {
                        raw.d33_m_per_v = Some(d33_m_per_v);
                        raw.finger_spacing_m = Some(finger_spacing_m);
                    }
                    PatchElectrode::ThroughThickness { d31_m_per_v } => {
                        raw.d31_m_per_v = Some(d31_m_per_v);
                    }
                }
            }
        }
        raw
    }
}
