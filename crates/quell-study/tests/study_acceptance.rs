//! The main job's targets (issue "the rig, the test protocol, GA tuning and the report") on
//! both embedded boards with their own settings, exactly as `quell demo` runs them: the tuned
//! PID's free-vibration settling at most 40 % of the uncontrolled one, the sine residual
//! reduced by at least 60 %, no sample outside a driven patch's rated window, the tuned PID no
//! worse than the initial PID on the GA objective, and the reduced and full nonlinear models
//! agreeing on the tuned PID's settling time within 10 %; and (issue 13) the tuned loop stable
//! with GM ≥ 6 dB and PM ≥ 30°, no closed-loop mode more than 5 % less damped than open loop,
//! the mode of the opposite modal sign (single board 14.58 Hz, double board 2.83 Hz) more
//! damped, and noise no worse than no control. The numbers are the study's own; the targets
//! are the issue's.

use quell_scenario::{Scenario, embedded};
use quell_study::job::{ControllerId, JobConfig, StudyResult, run_study};

// The issues' thresholds, written here as literals (not imported from the code under test).
/// Tuned settling over uncontrolled settling, at most.
const SETTLING_RATIO_TARGET: f64 = 0.4;
/// Sine residual reduction [%], at least.
const SINE_REDUCTION_TARGET_PERCENT: f64 = 60.0;
/// Reduced-versus-full settling difference [%], at most.
const MODEL_AGREEMENT_TARGET_PERCENT: f64 = 10.0;

fn study(name: &str) -> StudyResult {
    let text = embedded::get(name).expect("embedded scenario");
    let scenario = Scenario::from_toml_str(text, name).expect("valid scenario");
    run_study(&scenario, &JobConfig::default(), &|_| {}).expect("the study runs")
}

fn summary<'a>(
    r: &'a StudyResult,
    test: &str,
    controller: ControllerId,
) -> &'a quell_study::job::TestSummary {
    r.tests
        .iter()
        .find(|s| s.test == test && s.controller == controller)
        .unwrap_or_else(|| panic!("no {test}/{controller} run"))
}

fn assert_targets(r: &StudyResult) {
    let none = summary(r, "free", ControllerId::None);
    let tuned = summary(r, "free", ControllerId::TunedPid);
    let (t_none, t_tuned) = (
        none.settling_time_s
            .expect("the uncontrolled decay settles within its record"),
        tuned.settling_time_s.expect("the tuned PID settles"),
    );
    assert!(
        t_tuned <= SETTLING_RATIO_TARGET * t_none,
        "{}: tuned settling {t_tuned:.3} s vs uncontrolled {t_none:.3} s",
        r.scenario
    );
    let sine = summary(r, "sine", ControllerId::TunedPid);
    let reduction = sine
        .reduction
        .expect("compared with no control")
        .residual_envelope_reduction_percent;
    assert!(
        reduction >= SINE_REDUCTION_TARGET_PERCENT,
        "{}: sine residual reduced by {reduction:.1} %",
        r.scenario
    );
    for s in &r.tests {
        assert!(
            s.within_window,
            "{}: {} / {} left the window",
            r.scenario, s.test, s.controller
        );
    }
    let ga = &r.tuning.ga;
    assert!(
        ga.objective <= ga.initial_objective,
        "{}: GA objective {} vs initial {}",
        r.scenario,
        ga.objective,
        ga.initial_objective
    );
    // Issue 13: the tuned PID's sampled loop over every retained mode is stable with at least
    // 6 dB gain margin and 30° phase margin, and it is no worse than no control on noise.
    let tuned_loop = r
        .closed_loop
        .iter()
        .find(|l| l.controller == ControllerId::TunedPid)
        .expect("the tuned PID's loop");
    let s = &tuned_loop.summary;
    assert!(s.stable, "{}: {s:?}", r.scenario);
    assert!(
        s.gain_margin_db.is_none_or(|gm| gm >= 6.0),
        "{}: {s:?}",
        r.scenario
    );
    assert!(
        s.phase_margin_deg.is_none_or(|pm| pm >= 30.0),
        "{}: {s:?}",
        r.scenario
    );
    // Issue 13: no closed-loop mode less damped than open loop, with the tolerance the study
    // states (5 % of the mode's open-loop damping ratio, `tuning.loop.damping_loss_tolerance`).
    for (k, m) in s.modes.iter().enumerate() {
        assert!(
            m.closed_damping_ratio >= 0.95 * m.open_damping_ratio,
            "{}: mode {} ({:.3} Hz) ζ {:.4} → {:.4}",
            r.scenario,
            k + 1,
            m.open_frequency_hz,
            m.open_damping_ratio,
            m.closed_damping_ratio
        );
    }
    let (noise_none, noise_tuned) = (
        summary(r, "noise", ControllerId::None),
        summary(r, "noise", ControllerId::TunedPid),
    );
    assert!(
        noise_tuned.residual_amplitude_m <= noise_none.residual_amplitude_m,
        "{}: noise residual tuned {} vs none {} m",
        r.scenario,
        noise_tuned.residual_amplitude_m,
        noise_none.residual_amplitude_m
    );
    assert!(
        r.checks.iter().all(|c| c.passed),
        "{}: {:?}",
        r.scenario,
        r.checks
    );
}

/// Issue 13: the mode at `frequency_hz` whose modal sign at the laser is opposite to mode 1's
/// (a plain PID's derivative takes damping from it) gains damping under the tuned controller.
fn assert_opposite_sign_mode_gains_damping(r: &StudyResult, frequency_hz: f64) {
    let tuned_loop = r
        .closed_loop
        .iter()
        .find(|l| l.controller == ControllerId::TunedPid)
        .expect("the tuned PID's loop");
    let m = tuned_loop
        .summary
        .modes
        .iter()
        .find(|m| (m.open_frequency_hz - frequency_hz).abs() < 0.02 * frequency_hz)
        .unwrap_or_else(|| panic!("{}: no mode near {frequency_hz} Hz", r.scenario));
    assert!(
        m.closed_damping_ratio > m.open_damping_ratio,
        "{}: {frequency_hz} Hz mode ζ {:.4} → {:.4}",
        r.scenario,
        m.open_damping_ratio,
        m.closed_damping_ratio
    );
}

fn assert_confirmed(r: &StudyResult) {
    let c = r
        .confirmation
        .as_ref()
        .expect("the study confirms on the full model");
    let diff = c.settling_difference_percent.expect("both models settle");
    assert!(
        diff.abs() <= MODEL_AGREEMENT_TARGET_PERCENT,
        "{}: reduced {:?} s vs full {:?} s",
        r.scenario,
        c.reduced_settling_time_s,
        c.full_settling_time_s
    );
}

#[test]
fn single_board_study_meets_its_targets_and_the_full_model_confirms_it() {
    let r = study("single-board");
    assert_targets(&r);
    assert_opposite_sign_mode_gains_damping(&r, 14.58);
    assert_confirmed(&r);
}

#[test]
fn double_board_study_meets_its_targets_and_the_full_model_confirms_it() {
    let r = study("double-board");
    assert_targets(&r);
    assert_opposite_sign_mode_gains_damping(&r, 2.83);
    assert_confirmed(&r);
}
