//! Joints as plain data: [`Joint`] connects a point of one panel to a point of another (hinge,
//! rigid) or to the ground (spherical), optionally with a lumped mass and, for a hinge, a
//! rotational spring and damper about its axis.

/// A joint between panels or from a panel to the ground: `quell_fem::spec::JointSpec` with its
/// points on named panels, and the hinge hardware's lumped mass (a
/// `quell_fem::spec::PointMassSpec` at the first point) kept with the joint it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Unique non-empty name (among joints).
    pub name: String,
    /// What the joint constrains.
    pub kind: JointKind,
    /// The joined points: two on different panels for hinge and rigid joints (they coincide in
    /// space within [`JOINT_TOLERANCE_M`]), one for a spherical joint to the ground.
    ///
    /// [`JOINT_TOLERANCE_M`]: crate::JOINT_TOLERANCE_M
    pub points: Vec<JointPoint>,
    /// Lumped mass at the joint \[kg\], ≥ 0 (the hinge hardware; default 0).
    pub mass_kg: f64,
}

/// One end of a joint: `quell_fem::spec::PanelPoint` with the panel named instead of indexed.
#[derive(Clone, Debug, PartialEq)]
pub struct JointPoint {
    /// Name of the panel.
    pub panel: String,
    /// Panel coordinates (ξ, η) of the point \[m\], inside the panel.
    pub at_m: [f64; 2],
}

/// What a joint constrains: the model's own (`quell_fem::spec::JointKind`), spelled `hinge`,
/// `rigid` and `spherical` in files. A scenario's hinge axis defaults to the first panel's
/// `y_axis`, its spring and damper to 0.
pub use quell_fem::spec::JointKind;
