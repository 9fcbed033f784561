//! Initial PID and GA tuning on synthetic plants: identification, bounds, determinism across
//! thread counts, improvement over the initial PID, configuration errors.

mod common;

use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};

use quell_control::controller::{PidConfig, PidGains};
use quell_rig::plant::{ModeSpec, StateSpacePlant};
use quell_rig::protocol::TestKind;
use quell_rig::rig::Rig;
use quell_rig::tuning::{
    GaConfig, GainBounds, InitialPidConfig, Objective, TuningPlant, TuningTests, initial_pid, tune_pid_ga,
};

const T: f64 = 1e-3;

fn mode(f: f64, zeta: f64, actuator: f64, exciter: f64, laser: f64, sensor: f64) -> ModeSpec {
    ModeSpec {
        frequency_hz: f,
        damping_ratio: zeta,
        input_gain: vec![actuator, exciter],
        laser_gain_m: laser,
        sensor_gain_v: vec![sensor],
    }
}

fn rig(modes: Vec<ModeSpec>) -> Rig<StateSpacePlant> {
    common::modal_rig(modes, 0.0)
}

/// The rig as the tuner's one (nominal) plant, without a guard.
fn nominal(rig: &Rig<StateSpacePlant>) -> Vec<TuningPlant<StateSpacePlant>> {
    vec![TuningPlant {
        rig: rig.clone(),
        guard: None,
    }]
}

/// The single board's first two modes (Table 2: 2.36, 7.70 Hz).
fn two_mode_rig() -> Rig<StateSpacePlant> {
    rig(vec![
        mode(2.36, 0.023, 3e-5, 2e-4, 1.0, 200.0),
        mode(7.70, 0.02, -2e-5, 1e-4, 0.3, 500.0),
    ])
}

/// The error of a GA run with `config` on the two-mode rig.
fn rejected(config: &GaConfig) -> quell_rig::rig::RigError {
    let template = PidConfig::trapezoidal(PidGains::new(1.0, 0.1, 0.1), 100.0, T);
    tune_pid_ga(
        &nominal(&two_mode_rig()),
        &TuningTests::free(free()),
        &template,
        PidGains::new(1.0, 0.1, 0.1),
        config,
        &|_, _, _| {},
    )
    .unwrap_err()
}

fn free() -> TestKind {
    TestKind::Free {
        excite_cycles: 10,
        record_s: 10.0,
    }
}

fn small_ga(seed: u64) -> GaConfig {
    GaConfig {
        population: 8,
        generations: 5,
        seed,
        ..GaConfig::default()
    }
}

#[test]
fn the_initial_pid_identifies_the_mode_and_keeps_the_gains_in_bounds() {
    // Free decay of one mode: ζ = 0.023 (within 2 %), damped frequency f√(1 − ζ²) (within
    // 0.2 %); the design meets its 60° margin (±0.5°, the tuner's acceptance) and the cap keeps
    // every gain inside the GA box [0.001, 10].
    let rig = rig(vec![mode(2.36, 0.023, 3e-5, 2e-4, 1.0, 200.0)]);
    let test = TestKind::Free {
        excite_cycles: 20,
        record_s: 23.0,
    };
    let init = initial_pid(&rig, &test, &InitialPidConfig::default()).unwrap();
    let fd = 2.36 * (1.0 - 0.023_f64.powi(2)).sqrt();
    eprintln!(
        "initial PID: ζ {:.5}, f {:.5} Hz, gains {:?}, crossover {:.3} rad/s, cap {:.3} rad/s, PM {:?}",
        init.identified.damping_ratio,
        init.identified.frequency_hz,
        init.gains,
        init.crossover_rad_s,
        init.cap_rad_s,
        init.phase_margin_deg
    );
    assert!((init.identified.damping_ratio / 0.023 - 1.0).abs() < 0.02);
    assert!((init.identified.frequency_hz / fd - 1.0).abs() < 0.002);
    assert!((init.phase_margin_deg.unwrap() - 60.0).abs() <= 0.5);
    assert!(GainBounds::default().contains(&init.gains));
    let wn = init.identified.natural_frequency_rad_s;
    assert!((wn / (2.0 * PI * 2.36) - 1.0).abs() < 0.002);
}

#[test]
fn the_initial_pid_is_designed_on_the_unit_gain_h_in_mm_as_the_paper() {
    // Issue 13 item 2: the paper's Simulink loop works in mm (Eq. 80, r = 125 mm), so the design
    // plant is Eq. 67's H(s) = ωₙ²/(s² + 2ζωₙs + ωₙ²) with unit static gain in mm per DAQ volt,
    // not H(s) over the laser's 0.04 V/mm. Independent calculation (the phase-margin condition
    // written out by hand, complex arithmetic only): at the design crossover ω_c,
    //   C(jω_c)·H(jω_c) = e^{j(−180° + 60°)},   C(s) = P + I/s + D·N·s/(s + N),
    //   N = 10·ω_c, I = P·ω_c/10,
    // i.e. with C(jω) = a + jb, α = Nω²/(N² + ω²), β = N²ω/(N² + ω²):
    //   P + α·D = a,   β·D − P/10 = b.
    let rig = rig(vec![mode(2.36, 0.023, 3e-5, 2e-4, 1.0, 200.0)]);
    let test = TestKind::Free {
        excite_cycles: 20,
        record_s: 23.0,
    };
    let init = initial_pid(&rig, &test, &InitialPidConfig::default()).unwrap();
    let (num, den) = (&init.identified.transfer_num, &init.identified.transfer_den);
    assert_eq!(num.len(), 1);
    assert!(
        (num[0] / den[2] - 1.0).abs() < 1e-12,
        "unit static gain: {num:?} / {den:?}"
    );
    let (zeta, wn) = (
        init.identified.damping_ratio,
        init.identified.natural_frequency_rad_s,
    );
    let w = init.crossover_rad_s;
    // H(jω) = ωₙ²/((ωₙ² − ω²) + j·2ζωₙω), by hand.
    let (hr, hi) = (wn * wn - w * w, 2.0 * zeta * wn * w);
    let h_mod2 = (hr * hr + hi * hi) / (wn * wn * wn * wn);
    let (h_re, h_im) = (hr / (wn * wn) / h_mod2, -hi / (wn * wn) / h_mod2);
    let phase = (-180.0_f64 + 60.0).to_radians();
    let (t_re, t_im) = (phase.cos(), phase.sin());
    // C = target / H.
    let hm2 = h_re * h_re + h_im * h_im;
    let (a, b) = (
        (t_re * h_re + t_im * h_im) / hm2,
        (t_im * h_re - t_re * h_im) / hm2,
    );
    let n = 10.0 * w;
    let alpha = n * w * w / (n * n + w * w);
    let beta = n * n * w / (n * n + w * w);
    // P + αD = a, −P/10 + βD = b.
    let det = beta + alpha / 10.0;
    let d = (b + a / 10.0) / det;
    let p = a - alpha * d;
    let i = p * w / 10.0;
    eprintln!(
        "by hand: P {p}, I {i}, D {d}, N {n}; initial PID {:?}, N {}",
        init.gains, init.filter_n_rad_s
    );
    for (got, want) in init.gains.to_array().into_iter().zip([p, i, d]) {
        assert!(
            (got / want - 1.0).abs() < 1e-6,
            "{:?} vs {:?}",
            init.gains,
            [p, i, d]
        );
    }
    assert!((init.filter_n_rad_s / n - 1.0).abs() < 1e-12);
}

#[test]
fn the_ga_is_bitwise_identical_with_one_and_two_threads() {
    let rig = two_mode_rig();
    let init = initial_pid(&rig, &free(), &InitialPidConfig::default()).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            tune_pid_ga(
                &nominal(&rig),
                &TuningTests::free(free()),
                &init.config,
                init.gains,
                &small_ga(42),
                &|_, _, _| {},
            )
        })
        .unwrap()
    };
    let (one, two) = (run(1), run(2));
    eprintln!(
        "GA 1 thread: {:?} → {}, 2 threads: {:?} → {}",
        one.gains, one.objective, two.gains, two.objective
    );
    for (a, b) in one.gains.to_array().into_iter().zip(two.gains.to_array()) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    assert_eq!(one.objective.to_bits(), two.objective.to_bits());
    assert_eq!(one.history, two.history);
}

#[test]
fn the_tuned_pid_is_no_worse_than_the_initial_pid_on_a_two_mode_plant() {
    let rig = two_mode_rig();
    let init = initial_pid(&rig, &free(), &InitialPidConfig::default()).unwrap();
    let calls = AtomicUsize::new(0);
    let progress = |done: usize, total: usize, best: f64| {
        calls.fetch_add(1, Ordering::Relaxed);
        assert!(done <= total && best.is_finite());
    };
    let ga = tune_pid_ga(
        &nominal(&rig),
        &TuningTests::free(free()),
        &init.config,
        init.gains,
        &small_ga(7),
        &progress,
    )
    .unwrap();
    eprintln!(
        "GA (ITAE): initial {:?} → {:.4} mm·s², tuned {:?} → {:.4} mm·s², {} evaluations",
        ga.initial_gains, ga.initial_objective, ga.gains, ga.objective, ga.evaluations
    );
    assert!(ga.initial_within_bounds);
    assert!(ga.objective <= ga.initial_objective);
    assert_eq!(calls.load(Ordering::Relaxed), 5);
    assert_eq!(ga.history.len(), 5);
    // The best-so-far never rises.
    assert!(
        ga.history
            .windows(2)
            .all(|w| w[1].best_so_far <= w[0].best_so_far)
    );
    assert!(GainBounds::default().contains(&ga.gains));
}

#[test]
fn the_settling_objective_is_no_worse_than_the_initial_pid() {
    let rig = two_mode_rig();
    let init = initial_pid(&rig, &free(), &InitialPidConfig::default()).unwrap();
    let config = GaConfig {
        objective: Objective::SettlingTime,
        ..small_ga(3)
    };
    let ga = tune_pid_ga(
        &nominal(&rig),
        &TuningTests::free(free()),
        &init.config,
        init.gains,
        &config,
        &|_, _, _| {},
    )
    .unwrap();
    eprintln!(
        "GA (settling): initial {:.4} s, tuned {:?} → {:.4} s",
        ga.initial_objective, ga.gains, ga.objective
    );
    assert!(ga.objective <= ga.initial_objective);
}

#[test]
fn a_population_below_two_is_rejected_by_key() {
    let config = GaConfig {
        population: 1,
        elite: 0,
        ..GaConfig::default()
    };
    let err = rejected(&config);
    assert_eq!(err.config_key(), Some("tuning.population"));
}

#[test]
fn bounds_with_min_not_below_max_are_rejected_by_key() {
    let config = GaConfig {
        bounds: GainBounds {
            kd: (1.0, 1.0),
            ..GainBounds::default()
        },
        ..GaConfig::default()
    };
    let err = rejected(&config);
    assert_eq!(err.config_key(), Some("tuning.bounds.kd"));
    assert!(err.to_string().contains("[1, 1]"));
}
