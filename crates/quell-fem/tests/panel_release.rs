//! Issue 12's 16 × 8 panel (660 × 480 × 1 mm, E = 64.64 GPa, ν = 0.3, ρ = 1865 kg/m³, clamped
//! along the 480 mm edge) released from a small static tip deflection, integrated with the
//! defaults of `quell simulate` (generalized-α, ρ∞ = 0.9, h = 1 ms) for 4 s: the first
//! frequency read off the time history.

mod common;

use common::*;
use quell_dynamics::{
    DynamicState, GeneralizedAlpha, IntegratorConfig, MechanicalSystem, ModalConfig, StaticConfig,
    StaticSystem, modal_analysis, solve_static, sparse,
};
use quell_fem::Model;
use quell_fem::model::Drive;
use quell_fem::spec::LoadSpec;

/// Times of upward zero crossings of a sampled signal (linear interpolation).
fn crossings(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len())
        .filter(|&k| y[k - 1] < 0.0 && y[k] >= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * (-y[k - 1]) / (y[k] - y[k - 1]))
        .collect()
}

/// Reference: issue 12's exact first frequency of this plate, 2.2505 Hz. The tip force of
/// 0.01 N deflects the tip by 0.36 mm (0.05 % of the length), where the frequency is the linear
/// one. The history is read through the mode-1 coordinate η₁(t) = φ₁ᵀM(q(t) − q_ref), φ₁ the
/// shape of the modal analysis (only the shape: M-orthogonality keeps the other modes out of
/// η₁, whose upward zero crossings then give the period); the frequency itself comes only from
/// the time history. Generalized-α's period error at ωh = 0.014 is ≈ 2e-5.
#[test]
fn panel_16x8_release_first_frequency_is_exact_to_five_hundredths_of_a_percent() {
    let spec = with_load(
        cantilever(isotropic(64.64e9, 0.3, 1865.0), panel(0.66, 0.48, 0.001, [16, 8])),
        LoadSpec::PointForce {
            panel: 0,
            at_m: [0.66, 0.24],
            force_n: [0.0, 0.0, -0.01],
        },
    );
    let model = Model::build(&spec).unwrap();
    let q_ref = model.reference_coordinates();
    let config = StaticConfig {
        load_steps: 1,
        ..Default::default()
    };
    let stat = solve_static(&model, &q_ref, &config).unwrap();
    let modes = modal_analysis(
        &model.static_tangent(&q_ref, 0.0),
        model.mass_matrix(),
        None,
        &ModalConfig {
            mode_count: 1,
            ..Default::default()
        },
    )
    .unwrap();
    let m_phi = sparse::mul(model.mass_matrix(), &modes.modes[0].shape);
    let eta = |q: &[f64]| -> f64 {
        q.iter()
            .zip(&q_ref)
            .zip(&m_phi)
            .map(|((a, b), m)| (a - b) * m)
            .sum()
    };
    let drive = Drive {
        load_gain: 0.0,
        ..Drive::new(&model)
    };
    let n = model.free_dof();
    let mut state = DynamicState::consistent(&drive, &stat.q, &vec![0.0; n], 0.0).unwrap();
    let mut integrator = GeneralizedAlpha::new(IntegratorConfig {
        rho_inf: 0.9,
        step_s: 1e-3,
        max_step_halvings: 3,
        ..Default::default()
    })
    .unwrap();
    let (mut t, mut y) = (vec![0.0], vec![eta(&state.q)]);
    for _ in 0..4000 {
        integrator.step(&drive, &mut state).unwrap();
        t.push(state.time_s);
        y.push(eta(&state.q));
    }
    let c = crossings(&t, &y);
    assert!(c.len() >= 8, "{} crossings", c.len());
    let f1 = (c.len() - 1) as f64 / (c[c.len() - 1] - c[0]);
    println!(
        "f1 from the release {f1:.6} Hz ({} periods), modal {:.6} Hz",
        c.len() - 1,
        modes.modes[0].frequency_hz
    );
    assert!((f1 / 2.2505 - 1.0).abs() < 5e-4, "f1 = {f1} Hz");
}
