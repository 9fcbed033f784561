//! What attaches to panels: `[[supports]]` and `[[probes]]`, and the reference checks every
//! attachment shares (a panel that exists, a point inside it, a known edge). Each edge and kind
//! must be a known spelling.

use super::Checker;
use crate::POINT_TOLERANCE_M;
use crate::error::{Problem, ScenarioError, numbers, string};
use crate::model::{Panel, Probe, Support, SupportKind};
use crate::raw::{RawProbe, RawSupport};

pub(super) fn supports(
    c: &Checker<'_>,
    raw: Vec<RawSupport>,
    panels: &[Panel],
) -> Result<Vec<Support>, ScenarioError> {
    raw.into_iter()
        .enumerate()
        .map(|(i, s)| {
            let base = format!("supports[{i}]");
            panel(c, &format!("{base}.panel"), &s.panel, panels)?;
            let edge = c.word(&format!("{base}.edge"), &s.edge)?;
            let kind: SupportKind = c.word(&format!("{base}.kind"), &s.kind)?;
            Ok(Support {
                panel: s.panel,
                edge,
                kind,
            })
        })
        .collect()
}

pub(super) fn probes(
    c: &Checker<'_>,
    raw: Vec<RawProbe>,
    panels: &[Panel],
) -> Result<Vec<Probe>, ScenarioError> {
    let mut out: Vec<Probe> = Vec::with_capacity(raw.len());
    for (i, p) in raw.into_iter().enumerate() {
        let base = format!("probes[{i}]");
        c.item_name("probes", i, &p.name, out.iter().map(|p| p.name.as_str()))?;
        let on = panel(c, &format!("{base}.panel"), &p.panel, panels)?;
        let at_m = point(c, &format!("{base}.at_m"), p.at_m, on)?;
        out.push(Probe {
            name: p.name,
            panel: p.panel,
            at_m,
        });
    }
    Ok(out)
}

/// The panel named `name`, referenced at `path`.
pub(super) fn panel<'p>(
    c: &Checker<'_>,
    path: &str,
    name: &str,
    panels: &'p [Panel],
) -> Result<&'p Panel, ScenarioError> {
    panels.iter().find(|p| p.name == name).ok_or_else(|| {
        c.invalid(
            path,
            string(name),
            Problem::UnknownPanel {
                known: panels.iter().map(|p| p.name.clone()).collect(),
            },
        )
    })
}

/// `at` if finite and inside `panel` within [`POINT_TOLERANCE_M`].
pub(super) fn point(
    c: &Checker<'_>,
    path: &str,
    at: [f64; 2],
    panel: &Panel,
) -> Result<[f64; 2], ScenarioError> {
    let at = c.finite_all(path, at)?;
    let within = |x: f64, max: f64| (-POINT_TOLERANCE_M..=max + POINT_TOLERANCE_M).contains(&x);
    if within(at[0], panel.length_m) && within(at[1], panel.width_m) {
        Ok(at)
    } else {
        Err(c.invalid(
            path,
            numbers(&at),
            Problem::OutsidePanel {
                panel: panel.name.clone(),
                length_m: panel.length_m,
                width_m: panel.width_m,
            },
        ))
    }
}
