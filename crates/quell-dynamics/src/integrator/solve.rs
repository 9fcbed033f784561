//! One generalized-α step: predictor, (modified) Newton on (Δq, Δλ) with the scaled iteration
//! matrix, and the update of the α-acceleration. The factorization of the iteration matrix
//! lives here and survives across steps while the step size is unchanged.

use super::low_rank::LowRankCorrection;
use super::params::AlphaParameters;
use super::state::{DynamicState, check};
use super::{JacobianUpdate, StepNewtonConfig};
use crate::error::{DynamicsError, Result};
use crate::linsolve::SparseLu;
use crate::saddle::SaddlePointSolver;
use crate::sparse::SparseMatrix;
use crate::sparse::{add_scaled, mul_add, mul_transpose_add, norm2, saddle_point, same_pattern};
use crate::system::{MatrixWeights, MechanicalSystem};
use std::borrow::Cow;

/// Diagnostics of one internal step.
#[derive(Debug, Clone, Copy)]
pub(super) struct SubstepReport {
    pub iterations: usize,
    pub factorizations: usize,
    pub max_contraction: f64,
    pub force_residual_n: f64,
    pub constraint_residual: f64,
}

/// The Newton machinery of the integrator with its cached factorization.
#[derive(Debug)]
pub(super) struct StepSolver {
    config: StepNewtonConfig,
    solver: SaddlePointSolver,
    /// Step size the current numeric factorization was built for.
    factor_h: Option<f64>,
    /// η = θ/(1 − θ) of the last contraction measured (or carried) with the current matrix.
    carried_eta: Option<f64>,
    /// Largest carried η that may stop an iteration after its first step ([`carry_limit`]).
    carry_limit: f64,
    /// The velocity projection, if enabled.
    projection: Option<VelocityProjection>,
    /// The system's low-rank damping added to the solves.
    low_rank: LowRankCorrection,
}

impl StepSolver {
    pub(super) fn new(config: StepNewtonConfig, velocity_projection: bool, rho_inf: f64) -> Self {
        Self {
            config,
            carry_limit: carry_limit(rho_inf),
            solver: SaddlePointSolver::iteration_matrix(),
            factor_h: None,
            carried_eta: None,
            projection: velocity_projection.then(VelocityProjection::default),
            low_rank: LowRankCorrection::default(),
        }
    }

    /// Advances `state` by `h` to `t_next`; on error `state` is unchanged.
    pub(super) fn step<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        params: &AlphaParameters,
        state: &mut DynamicState,
        h: f64,
        t_next: f64,
    ) -> Result<SubstepReport> {
        let policy = self.config.jacobian;
        let first = self.attempt(system, params, state, h, t_next, policy);
        let result = match first {
            Err(_) if policy != JacobianUpdate::EveryIteration => {
                // Retry as full Newton from the predictor with a fresh matrix at every iterate.
                self.factor_h = None;
                self.carried_eta = None;
                self.attempt(system, params, state, h, t_next, JacobianUpdate::EveryIteration)
            }
            other => other,
        };
        if result.is_err() {
            self.factor_h = None;
            self.carried_eta = None;
        }
        result
    }

    #[allow(clippy::too_many_arguments)]
    fn attempt<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        p: &AlphaParameters,
        state: &mut DynamicState,
        h: f64,
        t: f64,
        policy: JacobianUpdate,
    ) -> Result<SubstepReport> {
        let n = system.dof();
        let m = system.constraint_count();
        let bp = p.beta_prime(h);
        let gp = p.gamma_prime(h);
        let mut x = Predictor::new(p, state, h);
        // 1 / (atol + rtol·|q_i|): the weighted norm multiplies instead of dividing.
        let inverse_weights: Vec<f64> = state
            .q
            .iter()
            .map(|qi| 1.0 / (self.config.absolute_tolerance + self.config.relative_tolerance * qi.abs()))
            .collect();
        // Φ_q once per attempt when the system declares it constant, else at every iterate.
        let constant_phi_q =
            (m > 0 && system.constraint_jacobian_is_constant()).then(|| system.constraint_jacobian(&x.q));
        let mut rhs = vec![0.0; n + m];
        let mut phi = vec![0.0; m];
        let mut report = SubstepReport {
            iterations: 0,
            factorizations: 0,
            max_contraction: 0.0,
            force_residual_n: 0.0,
            constraint_residual: 0.0,
        };
        let mut refactor = false;
        let mut previous_norm: Option<f64> = None;
        for k in 1..=self.config.max_iterations {
            report.iterations = k;
            let varying_phi_q;
            let phi_q = match &constant_phi_q {
                Some(g) => Some(g),
                None if m > 0 => {
                    varying_phi_q = system.constraint_jacobian(&x.q);
                    Some(&varying_phi_q)
                }
                None => None,
            };
            // r_q = M q̈ + f(q, v, t) + Φ_qᵀ λ and r_Φ = Φ(q).
            let (r_q, r_phi) = rhs.split_at_mut(n);
            system.force_residual(&x.q, &x.v, t, r_q);
            system.mass_mul_add(&x.qdd, 1.0, r_q);
            if let Some(g) = phi_q {
                mul_transpose_add(g, &x.lambda, 1.0, r_q);
                system.constraint_residual(&x.q, r_phi);
            }
            check(t, "force residual", &rhs)?;
            report.force_residual_n = norm2(&rhs[..n]);
            let stale = self.factor_h != Some(h) || !self.solver.is_factorized();
            if stale {
                // A matrix for a new step size: nothing is known about its contraction.
                self.carried_eta = None;
            }
            if stale || refactor || policy == JacobianUpdate::EveryIteration {
                let matrix = iteration_block(system, &x, t, bp, gp, phi_q);
                self.solver.factorize(&matrix, phi_q)?;
                match system.low_rank_damping() {
                    Some(d) => self.low_rank.rebuild(&self.solver, d, gp / bp, n + m)?,
                    None => self.low_rank.clear(),
                }
                self.factor_h = Some(h);
                report.factorizations += 1;
                refactor = false;
            }
            for r in &mut rhs[..n] {
                *r = -*r / bp;
            }
            for r in &mut rhs[n..] {
                *r = -*r;
            }
            self.solver.solve_in_place(&mut rhs)?;
            self.low_rank.apply(&mut rhs);
            x.apply(&rhs, bp, gp);
            check(t, "position", &x.q)?;
            check(t, "velocity", &x.v)?;
            let norm = weighted_rms(&rhs[..n], &inverse_weights);
            let (theta, eta) = match previous_norm {
                Some(prev) if prev > 0.0 => {
                    let theta = norm / prev;
                    let eta = if theta < 1.0 {
                        theta / (1.0 - theta)
                    } else {
                        f64::INFINITY
                    };
                    if k == 2 {
                        // The first contraction of a step predicts the error left by the first
                        // iteration of the next one (later ones act on much smaller increments).
                        self.carried_eta = Some(eta.min(1.0));
                    }
                    (theta, eta)
                }
                _ => (0.0, self.first_iteration_eta()),
            };
            report.max_contraction = report.max_contraction.max(theta);
            if m > 0 {
                system.constraint_residual(&x.q, &mut phi);
                report.constraint_residual = norm2(&phi);
            }
            if eta * norm <= 1.0 && report.constraint_residual <= self.config.constraint_tolerance {
                if let (Some(projection), true) = (&mut self.projection, m > 0) {
                    // Φ_q at the converged q (the constant one needs no new evaluation).
                    let g = match &constant_phi_q {
                        Some(g) => Cow::Borrowed(g),
                        None => Cow::Owned(system.constraint_jacobian(&x.q)),
                    };
                    projection.project(system, &g, &mut x.v)?;
                }
                x.finish(p, state, t);
                state.check_finite()?;
                return Ok(report);
            }
            if let JacobianUpdate::Modified { max_contraction } = policy
                && theta > max_contraction
            {
                refactor = true;
            }
            previous_norm = Some(norm);
        }
        Err(DynamicsError::StepNotConverged {
            time_s: t,
            iterations: report.iterations,
            force_residual_n: report.force_residual_n,
            constraint_residual: report.constraint_residual,
            // rhs holds the last increment.
            worst_coordinate: largest_weighted(&rhs[..n], &inverse_weights),
        })
    }
}

impl StepSolver {
    /// η for the error estimate η·‖Δq₁‖_w of a first iteration: the contraction carried over
    /// from earlier steps with this matrix, grown by `contraction_growth` per step (a margin
    /// for the ageing matrix, as RADAU5's max(η, ε)^0.8), if it is below `carry_limit`; else 1
    /// (the first increment itself must be within the tolerance).
    fn first_iteration_eta(&mut self) -> f64 {
        let Some(carried) = self.carried_eta else {
            return 1.0;
        };
        let eta = (carried.max(f64::EPSILON) * self.config.contraction_growth).min(1.0);
        self.carried_eta = Some(eta);
        if eta <= self.carry_limit { eta } else { 1.0 }
    }
}

/// The largest carried η that may stop an iteration after its first step at spectral radius
/// ρ∞: 10 (1 − ρ∞)², at least 1e-8 (module docs of [`super`]).
fn carry_limit(rho_inf: f64) -> f64 {
    (10.0 * (1.0 - rho_inf).powi(2)).clamp(1e-8, 1.0)
}

/// M-orthogonal projection of v onto Φ_q v = 0: `[M Φ_qᵀ; Φ_q 0] [Δv; μ] = [0; −Φ_q v]`. The
/// LU is kept while the matrix (M and Φ_q) is unchanged, so with linear constraints it is
/// factorized once.
#[derive(Debug, Default)]
struct VelocityProjection {
    cached: Option<(SparseMatrix, SparseLu)>,
}

impl VelocityProjection {
    fn project<S: MechanicalSystem + ?Sized>(
        &mut self,
        system: &S,
        g: &SparseMatrix,
        v: &mut [f64],
    ) -> Result<()> {
        let matrix = saddle_point(system.mass_matrix(), g);
        let reusable =
            matches!(&self.cached, Some((old, _)) if same_pattern(old, &matrix) && old.val() == matrix.val());
        if !reusable {
            let mut lu = SparseLu::new("velocity projection [M Φ_qᵀ; Φ_q 0]");
            lu.factorize(&matrix)?;
            self.cached = Some((matrix, lu));
        }
        let (_, lu) = self.cached.as_ref().expect("set above");
        let n = v.len();
        let mut rhs = vec![0.0; n + g.nrows()];
        mul_add(g, v, -1.0, &mut rhs[n..]);
        lu.solve_in_place(&mut rhs)?;
        v.iter_mut().zip(&rhs[..n]).for_each(|(vi, d)| *vi += d);
        Ok(())
    }
}

/// The mass/tangent block A of the scaled saddle-point iteration matrix `[A Φ_qᵀ; Φ_q 0]` of
/// the module docs.
fn iteration_block<S: MechanicalSystem + ?Sized>(
    system: &S,
    x: &Predictor,
    t: f64,
    bp: f64,
    gp: f64,
    phi_q: Option<&SparseMatrix>,
) -> SparseMatrix {
    let weights = MatrixWeights {
        stiffness: 1.0 / bp,
        damping: gp / bp,
        mass: 1.0,
    };
    let a = system.iteration_matrix(&x.q, &x.v, t, weights);
    if phi_q.is_none() {
        return a;
    }
    match system.constraint_force_jacobian(&x.q, &x.lambda) {
        Some(h) => add_scaled(&a, &h, 1.0 / bp),
        None => a,
    }
}

/// The index i of the largest |x_i · iw_i| (0 if empty).
fn largest_weighted(x: &[f64], inverse_weights: &[f64]) -> usize {
    x.iter()
        .zip(inverse_weights)
        .map(|(xi, iw)| (xi * iw).abs())
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |(i, _)| i)
}

/// rms(x_i · iw_i), iw_i the inverse weights.
fn weighted_rms(x: &[f64], inverse_weights: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let s: f64 = x
        .iter()
        .zip(inverse_weights)
        .map(|(xi, iw)| (xi * iw) * (xi * iw))
        .sum();
    (s / x.len() as f64).sqrt()
}

/// The iterate (q, v, q̈, λ) of the step at t_{n+1}.
struct Predictor {
    q: Vec<f64>,
    v: Vec<f64>,
    qdd: Vec<f64>,
    lambda: Vec<f64>,
}

impl Predictor {
    /// q̈_{n+1} = q̈_n, λ_{n+1} = λ_n, and (a, v, q)_{n+1} from the α/Newmark relations.
    fn new(p: &AlphaParameters, s: &DynamicState, h: f64) -> Self {
        let n = s.dof();
        let mut q = Vec::with_capacity(n);
        let mut v = Vec::with_capacity(n);
        for i in 0..n {
            let qdd = s.acceleration[i];
            let a_n = s.alpha_acceleration[i];
            let a = (p.alpha_f * qdd + (1.0 - p.alpha_f) * qdd - p.alpha_m * a_n) / (1.0 - p.alpha_m);
            v.push(s.v[i] + h * (1.0 - p.gamma) * a_n + h * p.gamma * a);
            q.push(s.q[i] + h * s.v[i] + h * h * ((0.5 - p.beta) * a_n + p.beta * a));
        }
        Self {
            q,
            v,
            qdd: s.acceleration.clone(),
            lambda: s.lambda.clone(),
        }
    }

    /// Applies the Newton increment `dx = (Δq, Δλ̃)`.
    fn apply(&mut self, dx: &[f64], bp: f64, gp: f64) {
        let n = self.q.len();
        for (i, d) in dx[..n].iter().enumerate() {
            self.q[i] += d;
            self.v[i] += gp * d;
            self.qdd[i] += bp * d;
        }
        for (l, d) in self.lambda.iter_mut().zip(&dx[n..]) {
            *l += bp * d;
        }
    }

    /// Writes the converged step into `state`, with a_{n+1} from the α relation.
    fn finish(self, p: &AlphaParameters, state: &mut DynamicState, t: f64) {
        for i in 0..self.q.len() {
            let a = (p.alpha_f * state.acceleration[i] + (1.0 - p.alpha_f) * self.qdd[i]
                - p.alpha_m * state.alpha_acceleration[i])
                / (1.0 - p.alpha_m);
            state.alpha_acceleration[i] = a;
        }
        state.q = self.q;
        state.v = self.v;
        state.acceleration = self.qdd;
        state.lambda = self.lambda;
        state.time_s = t;
    }
}
