//! Issue 13: the tuned controller stays stable, with margins, on plants it was not tuned on.
//! The single board's study tunes its controller (the PID with the board's roll-off, a small
//! GA, no full-model confirmation) on the embedded model; the same controller is then closed
//! on the sampled loop (`analyze_controller`: every retained mode, DAQ delay and hold) of
//! plants the GA never saw: the panel 10 % thinner and 10 % thicker (every frequency moves by
//! about ±10 %), 1 % modal damping above the first mode instead of the Rayleigh split's
//! 4–39 %, one more sample of DAQ delay, and 16 retained modes instead of 10. Each loop must be
//! stable with the margins, at least 6 dB of gain margin and 30° of phase margin.

use quell_rig::rig::{ControllerSpec, analyze_controller};
use quell_scenario::{Scenario, embedded};
use quell_study::job::{JobConfig, run_study, study_rig};

fn board() -> Scenario {
    Scenario::from_toml_str(embedded::get("single-board").expect("embedded"), "single-board")
        .expect("valid scenario")
}

/// The study's tuned controller on the embedded board.
fn tuned() -> ControllerSpec {
    let config = JobConfig {
        population: Some(16),
        generations: Some(12),
        confirm: Some(false),
        ..JobConfig::default()
    };
    let r = run_study(&board(), &config, &|_| {}).expect("the study runs");
    ControllerSpec::Pid(r.controllers.tuned_pid)
}

fn with(values: &[(&str, toml::Value)]) -> Scenario {
    let v: Vec<(String, toml::Value)> = values.iter().map(|(k, v)| ((*k).to_owned(), v.clone())).collect();
    board().with_values(&v, "robust_loop").expect("valid override")
}

#[test]
fn the_tuned_controller_keeps_stability_and_margins_on_plants_it_was_not_tuned_on() {
    let spec = tuned();
    eprintln!("tuned controller: {spec:?}");
    let t0 = board().panels[0].thickness_m;
    let modal = {
        let text = embedded::get("single-board").expect("embedded").replace(
            "[damping]\nkind = \"rayleigh\"\nzeta = 0.023\nfrequency_hz = 2.3605\nsplit = \"mass-and-stiffness\"\n",
            "[damping]\nkind = \"modal\"\nzeta_per_mode = [0.023, 0.01]\n",
        );
        Scenario::from_toml_str(&text, "single-board (modal 1 %)").expect("valid")
    };
    let cases: Vec<(&str, Scenario, usize)> = vec![
        (
            "thickness −10 %",
            with(&[("panels[0].thickness_m", (0.9 * t0).into())]),
            0,
        ),
        (
            "thickness +10 %",
            with(&[("panels[0].thickness_m", (1.1 * t0).into())]),
            0,
        ),
        ("modal damping 0.023, then 0.01", modal, 0),
        ("one more sample of delay", board(), 1),
        (
            "16 retained modes",
            with(&[("analysis.modes", 16.into()), ("plant.modes", 16.into())]),
            0,
        ),
    ];
    for (label, scenario, extra_delay) in cases {
        let sr = study_rig(&scenario).expect("the plant builds");
        let mut config = sr.rig.config().clone();
        config.daq.delay_samples += extra_delay;
        let (plant, _) = sr
            .reduced()
            .plant_model(&scenario.study.rig.laser_probe)
            .expect("plant model");
        let s = analyze_controller(&config, &plant, &spec)
            .expect("the loop is analysed")
            .expect("a controller");
        eprintln!(
            "{label}: stable {}, ρ {:.6}, GM {:?} dB, PM {:?}°, ζ open→closed {:?}",
            s.stable,
            s.spectral_radius,
            s.gain_margin_db,
            s.phase_margin_deg,
            s.modes
                .iter()
                .map(|m| format!(
                    "{:.2} Hz {:.4}→{:.4}",
                    m.open_frequency_hz, m.open_damping_ratio, m.closed_damping_ratio
                ))
                .collect::<Vec<_>>()
        );
        assert!(s.stable, "{label}: {s:?}");
        assert!(s.gain_margin_db.is_none_or(|g| g >= 6.0), "{label}: {s:?}");
        assert!(s.phase_margin_deg.is_none_or(|p| p >= 30.0), "{label}: {s:?}");
    }
}
