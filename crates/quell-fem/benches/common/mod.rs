//! The single board (660 × 480 mm, 8 × 6 elements, clamped at x = 0) and a deformed state of
//! it, shared by the element and piezo benches.

use quell_fem::Model;
use quell_fem::laminate::{Elasticity, Material};
use quell_fem::spec::{Edge, ModelSpec, PanelSpec, SupportKind, SupportSpec};

/// The single board's spec, without patches.
pub fn board_spec() -> ModelSpec {
    ModelSpec {
        materials: vec![Material {
            name: "panel".into(),
            elasticity: Elasticity::Isotropic {
                youngs_modulus_pa: 64.64e9,
                poisson_ratio: 0.3,
            },
            density_kg_m3: 1865.0,
        }],
        panels: vec![PanelSpec {
            name: "board".into(),
            length_m: 0.66,
            width_m: 0.48,
            thickness_m: 0.00108,
            material: 0,
            elements: [8, 6],
            origin_m: [0.0; 3],
            x_axis: [1.0, 0.0, 0.0],
            y_axis: [0.0, 1.0, 0.0],
        }],
        supports: vec![SupportSpec {
            panel: 0,
            edge: Edge::XMin,
            kind: SupportKind::Clamped,
        }],
        ..Default::default()
    }
}

/// The reference coordinates plus a smooth 1 mm-scale perturbation \[m\].
pub fn deformed(model: &Model) -> Vec<f64> {
    model
        .reference_coordinates()
        .iter()
        .enumerate()
        .map(|(k, v)| v + 1e-3 * ((k as f64) * 0.37).sin())
        .collect()
}
