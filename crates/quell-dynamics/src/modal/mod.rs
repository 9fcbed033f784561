//! Modal analysis: the lowest eigenpairs of `K φ = ω² M φ` subject to `Φ_q φ = 0`, mass
//! normalised (`φᵀ M φ = 1`), with frequencies in rad/s and Hz and the eigen-residual of each
//! mode as a diagnostic.
//!
//! Two methods:
//! - **dense** (n below `dense_threshold`, module `dense`): null-space basis Z of Φ_q from an
//!   SVD, then the shift-inverted pencil: Cholesky K_Z − σM_Z = L Lᵀ and the symmetric
//!   eigen-decomposition of L⁻¹ (Zᵀ M Z) L⁻ᵀ (the mass-reduced form L_M⁻¹ K_Z L_M⁻ᵀ only when
//!   K_Z − σM_Z is indefinite). The lowest modes are exact to relative round-off even when the
//!   spectrum spans 1e3 to 1e14 (plates); also the reference for the sparse path.
//! - **shift-invert block Lanczos** with locking (module `lanczos`): operator `T = S M` with
//!   `S = (K − σM)⁻¹` restricted to Φ_q x = 0, i.e. `T v` is the x-part of the solution of
//!   `[K − σM, Φ_qᵀ; Φ_q, 0] [x; μ] = [M v; 0]`. T is self-adjoint in the M inner product and
//!   its largest eigenvalues θ = 1/(ω² − σ) belong to the lowest ω². The small negative shift
//!   σ makes `K − σM` definite when K is only semi-definite (rigid-body and free-hinge modes
//!   with ω = 0 are found). Sparse Cholesky of K − σM (LU if that fails); with constraints,
//!   the Schur complement Φ_q (K − σM)⁻¹ Φ_qᵀ of that factor (`crate::saddle`; the LU of the
//!   whole saddle-point matrix if it is singular). Converged when the Ritz residual is
//!   below `tolerance` relative to θ, or at the round-off level of the computed operator on
//!   the scale of its spectrum; converged pairs are locked.
//!
//! With [`ModalMethod::Auto`], a Lanczos run that does not converge on a model of at most
//! `dense_fallback` coordinates is replaced by the dense path.
//!
//! Eigenvalues below σ (an unstable equilibrium, K indefinite) are not found by the sparse
//! path. ω is reported as √max(ω², 0); the signed ω² is kept in [`Mode::eigenvalue`].

mod dense;
mod lanczos;
mod symmetric;

use crate::error::{DynamicsError, Result};
use crate::linsolve::SparseLu;
use crate::sparse::SparseMatrix;
use crate::sparse::{column, diagonal, identity, mul, norm2, saddle_point};
use std::f64::consts::PI;

/// How the shift σ of the shift-invert operator is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shift {
    /// Start at σ₀ = −relative · max_j (K_jj / M_jj), far below the first flexible eigenvalue
    /// of any realistic model. If near-null (rigid-body, free-hinge) modes then dominate the
    /// operator so much that the flexible modes cannot converge (the solve error along the
    /// near-null direction grows like ε‖K‖/|σ|), the pass is repeated once with
    /// σ = −½ λ_flex, half the lowest flexible eigenvalue estimate, started from the Ritz
    /// vectors found so far (at most 3 such corrections; a pass whose basis cannot even grow
    /// past the near-null modes multiplies σ by 10³).
    Automatic {
        /// Factor of the largest diagonal ratio \[1\] (default 1e-10).
        relative: f64,
    },
    /// A fixed shift σ [rad²/s²] (must lie below the lowest wanted ω²); never changed. The
    /// dense path falls back to the mass-reduced form when K − σM is not positive definite.
    Fixed(f64),
}

/// Which algorithm to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModalMethod {
    /// Dense below `dense_threshold` coordinates, Lanczos above.
    Auto,
    /// Always dense (O(n³); for references and small models).
    Dense,
    /// Always shift-invert block Lanczos.
    Lanczos,
}

/// Settings of the modal analysis (defaults in brackets).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModalConfig {
    /// Number N of lowest modes wanted \[10\].
    pub mode_count: usize,
    /// Algorithm [`Auto`](ModalMethod::Auto).
    pub method: ModalMethod,
    /// Coordinate count below which `Auto` goes dense \[300\].
    pub dense_threshold: usize,
    /// Shift of the shift-invert operator of both paths [`Automatic { relative: 1e-10 }`].
    pub shift: Shift,
    /// Convergence bound on the relative Ritz residual outside the Krylov basis,
    /// ‖(I − P_V) T x‖_M / |θ| for an M-normalised x [1e-10]; a residual at the round-off
    /// level of the computed operator (on the scale of its spectrum, see the `lanczos`
    /// module) also counts as converged. The eigen-residual of (K, M) reported per mode is
    /// larger by up to the spread λ_max/ω² of the model.
    pub tolerance: f64,
    /// Lanczos block size b: the largest eigenvalue multiplicity that is safely found \[4\].
    pub block_size: usize,
    /// Largest Lanczos basis before a thick restart; 0 = automatic max(3N, N + 4b, 30) \[0\].
    pub max_basis: usize,
    /// Thick restarts before giving up \[50\].
    pub max_restarts: usize,
    /// Coordinate count up to which `Auto` falls back to the dense path when the Lanczos
    /// iteration does not converge \[3000\] (dense generalized eigensolution is O(n³); not timed at that size).
    pub dense_fallback: usize,
}

impl Default for ModalConfig {
    fn default() -> Self {
        Self {
            mode_count: 10,
            method: ModalMethod::Auto,
            dense_threshold: 300,
            shift: Shift::Automatic { relative: 1e-10 },
            tolerance: 1e-10,
            block_size: 4,
            max_basis: 0,
            max_restarts: 50,
            dense_fallback: 3000,
        }
    }
}

/// One mass-normalised mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// ω² [rad²/s²] (Rayleigh quotient φᵀKφ; may be slightly negative for rigid modes).
    pub eigenvalue: f64,
    /// ω = √max(ω², 0) [rad/s].
    pub omega_rad_per_s: f64,
    /// f = ω / 2π \[Hz\].
    pub frequency_hz: f64,
    /// φ with φᵀ M φ = 1, largest-magnitude entry positive (length n).
    pub shape: Vec<f64>,
    /// ‖P(Kφ − ω²Mφ)‖₂ / max(‖Kφ‖₂, √ε‖K‖_F‖φ‖₂), P the orthogonal projector onto
    /// null(Φ_q) (identity without constraints) \[1\]. The floor in the denominator keeps the
    /// measure meaningful for rigid-body modes, where Kφ is round-off.
    pub relative_residual: f64,
    /// Normwise backward error ‖P(Kφ − ω²Mφ)‖₂ / ((‖K‖_F + |ω²|‖M‖_F)‖φ‖₂) \[1\].
    pub backward_error: f64,
}

/// Which path produced the modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModalPath {
    /// Dense generalized symmetric eigen-decomposition.
    Dense,
    /// Shift-invert block Lanczos with a Cholesky factor of K − σM (and the Schur complement
    /// of the constraints, if any).
    LanczosCholesky,
    /// Shift-invert block Lanczos with an LU factor (indefinite K − σM, or a singular Schur
    /// complement).
    LanczosLu,
}

/// Diagnostics of a modal analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalDiagnostics {
    /// Path taken.
    pub path: ModalPath,
    /// Shift σ used [rad²/s²] (0 when the dense path fell back to the mass-reduced form).
    pub shift: f64,
    /// Applications of the operator to a vector (= single-vector solves).
    pub operator_applications: usize,
    /// Thick restarts performed (by the Lanczos run that preceded a dense fallback, if any).
    pub restarts: usize,
    /// Largest [`Mode::relative_residual`].
    pub max_relative_residual: f64,
    /// Largest [`Mode::backward_error`].
    pub max_backward_error: f64,
    /// Largest |φᵢᵀ M φⱼ − δᵢⱼ| over the returned modes.
    pub max_orthonormality_error: f64,
}

/// The modes in ascending order of frequency, with diagnostics.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalResult {
    /// The lowest `mode_count` modes (fewer only if the constrained problem has fewer).
    pub modes: Vec<Mode>,
    /// How they were obtained.
    pub diagnostics: ModalDiagnostics,
}

/// The lowest `config.mode_count` modes of (K, M) with the optional m × n constraint
/// Jacobian `constraints` (rows Φ_q; modes satisfy Φ_q φ = 0). K and M must be symmetric.
pub fn modal_analysis(
    stiffness: &SparseMatrix,
    mass: &SparseMatrix,
    constraints: Option<&SparseMatrix>,
    config: &ModalConfig,
) -> Result<ModalResult> {
    let n = stiffness.ncols();
    assert_eq!(
        (stiffness.nrows(), mass.nrows(), mass.ncols()),
        (n, n, n),
        "K, M must be n × n"
    );
    let constraints = constraints.filter(|g| g.nrows() > 0);
    if let Some(g) = constraints {
        assert_eq!(g.ncols(), n, "the constraint Jacobian must have n columns");
    }
    validate(config, n)?;
    let dense = match config.method {
        ModalMethod::Dense => true,
        ModalMethod::Lanczos => false,
        ModalMethod::Auto => n < config.dense_threshold,
    };
    let (shapes, path, shift, applications, restarts) = if dense {
        let (shapes, sigma) =
            dense::lowest_modes(stiffness, mass, constraints, config.mode_count, config.shift)?;
        (shapes, ModalPath::Dense, sigma, 0, 0)
    } else {
        let sigma = shift_value(stiffness, mass, config.shift);
        match lanczos::lowest_modes(stiffness, mass, constraints, sigma, config) {
            Ok(out) => (
                out.shapes,
                out.path,
                out.shift,
                out.operator_applications,
                out.restarts,
            ),
            Err(DynamicsError::EigenNotConverged { restarts, .. })
                if config.method == ModalMethod::Auto && n <= config.dense_fallback =>
            {
                let (shapes, sigma) =
                    dense::lowest_modes(stiffness, mass, constraints, config.mode_count, config.shift)?;
                (shapes, ModalPath::Dense, sigma, 0, restarts)
            }
            Err(e) => return Err(e),
        }
    };
    let modes = finish_modes(stiffness, mass, constraints, shapes)?;
    let max_relative_residual = modes.iter().map(|m| m.relative_residual).fold(0.0, f64::max);
    let max_backward_error = modes.iter().map(|m| m.backward_error).fold(0.0, f64::max);
    let max_orthonormality_error = orthonormality_error(mass, &modes);
    Ok(ModalResult {
        modes,
        diagnostics: ModalDiagnostics {
            path,
            shift,
            operator_applications: applications,
            restarts,
            max_relative_residual,
            max_backward_error,
            max_orthonormality_error,
        },
    })
}

fn validate(config: &ModalConfig, n: usize) -> Result<()> {
    let invalid = |field, value, reason| Err(DynamicsError::InvalidConfig { field, value, reason });
    if config.mode_count == 0 || config.mode_count > n {
        return invalid("mode_count", config.mode_count as f64, "must lie in 1..=n");
    }
    if !(config.tolerance > 0.0 && config.tolerance < 1.0) {
        return invalid("tolerance", config.tolerance, "must lie in (0, 1)");
    }
    if config.block_size == 0 {
        return invalid("block_size", 0.0, "must be at least 1");
    }
    match config.shift {
        Shift::Automatic { relative } if !(relative > 0.0 && relative < 1.0) => {
            invalid("shift.relative", relative, "must lie in (0, 1)")
        }
        Shift::Fixed(s) if !s.is_finite() => invalid("shift", s, "must be finite"),
        _ => Ok(()),
    }
}

/// σ from the configuration (see [`Shift`]).
fn shift_value(k: &SparseMatrix, m: &SparseMatrix, shift: Shift) -> f64 {
    match shift {
        Shift::Fixed(s) => s,
        Shift::Automatic { relative } => {
            let ratio = diagonal(k)
                .iter()
                .zip(diagonal(m))
                .filter(|&(&kd, md)| md > 0.0 && kd > 0.0)
                .map(|(kd, md)| kd / md)
                .fold(0.0, f64::max);
            if ratio > 0.0 { -relative * ratio } else { -relative }
        }
    }
}

/// Mass-normalises, signs, computes Rayleigh quotients and residuals, and sorts.
fn finish_modes(
    k: &SparseMatrix,
    m: &SparseMatrix,
    constraints: Option<&SparseMatrix>,
    shapes: Vec<Vec<f64>>,
) -> Result<Vec<Mode>> {
    let projector = constraints.map(NullSpaceProjector::new).transpose()?;
    let k_norm = frobenius(k);
    let m_norm = frobenius(m);
    let mut modes: Vec<Mode> = shapes
        .into_iter()
        .map(|mut phi| {
            let m_phi = mul(m, &phi);
            let scale = crate::sparse::dot(&phi, &m_phi).sqrt();
            let imax = (0..phi.len())
                .max_by(|&a, &b| phi[a].abs().total_cmp(&phi[b].abs()))
                .unwrap_or(0);
            let s = if phi[imax] < 0.0 {
                -1.0 / scale
            } else {
                1.0 / scale
            };
            phi.iter_mut().for_each(|x| *x *= s);
            let k_phi = mul(k, &phi);
            let eigenvalue = crate::sparse::dot(&phi, &k_phi);
            let mut r: Vec<f64> = k_phi
                .iter()
                .zip(&m_phi)
                .map(|(kp, mp)| kp - eigenvalue * s * mp)
                .collect();
            if let Some(p) = &projector {
                p.project(&mut r);
            }
            let phi_norm = norm2(&phi);
            let r_norm = norm2(&r);
            let denominator = norm2(&k_phi).max(f64::EPSILON.sqrt() * k_norm * phi_norm);
            let omega = eigenvalue.max(0.0).sqrt();
            Ok(Mode {
                eigenvalue,
                omega_rad_per_s: omega,
                frequency_hz: omega / (2.0 * PI),
                relative_residual: r_norm / denominator,
                backward_error: r_norm / ((k_norm + eigenvalue.abs() * m_norm) * phi_norm),
                shape: phi,
            })
        })
        .collect::<Result<_>>()?;
    modes.sort_by(|a, b| a.eigenvalue.total_cmp(&b.eigenvalue));
    Ok(modes)
}

fn frobenius(a: &SparseMatrix) -> f64 {
    (0..a.ncols())
        .map(|j| column(a, j).1.iter().map(|v| v * v).sum::<f64>())
        .sum::<f64>()
        .sqrt()
}

fn orthonormality_error(m: &SparseMatrix, modes: &[Mode]) -> f64 {
    let m_phi: Vec<Vec<f64>> = modes.iter().map(|md| mul(m, &md.shape)).collect();
    let mut worst = 0.0_f64;
    for (i, a) in modes.iter().enumerate() {
        for (j, mb) in m_phi.iter().enumerate() {
            let target = if i == j { 1.0 } else { 0.0 };
            worst = worst.max((crate::sparse::dot(&a.shape, mb) - target).abs());
        }
    }
    worst
}

/// Euclidean orthogonal projection onto null(G) via the LU of `[I Gᵀ; G 0]`.
struct NullSpaceProjector {
    lu: SparseLu,
    n: usize,
    m: usize,
}

impl NullSpaceProjector {
    fn new(g: &SparseMatrix) -> Result<Self> {
        let n = g.ncols();
        let mut lu = SparseLu::new("constraint projector [I Φ_qᵀ; Φ_q 0]");
        lu.factorize(&saddle_point(&identity(n), g))?;
        Ok(Self { lu, n, m: g.nrows() })
    }

    fn project(&self, r: &mut Vec<f64>) {
        let mut rhs = r.clone();
        rhs.resize(self.n + self.m, 0.0);
        // A singular projector (redundant constraints) leaves the residual unprojected.
        if self.lu.solve_in_place(&mut rhs).is_ok() {
            rhs.truncate(self.n);
            *r = rhs;
        }
    }
}
