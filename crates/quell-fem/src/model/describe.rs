//! Names of free coordinates for error messages: which panel, node, position, vector and
//! component a solver's coordinate index is.

use super::Model;

/// The nodal vectors in the order of Eq. 9.
const SLOTS: [&str; 4] = ["r", "r_x", "r_y", "r_xy"];
const COMPONENTS: [&str; 3] = ["x", "y", "z"];

impl Model {
    /// "panel 'board', node (8, 3) at (0.660, 0.240) m, r_x.z" for free coordinate `i`, or
    /// "free coordinate i (out of range)".
    pub fn describe_free_coordinate(&self, i: usize) -> String {
        let Some(&k) = self.full_of_free.get(i) else {
            return format!("free coordinate {i} (out of range)");
        };
        let (node, slot, component) = (k / 12, (k % 12) / 3, k % 3);
        let vector = format!("{}.{}", SLOTS[slot], COMPONENTS[component]);
        let panel = self.mesh.panels.iter().find(|p| {
            let [nx, ny] = p.counts();
            (p.first_node..p.first_node + (nx + 1) * (ny + 1)).contains(&node)
        });
        match panel {
            Some(p) => {
                let local = node - p.first_node;
                let columns = p.counts()[0] + 1;
                let (a, b) = (local % columns, local / columns);
                format!(
                    "panel '{}', node ({a}, {b}) at ({:.3}, {:.3}) m, {vector} (free coordinate {i})",
                    p.spec.name,
                    a as f64 * p.element_length_m,
                    b as f64 * p.element_width_m
                )
            }
            None => format!("node {node}, {vector} (free coordinate {i})"),
        }
    }
}
