//! Figure data from the scenario's model: mode shapes as the displacement along each panel's
//! normal at its nodes, and the patches' outlines.

use quell_fem::Model;
use quell_fem::mesh::NODE_DOF;
use quell_fem::piezo::Patch;

use super::result::{ModeShape, PanelGrid, PatchOutline};
use crate::analysis::ModeSummary;

/// The first `count` modes on the node grids of every panel.
pub(crate) fn mode_shapes(model: &Model, modes: &[ModeSummary], count: usize) -> Vec<ModeShape> {
    modes
        .iter()
        .take(count)
        .enumerate()
        .map(|(k, m)| {
            let mut full = vec![0.0; model.full_dof()];
            for (&i, &v) in model.full_indices().iter().zip(&m.shape) {
                full[i] = v;
            }
            let panels = model
                .mesh()
                .panels
                .iter()
                .map(|p| {
                    let [ex, ey] = p.counts();
                    let normal = p.normal();
                    let values = (0..=ey)
                        .flat_map(|j| (0..=ex).map(move |i| (i, j)))
                        .map(|(i, j)| {
                            let base = NODE_DOF * p.node(i, j);
                            (0..3).map(|c| full[base + c] * normal[c]).sum()
                        })
                        .collect();
                    PanelGrid {
                        name: p.spec.name.clone(),
                        length_m: p.spec.length_m,
                        width_m: p.spec.width_m,
                        nx: ex + 1,
                        ny: ey + 1,
                        values,
                    }
                })
                .collect();
            ModeShape {
                mode: k + 1,
                frequency_hz: m.frequency_hz,
                panels,
            }
        })
        .collect()
}

/// The outlines of `patches`.
pub(crate) fn outlines(patches: &[Patch]) -> Vec<PatchOutline> {
    patches
        .iter()
        .map(|p| PatchOutline {
            name: p.name.clone(),
            role: p.role,
            panel: p.panel,
            polygon_m: p.polygon_m.clone(),
        })
        .collect()
}
