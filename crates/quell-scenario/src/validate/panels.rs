//! `[[panels]]`: positive sizes, a known material, a mesh of 1..=200 elements per side, an
//! orthonormal orientation, unique names.

use super::Checker;
use crate::error::{Problem, ScenarioError, numbers, string};
use crate::model::{Material, Panel};
use crate::raw::RawPanel;
use crate::{AXIS_TOLERANCE, MAX_ELEMENTS_PER_SIDE};

/// Default `origin_m`.
pub(crate) const DEFAULT_ORIGIN_M: [f64; 3] = [0.0, 0.0, 0.0];
/// Default `x_axis`.
pub(crate) const DEFAULT_X_AXIS: [f64; 3] = [1.0, 0.0, 0.0];
/// Default `y_axis`.
pub(crate) const DEFAULT_Y_AXIS: [f64; 3] = [0.0, 1.0, 0.0];

pub(super) fn panels(
    c: &Checker<'_>,
    raw: Vec<RawPanel>,
    materials: &[Material],
) -> Result<Vec<Panel>, ScenarioError> {
    let mut out: Vec<Panel> = Vec::with_capacity(raw.len());
    for (i, p) in raw.into_iter().enumerate() {
        let base = format!("panels[{i}]");
        c.item_name("panels", i, &p.name, out.iter().map(|p| p.name.as_str()))?;
        let panel = panel(c, &base, p, materials)?;
        out.push(panel);
    }
    Ok(out)
}

fn panel(c: &Checker<'_>, base: &str, p: RawPanel, materials: &[Material]) -> Result<Panel, ScenarioError> {
    let length_m = c.positive(&format!("{base}.length_m"), p.length_m)?;
    let width_m = c.positive(&format!("{base}.width_m"), p.width_m)?;
    let thickness_m = c.positive(&format!("{base}.thickness_m"), p.thickness_m)?;
    let material_path = format!("{base}.material");
    if !materials.iter().any(|m| m.name == p.material) {
        return Err(c.invalid(
            &material_path,
            string(&p.material),
            Problem::UnknownMaterial {
                known: materials.iter().map(|m| m.name.clone()).collect(),
            },
        ));
    }
    let elements = elements(c, &format!("{base}.elements"), p.elements)?;
    let origin_m = c.finite_all(
        &format!("{base}.origin_m"),
        p.origin_m.unwrap_or(DEFAULT_ORIGIN_M),
    )?;
    let x_path = format!("{base}.x_axis");
    let y_path = format!("{base}.y_axis");
    let x_axis = unit(c, &x_path, p.x_axis.unwrap_or(DEFAULT_X_AXIS))?;
    let y_axis = unit(c, &y_path, p.y_axis.unwrap_or(DEFAULT_Y_AXIS))?;
    let dot: f64 = x_axis.iter().zip(&y_axis).map(|(a, b)| a * b).sum();
    if dot.abs() > AXIS_TOLERANCE {
        return Err(c.invalid(&y_path, numbers(&y_axis), Problem::NotOrthogonal { dot }));
    }
    Ok(Panel {
        name: p.name,
        length_m,
        width_m,
        thickness_m,
        material: p.material,
        elements,
        origin_m,
        x_axis,
        y_axis,
    })
}

fn elements(c: &Checker<'_>, path: &str, n: [usize; 2]) -> Result<[usize; 2], ScenarioError> {
    let value = format!("[{}, {}]", n[0], n[1]);
    if n.contains(&0) {
        Err(c.invalid(path, value, Problem::Zero))
    } else if n.iter().any(|&k| k > MAX_ELEMENTS_PER_SIDE) {
        Err(c.invalid(
            path,
            value,
            Problem::TooMany {
                max: MAX_ELEMENTS_PER_SIDE,
            },
        ))
    } else {
        Ok(n)
    }
}

/// `v` if finite and of unit length within [`AXIS_TOLERANCE`] (it is not normalised).
pub(super) fn unit(c: &Checker<'_>, path: &str, v: [f64; 3]) -> Result<[f64; 3], ScenarioError> {
    let v = c.finite_all(path, v)?;
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if (norm - 1.0).abs() > AXIS_TOLERANCE {
        return Err(c.invalid(path, numbers(&v), Problem::NotUnit { norm }));
    }
    Ok(v)
}
