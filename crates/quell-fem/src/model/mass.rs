//! Products with the model's constant mass matrix. Eq. (26) gives M = m ⊗ I₃ (a scalar
//! shape-function pair couples equal components only), and supports fix whole nodes, so the
//! free coordinates come node by node, 12 each: (r, r_x, r_y, r_xy) × (x, y, z). M is then a
//! block matrix over free nodes whose (I, J) block is m_IJ ⊗ I₃ with a dense 4 × 4 m_IJ, and
//! M x needs one index and 12 four-lane multiply-adds per node pair.

use std::collections::BTreeMap;

use quell_dynamics::SparseMatrix;
use wide::f64x4;

use crate::mesh::NODE_DOF;

/// Vectors per node (r, r_x, r_y, r_xy).
const VECTORS: usize = NODE_DOF / 3;

/// The node blocks m_IJ of M over free nodes, by block row I.
#[derive(Debug, Clone, Default)]
pub(super) struct NodeMass {
    row_start: Vec<usize>,
    columns: Vec<usize>,
    /// m_IJ by columns t, lanes = rows s [kg].
    blocks: Vec<[f64x4; VECTORS]>,
}

impl NodeMass {
    /// The node blocks of M, or `None` if M is not of the form (m_IJ ⊗ I₃) over whole free nodes.
    pub(super) fn from_matrix(mass: &SparseMatrix) -> Option<Self> {
        let n = mass.ncols();
        if !n.is_multiple_of(NODE_DOF) {
            return None;
        }
        let nodes = n / NODE_DOF;
        let sym = mass.symbolic();
        // m_IJ[s][t] = M[(I, s, x), (J, t, x)], read from the x columns (J, t).
        let mut blocks: BTreeMap<(usize, usize), [[f64; VECTORS]; VECTORS]> = BTreeMap::new();
        for col in (0..n).step_by(3) {
            let (j, t) = (col / NODE_DOF, (col % NODE_DOF) / 3);
            for k in sym.col_range(col) {
                let row = sym.row_idx()[k];
                if row % 3 == 0 {
                    let (i, s) = (row / NODE_DOF, (row % NODE_DOF) / 3);
                    blocks.entry((i, j)).or_insert([[0.0; VECTORS]; VECTORS])[s][t] = mass.val()[k];
                }
            }
        }
        let mut out = Self {
            row_start: vec![0],
            ..Self::default()
        };
        let mut entries = blocks.into_iter().peekable();
        for i in 0..nodes {
            while let Some(((_, j), m)) = entries.next_if(|((row, _), _)| *row == i) {
                out.columns.push(j);
                out.blocks.push(std::array::from_fn(|t| {
                    f64x4::new(std::array::from_fn(|s| m[s][t]))
                }));
            }
            out.row_start.push(out.columns.len());
        }
        out.reproduces(mass).then_some(out)
    }

    /// m_IJ[s][t], or 0 outside the stored blocks.
    fn entry(&self, i: usize, s: usize, j: usize, t: usize) -> f64 {
        let range = self.row_start[i]..self.row_start[i + 1];
        match self.columns[range.clone()].binary_search(&j) {
            Ok(k) => self.blocks[range.start + k][t].as_array()[s],
            Err(_) => 0.0,
        }
    }

    /// Whether every stored entry of M equals the expansion m_IJ ⊗ I₃, bit for bit.
    fn reproduces(&self, mass: &SparseMatrix) -> bool {
        let sym = mass.symbolic();
        (0..mass.ncols()).all(|col| {
            let (j, t, cj) = (col / NODE_DOF, (col % NODE_DOF) / 3, col % 3);
            sym.col_range(col).all(|k| {
                let row = sym.row_idx()[k];
                let (i, s, ci) = (row / NODE_DOF, (row % NODE_DOF) / 3, row % 3);
                let expected = if ci == cj { self.entry(i, s, j, t) } else { 0.0 };
                mass.val()[k] == expected
            })
        })
    }

    /// y += α M x.
    pub(super) fn mul_add(&self, x: &[f64], alpha: f64, y: &mut [f64]) {
        let nodes = self.row_start.len() - 1;
        assert_eq!(x.len(), NODE_DOF * nodes, "x has the wrong length");
        assert_eq!(y.len(), x.len(), "y has the wrong length");
        for (i, range) in self.row_start.windows(2).enumerate() {
            // Per component c: lanes s of y_(i, s, c) = Σ_J Σ_t m_iJ[s][t] x_(J, t, c).
            let mut acc = [f64x4::ZERO; 3];
            for (&j, block) in self.columns[range[0]..range[1]]
                .iter()
                .zip(&self.blocks[range[0]..range[1]])
            {
                let xj = &x[NODE_DOF * j..NODE_DOF * (j + 1)];
                for (t, column) in block.iter().enumerate() {
                    for c in 0..3 {
                        acc[c] = column.mul_add(f64x4::splat(xj[3 * t + c]), acc[c]);
                    }
                }
            }
            let yi = &mut y[NODE_DOF * i..NODE_DOF * (i + 1)];
            for c in 0..3 {
                for (s, v) in acc[c].to_array().iter().enumerate() {
                    yi[3 * s + c] = alpha.mul_add(*v, yi[3 * s + c]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quell_dynamics::sparse::{from_triplets, mul_add};

    /// Entry (a, b) of a symmetric 8 × 8 scalar mass over two nodes (4 vectors each).
    fn scalar(a: usize, b: usize) -> f64 {
        let (i, j) = (a.min(b), a.max(b));
        if i == j {
            2.0 + i as f64
        } else {
            0.1 * ((i + 3 * j) as f64).sin()
        }
    }

    /// m ⊗ I₃ over two nodes, optionally with one entry coupling x to y.
    fn expanded(coupled: bool) -> SparseMatrix {
        let mut t = Vec::new();
        for a in 0..8 {
            for b in 0..8 {
                for c in 0..3 {
                    t.push((3 * a + c, 3 * b + c, scalar(a, b)));
                }
            }
        }
        if coupled {
            t.push((0, 1, 1e-3));
        }
        from_triplets(24, 24, &t)
    }

    /// Reference: the product with the expanded sparse matrix.
    #[test]
    fn node_blocks_reproduce_the_sparse_product() {
        let m = expanded(false);
        let blocks = NodeMass::from_matrix(&m).expect("m ⊗ I₃ on whole nodes");
        let x: Vec<f64> = (0..24).map(|k| (k as f64 * 0.37).sin()).collect();
        let (mut fast, mut reference) = (vec![1.0; 24], vec![1.0; 24]);
        blocks.mul_add(&x, -2.5, &mut fast);
        mul_add(&m, &x, -2.5, &mut reference);
        for (a, b) in fast.iter().zip(&reference) {
            assert!((a - b).abs() <= 1e-14 * 10.0, "{a} vs {b}");
        }
    }

    /// A matrix that couples components is not taken for m ⊗ I₃.
    #[test]
    fn a_coupled_matrix_is_refused() {
        assert!(NodeMass::from_matrix(&expanded(true)).is_none());
    }
}
