//! The shift-invert operator `T = S M`, `S = (K − σM)⁻¹` restricted to Φ_q x = 0, and the
//! fixed-seed generator of start vectors.

use crate::error::Result;
use crate::saddle::SaddlePointSolver;
use crate::sparse::{SparseMatrix, add_scaled, mul, mul_add, mul_transpose_add};
use faer::{Mat, MatRef};

/// `T = S M` with `S = (K − σM)⁻¹` restricted to Φ_q x = 0: `T v` is the x-part of the
/// solution of `[K − σM, Φ_qᵀ; Φ_q, 0] [x; μ] = [M v; 0]`, solved through the Cholesky factor
/// of K − σM and the Schur complement of the constraints (LU where K − σM is indefinite).
pub(super) struct ShiftInvert<'a> {
    pub mass: &'a SparseMatrix,
    pub factor: SaddlePointSolver,
    /// K − σM and Φ_q, for the refinement step of a constrained solve.
    shifted: SparseMatrix,
    constraints: Option<&'a SparseMatrix>,
    /// Coordinates n.
    pub n: usize,
    /// Constraint rows m.
    m: usize,
    /// Single-vector solves so far.
    pub applications: usize,
}

impl<'a> ShiftInvert<'a> {
    pub fn new(
        k: &SparseMatrix,
        mass: &'a SparseMatrix,
        constraints: Option<&'a SparseMatrix>,
        sigma: f64,
    ) -> Result<Self> {
        let shifted = add_scaled(k, mass, -sigma);
        let mut factor = SaddlePointSolver::named("shifted stiffness K − σM", "shifted saddle-point matrix");
        factor.factorize(&shifted, constraints)?;
        let m = constraints.map_or(0, |g| g.nrows());
        Ok(Self {
            mass,
            factor,
            shifted,
            constraints,
            n: k.ncols(),
            m,
            applications: 0,
        })
    }

    /// T v for every column v, given the columns M v (n × k); returns n × k. With constraints,
    /// one step of iterative refinement on the whole saddle-point system follows the Schur
    /// solve, whose round-off in x₀ = (K − σM)⁻¹ M v and in the Schur correction would
    /// otherwise limit the eigen-residuals (about 1e-8 instead of 1e-12 on the eight-panel
    /// wing).
    pub fn apply_to_mass_products(&mut self, mv: MatRef<'_, f64>) -> Result<Mat<f64>> {
        let k = mv.ncols();
        let mut rhs = Mat::<f64>::zeros(self.n + self.m, k);
        rhs.subrows_mut(0, self.n).copy_from(mv);
        self.factor.solve_columns_in_place(rhs.as_mut())?;
        if let Some(g) = self.constraints {
            let mut correction = Mat::<f64>::zeros(self.n + self.m, k);
            for j in 0..k {
                let solution: Vec<f64> = rhs.col(j).iter().copied().collect();
                let (x, mu) = solution.split_at(self.n);
                // [M v; 0] − [K − σM, Gᵀ; G, 0] [x; μ].
                let mut r: Vec<f64> = mv
                    .col(j)
                    .iter()
                    .copied()
                    .chain(std::iter::repeat_n(0.0, self.m))
                    .collect();
                let (r_x, r_mu) = r.split_at_mut(self.n);
                mul_add(&self.shifted, x, -1.0, r_x);
                mul_transpose_add(g, mu, -1.0, r_x);
                mul_add(g, x, -1.0, r_mu);
                correction
                    .col_mut(j)
                    .iter_mut()
                    .zip(r)
                    .for_each(|(c, ri)| *c = ri);
            }
            self.factor.solve_columns_in_place(correction.as_mut())?;
            rhs += correction;
        }
        self.applications += k;
        Ok(rhs.subrows(0, self.n).to_owned())
    }

    /// T x for every vector x.
    pub fn apply(&mut self, x: &[Vec<f64>]) -> Result<Vec<Vec<f64>>> {
        let mut mv = Mat::<f64>::zeros(self.n, x.len());
        for (j, v) in x.iter().enumerate() {
            let product = mul(self.mass, v);
            mv.col_mut(j).iter_mut().zip(product).for_each(|(o, p)| *o = p);
        }
        let t = self.apply_to_mass_products(mv.as_ref())?;
        Ok((0..x.len()).map(|j| t.col(j).iter().copied().collect()).collect())
    }
}

/// SplitMix64, uniform in [−1, 1).
pub(super) struct Random(pub u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    pub fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
}
