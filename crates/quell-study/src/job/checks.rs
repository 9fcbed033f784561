//! The study's targets, checked on its own numbers: the tuned PID's free-vibration settling at
//! most 40 % of the uncontrolled one, the sine residual reduced by at least 60 %, the noise
//! residual no larger than without control, the tuned PID's sampled loop stable with the
//! configured gain and phase margins (`tuning.loop`), no closed-loop mode of the tuned PID
//! less damped than open loop beyond the stated relative tolerance
//! (`tuning.loop.damping_loss_tolerance`), no driven sample outside its patch's
//! rated window, and the reduced and full models agreeing on the tuned settling time within
//! 10 %. The GA's tuned-versus-initial objective is a note (elitism guarantees it). A missed
//! target gets a note with the numbers that explain it (control authority, window).

use super::result::{Authority, Check, Confirmation, ControllerId, ControllerLoop, TestSummary};
use quell_rig::tuning::{GaResult, LoopLimits};

/// Largest tuned/uncontrolled settling ratio \[1\].
pub const SETTLING_RATIO_TARGET: f64 = 0.4;
/// Smallest sine residual reduction [%].
pub const SINE_REDUCTION_TARGET_PERCENT: f64 = 60.0;
/// Largest reduced-versus-full settling difference [%].
pub const MODEL_AGREEMENT_TARGET_PERCENT: f64 = 10.0;

fn find<'a>(tests: &'a [TestSummary], index: usize, controller: &ControllerId) -> Option<&'a TestSummary> {
    tests
        .iter()
        .find(|s| s.test_index == index && s.controller == *controller)
}

/// The checks and the notes on missed ones.
pub(crate) fn checks(
    tests: &[TestSummary],
    ga: &GaResult,
    confirmation: Option<&Confirmation>,
    authority: &Authority,
    loops: &[ControllerLoop],
    limits: &LoopLimits,
) -> (Vec<Check>, Vec<String>) {
    let mut checks = Vec::new();
    let mut notes = Vec::new();
    let indices: Vec<(usize, &'static str)> = {
        let mut v: Vec<(usize, &'static str)> = tests.iter().map(|s| (s.test_index, s.test)).collect();
        v.dedup();
        v
    };
    for &(i, kind) in &indices {
        let (Some(none), Some(tuned)) = (
            find(tests, i, &ControllerId::None),
            find(tests, i, &ControllerId::TunedPid),
        ) else {
            continue;
        };
        match kind {
            "free" => checks.push(settling_check(i, none, tuned)),
            "sine" => checks.push(sine_check(i, none, tuned)),
            "noise" => checks.push(noise_check(i, none, tuned)),
            _ => {}
        }
        if let Some(c) = checks.last()
            && !c.passed
            && kind != "noise"
        {
            notes.push(limit_note(&c.name, tuned, authority));
        }
    }
    let outside: Vec<String> = tests
        .iter()
        .filter(|s| !s.within_window)
        .map(|s| format!("{} #{} / {}", s.test, s.test_index, s.controller))
        .collect();
    checks.push(Check {
        name: "voltage window".into(),
        target: "no sample drives a patch outside its rated window".into(),
        value: Some(outside.len() as f64),
        passed: outside.is_empty(),
        detail: if outside.is_empty() {
            "every run kept every driven patch inside its rated window (patch min_voltage_v, \
             max_voltage_v)"
                .into()
        } else {
            format!("outside in: {}", outside.join(", "))
        },
    });
    if let Some(l) = loops.iter().find(|l| l.controller == ControllerId::TunedPid) {
        checks.push(loop_check(l, limits));
        checks.push(damping_check(l, limits));
    }
    notes.push(format!(
        "GA objective (information, not a check: the GA keeps its best individual, so it cannot \
         be worse than the initial PID inside the bounds): tuned {:.6} vs initial {:.6} ({:?})",
        ga.objective, ga.initial_objective, ga.objective_kind
    ));
    if let Some(c) = confirmation {
        let diff = c.settling_difference_percent;
        checks.push(Check {
            name: "reduced vs full model".into(),
            target: format!(
                "tuned-PID free-vibration settling times agree within {MODEL_AGREEMENT_TARGET_PERCENT} %"
            ),
            value: diff,
            passed: diff.is_some_and(|d| d.abs() <= MODEL_AGREEMENT_TARGET_PERCENT),
            detail: format!(
                "reduced {}, full {}",
                seconds(c.reduced_settling_time_s),
                seconds(c.full_settling_time_s)
            ),
        });
    }
    (checks, notes)
}

fn seconds(t: Option<f64>) -> String {
    t.map_or_else(|| "not settled".to_owned(), |t| format!("{t:.3} s"))
}

fn settling_check(i: usize, none: &TestSummary, tuned: &TestSummary) -> Check {
    let record_after = none
        .metrics
        .settling
        .as_ref()
        .map_or(0.0, |s| s.record_after_release_s);
    let (value, passed, detail) = match (none.settling_time_s, tuned.settling_time_s) {
        (Some(tn), Some(tt)) => (
            Some(tt / tn),
            tt / tn <= SETTLING_RATIO_TARGET,
            format!("tuned {tt:.3} s vs uncontrolled {tn:.3} s"),
        ),
        (None, Some(tt)) => (
            Some(tt / record_after),
            tt / record_after <= SETTLING_RATIO_TARGET,
            format!(
                "tuned {tt:.3} s; uncontrolled not settled within {record_after:.1} s (the ratio is \
                 an upper bound)"
            ),
        ),
        (_, None) => (
            None,
            false,
            "the tuned PID did not settle within the record".to_owned(),
        ),
    };
    Check {
        name: format!("free test #{i} settling"),
        target: format!(
            "tuned-PID settling ≤ {:.0} % of uncontrolled",
            100.0 * SETTLING_RATIO_TARGET
        ),
        value,
        passed,
        detail,
    }
}

fn noise_check(i: usize, none: &TestSummary, tuned: &TestSummary) -> Check {
    let (n, t) = (none.residual_amplitude_m, tuned.residual_amplitude_m);
    Check {
        name: format!("noise test #{i} residual"),
        target: "tuned-PID residual ≤ uncontrolled".into(),
        value: Some(t / n),
        passed: t <= n,
        detail: format!("uncontrolled {:.4} mm, tuned {:.4} mm", 1e3 * n, 1e3 * t),
    }
}

/// The tuned PID's sampled loop: stable, margins at least the configured ones.
fn loop_check(l: &ControllerLoop, limits: &LoopLimits) -> Check {
    let s = &l.summary;
    let gm_ok = s.gain_margin_db.is_none_or(|gm| gm >= limits.min_gain_margin_db);
    let pm_ok = s
        .phase_margin_deg
        .is_none_or(|pm| pm >= limits.min_phase_margin_deg);
    let show = |v: Option<f64>, unit: &str, none: &str| {
        v.map_or_else(|| none.to_owned(), |v| format!("{v:.2} {unit}"))
    };
    let lost = s.damping_losses();
    Check {
        name: "tuned PID closed loop".into(),
        target: format!(
            "stable over every retained mode, gain margin ≥ {} dB, phase margin ≥ {}°",
            limits.min_gain_margin_db, limits.min_phase_margin_deg
        ),
        value: s.gain_margin_db,
        passed: s.stable && gm_ok && pm_ok,
        detail: format!(
            "{}, spectral radius {:.6}, gain margin {}, phase margin {}; modes that lose damping: {}",
            if s.stable { "stable" } else { "UNSTABLE" },
            s.spectral_radius,
            show(s.gain_margin_db, "dB", "infinite"),
            show(s.phase_margin_deg, "°", "no gain crossover"),
            if lost.is_empty() {
                "none".to_owned()
            } else {
                lost.join(", ")
            }
        ),
    }
}

/// Every retained mode of the tuned PID's loop at least (1 − tolerance) × as damped as open
/// loop.
fn damping_check(l: &ControllerLoop, limits: &LoopLimits) -> Check {
    let tol = limits.damping_loss_tolerance;
    let modes = &l.summary.modes;
    let relative = |m: &quell_rig::rig::ModeDamping| m.damping_change() / m.open_damping_ratio;
    let worst = modes
        .iter()
        .filter(|m| m.open_damping_ratio > 0.0)
        .map(relative)
        .fold(f64::INFINITY, f64::min);
    let lost = l.summary.damping_losses();
    Check {
        name: "tuned PID modal damping".into(),
        target: format!(
            "no closed-loop mode less damped than open loop by more than {:.0} % of its open-loop \
             damping ratio",
            100.0 * tol
        ),
        value: worst.is_finite().then_some(worst),
        passed: modes
            .iter()
            .all(|m| m.closed_damping_ratio >= (1.0 - tol) * m.open_damping_ratio),
        detail: format!(
            "{} modes; worst relative change {}; modes that lose damping: {}",
            modes.len(),
            if worst.is_finite() {
                format!("{:+.2} %", 100.0 * worst)
            } else {
                "none".to_owned()
            },
            if lost.is_empty() {
                "none".to_owned()
            } else {
                lost.join(", ")
            }
        ),
    }
}

fn sine_check(i: usize, none: &TestSummary, tuned: &TestSummary) -> Check {
    let reduction = tuned.reduction.map(|r| r.residual_envelope_reduction_percent);
    Check {
        name: format!("sine test #{i} residual"),
        target: format!("residual amplitude reduced by ≥ {SINE_REDUCTION_TARGET_PERCENT:.0} %"),
        value: reduction,
        passed: reduction.is_some_and(|r| r >= SINE_REDUCTION_TARGET_PERCENT),
        detail: format!(
            "uncontrolled {:.3} mm, tuned {:.3} mm",
            1e3 * none.residual_amplitude_m,
            1e3 * tuned.residual_amplitude_m
        ),
    }
}

/// The numbers that bound what control can do in a missed test.
fn limit_note(name: &str, tuned: &TestSummary, a: &Authority) -> String {
    let samples = tuned.metrics.residual.window_s;
    format!(
        "{name} missed its target. Authority at f₁: the actuators move the laser point by \
         {:.3e} m/V in total against {:.3e} m/V per exciter volt; with ±{:.0} V about the bias \
         against the exciter's ±{:.0} V the ratio is {:.2} (above 1 the rated window can cancel \
         the disturbance). The tuned PID peaked at {:.0} V with {} clamped samples (residual \
         window {samples:.1} s); the model was not changed to reach the target.",
        a.actuator_gain_m_per_v.iter().sum::<f64>(),
        a.exciter_gain_m_per_v,
        a.actuator_amplitude_v,
        a.exciter_amplitude_v,
        a.ratio,
        tuned.peak_voltage_v,
        tuned.clamped_samples,
    )
}
