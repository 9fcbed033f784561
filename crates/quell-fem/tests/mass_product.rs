//! The model's fast mass product against its assembled sparse M.

mod common;

use common::{cantilever, isotropic, panel};
use quell_dynamics::MechanicalSystem;
use quell_fem::Model;
use quell_fem::spec::{PanelPoint, PointMassSpec};

/// Reference: y = α M x + y₀ with the assembled matrix, and ½ vᵀ M v for the kinetic energy,
/// on a clamped 3 × 2 panel with a point mass between nodes.
#[test]
fn mass_product_and_kinetic_energy_equal_the_assembled_matrix() {
    let mut spec = cantilever(isotropic(70e9, 0.3, 2700.0), panel(0.3, 0.2, 0.001, [3, 2]));
    spec.point_masses.push(PointMassSpec {
        at: PanelPoint {
            panel: 0,
            at_m: [0.23, 0.07],
        },
        mass_kg: 0.05,
    });
    let model = Model::build(&spec).expect("valid model");
    let n = model.free_dof();
    let x: Vec<f64> = (0..n).map(|k| (k as f64 * 0.37).sin()).collect();
    let (mut fast, mut reference) = (vec![1.0; n], vec![1.0; n]);
    model.mass_mul_add(&x, -2.5, &mut fast);
    quell_dynamics::sparse::mul_add(model.mass_matrix(), &x, -2.5, &mut reference);
    let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in fast.iter().zip(&reference) {
        assert!((a - b).abs() <= 1e-14 * scale, "{a} vs {b}");
    }
    let mut mx = vec![0.0; n];
    quell_dynamics::sparse::mul_add(model.mass_matrix(), &x, 1.0, &mut mx);
    let expected = 0.5 * x.iter().zip(&mx).map(|(a, b)| a * b).sum::<f64>();
    assert!((model.kinetic_energy(&x) / expected - 1.0).abs() < 1e-13);
}
