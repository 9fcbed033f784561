//! `quell bench [--json]`: in-process timings on embedded scenarios — element kernels, global
//! assembly, modal analysis of the single board and of a 32 × 24 mesh of it. Each figure is the
//! median of repeated runs (wall clock, release build). The criterion benches in
//! `crates/*/benches` measure the same kernels with statistics.

use std::hint::black_box;
use std::time::Instant;

use quell_dynamics::{MatrixWeights, StaticSystem};
use quell_fem::Model;
use quell_fem::batch;
use quell_fem::element::{self, ELEMENT_DOF, TangentScratch};
use quell_study::analysis::solve_modes;
use quell_study::build::build_model;
use quell_study::plant::{Plant, StateSpacePlant};
use quell_study::reduced::{ReducedModelConfig, reduced_model};
use quell_study::simulate::{Simulation, SimulationSettings};
use serde_json::json;

use crate::exit::{Failure, Outcome};

/// Arguments of `quell bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print one JSON document on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Median wall time of `f` over `runs` runs, after one warm-up [s].
fn median_seconds(runs: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

fn single_board(elements: [usize; 2]) -> Result<Model, Failure> {
    let mut scenario = super::scenarios::load("single-board")?;
    scenario.panels[0].elements = elements;
    build_model(&scenario).map(|b| b.model).map_err(Failure::input)
}

fn deformed(model: &Model) -> Vec<f64> {
    model
        .reference_coordinates()
        .iter()
        .enumerate()
        .map(|(k, v)| v + 1e-4 * (k as f64 * 0.37).sin())
        .collect()
}

/// Timings of the embedded single board under the full nonlinear model, best of five runs of
/// 1 s of mode-1 motion (h = 1 ms; the best filters out time stolen by other work on the
/// machine).
struct FullModelTimings {
    /// Simulated seconds per wall second of the generalized-α steps after the first, with the
    /// tip probe read after each (what a closed loop needs).
    stepping_rt: f64,
    /// The first step of a new integrator [s]: tangent assembly, symbolic and numeric
    /// factorization of the iteration matrix, done once per run.
    first_step_s: f64,
    /// Simulated seconds per wall second of `quell simulate`'s whole 1-s loop, first step and
    /// recording (both energies and the sensor voltage at every step) included.
    simulate_rt: f64,
}

fn full_model_timings() -> Result<FullModelTimings, Failure> {
    let scenario = super::scenarios::load("single-board")?;
    let built = build_model(&scenario).map_err(Failure::input)?;
    let settings = SimulationSettings::mode_free_vibration(1.0, 1, 0.005);
    let tip = built
        .model
        .probes()
        .iter()
        .position(|p| p.name == "tip")
        .unwrap_or(0);
    let (mut first_s, mut stepping_s, mut simulate_s) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let mut sim = Simulation::new(&built.model, &built.patches, &settings).map_err(Failure::numerical)?;
        let start = Instant::now();
        sim.step().map_err(Failure::numerical)?;
        first_s = first_s.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        for _ in 1..sim.step_count() {
            sim.step().map_err(Failure::numerical)?;
            black_box(built.model.probe_displacement(&sim.state().q, tip));
        }
        stepping_s = stepping_s.min(start.elapsed().as_secs_f64());
        let sim = Simulation::new(&built.model, &built.patches, &settings).map_err(Failure::numerical)?;
        let start = Instant::now();
        black_box(sim.run(&|_| {}).map_err(Failure::numerical)?);
        simulate_s = simulate_s.min(start.elapsed().as_secs_f64());
    }
    let steps = (settings.duration_s / settings.dt_s).round();
    Ok(FullModelTimings {
        stepping_rt: (steps - 1.0) * settings.dt_s / stepping_s,
        first_step_s: first_s,
        simulate_rt: settings.duration_s / simulate_s,
    })
}

/// Simulated seconds per wall second of the 10-mode reduced model of the single board, stepped
/// at 1 kHz for 100 s.
fn reduced_model_realtime_factor() -> Result<f64, Failure> {
    let scenario = super::scenarios::load("single-board")?;
    let built = build_model(&scenario).map_err(Failure::input)?;
    let reduced = reduced_model(&built, &ReducedModelConfig::default()).map_err(Failure::numerical)?;
    let (ss, channels) = reduced.plant_model("tip").map_err(Failure::numerical)?;
    let mut plant = StateSpacePlant::new(&ss, channels, 1e-3, None).map_err(Failure::numerical)?;
    let inputs = vec![1.0; ss.n_inputs()];
    let mut outputs = vec![0.0; ss.n_outputs()];
    let steps = 100_000;
    let start = Instant::now();
    for _ in 0..steps {
        plant
            .step(black_box(&inputs), &mut outputs)
            .map_err(Failure::numerical)?;
    }
    Ok(steps as f64 * 1e-3 / start.elapsed().as_secs_f64())
}

/// Runs `quell bench`.
pub fn run(args: Args) -> Outcome {
    let board = single_board([8, 6])?;
    let q = deformed(&board);
    let full = board.full_coordinates(&q);
    let mesh = board.mesh();
    let el = &mesh.elements[9];
    let q_e: [f64; ELEMENT_DOF] = std::array::from_fn(|k| full[12 * el.nodes[k / 12] + k % 12]);
    let mut f_e = [0.0; ELEMENT_DOF];
    let mut k_e = Box::new([0.0; ELEMENT_DOF * ELEMENT_DOF]);
    let mut scratch = Box::<TangentScratch>::default();
    let reps = 2000;
    let force_s = median_seconds(9, || {
        for _ in 0..reps {
            batch::internal_force(&el.rule, &mesh.sections, black_box(&q_e), None, &[], &mut f_e);
        }
    }) / reps as f64;
    let tangent_s = median_seconds(9, || {
        for _ in 0..reps / 10 {
            element::tangent(
                &el.points,
                &mesh.sections,
                black_box(&q_e),
                &[],
                &mut f_e,
                &mut k_e,
                &mut scratch,
            );
        }
    }) / (reps / 10) as f64;
    let mut r = vec![0.0; board.free_dof()];
    let assembly_s = median_seconds(21, || {
        board.internal_force(black_box(&q), &mut r);
        black_box(board.weighted_tangent(&q, 1.0, MatrixWeights::STIFFNESS));
    });
    let q0 = board.reference_coordinates();
    let modal_small_s = median_seconds(5, || {
        black_box(solve_modes(&board, &q0, 10, 0.0).expect("modes of the single board"));
    });
    let large = single_board([32, 24])?;
    let q0_large = large.reference_coordinates();
    let modal_large_s = median_seconds(3, || {
        black_box(solve_modes(&large, &q0_large, 10, 0.0).expect("modes of the 32 x 24 board"));
    });
    let _ = board.static_tangent(&q0, 0.0);
    let full = full_model_timings()?;
    let reduced_rt = reduced_model_realtime_factor()?;
    let figures = [
        (
            "element_force_ns",
            force_s * 1e9,
            "ns",
            "one element's internal force (4×4 Gauss, the residual kernel)",
        ),
        (
            "element_tangent_ns",
            tangent_s * 1e9,
            "ns",
            "one element's force and tangent",
        ),
        (
            "single_board_assembly_ms",
            assembly_s * 1e3,
            "ms",
            "force + tangent assembly, 8 × 6",
        ),
        (
            "single_board_modal_ms",
            modal_small_s * 1e3,
            "ms",
            "10 modes, 8 × 6 (672 dof)",
        ),
        (
            "large_board_modal_ms",
            modal_large_s * 1e3,
            "ms",
            "10 modes, 32 × 24 (9 600 dof)",
        ),
        (
            "single_board_realtime_factor",
            full.stepping_rt,
            "x",
            "simulated s per wall s, full nonlinear, h = 1 ms, after the first step",
        ),
        (
            "single_board_first_step_ms",
            full.first_step_s * 1e3,
            "ms",
            "its first step: tangent, symbolic + numeric factorization",
        ),
        (
            "single_board_simulate_realtime_factor",
            full.simulate_rt,
            "x",
            "`quell simulate`, 1 s: first step and recording included",
        ),
        (
            "reduced_model_realtime_factor",
            reduced_rt,
            "x",
            "simulated s per wall s, 10 modes, 1 kHz",
        ),
    ];
    if args.json {
        let doc: serde_json::Map<String, serde_json::Value> = figures
            .iter()
            .map(|(k, v, _, _)| (k.to_string(), json!(v)))
            .collect();
        println!("{}", serde_json::Value::Object(doc));
    } else {
        for (k, v, unit, what) in figures {
            println!("{k:<38} {v:>12.3} {unit:<3} {what}");
        }
    }
    Ok(())
}
