//! Modal (classical viscous) damping: a damping ratio per mode, and the wrapper
//! [`ModalDamped`] that adds the force `f_d = Σᵢ cᵢ (Mφᵢ)(Mφᵢ)ᵀ v`, cᵢ = 2ζᵢωᵢ, to any
//! [`MechanicalSystem`]. For mass-normalised modes (φᵢᵀMφⱼ = δᵢⱼ) the modal damping matrix
//! Φᵀ C Φ is diag(2ζᵢωᵢ) on the chosen modes and 0 elsewhere, so each chosen mode gets exactly
//! its ratio and the others none (Clough & Penzien, *Dynamics of Structures*, §12-6). The term
//! is dense of rank k, so it is declared through the low-rank damping contract and stays out
//! of the sparse iteration matrix; the integrator adds it to its solves exactly (Woodbury).

use std::borrow::Cow;

use crate::error::{DynamicsError, Result};
use crate::forward::forward_coordinates;
use crate::modal::Mode;
use crate::sparse::{SparseMatrix, dot, mul};
use crate::system::{LowRankDamping, MatrixWeights, MechanicalSystem};

/// Damping ratios by mode: `ratios[i]` for mode i + 1, modes beyond the list take its last
/// entry (one entry: the same ratio for every mode).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalRatios {
    ratios: Vec<f64>,
}

impl ModalRatios {
    /// The same ratio ζ for every mode.
    pub fn uniform(zeta: f64) -> Result<Self> {
        Self::per_mode(vec![zeta])
    }

    /// One ratio per mode from the first; each finite and in [0, 1), at least one.
    pub fn per_mode(ratios: Vec<f64>) -> Result<Self> {
        if ratios.is_empty() {
            return Err(DynamicsError::InvalidConfig {
                field: "zeta_per_mode",
                value: 0.0,
                reason: "needs at least one damping ratio",
            });
        }
        if let Some(&bad) = ratios
            .iter()
            .find(|z| !(z.is_finite() && (0.0..1.0).contains(*z)))
        {
            return Err(DynamicsError::InvalidConfig {
                field: "zeta",
                value: bad,
                reason: "a modal damping ratio must be finite and in [0, 1)",
            });
        }
        Ok(Self { ratios })
    }

    /// ζ of mode `index` (0-based).
    pub fn ratio(&self, index: usize) -> f64 {
        self.ratios[index.min(self.ratios.len() - 1)]
    }

    /// ζ of the first `count` modes.
    pub fn first(&self, count: usize) -> Vec<f64> {
        (0..count).map(|i| self.ratio(i)).collect()
    }
}

/// The modal damping force's data for one mass matrix: uᵢ = Mφᵢ and cᵢ = 2ζᵢωᵢ of each damped
/// mode, built once and applied to any system with that mass matrix by [`ModalDamped`] (e.g.
/// a driven model rebuilt every sample with new inputs).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalDampingTerm {
    vectors: Vec<Vec<f64>>,
    rates: Vec<f64>,
}

impl ModalDampingTerm {
    /// Damping ratio `zeta[i]` on the mode with mass-normalised shape `shapes[i]` and angular
    /// frequency `omega_rad_s[i]` \[rad/s\] of a system with mass matrix `mass`. Panics unless
    /// the three slices have one entry per mode (a wiring bug).
    pub fn new(mass: &SparseMatrix, shapes: &[&[f64]], omega_rad_s: &[f64], zeta: &[f64]) -> Self {
        assert!(
            shapes.len() == omega_rad_s.len() && shapes.len() == zeta.len(),
            "one frequency and damping ratio per mode"
        );
        Self {
            vectors: shapes.iter().map(|phi| mul(mass, phi)).collect(),
            rates: omega_rad_s.iter().zip(zeta).map(|(w, z)| 2.0 * z * w).collect(),
        }
    }

    /// Length of the vectors (the system's coordinates; 0 without modes).
    pub fn dof(&self) -> usize {
        self.vectors.first().map_or(0, Vec::len)
    }

    /// The rates cᵢ = 2ζᵢωᵢ \[1/s\].
    pub fn rates(&self) -> &[f64] {
        &self.rates
    }

    /// Adds f_d(v) = Σᵢ cᵢ uᵢ (uᵢᵀ v) to `out`.
    pub fn add_force(&self, v: &[f64], out: &mut [f64]) {
        for (u, &c) in self.vectors.iter().zip(&self.rates) {
            let s = c * dot(u, v);
            out.iter_mut().zip(u).for_each(|(o, ui)| *o += s * ui);
        }
    }
}

/// A system with modal damping on the given modes.
pub struct ModalDamped<'a, S: MechanicalSystem + ?Sized> {
    system: &'a S,
    term: Cow<'a, ModalDampingTerm>,
}

impl<'a, S: MechanicalSystem + ?Sized> ModalDamped<'a, S> {
    /// Damps each of `modes` (mass-normalised, of `system`'s mass matrix) with
    /// `ratios.ratio(i)`. The system must not declare a low-rank damping of its own (the
    /// contract carries one term).
    pub fn new(system: &'a S, modes: &[Mode], ratios: &ModalRatios) -> Result<Self> {
        let shapes: Vec<&[f64]> = modes.iter().map(|m| m.shape.as_slice()).collect();
        for shape in &shapes {
            assert_eq!(shape.len(), system.dof(), "mode shape length");
        }
        let omega: Vec<f64> = modes.iter().map(|m| m.omega_rad_per_s).collect();
        let zeta = ratios.first(modes.len());
        let term = ModalDampingTerm::new(system.mass_matrix(), &shapes, &omega, &zeta);
        Self::checked(system, Cow::Owned(term))
    }

    /// `system` with a term built beforehand for its mass matrix (same rule as
    /// [`new`](Self::new) on the system's own low-rank damping; panics if the term's length
    /// is not the system's, a wiring bug).
    pub fn with_term(system: &'a S, term: &'a ModalDampingTerm) -> Result<Self> {
        Self::checked(system, Cow::Borrowed(term))
    }

    fn checked(system: &'a S, term: Cow<'a, ModalDampingTerm>) -> Result<Self> {
        if system.low_rank_damping().is_some() {
            return Err(DynamicsError::InvalidConfig {
                field: "damping",
                value: 0.0,
                reason: "the system already declares a low-rank damping term",
            });
        }
        if !term.rates.is_empty() {
            assert_eq!(term.dof(), system.dof(), "modal damping vectors' length");
        }
        Ok(Self { system, term })
    }

    /// The rates cᵢ = 2ζᵢωᵢ [1/s].
    pub fn rates(&self) -> &[f64] {
        self.term.rates()
    }
}

forward_coordinates!(impl<S> ModalDamped<'_, S> => system where S: MechanicalSystem + ?Sized);

impl<S: MechanicalSystem + ?Sized> MechanicalSystem for ModalDamped<'_, S> {
    fn mass_matrix(&self) -> &SparseMatrix {
        self.system.mass_matrix()
    }
    fn mass_mul_add(&self, x: &[f64], alpha: f64, y: &mut [f64]) {
        self.system.mass_mul_add(x, alpha, y)
    }
    fn force_residual(&self, q: &[f64], v: &[f64], t: f64, out: &mut [f64]) {
        self.system.force_residual(q, v, t, out);
        self.term.add_force(v, out);
    }
    fn iteration_matrix(&self, q: &[f64], v: &[f64], t: f64, w: MatrixWeights) -> SparseMatrix {
        self.system.iteration_matrix(q, v, t, w)
    }
    fn low_rank_damping(&self) -> Option<LowRankDamping<'_>> {
        Some(LowRankDamping {
            vectors: &self.term.vectors,
            rates: &self.term.rates,
        })
    }
}
