//! Time simulation of a model with the generalized-α integrator: initial conditions (rest,
//! release from the static equilibrium under the scenario's loads, or a velocity along a mode
//! shape), the scenario's loads with their time functions, and the recorded history (probe
//! displacements, kinetic and strain energy). Progress is reported through a callback.

use quell_dynamics::{DynamicState, DynamicsError, GeneralizedAlpha, IntegratorConfig, StepReport};
use quell_fem::Model;
use quell_fem::model::Drive;
use quell_fem::piezo::{Patch, Role, sensor_voltage};

use crate::analysis::{solve_modes, solve_statics};

/// How the motion starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialCondition {
    /// At rest in the reference configuration; loads act with their time functions.
    Rest,
    /// At rest in the static equilibrium under the loads, which vanish at t = 0.
    Release {
        /// Load steps of the static solve.
        load_steps: usize,
    },
    /// In the reference configuration with the velocity of a mode shape.
    Mode {
        /// Mode number (1 = lowest).
        mode: usize,
        /// Largest translational velocity of the shape [m/s].
        peak_velocity_m_s: f64,
    },
}

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSettings {
    /// Simulated time \[s\].
    pub duration_s: f64,
    /// Output (and control) step \[s\].
    pub dt_s: f64,
    /// Spectral radius of generalized-α \[1\].
    pub rho_inf: f64,
    /// Integration substeps per output step.
    pub substeps: usize,
    /// Initial condition.
    pub initial: InitialCondition,
}

/// Why a simulation failed.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    /// Settings out of range.
    #[error("{key} = {value}: {reason}")]
    InvalidSetting {
        /// The setting.
        key: &'static str,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
    /// The solvers failed.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// The time integration diverged at `time_s`: the solver's message with the coordinate
    /// named on the mesh.
    #[error("{failure}; the coordinate is {coordinate}")]
    Diverged {
        /// The integrator's error.
        failure: DynamicsError,
        /// The coordinate it names, as panel, node, position, vector and component.
        coordinate: String,
    },
}

/// A failed step with its coordinate named on `model`'s mesh.
fn diverged(model: &Model, e: DynamicsError) -> SimulationError {
    let index = match &e {
        DynamicsError::StepNotConverged { worst_coordinate, .. } => Some(*worst_coordinate),
        DynamicsError::NonFiniteState { index, .. } => Some(*index),
        _ => None,
    };
    match index.filter(|&i| i < model.free_dof()) {
        Some(i) => SimulationError::Diverged {
            failure: e,
            coordinate: model.describe_free_coordinate(i),
        },
        None => SimulationError::Dynamics(e),
    }
}

/// The recorded response.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeHistory {
    /// Times \[s\], starting at 0.
    pub t_s: Vec<f64>,
    /// Probe names.
    pub probe_names: Vec<String>,
    /// Displacement of each probe at each time, `[probe][sample]` \[m\].
    pub probe_displacement_m: Vec<Vec<[f64; 3]>>,
    /// Sensor-patch names.
    pub sensor_names: Vec<String>,
    /// Open-circuit voltage of each sensor patch at each time, `[sensor][sample]` \[V\].
    pub sensor_voltage_v: Vec<Vec<f64>>,
    /// Kinetic energy ½vᵀMv \[J\].
    pub kinetic_j: Vec<f64>,
    /// Strain energy U(q) \[J\].
    pub strain_j: Vec<f64>,
    /// Newton iterations over the run.
    pub newton_iterations: usize,
    /// Largest constraint residual ‖Φ‖ seen \[m\].
    pub max_constraint_residual: f64,
}

impl SimulationSettings {
    /// Free vibration with the velocity of mode `mode` (largest translational velocity
    /// `peak_velocity_m_s`) at the DAQ rate: h = 1 ms, ρ∞ = 0.9, one substep.
    pub fn mode_free_vibration(duration_s: f64, mode: usize, peak_velocity_m_s: f64) -> Self {
        Self {
            duration_s,
            dt_s: 1e-3,
            rho_inf: 0.9,
            substeps: 1,
            initial: InitialCondition::Mode {
                mode,
                peak_velocity_m_s,
            },
        }
    }

    fn validate(&self) -> Result<usize, SimulationError> {
        let bad = |key, value, reason| Err(SimulationError::InvalidSetting { key, value, reason });
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return bad("duration_s", self.duration_s, "must be positive");
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            return bad("dt_s", self.dt_s, "must be positive");
        }
        if self.dt_s > self.duration_s {
            return bad("dt_s", self.dt_s, "must not exceed the duration");
        }
        if self.substeps == 0 {
            return bad("substeps", 0.0, "must be at least 1");
        }
        Ok((self.duration_s / self.dt_s).round() as usize)
    }
}

/// A simulation ready to step: the initial state, the integrator and what is recorded.
/// [`simulate`] runs one to the end; a caller that only needs the states (a benchmark, a
/// closed loop) steps it itself.
pub struct Simulation<'a> {
    model: &'a Model,
    drive: Drive<'a>,
    sensors: Vec<&'a Patch>,
    state: DynamicState,
    integrator: GeneralizedAlpha,
    steps: usize,
}

impl<'a> Simulation<'a> {
    /// The initial state of `settings.initial` (a static solve or a modal analysis if it asks
    /// for one) and the integrator.
    pub fn new(
        model: &'a Model,
        patches: &'a [Patch],
        settings: &SimulationSettings,
    ) -> Result<Self, SimulationError> {
        let steps = settings.validate()?;
        let (q0, v0, gain) = initial_state(model, settings.initial)?;
        let drive = Drive {
            load_gain: gain,
            ..Drive::new(model)
        };
        let state = DynamicState::consistent(&drive, &q0, &v0, 0.0)?;
        let config = IntegratorConfig {
            rho_inf: settings.rho_inf,
            step_s: settings.dt_s,
            substeps: settings.substeps,
            max_step_halvings: 3,
            ..Default::default()
        };
        Ok(Self {
            model,
            drive,
            sensors: patches.iter().filter(|p| p.role == Role::Sensor).collect(),
            state,
            integrator: GeneralizedAlpha::new(config)?,
            steps,
        })
    }

    /// Output steps of the whole run.
    pub fn step_count(&self) -> usize {
        self.steps
    }

    /// The current state.
    pub fn state(&self) -> &DynamicState {
        &self.state
    }

    /// The deviation of every patch channel (its voltage minus the model's own voltage loads on
    /// it) \[V\], indexed by [`Patch::channel`]; what is set here acts from the next
    /// [`step`](Self::step) (a caller's own controller driving the actuators).
    pub fn deviation_v_mut(&mut self) -> &mut [f64] {
        &mut self.drive.deviation_v
    }

    /// Advances one output step; a failure names the time and the coordinate.
    pub fn step(&mut self) -> Result<StepReport, SimulationError> {
        self.integrator
            .step(&self.drive, &mut self.state)
            .map_err(|e| diverged(self.model, e))
    }

    /// Runs all steps, recording the probes, the sensor patches and the energies after each;
    /// `progress(fraction)` is called every few steps.
    pub fn run(mut self, progress: &dyn Fn(f64)) -> Result<TimeHistory, SimulationError> {
        let model = self.model;
        let mut history = TimeHistory {
            probe_names: model.probes().iter().map(|p| p.name.clone()).collect(),
            probe_displacement_m: vec![Vec::with_capacity(self.steps + 1); model.probes().len()],
            sensor_names: self.sensors.iter().map(|p| p.name.clone()).collect(),
            sensor_voltage_v: vec![Vec::with_capacity(self.steps + 1); self.sensors.len()],
            ..Default::default()
        };
        record(model, &self.state, &self.sensors, &mut history);
        for k in 0..self.steps {
            let report = self.step()?;
            history.newton_iterations += report.newton_iterations;
            history.max_constraint_residual = history.max_constraint_residual.max(report.constraint_residual);
            record(model, &self.state, &self.sensors, &mut history);
            if k % 50 == 0 {
                progress((k + 1) as f64 / self.steps as f64);
            }
        }
        progress(1.0);
        Ok(history)
    }
}

/// Simulates `model` under `settings`, recording the probes and the sensor patches among
/// `patches`; `progress(fraction)` is called every few steps.
pub fn simulate(
    model: &Model,
    patches: &[Patch],
    settings: &SimulationSettings,
    progress: &dyn Fn(f64),
) -> Result<TimeHistory, SimulationError> {
    Simulation::new(model, patches, settings)?.run(progress)
}

fn record(model: &Model, state: &DynamicState, sensors: &[&Patch], h: &mut TimeHistory) {
    for (series, p) in h.sensor_voltage_v.iter_mut().zip(sensors) {
        series.push(sensor_voltage(model, &state.q, p));
    }
    h.t_s.push(state.time_s);
    let full = model.full_coordinates(&state.q);
    for (i, series) in h.probe_displacement_m.iter_mut().enumerate() {
        series.push(model.probe_displacement_full(&full, i));
    }
    h.kinetic_j.push(model.kinetic_energy(&state.v));
    h.strain_j.push(model.strain_energy(&state.q));
}

/// (q0, v0, load gain) of an initial condition.
fn initial_state(
    model: &Model,
    initial: InitialCondition,
) -> Result<(Vec<f64>, Vec<f64>, f64), SimulationError> {
    let n = model.free_dof();
    match initial {
        InitialCondition::Rest => Ok((model.reference_coordinates(), vec![0.0; n], 1.0)),
        InitialCondition::Release { load_steps } => {
            let stat = solve_statics(model, load_steps.max(1))?;
            Ok((stat.q, vec![0.0; n], 0.0))
        }
        InitialCondition::Mode {
            mode,
            peak_velocity_m_s,
        } => {
            if mode == 0 {
                return Err(SimulationError::InvalidSetting {
                    key: "mode",
                    value: 0.0,
                    reason: "modes count from 1",
                });
            }
            let q0 = model.reference_coordinates();
            let modes = solve_modes(model, &q0, mode, 0.0)?;
            let shape = &modes.last().expect("at least one mode").shape;
            let peak = translational_peak(model, shape);
            let scale = if peak > 0.0 { peak_velocity_m_s / peak } else { 0.0 };
            Ok((q0, shape.iter().map(|v| v * scale).collect(), 1.0))
        }
    }
}

/// The largest |value| among the position coordinates (not slopes) of a vector.
fn translational_peak(model: &Model, v: &[f64]) -> f64 {
    model
        .full_indices()
        .iter()
        .zip(v)
        .filter(|(k, _)| *k % 12 < 3)
        .map(|(_, x)| x.abs())
        .fold(0.0, f64::max)
}
