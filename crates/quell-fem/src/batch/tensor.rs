//! Sum factorization on a tensor-product Gauss rule: N_i(ξ, η) = S_p(ξ) V_q(η) (Eq. 7), so the
//! derivative vectors at the 4 × 4 points of a rectangle follow from two short contractions,
//! first over p for the four ξ points at once (lanes), then over q for each η row — 384
//! multiply-adds for the five vectors at 16 points instead of 960 — and the scatter Sᵀ g runs
//! the same two contractions backwards.

use wide::f64x4;

use super::lanes::V3;
use crate::element::ELEMENT_DOF;
use crate::quadrature;
use crate::shape::{self, PAIRS, SHAPE_COUNT, SLOT_COUNT, slot};

/// Points per direction of a tensor block (= lanes).
const GAUSS: usize = 4;

/// The element's coordinate block of shape function S_p V_q, `[p][q]`.
const BLOCK_OF: [[usize; 4]; 4] = {
    let mut table = [[0; 4]; 4];
    let mut i = 0;
    while i < SHAPE_COUNT {
        let (p, q) = PAIRS[i];
        table[p][q] = i;
        i += 1;
    }
    table
};

/// One row of a block: the four points at one η.
#[derive(Debug, Clone)]
struct Row {
    /// V_q and its y-derivatives at the row's η, `[order][q]` [1, 1/m, 1/m²].
    along_y: [[f64; 4]; 3],
    /// Quadrature weight × area of each point of the row [m²].
    weight_m2: f64x4,
}

/// A 4 × 4 Gauss rule on a rectangle of the element, all points of one section.
#[derive(Debug, Clone)]
pub struct TensorBlock {
    /// S_p and its x-derivatives at the four ξ points, `[order][p]`, lanes = points [1, 1/m, 1/m²].
    along_x: [[f64x4; 4]; 3],
    rows: [Row; GAUSS],
    /// Section of the block's points.
    pub(super) section: usize,
}

/// Per coordinate block q and component c: Σ_p S_p^(j)(ξ_a) x_(p,q),c, `[j][q][c]`, lanes = ξ_a.
/// The slots take (x order, y order) = r_x (1, 0), r_y (0, 1), r_xx (2, 0), r_yy (0, 2),
/// r_xy (1, 1) of S_p^(j) V_q^(k).
pub(super) type Partial = [[[f64x4; 3]; 4]; 3];

impl TensorBlock {
    /// The 4 × 4 Gauss rule on ξ ∈ [xi.0, xi.1], η ∈ [eta.0, eta.1] of an a × b element.
    pub fn gauss(xi: [f64; 2], eta: [f64; 2], size_m: [f64; 2], section: usize) -> Self {
        let [a, b] = size_m;
        let g = quadrature::gauss_unit(GAUSS);
        let (dxi, deta) = (xi[1] - xi[0], eta[1] - eta[0]);
        let at_x: Vec<[[f64; 4]; 3]> = g
            .iter()
            .map(|(t, _)| shape::hermite_1d(xi[0] + t * dxi, a))
            .collect();
        let along_x = std::array::from_fn(|j| {
            std::array::from_fn(|p| f64x4::new(std::array::from_fn(|l| at_x[l][j][p])))
        });
        let rows = std::array::from_fn(|r| {
            let (t, wy) = g[r];
            Row {
                along_y: shape::hermite_1d(eta[0] + t * deta, b),
                weight_m2: f64x4::new(std::array::from_fn(|l| g[l].1 * wy * dxi * deta * a * b)),
            }
        });
        Self {
            along_x,
            rows,
            section,
        }
    }

    /// Number of η rows (point batches) of the block.
    pub(super) fn row_count(&self) -> usize {
        GAUSS
    }

    /// Weights of row `r` [m²].
    pub(super) fn weights(&self, r: usize) -> f64x4 {
        self.rows[r].weight_m2
    }

    /// First contraction of x = S q: over p, for the four ξ points at once.
    #[inline(always)]
    pub(super) fn partial(&self, x: &[f64; ELEMENT_DOF]) -> Partial {
        let mut u = [[[f64x4::ZERO; 3]; 4]; 3];
        for q in 0..4 {
            for p in 0..4 {
                let i = BLOCK_OF[p][q];
                let xi = [
                    f64x4::splat(x[3 * i]),
                    f64x4::splat(x[3 * i + 1]),
                    f64x4::splat(x[3 * i + 2]),
                ];
                for j in 0..3 {
                    let s = self.along_x[j][p];
                    for c in 0..3 {
                        u[j][q][c] = s.mul_add(xi[c], u[j][q][c]);
                    }
                }
            }
        }
        u
    }

    /// Second contraction: the five derivative vectors of row `r` from [`Self::partial`].
    /// Each partial sum is loaded once and feeds every slot that needs it.
    #[inline(always)]
    pub(super) fn row_derivatives(&self, u: &Partial, r: usize) -> [V3; SLOT_COUNT] {
        let v = &self.rows[r].along_y;
        let mut d = [[f64x4::ZERO; 3]; SLOT_COUNT];
        for q in 0..4 {
            let [v0, v1, v2] = [0, 1, 2].map(|k| f64x4::splat(v[k][q]));
            for c in 0..3 {
                let (u0, u1, u2) = (u[0][q][c], u[1][q][c], u[2][q][c]);
                d[slot::X][c] = v0.mul_add(u1, d[slot::X][c]);
                d[slot::XY][c] = v1.mul_add(u1, d[slot::XY][c]);
                d[slot::Y][c] = v1.mul_add(u0, d[slot::Y][c]);
                d[slot::YY][c] = v2.mul_add(u0, d[slot::YY][c]);
                d[slot::XX][c] = v0.mul_add(u2, d[slot::XX][c]);
            }
        }
        d
    }

    /// Adds the weighted gradient `wg` of row `r` to the back-contraction `z` (transpose of
    /// [`Self::row_derivatives`]).
    #[inline(always)]
    pub(super) fn row_scatter(&self, wg: &[V3; SLOT_COUNT], r: usize, z: &mut Partial) {
        let v = &self.rows[r].along_y;
        for q in 0..4 {
            let [v0, v1, v2] = [0, 1, 2].map(|k| f64x4::splat(v[k][q]));
            for c in 0..3 {
                z[0][q][c] = v2.mul_add(wg[slot::YY][c], v1.mul_add(wg[slot::Y][c], z[0][q][c]));
                z[1][q][c] = v1.mul_add(wg[slot::XY][c], v0.mul_add(wg[slot::X][c], z[1][q][c]));
                z[2][q][c] = v0.mul_add(wg[slot::XX][c], z[2][q][c]);
            }
        }
    }

    /// Transpose of [`Self::partial`]: adds Σ_j S_p^(j) z[j][q] to the lane accumulators of
    /// coordinate block (p, q).
    #[inline(always)]
    pub(super) fn finish_scatter(&self, z: &Partial, acc: &mut [V3; SHAPE_COUNT]) {
        for p in 0..4 {
            for q in 0..4 {
                let out = &mut acc[BLOCK_OF[p][q]];
                for c in 0..3 {
                    let mut s = out[c];
                    for j in 0..3 {
                        s = self.along_x[j][p].mul_add(z[j][q][c], s);
                    }
                    out[c] = s;
                }
            }
        }
    }
}
