//! The reduced (linear, modal) state-space model of a built scenario: linearisation at the
//! reference or at the static equilibrium under the scenario's loads, truncation to N modes
//! that respect the joint constraints, modal damping, optional static correction, and the
//! channel tables that name every input and output. Also the conversion to
//! `quell_control::lti::StateSpace` and the rig's plant layout.
//!
//! Inputs (columns of B, D): one per actuator and exciter patch (its voltage \[V\], added to
//! the channel voltage), then one per model load (its load factor \[1\], a deviation from the
//! factor at the linearisation point: 0 about the reference, 1 about the static equilibrium).
//! Outputs (rows of C, D): the displacement of every probe along its panel's reference normal
//! \[m\], then the open-circuit voltage of every sensor patch \[V\]; both are deviations from their
//! values at the linearisation point ([`ReducedModel::operating_point`]).
//!
//! States x = [η; η̇] (N modal coordinates, then their rates), q − q₀ ≈ Σᵢ φᵢ ηᵢ with
//! mass-normalised φᵢ; see `quell_dynamics::reduce` for A, B, C, D.

use nalgebra::DMatrix;
use quell_control::ControlError;
use quell_control::lti::StateSpace;
use quell_dynamics::reduce::StaticCorrection;
use quell_dynamics::sparse::{dot, mul};
use quell_dynamics::{
    Coordinates, DynamicsError, MatrixWeights, MechanicalSystem, ModalConfig, Mode, ReductionConfig,
    ReductionInput, SparseMatrix, StateSpaceModel, StaticSystem, modal_analysis, reduce,
};
use quell_fem::Model;
use quell_fem::mesh::NODE_DOF;
use quell_fem::piezo::{self, Role};

use crate::analysis::solve_statics;
use crate::build::BuiltModel;
use quell_rig::plant::PlantChannels;

/// How the modal damping ratios ζᵢ are chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum ModalDamping {
    /// The same ζ for every kept mode \[1\].
    Uniform(f64),
    /// The model's own damping projected on each mode, ζᵢ = φᵢᵀ C φᵢ / (2ωᵢ) with C = ∂f/∂v
    /// (the scenario's Rayleigh damping αM + βK₀ plus hinge dampers). About the reference this
    /// is exactly ζᵢ = α/(2ωᵢ) + βωᵢ/2; it is 0 without damping and for modes with ω = 0.
    FromRayleigh,
    /// One ζᵢ per kept mode, lowest mode first \[1\].
    PerMode(Vec<f64>),
}

/// Where the model is linearised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinearizationPoint {
    /// The undeformed reference, every load factor 0.
    Reference,
    /// The nonlinear static equilibrium with every load at factor 1.
    StaticEquilibrium {
        /// Load steps of the static solve.
        load_steps: usize,
    },
}

/// Settings of [`reduced_model`] (defaults in brackets).
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedModelConfig {
    /// Number N of kept modes, lowest first \[10\].
    pub modes: usize,
    /// Modal damping [`FromRayleigh`](ModalDamping::FromRayleigh).
    pub damping: ModalDamping,
    /// Residual flexibility of the dropped modes in D, exact static gain [false].
    pub static_correction: bool,
    /// Linearisation point [`Reference`](LinearizationPoint::Reference).
    pub about: LinearizationPoint,
}

impl Default for ReducedModelConfig {
    fn default() -> Self {
        Self {
            modes: 10,
            damping: ModalDamping::FromRayleigh,
            static_correction: false,
            about: LinearizationPoint::Reference,
        }
    }
}

/// What an input is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InputKind {
    /// Voltage of patch `patch` (index into [`BuiltModel::patches`]) \[V\].
    PatchVoltage {
        /// Patch index.
        patch: usize,
        /// Actuator or exciter.
        role: Role,
    },
    /// Factor of model load `index` \[1\].
    Load {
        /// Load index.
        index: usize,
    },
}

/// What an output is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutputKind {
    /// Displacement of probe `probe` along the unit vector `axis` \[m\].
    ProbeDisplacement {
        /// Probe index.
        probe: usize,
        /// Direction in space (the panel's reference normal).
        axis: [f64; 3],
    },
    /// Open-circuit voltage of sensor patch `patch` \[V\].
    SensorVoltage {
        /// Patch index.
        patch: usize,
    },
}

/// One named input or output.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel<K> {
    /// Patch, probe or load name.
    pub name: String,
    /// What it is.
    pub kind: K,
    /// Unit of the signal ("V", "m", "1").
    pub unit: &'static str,
}

/// An input channel.
pub type InputChannel = Channel<InputKind>;
/// An output channel.
pub type OutputChannel = Channel<OutputKind>;

/// The reduced model with its channel tables.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    /// ẋ = A x + B u, y = C x + D u (continuous, dense, row-major).
    pub state_space: StateSpaceModel,
    /// Inputs, in column order of B.
    pub inputs: Vec<InputChannel>,
    /// Outputs, in row order of C.
    pub outputs: Vec<OutputChannel>,
    /// Natural frequency fᵢ of each kept mode \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// Damping ratio ζᵢ of each kept mode \[1\].
    pub damping_ratios: Vec<f64>,
    /// Each output at the linearisation point (add to y for absolute values) [m or V].
    pub operating_point: Vec<f64>,
    /// The kept modes (mass-normalised, free coordinates).
    pub modes: Vec<Mode>,
    /// The free coordinates q₀ of the linearisation point [m, 1].
    pub coordinates: Vec<f64>,
}

/// Why a reduced model could not be built or converted.
#[derive(Debug, thiserror::Error)]
pub enum ReducedError {
    /// A setting is out of range.
    #[error("reduced model: {key} = {value}: {reason}")]
    InvalidConfig {
        /// The setting.
        key: &'static str,
        /// Its value, as text.
        value: String,
        /// What is required.
        reason: String,
    },
    /// No channel of that name.
    #[error("reduced model: no {what} named \"{name}\"")]
    UnknownChannel {
        /// What was looked for ("probe").
        what: &'static str,
        /// The name asked for.
        name: String,
    },
    /// The rig's plant layout needs exactly one exciter patch.
    #[error(
        "reduced model: {count} exciter patches (role = \"exciter\"); the plant layout needs exactly one"
    )]
    ExciterCount {
        /// Exciter patches found.
        count: usize,
    },
    /// Statics, modal analysis or reduction failed.
    #[error("reduced model: {0}")]
    Dynamics(#[from] DynamicsError),
    /// The control crate rejected the matrices.
    #[error("reduced model: {0}")]
    Control(#[from] ControlError),
}

fn invalid(key: &'static str, value: impl std::fmt::Display, reason: impl Into<String>) -> ReducedError {
    ReducedError::InvalidConfig {
        key,
        value: value.to_string(),
        reason: reason.into(),
    }
}

/// The linearisation point: free coordinates and the load factor of every load.
fn operating_coordinates(model: &Model, about: LinearizationPoint) -> Result<(Vec<f64>, f64), ReducedError> {
    match about {
        LinearizationPoint::Reference => Ok((model.reference_coordinates(), 0.0)),
        LinearizationPoint::StaticEquilibrium { load_steps } => {
            if load_steps == 0 {
                return Err(invalid("about.load_steps", 0, "must be at least 1"));
            }
            Ok((solve_statics(model, load_steps)?.q, 1.0))
        }
    }
}

/// Inputs and their generalized-force columns B_f at q: force per volt of each driven patch,
/// and ∂f_app/∂s_l of each load l (voltage loads through their channel's force per volt).
fn input_columns(built: &BuiltModel, q: &[f64]) -> (Vec<InputChannel>, Vec<Vec<f64>>) {
    let model = &built.model;
    let mut channels = Vec::new();
    let mut columns = Vec::new();
    for (i, p) in built.patches.iter().enumerate() {
        if p.role != Role::Sensor {
            channels.push(Channel {
                name: p.name.clone(),
                kind: InputKind::PatchVoltage {
                    patch: i,
                    role: p.role,
                },
                unit: "V",
            });
            columns.push(model.channel_force_per_volt(q, p.channel));
        }
    }
    let mut per_volt: Vec<Option<Vec<f64>>> = vec![None; model.channel_count()];
    for l in 0..model.load_count() {
        let mut factors = vec![0.0; model.load_count()];
        factors[l] = 1.0;
        let mut column = vec![0.0; model.free_dof()];
        model.applied_force_with(q, &factors, &mut column);
        for (c, &volts) in model.load_volts(&factors, None).iter().enumerate() {
            if volts != 0.0 {
                let b = per_volt[c].get_or_insert_with(|| model.channel_force_per_volt(q, c));
                column.iter_mut().zip(b.iter()).for_each(|(f, b)| *f += volts * b);
            }
        }
        channels.push(Channel {
            name: format!("load[{l}]"),
            kind: InputKind::Load { index: l },
            unit: "1",
        });
        columns.push(column);
    }
    (channels, columns)
}

/// The row of ∂(n · u_probe)/∂q: the probe displacement is linear in q.
fn probe_row(model: &Model, probe: usize, axis: [f64; 3]) -> Vec<f64> {
    let p = &model.probes()[probe];
    let element = &model.mesh().elements[p.element];
    let mut row = vec![0.0; model.free_dof()];
    for (s, &value) in p.values.iter().enumerate() {
        for (c, &a) in axis.iter().enumerate() {
            let k = 3 * s + c;
            let full = NODE_DOF * element.nodes[k / NODE_DOF] + k % NODE_DOF;
            if let Some(i) = model.free_index(full) {
                row[i] += value * a;
            }
        }
    }
    row
}

/// Outputs, their rows C_q at q, and their values at q.
fn output_rows(built: &BuiltModel, q: &[f64]) -> (Vec<OutputChannel>, Vec<Vec<f64>>, Vec<f64>) {
    let model = &built.model;
    let (mut channels, mut rows, mut values) = (Vec::new(), Vec::new(), Vec::new());
    for (i, p) in model.probes().iter().enumerate() {
        let panel = model.mesh().elements[p.element].panel;
        let axis = model.mesh().panels[panel].normal();
        channels.push(Channel {
            name: p.name.clone(),
            kind: OutputKind::ProbeDisplacement { probe: i, axis },
            unit: "m",
        });
        rows.push(probe_row(model, i, axis));
        let u = model.probe_displacement(q, i);
        values.push((0..3).map(|c| u[c] * axis[c]).sum());
    }
    for (i, p) in built.patches.iter().enumerate() {
        if p.role == Role::Sensor {
            channels.push(Channel {
                name: p.name.clone(),
                kind: OutputKind::SensorVoltage { patch: i },
                unit: "V",
            });
            rows.push(piezo::sensor_voltage_row(model, q, p));
            values.push(piezo::sensor_voltage(model, q, p));
        }
    }
    (channels, rows, values)
}

/// ζᵢ of the kept modes; `damping` is C = ∂f/∂v at the linearisation point.
fn damping_ratios(
    choice: &ModalDamping,
    modes: &[Mode],
    damping: &SparseMatrix,
) -> Result<Vec<f64>, ReducedError> {
    let check = |z: f64| {
        if z.is_finite() && z >= 0.0 {
            Ok(z)
        } else {
            Err(invalid("damping", z, "damping ratios must be finite and >= 0"))
        }
    };
    match choice {
        ModalDamping::Uniform(z) => Ok(vec![check(*z)?; modes.len()]),
        ModalDamping::PerMode(z) if z.len() != modes.len() => Err(invalid(
            "damping",
            format!("{} ratios", z.len()),
            format!("needs one per kept mode ({})", modes.len()),
        )),
        ModalDamping::PerMode(z) => z.iter().map(|&z| check(z)).collect(),
        ModalDamping::FromRayleigh => Ok(modes
            .iter()
            .map(|m| {
                if m.omega_rad_per_s > 0.0 {
                    dot(&m.shape, &mul(damping, &m.shape)) / (2.0 * m.omega_rad_per_s)
                } else {
                    0.0
                }
            })
            .collect()),
    }
}

/// Relative Ritz-residual bound of the reduced model's modes. Looser than the modal
/// analysis's default 1e-10: about a biased, pre-stressed equilibrium of the double board the
/// residual stalls at its round-off floor near 4e-10 and Lanczos restarts to its limit; 1e-8
/// still gives the eigenvalues to ~1e-16 and the shapes to ~1e-8, far below what the state
/// space needs.
const MODAL_TOLERANCE: f64 = 1e-8;

/// Builds the reduced model of `built` (see the module docs for the channels and states).
pub fn reduced_model(built: &BuiltModel, config: &ReducedModelConfig) -> Result<ReducedModel, ReducedError> {
    let model = &built.model;
    let (q, s) = operating_coordinates(model, config.about)?;
    let jacobian = model.constraint_jacobian(&q);
    let available = model.free_dof().saturating_sub(jacobian.nrows());
    if config.modes == 0 || config.modes > available {
        return Err(invalid(
            "modes",
            config.modes,
            format!("must lie in 1..={available}"),
        ));
    }
    let constraints = (jacobian.nrows() > 0).then_some(&jacobian);
    let stiffness = model.static_tangent(&q, s);
    let modal = ModalConfig {
        mode_count: config.modes,
        tolerance: MODAL_TOLERANCE,
        ..Default::default()
    };
    let modes = modal_analysis(&stiffness, model.mass_matrix(), constraints, &modal)?.modes;
    let damping_weights = MatrixWeights {
        stiffness: 0.0,
        damping: 1.0,
        mass: 0.0,
    };
    let damping = model.weighted_tangent(&q, s, damping_weights);
    let ratios = damping_ratios(&config.damping, &modes, &damping)?;
    let (inputs, columns) = input_columns(built, &q);
    let (outputs, rows, operating_point) = output_rows(built, &q);
    let input = ReductionInput {
        modes: &modes,
        damping_ratios: &ratios,
        input_columns: &columns,
        displacement_rows: &rows,
        velocity_rows: &[],
    };
    let reduction = ReductionConfig {
        static_correction: config.static_correction.then_some(StaticCorrection {
            stiffness: &stiffness,
            constraint_jacobian: constraints,
        }),
    };
    let state_space = reduce(&input, &reduction)?;
    Ok(ReducedModel {
        state_space,
        inputs,
        outputs,
        frequencies_hz: modes.iter().map(|m| m.frequency_hz).collect(),
        damping_ratios: ratios,
        operating_point,
        modes,
        coordinates: q,
    })
}

impl ReducedModel {
    /// Index of the input named `name`, if any.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|c| c.name == name)
    }

    /// Index of the output named `name`, if any.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|c| c.name == name)
    }

    /// The modal state [η; η̇] of a full-model state (q, v): ηᵢ = φᵢᵀ M (q − q₀), η̇ᵢ = φᵢᵀ M v
    /// (exact when (q − q₀, v) lies in the span of the kept modes). `mass` is the model's M.
    pub fn modal_state(&self, mass: &SparseMatrix, q: &[f64], v: &[f64]) -> Vec<f64> {
        let dq: Vec<f64> = q.iter().zip(&self.coordinates).map(|(a, b)| a - b).collect();
        let (m_dq, m_v) = (mul(mass, &dq), mul(mass, v));
        let eta = self.modes.iter().map(|m| dot(&m.shape, &m_dq));
        let rate = self.modes.iter().map(|m| dot(&m.shape, &m_v));
        eta.chain(rate).collect()
    }

    /// The whole model as a continuous `quell_control` state space.
    pub fn to_control(&self) -> Result<StateSpace, ReducedError> {
        let all_inputs: Vec<usize> = (0..self.inputs.len()).collect();
        let all_outputs: Vec<usize> = (0..self.outputs.len()).collect();
        self.subsystem(&all_inputs, &all_outputs)
    }

    /// The continuous state space from the inputs and to the outputs with the given indices
    /// (in that order; all states kept). Panics on an index out of range.
    pub fn subsystem(&self, inputs: &[usize], outputs: &[usize]) -> Result<StateSpace, ReducedError> {
        let s = &self.state_space;
        let n = s.states;
        let a = DMatrix::from_row_slice(n, n, &s.a);
        let b = DMatrix::from_fn(n, inputs.len(), |i, j| s.b_at(i, inputs[j]));
        let c = DMatrix::from_fn(outputs.len(), n, |i, j| s.c_at(outputs[i], j));
        let d = DMatrix::from_fn(outputs.len(), inputs.len(), |i, j| s.d_at(outputs[i], inputs[j]));
        Ok(StateSpace::continuous(a, b, c, d)?)
    }

    /// The rig's plant layout (see `quell_rig::plant`): inputs [actuator patches…, the one
    /// exciter patch] \[V\], outputs [the probe `laser_probe` (displacement along the panel
    /// normal) \[m\], sensor patches…] \[V\]; channel names are patch and probe names.
    pub fn plant_model(&self, laser_probe: &str) -> Result<(StateSpace, PlantChannels), ReducedError> {
        let patch_inputs = |wanted: Role| -> Vec<usize> {
            (0..self.inputs.len())
                .filter(|&i| matches!(self.inputs[i].kind, InputKind::PatchVoltage { role, .. } if role == wanted))
                .collect()
        };
        let actuators = patch_inputs(Role::Actuator);
        let exciters = patch_inputs(Role::Exciter);
        let [exciter] = exciters[..] else {
            return Err(ReducedError::ExciterCount {
                count: exciters.len(),
            });
        };
        let laser = self
            .outputs
            .iter()
            .position(|c| c.name == laser_probe && matches!(c.kind, OutputKind::ProbeDisplacement { .. }))
            .ok_or_else(|| ReducedError::UnknownChannel {
                what: "probe",
                name: laser_probe.to_string(),
            })?;
        let sensors: Vec<usize> = (0..self.outputs.len())
            .filter(|&i| matches!(self.outputs[i].kind, OutputKind::SensorVoltage { .. }))
            .collect();
        let channels = PlantChannels {
            actuators: actuators.iter().map(|&i| self.inputs[i].name.clone()).collect(),
            exciter: self.inputs[exciter].name.clone(),
            laser: laser_probe.to_string(),
            sensors: sensors.iter().map(|&i| self.outputs[i].name.clone()).collect(),
        };
        let mut inputs = actuators;
        inputs.push(exciter);
        let outputs: Vec<usize> = std::iter::once(laser).chain(sensors).collect();
        Ok((self.subsystem(&inputs, &outputs)?, channels))
    }
}
