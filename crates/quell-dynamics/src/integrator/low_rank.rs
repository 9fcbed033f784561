//! The system's low-rank damping `U diag(c) Uᵀ` ([`crate::system::LowRankDamping`]) added
//! exactly to the solves with the factorized sparse iteration matrix A by the
//! Sherman–Morrison–Woodbury formula: with D = w·diag(c) (w = γ'/β', the damping weight of
//! the scaled iteration matrix) and Ũ = [U; 0] padded for the multipliers,
//!
//! (A + Ũ D Ũᵀ)⁻¹ r = y − Z S⁻¹ Ũᵀ y,  y = A⁻¹ r,  Z = A⁻¹ Ũ,  S = D⁻¹ + Ũᵀ Z (k × k).
//!
//! Z and the LU of S are rebuilt with every factorization of A (k extra solves); each solve
//! then costs 2k(n + m) more multiply-adds and no allocation.

use super::saddle::SaddlePointSolver;
use crate::error::Result;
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

/// LU with partial pivoting of the row-major k × k `a` in place; returns the pivot rows.
pub(super) fn lu_in_place(a: &mut [f64], k: usize) -> Vec<usize> {
    let mut pivots = vec![0; k];
    for c in 0..k {
        let p = (c..k)
            .max_by(|&i, &j| a[i * k + c].abs().total_cmp(&a[j * k + c].abs()))
            .unwrap_or(c);
        pivots[c] = p;
        if p != c {
            for j in 0..k {
                a.swap(p * k + j, c * k + j);
            }
        }
        let d = a[c * k + c];
        for i in c + 1..k {
            let f = a[i * k + c] / d;
            a[i * k + c] = f;
            for j in c + 1..k {
                a[i * k + j] -= f * a[c * k + j];
            }
        }
    }
    pivots
}

/// Solves LU x = P b in place.
pub(super) fn lu_solve(lu: &[f64], pivots: &[usize], k: usize, b: &mut [f64]) {
    for (c, &p) in pivots.iter().enumerate() {
        b.swap(c, p);
    }
    for i in 0..k {
        let s: f64 = (0..i).map(|j| lu[i * k + j] * b[j]).sum();
        b[i] -= s;
    }
    for i in (0..k).rev() {
        let s: f64 = (i + 1..k).map(|j| lu[i * k + j] * b[j]).sum();
        b[i] = (b[i] - s) / lu[i * k + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LU of a 3 × 3 matrix needing a pivot: the solution checked by multiplying back.
    #[test]
    fn lu_solves_a_pivoted_system() {
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0];
        let mut lu = a;
        let p = lu_in_place(&mut lu, 3);
        let b = [1.0, 2.0, 3.0];
        let mut x = b;
        lu_solve(&lu, &p, 3, &mut x);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-14, "row {i}: {r} vs {}", b[i]);
        }
    }
}
