//! Free coordinates are named by panel, node, position, nodal vector and component (for
//! error messages): a 2 × 1 panel clamped at x = 0 keeps nodes (1..=2, 0..=1), 12 coordinates
//! each in the order r, r_x, r_y, r_xy (Eq. 9) × x, y, z.

mod common;

use common::*;
use quell_fem::Model;

#[test]
fn names_panel_node_position_vector_and_component() {
    let spec = cantilever(isotropic(210e9, 0.3, 7850.0), panel(1.0, 0.5, 0.01, [2, 1]));
    let model = Model::build(&spec).expect("valid model");
    let first = model.describe_free_coordinate(0);
    assert!(first.contains("node (1, 0) at (0.500, 0.000) m, r.x"), "{first}");
    let fifth = model.describe_free_coordinate(5);
    assert!(
        fifth.contains("node (1, 0)") && fifth.contains("r_x.z"),
        "{fifth}"
    );
    let last = model.describe_free_coordinate(model.free_dof() - 1);
    assert!(last.contains("node (2, 1) at (1.000, 0.500) m, r_xy.z"), "{last}");
    assert!(model.describe_free_coordinate(10_000).contains("out of range"));
}
