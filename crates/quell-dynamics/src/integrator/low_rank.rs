//! The system's low-rank damping `U diag(c) Uᵀ` ([`crate::system::LowRankDamping`]) added
//! exactly to the solves with the factorized sparse iteration matrix A by the
//! Sherman–Morrison–Woodbury formula: with D = w·diag(c) (w = γ'/β', the damping weight of
//! the scaled iteration matrix) and Ũ = [U; 0] padded for the multipliers,
//!
//! (A + Ũ D Ũᵀ)⁻¹ r = y − Z S⁻¹ Ũᵀ y,  y = A⁻¹ r,  Z = A⁻¹ Ũ,  S = D⁻¹ + Ũᵀ Z (k × k).
//!
//! Z and the LU of S are rebuilt with every factorization of A (k extra solves); each solve
//! then costs 2k(n + m) more multiply-adds and no allocation.

use crate::dense_lu::{lu_in_place, lu_solve};
use crate::error::Result;
use crate::saddle::SaddlePointSolver;
use crate::system::LowRankDamping;

/// Z, S's LU and the vectors of the current factorization.
#[derive(Debug, Default)]
pub(super) struct LowRankCorrection {
    /// uᵢ (length n).
    vectors: Vec<Vec<f64>>,
    /// zᵢ = A⁻¹[uᵢ; 0] (length n + m).
    z: Vec<Vec<f64>>,
    /// LU of S, row-major k × k, with the row permutation.
    lu: Vec<f64>,
    pivots: Vec<usize>,
    /// Scratch of length k.
    t: Vec<f64>,
}

impl LowRankCorrection {
    /// Rebuilds Z and S for the new factorization in `solver` of a system of `size` = n + m
    /// unknowns, with damping weight `weight` = γ'/β'.
    pub(super) fn rebuild(
        &mut self,
        solver: &SaddlePointSolver,
        damping: LowRankDamping<'_>,
        weight: f64,
        size: usize,
    ) -> Result<()> {
        let k = damping.vectors.len();
        assert_eq!(k, damping.rates.len(), "one rate per damping vector");
        self.vectors = damping.vectors.to_vec();
        self.z = damping
            .vectors
            .iter()
            .map(|u| {
                let mut z = vec![0.0; size];
                z[..u.len()].copy_from_slice(u);
                solver.solve_in_place(&mut z).map(|()| z)
            })
            .collect::<Result<_>>()?;
        self.lu = vec![0.0; k * k];
        for i in 0..k {
            for j in 0..k {
                self.lu[i * k + j] = dot(&self.vectors[i], &self.z[j]);
            }
            self.lu[i * k + i] += 1.0 / (weight * damping.rates[i]);
        }
        self.pivots = lu_in_place(&mut self.lu, k);
        self.t = vec![0.0; k];
        Ok(())
    }

    /// Forgets the correction (no low-rank term, or a stale factorization).
    pub(super) fn clear(&mut self) {
        self.vectors.clear();
        self.z.clear();
    }

    /// Turns y = A⁻¹r (in place) into (A + ŨDŨᵀ)⁻¹r.
    pub(super) fn apply(&mut self, y: &mut [f64]) {
        let k = self.vectors.len();
        if k == 0 {
            return;
        }
        for (t, u) in self.t.iter_mut().zip(&self.vectors) {
            *t = dot(u, y);
        }
        lu_solve(&self.lu, &self.pivots, k, &mut self.t);
        for (z, &w) in self.z.iter().zip(&self.t) {
            y.iter_mut().zip(z).for_each(|(yi, zi)| *yi -= w * zi);
        }
    }
}

/// Σ aᵢbᵢ over the shorter length.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
