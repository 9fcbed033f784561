//! Issue 13: the tuned controller stays stable, with margins, on plants it was not tuned on.
//! The single board's study tunes its controller (the PID with the board's roll-off, a small
//! GA, no full-model confirmation) on the embedded model; the same controller is then closed
//! on the sampled loop (`analyze_controller`: every retained mode, DAQ delay and hold) of
//! plants the GA never saw: the panel 10 % thinner and 10 % thicker (every frequency moves by
//! about ±10 %), 1 % modal damping above the first mode instead of the Rayleigh split's
//! 4–39 %, one more sample of DAQ delay, and 16 retained modes instead of 10. Each loop must be
//! stable with the margins, at least 6 dB of gain margin and 30° of phase margin.

use quell_rig::rig::{ControllerSpec, analyze_controller};
use quell_scenario::{RobustSettings, Scenario, embedded};
use quell_study::job::{JobConfig, draw, perturbed, run_study, study_rig};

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

/// Issue 13, `[tuning.robust]`: the GA scores every candidate on the nominal single board and
/// three sampled plants (seed 1: thickness and moduli ±5 %, hinge springs ±20 %, damping
/// ±30 %, up to one extra sample of DAQ delay, the defaults), worst case; the tuned controller
/// is then closed on four held-out samples of the same spreads drawn with another seed (2),
/// plants the GA never saw. Each loop must be stable with the margins, at least 6 dB of
/// gain margin and 30° of phase margin.
#[test]
fn a_controller_tuned_over_sampled_plants_keeps_its_margins_on_held_out_samples() {
    let mut scenario = with(&[
        ("tuning.robust.samples", 3.into()),
        ("tuning.robust.seed", 1.into()),
        ("tuning.robust.aggregate", "worst".into()),
    ]);
    let robust = scenario.study.tuning.robust;
    assert_eq!(robust.samples, 3);
    let config = JobConfig {
        population: Some(12),
        generations: Some(8),
        confirm: Some(false),
        ..JobConfig::default()
    };
    let r = run_study(&scenario, &config, &|_| {}).expect("the study runs");
    assert_eq!(r.tuning.ga.tuned_terms.len(), 4, "nominal + 3 sampled plants");
    let spec = ControllerSpec::Pid(r.controllers.tuned_pid);
    eprintln!(
        "robust-tuned controller: {spec:?}, terms {:?}",
        r.tuning.ga.tuned_terms
    );
    let held_out = RobustSettings { seed: 2, ..robust };
    scenario.study.tuning.robust = RobustSettings::default();
    for k in 0..4 {
        let d = draw(&held_out, k);
        assert_ne!(d, draw(&robust, k), "another seed draws other plants");
        for (f, spread) in [
            (d.thickness, 0.05),
            (d.modulus, 0.05),
            (d.hinge_stiffness, 0.2),
            (d.damping, 0.3),
        ] {
            assert!((f - 1.0).abs() <= spread, "{d:?}");
        }
        let plant = perturbed(&scenario, &d);
        let sr = study_rig(&plant).expect("the sampled plant builds");
        let mut rig = sr.rig.config().clone();
        rig.daq.delay_samples += d.extra_delay_samples;
        let (model, _) = sr
            .reduced()
            .plant_model(&plant.study.rig.laser_probe)
            .expect("plant model");
        let s = analyze_controller(&rig, &model, &spec)
            .expect("the loop is analysed")
            .expect("a controller");
        eprintln!(
            "held-out sample {k} {d:?}: stable {}, ρ {:.6}, GM {:?} dB, PM {:?}°",
            s.stable, s.spectral_radius, s.gain_margin_db, s.phase_margin_deg
        );
        assert!(s.stable, "sample {k}: {s:?}");
        assert!(s.gain_margin_db.is_none_or(|g| g >= 6.0), "sample {k}: {s:?}");
        assert!(s.phase_margin_deg.is_none_or(|p| p >= 30.0), "sample {k}: {s:?}");
    }
}

#[test]
fn a_robust_spread_outside_its_range_is_rejected_by_key() {
    let v = vec![("tuning.robust.thickness".to_owned(), toml::Value::from(1.5))];
    let e = board().with_values(&v, "robust_loop").unwrap_err().to_string();
    assert!(e.contains("tuning.robust.thickness"), "{e}");
    let v = vec![("tuning.robust.aggregate".to_owned(), toml::Value::from("median"))];
    let e = board().with_values(&v, "robust_loop").unwrap_err().to_string();
    assert!(e.contains("tuning.robust.aggregate"), "{e}");
}
