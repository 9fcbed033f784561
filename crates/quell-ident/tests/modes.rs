//! Matrix-pencil identification of two modes from one synthetic free decay.

use quell_ident::{PencilConfig, identify_modes};
use quell_signal::white_noise;
use std::f64::consts::PI;

const FS: f64 = 1000.0;

fn record(modes: &[(f64, f64, f64, f64)], offset: f64, noise: f64, seconds: f64, seed: u64) -> Vec<f64> {
    let n = (seconds * FS) as usize;
    let e = white_noise(noise, n, seed);
    (0..n)
        .map(|i| {
            let t = i as f64 / FS;
            let sum: f64 = modes
                .iter()
                .map(|&(a, f_d, zeta, phase)| {
                    let wd = 2.0 * PI * f_d;
                    let wn = wd / (1.0 - zeta * zeta).sqrt();
                    a * (-zeta * wn * t).exp() * (wd * t + phase).cos()
                })
                .sum();
            sum + offset + e[i]
        })
        .collect()
}

/// Noise-free: the pencil poles are exact for a sum of damped exponentials (the model is
/// exact and block averaging preserves poles), so f, ζ, amplitude and phase come back to
/// 1e-6 relative. Reference: the generating values.
#[test]
fn clean_two_mode_record_is_recovered_exactly() {
    let truth = [(1.0, 2.688, 0.023, 0.3), (0.3, 7.7, 0.012, -1.0)];
    let x = record(&truth, 0.5, 0.0, 8.0, 0);
    let modes = identify_modes(&x, FS, &PencilConfig::default()).unwrap();
    assert_eq!(modes.len(), 2);
    for (m, &(a, f, z, p)) in modes.iter().zip(&truth) {
        assert!((m.frequency_hz / f - 1.0).abs() < 1e-6, "{m:?}");
        assert!((m.damping_ratio / z - 1.0).abs() < 1e-5, "{m:?}");
        assert!((m.amplitude / a - 1.0).abs() < 1e-5, "{m:?}");
        assert!((m.phase_rad - p).abs() < 1e-5, "{m:?}");
    }
}

/// With 2 % white noise (of the first mode's initial amplitude): first mode f within 0.2 %,
/// ζ within 5 %; the weaker second mode f within 0.5 %, ζ within 15 %, over several seeds.
/// Reference: the generating values; tolerances a few times the seed-to-seed scatter.
#[test]
fn noisy_two_mode_record_gives_both_modes() {
    let truth = [(1.0, 2.688, 0.023, 0.3), (0.3, 7.7, 0.012, -1.0)];
    for seed in 1..=4 {
        let x = record(&truth, 0.5, 0.02, 8.0, seed);
        let modes = identify_modes(&x, FS, &PencilConfig::default()).unwrap();
        println!("seed {seed}: {modes:?}");
        assert_eq!(modes.len(), 2);
        let (m1, m2) = (modes[0], modes[1]);
        assert!((m1.frequency_hz / 2.688 - 1.0).abs() < 0.002, "{m1:?}");
        assert!((m1.damping_ratio / 0.023 - 1.0).abs() < 0.05, "{m1:?}");
        assert!((m2.frequency_hz / 7.7 - 1.0).abs() < 0.005, "{m2:?}");
        assert!((m2.damping_ratio / 0.012 - 1.0).abs() < 0.15, "{m2:?}");
    }
}
