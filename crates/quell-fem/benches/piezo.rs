//! Cost of piezo patches in the element kernels of the single board (660 × 480 mm, 8 × 6
//! elements): the element force of an element without and with a patch's overlay points, and
//! the board's internal force with the paper's two M5628-P1 root actuators and an M4312-P1.

mod common;

use common::{board_spec, deformed};
use criterion::{Criterion, criterion_group, criterion_main};
use quell_dynamics::MatrixWeights;
use quell_fem::Model;
use quell_fem::element::{self, ELEMENT_DOF, TangentScratch};
use quell_fem::piezo::{PatchKind, PatchSpec, Role, Side, add_patches};
use std::hint::black_box;

fn patch(name: &str, kind: &str, center_m: [f64; 2], angle_deg: f64) -> PatchSpec {
    PatchSpec {
        name: name.into(),
        kind: PatchKind::Catalog(kind.into()),
        role: Role::Actuator,
        panel: 0,
        side: Side::Top,
        center_m,
        angle_deg,
        bond: None,
    }
}

/// The board with two root actuators (one straddling an element edge) and a rotated exciter.
fn patched_board() -> Model {
    let mut spec = board_spec();
    add_patches(
        &mut spec,
        &[
            patch("root left", "M5628-P1", [0.04, 0.12], 0.0),
            patch("root right", "M5628-P1", [0.04, 0.36], 0.0),
            patch("exciter", "M4312-P1", [0.3, 0.24], 30.0),
        ],
    )
    .expect("valid patches");
    Model::build(&spec).expect("valid model")
}

fn element_kernels(c: &mut Criterion, name: &str, model: &Model, e: usize) {
    let mesh = model.mesh();
    let el = &mesh.elements[e];
    let full = model.full_coordinates(&deformed(model));
    let q_e: [f64; ELEMENT_DOF] = std::array::from_fn(|k| full[12 * el.nodes[k / 12] + k % 12]);
    let volts = vec![300.0; model.channel_count()];
    let mut f = [0.0; ELEMENT_DOF];
    let mut k = Box::new([0.0; ELEMENT_DOF * ELEMENT_DOF]);
    let mut scratch = Box::<TangentScratch>::default();
    let points = el.points.len();
    c.bench_function(&format!("element_force_{name} ({points} points)"), |b| {
        b.iter(|| {
            element::internal_force(
                black_box(&el.points),
                &mesh.sections,
                black_box(&q_e),
                &volts,
                &mut f,
            )
        })
    });
    c.bench_function(&format!("element_tangent_{name} ({points} points)"), |b| {
        b.iter(|| {
            element::tangent(
                black_box(&el.points),
                &mesh.sections,
                black_box(&q_e),
                &volts,
                &mut f,
                &mut k,
                &mut scratch,
            )
        })
    });
}

fn benches(c: &mut Criterion) {
    let plain = Model::build(&board_spec()).expect("valid model");
    let patched = patched_board();
    // The element holding the whole first root patch (16 extra points), and the element with the
    // most points (a clipped piece of the rotated exciter, 25 per fan triangle).
    let aligned = patched.mesh().panels[0].locate(0.04, 0.12).0;
    let most = (0..patched.mesh().elements.len())
        .max_by_key(|&e| patched.mesh().elements[e].points.len())
        .expect("elements");
    element_kernels(c, "plain", &plain, aligned);
    element_kernels(c, "with_patch", &patched, aligned);
    element_kernels(c, "with_rotated_patch", &patched, most);
    let total = |m: &Model| m.mesh().elements.iter().map(|e| e.points.len()).sum::<usize>();
    for (name, model) in [("plain", &plain), ("patched", &patched)] {
        let q = deformed(model);
        let volts = vec![300.0; model.channel_count()];
        let mut r = vec![0.0; model.free_dof()];
        c.bench_function(
            &format!("board_internal_force_{name} ({} points)", total(model)),
            |b| b.iter(|| model.internal_force_at(black_box(&q), &volts, &mut r)),
        );
        c.bench_function(&format!("board_tangent_{name} ({} points)", total(model)), |b| {
            b.iter(|| black_box(model.weighted_tangent_at(&q, &volts, 1.0, MatrixWeights::STIFFNESS)))
        });
    }
}

criterion_group! { name = piezo_benches; config = Criterion::default().sample_size(30); targets = benches }
criterion_main!(piezo_benches);
