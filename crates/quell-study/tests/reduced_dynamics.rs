//! Full nonlinear model against the reduced model in time: the single board (with Rayleigh
//! damping ζ = 0.023 at 2.36 Hz) driven by a smoothly started sine on actuator act-root-1,
//! integrated by generalized-α (dt = 1 ms, ρ∞ = 0.9, 5 s) with `Drive::deviation_v` set at
//! every step, against the 10-mode reduced model (static correction on) stepped by its exact
//! zero-order-hold discretisation at 1 ms. Compared: the peak tip displacement over the run
//! and the phase of a sine fitted over the last 2 s, and every sample against the peak.

mod reduced_common;

use std::f64::consts::{PI, TAU};

use nalgebra::{DMatrix, DVector};
use quell_control::lti::Discretization;
use quell_dynamics::{DynamicState, GeneralizedAlpha, IntegratorConfig};
use quell_fem::model::Drive;
use quell_study::reduced::{ReducedModel, ReducedModelConfig, reduced_model};
use reduced_common::{DAMPING, built};

const DT_S: f64 = 1e-3;
const DURATION_S: f64 = 5.0;
const RAMP_S: f64 = 1.0;
const PATCH: &str = "act-root-1";

/// The drive: amplitude · r(t) · sin(2πft), r rising as ½(1 − cos(πt/T_r)) over T_r = 1 s.
fn drive_volts(amplitude_v: f64, frequency_hz: f64, t_s: f64) -> f64 {
    let ramp = if t_s < RAMP_S {
        0.5 * (1.0 - (PI * t_s / RAMP_S).cos())
    } else {
        1.0
    };
    amplitude_v * ramp * (TAU * frequency_hz * t_s).sin()
}

/// Tip z-displacement of the full model at t_k = k·dt, k = 0 … steps; the actuator voltage
/// during step k is the drive at the step's end, where generalized-α enforces the equations.
fn full_response(amplitude_v: f64, frequency_hz: f64) -> Vec<f64> {
    let built = built([8, 6], DAMPING);
    let model = &built.model;
    let channel = built.patches.iter().find(|p| p.name == PATCH).unwrap().channel;
    let tip = model.probes().iter().position(|p| p.name == "tip").unwrap();
    let mut drive = Drive::new(model);
    let q0 = model.reference_coordinates();
    let mut state = DynamicState::consistent(&drive, &q0, &vec![0.0; q0.len()], 0.0).unwrap();
    let config = IntegratorConfig {
        rho_inf: 0.9,
        step_s: DT_S,
        ..Default::default()
    };
    let mut integrator = GeneralizedAlpha::new(config).unwrap();
    let steps = (DURATION_S / DT_S).round() as usize;
    let mut out = Vec::with_capacity(steps + 1);
    out.push(0.0);
    for k in 0..steps {
        drive.deviation_v[channel] = drive_volts(amplitude_v, frequency_hz, (k + 1) as f64 * DT_S);
        integrator.step(&drive, &mut state).unwrap();
        out.push(model.probe_displacement(&state.q, tip)[2]);
    }
    out
}

/// The reduced model from act-root-1 to the tip.
fn reduced() -> ReducedModel {
    let config = ReducedModelConfig {
        static_correction: true,
        ..Default::default()
    };
    reduced_model(&built([8, 6], DAMPING), &config).unwrap()
}

/// Tip displacement of the reduced model by exact ZOH at dt, the input held over step k at
/// the drive's value at the step's midpoint (so the held staircase is centred on u(t)).
fn reduced_response(model: &ReducedModel, amplitude_v: f64, frequency_hz: f64) -> Vec<f64> {
    let input = model.input_index(PATCH).unwrap();
    let output = model.output_index("tip").unwrap();
    let siso = model.subsystem(&[input], &[output]).unwrap();
    let discrete = siso.c2d(DT_S, Discretization::Zoh).unwrap();
    let (ad, bd, c, d) = (discrete.a(), discrete.b(), discrete.c(), discrete.d()[(0, 0)]);
    let steps = (DURATION_S / DT_S).round() as usize;
    let mut x = DVector::zeros(ad.nrows());
    let mut out = Vec::with_capacity(steps + 1);
    let mut u = 0.0;
    for k in 0..=steps {
        out.push((c * &x)[0] + d * u);
        u = drive_volts(amplitude_v, frequency_hz, (k as f64 + 0.5) * DT_S);
        x = ad * &x + bd.column(0) * u;
    }
    out
}

/// Least-squares fit y ≈ a sin ωt + b cos ωt + c over samples from `from_s`: (amplitude,
/// phase [rad]).
fn fit_sine(y: &[f64], frequency_hz: f64, from_s: f64) -> (f64, f64) {
    let w = TAU * frequency_hz;
    let rows: Vec<(f64, f64)> = y
        .iter()
        .enumerate()
        .map(|(k, &v)| (k as f64 * DT_S, v))
        .filter(|(t, _)| *t >= from_s)
        .collect();
    let basis = DMatrix::from_fn(rows.len(), 3, |i, j| {
        let t = rows[i].0;
        [(w * t).sin(), (w * t).cos(), 1.0][j]
    });
    let rhs = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.1));
    let normal = basis.transpose() * &basis;
    let coef = normal.lu().solve(&(basis.transpose() * rhs)).unwrap();
    (coef[0].hypot(coef[1]), coef[1].atan2(coef[0]))
}

fn compare(amplitude_v: f64, frequency_hz: f64) {
    // Reference: the full nonlinear FE model. The amplitudes stay far below the plate
    // thickness (w/h < 0.05, geometric effects ~ (w/h)² < 3e-3), the ZOH is exact for the held
    // input and centred on u(t), generalized-α's period error at ωh ≤ 0.03 is ~1e-4 and the
    // dropped modes (above 80 Hz) are quasi-static at these frequencies and carried by the
    // static correction; the brief's bounds are 2 % on the peak and 2 % of a period on phase.
    let reduced_model = reduced();
    let frequency_hz = if frequency_hz > 0.0 {
        frequency_hz
    } else {
        reduced_model.frequencies_hz[0]
    };
    let full = full_response(amplitude_v, frequency_hz);
    let reduced = reduced_response(&reduced_model, amplitude_v, frequency_hz);
    assert_eq!(full.len(), reduced.len());
    let peak = |y: &[f64]| y.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let (peak_full, peak_reduced) = (peak(&full), peak(&reduced));
    let peak_error = (peak_reduced - peak_full).abs() / peak_full;
    let worst = full
        .iter()
        .zip(&reduced)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / peak_full;
    let from_s = DURATION_S - 2.0;
    let (amp_full, phase_full) = fit_sine(&full, frequency_hz, from_s);
    let (amp_reduced, phase_reduced) = fit_sine(&reduced, frequency_hz, from_s);
    let mut dphi = phase_reduced - phase_full;
    dphi -= TAU * (dphi / TAU).round();
    let phase_error_periods = dphi.abs() / TAU;
    println!(
        "{amplitude_v} V at {frequency_hz:.4} Hz: peak {peak_full:.6e} m full, {peak_reduced:.6e} m reduced \
         ({peak_error:.2e}); fitted amplitude {amp_full:.6e} vs {amp_reduced:.6e}; phase difference \
         {phase_error_periods:.2e} periods; largest sample difference {worst:.2e} of the peak"
    );
    assert!(peak_error < 2e-2, "peak: {peak_error:e}");
    assert!(
        phase_error_periods < 2e-2,
        "phase: {phase_error_periods:e} periods"
    );
    // The whole waveform, transient included, within 1 % of the peak (measured < 1e-3).
    assert!(worst < 1e-2, "largest sample difference {worst:e} of the peak");
}

#[test]
fn resonant_drive_at_the_first_frequency_matches_the_full_model() {
    compare(1.0, 0.0);
}

#[test]
fn drive_at_5_hz_matches_the_full_model() {
    compare(10.0, 5.0);
}
