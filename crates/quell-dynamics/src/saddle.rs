//! The solver of a saddle-point matrix `[A Gᵀ; G 0]` (A n × n: the generalized-α iteration
//! matrix's mass/tangent block, or the modal analysis' shifted stiffness K − σM; G = Φ_q the
//! m × n constraint Jacobian) by the Schur complement of A: A is factorized alone (sparse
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

use crate::dense_lu::{lu_in_place, lu_solve};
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

/// Factorization of a saddle-point matrix `[A Gᵀ; G 0]` (module docs).
#[derive(Debug)]
pub(crate) struct SaddlePointSolver {
    block: SparseSolver,
    whole: SparseSolver,
    schur: Schur,
    path: Option<Path>,
    /// The whole matrix's name in error messages.
    name: &'static str,
}

impl SaddlePointSolver {
    /// The solver of the generalized-α iteration matrix.
    pub(crate) fn iteration_matrix() -> Self {
        Self::named(
            "generalized-α iteration matrix (mass/tangent block)",
            "generalized-α iteration matrix",
        )
    }

    /// A solver whose block A and whole matrix are called `block` and `whole` in error messages.
    pub(crate) fn named(block: &'static str, whole: &'static str) -> Self {
        Self {
            block: SparseSolver::new(block),
            whole: SparseSolver::new(whole),
            schur: Schur::default(),
            path: None,
            name: whole,
        }
    }

    /// Factorizes `[a gᵀ; g 0]` (just `a` without `g`).
    pub(crate) fn factorize(&mut self, a: &SparseMatrix, g: Option<&SparseMatrix>) -> Result<()> {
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
                matrix: "Schur complement G A⁻¹ Gᵀ of the saddle-point matrix",
                index,
            });
        }
        s.g = Some(g.clone());
        Ok(())
    }

    /// Whether a numeric factorization is available.
    pub(crate) fn is_factorized(&self) -> bool {
        self.path.is_some()
    }

    /// Whether the solves go through a Cholesky factor of A (with the Schur complement of the
    /// constraints, if any), not an LU.
    pub(crate) fn is_cholesky(&self) -> bool {
        self.path == Some(Path::Schur) && self.block.is_cholesky()
    }

    /// Solves the saddle-point system in place (`rhs` = [r; c] of length n + m on entry,
    /// [x; μ] on exit). The integrator's path: one column, solved in `rhs` itself, no copy.
    pub(crate) fn solve_in_place(&self, rhs: &mut [f64]) -> Result<()> {
        match (self.path.expect("solve before factorize"), &self.schur.g) {
            (Path::Schur, Some(g)) => {
                self.block.solve_in_place(&mut rhs[..g.ncols()])?;
                self.correct_checked(g, rhs)
            }
            _ => {
                let rows = rhs.len();
                self.solve_columns_in_place(MatMut::from_column_major_slice_mut(rhs, rows, 1))
            }
        }
    }

    /// Solves the saddle-point system in place for every column of `rhs` ((n + m) × k).
    pub(crate) fn solve_columns_in_place(&self, mut rhs: MatMut<'_, f64>) -> Result<()> {
        match self.path.expect("solve before factorize") {
            Path::Whole => self.whole.solve_columns_in_place(rhs),
            Path::Schur => {
                let Some(g) = &self.schur.g else {
                    return self.block.solve_columns_in_place(rhs);
                };
                let (n, m) = (g.ncols(), g.nrows());
                self.block
                    .solve_columns_in_place(rhs.as_mut().subrows_mut(0, n))?;
                let mut column = vec![0.0; n + m];
                for j in 0..rhs.ncols() {
                    column
                        .iter_mut()
                        .zip(rhs.as_ref().col(j).iter())
                        .for_each(|(o, v)| *o = *v);
                    self.correct_checked(g, &mut column)?;
                    rhs.as_mut()
                        .col_mut(j)
                        .iter_mut()
                        .zip(&column)
                        .for_each(|(o, v)| *o = *v);
                }
                Ok(())
            }
        }
    }

    /// [`Self::correct`], then a singular-matrix error if the result is not finite.
    fn correct_checked(&self, g: &SparseMatrix, column: &mut [f64]) -> Result<()> {
        self.correct(g, column);
        match first_non_finite(column) {
            Some(index) => Err(DynamicsError::SingularMatrix {
                matrix: self.name,
                index,
            }),
            None => Ok(()),
        }
    }

    /// [x₀; c] → [x; μ] for one column whose x-part already holds x₀ = A⁻¹ r (module docs).
    fn correct(&self, g: &SparseMatrix, column: &mut [f64]) {
        let s = &self.schur;
        let (n, m) = (g.ncols(), g.nrows());
        let (x, c) = column.split_at_mut(n);
        // μ = S⁻¹ (G x₀ − c), written into the multiplier part.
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
        let mut solver = SaddlePointSolver::iteration_matrix();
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

    /// Reference: the residual of `[A Gᵀ; G 0] X − B` for three right-hand sides at once,
    /// zero to round-off, and each column equal to its single-column solve.
    #[test]
    fn several_columns_are_solved_as_each_alone() {
        let n = 12;
        let (a, g) = system(n);
        let whole = saddle_point(&a, &g);
        let mut solver = SaddlePointSolver::named("A", "[A Gᵀ; G 0]");
        solver.factorize(&a, Some(&g)).unwrap();
        assert!(solver.is_cholesky());
        let b: Vec<f64> = (0..3 * (n + 2)).map(|i| (i as f64 * 0.37).cos()).collect();
        let mut x = b.clone();
        solver
            .solve_columns_in_place(MatMut::from_column_major_slice_mut(&mut x, n + 2, 3))
            .unwrap();
        for c in 0..3 {
            let column = &x[c * (n + 2)..(c + 1) * (n + 2)];
            for (r, bi) in mul(&whole, column).iter().zip(&b[c * (n + 2)..]) {
                assert!((r - bi).abs() < 1e-13, "column {c}: {r} vs {bi}");
            }
            let mut alone = b[c * (n + 2)..(c + 1) * (n + 2)].to_vec();
            solver.solve_in_place(&mut alone).unwrap();
            assert_eq!(alone, column, "column {c}");
        }
    }

    /// A singular A (a zero row and column, as a massless coordinate held only by the
    /// constraints) cannot be factorized alone: the whole saddle-point matrix is, by LU.
    #[test]
    fn singular_block_falls_back_to_the_whole_matrix() {
        let a = from_triplets(2, 2, &[(0, 0, 2.0)]);
        let g = from_triplets(1, 2, &[(0, 1, 1.0)]);
        let mut solver = SaddlePointSolver::iteration_matrix();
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
