//! `Scenario.simulation(...)`: a simulation stepped one sample at a time by the caller's own
//! controller. `model="full"` steps the full nonlinear model (generalized-α, the study layer's
//! [`Simulation`]) with the patch voltages held over each step; `model="reduced"` steps the
//! reduced modal state space (the study layer's ZOH-sampled [`StateSpacePlant`]). Both read the
//! same outputs: each probe's displacement along its panel's reference normal [m] and each
//! sensor patch's open-circuit voltage [V], absolute (the reduced model adds its operating
//! point), and take the same inputs: each actuator or exciter patch's deviation from the scenario's voltage loads on it [V]
//! (the reduced model also the factor of each scenario load, `load[i]`).

use std::sync::Mutex;

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quell_dynamics::MechanicalSystem;
use quell_fem::piezo::{Role, sensor_voltage};
use quell_rig::plant::{Plant, PlantChannels, StateSpacePlant};
use quell_study::build::BuiltModel;
use quell_study::reduced::{ModalDamping, ReducedModelConfig, reduced_model};
use quell_study::simulate::{Simulation, SimulationSettings};

use crate::analysis::built;
use crate::errors::{Failure, Outcome, to_py};
use crate::scenario::PyScenario;
use crate::simulate::{check_rho_inf, initial_condition, simulation_failure};

type Sim<'a> = Simulation<'a>;

self_cell::self_cell!(
    /// A built model and the simulation borrowing it.
    struct FullCell {
        owner: BuiltModel,
        #[not_covariant]
        dependent: Sim,
    }
);

/// A probe read along a unit axis.
#[derive(Debug, Clone, Copy)]
struct ProbeAxis {
    probe: usize,
    axis: [f64; 3],
}

/// The full model with its input channels and outputs.
struct Full {
    cell: FullCell,
    /// Model voltage channel of each input.
    channels: Vec<usize>,
    probes: Vec<ProbeAxis>,
    /// Patch index of each sensor output.
    sensors: Vec<usize>,
    steps: u64,
    dt_s: f64,
}

impl Full {
    fn outputs(&self, y: &mut [f64]) {
        self.cell.with_dependent(|b, sim| {
            let q = &sim.state().q;
            for (o, p) in y.iter_mut().zip(&self.probes) {
                let u = b.model.probe_displacement(q, p.probe);
                *o = (0..3).map(|c| u[c] * p.axis[c]).sum();
            }
            for (o, &s) in y[self.probes.len()..].iter_mut().zip(&self.sensors) {
                *o = sensor_voltage(&b.model, q, &b.patches[s]);
            }
        });
    }

    fn step(&mut self, u: &[f64], y: &mut [f64]) -> Outcome<()> {
        let channels = &self.channels;
        self.cell.with_dependent_mut(|_, sim| {
            let deviation_v = sim.deviation_v_mut();
            for (&c, &v) in channels.iter().zip(u) {
                deviation_v[c] = v;
            }
            sim.step().map(|_| ()).map_err(simulation_failure)
        })?;
        self.steps += 1;
        self.outputs(y);
        Ok(())
    }
}

/// The reduced model sampled by ZOH.
struct Reduced {
    plant: StateSpacePlant,
    operating_point: Vec<f64>,
}

impl Reduced {
    fn step(&mut self, u: &[f64], y: &mut [f64]) -> Outcome<()> {
        self.plant
            .step(u, y)
            .map_err(|e| Failure::numerical(e.to_string()))?;
        y.iter_mut()
            .zip(&self.operating_point)
            .for_each(|(y, y0)| *y += y0);
        Ok(())
    }
}

enum Stepper {
    Full(Box<Full>),
    Reduced(Box<Reduced>),
}

impl Stepper {
    fn step(&mut self, u: &[f64], y: &mut [f64]) -> Outcome<()> {
        match self {
            Stepper::Full(f) => f.step(u, y),
            Stepper::Reduced(r) => r.step(u, y),
        }
    }
    fn time_s(&self) -> f64 {
        match self {
            Stepper::Full(f) => f.steps as f64 * f.dt_s,
            Stepper::Reduced(r) => r.plant.time_s(),
        }
    }
}

/// A step-wise simulation (see the module documentation).
#[pyclass(name = "StepSimulation", module = "quell._native")]
pub struct PyStepSimulation {
    stepper: Mutex<Stepper>,
    inputs: Vec<String>,
    outputs: Vec<String>,
    dt_s: f64,
    model: &'static str,
    /// Scratch input and output vectors.
    scratch: Mutex<(Vec<f64>, Vec<f64>)>,
}

/// Settings shared by both models.
struct Settings {
    model: String,
    dt_s: f64,
    rho_inf: f64,
    substeps: usize,
    initial: String,
    mode: usize,
    mode_velocity_m_s: f64,
    modes: usize,
}

fn full(
    b: BuiltModel,
    settings: SimulationSettings,
    dt_s: f64,
) -> Outcome<(Stepper, Vec<String>, Vec<String>)> {
    let driven: Vec<usize> = (0..b.patches.len())
        .filter(|&i| b.patches[i].role != Role::Sensor)
        .collect();
    let sensors: Vec<usize> = (0..b.patches.len())
        .filter(|&i| b.patches[i].role == Role::Sensor)
        .collect();
    let inputs = driven.iter().map(|&i| b.patches[i].name.clone()).collect();
    let channels = driven.iter().map(|&i| b.patches[i].channel).collect();
    let probes: Vec<ProbeAxis> = (0..b.model.probes().len())
        .map(|p| {
            let panel = b.model.mesh().elements[b.model.probes()[p].element].panel;
            ProbeAxis {
                probe: p,
                axis: b.model.mesh().panels[panel].normal(),
            }
        })
        .collect();
    let outputs = b
        .model
        .probes()
        .iter()
        .map(|p| p.name.clone())
        .chain(sensors.iter().map(|&i| b.patches[i].name.clone()))
        .collect();
    let cell = FullCell::try_new(b, |b| Simulation::new(&b.model, &b.patches, &settings))
        .map_err(simulation_failure)?;
    let full = Full {
        cell,
        channels,
        probes,
        sensors,
        steps: 0,
        dt_s,
    };
    Ok((Stepper::Full(Box::new(full)), inputs, outputs))
}

fn reduced(
    b: BuiltModel,
    settings: SimulationSettings,
    dt_s: f64,
    modes: usize,
) -> Outcome<(Stepper, Vec<String>, Vec<String>)> {
    let config = ReducedModelConfig {
        modes,
        damping: ModalDamping::FromRayleigh,
        ..Default::default()
    };
    let r = reduced_model(&b, &config).map_err(|e| Failure::value(e.to_string()))?;
    let inputs: Vec<String> = r.inputs.iter().map(|c| c.name.clone()).collect();
    let outputs: Vec<String> = r.outputs.iter().map(|c| c.name.clone()).collect();
    if inputs.is_empty() || outputs.is_empty() {
        return Err(Failure::value(
            "the reduced model has no input or no output: a step-wise simulation needs a driven patch \
             or a load, and a probe or a sensor patch",
        ));
    }
    // The plant contract names its channels [actuators…, exciter] → [laser, sensors…]; only
    // the counts and names matter here.
    let channels = PlantChannels {
        actuators: inputs[..inputs.len() - 1].to_vec(),
        exciter: inputs[inputs.len() - 1].clone(),
        laser: outputs[0].clone(),
        sensors: outputs[1..].to_vec(),
    };
    let ss = r.to_control().map_err(|e| Failure::value(e.to_string()))?;
    let mut plant =
        StateSpacePlant::new(&ss, channels, dt_s, None).map_err(|e| Failure::value(e.to_string()))?;
    // The initial state of the full model's simulation, projected on the kept modes.
    let sim = Simulation::new(&b.model, &b.patches, &settings).map_err(simulation_failure)?;
    let x0 = r.modal_state(b.model.mass_matrix(), &sim.state().q, &sim.state().v);
    plant.set_state(&x0);
    let operating_point = r.operating_point.clone();
    Ok((
        Stepper::Reduced(Box::new(Reduced {
            plant,
            operating_point,
        })),
        inputs,
        outputs,
    ))
}

fn make(scenario: &quell_scenario::Scenario, s: &Settings) -> Outcome<(Stepper, Vec<String>, Vec<String>)> {
    check_rho_inf(s.rho_inf)?;
    let initial = initial_condition(scenario, &s.initial, s.mode, s.mode_velocity_m_s)?;
    let settings = SimulationSettings {
        duration_s: s.dt_s,
        dt_s: s.dt_s,
        rho_inf: s.rho_inf,
        substeps: s.substeps,
        initial,
    };
    let b = built(scenario)?;
    match s.model.as_str() {
        "full" => full(b, settings, s.dt_s),
        "reduced" => reduced(b, settings, s.dt_s, s.modes),
        other => Err(Failure::value(format!(
            "model = {other:?}: must be \"full\" or \"reduced\""
        ))),
    }
}

/// A step-wise simulation of `scenario` (see `quell.Scenario.simulation`).
#[pyfunction]
#[pyo3(signature = (scenario, *, model = "full".to_owned(), dt_s = 1e-3, rho_inf = 0.9, substeps = 1,
                    initial = "rest".to_owned(), mode = 1, mode_velocity_m_s = 0.01, modes = 10))]
#[allow(clippy::too_many_arguments)]
pub fn simulation(
    py: Python<'_>,
    scenario: &PyScenario,
    model: String,
    dt_s: f64,
    rho_inf: f64,
    substeps: usize,
    initial: String,
    mode: usize,
    mode_velocity_m_s: f64,
    modes: usize,
) -> PyResult<PyStepSimulation> {
    let s = scenario.inner.clone();
    let settings = Settings {
        model,
        dt_s,
        rho_inf,
        substeps,
        initial,
        mode,
        mode_velocity_m_s,
        modes,
    };
    let (stepper, inputs, outputs) = to_py(py, py.detach(|| make(&s, &settings)))?;
    let kind = if matches!(stepper, Stepper::Full(_)) {
        "full"
    } else {
        "reduced"
    };
    Ok(PyStepSimulation {
        scratch: Mutex::new((vec![0.0; inputs.len()], vec![0.0; outputs.len()])),
        stepper: Mutex::new(stepper),
        inputs,
        outputs,
        dt_s,
        model: kind,
    })
}

impl PyStepSimulation {
    fn advance(&self, py: Python<'_>, u: &[f64], y: &mut [f64]) -> PyResult<()> {
        let mut stepper = self
            .stepper
            .lock()
            .map_err(|_| Failure::value("a previous step failed").into_py_err(py))?;
        let s: &mut Stepper = &mut stepper;
        // A full-model step takes long enough to let other Python threads run; a reduced
        // step (about a microsecond) does not.
        let outcome = if matches!(s, Stepper::Full(_)) {
            py.detach(|| s.step(u, y))
        } else {
            s.step(u, y)
        };
        to_py(py, outcome)
    }
}

#[pymethods]
impl PyStepSimulation {
    /// Holds the input voltages `inputs` (name → V; inputs not named are 0) over one step of
    /// `dt_s` and returns the outputs at its end (name → m or V).
    #[pyo3(signature = (inputs = None))]
    fn step<'py>(
        &self,
        py: Python<'py>,
        inputs: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut scratch = self.scratch.lock().expect("scratch is never poisoned");
        let (u, y) = &mut *scratch;
        u.iter_mut().for_each(|v| *v = 0.0);
        if let Some(d) = inputs {
            for (k, v) in d.iter() {
                let name = k.cast::<pyo3::types::PyString>()?.to_str()?;
                let i = self.inputs.iter().position(|n| n == name).ok_or_else(|| {
                    Failure::value(format!("no input {name:?}; inputs: {}", self.inputs.join(", ")))
                        .into_py_err(py)
                })?;
                let x: f64 = v.extract()?;
                if !x.is_finite() {
                    return Err(
                        Failure::value(format!("input {name:?} = {x}: must be finite")).into_py_err(py)
                    );
                }
                u[i] = x;
            }
        }
        self.advance(py, u, y)?;
        let out = PyDict::new(py);
        for (name, &v) in self.outputs.iter().zip(y.iter()) {
            out.set_item(name, v)?;
        }
        Ok(out)
    }

    /// As `step` with the inputs as an array in `input_names` order; returns the outputs as an
    /// array in `output_names` order (the fast path).
    fn step_array<'py>(
        &self,
        py: Python<'py>,
        inputs: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let u = inputs.as_slice()?;
        if u.len() != self.inputs.len() {
            return Err(Failure::value(format!(
                "{} inputs given, the simulation has {} ({})",
                u.len(),
                self.inputs.len(),
                self.inputs.join(", ")
            ))
            .into_py_err(py));
        }
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(
                Failure::value(format!("input {:?} = {}: must be finite", self.inputs[i], u[i]))
                    .into_py_err(py),
            );
        }
        let mut y = vec![0.0; self.outputs.len()];
        self.advance(py, u, &mut y)?;
        Ok(y.into_pyarray(py))
    }

    /// Time at the end of the last step [s].
    #[getter]
    fn time_s(&self) -> f64 {
        self.stepper.lock().map(|s| s.time_s()).unwrap_or(f64::NAN)
    }

    /// The step [s].
    #[getter]
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// `"full"` or `"reduced"`.
    #[getter]
    fn model(&self) -> &'static str {
        self.model
    }

    /// Input names (patches [V], then for the reduced model loads `load[i]` [1]).
    #[getter]
    fn input_names(&self) -> Vec<String> {
        self.inputs.clone()
    }

    /// Output names (probes [m] along the panel normal, then sensor patches [V]).
    #[getter]
    fn output_names(&self) -> Vec<String> {
        self.outputs.clone()
    }
}
