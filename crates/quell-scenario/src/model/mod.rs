//! The validated scenario as plain data: what [`Scenario::from_toml_str`] returns and what the
//! finite-element conversion reads. Every number is in SI units (named in the field) and was
//! checked finite and in range; every name reference resolves. Building a value by hand skips
//! those checks: serialise and parse it again to validate it.
//!
//! [`Scenario::from_toml_str`]: crate::Scenario::from_toml_str

mod dynamics;
mod joint;
mod patch;
mod study;

pub use dynamics::{Damping, InitialCondition, RayleighSplit, Simulation, TimeFunction};
pub use joint::{Joint, JointKind, JointPoint};
pub use patch::{CatalogOverrides, CustomPatch, Patch, PatchElectrode, PatchKind, Role, Side, VoltageLoad};
pub use study::{
    AmplifierSettings, ControlLaw, ControllerSetting, FeedbackSetting, PlantSettings, RigSettings,
    RobustSettings, Study, TestSetting, TuningSettings,
};

/// One complete scenario: materials, panels, their supports, probes and loads, piezo patches,
/// joints, damping and time-simulation settings. The fields after `loads` were added with the
/// dynamics and study keys; each has a default ([`Vec::new`], [`Damping::None`], `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Short identifier (non-empty), used in reports and file names.
    pub name: String,
    /// One-line human description, if given.
    pub description: Option<String>,
    /// Analysis settings (all defaulted when the `[analysis]` table is absent).
    pub analysis: Analysis,
    /// Materials, referenced by name from panels; names are unique.
    pub materials: Vec<Material>,
    /// Panels (at least one); names are unique.
    pub panels: Vec<Panel>,
    /// Boundary conditions, each on one edge of one panel.
    pub supports: Vec<Support>,
    /// Points whose response the studies report; names are unique.
    pub probes: Vec<Probe>,
    /// Mechanical loads, in file order.
    pub loads: Vec<Load>,
    /// Piezoelectric patches; names are unique.
    pub patches: Vec<Patch>,
    /// Voltage loads on patches (`[[loads]]` of kind `voltage`), in file order.
    pub voltage_loads: Vec<VoltageLoad>,
    /// Joints between panels or to the ground; names are unique.
    pub joints: Vec<Joint>,
    /// Structural damping (default none).
    pub damping: Damping,
    /// Time-simulation settings, if the scenario has a `[simulation]` table.
    pub simulation: Option<Simulation>,
    /// The study settings (`[rig]`, `[plant]`, `[[controllers]]`, `[tuning]`, `[[tests]]`),
    /// all defaulted when absent.
    pub study: Study,
}

/// Analysis settings.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Analysis {
    /// Number of vibration modes to compute (≥ 1; default [`Analysis::DEFAULT_MODES`]).
    pub modes: usize,
    /// Number of load increments of a nonlinear static solve (≥ 1; default
    /// [`Analysis::DEFAULT_LOAD_STEPS`]).
    pub load_steps: usize,
}

impl Analysis {
    /// Default number of modes.
    pub const DEFAULT_MODES: usize = 10;
    /// Default number of load steps.
    pub const DEFAULT_LOAD_STEPS: usize = 10;
}

impl Default for Analysis {
    fn default() -> Self {
        Self {
            modes: Self::DEFAULT_MODES,
            load_steps: Self::DEFAULT_LOAD_STEPS,
        }
    }
}

/// A named homogeneous material and its elastic law (plane stress in the panel): the model's
/// own description. Isotropic: Young's modulus > 0, Poisson ratio in (−1, 0.5); orthotropic
/// in the panel plane (direction 1 along the panel's x axis, 2 along its y axis): moduli > 0
/// and 1 − ν12·ν21 > 0 with ν21 = ν12·E2/E1; density > 0 (the rules `validate` applies).
pub use quell_fem::laminate::{Elasticity, Material};

/// A flat rectangular panel meshed with a regular grid of plate elements:
/// `quell_fem::spec::PanelSpec` with the material named instead of indexed (the one
/// difference, resolved by the build).
///
/// Panel coordinates (ξ, η) ∈ [0, `length_m`] × [0, `width_m`] map to the point
/// `origin_m + ξ·x_axis + η·y_axis` in space; the panel normal is `x_axis × y_axis`.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Unique non-empty name.
    pub name: String,
    /// Extent along the panel's x axis \[m\], > 0.
    pub length_m: f64,
    /// Extent along the panel's y axis \[m\], > 0.
    pub width_m: f64,
    /// Thickness \[m\], > 0.
    pub thickness_m: f64,
    /// Name of a material of the scenario.
    pub material: String,
    /// Number of elements along x and along y, each in 1..=[`MAX_ELEMENTS_PER_SIDE`].
    ///
    /// [`MAX_ELEMENTS_PER_SIDE`]: crate::MAX_ELEMENTS_PER_SIDE
    pub elements: [usize; 2],
    /// Position of the panel corner (ξ, η) = (0, 0) in space \[m\].
    pub origin_m: [f64; 3],
    /// Unit vector of the panel's x direction in space.
    pub x_axis: [f64; 3],
    /// Unit vector of the panel's y direction in space, orthogonal to `x_axis`.
    pub y_axis: [f64; 3],
}

/// A panel edge and a support kind: the model's own (`quell_fem::spec`), spelled in files as
/// `x-min`, `x-max`, `y-min`, `y-max` and `clamped`.
pub use quell_fem::spec::{Edge, SupportKind};

/// A boundary condition on one whole panel edge: `quell_fem::spec::SupportSpec` with the panel
/// named instead of indexed (the one difference; the build resolves the name).
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// Name of the supported panel.
    pub panel: String,
    /// The supported edge.
    pub edge: Edge,
    /// What the support constrains.
    pub kind: SupportKind,
}

/// A named point of a panel whose response the studies report: `quell_fem::spec::ProbeSpec`
/// with the panel named instead of indexed.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// Unique non-empty name.
    pub name: String,
    /// Name of the panel the point belongs to.
    pub panel: String,
    /// Panel coordinates (ξ, η) \[m\], inside the panel.
    pub at_m: [f64; 2],
}

/// A mechanical load with an optional label and a time function.
#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    /// Unique label among all loads, if given (for reports).
    pub label: Option<String>,
    /// What the load is and where it acts.
    pub kind: LoadKind,
    /// Factor multiplying the load in time (default [`TimeFunction::Constant`]).
    pub time: TimeFunction,
}

/// The kinds of static load. Forces and accelerations are in global (space) axes. These are
/// `quell_fem::spec::LoadSpec`'s mechanical loads with the panel named instead of indexed (the
/// one difference, resolved by the build); voltage loads name a patch ([`VoltageLoad`]).
#[derive(Clone, Debug, PartialEq)]
pub enum LoadKind {
    /// A force at one point of a panel.
    PointForce {
        /// Loaded panel.
        panel: String,
        /// Panel coordinates (ξ, η) of the point \[m\].
        at_m: [f64; 2],
        /// Force \[N\].
        force_n: [f64; 3],
    },
    /// A force spread uniformly along an edge (per unit length); `force_n` is the total.
    EdgeForce {
        /// Loaded panel.
        panel: String,
        /// Loaded edge.
        edge: Edge,
        /// Total force over the edge \[N\].
        force_n: [f64; 3],
    },
    /// A moment spread uniformly along an edge; its vector is `moment_n_m` times the edge's
    /// unit direction (`y_axis` for the x-min/x-max edges, `x_axis` for y-min/y-max).
    EdgeMoment {
        /// Loaded panel.
        panel: String,
        /// Loaded edge.
        edge: Edge,
        /// Total moment about the edge direction \[N·m\].
        moment_n_m: f64,
    },
    /// A uniform acceleration field acting on every panel's mass.
    Gravity {
        /// Acceleration of gravity \[m/s²\].
        acceleration_m_s2: [f64; 3],
    },
}

impl LoadKind {
    /// The loaded panel, or `None` for loads on every panel (gravity).
    pub fn panel(&self) -> Option<&str> {
        match self {
            LoadKind::PointForce { panel, .. }
            | LoadKind::EdgeForce { panel, .. }
            | LoadKind::EdgeMoment { panel, .. } => Some(panel),
            LoadKind::Gravity { .. } => None,
        }
    }
}

impl Scenario {
    /// The material named `name`.
    pub fn material(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// The panel named `name`.
    pub fn panel(&self, name: &str) -> Option<&Panel> {
        self.panels.iter().find(|p| p.name == name)
    }

    /// The probe named `name`.
    pub fn probe(&self, name: &str) -> Option<&Probe> {
        self.probes.iter().find(|p| p.name == name)
    }

    /// The patch named `name`.
    pub fn patch(&self, name: &str) -> Option<&Patch> {
        self.patches.iter().find(|p| p.name == name)
    }

    /// The joint named `name`.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }
}
