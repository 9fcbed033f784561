//! Element kernels and global assembly of the single board (8 × 6).

mod common;

use common::{board_spec, deformed};
use criterion::{Criterion, criterion_group, criterion_main};
use quell_dynamics::{MatrixWeights, StaticSystem};
use quell_fem::Model;
use quell_fem::batch;
use quell_fem::element::{self, ELEMENT_DOF, TangentScratch};
use std::hint::black_box;

fn single_board() -> Model {
    Model::build(&board_spec()).expect("valid model")
}

fn benches(c: &mut Criterion) {
    let model = single_board();
    let mesh = model.mesh();
    let el = &mesh.elements[9];
    let full = model.full_coordinates(&deformed(&model));
    let q_e: [f64; ELEMENT_DOF] = std::array::from_fn(|k| full[12 * el.nodes[k / 12] + k % 12]);
    let mut f = [0.0; ELEMENT_DOF];
    let mut k = Box::new([0.0; ELEMENT_DOF * ELEMENT_DOF]);
    let mut scratch = Box::<TangentScratch>::default();
    c.bench_function("element_force", |b| {
        b.iter(|| {
            element::internal_force(
                black_box(&el.points),
                &mesh.sections,
                black_box(&q_e),
                &[],
                &mut f,
            )
        })
    });
    c.bench_function("element_force_batched", |b| {
        b.iter(|| {
            batch::internal_force(
                black_box(&el.rule),
                &mesh.sections,
                black_box(&q_e),
                None,
                &[],
                &mut f,
            )
        })
    });
    let v_e: [f64; ELEMENT_DOF] = std::array::from_fn(|k| 1e-2 * (k as f64 * 0.71).cos());
    c.bench_function("element_force_and_kelvin_voigt_batched", |b| {
        b.iter(|| {
            batch::internal_force(
                black_box(&el.rule),
                &mesh.sections,
                black_box(&q_e),
                Some((black_box(&v_e), 1e-3)),
                &[],
                &mut f,
            )
        })
    });
    c.bench_function("element_tangent", |b| {
        b.iter(|| {
            element::tangent(
                black_box(&el.points),
                &mesh.sections,
                black_box(&q_e),
                &[],
                &mut f,
                &mut k,
                &mut scratch,
            )
        })
    });
    let q = deformed(&model);
    let mut r = vec![0.0; model.free_dof()];
    c.bench_function("single_board_force_and_tangent_assembly", |b| {
        b.iter(|| {
            model.internal_force(black_box(&q), &mut r);
            black_box(model.weighted_tangent(&q, 1.0, MatrixWeights::STIFFNESS))
        })
    });
    c.bench_function("single_board_static_residual", |b| {
        b.iter(|| model.static_residual(black_box(&q), 1.0, &mut r))
    });
}

criterion_group! { name = element_benches; config = Criterion::default().sample_size(30); targets = benches }
criterion_main!(element_benches);
