//! Sparse direct solvers on [`SparseMatrix`] built on faer 0.24: an LU with partial pivoting
//! that keeps its symbolic analysis (column ordering, elimination structure) as long as the
//! matrix pattern does not change, a Cholesky factorization for symmetric positive definite
//! matrices, and [`SparseSolver`], which keeps both symbolic analyses and uses Cholesky
//! whenever the matrix is numerically symmetric and positive definite (about half the
//! factorization and solve time of LU on a plate's iteration matrix). Solves check the
//! solution for non-finite values, since faer's numeric LU does not report a zero pivot.

use crate::error::{DynamicsError, Result};
use crate::sparse::SparseMatrix;
use crate::sparse::column;
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::{Llt, Lu, SymbolicLlt, SymbolicLu};
use faer::{Conj, MatMut, Side};

/// The stored pattern of a matrix in compact CSC form.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Pattern {
    nrows: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

impl Pattern {
    fn of(a: &SparseMatrix) -> Self {
        let mut col_ptr = Vec::with_capacity(a.ncols() + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for j in 0..a.ncols() {
            row_idx.extend_from_slice(column(a, j).0);
            col_ptr.push(row_idx.len());
        }
        Self {
            nrows: a.nrows(),
            col_ptr,
            row_idx,
        }
    }

    fn matches(&self, a: &SparseMatrix) -> bool {
        self.nrows == a.nrows()
            && self.col_ptr.len() == a.ncols() + 1
            && (0..a.ncols()).all(|j| column(a, j).0 == &self.row_idx[self.col_ptr[j]..self.col_ptr[j + 1]])
    }
}

/// Counters of a factorization cache.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FactorizationCounts {
    /// Symbolic analyses performed.
    pub symbolic: usize,
    /// Numeric factorizations performed.
    pub numeric: usize,
}

/// Stored values of the Cholesky factor L that [`SparseSolver`] builds for a matrix of `a`'s
/// pattern (faer's default fill-reducing ordering and supernodal choice, as in
/// `SymbolicLlt::try_new`), including the zeros that supernodes store. One solve with one
/// right-hand side reads all of them twice (forward and backward substitution): 16 bytes and
/// 4 flops per value. A figure for the benchmarks' bytes-per-step arithmetic.
pub fn cholesky_factor_values(a: &SparseMatrix) -> Result<usize> {
    use faer::sparse::linalg::cholesky::factorize_symbolic_cholesky;
    let symbolic =
        factorize_symbolic_cholesky(a.symbolic(), Side::Lower, Default::default(), Default::default())
            .map_err(|e| factorization_error("matrix of the factor-size estimate", e))?;
    Ok(symbolic.len_val())
}

/// The error of a failed symbolic or numeric factorization of `matrix`.
fn factorization_error(matrix: &'static str, e: impl core::fmt::Debug) -> DynamicsError {
    DynamicsError::Factorization {
        matrix,
        detail: format!("{e:?}"),
    }
}

/// Sparse LU with partial pivoting that reuses its symbolic factorization while the pattern of
/// the factorized matrix stays the same.
#[derive(Debug)]
pub struct SparseLu {
    matrix: &'static str,
    symbolic: Option<(Pattern, SymbolicLu<usize>)>,
    numeric: Option<Lu<usize, f64>>,
    counts: FactorizationCounts,
}

impl SparseLu {
    /// An empty cache; `matrix` names the matrix in error messages.
    pub fn new(matrix: &'static str) -> Self {
        Self {
            matrix,
            symbolic: None,
            numeric: None,
            counts: FactorizationCounts::default(),
        }
    }

    /// Factorizes `a` (square), reusing the symbolic analysis when the pattern is unchanged.
    pub fn factorize(&mut self, a: &SparseMatrix) -> Result<()> {
        assert_eq!(a.nrows(), a.ncols(), "LU of a non-square matrix");
        self.numeric = None;
        let reuse = matches!(&self.symbolic, Some((p, _)) if p.matches(a));
        if !reuse {
            let symbolic = SymbolicLu::try_new(a.symbolic()).map_err(|e| self.error(e))?;
            self.symbolic = Some((Pattern::of(a), symbolic));
            self.counts.symbolic += 1;
        }
        let symbolic = self.symbolic.as_ref().expect("set above").1.clone();
        let lu = Lu::try_new_with_symbolic(symbolic, a.as_ref()).map_err(|e| self.error(e))?;
        self.numeric = Some(lu);
        self.counts.numeric += 1;
        Ok(())
    }

    fn error(&self, e: impl core::fmt::Debug) -> DynamicsError {
        factorization_error(self.matrix, e)
    }

    /// Whether a numeric factorization is available.
    pub fn is_factorized(&self) -> bool {
        self.numeric.is_some()
    }

    /// Drops the numeric factorization (the symbolic analysis is kept).
    pub fn invalidate(&mut self) {
        self.numeric = None;
    }

    /// How many symbolic and numeric factorizations were performed.
    pub fn counts(&self) -> FactorizationCounts {
        self.counts
    }

    /// Solves `A x = b` in place (`rhs` holds b on entry, x on exit).
    #[track_caller]
    pub fn solve_in_place(&self, rhs: &mut [f64]) -> Result<()> {
        let n = rhs.len();
        self.solve_columns_in_place(MatMut::from_column_major_slice_mut(rhs, n, 1))
    }

    /// Solves `A X = B` in place for several right-hand sides (columns of `rhs`).
    #[track_caller]
    pub fn solve_columns_in_place(&self, mut rhs: MatMut<'_, f64>) -> Result<()> {
        let lu = self.numeric.as_ref().expect("solve before factorize");
        lu.solve_in_place_with_conj(Conj::No, rhs.as_mut());
        check_finite(self.matrix, rhs)
    }
}

fn check_finite(matrix: &'static str, rhs: MatMut<'_, f64>) -> Result<()> {
    for j in 0..rhs.ncols() {
        for i in 0..rhs.nrows() {
            if !rhs[(i, j)].is_finite() {
                return Err(DynamicsError::SingularMatrix { matrix, index: i });
            }
        }
    }
    Ok(())
}

/// A factorization of a square matrix: Cholesky when it is symmetric positive definite, LU
/// otherwise.
#[derive(Debug)]
pub enum Factorization {
    /// `A = L Lᵀ` (with a fill-reducing permutation).
    Cholesky(Llt<usize, f64>, &'static str),
    /// `P A Q = L U`.
    Lu(Box<SparseLu>),
}

impl Factorization {
    /// Tries a Cholesky factorization of the symmetric `a` (lower triangle read); falls back to
    /// LU if `a` is not numerically positive definite.
    pub fn symmetric(a: &SparseMatrix, matrix: &'static str) -> Result<Self> {
        let chol = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
            .ok()
            .and_then(|s| Llt::try_new_with_symbolic(s, a.as_ref(), Side::Lower).ok());
        match chol {
            Some(llt) => Ok(Self::Cholesky(llt, matrix)),
            None => Self::general(a, matrix),
        }
    }

    /// An LU factorization of `a`.
    pub fn general(a: &SparseMatrix, matrix: &'static str) -> Result<Self> {
        let mut lu = SparseLu::new(matrix);
        lu.factorize(a)?;
        Ok(Self::Lu(Box::new(lu)))
    }

    /// Whether this is a Cholesky factorization.
    pub fn is_cholesky(&self) -> bool {
        matches!(self, Self::Cholesky(..))
    }

    /// Solves `A X = B` in place for the columns of `rhs`.
    pub fn solve_columns_in_place(&self, mut rhs: MatMut<'_, f64>) -> Result<()> {
        match self {
            Self::Cholesky(llt, matrix) => {
                llt.solve_in_place_with_conj(Conj::No, rhs.as_mut());
                check_finite(matrix, rhs)
            }
            Self::Lu(lu) => lu.solve_columns_in_place(rhs),
        }
    }
}

/// Whether `a` is square and symmetric to round-off: |a_ij − a_ji| ≤ 1e-12 (|a_ij| + |a_ji|)
/// + 1e-14 max|a| for every stored entry (a missing mirror entry counts as 0).
pub fn is_numerically_symmetric(a: &SparseMatrix) -> bool {
    if a.nrows() != a.ncols() {
        return false;
    }
    let max = a.val().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let floor = 1e-14 * max;
    (0..a.ncols()).all(|j| {
        let (rows, vals) = column(a, j);
        rows.iter().zip(vals).filter(|(i, _)| **i > j).all(|(&i, &v)| {
            let (mirror_rows, mirror_vals) = column(a, i);
            let w = mirror_rows.binary_search(&j).map_or(0.0, |k| mirror_vals[k]);
            (v - w).abs() <= 1e-12 * (v.abs() + w.abs()) + floor
        })
    })
}

/// The numeric factor held by a [`SparseSolver`].
#[derive(Debug)]
enum Numeric {
    Cholesky(Llt<usize, f64>),
    Lu,
}

/// A sparse direct solver for a sequence of square matrices with (mostly) the same pattern:
/// Cholesky with a cached symbolic analysis while the matrix is numerically symmetric and
/// positive definite, LU with partial pivoting (also cached) otherwise. A pattern whose
/// Cholesky factorization failed once goes to LU directly from then on.
#[derive(Debug)]
pub struct SparseSolver {
    matrix: &'static str,
    lu: SparseLu,
    cholesky: Option<(Pattern, SymbolicLlt<usize>)>,
    lu_only: Option<Pattern>,
    numeric: Option<Numeric>,
    counts: FactorizationCounts,
}

impl SparseSolver {
    /// An empty solver; `matrix` names the matrix in error messages.
    pub fn new(matrix: &'static str) -> Self {
        Self {
            matrix,
            lu: SparseLu::new(matrix),
            cholesky: None,
            lu_only: None,
            numeric: None,
            counts: FactorizationCounts::default(),
        }
    }

    /// Factorizes `a` (square).
    pub fn factorize(&mut self, a: &SparseMatrix) -> Result<()> {
        assert_eq!(a.nrows(), a.ncols(), "factorization of a non-square matrix");
        self.numeric = None;
        let lu_only = self.lu_only.as_ref().is_some_and(|p| p.matches(a));
        if !lu_only && is_numerically_symmetric(a) {
            if !matches!(&self.cholesky, Some((p, _)) if p.matches(a)) {
                let symbolic = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
                    .map_err(|e| factorization_error(self.matrix, e))?;
                self.cholesky = Some((Pattern::of(a), symbolic));
                self.counts.symbolic += 1;
            }
            let symbolic = self.cholesky.as_ref().expect("set above").1.clone();
            if let Ok(llt) = Llt::try_new_with_symbolic(symbolic, a.as_ref(), Side::Lower) {
                self.numeric = Some(Numeric::Cholesky(llt));
                self.counts.numeric += 1;
                return Ok(());
            }
            self.lu_only = Some(Pattern::of(a));
        }
        self.lu.factorize(a)?;
        self.numeric = Some(Numeric::Lu);
        Ok(())
    }

    /// Whether a numeric factorization is available.
    pub fn is_factorized(&self) -> bool {
        self.numeric.is_some()
    }

    /// Whether the current factorization is a Cholesky factorization.
    pub fn is_cholesky(&self) -> bool {
        matches!(self.numeric, Some(Numeric::Cholesky(_)))
    }

    /// Drops the numeric factorization (the symbolic analyses are kept).
    pub fn invalidate(&mut self) {
        self.numeric = None;
        self.lu.invalidate();
    }

    /// Symbolic and numeric factorizations performed (Cholesky and LU together).
    pub fn counts(&self) -> FactorizationCounts {
        let lu = self.lu.counts();
        FactorizationCounts {
            symbolic: self.counts.symbolic + lu.symbolic,
            numeric: self.counts.numeric + lu.numeric,
        }
    }

    /// Solves `A x = b` in place (`rhs` holds b on entry, x on exit).
    #[track_caller]
    pub fn solve_in_place(&self, rhs: &mut [f64]) -> Result<()> {
        let n = rhs.len();
        self.solve_columns_in_place(MatMut::from_column_major_slice_mut(rhs, n, 1))
    }

    /// Solves `A X = B` in place for several right-hand sides (columns of `rhs`).
    #[track_caller]
    pub fn solve_columns_in_place(&self, mut rhs: MatMut<'_, f64>) -> Result<()> {
        match self.numeric.as_ref().expect("solve before factorize") {
            Numeric::Cholesky(llt) => {
                llt.solve_in_place_with_conj(Conj::No, rhs.as_mut());
                check_finite(self.matrix, rhs)
            }
            Numeric::Lu => self.lu.solve_columns_in_place(rhs),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sparse::{from_triplets, mul};

    fn tridiagonal(n: usize, d: f64) -> SparseMatrix {
        let mut t = Vec::new();
        for i in 0..n {
            t.push((i, i, d));
            if i + 1 < n {
                t.push((i, i + 1, -1.0));
                t.push((i + 1, i, -1.0));
            }
        }
        from_triplets(n, n, &t)
    }

    /// Reference: a tridiagonal matrix has no fill under any elimination order that AMD picks
    /// for a path graph, so L stores its n diagonal and n − 1 sub-diagonal values; a dense
    /// 6 × 6 matrix's L stores n(n + 1)/2 = 21.
    #[test]
    fn factor_size_of_matrices_with_known_fill() {
        assert_eq!(cholesky_factor_values(&tridiagonal(40, 4.0)).unwrap(), 79);
        let dense: Vec<_> = (0..6)
            .flat_map(|i| (0..6).map(move |j| (i, j, if i == j { 7.0 } else { 1.0 })))
            .collect();
        assert_eq!(cholesky_factor_values(&from_triplets(6, 6, &dense)).unwrap(), 21);
    }

    #[test]
    fn lu_solves_and_reuses_the_symbolic_analysis() {
        // Reference: the residual A x − b, which must vanish to round-off.
        let mut lu = SparseLu::new("test matrix");
        for d in [3.0, 4.0] {
            let a = tridiagonal(20, d);
            lu.factorize(&a).unwrap();
            let b: Vec<f64> = (0..20).map(|i| i as f64).collect();
            let mut x = b.clone();
            lu.solve_in_place(&mut x).unwrap();
            let r = mul(&a, &x);
            for (ri, bi) in r.iter().zip(&b) {
                assert!((ri - bi).abs() < 1e-12);
            }
        }
        assert_eq!(
            lu.counts(),
            FactorizationCounts {
                symbolic: 1,
                numeric: 2
            }
        );
    }

    #[test]
    fn singular_matrix_is_an_error() {
        let a = from_triplets(2, 2, &[(0, 0, 1.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, 1.0)]);
        let mut lu = SparseLu::new("singular");
        let r = lu.factorize(&a).and_then(|_| lu.solve_in_place(&mut [1.0, 2.0]));
        assert!(r.is_err());
    }

    #[test]
    fn sparse_solver_picks_cholesky_for_spd_and_lu_otherwise() {
        // Reference: the residual A x − b of each solve, zero to round-off.
        let mut solver = SparseSolver::new("test");
        let spd = tridiagonal(30, 3.0);
        let mut nonsymmetric = spd.clone();
        nonsymmetric.val_mut()[1] += 0.5;
        let indefinite = tridiagonal(30, 0.5);
        for (a, cholesky) in [
            (&spd, true),
            (&nonsymmetric, false),
            (&indefinite, false),
            (&spd, true),
        ] {
            assert_eq!(is_numerically_symmetric(a), !std::ptr::eq(a, &nonsymmetric));
            solver.factorize(a).unwrap();
            let b: Vec<f64> = (0..30).map(|i| (i as f64).sin()).collect();
            let mut x = b.clone();
            solver.solve_in_place(&mut x).unwrap();
            let r = mul(a, &x);
            for (ri, bi) in r.iter().zip(&b) {
                assert!((ri - bi).abs() < 1e-12, "{ri} vs {bi}");
            }
            // The indefinite matrix has the SPD pattern: after its failed Cholesky the pattern
            // goes to LU, also for the SPD matrix that follows.
            let expected = cholesky && solver.lu_only.is_none();
            assert_eq!(solver.is_cholesky(), expected);
        }
        assert_eq!(solver.counts().numeric, 4);
    }

    #[test]
    fn cholesky_falls_back_to_lu_on_indefinite_matrices() {
        let spd = tridiagonal(5, 3.0);
        assert!(Factorization::symmetric(&spd, "spd").unwrap().is_cholesky());
        let indefinite = tridiagonal(5, 0.5);
        let f = Factorization::symmetric(&indefinite, "indefinite").unwrap();
        assert!(!f.is_cholesky());
        let mut x = vec![1.0; 5];
        f.solve_columns_in_place(MatMut::from_column_major_slice_mut(&mut x, 5, 1))
            .unwrap();
        let r = mul(&indefinite, &x);
        for ri in r {
            assert!((ri - 1.0).abs() < 1e-12);
        }
    }
}
