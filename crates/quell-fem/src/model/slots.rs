//! Where each node's 12 coordinates sit in the free vector. Supports fix whole nodes, and free
//! coordinates keep the node order, so a free node's coordinates are one contiguous run: the
//! residual gathers and scatters an element as four 12-value copies, without the full vector.

use super::pattern::FIXED;
use crate::element::ELEMENT_DOF;
use crate::mesh::{Mesh, NODE_DOF};

/// Per node: the free index of its first coordinate, or `None` if the node is fixed.
#[derive(Debug, Clone, Default)]
pub(super) struct NodeSlots {
    offsets: Vec<Option<usize>>,
}

impl NodeSlots {
    /// The slots of every node; panics if a node is only partly fixed (no support does that).
    pub(super) fn new(free_of_full: &[usize], node_count: usize) -> Self {
        let offsets = (0..node_count)
            .map(|n| {
                let first = free_of_full[NODE_DOF * n];
                let run = &free_of_full[NODE_DOF * n..NODE_DOF * (n + 1)];
                if first == FIXED {
                    assert!(run.iter().all(|&i| i == FIXED), "node {n} is only partly fixed");
                    None
                } else {
                    assert!(
                        run.iter().enumerate().all(|(k, &i)| i == first + k),
                        "node {n} is only partly fixed"
                    );
                    Some(first)
                }
            })
            .collect();
        Self { offsets }
    }

    /// Element `e`'s coordinates from the free vector `x`, with `fixed(k)` for the k-th
    /// coordinate of a fixed node (its reference value for positions, 0 for velocities).
    pub(super) fn gather(
        &self,
        mesh: &Mesh,
        e: usize,
        x: &[f64],
        fixed: impl Fn(usize) -> f64,
    ) -> [f64; ELEMENT_DOF] {
        let mut out = [0.0; ELEMENT_DOF];
        for (node, chunk) in mesh.elements[e].nodes.iter().zip(out.chunks_exact_mut(NODE_DOF)) {
            match self.offsets[*node] {
                Some(o) => chunk.copy_from_slice(&x[o..o + NODE_DOF]),
                None => chunk
                    .iter_mut()
                    .enumerate()
                    .for_each(|(k, v)| *v = fixed(NODE_DOF * node + k)),
            }
        }
        out
    }

    /// Adds element `e`'s vector `f_e` to the free vector `out` (fixed nodes dropped).
    pub(super) fn scatter(&self, mesh: &Mesh, e: usize, f_e: &[f64; ELEMENT_DOF], out: &mut [f64]) {
        for (node, chunk) in mesh.elements[e].nodes.iter().zip(f_e.chunks_exact(NODE_DOF)) {
            if let Some(o) = self.offsets[*node] {
                out[o..o + NODE_DOF]
                    .iter_mut()
                    .zip(chunk)
                    .for_each(|(y, v)| *y += v);
            }
        }
    }
}
