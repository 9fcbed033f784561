//! Several modes from one free decay by the matrix pencil method (Hua & Sarkar 1990; the
//! SVD-truncated "TLS" pencil of Sarkar & Pereira 1995).
//!
//! The record has its mean removed and is block-averaged to at most `max_samples` points (a boxcar maps each damped
//! exponential onto one with the same pole, so the poles are untouched), a Hankel matrix is
//! built, its right singular vectors truncated to the model order, and the poles zᵢ are the
//! eigenvalues of V₁⁺V₂. The amplitudes and phases then come from a linear least-squares fit
//! of the damped cosines and sines (plus an offset) to the full-rate record.

use crate::IdentError;
use nalgebra::{DMatrix, DVector, SVD, Schur};
use quell_signal::detrend_mean;
use std::f64::consts::PI;

/// Settings of [`identify_modes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PencilConfig {
    /// Number of oscillating modes sought (default 2).
    pub modes: usize,
    /// Extra real poles in the model order (default 1, for the offset left after the mean is
    /// removed; 2 or more to absorb a drift).
    pub real_poles: usize,
    /// Largest number of points after block averaging (default 900).
    pub max_samples: usize,
    /// Pencil parameter as a fraction of the (averaged) length, within [0.2, 0.5] (default 1/3).
    pub pencil_fraction: f64,
}

impl Default for PencilConfig {
    fn default() -> Self {
        Self {
            modes: 2,
            real_poles: 1,
            max_samples: 900,
            pencil_fraction: 1.0 / 3.0,
        }
    }
}

/// One identified mode, x(t) ≈ amplitude·e^(−ζωₙt)·cos(ω_d t + phase).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedMode {
    /// Damped frequency ω_d/2π \[Hz\].
    pub frequency_hz: f64,
    /// Undamped natural frequency ωₙ [rad/s].
    pub natural_frequency_rad_s: f64,
    /// Damping ratio ζ = σ/ωₙ [-] (negative for a growing mode).
    pub damping_ratio: f64,
    /// Amplitude at t = 0 [signal units].
    pub amplitude: f64,
    /// Phase at t = 0 \[rad\].
    pub phase_rad: f64,
}

/// Oscillating modes of `x` sampled at `sample_rate_hz`, sorted by frequency.
pub fn identify_modes(
    x: &[f64],
    sample_rate_hz: f64,
    config: &PencilConfig,
) -> Result<Vec<DampedMode>, IdentError> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(IdentError::InvalidParameter {
            name: "sample_rate_hz",
            value: sample_rate_hz,
            reason: "must be finite and > 0",
        });
    }
    if config.modes == 0 || !(0.2..=0.5).contains(&config.pencil_fraction) {
        return Err(IdentError::InvalidParameter {
            name: "pencil_fraction",
            value: config.pencil_fraction,
            reason: "need modes >= 1 and 0.2 <= pencil_fraction <= 0.5",
        });
    }
    let order = 2 * config.modes + config.real_poles;
    quell_signal::validate(x, 1)?;
    let y = detrend_mean(x);
    let q = x.len().div_ceil(config.max_samples.max(4 * order));
    let avg: Vec<f64> = y
        .chunks_exact(q)
        .map(|c| c.iter().sum::<f64>() / q as f64)
        .collect();
    let pencil = (avg.len() as f64 * config.pencil_fraction) as usize;
    if pencil < order + 1 || avg.len() < pencil + order + 1 {
        return Err(IdentError::TooFewPeaks {
            found: 0,
            detail: format!("{} samples are too few for a model of order {order}", x.len()),
        });
    }
    let dt = q as f64 / sample_rate_hz;
    let poles = pencil_poles(&avg, pencil, order)?;
    let mut modes: Vec<(f64, f64)> = poles
        .iter()
        .filter(|z| z.im > 1e-9 && z.norm() > 0.0)
        .map(|z| (z.norm().ln() / dt, z.im.atan2(z.re) / dt))
        .collect();
    modes.sort_by(|a, b| a.1.total_cmp(&b.1));
    if modes.is_empty() {
        return Err(IdentError::TooFewPeaks {
            found: 0,
            detail: "no oscillating pole was found".into(),
        });
    }
    amplitudes(&y, sample_rate_hz, &modes)
}

/// Eigenvalues of the truncated pencil V₁⁺V₂ of the Hankel matrix of `y`.
fn pencil_poles(y: &[f64], pencil: usize, order: usize) -> Result<Vec<nalgebra::Complex<f64>>, IdentError> {
    let rows = y.len() - pencil;
    let hankel = DMatrix::from_fn(rows, pencil + 1, |i, j| y[i + j]);
    let svd = SVD::try_new(hankel, false, true, 1e-14, 10_000).ok_or_else(|| not_converged("SVD"))?;
    let v_t = svd.v_t.ok_or_else(|| not_converged("SVD"))?;
    let v = v_t.rows(0, order).transpose();
    let v1 = v.rows(0, pencil).into_owned();
    let v2 = v.rows(1, pencil).into_owned();
    let pinv = v1
        .pseudo_inverse(1e-12)
        .map_err(|_| not_converged("pseudo-inverse"))?;
    let schur = Schur::try_new(pinv * v2, 1e-14, 10_000).ok_or_else(|| not_converged("eigenvalues"))?;
    Ok(schur.complex_eigenvalues().iter().copied().collect())
}

fn not_converged(what: &str) -> IdentError {
    IdentError::TooFewPeaks {
        found: 0,
        detail: format!("the matrix pencil {what} did not converge"),
    }
}

/// Linear least squares of offset + Σ e^(−σt)(aᵢcos ωt + bᵢsin ωt) on the full-rate record;
/// `modes` holds (ln|z|/Δt = −σ, ω_d).
fn amplitudes(y: &[f64], fs: f64, modes: &[(f64, f64)]) -> Result<Vec<DampedMode>, IdentError> {
    let cols = 1 + 2 * modes.len();
    let basis = DMatrix::from_fn(y.len(), cols, |i, c| {
        let t = i as f64 / fs;
        if c == 0 {
            return 1.0;
        }
        let (s, w) = modes[(c - 1) / 2];
        let e = (s * t).exp();
        if c % 2 == 1 {
            e * (w * t).cos()
        } else {
            e * (w * t).sin()
        }
    });
    let rhs = DVector::from_column_slice(y);
    let svd = SVD::try_new(basis, true, true, 1e-14, 10_000).ok_or_else(|| not_converged("amplitude fit"))?;
    let coef = svd
        .solve(&rhs, 1e-12)
        .map_err(|_| not_converged("amplitude fit"))?;
    Ok(modes
        .iter()
        .enumerate()
        .map(|(m, &(s, w))| {
            let (a, b) = (coef[1 + 2 * m], coef[2 + 2 * m]);
            let wn = w.hypot(s);
            DampedMode {
                frequency_hz: w / (2.0 * PI),
                natural_frequency_rad_s: wn,
                damping_ratio: -s / wn,
                amplitude: a.hypot(b),
                phase_rad: (-b).atan2(a),
            }
        })
        .collect())
}
