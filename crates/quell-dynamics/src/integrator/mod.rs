//! Generalized-α time integration of the index-3 DAE
//! `M q̈ + f(q, v, t) + Φ_qᵀλ = 0`, `Φ(q) = 0` (Arnold & Brüls 2007, "Convergence of the
//! generalized-α scheme for constrained mechanical systems", Multibody Syst Dyn 18:185–202):
//!
//! ```text
//!   q_{n+1} = q_n + h v_n + h²(½ − β) a_n + h² β a_{n+1}
//!   v_{n+1} = v_n + h(1 − γ) a_n + h γ a_{n+1}
//!   (1 − α_m) a_{n+1} + α_m a_n = (1 − α_f) q̈_{n+1} + α_f q̈_n
//! ```
//!
//! with the equations of motion and the position constraint enforced at t_{n+1}. Newton works
//! on (Δq, Δλ) with the scaled iteration matrix (equations of motion divided by β', λ scaled by
//! β', so the matrix stays O(1) as h → 0, Arnold & Brüls Sect. 4 / Bottasso et al. 2008):
//!
//! ```text
//!   [M + (γ'/β') C_t + (K_t + ∂(Φ_qᵀλ)/∂q)/β'   Φ_qᵀ] [Δq ]     [r_q / β']
//!   [Φ_q                                          0  ] [Δλ̃] = − [Φ(q)    ],   Δλ = β' Δλ̃.
//! ```
//!
//! Modified Newton (the default) keeps the factorization of that matrix across iterations and
//! steps while the observed contraction θ_k = ‖Δq_k‖_w/‖Δq_{k−1}‖_w stays below
//! `max_contraction`, refactors at the current iterate when it does not, and retries a failed
//! step with a fresh matrix at every iteration before reporting an error. The matrix is
//! factorized by sparse Cholesky when it is numerically symmetric and positive definite (the
//! unconstrained case; about half the cost of LU and of its solves), by LU otherwise.
//!
//! Convergence: `η·‖Δq_k‖_w ≤ 1` with the weighted RMS norm `‖x‖_w = rms(x_i / (atol +
//! rtol·|q_i|))` and `η = θ/(1 − θ)`, and `‖Φ(q)‖₂ ≤ constraint_tolerance`. In the first
//! iteration of a step no θ of its own is known: η is the contraction carried over from the
//! previous steps with the same matrix, grown by the factor `contraction_growth` per step (a
//! margin for the ageing matrix, as in Hairer & Wanner's RADAU5), provided it is at most
//! `10 (1 − ρ∞)²` (at least 1e-8); otherwise η = 1, i.e. the first increment itself must be
//! within the tolerance. A linear system with its exact matrix thus takes one residual and
//! one back-substitution per step. The limit reflects that an error left in a step is damped
//! only by ρ∞ per step in the unresolved modes and returns in the next predictor: on an ANCF
//! plate at ρ∞ ≥ 0.99 stopping after one iteration on a carried η ≈ 1e-3 made later steps
//! need more iterations than it saved, while at ρ∞ = 0.9 it saves about 10 %.

mod low_rank;
mod params;
mod solve;
mod state;

pub use params::AlphaParameters;
pub use state::DynamicState;

use crate::error::{DynamicsError, Result};
use crate::system::MechanicalSystem;
use solve::StepSolver;
use std::ops::ControlFlow;

/// When the iteration matrix is refactorized.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JacobianUpdate {
    /// Full Newton: assemble and factorize at every iteration.
    EveryIteration,
    /// Modified Newton: reuse the factorization while the contraction rate θ stays below
    /// `max_contraction` (and the step size is unchanged).
    Modified {
        /// Largest acceptable contraction θ ∈ (0, 1) before a refactorization \[1\].
        max_contraction: f64,
    },
}

/// Newton settings of one time step (defaults in brackets).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepNewtonConfig {
    /// Iterations per attempt \[12\].
    pub max_iterations: usize,
    /// Relative tolerance rtol of the weighted increment norm [1e-8].
    pub relative_tolerance: f64,
    /// Absolute tolerance atol of the weighted increment norm, units of q [1e-10].
    pub absolute_tolerance: f64,
    /// Bound on ‖Φ(q_{n+1})‖₂, units of the constraints [1e-11].
    pub constraint_tolerance: f64,
    /// Refactorization policy [`Modified { max_contraction: 0.25 }`].
    pub jacobian: JacobianUpdate,
    /// Factor g ≥ 1 by which the contraction estimate η carried over from earlier steps grows
    /// per step before it may stop an iteration after its first step (module docs);
    /// ∞ = never stop on a carried estimate \[2\].
    pub contraction_growth: f64,
}

impl Default for StepNewtonConfig {
    fn default() -> Self {
        Self {
            max_iterations: 12,
            relative_tolerance: 1e-8,
            absolute_tolerance: 1e-10,
            constraint_tolerance: 1e-11,
            jacobian: JacobianUpdate::Modified {
                max_contraction: 0.25,
            },
            contraction_growth: 2.0,
        }
    }
}

/// Settings of the integrator (defaults in brackets).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorConfig {
    /// Spectral radius at infinity ρ∞ ∈ [0, 1] [0.9: mild damping of the highest,
    /// unresolved frequencies while staying close to the non-dissipative ρ∞ = 1].
    pub rho_inf: f64,
    /// Macro step h reported to the observer \[s\] [1e-3].
    pub step_s: f64,
    /// Equal internal steps per macro step \[1\].
    pub substeps: usize,
    /// After a failed macro step, retry with 2, 4, … times as many substeps this many times \[0\].
    pub max_step_halvings: usize,
    /// Project v M-orthogonally onto Φ_q v = 0 after each step [false]. Index-3 constraints
    /// leave a parasitic alternating velocity/multiplier mode damped only by ρ∞ per step; at
    /// ρ∞ = 1 it is not damped and nonlinear constraints make it grow (the trapezoidal rule
    /// is unstable on index-3 problems, Cardona & Géradin 1989; Arnold & Brüls prove
    /// convergence for ρ∞ < 1). Without projection the 120° pendulum of the tests diverges
    /// after about 2 periods at ρ∞ = 1 and 6 periods at ρ∞ = 0.99, and is stable at 0.9.
    /// The projection removes the mode and keeps second order; it costs one solve per step
    /// (plus one LU per step unless M and Φ_q are unchanged). Use it for ρ∞ close to 1 with
    /// nonlinear constraints; linear constraints (Φ_q constant) do not need it.
    pub velocity_projection: bool,
    /// Newton settings.
    pub newton: StepNewtonConfig,
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        Self {
            rho_inf: 0.9,
            step_s: 1e-3,
            substeps: 1,
            max_step_halvings: 0,
            velocity_projection: false,
            newton: StepNewtonConfig::default(),
        }
    }
}

/// Diagnostics of one accepted macro step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepReport {
    /// Time at the end of the step \[s\].
    pub time_s: f64,
    /// Internal steps taken (substeps × 2^halvings).
    pub substeps: usize,
    /// Halvings needed after failures.
    pub halvings: usize,
    /// Newton iterations, summed over the substeps.
    pub newton_iterations: usize,
    /// Numeric factorizations of the iteration matrix in this step.
    pub factorizations: usize,
    /// Largest observed contraction rate θ in this step (0 if only one iteration).
    pub max_contraction: f64,
    /// ‖M q̈ + f + Φ_qᵀλ‖₂ at the last iterate before the final update \[N\].
    pub force_residual_n: f64,
    /// ‖Φ(q)‖₂ at the end of the step.
    pub constraint_residual: f64,
}

/// Totals of a call of [`GeneralizedAlpha::integrate`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IntegrationSummary {
    /// Accepted macro steps.
    pub steps: usize,
    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// Numeric factorizations over all steps.
    pub factorizations: usize,
    /// Largest ‖Φ(q)‖₂ seen at the end of a step.
    pub max_constraint_residual: f64,
    /// Whether the observer stopped the run before the end.
    pub stopped_by_observer: bool,
}

/// Sees every accepted macro step and may stop the run.
pub trait Observer {
    /// Called after each accepted step with the new state.
    fn observe(&mut self, state: &DynamicState, report: &StepReport) -> ControlFlow<()>;
}

impl<F: FnMut(&DynamicState, &StepReport) -> ControlFlow<()>> Observer for F {
    fn observe(&mut self, state: &DynamicState, report: &StepReport) -> ControlFlow<()> {
        self(state, report)
    }
}

/// The generalized-α integrator: settings plus the cached factorization of the iteration
/// matrix. Owns no system state; the same integrator can advance any [`DynamicState`] of a
/// system with the same pattern (a changed pattern only costs a new symbolic analysis).
///
/// # Example
/// A 1 kg mass on a spring of (2π)² N/m, released from 1 m: after 1000 steps of 1 ms (one
/// period of the exact solution cos 2πt) it is back at 1 m. With ρ∞ = 1 the scheme keeps the
/// amplitude; its relative period error (ωh)²/12 = 3.3e-6 leaves the phase 2π·3.3e-6 rad
/// behind, so the position is off by 2e-10 m and the velocity is ω·2π·(ωh)²/12 = 1.3e-4 m/s.
/// ```
/// use quell_dynamics::sparse::from_triplets;
/// use quell_dynamics::{
///     Coordinates, DynamicState, GeneralizedAlpha, IntegratorConfig, MatrixWeights,
///     MechanicalSystem, SparseMatrix,
/// };
///
/// struct Oscillator {
///     mass: SparseMatrix,
///     stiffness_n_m: f64,
/// }
/// impl Coordinates for Oscillator {
///     fn dof(&self) -> usize {
///         1
///     }
/// }
/// impl MechanicalSystem for Oscillator {
///     fn mass_matrix(&self) -> &SparseMatrix {
///         &self.mass
///     }
///     fn force_residual(&self, q: &[f64], _v: &[f64], _t: f64, out: &mut [f64]) {
///         out[0] = self.stiffness_n_m * q[0];
///     }
///     fn iteration_matrix(&self, _q: &[f64], _v: &[f64], _t: f64, w: MatrixWeights) -> SparseMatrix {
///         from_triplets(1, 1, &[(0, 0, w.stiffness * self.stiffness_n_m + w.mass)])
///     }
/// }
///
/// let k = (2.0 * std::f64::consts::PI).powi(2);
/// let system = Oscillator { mass: from_triplets(1, 1, &[(0, 0, 1.0)]), stiffness_n_m: k };
/// let mut integrator = GeneralizedAlpha::new(IntegratorConfig {
///     rho_inf: 1.0,
///     step_s: 1e-3,
///     ..IntegratorConfig::default()
/// })?;
/// let mut state = DynamicState::consistent(&system, &[1.0], &[0.0], 0.0)?;
/// for _ in 0..1000 {
///     integrator.step(&system, &mut state)?;
/// }
/// assert!((state.q[0] - 1.0).abs() < 1e-6, "q(1 s) = {}", state.q[0]);
/// let w = 2.0 * std::f64::consts::PI;
/// let lag_rad = w * (w * 1e-3f64).powi(2) / 12.0;
/// assert!((state.v[0] / (w * lag_rad) - 1.0).abs() < 0.05, "v(1 s) = {}", state.v[0]);
/// # Ok::<(), quell_dynamics::DynamicsError>(())
/// ```
#[derive(Debug)]
pub struct GeneralizedAlpha {
    config: IntegratorConfig,
    params: AlphaParameters,
    solver: StepSolver,
}

impl GeneralizedAlpha {
    /// An integrator with validated settings.
    pub fn new(config: IntegratorConfig) -> Result<Self> {
        let params = AlphaParameters::from_spectral_radius(config.rho_inf)?;
        validate(&config)?;
        Ok(Self {
            config,
            params,
            solver: StepSolver::new(config.newton, config.velocity_projection, config.rho_inf),
        })
    }

    /// The settings.
    pub fn config(&self) -> &IntegratorConfig {
        &self.config
    }

    /// The generalized-α coefficients in use.
    pub fn parameters(&self) -> &AlphaParameters {
        &self.params
    }

    /// Advances `state` by one macro step `config.step_s`. On error `state` is unchanged.
    pub fn step<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        state: &mut DynamicState,
    ) -> Result<StepReport> {
        self.step_by(system, state, self.config.step_s)
    }

    /// Advances `state` by one macro step of length `h_s` (split into the configured substeps).
    pub fn step_by<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        state: &mut DynamicState,
        h_s: f64,
    ) -> Result<StepReport> {
        assert_eq!(state.dof(), system.dof(), "state and system disagree on n");
        assert_eq!(
            state.lambda.len(),
            system.constraint_count(),
            "state has the wrong m"
        );
        let mut halvings = 0;
        loop {
            let substeps = self.config.substeps << halvings;
            let result = if substeps == 1 {
                // A single internal step leaves `state` unchanged when it fails: no copy.
                self.advance(system, state, h_s, 1, halvings)
            } else {
                let mut trial = state.clone();
                let result = self.advance(system, &mut trial, h_s, substeps, halvings);
                if result.is_ok() {
                    *state = trial;
                }
                result
            };
            match result {
                Ok(report) => return Ok(report),
                Err(DynamicsError::StepNotConverged { .. }) if halvings < self.config.max_step_halvings => {
                    halvings += 1;
                }
                Err(e) => return Err(e),
            }
        }
    }

    fn advance<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        state: &mut DynamicState,
        h_s: f64,
        substeps: usize,
        halvings: usize,
    ) -> Result<StepReport> {
        let h = h_s / substeps as f64;
        let t_end = state.time_s + h_s;
        let mut report = StepReport {
            time_s: t_end,
            substeps,
            halvings,
            newton_iterations: 0,
            factorizations: 0,
            max_contraction: 0.0,
            force_residual_n: 0.0,
            constraint_residual: 0.0,
        };
        for k in 0..substeps {
            let t_next = if k + 1 == substeps {
                t_end
            } else {
                state.time_s + h
            };
            let sub = self.solver.step(system, &self.params, state, h, t_next)?;
            report.newton_iterations += sub.iterations;
            report.factorizations += sub.factorizations;
            report.max_contraction = report.max_contraction.max(sub.max_contraction);
            report.force_residual_n = sub.force_residual_n;
            report.constraint_residual = sub.constraint_residual;
        }
        Ok(report)
    }

    /// Integrates over `duration_s` in macro steps of `config.step_s` (the last one shortened
    /// to land on the end time), calling `observer` after each step. Stops early when the
    /// observer returns `ControlFlow::Break`.
    pub fn integrate<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        state: &mut DynamicState,
        duration_s: f64,
        mut observer: impl Observer,
    ) -> Result<IntegrationSummary> {
        if !(duration_s >= 0.0 && duration_s.is_finite()) {
            let reason = "must be finite and ≥ 0";
            return Err(DynamicsError::InvalidConfig {
                field: "duration_s",
                value: duration_s,
                reason,
            });
        }
        let h = self.config.step_s;
        let full_steps = (duration_s / h * (1.0 + 1e-12)).floor() as usize;
        let remainder = duration_s - full_steps as f64 * h;
        let last_step = (remainder > 1e-9 * h).then_some(remainder);
        let t0 = state.time_s;
        let mut summary = IntegrationSummary::default();
        let total = full_steps + usize::from(last_step.is_some());
        for k in 0..total {
            let step = if k < full_steps { h } else { remainder };
            let mut report = self.step_by(system, state, step)?;
            // Land exactly on the nominal grid to avoid accumulating round-off in t.
            state.time_s = if k < full_steps {
                t0 + (k + 1) as f64 * h
            } else {
                t0 + duration_s
            };
            report.time_s = state.time_s;
            summary.steps += 1;
            summary.newton_iterations += report.newton_iterations;
            summary.factorizations += report.factorizations;
            summary.max_constraint_residual = summary.max_constraint_residual.max(report.constraint_residual);
            if observer.observe(state, &report).is_break() {
                summary.stopped_by_observer = true;
                break;
            }
        }
        Ok(summary)
    }
}

fn validate(config: &IntegratorConfig) -> Result<()> {
    let invalid = |field, value, reason| Err(DynamicsError::InvalidConfig { field, value, reason });
    if !(config.step_s > 0.0 && config.step_s.is_finite()) {
        return invalid("step_s", config.step_s, "must be finite and > 0");
    }
    if config.substeps == 0 {
        return invalid("substeps", 0.0, "must be at least 1");
    }
    let n = &config.newton;
    if n.max_iterations == 0 {
        return invalid("newton.max_iterations", 0.0, "must be at least 1");
    }
    for (field, value) in [
        ("newton.relative_tolerance", n.relative_tolerance),
        ("newton.absolute_tolerance", n.absolute_tolerance),
        ("newton.constraint_tolerance", n.constraint_tolerance),
    ] {
        if !(value > 0.0 && value.is_finite()) {
            return invalid(field, value, "must be finite and > 0");
        }
    }
    if n.contraction_growth.is_nan() || n.contraction_growth < 1.0 {
        return invalid(
            "newton.contraction_growth",
            n.contraction_growth,
            "must be ≥ 1 (∞ allowed)",
        );
    }
    if let JacobianUpdate::Modified { max_contraction } = n.jacobian
        && !(max_contraction > 0.0 && max_contraction < 1.0)
    {
        return invalid(
            "newton.jacobian.max_contraction",
            max_contraction,
            "must lie in (0, 1)",
        );
    }
    Ok(())
}
