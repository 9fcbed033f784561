//! Gravity on the rig (`[rig] gravity_m_s2`, issue #13 "Build"): it reaches the rig's
//! equilibrium, the reduced model's linearisation and the full nonlinear plant.
//!
//! References:
//! - Tension stiffening of a hanging cantilever (clamp at the top, gravity along the span away
//!   from it): to first order in g, perturbation theory on the Euler–Bernoulli first mode φ
//!   (β₁L = 1.8751) gives Δ(ω₁²) = g·∫₀ᴸ(L − x)φ′² dx / ∫₀ᴸφ² dx = 1.57088·g/L (the integral
//!   evaluated by quadrature of the closed-form mode, 2·10⁵ intervals). The board is a plate
//!   with patches near the clamp, not a uniform beam; 3 % of the shift covers the second-order
//!   term and that non-uniformity.
//! - The full model is a different code path (the nonlinear integrator about its own static
//!   equilibrium): released after a sine excitation at the rig's f₁, it must vibrate at the
//!   reduced model's gravity-loaded f₁ within 1 % (the hanging shift is 5 %, so a full model
//!   that missed gravity fails).

use quell_rig::protocol::{TestKind, run_test};
use quell_scenario::{Scenario, embedded, value_from_text};
use quell_study::job::study_rig;

const HANGING: [f64; 3] = [9.81, 0.0, 0.0];

fn board(gravity: Option<[f64; 3]>) -> Scenario {
    let s = Scenario::from_toml_str(embedded::get("single-board").unwrap(), "single-board").unwrap();
    match gravity {
        None => s,
        Some(g) => s
            .with_values(
                &[("rig.gravity_m_s2".into(), value_from_text(&format!("{g:?}")))],
                "gravity",
            )
            .unwrap(),
    }
}

fn first_frequency_hz(gravity: Option<[f64; 3]>) -> f64 {
    study_rig(&board(gravity)).unwrap().reduced().frequencies_hz[0]
}

#[test]
fn a_hanging_board_stiffens_as_its_weight_tensions_it() {
    let length_m = 0.66;
    let (f0, fg) = (first_frequency_hz(None), first_frequency_hz(Some(HANGING)));
    let w2 = |f: f64| (std::f64::consts::TAU * f).powi(2);
    let shift = w2(fg) - w2(f0);
    let expected = 1.57088 * HANGING[0] / length_m;
    eprintln!("f₁ {f0:.5} → {fg:.5} Hz: Δω² {shift:.3} vs {expected:.3} (rad/s)²");
    assert!((shift / expected - 1.0).abs() < 0.03, "Δω² {shift} vs {expected}");
}

#[test]
fn the_full_model_vibrates_at_the_gravity_loaded_first_frequency() {
    let rig = study_rig(&board(Some(HANGING))).unwrap();
    let f_reduced = rig.reduced().frequencies_hz[0];
    let mut full = rig.full_rig().unwrap();
    let test = TestKind::Free {
        excite_cycles: 10,
        record_s: 9.0,
    };
    let record = run_test(&mut full, &test, None).unwrap();
    let release = record.release_index.unwrap();
    let fs = record.sample_rate_hz;
    // Upward zero crossings of the first 4 s of the decay (later the laser's 25 µm noise
    // makes spurious crossings), interpolated between samples.
    let start = release + fs as usize / 2;
    let y = &record.laser_mm[start..start + 4 * fs as usize];
    let crossings: Vec<f64> = (1..y.len())
        .filter(|&k| y[k - 1] < 0.0 && y[k] >= 0.0)
        .map(|k| (k - 1) as f64 + y[k - 1] / (y[k - 1] - y[k]))
        .collect();
    assert!(crossings.len() >= 8, "{} crossings", crossings.len());
    let period_samples = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let f_full = fs / period_samples;
    let f_no_gravity = first_frequency_hz(None);
    eprintln!("full model {f_full:.5} Hz, reduced {f_reduced:.5} Hz (no gravity {f_no_gravity:.5} Hz)");
    assert!((f_full / f_reduced - 1.0).abs() < 0.01);
    assert!((f_full / f_no_gravity - 1.0).abs() > 0.03);
}

#[test]
fn rig_gravity_must_have_three_finite_components() {
    let base = embedded::get("single-board").unwrap();
    for (value, wanted) in [
        ("[0.0, 0.0, nan]", "rig.gravity_m_s2"),
        ("[0.0, 9.81]", "gravity_m_s2"),
    ] {
        let text = format!("{base}\n[rig]\ngravity_m_s2 = {value}\n");
        let message = Scenario::from_toml_str(&text, "g.toml").unwrap_err().to_string();
        eprintln!("{message}");
        assert!(
            message.contains(wanted) && message.contains("g.toml"),
            "{message}"
        );
    }
}
