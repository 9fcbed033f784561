//! `[[patches]]`: unique names, a known kind, role and side, a panel that exists with the
//! patch centre inside it, only the keys of the patch's kind (and electrode), positive sizes,
//! thicknesses, d-constants, finger spacing and capacitance, and a voltage window min < max.
//! The footprint (patch off its panel, overlaps) is checked by the FE piezo layout.

use super::Checker;
use super::attachments::{panel, point};
use crate::error::{Problem, ScenarioError, number, string};
use crate::model::{CatalogOverrides, CustomPatch, Material, Panel, Patch, PatchElectrode, PatchKind};
use crate::raw::{ElectrodeTag, RawPatch, Word};
use quell_fem::piezo::catalog_names;

const CUSTOM: &str = "kind = \"custom\"";
const THROUGH_THICKNESS: &str = "kind = \"custom\" and electrode = \"through-thickness\"";
const INTERDIGITATED: &str = "a catalog kind or electrode = \"interdigitated\"";
const CATALOG: &str = "a catalog kind (custom patches give thickness_m)";

pub(super) fn patches(
    c: &Checker<'_>,
    raw: Vec<RawPatch>,
    panels: &[Panel],
    materials: &[Material],
) -> Result<Vec<Patch>, ScenarioError> {
    let mut out: Vec<Patch> = Vec::with_capacity(raw.len());
    for (i, p) in raw.into_iter().enumerate() {
        let base = format!("patches[{i}]");
        c.item_name("patches", i, &p.name, out.iter().map(|p| p.name.as_str()))?;
        out.push(patch(c, &base, p, panels, materials)?);
    }
    Ok(out)
}

fn patch(
    c: &Checker<'_>,
    base: &str,
    p: RawPatch,
    panels: &[Panel],
    materials: &[Material],
) -> Result<Patch, ScenarioError> {
    let path = |key: &str| format!("{base}.{key}");
    let catalog = catalog_part(c, &path("kind"), &p.kind)?;
    let role = c.word(&path("role"), &p.role)?;
    let side = c.word(&path("side"), &p.side)?;
    let on = panel(c, &path("panel"), &p.panel, panels)?;
    let center_m = point(c, &path("center_m"), p.center_m, on)?;
    let angle_deg = c.finite(
        &path("angle_deg"),
        p.angle_deg.unwrap_or(Patch::DEFAULT_ANGLE_DEG),
    )?;
    let kind = match catalog {
        Some(part) => PatchKind::Catalog {
            part,
            overrides: overrides(c, base, &p)?,
        },
        None => PatchKind::Custom(custom(c, base, &p, materials)?),
    };
    let package_thickness_m = package(c, base, &p, &kind)?;
    let [min_voltage_v, max_voltage_v] = window(c, base, &p)?;
    Ok(Patch {
        name: p.name,
        kind,
        role,
        panel: p.panel,
        side,
        center_m,
        angle_deg,
        package_thickness_m,
        min_voltage_v,
        max_voltage_v,
    })
}

/// The catalog part spelled `kind` (one of `quell_fem::piezo::catalog_names`), or `None` for
/// `custom`.
fn catalog_part(c: &Checker<'_>, path: &str, kind: &str) -> Result<Option<String>, ScenarioError> {
    let parts = catalog_names();
    if kind == PatchKind::CUSTOM {
        Ok(None)
    } else if parts.contains(&kind) {
        Ok(Some(kind.to_owned()))
    } else {
        let expected = parts.into_iter().chain([PatchKind::CUSTOM]).collect();
        Err(c.unknown_choice(path, kind, expected))
    }
}

/// A catalog patch's overrides; custom-only keys are rejected.
fn overrides(c: &Checker<'_>, base: &str, p: &RawPatch) -> Result<CatalogOverrides, ScenarioError> {
    let custom_only = [
        ("length_m", p.length_m.map(number)),
        ("width_m", p.width_m.map(number)),
        ("material", p.material.as_deref().map(string)),
        ("electrode", p.electrode.as_deref().map(string)),
        ("thickness_m", p.thickness_m.map(number)),
    ];
    reject(c, base, &custom_only, CUSTOM)?;
    reject(
        c,
        base,
        &[("d31_m_per_v", p.d31_m_per_v.map(number))],
        THROUGH_THICKNESS,
    )?;
    let opt = |key: &str, x: Option<f64>| c.positive_opt(&format!("{base}.{key}"), x);
    Ok(CatalogOverrides {
        active_thickness_m: opt("active_thickness_m", p.active_thickness_m)?,
        d33_m_per_v: opt("d33_m_per_v", p.d33_m_per_v)?,
        finger_spacing_m: opt("finger_spacing_m", p.finger_spacing_m)?,
        capacitance_f: opt("capacitance_f", p.capacitance_f)?,
    })
}

/// A custom patch: every required key present and positive, a known material and electrode.
fn custom(
    c: &Checker<'_>,
    base: &str,
    p: &RawPatch,
    materials: &[Material],
) -> Result<CustomPatch, ScenarioError> {
    reject(
        c,
        base,
        &[("active_thickness_m", p.active_thickness_m.map(number))],
        CATALOG,
    )?;
    let need = |key: &str, x: Option<f64>| {
        let x = x.ok_or_else(|| c.missing(base, key, None))?;
        c.positive(&format!("{base}.{key}"), x)
    };
    let length_m = need("length_m", p.length_m)?;
    let width_m = need("width_m", p.width_m)?;
    let material = p
        .material
        .clone()
        .ok_or_else(|| c.missing(base, "material", None))?;
    if !materials.iter().any(|m| m.name == material) {
        return Err(c.invalid(
            &format!("{base}.material"),
            string(&material),
            Problem::UnknownMaterial {
                known: materials.iter().map(|m| m.name.clone()).collect(),
            },
        ));
    }
    let thickness_m = need("thickness_m", p.thickness_m)?;
    let electrode_name = p.electrode.as_deref().ok_or_else(|| {
        let words: Vec<String> = ElectrodeTag::words().into_iter().map(string).collect();
        c.missing(base, "electrode", Some(words.join(" or ")))
    })?;
    let electrode = match c.word(&format!("{base}.electrode"), electrode_name)? {
        ElectrodeTag::Interdigitated => {
            reject(
                c,
                base,
                &[("d31_m_per_v", p.d31_m_per_v.map(number))],
                THROUGH_THICKNESS,
            )?;
            PatchElectrode::Interdigitated {
                d33_m_per_v: need("d33_m_per_v", p.d33_m_per_v)?,
                finger_spacing_m: need("finger_spacing_m", p.finger_spacing_m)?,
            }
        }
        ElectrodeTag::ThroughThickness => {
            let idt_only = [
                ("d33_m_per_v", p.d33_m_per_v.map(number)),
                ("finger_spacing_m", p.finger_spacing_m.map(number)),
            ];
            reject(c, base, &idt_only, INTERDIGITATED)?;
            PatchElectrode::ThroughThickness {
                d31_m_per_v: need("d31_m_per_v", p.d31_m_per_v)?,
            }
        }
    };
    Ok(CustomPatch {
        length_m,
        width_m,
        material,
        thickness_m,
        electrode,
        capacitance_f: need("capacitance_f", p.capacitance_f)?,
    })
}

/// `package_thickness_m`: > 0 and at least the active thickness where the scenario gives it.
fn package(
    c: &Checker<'_>,
    base: &str,
    p: &RawPatch,
    kind: &PatchKind,
) -> Result<Option<f64>, ScenarioError> {
    let path = format!("{base}.package_thickness_m");
    let Some(package) = c.positive_opt(&path, p.package_thickness_m)? else {
        return Ok(None);
    };
    let active = match kind {
        PatchKind::Catalog { overrides, .. } => {
            overrides.active_thickness_m.map(|t| ("active_thickness_m", t))
        }
        PatchKind::Custom(custom) => Some(("thickness_m", custom.thickness_m)),
    };
    match active {
        Some((key, t)) if package < t => Err(c.invalid(
            &path,
            number(package),
            Problem::NotInOrder {
                relation: "at least",
                other_key: format!("{base}.{key}"),
                other: number(t),
            },
        )),
        _ => Ok(Some(package)),
    }
}

/// The voltage window [min, max], finite with min < max.
fn window(c: &Checker<'_>, base: &str, p: &RawPatch) -> Result<[f64; 2], ScenarioError> {
    let min_path = format!("{base}.min_voltage_v");
    let max_path = format!("{base}.max_voltage_v");
    let min = c.finite(&min_path, p.min_voltage_v.unwrap_or(Patch::DEFAULT_MIN_VOLTAGE_V))?;
    let max = c.finite(&max_path, p.max_voltage_v.unwrap_or(Patch::DEFAULT_MAX_VOLTAGE_V))?;
    if min < max {
        Ok([min, max])
    } else {
        Err(c.invalid(
            &min_path,
            number(min),
            Problem::NotInOrder {
                relation: "less than",
                other_key: max_path,
                other: number(max),
            },
        ))
    }
}

/// An error at the first of `keys` that is written, each only allowed with `condition`.
fn reject(
    c: &Checker<'_>,
    base: &str,
    keys: &[(&str, Option<String>)],
    condition: &'static str,
) -> Result<(), ScenarioError> {
    match keys.iter().find_map(|(k, v)| v.as_ref().map(|v| (k, v))) {
        Some((key, value)) => Err(c.invalid(
            &format!("{base}.{key}"),
            value.clone(),
            Problem::OnlyWith { condition },
        )),
        None => Ok(()),
    }
}
