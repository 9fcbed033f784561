//! Patches anywhere on a panel: [`PatchSpec`] (kind, role, panel, face, centre, angle, bond) is
//! validated and turned into an [`OverlaySpec`] (the rotated active rectangle with the layer stack
//! from the panel's face outward: bond, cover, active layer, cover) driven by the patch's own
//! voltage channel, and a [`Patch`] record (channel, capacitance, voltage window, role, layers).

use super::catalog::{PatchType, catalog, catalog_names};
use super::error::PiezoError;
use super::geometry::{convex_intersection_area, rotated_rectangle};
use super::layer::{PiezoLayer, Poling};
use crate::laminate::{Elasticity, Layer, Material};
use crate::quadrature::Point2;
use crate::spec::{ModelSpec, OverlaySpec};

/// What a patch is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Driven by the controller.
    Actuator,
    /// Read out (its channel stays at 0 V in the mechanics).
    Sensor,
    /// Driven by the exciter signal (the disturbance the controller damps).
    Exciter,
}

/// The face of the panel a patch is bonded to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// z = +h/2 (the side the panel normal points to).
    Top,
    /// z = −h/2.
    Bottom,
}

impl Side {
    /// "top" or "bottom".
    pub fn name(self) -> &'static str {
        match self {
            Side::Top => "top",
            Side::Bottom => "bottom",
        }
    }
}

/// The product of a patch: a catalog part number or a full custom description.
#[derive(Debug, Clone, PartialEq)]
pub enum PatchKind {
    /// A part number of [`catalog`] (`M5628-P1`, `M4312-P1`).
    Catalog(String),
    /// A custom patch (e.g. a catalog type with overridden thickness, d₃₃ or size).
    Custom(Box<PatchType>),
}

/// An adhesive layer between the panel and the patch.
#[derive(Debug, Clone, PartialEq)]
pub struct BondLayer {
    /// Adhesive material.
    pub material: Material,
    /// Bond thickness \[m\].
    pub thickness_m: f64,
}

/// A patch as the study layer describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchSpec {
    /// Name used in messages and output.
    pub name: String,
    /// The product.
    pub kind: PatchKind,
    /// Its use.
    pub role: Role,
    /// Index of the panel in [`ModelSpec::panels`].
    pub panel: usize,
    /// The face it is bonded to.
    pub side: Side,
    /// Centre of the active area in panel coordinates \[m\].
    pub center_m: [f64; 2],
    /// Angle of the patch's length (fibre) axis from the panel's x axis, seen from the top
    /// face \[deg\].
    pub angle_deg: f64,
    /// Optional adhesive layer.
    pub bond: Option<BondLayer>,
}

/// Index of a patch in the [`PatchLayout::patches`] table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PatchId(pub usize);

/// A placed patch.
#[derive(Debug, Clone, PartialEq)]
pub struct Patch {
    /// Its index in the patch table.
    pub id: PatchId,
    /// Name.
    pub name: String,
    /// Use.
    pub role: Role,
    /// Panel index.
    pub panel: usize,
    /// Face.
    pub side: Side,
    /// The product (resolved from the catalog for [`PatchKind::Catalog`]).
    pub patch_type: PatchType,
    /// Centre in panel coordinates \[m\].
    pub center_m: [f64; 2],
    /// Angle of the fibres from the panel's x axis \[rad\].
    pub angle_rad: f64,
    /// The active area's corners, counter-clockwise, panel coordinates \[m\].
    pub polygon_m: Vec<Point2>,
    /// The model's voltage channel of the patch.
    pub channel: usize,
    /// Capacitance C_p \[F\].
    pub capacitance_f: f64,
    /// Rated voltage window [min, max] \[V\].
    pub voltage_window_v: [f64; 2],
    /// The active layer as placed (z from the panel mid-surface).
    pub active_layer: PiezoLayer,
    /// All layers of the overlay (bond, covers, active), panel axes.
    pub layers: Vec<Layer>,
    /// Per-volt stress resultants s_V of the overlay [N/(m·V), N/V].
    pub resultants_per_volt: [f64; 6],
    /// Mass of all layers over the active area \[kg\].
    pub mass_kg: f64,
}

/// The overlays to append to [`ModelSpec::overlays`] and the patch table.
#[derive(Debug, Clone, PartialEq)]
pub struct PatchLayout {
    /// One overlay per patch, in patch order.
    pub overlays: Vec<OverlaySpec>,
    /// The patches, indexed by [`PatchId`].
    pub patches: Vec<Patch>,
}

/// Validates the patches against the panels of `spec` and lays them out; channels are numbered
/// from one past the highest channel already used by `spec.overlays`, in patch order.
pub fn layout_patches(spec: &ModelSpec, patches: &[PatchSpec]) -> Result<PatchLayout, PiezoError> {
    let first_channel = spec
        .overlays
        .iter()
        .filter_map(|o| o.voltage_channel)
        .map(|c| c + 1)
        .max()
        .unwrap_or(0);
    let mut placed: Vec<Patch> = Vec::with_capacity(patches.len());
    for (k, ps) in patches.iter().enumerate() {
        let patch = place(spec, ps, PatchId(k), first_channel + k)?;
        check_overlaps(spec, &patch, &placed)?;
        placed.push(patch);
    }
    let overlays = placed
        .iter()
        .map(|p| OverlaySpec {
            name: p.name.clone(),
            panel: p.panel,
            polygon_m: p.polygon_m.clone(),
            layers: p.layers.clone(),
            voltage_channel: Some(p.channel),
            resultants_per_volt: p.resultants_per_volt,
        })
        .collect();
    Ok(PatchLayout {
        overlays,
        patches: placed,
    })
}

/// [`layout_patches`] and appends the overlays to `spec`; returns the patch table.
pub fn add_patches(spec: &mut ModelSpec, patches: &[PatchSpec]) -> Result<Vec<Patch>, PiezoError> {
    let layout = layout_patches(spec, patches)?;
    spec.overlays.extend(layout.overlays);
    Ok(layout.patches)
}

/// Whether `volts` lies in the patch's rated window (erratum 6: never drive a patch outside it).
pub fn check_voltage(patch: &Patch, volts: f64) -> Result<(), PiezoError> {
    let [min, max] = patch.voltage_window_v;
    if !volts.is_finite() {
        return Err(PiezoError::NotFinite {
            patch: patch.name.clone(),
            what: "voltage",
            value: volts,
        });
    }
    if volts < min || volts > max {
        return Err(PiezoError::VoltageOutsideWindow {
            patch: patch.name.clone(),
            volts,
            min,
            max,
        });
    }
    Ok(())
}

fn resolve_kind(ps: &PatchSpec) -> Result<PatchType, PiezoError> {
    match &ps.kind {
        PatchKind::Catalog(name) => catalog(name).ok_or_else(|| PiezoError::UnknownKind {
            patch: ps.name.clone(),
            kind: name.clone(),
            known: catalog_names().join(", "),
        }),
        PatchKind::Custom(t) => Ok((**t).clone()),
    }
}

/// The checks on one number.
struct Checker<'a> {
    patch: &'a str,
}

impl Checker<'_> {
    fn finite(&self, what: &'static str, value: f64) -> Result<f64, PiezoError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(PiezoError::NotFinite {
                patch: self.patch.to_string(),
                what,
                value,
            })
        }
    }
    fn positive(&self, what: &'static str, value: f64) -> Result<f64, PiezoError> {
        if self.finite(what, value)? > 0.0 {
            Ok(value)
        } else {
            Err(PiezoError::InvalidValue {
                patch: self.patch.to_string(),
                what,
                value,
                requirement: "positive",
            })
        }
    }
    fn material(&self, m: &Material) -> Result<(), PiezoError> {
        self.positive("material density_kg_m3", m.density_kg_m3)?;
        match m.elasticity {
            Elasticity::Isotropic {
                youngs_modulus_pa,
                poisson_ratio,
            } => {
                self.positive("material youngs_modulus_pa", youngs_modulus_pa)?;
                self.finite("material poisson_ratio", poisson_ratio)?;
            }
            Elasticity::Orthotropic {
                e1_pa,
                e2_pa,
                nu12,
                g12_pa,
            } => {
                self.positive("material e1_pa", e1_pa)?;
                self.positive("material e2_pa", e2_pa)?;
                self.positive("material g12_pa", g12_pa)?;
                self.finite("material nu12", nu12)?;
            }
        }
        Ok(())
    }
}

fn check_type(c: &Checker, t: &PatchType) -> Result<(), PiezoError> {
    c.positive("length_m", t.length_m)?;
    c.positive("width_m", t.width_m)?;
    c.positive("active_thickness_m", t.active_thickness_m)?;
    c.positive("capacitance_f", t.capacitance_f)?;
    c.positive("electrode spacing_m", t.electrode.spacing_m())?;
    c.material(&t.material.mechanical)?;
    let [e11, e12, _] = t.material.stress_constants();
    c.finite("stress constant e11", e11)?;
    c.finite("stress constant e12", e12)?;
    let [min, max] = t.voltage_window_v;
    c.finite("voltage_window_v[0]", min)?;
    c.finite("voltage_window_v[1]", max)?;
    if min >= max {
        return Err(PiezoError::InvalidValue {
            patch: c.patch.to_string(),
            what: "voltage_window_v[1]",
            value: max,
            requirement: "greater than voltage_window_v[0]",
        });
    }
    if let Some(cover) = &t.cover {
        c.positive("cover thickness_m", cover.thickness_m)?;
        c.material(&cover.material)?;
    }
    Ok(())
}

fn place(spec: &ModelSpec, ps: &PatchSpec, id: PatchId, channel: usize) -> Result<Patch, PiezoError> {
    let c = Checker { patch: &ps.name };
    let panel = spec
        .panels
        .get(ps.panel)
        .ok_or_else(|| PiezoError::UnknownPanel {
            patch: ps.name.clone(),
            index: ps.panel,
            count: spec.panels.len(),
        })?;
    let t = resolve_kind(ps)?;
    check_type(&c, &t)?;
    c.finite("center_m[0]", ps.center_m[0])?;
    c.finite("center_m[1]", ps.center_m[1])?;
    let angle_rad = c.finite("angle_deg", ps.angle_deg)?.to_radians();
    if let Some(b) = &ps.bond {
        c.positive("bond thickness_m", b.thickness_m)?;
        c.material(&b.material)?;
    }
    let polygon_m = rotated_rectangle(ps.center_m, t.length_m, t.width_m, angle_rad);
    let tol = 1e-9;
    if let Some(p) = polygon_m
        .iter()
        .find(|p| p[0] < -tol || p[1] < -tol || p[0] > panel.length_m + tol || p[1] > panel.width_m + tol)
    {
        return Err(PiezoError::OffPanel {
            patch: ps.name.clone(),
            panel: panel.name.clone(),
            x: p[0],
            y: p[1],
            length: panel.length_m,
            width: panel.width_m,
        });
    }
    let (layers, active_layer) = stack(ps, &t, angle_rad, panel.thickness_m);
    let resultants_per_volt = active_layer.resultants_per_volt();
    let area = t.area_m2();
    let mass_kg = layers
        .iter()
        .map(|l| l.density_kg_m3 * (l.z_top_m - l.z_bottom_m) * area)
        .sum();
    Ok(Patch {
        id,
        name: ps.name.clone(),
        role: ps.role,
        panel: ps.panel,
        side: ps.side,
        center_m: ps.center_m,
        angle_rad,
        polygon_m,
        channel,
        capacitance_f: t.capacitance_f,
        voltage_window_v: t.voltage_window_v,
        active_layer,
        layers,
        resultants_per_volt,
        mass_kg,
        patch_type: t,
    })
}

/// The layers from the panel's face outward (bond, cover, active, cover) and the active layer.
fn stack(ps: &PatchSpec, t: &PatchType, angle_rad: f64, panel_thickness_m: f64) -> (Vec<Layer>, PiezoLayer) {
    // Distances from the face, outward, of each layer: (material or active, thickness).
    let mut parts: Vec<(Option<&Material>, f64)> = Vec::new();
    if let Some(b) = &ps.bond {
        parts.push((Some(&b.material), b.thickness_m));
    }
    if let Some(cv) = &t.cover {
        parts.push((Some(&cv.material), cv.thickness_m));
    }
    parts.push((None, t.active_thickness_m));
    if let Some(cv) = &t.cover {
        parts.push((Some(&cv.material), cv.thickness_m));
    }
    let face = 0.5 * panel_thickness_m;
    let place_z = |inner: f64, outer: f64| match ps.side {
        Side::Top => (face + inner, face + outer),
        Side::Bottom => (-face - outer, -face - inner),
    };
    let mut layers = Vec::with_capacity(parts.len());
    let mut active = None;
    let mut depth = 0.0;
    for (material, thickness) in parts {
        let (z0, z1) = place_z(depth, depth + thickness);
        depth += thickness;
        match material {
            Some(m) => layers.push(Layer::new(m, angle_rad, z0, z1)),
            None => {
                let layer = PiezoLayer {
                    material: t.material.clone(),
                    electrode: t.electrode,
                    poling: Poling::Forward,
                    fibre_angle_rad: angle_rad,
                    z_bottom_m: z0,
                    z_top_m: z1,
                };
                layers.push(layer.elastic_layer());
                active = Some(layer);
            }
        }
    }
    (layers, active.expect("the stack always holds the active layer"))
}

fn check_overlaps(spec: &ModelSpec, patch: &Patch, placed: &[Patch]) -> Result<(), PiezoError> {
    let area = patch.patch_type.area_m2();
    for other in placed
        .iter()
        .filter(|o| o.panel == patch.panel && o.side == patch.side)
    {
        let overlap = convex_intersection_area(&patch.polygon_m, &other.polygon_m);
        if overlap > 1e-9 * area.min(other.patch_type.area_m2()) {
            return Err(PiezoError::Overlap {
                patch: patch.name.clone(),
                other: other.name.clone(),
                panel: spec.panels[patch.panel].name.clone(),
                side: patch.side.name(),
                area_m2: overlap,
            });
        }
    }
    Ok(())
}
