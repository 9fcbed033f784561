//! The report's tables: frequencies, gains, the test matrix with its reductions, the checks,
//! the reduced-vs-full comparison, the control authority and the timing.

use crate::job::{Confirmation, StudyResult, TestSummary};
use quell_report::{Cell, Table};
use quell_rig::protocol::TestMetrics;
use quell_rig::rig::PidSpec;

use super::controller_title;

fn cols(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| (*s).to_owned()).collect()
}

fn num(v: f64, unit: &str, digits: u8) -> Cell {
    Cell::number(v, unit, digits)
}

fn opt(v: Option<f64>, unit: &str, digits: u8, none: &str) -> Cell {
    v.map_or_else(|| Cell::text(none), |v| num(v, unit, digits))
}

/// Scenario-model and rig-model frequencies with the rig model's damping ratios.
pub fn frequencies(r: &StudyResult) -> Table {
    let rig = &r.rig_model;
    let mut t = Table::new(
        "Natural frequencies: the scenario's model about the reference, and the rig's reduced model",
        cols(&["Mode", "Scenario model f", "Rig model f", "Rig model ζ"]),
    );
    for k in 0..r.modes_hz.len().max(rig.frequencies_hz.len()) {
        t.rows.push(vec![
            Cell::text((k + 1).to_string()),
            opt(r.modes_hz.get(k).copied(), "Hz", 5, "—"),
            opt(rig.frequencies_hz.get(k).copied(), "Hz", 5, "—"),
            opt(rig.damping_ratios.get(k).copied(), "", 4, "—"),
        ]);
    }
    t
}

fn gain_row(name: &str, g: &PidSpec) -> Vec<Cell> {
    vec![
        Cell::text(name),
        num(g.gains.kp, "V/mm", 4),
        num(g.gains.ki, "V/(mm·s)", 4),
        num(g.gains.kd, "V·s/mm", 4),
        if g.filter_n_rad_s.is_finite() {
            num(g.filter_n_rad_s, "rad/s", 4)
        } else {
            Cell::text("none")
        },
        match &g.rolloff {
            Some(r) => Cell::text(format!(
                "low-pass f_r = {:.4} Hz, ζ_r = {:.4}",
                r.frequency_hz, r.damping_ratio
            )),
            None => Cell::text("none (the paper's PID)"),
        },
    ]
}

/// The PID gains.
pub fn gains(r: &StudyResult) -> Table {
    let c = &r.controllers;
    Table::new(
        "PID gains (on the laser displacement in mm, output at the DAQ in V)",
        cols(&[
            "Controller",
            "Kp",
            "Ki",
            "Kd",
            "Derivative filter N",
            "Roll-off on the error",
        ]),
    )
    .with_row(gain_row("initial PID (from H(s))", &c.initial_pid))
    .with_row(gain_row("tuned PID (GA)", &c.tuned_pid))
}

/// The GA's outcome.
pub fn ga(r: &StudyResult) -> Table {
    let ga = &r.tuning.ga;
    let unit = super::model_figures::objective_unit(r);
    Table::new(
        format!("GA on the reduced model ({unit})"),
        cols(&["Quantity", "Value"]),
    )
    .with_row(vec![
        Cell::text("initial PID's objective"),
        num(ga.initial_objective, "", 5),
    ])
    .with_row(vec![
        Cell::text("tuned PID's objective"),
        num(ga.objective, "", 5),
    ])
    .with_row(vec![
        Cell::text("generations (the initial one included)"),
        Cell::text(ga.history.len().to_string()),
    ])
    .with_row(vec![
        Cell::text("evaluations"),
        Cell::text(ga.evaluations.to_string()),
    ])
    .with_row(vec![
        Cell::text("initial gains within the bounds"),
        Cell::text(if ga.initial_within_bounds {
            "yes"
        } else {
            "no (clamped seed)"
        }),
    ])
}

/// One row per test and controller.
pub fn tests(r: &StudyResult, labels: &super::names::Labels) -> Table {
    let mut t = Table::new(
        "Tests on the reduced model (reductions against no control in the same test)",
        cols(&[
            "Test",
            "Controller",
            "Settling time",
            "Residual envelope",
            "Residual √2·RMS",
            "Peak voltage",
            "Peak power",
            "Clamped samples",
            "Sensor clipped samples",
            "Settling reduction",
            "Envelope reduction",
            "RMS reduction",
            "f₁ peak reduction",
        ]),
    );
    for s in &r.tests {
        t.rows.push(test_row(s, labels.test(s.test_index)));
    }
    t
}

fn test_row(s: &TestSummary, label: &str) -> Vec<Cell> {
    let red = s.reduction.as_ref();
    let settling = match (&s.metrics.settling, s.settling_time_s) {
        (None, _) => Cell::text("—"),
        (Some(_), Some(v)) => num(v, "s", 4),
        (Some(_), None) => Cell::text("not settled"),
    };
    vec![
        Cell::text(label),
        Cell::text(controller_title(&s.controller)),
        settling,
        num(1e3 * s.residual_amplitude_m, "mm", 4),
        num(1e3 * s.residual_rms_amplitude_m, "mm", 4),
        num(s.peak_voltage_v, "V", 4),
        num(s.peak_power_w, "W", 3),
        Cell::text(s.clamped_samples.to_string()),
        Cell::text(s.metrics.sensor_clipped_samples.to_string()),
        opt(red.and_then(|c| c.settling_reduction_percent), "%", 3, "—"),
        opt(red.map(|c| c.residual_envelope_reduction_percent), "%", 3, "—"),
        opt(red.map(|c| c.residual_rms_reduction_percent), "%", 3, "—"),
        opt(red.map(|c| c.first_mode_peak_reduction_db), "dB", 3, "—"),
    ]
}

/// The study's targets.
pub fn checks(r: &StudyResult) -> Table {
    let mut t = Table::new(
        "Checks of the study's targets",
        cols(&["Check", "Target", "Value", "Result", "Detail"]),
    );
    for c in &r.checks {
        t.rows.push(vec![
            Cell::text(&c.name),
            Cell::text(&c.target),
            opt(c.value, "", 4, "—"),
            Cell::text(if c.passed { "pass" } else { "FAIL" }),
            Cell::text(&c.detail),
        ]);
    }
    t
}

fn metric_rows(m: &TestMetrics) -> [(String, f64, &'static str); 5] {
    [
        (
            "settling time".to_owned(),
            m.settling.as_ref().and_then(|s| s.time_s).unwrap_or(f64::NAN),
            "s",
        ),
        ("residual envelope".to_owned(), m.residual.envelope_mean_mm, "mm"),
        ("residual √2·RMS".to_owned(), m.residual.rms_sqrt2_mm, "mm"),
        ("peak voltage".to_owned(), m.peak_actuator_deviation_v, "V"),
        ("first-mode peak".to_owned(), m.first_mode.amplitude_mm, "mm"),
    ]
}

/// The tuned PID on the reduced and on the full model.
pub fn confirmation(c: &Confirmation) -> Table {
    let mut t = Table::new(
        "The tuned PID in the same free test on the reduced and on the full nonlinear model",
        cols(&["Quantity", "Reduced model", "Full model"]),
    );
    for ((name, reduced, unit), (_, full, _)) in metric_rows(&c.reduced).into_iter().zip(metric_rows(&c.full))
    {
        let cell = |v: f64| {
            if v.is_nan() {
                Cell::text("not settled")
            } else {
                num(v, unit, 4)
            }
        };
        t.rows.push(vec![Cell::text(name), cell(reduced), cell(full)]);
    }
    t.rows.push(vec![
        Cell::text("settling difference (full − reduced)/reduced"),
        Cell::Empty,
        opt(c.settling_difference_percent, "%", 3, "—"),
    ]);
    t.rows.push(vec![
        Cell::text("largest |displacement difference| / peak"),
        Cell::Empty,
        num(
            c.max_displacement_difference_m / c.peak_displacement_m.max(f64::MIN_POSITIVE),
            "",
            3,
        ),
    ]);
    t.rows.push(vec![
        Cell::text("wall time of the full-model run"),
        Cell::Empty,
        num(c.full_model_wall_s, "s", 3),
    ]);
    t
}

/// What the rated window allows against the exciter's sine at f₁.
pub fn authority(r: &StudyResult) -> Table {
    let a = &r.authority;
    let mut t = Table::new(
        "Control authority at the first frequency",
        cols(&["Quantity", "Value"]),
    );
    for (k, g) in a.actuator_gain_m_per_v.iter().enumerate() {
        let name = r
            .rig_model
            .actuators
            .get(k)
            .cloned()
            .unwrap_or_else(|| format!("actuator {k}"));
        t.rows.push(vec![
            Cell::text(format!("|laser / {name} voltage|")),
            num(*g, "m/V", 4),
        ]);
    }
    for (name, v, unit) in [
        ("|laser / exciter voltage|", a.exciter_gain_m_per_v, "m/V"),
        (
            "actuator amplitude the window allows",
            a.actuator_amplitude_v,
            "V",
        ),
        ("exciter amplitude of the sine test", a.exciter_amplitude_v, "V"),
        ("authority ratio Σ|Ga|·Va / (|Ge|·Ve)", a.ratio, ""),
    ] {
        t.rows.push(vec![Cell::text(name), num(v, unit, 4)]);
    }
    t
}

/// Wall time per stage.
pub fn timing(r: &StudyResult, writing_s: f64) -> Table {
    let t = &r.timing;
    let mut table = Table::new("Wall time", cols(&["Stage", "Time"]));
    for (name, v) in [
        ("model, modes, reduced model", t.model_s),
        ("calibration, identification, initial PID", t.identification_s),
        ("GA tuning", t.tuning_s),
        ("test matrix", t.tests_s),
        ("full-model confirmation", t.confirmation_s),
        ("study total", t.total_s),
        ("writing this folder (figures, CSV)", writing_s),
    ] {
        table.rows.push(vec![Cell::text(name), num(v, "s", 3)]);
    }
    table
}
