//! PID auto-tuning for a target phase margin on a continuous plant H(s).
//!
//! For a trial crossover ω the controller C(s) = P + I/s + D·N·s/(s + N) must satisfy
//! C(jω)·H(jω) = e^{j(−180° + PM)}, i.e. C(jω) = a + jb. With the filter N = ρ_N·ω and the
//! integral corner fixed at ω/ρ_I (I = P·ω/ρ_I), and α = Nω²/(N² + ω²), β = N²ω/(N² + ω²):
//!   Re C = P + αD = a,   Im C = βD − P/ρ_I = b,
//! two linear equations for (P, D). The solution is used if P > 0, D ≥ 0 and the ideal-form
//! zeros are real (P² ≥ 4·I·D, i.e. T_i ≥ 4·T_d, Åström & Hägglund's rule for a realisable
//! series form; it excludes the degenerate designs with P → 0 and nearly undamped controller
//! zeros); otherwise, if a > 0 and b < 0, a PI controller P = a, I = −bω meets the same
//! condition. A trial is
//! accepted if the closed loop is stable and the independent margin routine confirms the phase
//! margin within 0.5° (no other gain crossover with less margin). The tuner returns the highest
//! accepted crossover in the search range (grid of 100 points per decade, then bisection on the
//! feasibility boundary).
//!
//! Defaults (documented choices, not MATLAB's undisclosed heuristic): PM = 60°, ρ_N = 10
//! (N = 10·ω_c), ρ_I = 10 (integral corner one decade below ω_c), search range
//! [10⁻⁴·ω_max, ω_max] with ω_max = 10 × the largest magnitude of the plant's non-zero poles
//! and zeros (1 rad/s if there are none). A lightly damped second-order plant is feasible all
//! the way up, so there the crossover is the top of the range.

use crate::analysis::{Margins, StepInfo, margins, step_info};
use crate::controller::{PidConfig, PidGains};
use crate::error::{ControlError, Result};
use crate::lti::{Domain, TransferFunction};
use crate::poly::{self, C64};

/// Tuner settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidTuneConfig {
    /// Target phase margin \[deg\], in (0, 90].
    pub phase_margin_deg: f64,
    /// ρ_N: derivative filter N = ρ_N·ω_c (> 0).
    pub filter_ratio: f64,
    /// ρ_I: integral corner I/P = ω_c/ρ_I (> 0).
    pub integral_ratio: f64,
    /// Crossover search range [rad/s]; `None` for the default range (see module docs).
    pub crossover_range_rad_s: Option<(f64, f64)>,
}

impl Default for PidTuneConfig {
    fn default() -> Self {
        Self {
            phase_margin_deg: 60.0,
            filter_ratio: 10.0,
            integral_ratio: 10.0,
            crossover_range_rad_s: None,
        }
    }
}

/// Which terms the tuned controller uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PidStructure {
    /// P + I/s + D·N·s/(s + N).
    Pid,
    /// P + I/s (the derivative would have been negative at this crossover).
    Pi,
}

/// A tuned controller with its verification.
#[derive(Debug, Clone, PartialEq)]
pub struct PidTuning {
    /// P, I [1/s], D \[s\] (D = 0 for PI), in the plant's units (see [`PidGains`]).
    pub gains: PidGains,
    /// Derivative filter coefficient N [rad/s].
    pub n_rad_s: f64,
    /// Controller structure.
    pub structure: PidStructure,
    /// Design crossover frequency ω_c [rad/s].
    pub crossover_rad_s: f64,
    /// Crossover search range used [rad/s].
    pub search_range_rad_s: (f64, f64),
    /// Margins of the loop C·H from the independent margin routine.
    pub margins: Margins,
    /// Closed-loop poles (roots of den_L + num_L).
    pub closed_loop_poles: Vec<C64>,
    /// Unit-step figures of the closed loop CH/(1 + CH).
    pub step: StepInfo,
    /// The controller C(s).
    pub controller: TransferFunction,
    /// The loop transfer function L = C·H.
    pub loop_tf: TransferFunction,
    /// The closed loop CH/(1 + CH).
    pub closed_loop: TransferFunction,
}

impl PidTuning {
    /// The tuned gains as a discrete [`PidConfig`] at sample time T \[s\], with the filter
    /// coefficient N and trapezoidal (Tustin) integrator and filter; other fields at their
    /// [`PidConfig::new`] defaults (no limits).
    pub fn pid_config(&self, sample_time_s: f64) -> PidConfig {
        PidConfig::trapezoidal(self.gains, self.n_rad_s, sample_time_s)
    }
}

struct Candidate {
    gains: PidGains,
    n: f64,
    structure: PidStructure,
}

/// Tunes a PID on the proper continuous plant `plant` (see the module documentation).
pub fn tune_pid(plant: &TransferFunction, config: &PidTuneConfig) -> Result<PidTuning> {
    plant.domain().require_continuous()?;
    plant.require_proper()?;
    validate(config)?;
    let (lo, hi) = match config.crossover_range_rad_s {
        Some(range) => range,
        None => default_range(plant)?,
    };
    let decades = (hi / lo).log10();
    let n = ((decades * 100.0).ceil() as usize).max(1);
    let grid: Vec<f64> = (0..=n)
        .rev()
        .map(|k| (lo * 10f64.powf(decades * k as f64 / n as f64)).clamp(lo, hi))
        .collect();
    let infeasible = ControlError::NoFeasibleCrossover {
        target_deg: config.phase_margin_deg,
        low_rad_s: lo,
        high_rad_s: hi,
    };
    let top = grid
        .iter()
        .position(|&w| accept(plant, config, w).is_some())
        .ok_or(infeasible)?;
    let mut good = grid[top];
    if top > 0 {
        let mut bad = grid[top - 1];
        for _ in 0..40 {
            let mid = (good * bad).sqrt();
            if accept(plant, config, mid).is_some() {
                good = mid
            } else {
                bad = mid
            }
        }
    }
    let (candidate, verified) = accept(plant, config, good).expect("feasible by construction");
    finish(candidate, verified, good, (lo, hi))
}

fn validate(config: &PidTuneConfig) -> Result<()> {
    let pm = config.phase_margin_deg;
    if !(pm > 0.0 && pm <= 90.0) {
        return Err(ControlError::InvalidParameter {
            name: "phase margin [deg]",
            value: pm,
            reason: "must be in (0, 90]",
        });
    }
    for (name, v) in [
        ("filter ratio N/ω_c", config.filter_ratio),
        ("integral ratio ω_c/ω_i", config.integral_ratio),
    ] {
        crate::controller::check_positive(name, v)?;
    }
    if let Some((lo, hi)) = config.crossover_range_rad_s {
        crate::controller::check_positive("lowest crossover [rad/s]", lo)?;
        if !(hi.is_finite() && hi > lo) {
            return Err(ControlError::InvalidParameter {
                name: "highest crossover [rad/s]",
                value: hi,
                reason: "must be finite and above the lowest crossover",
            });
        }
    }
    Ok(())
}

/// [10⁻⁴·ω_max, ω_max], ω_max = 10 × the largest non-zero pole/zero magnitude (or 10 rad/s).
fn default_range(plant: &TransferFunction) -> Result<(f64, f64)> {
    let fastest = plant
        .poles()?
        .into_iter()
        .chain(plant.zeros()?)
        .map(|r| r.norm())
        .filter(|w| *w > 0.0 && w.is_finite())
        .fold(0.0_f64, f64::max);
    let hi = 10.0 * if fastest > 0.0 { fastest } else { 1.0 };
    Ok((hi * 1e-4, hi))
}

/// Gains meeting |L(jω)| = 1, ∠L(jω) = −180° + PM at ω, if positive gains do.
fn solve_gains(plant: &TransferFunction, config: &PidTuneConfig, w: f64) -> Option<Candidate> {
    let h = plant.freq_response(w);
    if !(h.is_finite() && h.norm() > 0.0) {
        return None;
    }
    let target = C64::from_polar(1.0, (config.phase_margin_deg - 180.0).to_radians()) / h;
    let (a, b) = (target.re, target.im);
    let n = config.filter_ratio * w;
    let r = config.integral_ratio;
    let alpha = n * w * w / (n * n + w * w);
    let beta = n * n * w / (n * n + w * w);
    let kd = (b + a / r) / (beta + alpha / r);
    let kp = a - alpha * kd;
    let ki = kp * w / r;
    if kp > 0.0 && kd >= 0.0 && kp * kp >= 4.0 * ki * kd {
        return Some(Candidate {
            gains: PidGains::new(kp, ki, kd),
            n,
            structure: PidStructure::Pid,
        });
    }
    (a > 0.0 && b < 0.0).then(|| Candidate {
        gains: PidGains::new(a, -b * w, 0.0),
        n,
        structure: PidStructure::Pi,
    })
}

struct Verified {
    controller: TransferFunction,
    loop_tf: TransferFunction,
    margins: Margins,
    poles: Vec<C64>,
}

/// A trial crossover that yields positive gains, a stable loop and the confirmed margin.
fn accept(plant: &TransferFunction, config: &PidTuneConfig, w: f64) -> Option<(Candidate, Verified)> {
    let c = solve_gains(plant, config, w)?;
    let controller = controller_tf(&c).ok()?;
    let loop_tf = controller.series(plant).ok()?;
    let char_poly = poly::add(loop_tf.den(), loop_tf.num());
    let poles = poly::roots(&char_poly).ok()?;
    if poles.iter().any(|p| p.re.is_nan() || p.re >= 0.0) {
        return None;
    }
    let margins = margins(&loop_tf).ok()?;
    let pm = margins.phase_margin_deg()?;
    ((pm - config.phase_margin_deg).abs() <= 0.5).then_some((
        c,
        Verified {
            controller,
            loop_tf,
            margins,
            poles,
        },
    ))
}

fn controller_tf(c: &Candidate) -> Result<TransferFunction> {
    let cont = Domain::Continuous;
    let PidGains { kp, ki, kd } = c.gains;
    let pi = TransferFunction::new(vec![kp, ki], vec![1.0, 0.0], cont)?;
    if kd == 0.0 {
        return Ok(pi);
    }
    pi.parallel(&TransferFunction::new(vec![kd * c.n, 0.0], vec![1.0, c.n], cont)?)
}

fn finish(c: Candidate, v: Verified, w: f64, range: (f64, f64)) -> Result<PidTuning> {
    let closed_loop = v.loop_tf.unity_feedback()?;
    let (dt, samples) = step_grid(&v.poles, w);
    let response = closed_loop.step_response(dt, samples)?;
    let step = step_info(&response.time_s, &response.output, closed_loop.dc_gain())?;
    Ok(PidTuning {
        gains: c.gains,
        n_rad_s: c.n,
        structure: c.structure,
        crossover_rad_s: w,
        search_range_rad_s: range,
        margins: v.margins,
        closed_loop_poles: v.poles,
        step,
        controller: v.controller,
        loop_tf: v.loop_tf,
        closed_loop,
    })
}

/// Step-response sampling: horizon 10/σ_min (slowest decay rate), step resolving the fastest
/// pole (≤ 0.05/|p|_max) and the crossover, at most 200 000 samples.
fn step_grid(poles: &[C64], w: f64) -> (f64, usize) {
    let slowest = poles.iter().map(|p| -p.re).fold(f64::INFINITY, f64::min);
    let fastest = poles.iter().map(|p| p.norm()).fold(w, f64::max);
    let horizon = 10.0 / slowest.max(1e-6 * w);
    let dt = (0.05 / fastest).min(horizon / 2000.0).max(horizon / 200_000.0);
    (dt, (horizon / dt).ceil() as usize + 1)
}
