//! The sections of `report.html`: scenario and model, identification, controllers, the closed
//! loop, tests,
//! reduced vs full model, checks, authority and notes, settings and timing; each with its
//! tables and the figures written beside the page.

use crate::job::StudyResult;
use quell_report::{FigureRef, Report, Section};
use quell_rig::rig::{ControllerSpec, PidGains, PidSpec, RolloffSpec};

use super::names::Labels;
use super::{Fig, Meta, tables};

/// The figures of the report, by where they go.
pub struct Figures<'a> {
    /// Mode shapes and strain-energy maps.
    pub model: Vec<&'a Fig>,
    /// GA convergence.
    pub tuning: Vec<&'a Fig>,
    /// Open- versus closed-loop damping per mode.
    pub closed_loop: Vec<&'a Fig>,
    /// Per-test figures and the residual bars.
    pub tests: Vec<&'a Fig>,
}

fn refs(figs: &[&Fig]) -> Vec<FigureRef> {
    figs.iter().map(|f| FigureRef::new(&f.name, &f.caption)).collect()
}

/// The whole page.
pub fn report(r: &StudyResult, meta: &Meta, figs: &Figures<'_>, labels: &Labels, extra: &Extra) -> Report {
    Report {
        title: format!("Quell study: {}", r.scenario),
        sections: vec![
            model(r, meta, figs),
            identification(r),
            controllers(r, figs),
            super::closed_loop::section(r, refs(&figs.closed_loop)),
            tests(r, figs, labels, extra),
            confirmation(r),
            checks(r),
            authority(r),
            run(r, meta, extra),
        ],
    }
}

/// What the writer adds: the file list and its own wall time.
pub struct Extra {
    /// The CSV files written.
    pub csv_files: Vec<String>,
    /// Wall time of the writing before the page [s].
    pub writing_s: f64,
}

fn model(r: &StudyResult, meta: &Meta, figs: &Figures<'_>) -> Section {
    let rig = &r.rig_model;
    let mut paragraphs = Vec::new();
    if let Some(d) = &meta.description {
        paragraphs.push(format!("Scenario {}: {d}.", r.scenario));
    }
    paragraphs.push(format!(
        "The rig drives the reduced model, linearised about {}; actuators {}, exciter {}, sensors {}, laser probe {}. Uncontrolled 3 % settling estimate T_s = ln(1/0.03)/(ζ₁ω₁) = {:.3} s.",
        rig.linearization,
        list(&rig.actuators),
        if rig.exciter.is_empty() { "none" } else { &rig.exciter },
        list(&rig.sensors),
        rig.laser_probe,
        rig.settling_estimate_s
    ));
    paragraphs.push(match rig.gravity_m_s2 {
        None => "Gravity: not modelled on the rig (`[rig] gravity_m_s2` unset): no sag or \
                 stiffening from the panels' weight."
            .to_owned(),
        Some([x, y, z]) => format!(
            "Gravity: ({x}, {y}, {z}) m/s² in the model's axes on every panel's mass, in the \
             rig's equilibrium, the reduced model's linearisation and the full model."
        ),
    });
    Section {
        heading: "Scenario and model".into(),
        paragraphs,
        tables: vec![tables::frequencies(r)],
        figures: refs(&figs.model),
    }
}

fn list(items: &[String]) -> String {
    if items.is_empty() {
        "none".to_owned()
    } else {
        items.join(", ")
    }
}

/// `a₀·sⁿ + … ` as text, highest power first.
fn polynomial(c: &[f64]) -> String {
    let n = c.len();
    let terms: Vec<String> = c
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(k, v)| match n - 1 - k {
            0 => format!("{v:.6e}"),
            1 => format!("{v:.6e}·s"),
            p => format!("{v:.6e}·s^{p}"),
        })
        .collect();
    if terms.is_empty() {
        "0".to_owned()
    } else {
        terms.join(" + ")
    }
}

fn identification(r: &StudyResult) -> Section {
    let m = &r.identified;
    let wn = m.natural_frequency_rad_s;
    let gain = match (m.transfer_num.last(), m.transfer_den.last()) {
        (Some(b), Some(a)) if *a != 0.0 => b / a,
        _ => f64::NAN,
    };
    let mut paragraphs = vec![
        format!(
            "From the simulated free decay of the rig's measurement without control (all-peaks fit): ζ = {:.5} (standard error {:.5}), damped frequency f = {:.5} Hz, ωn = {wn:.5} rad/s.",
            m.damping_ratio, m.damping_ratio_std_error, m.frequency_hz
        ),
        format!(
            "H(s) = K·ωn²/(s² + 2ζωn·s + ωn²) with K = {gain:.6} (DC gain), ωn² = {:.6}, 2ζωn = {:.6}; as identified: H(s) = ({}) / ({}).",
            wn * wn,
            2.0 * m.damping_ratio * wn,
            polynomial(&m.transfer_num),
            polynomial(&m.transfer_den)
        ),
    ];
    if let Some(c) = &r.calibration {
        paragraphs.push(format!(
            "MFC sensor calibration at {:.4} Hz: {:.5} mm/V from the model (sign and scale of the \
             mode's sensor-to-laser coupling through the divider chain); the sine test against the \
             laser measured {:.5} mm/V ({:+.2} % from the model), phase {:+.2}° relative to the \
             displacement.",
            c.frequency_hz,
            c.mm_per_v,
            c.measured_mm_per_v,
            100.0 * (c.measured_mm_per_v / c.mm_per_v - 1.0),
            c.phase_deg
        ));
    }
    paragraphs.extend(m.warnings.iter().map(|w| format!("Identification warning: {w}")));
    Section {
        heading: "Identification".into(),
        paragraphs,
        ..Section::default()
    }
}

/// The roll-off in words.
pub(super) fn rolloff_text(r: &RolloffSpec) -> String {
    format!(
        "after a low-pass roll-off ω_r²/(s² + 2ζ_r·ω_r·s + ω_r²) on the error, f_r = {:.4} Hz, ζ_r = {:.4}",
        r.frequency_hz, r.damping_ratio
    )
}

fn spec_text(spec: &ControllerSpec) -> String {
    match *spec {
        ControllerSpec::None => "no control".to_owned(),
        ControllerSpec::Pid(PidSpec {
            gains: PidGains { kp, ki, kd },
            filter_n_rad_s,
            rolloff,
        }) => {
            let pid = format!(
                "PID Kp = {kp} V/mm, Ki = {ki} V/(mm·s), Kd = {kd} V·s/mm, N = {filter_n_rad_s:.4} rad/s"
            );
            match rolloff {
                Some(r) => format!("{pid}, {}", rolloff_text(&r)),
                None => pid,
            }
        }
        ControllerSpec::VelocityFeedback { gain, cutoff_rad_s } => {
            format!(
                "velocity feedback u = −g·ωc·s/(s + ωc)·y, g = {gain} V·s/mm, ωc = {cutoff_rad_s:.4} rad/s"
            )
        }
        ControllerSpec::Ppf {
            gain,
            frequency_rad_s,
            damping_ratio,
        } => format!(
            "positive position feedback u = g·ωf²/(s² + 2ζf·ωf·s + ωf²)·y, g = {gain} V/mm, ωf = {frequency_rad_s:.4} rad/s, ζf = {damping_ratio}"
        ),
    }
}

fn controllers(r: &StudyResult, figs: &Figures<'_>) -> Section {
    let c = &r.controllers;
    let margin = c
        .initial_phase_margin_deg
        .map_or_else(|| "not defined".to_owned(), |m| format!("{m:.2}°"));
    let mut paragraphs = vec![format!(
        "The initial PID is designed on H(s) for the target phase margin: crossover ωc = {:.4} rad/s, phase margin achieved {margin}. The GA then tunes (Kp, Ki, Kd) on the reduced model's free test ({}).",
        c.initial_crossover_rad_s,
        super::time_figures::describe(&r.tuning.test, r.rig.exciter.frequency_hz)
    )];
    let gain = r.rig.amplifier.gain_v_per_v;
    paragraphs.push(format!(
        "Units. The PID reads the laser displacement error in mm and writes the DAQ command in V: Kp in V/mm, Ki in V/(mm·s), Kd in V·s/mm. Each DAQ volt reaches every actuator patch as {gain} V (the amplifier's gain, with the actuator's polarity), so at the patches Kp is {gain}·Kp V per mm. The initial design takes H(s) with unit static gain in mm per DAQ volt, the paper's Simulink units (mm, set point r = 125 mm in Eq. 80); the rig model's static gain from the DAQ command to the feedback signal is {:.4} mm/V.",
        c.loop_static_gain_mm_per_v
    ));
    if let Some(rolloff) = &c.tuned_pid.rolloff {
        paragraphs.push(format!(
            "The tuned controller is the PID {} (tuning.rolloff): the GA tunes Kp, Ki, Kd with the filter in the loop. The initial PID has no roll-off.",
            rolloff_text(rolloff)
        ));
    }
    paragraphs.extend(
        c.extra
            .iter()
            .map(|e| format!("Extra law {}: {}.", e.name, spec_text(&e.spec))),
    );
    Section {
        heading: "Controllers".into(),
        paragraphs,
        tables: vec![tables::gains(r), tables::ga(r)],
        figures: refs(&figs.tuning),
    }
}

fn tests(r: &StudyResult, figs: &Figures<'_>, labels: &Labels, extra: &Extra) -> Section {
    let files = extra
        .csv_files
        .iter()
        .filter(|f| !f.ends_with("_fft.csv") && !f.ends_with("_psd.csv"))
        .count();
    Section {
        heading: "Tests".into(),
        paragraphs: vec![
            format!(
                "Every test with every controller on the reduced model, control from t = 0 (sine, noise) or from the release (free). The time series are in {files} CSV files beside this page (TEST_CONTROLLER.csv), the spectra in TEST_fft.csv and TEST_psd.csv."
            ),
            format!(
                "Settling-time definition: {}.",
                r.settling_definition.trim_end_matches('.')
            ),
        ],
        tables: vec![tables::tests(r, labels)],
        figures: refs(&figs.tests),
    }
}

fn confirmation(r: &StudyResult) -> Section {
    match &r.confirmation {
        Some(c) => Section {
            heading: "Reduced vs full model".into(),
            paragraphs: vec![format!(
                "The tuned PID in the same free test ({}) on the reduced model and on the full nonlinear FE model (generalized-α at the biased equilibrium). Only the metrics are kept: the job does not return the two records, so no time-domain overlay is drawn.",
                super::time_figures::describe(&c.test, r.rig.exciter.frequency_hz)
            )],
            tables: vec![tables::confirmation(c)],
            ..Section::default()
        },
        None => Section {
            heading: "Reduced vs full model".into(),
            paragraphs: vec!["Not run (tuning.confirm = false or --no-confirm).".into()],
            ..Section::default()
        },
    }
}

fn checks(r: &StudyResult) -> Section {
    let passed = r.checks.iter().filter(|c| c.passed).count();
    Section {
        heading: "Checks".into(),
        paragraphs: vec![format!("{passed} of {} checks pass.", r.checks.len())],
        tables: vec![tables::checks(r)],
        ..Section::default()
    }
}

fn authority(r: &StudyResult) -> Section {
    let mut paragraphs = vec![format!(
        "Above 1, the actuators within their rated window can cancel the sine disturbance at f₁; the ratio is {:.3}.",
        r.authority.ratio
    )];
    if r.notes.is_empty() {
        paragraphs.push("No notes.".into());
    }
    paragraphs.extend(
        r.notes
            .iter()
            .map(|n| format!("Note: {}.", n.trim_end_matches('.'))),
    );
    Section {
        heading: "Authority and notes".into(),
        paragraphs,
        tables: vec![tables::authority(r)],
        ..Section::default()
    }
}

fn run(r: &StudyResult, meta: &Meta, extra: &Extra) -> Section {
    let o = &meta.overrides;
    let show = |v: Option<usize>| v.map_or_else(|| "scenario's".to_owned(), |v| v.to_string());
    Section {
        heading: "Run and timing".into(),
        paragraphs: vec![
            format!(
                "quell {}; command line: {}",
                meta.quell_version, meta.command_line
            ),
            format!(
                "Overrides: population {}, generations {}, confirmation {}, threads {}. summary.json holds every number of this page.",
                show(o.population),
                show(o.generations),
                o.confirm.map_or("scenario's".to_owned(), |c| c.to_string()),
                meta.threads.map_or("one per core".to_owned(), |t| t.to_string())
            ),
        ],
        tables: vec![tables::timing(r, extra.writing_s)],
        ..Section::default()
    }
}
