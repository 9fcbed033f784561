//! Builds the finite-element model a scenario describes. The scenario is made of the model's own
//! types (materials, edges, support and joint kinds, patch roles and sides, time functions,
//! Rayleigh coefficients), so what is left here is resolving its names to indices — panels,
//! materials, patches' channels — and two expansions the file keeps compact: a joint's hardware
//! mass becomes a point mass, and a catalog patch with overrides becomes a custom patch type
//! (placed by `quell_fem::piezo`). The scenario was validated when parsed, so the only errors
//! left are those the FE layer finds itself (patch footprints off the panel or overlapping,
//! joints that do not meet).

use quell_fem::piezo::{self, Patch, PiezoError};
use quell_fem::spec::{self as fem, ModelSpec};
use quell_fem::{FemError, Model};

use quell_scenario::{LoadKind, PatchElectrode, PatchKind, Scenario};

/// Why a scenario could not become a model.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The FE layer rejected the model.
    #[error("scenario \"{scenario}\": {source}")]
    Fem {
        /// Scenario name.
        scenario: String,
        /// The FE error.
        source: FemError,
    },
    /// A patch could not be placed.
    #[error("scenario \"{scenario}\": {source}")]
    Piezo {
        /// Scenario name.
        scenario: String,
        /// The piezo error.
        source: PiezoError,
    },
    /// Damping coefficients could not be derived.
    #[error("scenario \"{scenario}\": damping: {reason}")]
    Damping {
        /// Scenario name.
        scenario: String,
        /// What is wrong.
        reason: String,
    },
}

/// A built model with the table of its piezo patches (channel, capacitance, window, role).
#[derive(Debug, Clone)]
pub struct BuiltModel {
    /// The FE model.
    pub model: Model,
    /// The patches, in scenario order; `patches[i].channel` is the model's voltage channel.
    pub patches: Vec<Patch>,
}

/// The FE patch description of a scenario patch: catalog entries with overrides become custom
/// patch types built from the catalog's data.
fn patch_spec(s: &Scenario, p: &quell_scenario::Patch) -> Result<piezo::PatchSpec, PiezoError> {
    let mut patch_type = match &p.kind {
        PatchKind::Catalog { part, overrides } => {
            let mut t = piezo::catalog(part).ok_or_else(|| PiezoError::UnknownKind {
                patch: p.name.clone(),
                kind: part.clone(),
                known: piezo::catalog_names().join(", "),
            })?;
            if let Some(h) = overrides.active_thickness_m {
                t.active_thickness_m = h;
            }
            if let Some(d33) = overrides.d33_m_per_v {
                set_d1(&mut t.material.coupling, d33);
            }
            if let Some(pitch) = overrides.finger_spacing_m {
                t.electrode = piezo::Electrode::Interdigitated {
                    finger_spacing_m: pitch,
                };
            }
            if let Some(c) = overrides.capacitance_f {
                t.capacitance_f = c;
            }
            t
        }
        PatchKind::Custom(c) => {
            let material = s.material(&c.material).expect("validated material reference");
            let (electrode, d1) = match c.electrode {
                PatchElectrode::Interdigitated {
                    d33_m_per_v,
                    finger_spacing_m,
                } => (piezo::Electrode::Interdigitated { finger_spacing_m }, d33_m_per_v),
                PatchElectrode::ThroughThickness { d31_m_per_v } => (
                    piezo::Electrode::ThroughThickness {
                        electrode_gap_m: c.thickness_m,
                    },
                    d31_m_per_v,
                ),
            };
            piezo::PatchType {
                name: p.name.clone(),
                material: piezo::PiezoMaterial {
                    mechanical: material.clone(),
                    coupling: piezo::Coupling::FibreStress {
                        d1_m_v: d1,
                        e12_c_m2: 0.0,
                    },
                },
                electrode,
                length_m: c.length_m,
                width_m: c.width_m,
                active_thickness_m: c.thickness_m,
                cover: None,
                capacitance_f: c.capacitance_f,
                voltage_window_v: [p.min_voltage_v, p.max_voltage_v],
            }
        }
    };
    patch_type.voltage_window_v = [p.min_voltage_v, p.max_voltage_v];
    if let Some(total) = p.package_thickness_m {
        let cover = 0.5 * (total - patch_type.active_thickness_m);
        if cover > 0.0 {
            patch_type.cover = Some(piezo::Cover {
                material: piezo::kapton(),
                thickness_m: cover,
            });
        }
    }
    Ok(piezo::PatchSpec {
        name: p.name.clone(),
        kind: piezo::PatchKind::Custom(Box::new(patch_type)),
        role: p.role,
        panel: index_of(&s.panels, &p.panel, |q| &q.name),
        side: p.side,
        center_m: p.center_m,
        angle_deg: p.angle_deg,
        bond: None,
    })
}

fn set_d1(coupling: &mut piezo::Coupling, d: f64) {
    match coupling {
        piezo::Coupling::FibreStress { d1_m_v, .. } | piezo::Coupling::StrainConstants { d1_m_v, .. } => {
            *d1_m_v = d
        }
    }
}

fn index_of<T>(items: &[T], name: &str, key: impl Fn(&T) -> &str) -> usize {
    items
        .iter()
        .position(|item| key(item) == name)
        .expect("validated scenarios resolve every name")
}

/// The FE model spec of a validated scenario (without its patches: see [`build_model`]).
pub fn model_spec(s: &Scenario) -> ModelSpec {
    let panel = |name: &str| index_of(&s.panels, name, |p| &p.name);
    let materials = s.materials.clone();
    let panels = s
        .panels
        .iter()
        .map(|p| fem::PanelSpec {
            name: p.name.clone(),
            length_m: p.length_m,
            width_m: p.width_m,
            thickness_m: p.thickness_m,
            material: index_of(&s.materials, &p.material, |m| &m.name),
            elements: p.elements,
            origin_m: p.origin_m,
            x_axis: p.x_axis,
            y_axis: p.y_axis,
        })
        .collect();
    let supports = s
        .supports
        .iter()
        .map(|sup| fem::SupportSpec {
            panel: panel(&sup.panel),
            edge: sup.edge,
            kind: sup.kind,
        })
        .collect();
    let probes = s
        .probes
        .iter()
        .map(|p| fem::ProbeSpec {
            name: p.name.clone(),
            panel: panel(&p.panel),
            at_m: p.at_m,
        })
        .collect();
    let loads = s
        .loads
        .iter()
        .map(|l| match &l.kind {
            LoadKind::PointForce {
                panel: p,
                at_m,
                force_n,
            } => fem::LoadSpec::PointForce {
                panel: panel(p),
                at_m: *at_m,
                force_n: *force_n,
            },
            LoadKind::EdgeForce {
                panel: p,
                edge: e,
                force_n,
            } => fem::LoadSpec::EdgeForce {
                panel: panel(p),
                edge: *e,
                force_n: *force_n,
            },
            LoadKind::EdgeMoment {
                panel: p,
                edge: e,
                moment_n_m,
            } => fem::LoadSpec::EdgeMoment {
                panel: panel(p),
                edge: *e,
                moment_n_m: *moment_n_m,
            },
            LoadKind::Gravity { acceleration_m_s2 } => fem::LoadSpec::Gravity {
                acceleration_m_s2: *acceleration_m_s2,
            },
        })
        .collect();
    let load_time = s.loads.iter().map(|l| l.time.clone()).collect();
    let mut joints = Vec::new();
    let mut point_masses = Vec::new();
    for j in &s.joints {
        let points: Vec<fem::PanelPoint> = j
            .points
            .iter()
            .map(|p| fem::PanelPoint {
                panel: panel(&p.panel),
                at_m: p.at_m,
            })
            .collect();
        joints.push(fem::JointSpec {
            name: j.name.clone(),
            kind: j.kind,
            a: points[0],
            b: points.get(1).copied(),
        });
        if j.mass_kg > 0.0 {
            point_masses.push(fem::PointMassSpec {
                at: points[0],
                mass_kg: j.mass_kg,
            });
        }
    }
    ModelSpec {
        materials,
        panels,
        supports,
        probes,
        loads,
        load_time,
        joints,
        point_masses,
        ..Default::default()
    }
}

/// Builds the model of a validated scenario: the FE spec, the patches (overlays and channels),
/// the voltage loads on their channels, and damping.
pub fn build_model(s: &Scenario) -> Result<BuiltModel, BuildError> {
    let mut spec = model_spec(s);
    // Modal damping needs the modes; the study applies it to its own models (job::plants), the
    // FE model itself carries none.
    spec.damping = s.damping.rayleigh().map_err(|e| BuildError::Damping {
        scenario: s.name.clone(),
        reason: e.to_string(),
    })?;
    let piezo_error = |source| BuildError::Piezo {
        scenario: s.name.clone(),
        source,
    };
    let patch_specs = s
        .patches
        .iter()
        .map(|p| patch_spec(s, p))
        .collect::<Result<Vec<_>, _>>()
        .map_err(piezo_error)?;
    let patches = piezo::add_patches(&mut spec, &patch_specs).map_err(piezo_error)?;
    for v in &s.voltage_loads {
        let patch = patches
            .iter()
            .find(|p| p.name == v.patch)
            .expect("validated patch reference");
        spec.loads.push(fem::LoadSpec::Voltage {
            channel: patch.channel,
            volts: v.volts,
        });
        spec.load_time.push(v.time.clone());
    }
    let model = Model::build(&spec).map_err(|source| BuildError::Fem {
        scenario: s.name.clone(),
        source,
    })?;
    Ok(BuiltModel { model, patches })
}
