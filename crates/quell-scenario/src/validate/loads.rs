//! `[[loads]]`: each load may only carry the keys of its `kind`; mechanical loads name a panel
//! (and a point inside it, or an edge), voltage loads a patch that is not a sensor and a voltage
//! that stays inside the patch's window at every value of the load's time function; labels are
//! unique across all loads.

use super::attachments::{panel, point};
use super::time;
use super::{Checker, written};
use crate::error::{Problem, ScenarioError, number, numbers, string};
use crate::model::{Load, LoadKind, Panel, Patch, Role, VoltageLoad};
use crate::raw::{LoadTag, RawLoad};

/// The validated loads, mechanical and electrical, each in file order.
#[derive(Default)]
pub(super) struct Loads {
    pub mechanical: Vec<Load>,
    pub voltage: Vec<VoltageLoad>,
}

/// What one `[[loads]]` item is, before its time function is attached.
enum Parsed<'p> {
    Mechanical(LoadKind),
    Voltage { patch: &'p Patch, volts: f64 },
}

pub(super) fn loads(
    c: &Checker<'_>,
    raw: Vec<RawLoad>,
    panels: &[Panel],
    patches: &[Patch],
) -> Result<Loads, ScenarioError> {
    let mut out = Loads::default();
    // (index in the file, label) of every labelled load so far.
    let mut labels: Vec<(usize, String)> = Vec::new();
    for (i, l) in raw.into_iter().enumerate() {
        let base = format!("loads[{i}]");
        if let Some(label) = &l.label {
            let path = format!("{base}.label");
            c.name(&path, label)?;
            let earlier = labels.iter().map(|(_, l)| l.as_str());
            c.unique(&path, label, earlier, |j| format!("loads[{}].label", labels[j].0))?;
            labels.push((i, label.clone()));
        }
        let parsed = load_kind(c, &base, &l, panels, patches)?;
        let time = match l.time {
            Some(t) => time::function(c, &format!("{base}.time"), t)?,
            None => Default::default(),
        };
        match parsed {
            Parsed::Mechanical(kind) => out.mechanical.push(Load {
                label: l.label,
                kind,
                time,
            }),
            Parsed::Voltage { patch, volts } => {
                let load = VoltageLoad {
                    label: l.label,
                    patch: patch.name.clone(),
                    volts,
                    time,
                };
                in_window(c, &format!("{base}.volts"), &load, patch)?;
                out.voltage.push(load);
            }
        }
    }
    Ok(out)
}

fn load_kind<'p>(
    c: &Checker<'_>,
    base: &str,
    l: &RawLoad,
    panels: &[Panel],
    patches: &'p [Patch],
) -> Result<Parsed<'p>, ScenarioError> {
    let kind = c.tag::<LoadTag>(base, &l.kind, present(l))?;
    let need = |key: &str| c.missing(base, key, None);
    let path = |key: &str| format!("{base}.{key}");
    let on = |name: &Option<String>| -> Result<(String, &Panel), ScenarioError> {
        let name = name.clone().ok_or_else(|| need("panel"))?;
        let p = panel(c, &path("panel"), &name, panels)?;
        Ok((name, p))
    };
    let edge_of = |e: &Option<String>| c.word(&path("edge"), e.as_deref().ok_or_else(|| need("edge"))?);
    let force = || c.finite_all(&path("force_n"), l.force_n.ok_or_else(|| need("force_n"))?);
    Ok(Parsed::Mechanical(match kind {
        LoadTag::PointForce => {
            let (panel, p) = on(&l.panel)?;
            let at_m = point(c, &path("at_m"), l.at_m.ok_or_else(|| need("at_m"))?, p)?;
            LoadKind::PointForce {
                panel,
                at_m,
                force_n: force()?,
            }
        }
        LoadTag::EdgeForce => LoadKind::EdgeForce {
            panel: on(&l.panel)?.0,
            edge: edge_of(&l.edge)?,
            force_n: force()?,
        },
        LoadTag::EdgeMoment => LoadKind::EdgeMoment {
            panel: on(&l.panel)?.0,
            edge: edge_of(&l.edge)?,
            moment_n_m: c.finite(
                &path("moment_n_m"),
                l.moment_n_m.ok_or_else(|| need("moment_n_m"))?,
            )?,
        },
        LoadTag::Gravity => LoadKind::Gravity {
            acceleration_m_s2: c.finite_all(
                &path("acceleration_m_s2"),
                l.acceleration_m_s2.ok_or_else(|| need("acceleration_m_s2"))?,
            )?,
        },
        LoadTag::Voltage => return voltage(c, base, l, patches),
    }))
}

/// A voltage load's patch (existing, not a sensor) and finite voltage.
fn voltage<'p>(
    c: &Checker<'_>,
    base: &str,
    l: &RawLoad,
    patches: &'p [Patch],
) -> Result<Parsed<'p>, ScenarioError> {
    let patch_path = format!("{base}.patch");
    let name = l.patch.clone().ok_or_else(|| c.missing(base, "patch", None))?;
    let p = patches.iter().find(|p| p.name == name).ok_or_else(|| {
        c.invalid(
            &patch_path,
            string(&name),
            Problem::UnknownPatch {
                known: patches.iter().map(|p| p.name.clone()).collect(),
            },
        )
    })?;
    if p.role == Role::Sensor {
        return Err(c.invalid(
            &patch_path,
            string(&name),
            Problem::SensorDriven { patch: name.clone() },
        ));
    }
    let volts = c.finite(
        &format!("{base}.volts"),
        l.volts.ok_or_else(|| c.missing(base, "volts", None))?,
    )?;
    Ok(Parsed::Voltage { patch: p, volts })
}

/// `Ok` if `volts` times every value of the load's time function lies in the patch's window.
fn in_window(c: &Checker<'_>, path: &str, load: &VoltageLoad, patch: &Patch) -> Result<(), ScenarioError> {
    let window_v = [patch.min_voltage_v, patch.max_voltage_v];
    let [low, high] = load.time.bounds();
    match [load.volts * low, load.volts * high]
        .into_iter()
        .find(|v| !(window_v[0]..=window_v[1]).contains(v))
    {
        Some(reached_v) => Err(c.invalid(
            path,
            number(load.volts),
            Problem::OutsideVoltageWindow {
                patch: patch.name.clone(),
                reached_v,
                window_v,
            },
        )),
        None => Ok(()),
    }
}

/// The optional keys written in a load, with their values as TOML.
fn present(l: &RawLoad) -> Vec<(&'static str, String)> {
    written([
        ("panel", l.panel.as_deref().map(string)),
        ("at_m", l.at_m.map(|v| numbers(&v))),
        ("edge", l.edge.as_deref().map(string)),
        ("force_n", l.force_n.map(|v| numbers(&v))),
        ("moment_n_m", l.moment_n_m.map(number)),
        ("acceleration_m_s2", l.acceleration_m_s2.map(|v| numbers(&v))),
        ("patch", l.patch.as_deref().map(string)),
        ("volts", l.volts.map(number)),
    ])
}
