//! Issue 13's must-hold on realistic damping: the single board with ζ = 0.023 at f₁ and 1–1.3 %
//! in modes 2–4, as real panels show (the embedded board's Rayleigh split gives 0.04–0.39
//! there), both as the Rayleigh pair α = 0.651 1/s, β = 1.41e-4 s and as modal damping
//! ζ₁ = 0.023, ζ = 0.01 for the other modes. On each, `run_study` converges, the tuned
//! controller (the board's PID with its roll-off, a small GA, no full-model confirmation)
//! settles the free test to at most 40 % of the uncontrolled time, its noise and sine
//! residuals are no larger than without control, and its sampled loop is stable with GM ≥ 6 dB
//! and PM ≥ 30°. The thresholds are the issue's, written here as literals.

use quell_scenario::{Scenario, embedded};
use quell_study::job::{ControllerId, JobConfig, StudyResult, TestSummary, run_study};

const EMBEDDED_DAMPING: &str = r#"[damping]
kind = "rayleigh"
zeta = 0.023
frequency_hz = 2.3605
split = "mass-and-stiffness"
"#;

/// The single board with its `[damping]` table replaced by `damping`.
fn single_board_with(damping: &str) -> Scenario {
    let text = embedded::get("single-board").expect("embedded scenario");
    assert!(
        text.contains(EMBEDDED_DAMPING),
        "the embedded board's damping table changed"
    );
    let text = text.replace(EMBEDDED_DAMPING, damping);
    Scenario::from_toml_str(&text, "single-board (realistic damping)").expect("valid scenario")
}

fn study(scenario: &Scenario) -> StudyResult {
    let config = JobConfig {
        population: Some(16),
        generations: Some(12),
        confirm: Some(false),
        ..JobConfig::default()
    };
    run_study(scenario, &config, &|_| {}).expect("the study runs")
}

fn summary<'a>(r: &'a StudyResult, test: &str, controller: ControllerId) -> &'a TestSummary {
    r.tests
        .iter()
        .find(|s| s.test == test && s.controller == controller)
        .unwrap_or_else(|| panic!("no {test}/{controller} run"))
}

fn assert_damped(r: &StudyResult, label: &str) {
    let ratios = &r.rig_model.damping_ratios;
    eprintln!("{label}: rig model ζ {ratios:?}");
    let (none, tuned) = (
        summary(r, "free", ControllerId::None),
        summary(r, "free", ControllerId::TunedPid),
    );
    let t_none = none.settling_time_s.expect("the uncontrolled decay settles");
    let t_tuned = tuned.settling_time_s.expect("the tuned controller settles");
    eprintln!("{label}: settling tuned {t_tuned:.3} s vs uncontrolled {t_none:.3} s");
    assert!(t_tuned <= 0.4 * t_none, "{label}: {t_tuned} vs {t_none} s");
    for test in ["noise", "sine"] {
        let (n, t) = (
            summary(r, test, ControllerId::None),
            summary(r, test, ControllerId::TunedPid),
        );
        eprintln!(
            "{label}: {test} residual tuned {:.4} mm vs uncontrolled {:.4} mm",
            1e3 * t.residual_amplitude_m,
            1e3 * n.residual_amplitude_m
        );
        assert!(
            t.residual_amplitude_m <= n.residual_amplitude_m,
            "{label}: {test}"
        );
    }
    let s = &r
        .closed_loop
        .iter()
        .find(|l| l.controller == ControllerId::TunedPid)
        .expect("the tuned loop")
        .summary;
    eprintln!(
        "{label}: GM {:?} dB, PM {:?}°, modes {:?}",
        s.gain_margin_db, s.phase_margin_deg, s.modes
    );
    assert!(s.stable, "{label}: {s:?}");
    assert!(s.gain_margin_db.is_none_or(|g| g >= 6.0), "{label}: {s:?}");
    assert!(s.phase_margin_deg.is_none_or(|p| p >= 30.0), "{label}: {s:?}");
}

#[test]
fn the_single_board_with_a_realistic_rayleigh_pair_is_damped_by_the_tuned_controller() {
    let r = study(&single_board_with(
        "[damping]\nkind = \"rayleigh\"\nalpha_per_s = 0.651\nbeta_s = 1.41e-4\n",
    ));
    // The pair gives ζ(ω) = α/(2ω) + βω/2: 0.023 at f₁ and 0.010–0.013 in modes 2–4.
    let z = &r.rig_model.damping_ratios;
    assert!((z[0] - 0.023).abs() < 0.001, "{z:?}");
    assert!(z[1..4].iter().all(|&x| (0.0095..=0.0135).contains(&x)), "{z:?}");
    assert_damped(&r, "rayleigh α 0.651, β 1.41e-4");
}

#[test]
fn the_single_board_with_one_percent_modal_damping_above_the_first_mode_is_damped() {
    let r = study(&single_board_with(
        "[damping]\nkind = \"modal\"\nzeta_per_mode = [0.023, 0.01]\n",
    ));
    let z = &r.rig_model.damping_ratios;
    assert!(
        (z[0] - 0.023).abs() < 1e-9 && z[1..].iter().all(|&x| (x - 0.01).abs() < 1e-9),
        "{z:?}"
    );
    assert_damped(&r, "modal 0.023, 0.01");
}
