//! The solver of the iteration matrix `[A Gᵀ; G 0]` (A the n × n mass/tangent block, G = Φ_q
//! the m × n constraint Jacobian) by the Schur complement of A: A is factorized alone (sparse
//! Cholesky while it is symmetric positive definite, as on every unconstrained step), and with
//! Y = A⁻¹Gᵀ (m solves with the new factor) and S = G Y (m × m, dense LU),
//!
//! ```text
//!   [A Gᵀ; G 0] [x; μ] = [r; c]:   x₀ = A⁻¹ r,   S μ = G x₀ − c,   x = x₀ − Y μ.
//! ```
//!
//! A solve is one sparse solve with A plus 2 n m multiply-adds, instead of the LU of the
//! indefinite (n + m) matrix, whose factorization and solves cost about twice those of
//! Cholesky. Without constraints it is the sparse solver itself. If A cannot be factorized or S
//! is singular (A singular on its own, e.g. a zero mass block), the whole saddle-point matrix is
//! factorized by LU as before.

use super::low_rank::{lu_in_place, lu_solve};
use crate::error::{DynamicsError, Result};
use crate::linsolve::SparseSolver;
use crate::sparse::{SparseMatrix, column, first_non_finite, mul_add, saddle_point};
use faer::MatMut;

/// The Schur-complement data of a factorization with constraints.
#[derive(Debug, Default)]
struct Schur {
    /// G (m × n).
    g: Option<SparseMatrix>,
    /// Y = A⁻¹Gᵀ, column-major n × m.
    y: Vec<f64>,
    /// LU of S = G Y, row-major m × m, with its pivots.
    lu: Vec<f64>,
    pivots: Vec<usize>,
}

/// How the current factorization solves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Path {
    /// The sparse factor of A (no constraints) or of A with the Schur complement.
    Schur,
    /// The sparse LU of the whole saddle-point matrix.
    Whole,
}

/// Factorization of the generalized-α iteration matrix `[A Gᵀ; G 0]` (module docs).
#[derive(Debug)]
pub(super) struct SaddlePointSolver {
    block: SparseSolver,
    whole: SparseSolver,
    schur: Schur,
    path: Option<Path>,
}

impl SaddlePointSolver {
    pub(super) fn new() -> Self {
        Self {
            block: SparseSolver::new("generalized-α iteration matrix (mass/tangent block)"),
            whole: SparseSolver::new("generalized-α iteration matrix"),
            schur: Schur::default(),
            path: None,
        }
    }

    /// Factorizes `[a gᵀ; g 0]` (just `a` without `g`).
    pub(super) fn factorize(&mut self, a: &SparseMatrix, g: Option<&SparseMatrix>) -> Result<()> {
        self.path = None;
        let Some(g) = g.filter(|g| g.nrows() > 0) else {
            self.schur.g = None;
            self.block.factorize(a)?;
            self.path = Some(Path::Schur);
            return Ok(());
        };
        if self.factorize_schur(a, g).is_err() {
            self.whole.factorize(&saddle_point(a, g))?;
            self.path = Some(Path::Whole);
            return Ok(());
        }
        self.path = Some(Path::Schur);
        Ok(())
    }

    fn factorize_schur(&mut self, a: &SparseMatrix, g: &SparseMatrix) -> Result<()> {
        let (n, m) = (a.nrows(), g.nrows());
        self.block.factorize(a)?;
        let s = &mut self.schur;
        s.y = vec![0.0; n * m];
        for j in 0..n {
            let (rows, vals) = column(g, j);
            for (&i, &v) in rows.iter().zip(vals) {
                s.y[i * n + j] = v;
            }
        }
        self.block
            .solve_columns_in_place(MatMut::from_column_major_slice_mut(&mut s.y, n, m))?;
        let mut gy = vec![0.0; m];
        s.lu = vec![0.0; m * m];
        for c in 0..m {
            gy.fill(0.0);
            mul_add(g, &s.y[c * n..(c + 1) * n], 1.0, &mut gy);
            for (r, v) in gy.iter().enumerate() {
                s.lu[r * m + c] = *v;
            }
        }
        s.pivots = lu_in_place(&mut s.lu, m);
        if let Some(index) = (0..m).find(|&i| !(s.lu[i * m + i].is_finite() && s.lu[i * m + i] != 0.0)) {
            return Err(DynamicsError::SingularMatrix {
                matrix: "Schur complement G A⁻¹ Gᵀ of the iteration matrix",
                index,
            });
        }
        s.g = Some(g.clone());
        Ok(())
    }

    /// Whether a numeric factorization is available.
    pub(super) fn is_factorized(&self) -> bool {
        self.path.is_some()
    }

    /// Solves the iteration system in place (`rhs` = [r; c] of length n + m on entry, [x; μ]
    /// on exit).
    pub(super) fn solve_in_place(&self, rhs: &mut [f64]) -> Result<()> {
        match self.path.expect("solve before factorize") {
            Path::Whole => self.whole.solve_in_place(rhs),
            Path::Schur => {
                let Some(g) = &self.schur.g else {
                    return self.block.solve_in_place(rhs);
                };
                let s = &self.schur;
                let (n, m) = (g.ncols(), g.nrows());
                let (x, c) = rhs.split_at_mut(n);
                self.block.solve_in_place(x)?;
                // μ = S⁻¹ (G x₀ − c), written into the multiplier part of rhs.
                let mut mu = vec![0.0; m];
                mul_add(g, x, 1.0, &mut mu);
                mu.iter_mut().zip(c.iter()).for_each(|(u, ci)| *u -= ci);
                lu_solve(&s.lu, &s.pivots, m, &mut mu);
                for (k, &u) in mu.iter().enumerate() {
                    x.iter_mut()
                        .zip(&s.y[k * n..(k + 1) * n])
                        .for_each(|(xi, yi)| *xi -= u * yi);
                }
                c.copy_from_slice(&mu);
                match first_non_finite(rhs) {
                    Some(index) => Err(DynamicsError::SingularMatrix {
                        matrix: "generalized-α iteration matrix",
                        index,
                    }),
                    None => Ok(()),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::{from_triplets, mul};

    /// A: SPD tridiagonal n × n; G: two rows tying coordinates 0 = 3 and 2 = 5.
    fn system(n: usize) -> (SparseMatrix, SparseMatrix) {
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, 4.0 + i as f64 * 0.1));
            if i + 1 < n {
                t.push((i, i + 1, -1.0));
                t.push((i + 1, i, -1.0));
            }
        }
        let g = from_triplets(2, n, &[(0, 0, 1.0), (0, 3, -1.0), (1, 2, 1.0), (1, 5, -1.0)]);
        (from_triplets(n, n, &t), g)
    }

    /// Reference: the residual of the whole saddle-point system `[A Gᵀ; G 0] [x; μ] − [r; c]`,
    /// zero to round-off, for the Schur path and for A alone.
    #[test]
    fn schur_complement_solves_the_saddle_point_system() {
        let n = 12;
        let (a, g) = system(n);
        let whole = saddle_point(&a, &g);
        let mut solver = SaddlePointSolver::new();
        solver.factorize(&a, Some(&g)).unwrap();
        assert_eq!(solver.path, Some(Path::Schur));
        assert!(solver.block.is_cholesky());
        let b: Vec<f64> = (0..n + 2).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut x = b.clone();
        solver.solve_in_place(&mut x).unwrap();
        for (r, bi) in mul(&whole, &x).iter().zip(&b) {
            assert!((r - bi).abs() < 1e-13, "{r} vs {bi}");
        }
        solver.factorize(&a, None).unwrap();
        let mut y = b[..n].to_vec();
        solver.solve_in_place(&mut y).unwrap();
        for (r, bi) in mul(&a, &y).iter().zip(&b[..n]) {
            assert!((r - bi).abs() < 1e-13, "{r} vs {bi}");
        }
    }

    /// A singular A (a zero row and column, as a massless coordinate held only by the
    /// constraints) cannot be factorized alone: the whole saddle-point matrix is, by LU.
    #[test]
    fn singular_block_falls_back_to_the_whole_matrix() {
        let a = from_triplets(2, 2, &[(0, 0, 2.0)]);
        let g = from_triplets(1, 2, &[(0, 1, 1.0)]);
        let mut solver = SaddlePointSolver::new();
        solver.factorize(&a, Some(&g)).unwrap();
        assert_eq!(solver.path, Some(Path::Whole));
        let mut x = vec![2.0, 0.0, 3.0];
        solver.solve_in_place(&mut x).unwrap();
        // [2 0 0; 0 0 1; 0 1 0] [x; μ] = [2; 0; 3]: x = (1, 3), μ = 0.
        for (xi, ei) in x.iter().zip([1.0, 3.0, 0.0]) {
            assert!((xi - ei).abs() < 1e-14, "{x:?}");
        }
    }
}
