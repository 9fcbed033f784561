//! The in-process timings `quell bench` prints: on the embedded single board element kernels,
//! global assembly, modal analysis of the board and of a 32 × 24 mesh of it, the full nonlinear
//! model stepped in real time, and the reduced model; then issue 12's rows: the 16 × 8 panel's
//! release, the embedded four-panel wing stepped from a first-mode velocity and its modal
//! analysis (10 and 50 modes), and (`large`) an eight-panel wing of 24 × 18 per panel. Each
//! figure is the median (or the best, where noted) of repeated runs, wall clock, with the
//! smallest and largest run where the rows say so; returns plain data, prints nothing. The
//! criterion benches in `crates/*/benches` measure the same kernels with statistics.

use std::hint::black_box;
use std::time::Instant;

use quell_dynamics::{DynamicsError, MatrixWeights, StaticSystem};
use quell_fem::Model;
use quell_fem::batch;
use quell_fem::element::{self, ELEMENT_DOF, TangentScratch};
use quell_rig::plant::{Plant, PlantError, StateSpacePlant};
use quell_scenario::{Scenario, ScenarioError, embedded};

use crate::analysis::solve_modes;
use crate::build::{BuildError, build_model};
use crate::reduced::{ReducedError, ReducedModelConfig, reduced_model};
use crate::simulate::{Simulation, SimulationError, SimulationSettings};

/// The embedded scenario every timing runs on.
const BOARD: &str = "single-board";

/// One measured figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    /// Key in `quell bench --json`.
    pub key: &'static str,
    /// The figure, in `unit`.
    pub value: f64,
    /// `ns`, `ms` or `x` (simulated seconds per wall second).
    pub unit: &'static str,
    /// What was timed.
    pub what: &'static str,
    /// Smallest and largest figure of the runs, and how many runs (rows with a spread).
    pub spread: Option<Spread>,
}

/// The range of a figure over repeated runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Smallest figure, in the row's unit.
    pub min: f64,
    /// Largest figure, in the row's unit.
    pub max: f64,
    /// Runs.
    pub runs: usize,
}

/// Which rows to take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchOptions {
    /// Runs of each of issue 12's rows (≥ 1; the spread is over these).
    pub runs: usize,
    /// Also the eight-panel wing (24 × 18 per panel, ≈ 48 000 coordinates).
    pub large: bool,
}

impl Default for BenchOptions {
    fn default() -> Self {
        Self {
            runs: 5,
            large: false,
        }
    }
}

/// Why a timing could not be taken.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The embedded scenario does not parse.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// Its model could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A modal analysis failed.
    #[error(transparent)]
    Modes(#[from] DynamicsError),
    /// The full-model simulation failed.
    #[error(transparent)]
    Simulation(#[from] SimulationError),
    /// The reduced model could not be built.
    #[error(transparent)]
    Reduced(#[from] ReducedError),
    /// The reduced plant could not be stepped.
    #[error(transparent)]
    Plant(#[from] PlantError),
}

impl BenchError {
    /// Whether the scenario is to blame (exit code 2), rather than the numerics (3).
    pub fn is_input(&self) -> bool {
        matches!(self, Self::Scenario(_) | Self::Build(_))
    }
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

fn board_scenario() -> Result<Scenario, ScenarioError> {
    Scenario::from_toml_str(embedded::get(BOARD).unwrap_or_default(), BOARD)
}

fn single_board(elements: [usize; 2]) -> Result<Model, BenchError> {
    let mut scenario = board_scenario()?;
    scenario.panels[0].elements = elements;
    Ok(build_model(&scenario)?.model)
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

fn full_model_timings() -> Result<FullModelTimings, BenchError> {
    let built = build_model(&board_scenario()?)?;
    let settings = SimulationSettings::mode_free_vibration(1.0, 1, 0.005);
    let tip = built
        .model
        .probes()
        .iter()
        .position(|p| p.name == "tip")
        .unwrap_or(0);
    let (mut first_s, mut stepping_s, mut simulate_s) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let mut sim = Simulation::new(&built.model, &built.patches, &settings)?;
        let start = Instant::now();
        sim.step()?;
        first_s = first_s.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        for _ in 1..sim.step_count() {
            sim.step()?;
            black_box(built.model.probe_displacement(&sim.state().q, tip));
        }
        stepping_s = stepping_s.min(start.elapsed().as_secs_f64());
        let sim = Simulation::new(&built.model, &built.patches, &settings)?;
        let start = Instant::now();
        black_box(sim.run(&|_| {})?);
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
fn reduced_model_realtime_factor() -> Result<f64, BenchError> {
    let built = build_model(&board_scenario()?)?;
    let reduced = reduced_model(&built, &ReducedModelConfig::default())?;
    let (ss, channels) = reduced.plant_model("tip")?;
    let mut plant = StateSpacePlant::new(&ss, channels, 1e-3, None)?;
    let inputs = vec![1.0; ss.n_inputs()];
    let mut outputs = vec![0.0; ss.n_outputs()];
    let steps = 100_000;
    let start = Instant::now();
    for _ in 0..steps {
        plant.step(black_box(&inputs), &mut outputs)?;
    }
    Ok(steps as f64 * 1e-3 / start.elapsed().as_secs_f64())
}

/// One element's internal force and its force with tangent, on element 9 of the 8 × 6 board
/// at a deformed configuration, each the median per call [s].
fn element_seconds(board: &Model) -> (f64, f64) {
    let q = deformed(board);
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
    (force_s, tangent_s)
}

/// Takes every timing of `quell bench`, in its printing order.
pub fn run_benchmarks(options: &BenchOptions) -> Result<Vec<Timing>, BenchError> {
    let board = single_board([8, 6])?;
    let (force_s, tangent_s) = element_seconds(&board);
    let q = deformed(&board);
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
    let timing = |key, value, unit, what| Timing {
        key,
        value,
        unit,
        what,
        spread: None,
    };
    let mut rows = vec![
        timing(
            "element_force_ns",
            force_s * 1e9,
            "ns",
            "one element's internal force (4×4 Gauss, the residual kernel)",
        ),
        timing(
            "element_tangent_ns",
            tangent_s * 1e9,
            "ns",
            "one element's force and tangent",
        ),
        timing(
            "single_board_assembly_ms",
            assembly_s * 1e3,
            "ms",
            "force + tangent assembly, 8 × 6",
        ),
        timing(
            "single_board_modal_ms",
            modal_small_s * 1e3,
            "ms",
            "10 modes, 8 × 6 (672 dof)",
        ),
        timing(
            "large_board_modal_ms",
            modal_large_s * 1e3,
            "ms",
            "10 modes, 32 × 24 (9 600 dof)",
        ),
        timing(
            "single_board_realtime_factor",
            full.stepping_rt,
            "x",
            "simulated s per wall s, full nonlinear, h = 1 ms, after the first step",
        ),
        timing(
            "single_board_first_step_ms",
            full.first_step_s * 1e3,
            "ms",
            "its first step: tangent, symbolic + numeric factorization",
        ),
        timing(
            "single_board_simulate_realtime_factor",
            full.simulate_rt,
            "x",
            "`quell simulate`, 1 s: first step and recording included",
        ),
        timing(
            "reduced_model_realtime_factor",
            reduced_rt,
            "x",
            "simulated s per wall s, 10 modes, 1 kHz",
        ),
    ];
    rows.extend(wing_rows(options)?);
    Ok(rows)
}

/// Issue 12's 16 × 8 panel: 660 × 480 × 1 mm, clamped along the 480 mm edge, released from
/// the static deflection under 0.01 N at the tip centre (0.36 mm, the linear range).
const PANEL_16X8: &str = r#"
schema_version = 1
name = "panel-16x8"
[[materials]]
name = "canvas"
youngs_modulus_pa = 64.64e9
poisson_ratio = 0.3
density_kg_m3 = 1865.0
[[panels]]
name = "board"
length_m = 0.66
width_m = 0.48
thickness_m = 0.001
material = "canvas"
elements = [16, 8]
[[supports]]
panel = "board"
edge = "x-min"
kind = "clamped"
[[probes]]
name = "tip"
panel = "board"
at_m = [0.66, 0.24]
[[loads]]
kind = "point-force"
panel = "board"
at_m = [0.66, 0.24]
force_n = [0.0, 0.0, -0.01]
"#;

/// The embedded wing with `panels` boards of `elements` each: boards beyond the fourth and
/// their hinges continue the pattern of the last seam.
fn wing_scenario(panels: usize, elements: [usize; 2]) -> Result<Scenario, ScenarioError> {
    let mut wing = Scenario::from_toml_str(embedded::get("wing").unwrap_or_default(), "wing")?;
    let last_panel = wing.panels.last().cloned();
    let last_seam: Vec<_> = wing.joints.iter().rev().take(2).rev().cloned().collect();
    let length = last_panel.as_ref().map_or(0.66, |p| p.length_m);
    for k in wing.panels.len()..panels {
        let Some(mut board) = last_panel.clone() else {
            break;
        };
        board.name = format!("board-{}", k + 1);
        board.origin_m[0] = length * k as f64;
        for (j, hinge) in last_seam.iter().enumerate() {
            let mut hinge = hinge.clone();
            hinge.name = format!("hinge-{k}{}", ['a', 'b'][j % 2]);
            hinge.points[0].panel = format!("board-{k}");
            hinge.points[1].panel = board.name.clone();
            wing.joints.push(hinge);
        }
        wing.panels.push(board);
    }
    for panel in &mut wing.panels {
        panel.elements = elements;
    }
    if let Some(tip) = wing.probes.iter_mut().find(|p| p.name == "tip") {
        tip.panel = format!("board-{panels}");
    }
    Ok(wing)
}

/// Per-step figures of repeated runs of one stepping loop.
struct SteppingRuns {
    /// Wall time per step after the first of each run [s].
    step_s: Vec<f64>,
    /// Newton iterations per step (of the last run).
    iterations_per_step: f64,
    /// Factorizations of the iteration matrix per run (of the last run).
    factorizations: usize,
}

/// Steps a simulation of `settings` `runs` times (the first step, with the first
/// factorization, and the set-up excluded from the timing).
fn stepping_runs(
    built: &crate::build::BuiltModel,
    settings: &SimulationSettings,
    runs: usize,
) -> Result<SteppingRuns, BenchError> {
    let mut out = SteppingRuns {
        step_s: Vec::with_capacity(runs),
        iterations_per_step: 0.0,
        factorizations: 0,
    };
    for _ in 0..runs.max(1) {
        let mut sim = Simulation::new(&built.model, &built.patches, settings)?;
        let first = sim.step()?;
        let (mut iterations, mut factorizations) = (first.newton_iterations, first.factorizations);
        let start = Instant::now();
        for _ in 1..sim.step_count() {
            let report = sim.step()?;
            iterations += report.newton_iterations;
            factorizations += report.factorizations;
        }
        out.step_s
            .push(start.elapsed().as_secs_f64() / (sim.step_count() - 1).max(1) as f64);
        out.iterations_per_step = iterations as f64 / sim.step_count() as f64;
        out.factorizations = factorizations;
    }
    Ok(out)
}

/// Median and spread of `values` scaled by `scale`.
fn summarize(values: &[f64], scale: f64) -> (f64, Spread) {
    let mut v: Vec<f64> = values.iter().map(|x| x * scale).collect();
    v.sort_by(f64::total_cmp);
    let spread = Spread {
        min: v[0],
        max: v[v.len() - 1],
        runs: v.len(),
    };
    (v[v.len() / 2], spread)
}

/// Wall time of each of `runs` runs of `f` [s].
fn each_run(runs: usize, mut f: impl FnMut() -> Result<(), BenchError>) -> Result<Vec<f64>, BenchError> {
    (0..runs.max(1))
        .map(|_| {
            let start = Instant::now();
            f().map(|()| start.elapsed().as_secs_f64())
        })
        .collect()
}

/// Issue 12's rows: the 16 × 8 release, the wing stepped and its modes, the eight-panel wing.
fn wing_rows(options: &BenchOptions) -> Result<Vec<Timing>, BenchError> {
    let runs = options.runs.max(1);
    let row = |key, (value, spread): (f64, Spread), unit, what| Timing {
        key,
        value,
        unit,
        what,
        spread: Some(spread),
    };
    let mut rows = Vec::new();
    let panel = build_model(&Scenario::from_toml_str(PANEL_16X8, "panel-16x8")?)?;
    let release = SimulationSettings {
        duration_s: 4.0,
        dt_s: 1e-3,
        rho_inf: 0.9,
        substeps: 1,
        initial: crate::simulate::InitialCondition::Release { load_steps: 1 },
    };
    let panel_runs = stepping_runs(&panel, &release, runs)?;
    rows.push(row(
        "panel_16x8_release_ms_per_step",
        summarize(&panel_runs.step_s, 1e3),
        "ms",
        "16 × 8 panel (1 728 coordinates), release, h = 1 ms, 4 s, after the first step",
    ));
    rows.push(Timing {
        key: "panel_16x8_release_iterations_per_step",
        value: panel_runs.iterations_per_step,
        unit: "",
        what: "its Newton iterations per step",
        spread: None,
    });
    rows.push(Timing {
        key: "panel_16x8_release_factorizations",
        value: panel_runs.factorizations as f64,
        unit: "",
        what: "its factorizations of the iteration matrix in 4 000 steps",
        spread: None,
    });
    rows.extend(iteration_rows(&panel.model, runs, IterationKeys::PANEL)?);
    let wing = build_model(&wing_scenario(4, [16, 12])?)?;
    rows.extend(iteration_rows(&wing.model, runs, IterationKeys::WING)?);
    rows.extend(wing_model_rows(&wing, runs, WingKeys::FOUR)?);
    if options.large {
        let large = build_model(&wing_scenario(8, [24, 18])?)?;
        rows.extend(wing_model_rows(&large, runs, WingKeys::EIGHT)?);
    }
    Ok(rows)
}

/// The keys of one model's per-iteration rows ([`iteration_rows`]).
struct IterationKeys {
    factor: &'static str,
    solve: &'static str,
    residual: &'static str,
}

impl IterationKeys {
    const PANEL: Self = Self {
        factor: "panel_16x8_factor_mib",
        solve: "panel_16x8_solve_ms",
        residual: "panel_16x8_residual_ms",
    };
    const WING: Self = Self {
        factor: "wing_factor_mib",
        solve: "wing_solve_ms",
        residual: "wing_residual_ms",
    };
}

/// The two parts of one Newton iteration that the profile says dominate a step, timed alone:
/// one Cholesky solve with the mass/tangent block A of the iteration matrix at h = 1 ms (the
/// constraints' Schur correction, ≈ 2 % of a wing step, left out) and one force residual, with
/// the size of A's factor [MiB], for the bytes-per-step arithmetic in BENCHMARKS.md.
fn iteration_rows(model: &Model, runs: usize, keys: IterationKeys) -> Result<Vec<Timing>, BenchError> {
    use quell_dynamics::MechanicalSystem;
    use quell_dynamics::linsolve::{SparseSolver, cholesky_factor_values};
    let q = model.reference_coordinates();
    let v = vec![0.0; q.len()];
    // The integrator's matrix at h = 1 ms and ρ∞ = 0.9, scaled by 1/β' (its pattern and
    // definiteness are those the integrator factorizes).
    let (h, p) = (
        1e-3,
        quell_dynamics::integrator::AlphaParameters::from_spectral_radius(0.9)?,
    );
    let weights = MatrixWeights {
        stiffness: 1.0 / p.beta_prime(h),
        damping: p.gamma_prime(h) / p.beta_prime(h),
        mass: 1.0,
    };
    let a = model.iteration_matrix(&q, &v, 0.0, weights);
    let mut solver = SparseSolver::new("bench iteration matrix");
    solver.factorize(&a)?;
    let values = cholesky_factor_values(&a)?;
    let reps = (2_000_000 / q.len()).clamp(5, 500);
    // A fresh right-hand side for every solve (repeated solves in place would grow as A⁻ᵏ b);
    // the copy is n values, against the factor's tens of times more.
    let b: Vec<f64> = (0..q.len()).map(|i| (i as f64).sin()).collect();
    let mut rhs = b.clone();
    let solves = each_run(runs, || {
        for _ in 0..reps {
            rhs.copy_from_slice(&b);
            solver.solve_in_place(black_box(&mut rhs))?;
        }
        Ok(())
    })?;
    let mut out = vec![0.0; q.len()];
    let residuals = each_run(runs, || {
        for _ in 0..reps {
            model.force_residual(black_box(&q), &v, 0.0, &mut out);
        }
        Ok(())
    })?;
    let per_repetition_ms = |key, runs: &[f64], what| {
        let (value, spread) = summarize(runs, 1e3 / reps as f64);
        Timing {
            key,
            value,
            unit: "ms",
            what,
            spread: Some(spread),
        }
    };
    Ok(vec![
        Timing {
            key: keys.factor,
            value: values as f64 * 8.0 / 1_048_576.0,
            unit: "MiB",
            what: "stored values of the Cholesky factor of the iteration matrix's block A",
            spread: None,
        },
        per_repetition_ms(
            keys.solve,
            &solves,
            "one Cholesky solve with that factor (one right-hand side)",
        ),
        per_repetition_ms(
            keys.residual,
            &residuals,
            "one force residual (elastic, Kelvin–Voigt, patches, joints)",
        ),
    ])
}

/// The keys and descriptions of one wing's rows.
struct WingKeys {
    realtime: &'static str,
    realtime_what: &'static str,
    iterations: &'static str,
    modal: [(&'static str, &'static str); 2],
    modal_counts: [usize; 2],
    duration_s: f64,
}

impl WingKeys {
    const FOUR: Self = Self {
        realtime: "wing_realtime_factor",
        realtime_what: "4 panels 16 × 12, first-mode velocity 0.01 m/s, h = 1 ms, 1 s, after the first step",
        iterations: "wing_iterations_per_step",
        modal: [
            (
                "wing_modal_10_s",
                "`quell modal wing --modes 10` (10 452 coordinates)",
            ),
            ("wing_modal_50_s", "`quell modal wing --modes 50`"),
        ],
        modal_counts: [10, 50],
        duration_s: 1.0,
    };
    const EIGHT: Self = Self {
        realtime: "wing8_realtime_factor",
        realtime_what: "8 panels 24 × 18, first-mode velocity 0.01 m/s, h = 1 ms, 0.1 s, after the first step",
        iterations: "wing8_iterations_per_step",
        modal: [
            ("wing8_modal_10_s", "8 panels 24 × 18, 10 modes"),
            ("wing8_modal_20_s", "8 panels 24 × 18, 20 modes"),
        ],
        modal_counts: [10, 20],
        duration_s: 0.1,
    };
}

fn wing_model_rows(
    wing: &crate::build::BuiltModel,
    runs: usize,
    keys: WingKeys,
) -> Result<Vec<Timing>, BenchError> {
    let row = |key, (value, spread): (f64, Spread), unit, what| Timing {
        key,
        value,
        unit,
        what,
        spread: Some(spread),
    };
    let mut rows = Vec::new();
    let q0 = wing.model.reference_coordinates();
    for ((key, what), count) in keys.modal.into_iter().zip(keys.modal_counts) {
        let times = each_run(runs, || {
            black_box(solve_modes(&wing.model, &q0, count, 0.0)?);
            Ok(())
        })?;
        rows.push(row(key, summarize(&times, 1.0), "s", what));
    }
    let settings = SimulationSettings::mode_free_vibration(keys.duration_s, 1, 0.01);
    let stepping = stepping_runs(wing, &settings, runs)?;
    let factors: Vec<f64> = stepping.step_s.iter().map(|s| 1e-3 / s).collect();
    rows.push(row(
        keys.realtime,
        summarize(&factors, 1.0),
        "x",
        keys.realtime_what,
    ));
    rows.push(Timing {
        key: keys.iterations,
        value: stepping.iterations_per_step,
        unit: "",
        what: "its Newton iterations per step",
        spread: None,
    });
    Ok(rows)
}
