//! Reproducibility across thread counts: the same simulation of a hinged pair of damped boards
//! (constrained iteration matrix, parallel element loops, sparse factorizations) inside a
//! 1-thread and a 2-thread rayon pool gives the same bits.

mod common;

use common::*;
use quell_dynamics::{DynamicState, GeneralizedAlpha, IntegratorConfig, StaticConfig, solve_static};
use quell_fem::Model;
use quell_fem::model::Drive;
use quell_fem::spec::{
    JointKind, JointSpec, LoadSpec, ModelSpec, PanelPoint, PanelSpec, PointMassSpec, RayleighCoefficients,
};

/// Two 660 × 480 boards, 8 × 6 each, on two hinges (4.525 N·m/rad, 30 g), Rayleigh damped, with
/// a tip load that the release removes.
fn hinged_pair() -> ModelSpec {
    let board = |k: usize| PanelSpec {
        name: format!("board-{}", k + 1),
        origin_m: [0.66 * k as f64, 0.0, 0.0],
        ..panel(0.66, 0.48, 0.0011763, [8, 6])
    };
    let mut spec = cantilever(isotropic(64.64e9, 0.3, 1865.0), board(0));
    spec.panels.push(board(1));
    for y in [0.06, 0.42] {
        let a = PanelPoint {
            panel: 0,
            at_m: [0.66, y],
        };
        spec.joints.push(JointSpec {
            name: format!("hinge-{y}"),
            kind: JointKind::Hinge {
                stiffness_n_m_per_rad: 4.525,
                damping_n_m_s_per_rad: 0.01,
                axis: [0.0, 1.0, 0.0],
            },
            a,
            b: Some(PanelPoint {
                panel: 1,
                at_m: [0.0, y],
            }),
        });
        spec.point_masses.push(PointMassSpec { at: a, mass_kg: 0.03 });
    }
    spec.damping = Some(RayleighCoefficients::new(0.1, 1e-4));
    with_load(
        spec,
        LoadSpec::PointForce {
            panel: 1,
            at_m: [0.66, 0.24],
            force_n: [0.0, 0.0, -0.05],
        },
    )
}

/// The positions after a release and 100 steps, run inside a pool of `threads` threads.
fn run(threads: usize) -> Vec<f64> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let model = Model::build(&hinged_pair()).unwrap();
        let config = StaticConfig {
            load_steps: 2,
            ..Default::default()
        };
        let stat = solve_static(&model, &model.reference_coordinates(), &config).unwrap();
        let drive = Drive {
            load_gain: 0.0,
            ..Drive::new(&model)
        };
        let n = model.free_dof();
        let mut state = DynamicState::consistent(&drive, &stat.q, &vec![0.0; n], 0.0).unwrap();
        let config = IntegratorConfig {
            max_step_halvings: 3,
            ..Default::default()
        };
        let mut integrator = GeneralizedAlpha::new(config).unwrap();
        for _ in 0..100 {
            integrator.step(&drive, &mut state).unwrap();
        }
        state.q
    })
}

/// Reference: the 1-thread run itself; every coordinate must have the same bits.
#[test]
fn one_and_two_threads_give_identical_bits() {
    let one = run(1);
    let two = run(2);
    let differing = one
        .iter()
        .zip(&two)
        .filter(|(a, b)| a.to_bits() != b.to_bits())
        .count();
    assert_eq!(differing, 0, "{differing} of {} coordinates differ", one.len());
    assert!(one.iter().any(|v| v.abs() > 0.0));
}
