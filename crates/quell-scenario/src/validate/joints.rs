//! `[[joints]]`: unique names, a known kind with only its keys, as many panels and points as the
//! kind joins (two different panels for hinge and rigid, one for spherical), each point inside
//! its panel, the two points of a joint coinciding in space, a non-negative mass, spring and
//! damper, and a unit hinge axis.

use super::attachments::{panel, point};
use super::panels::unit;
use super::{Checker, written};
use crate::JOINT_TOLERANCE_M;
use crate::error::{Problem, ScenarioError, number, numbers, string};
use crate::model::{Joint, JointKind, JointPoint, Panel};
use crate::raw::{JointTag, RawJoint};

pub(super) fn joints(
    c: &Checker<'_>,
    raw: Vec<RawJoint>,
    panels: &[Panel],
) -> Result<Vec<Joint>, ScenarioError> {
    let mut out: Vec<Joint> = Vec::with_capacity(raw.len());
    for (i, j) in raw.into_iter().enumerate() {
        let base = format!("joints[{i}]");
        c.item_name("joints", i, &j.name, out.iter().map(|j| j.name.as_str()))?;
        out.push(joint(c, &base, j, panels)?);
    }
    Ok(out)
}

fn joint(c: &Checker<'_>, base: &str, j: RawJoint, panels: &[Panel]) -> Result<Joint, ScenarioError> {
    let path = |key: &str| format!("{base}.{key}");
    let kind = c.tag::<JointTag>(base, &j.kind, present(&j))?;
    let points = points(c, base, kind, &j, panels)?;
    let non_negative = |key: &str, x: Option<f64>| c.non_negative(&path(key), x.unwrap_or(0.0));
    let joint_kind = match kind {
        JointTag::Hinge => {
            let first = panels
                .iter()
                .find(|p| p.name == points[0].panel)
                .expect("joint panels were resolved");
            JointKind::Hinge {
                axis: unit(c, &path("axis"), j.axis.unwrap_or(first.y_axis))?,
                stiffness_n_m_per_rad: non_negative("stiffness_n_m_per_rad", j.stiffness_n_m_per_rad)?,
                damping_n_m_s_per_rad: non_negative("damping_n_m_s_per_rad", j.damping_n_m_s_per_rad)?,
            }
        }
        JointTag::Rigid => JointKind::Rigid,
        JointTag::Spherical => JointKind::Spherical,
    };
    Ok(Joint {
        name: j.name,
        kind: joint_kind,
        points,
        mass_kg: non_negative("mass_kg", j.mass_kg)?,
    })
}

/// The joined points: the right number of panels and points, each point inside its panel, two
/// different panels whose points coincide in space.
fn points(
    c: &Checker<'_>,
    base: &str,
    kind: JointTag,
    j: &RawJoint,
    panels: &[Panel],
) -> Result<Vec<JointPoint>, ScenarioError> {
    let (expected, what) = match kind {
        JointTag::Spherical => (1, "panel for a spherical joint (to the ground)"),
        JointTag::Hinge | JointTag::Rigid => (2, "panels for a hinge or rigid joint"),
    };
    let count = |key: &str, found: usize, value: String, what: &'static str| {
        if found == expected {
            Ok(())
        } else {
            Err(c.invalid(
                &format!("{base}.{key}"),
                value,
                Problem::WrongCount {
                    expected,
                    found,
                    what,
                },
            ))
        }
    };
    count("panels", j.panels.len(), strings(&j.panels), what)?;
    let at_value = format!(
        "[{}]",
        j.at_m.iter().map(|p| numbers(p)).collect::<Vec<_>>().join(", ")
    );
    count("at_m", j.at_m.len(), at_value, "points, one per panel")?;
    let mut out = Vec::with_capacity(expected);
    for (k, (name, at)) in j.panels.iter().zip(&j.at_m).enumerate() {
        let on = panel(c, &format!("{base}.panels[{k}]"), name, panels)?;
        let at_m = point(c, &format!("{base}.at_m[{k}]"), *at, on)?;
        out.push((on, at_m));
    }
    if let [(a, at_a), (b, at_b)] = out[..] {
        if a.name == b.name {
            return Err(c.invalid(
                &format!("{base}.panels[1]"),
                string(&b.name),
                Problem::SamePanel {
                    panel: b.name.clone(),
                },
            ));
        }
        let distance_m = distance(position(a, at_a), position(b, at_b));
        if distance_m > JOINT_TOLERANCE_M {
            return Err(c.invalid(
                &format!("{base}.at_m[1]"),
                numbers(&at_b),
                Problem::PointsApart { distance_m },
            ));
        }
    }
    Ok(out
        .into_iter()
        .map(|(p, at_m)| JointPoint {
            panel: p.name.clone(),
            at_m,
        })
        .collect())
}

/// The point of `panel` at panel coordinates `at` in space \[m\].
fn position(panel: &Panel, at: [f64; 2]) -> [f64; 3] {
    std::array::from_fn(|i| panel.origin_m[i] + at[0] * panel.x_axis[i] + at[1] * panel.y_axis[i])
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter()
        .zip(&b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// A list of names as TOML writes it.
fn strings(names: &[String]) -> String {
    let items: Vec<String> = names.iter().map(|n| string(n)).collect();
    format!("[{}]", items.join(", "))
}

/// The optional keys written in a joint, with their values as TOML.
fn present(j: &RawJoint) -> Vec<(&'static str, String)> {
    written([
        ("mass_kg", j.mass_kg.map(number)),
        ("stiffness_n_m_per_rad", j.stiffness_n_m_per_rad.map(number)),
        ("damping_n_m_s_per_rad", j.damping_n_m_s_per_rad.map(number)),
        ("axis", j.axis.map(|v| numbers(&v))),
    ])
}
