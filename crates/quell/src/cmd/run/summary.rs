//! The human-readable summary of a study on stdout: modes, the identified mode, the gains,
//! the test table with the reductions against no control, the checks and the notes.

use std::fmt::Write as _;

use quell_rig::rig::PidSpec;
use quell_study::job::{StudyResult, TestSummary};

use quell_study::report::{Labels, controller_title};

/// Modes listed.
const MODES_SHOWN: usize = 6;

/// The whole summary.
pub fn text(r: &StudyResult) -> String {
    let mut out = String::new();
    modes(&mut out, r);
    identified(&mut out, r);
    gains(&mut out, r);
    tests(&mut out, r);
    checks(&mut out, r);
    out
}

fn modes(out: &mut String, r: &StudyResult) {
    let _ = writeln!(out, "{}: modes", r.scenario);
    let _ = writeln!(
        out,
        "  {:>4} {:>14} {:>14} {:>8}",
        "mode", "model [Hz]", "rig [Hz]", "zeta"
    );
    let rig = &r.rig_model;
    for k in 0..MODES_SHOWN.min(r.modes_hz.len().max(rig.frequencies_hz.len())) {
        let cell =
            |v: Option<&f64>, digits: usize| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.digits$}"));
        let _ = writeln!(
            out,
            "  {:>4} {:>14} {:>14} {:>8}",
            k + 1,
            cell(r.modes_hz.get(k), 4),
            cell(rig.frequencies_hz.get(k), 4),
            cell(rig.damping_ratios.get(k), 4)
        );
    }
    let _ = writeln!(out, "  rig model: {}", rig.linearization);
}

fn identified(out: &mut String, r: &StudyResult) {
    let m = &r.identified;
    let _ = writeln!(
        out,
        "identified: zeta = {:.4} (± {:.4}), f = {:.4} Hz, wn = {:.3} rad/s",
        m.damping_ratio, m.damping_ratio_std_error, m.frequency_hz, m.natural_frequency_rad_s
    );
    for w in &m.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
}

fn gains(out: &mut String, r: &StudyResult) {
    let c = &r.controllers;
    let line = |name: &str, g: &PidSpec| {
        format!(
            "  {name:<12} Kp = {:.4} V/mm, Ki = {:.4} V/(mm s), Kd = {:.4} V s/mm",
            g.gains.kp, g.gains.ki, g.gains.kd
        )
    };
    let _ = writeln!(out, "controllers:");
    let _ = writeln!(out, "{}", line("initial PID", &c.initial_pid));
    let margin = c
        .initial_phase_margin_deg
        .map_or_else(|| "-".to_owned(), |m| format!("{m:.1} deg"));
    let _ = writeln!(
        out,
        "  {:<12} crossover {:.3} rad/s, phase margin {margin}",
        "", c.initial_crossover_rad_s
    );
    let _ = writeln!(out, "{}", line("tuned PID", &c.tuned_pid));
    let ga = &r.tuning.ga;
    let _ = writeln!(
        out,
        "  {:<12} GA objective {:.4e} (initial {:.4e}), {} evaluations",
        "", ga.objective, ga.initial_objective, ga.evaluations
    );
    for e in &c.extra {
        let _ = writeln!(out, "  {:<12} {:?}", e.name, e.spec);
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_owned(), |v| format!("{v:.digits$}"))
}

fn tests(out: &mut String, r: &StudyResult) {
    let labels = Labels::of(r);
    let _ = writeln!(
        out,
        "tests (reductions against no control in the same test):\n  {:<8} {:<14} {:>10} {:>12} {:>10} {:>8} {:>9} {:>9} {:>8}",
        "test",
        "controller",
        "settle [s]",
        "resid. [mm]",
        "peak [V]",
        "clamped",
        "settle %",
        "resid. %",
        "f1 [dB]"
    );
    for t in &r.tests {
        let red = t.reduction.as_ref();
        let _ = writeln!(
            out,
            "  {:<8} {:<14} {:>10} {:>12.4} {:>10.1} {:>8} {:>9} {:>9} {:>8}",
            labels.test(t.test_index),
            controller_title(&t.controller),
            settling(t),
            1e3 * t.residual_amplitude_m,
            t.peak_voltage_v,
            t.clamped_samples,
            opt(red.and_then(|c| c.settling_reduction_percent), 1),
            opt(red.map(|c| c.residual_envelope_reduction_percent), 1),
            opt(red.map(|c| c.first_mode_peak_reduction_db), 1),
        );
    }
}

fn settling(t: &TestSummary) -> String {
    match (&t.metrics.settling, t.settling_time_s) {
        (None, _) => "-".to_owned(),
        (Some(_), Some(s)) => format!("{s:.2}"),
        (Some(_), None) => "not".to_owned(),
    }
}

fn checks(out: &mut String, r: &StudyResult) {
    let _ = writeln!(out, "checks:");
    for c in &r.checks {
        let _ = writeln!(
            out,
            "  [{}] {}: {} — {}",
            if c.passed { "pass" } else { "FAIL" },
            c.name,
            c.target,
            c.detail
        );
    }
    if !r.notes.is_empty() {
        let _ = writeln!(out, "notes:");
        for n in &r.notes {
            let _ = writeln!(out, "  - {n}");
        }
    }
    if let Some(c) = &r.confirmation {
        let _ = writeln!(
            out,
            "full model: settling {} s (reduced {} s, difference {} %), {:.1} s wall",
            opt(c.full_settling_time_s, 2),
            opt(c.reduced_settling_time_s, 2),
            opt(c.settling_difference_percent, 1),
            c.full_model_wall_s
        );
    }
}
