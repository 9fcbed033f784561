//! The phase-margin PID auto-tuner on the paper's board models and on edge cases.

use quell_control::analysis::margins;
use quell_control::controller::Pid;
use quell_control::lti::TransferFunction;
use quell_control::sim::{SampledPlant, simulate_loop};
use quell_control::tune::{PidStructure, PidTuneConfig, PidTuning, tune_pid};
use quell_control::{ControlError, ErrorKind};

fn tf(num: &[f64], den: &[f64]) -> TransferFunction {
    TransferFunction::continuous(num.to_vec(), den.to_vec()).unwrap()
}

/// Single board H_S (ζ = 0.023, ω_n = 16.89 rad/s) and double board H_D, Eq. (79).
fn h_s() -> TransferFunction {
    tf(&[285.3], &[1.0, 0.779, 285.3])
}
fn h_d() -> TransferFunction {
    tf(&[13.528], &[1.0, 0.241, 13.528])
}

fn config(pm: f64) -> PidTuneConfig {
    PidTuneConfig {
        phase_margin_deg: pm,
        ..PidTuneConfig::default()
    }
}

/// The phase margin checked twice: by the margin routine on L = C·H rebuilt from the gains,
/// and by evaluating C(jω_c)·H(jω_c) from the gains directly (|L| = 1, 180° + ∠L = PM).
fn assert_meets_target(plant: &TransferFunction, t: &PidTuning, target: f64) {
    let w = t.crossover_rad_s;
    let j = quell_control::poly::C64::new(0.0, w);
    let c = t.gains.kp + t.gains.ki / j + t.gains.kd * t.n_rad_s * j / (j + t.n_rad_s);
    let l = c * plant.freq_response(w);
    assert!((l.norm() - 1.0).abs() < 1e-9, "|L(jω_c)| = {}", l.norm());
    assert!(
        (180.0 + l.arg().to_degrees() - target).abs() < 1.0,
        "direct PM {}",
        180.0 + l.arg().to_degrees()
    );
    let rebuilt = t.controller.series(plant).unwrap();
    let pm = margins(&rebuilt).unwrap().phase_margin().unwrap();
    assert!(
        (pm.margin - target).abs() < 1.0,
        "margin routine PM {}",
        pm.margin
    );
    assert!((pm.frequency_rad_s - w).abs() < 1e-6 * w);
    assert!(t.closed_loop_poles.iter().all(|p| p.re < 0.0));
    assert!(t.closed_loop.is_stable().unwrap());
}

#[test]
fn single_board_meets_sixty_degrees() {
    let t = tune_pid(&h_s(), &PidTuneConfig::default()).unwrap();
    assert_eq!(t.structure, PidStructure::Pid);
    assert_meets_target(&h_s(), &t, 60.0);
}

#[test]
fn double_board_meets_sixty_degrees() {
    let t = tune_pid(&h_d(), &PidTuneConfig::default()).unwrap();
    assert_eq!(t.structure, PidStructure::Pid);
    assert_meets_target(&h_d(), &t, 60.0);
}

#[test]
fn double_board_meets_other_targets() {
    for pm in [30.0, 45.0, 75.0] {
        let t = tune_pid(&h_d(), &config(pm)).unwrap();
        assert_meets_target(&h_d(), &t, pm);
    }
}

#[test]
fn tuned_rules_hold() {
    // N = 10·ω_c, integral corner I/P = ω_c/10, real controller zeros P² ≥ 4ID.
    let t = tune_pid(&h_d(), &PidTuneConfig::default()).unwrap();
    assert!((t.n_rad_s - 10.0 * t.crossover_rad_s).abs() < 1e-9 * t.n_rad_s);
    assert!((t.gains.ki / t.gains.kp - t.crossover_rad_s / 10.0).abs() < 1e-9 * t.gains.ki / t.gains.kp);
    assert!(t.gains.kp * t.gains.kp >= 4.0 * t.gains.ki * t.gains.kd);
}

#[test]
fn third_order_lag_is_limited_by_the_phase_target() {
    // 1/(s + 1)³: above some frequency no PID with these rules reaches 60°, so the crossover
    // lies strictly inside the default range [10⁻³, 10] rad/s.
    let plant = tf(&[1.0], &[1.0, 3.0, 3.0, 1.0]);
    let t = tune_pid(&plant, &PidTuneConfig::default()).unwrap();
    assert!(
        t.crossover_rad_s < 0.9 * t.search_range_rad_s.1,
        "{}",
        t.crossover_rad_s
    );
    assert_meets_target(&plant, &t, 60.0);
}

#[test]
fn first_order_plant_gets_a_pi() {
    // 1/(s + 1) has at most 90° lag, so C must add lag: the derivative would be negative.
    let plant = tf(&[1.0], &[1.0, 1.0]);
    let t = tune_pid(&plant, &PidTuneConfig::default()).unwrap();
    assert_eq!((t.structure, t.gains.kd), (PidStructure::Pi, 0.0));
    assert_meets_target(&plant, &t, 60.0);
}

#[test]
fn sampled_tuned_pid_tracks_the_continuous_design() {
    // The tuned H_D loop (ω_c = 36.8 rad/s) at T = 1 ms loses ω_cT/2 ≈ 1.1° of phase to the
    // sampling; the sampled step response must stay within 3 % of the continuous one over 2 s.
    let t = tune_pid(&h_d(), &PidTuneConfig::default()).unwrap();
    let ts = 1e-3;
    let n = 2001;
    let reference = t.closed_loop.step_response(ts, n).unwrap();
    let mut plant = SampledPlant::new(&h_d().to_ss().unwrap(), ts).unwrap();
    let mut pid = Pid::new(&t.pid_config(ts)).unwrap();
    let sampled = simulate_loop(&mut plant, &mut pid, &vec![1.0; n]).unwrap();
    let worst = sampled
        .output
        .iter()
        .zip(&reference.output)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.03, "max deviation {worst}");
}

#[test]
fn static_gain_plant_has_no_feasible_crossover() {
    // H = 2 has zero phase: C would need −120°, beyond the PID/PI range (−90°, 90°).
    let err = tune_pid(&tf(&[2.0], &[1.0]), &PidTuneConfig::default()).unwrap_err();
    assert!(matches!(err, ControlError::NoFeasibleCrossover { .. }), "{err}");
    assert_eq!(err.kind(), ErrorKind::Numerical);
}

#[test]
fn invalid_inputs_are_input_errors() {
    for pm in [0.0, -5.0, 90.5, f64::NAN] {
        let err = tune_pid(&h_d(), &config(pm)).unwrap_err();
        assert_eq!(err.kind(), ErrorKind::Input, "PM = {pm}");
    }
    let improper = tf(&[1.0, 0.0, 0.0], &[1.0, 1.0]);
    assert!(matches!(
        tune_pid(&improper, &PidTuneConfig::default()),
        Err(ControlError::Improper { .. })
    ));
    let range = PidTuneConfig {
        crossover_range_rad_s: Some((10.0, 1.0)),
        ..PidTuneConfig::default()
    };
    assert_eq!(tune_pid(&h_d(), &range).unwrap_err().kind(), ErrorKind::Input);
}

#[test]
fn a_lower_range_limit_moves_the_crossover() {
    let narrow = PidTuneConfig {
        crossover_range_rad_s: Some((1.0, 20.0)),
        ..PidTuneConfig::default()
    };
    let t = tune_pid(&h_d(), &narrow).unwrap();
    assert!(t.crossover_rad_s <= 20.0);
    assert_meets_target(&h_d(), &t, 60.0);
}
