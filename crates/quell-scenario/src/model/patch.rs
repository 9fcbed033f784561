//! Piezoelectric patches as plain data: [`Patch`] (product, role, panel face, placement, voltage
//! window) and [`VoltageLoad`], a static voltage on a patch. Catalog data (sizes, thicknesses,
//! d₃₃, capacitance) is not copied here: a catalog patch names its part number and carries only
//! the values the scenario overrides; the FE conversion resolves the rest. Role and side are the
//! model's own (`quell_fem::piezo::Role`, `Side`).

use quell_fem::piezo::MFC_P1_VOLTAGE_WINDOW_V;

use super::TimeFunction;

/// What a patch is used for, and the face of the panel it is bonded to: the model's own types,
/// spelled `actuator`, `sensor`, `exciter` (or `disturbance`, its older name) and `top`, `bottom` in files.
pub use quell_fem::piezo::{Role, Side};

/// A piezoelectric patch (an MFC) bonded to one face of a panel. It differs from
/// `quell_fem::piezo::PatchSpec` where the file does: the panel is named, a catalog part carries
/// the scenario's overrides, and the voltage window and package thickness are the patch's (the
/// build turns them into the FE patch type).
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// Unique non-empty name (among patches).
    pub name: String,
    /// The product: a catalog part or a custom description.
    pub kind: PatchKind,
    /// What the patch is used for.
    pub role: Role,
    /// Name of the panel it is bonded to.
    pub panel: String,
    /// The face of the panel it is bonded to.
    pub side: Side,
    /// Panel coordinates (ξ, η) of the centre of the active area \[m\], inside the panel.
    pub center_m: [f64; 2],
    /// Angle of the patch's long (fibre) axis from the panel's x axis, seen from the top face
    /// (the side the panel normal points to) \[deg\].
    pub angle_deg: f64,
    /// Thickness of the whole package, active layer and passive covers \[m\], > 0 and at least
    /// the active thickness where the scenario gives it; `None`: the product's own.
    pub package_thickness_m: Option<f64>,
    /// Lowest admissible drive voltage \[V\] (default [`Patch::DEFAULT_MIN_VOLTAGE_V`]).
    pub min_voltage_v: f64,
    /// Highest admissible drive voltage \[V\], > `min_voltage_v` (default
    /// [`Patch::DEFAULT_MAX_VOLTAGE_V`]).
    pub max_voltage_v: f64,
}

impl Patch {
    /// Default `min_voltage_v`: the MFC P1 rating, −500 V.
    pub const DEFAULT_MIN_VOLTAGE_V: f64 = MFC_P1_VOLTAGE_WINDOW_V[0];
    /// Default `max_voltage_v`: the MFC P1 rating, +1500 V.
    pub const DEFAULT_MAX_VOLTAGE_V: f64 = MFC_P1_VOLTAGE_WINDOW_V[1];
    /// Default `angle_deg`.
    pub const DEFAULT_ANGLE_DEG: f64 = 0.0;
}

/// The product of a patch.
#[derive(Clone, Debug, PartialEq)]
pub enum PatchKind {
    /// A catalog part (MFC P1, interdigitated electrodes), with optional overrides.
    Catalog {
        /// The part number, one of `quell_fem::piezo::catalog_names`.
        part: String,
        /// Values that replace the catalog's.
        overrides: CatalogOverrides,
    },
    /// A patch described in full by the scenario.
    Custom(CustomPatch),
}

impl PatchKind {
    /// The spelling used in scenario files: the part number, or `custom`.
    pub fn as_str(&self) -> &str {
        match self {
            PatchKind::Catalog { part, .. } => part,
            PatchKind::Custom(_) => PatchKind::CUSTOM,
        }
    }

    /// The spelling of a custom patch's `kind`.
    pub const CUSTOM: &'static str = "custom";
}

/// Catalog values a scenario replaces; `None` keeps the catalog's. Each given value is > 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CatalogOverrides {
    /// Thickness of the active layer \[m\].
    pub active_thickness_m: Option<f64>,
    /// Piezoelectric constant d₃₃ \[m/V\].
    pub d33_m_per_v: Option<f64>,
    /// Electrode finger spacing \[m\].
    pub finger_spacing_m: Option<f64>,
    /// Capacitance of the electrodes \[F\].
    pub capacitance_f: Option<f64>,
}

/// A patch the scenario describes in full. Sizes, thickness and capacitance are > 0.
#[derive(Clone, Debug, PartialEq)]
pub struct CustomPatch {
    /// Active length along the patch's long (fibre) axis \[m\].
    pub length_m: f64,
    /// Active width across it \[m\].
    pub width_m: f64,
    /// Name of a material of the scenario: the active layer's elasticity and density, direction
    /// 1 along the patch's long axis.
    pub material: String,
    /// Thickness of the active layer \[m\] (also the electrode gap of through-thickness
    /// electrodes).
    pub thickness_m: f64,
    /// The electrodes and their piezoelectric constant.
    pub electrode: PatchElectrode,
    /// Capacitance of the electrodes \[F\].
    pub capacitance_f: f64,
}

/// Electrodes of a custom patch with the piezoelectric constant of that mode. Both constants
/// are > 0: a positive voltage makes the patch expand along its long axis. Unlike
/// `quell_fem::piezo::Electrode` it carries the constant (named by its mode, as in the file),
/// and a through-thickness gap is the patch's own thickness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PatchElectrode {
    /// Interdigitated electrodes (d₃₃ mode): field V/p along the long axis.
    Interdigitated {
        /// d₃₃ \[m/V\].
        d33_m_per_v: f64,
        /// Finger spacing p \[m\].
        finger_spacing_m: f64,
    },
    /// Electrodes on both faces (d₃₁ mode): field V/thickness through the thickness.
    ThroughThickness {
        /// d₃₁ \[m/V\].
        d31_m_per_v: f64,
    },
}

/// A voltage on a patch's electrodes (`[[loads]]` of kind `voltage`).
#[derive(Clone, Debug, PartialEq)]
pub struct VoltageLoad {
    /// Unique label among all loads, if given.
    pub label: Option<String>,
    /// Name of the driven patch (not a sensor).
    pub patch: String,
    /// Voltage \[V\]; times every value of `time` it stays inside the patch's window.
    pub volts: f64,
    /// Time function multiplying `volts`.
    pub time: TimeFunction,
}
