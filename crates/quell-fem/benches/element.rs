//! Element kernels and global assembly of the single board (8 × 6).

use criterion::{Criterion, criterion_group, criterion_main};
use quell_dynamics::{MatrixWeights, StaticSystem};
use quell_fem::Model;
use quell_fem::batch;
use quell_fem::element::{self, ELEMENT_DOF, TangentScratch};
use quell_fem::laminate::{Elasticity, Material};
use quell_fem::spec::{Edge, ModelSpec, PanelSpec, SupportKind, SupportSpec};
use std::hint::black_box;

fn single_board() -> Model {
    let spec = ModelSpec {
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
    };
    Model::build(&spec).expect("valid model")
}

fn deformed(model: &Model) -> Vec<f64> {
    model
        .reference_coordinates()
        .iter()
        .enumerate()
        .map(|(k, v)| v + 1e-3 * ((k as f64) * 0.37).sin())
        .collect()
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
