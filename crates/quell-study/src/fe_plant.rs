//! The finite-element model of a scenario as the rig's [`Plant`], two ways:
//!
//! - [`reduced_plant`]: the reduced modal state-space model ([`crate::reduced`]), sampled
//!   exactly by zero-order hold at the DAQ rate ([`StateSpacePlant`]). Linear and fast: the
//!   identification, the GA and the test matrix run on it.
//! - [`FullFePlant`]: the full nonlinear ANCF model stepped by generalized-α at the DAQ rate.
//!   It starts at rest in the static equilibrium under the model's own (constant) loads — on
//!   the rig, the amplifier bias on every driven patch as voltage loads and gravity if the rig
//!   has it ([`crate::job`]'s rig model) — holds `Drive::deviation_v = input` (the deviations
//!   from the bias) over each sample with those loads on, and outputs the deviations from that
//!   equilibrium. Slow (one implicit step per sample): the
//!   study uses it to confirm the tuned controller. Its damping is the model's own (Rayleigh
//!   as Kelvin–Voigt strain-rate damping, hinge dampers) or, with
//!   [`FullFePlant::with_modal_damping`], a classical modal damping force added to an
//!   undamped model ([`ModalDampingTerm`], through `quell_dynamics::ModalDamped`).
//!
//! Why modal and not a constant Rayleigh matrix αM + βK: with absolute nodal coordinates a
//! bending vibration moves the slope vectors in-plane at second order in the amplitude
//! (r_x = (cos θ, 0, sin θ) gives e_x·ṙ_x = −θθ̇), which a constant K reads as membrane strain
//! rate and damps with the membrane stiffness, (L/h)² ≈ 4·10⁵ times the bending stiffness: on
//! the single board at millimetre amplitudes this removed a third of the first mode's response
//! within three cycles, where the objective Kelvin–Voigt form and the linear reduced model
//! agree to 0.3 %. A modal force acts through Mφᵢ, which such second-order in-plane motion
//! barely excites.
//!
//! Both follow the channel layout of [`quell_rig::plant`]: inputs `[actuator patches…, the one
//! exciter patch]` \[V\] in scenario order, outputs `[laser probe, sensor patches…]`. The
//! laser reads the probe's displacement along its panel's reference normal \[m\]; a sensor its
//! open-circuit voltage V = −Q/C_p \[V\] (`quell_fem::piezo::sensor_voltage`). The model's loads
//! set the operating point of both: the reduced model is linearised about their static
//! equilibrium (or the reference) and only its patch-voltage inputs are used; the full model
//! keeps them on (`Drive::load_gain = 1`), so they must be constant in time.

use quell_dynamics::integrator::StepNewtonConfig;
use quell_dynamics::{
    DynamicState, DynamicsError, GeneralizedAlpha, IntegratorConfig, ModalDamped, ModalDampingTerm,
    solve_static,
};
use quell_fem::Model;
use quell_fem::model::Drive;
use quell_fem::piezo::{Patch, Role, sensor_voltage};

use crate::analysis::static_config;
use crate::build::BuiltModel;
use crate::reduced::{ReducedError, ReducedModel};
use quell_rig::plant::{ConfigError, Plant, PlantChannels, PlantError, StateSpacePlant, substep_count};

/// Why an FE plant could not be built.
#[derive(Debug, thiserror::Error)]
pub enum FePlantError {
    /// The reduced model has no such probe or not exactly one exciter.
    #[error(transparent)]
    Reduced(#[from] ReducedError),
    /// The sampled plant rejected a setting (sample time, substep).
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// No probe of the laser's name.
    #[error("rig.laser_probe = \"{name}\": no such probe; probes: {known}")]
    UnknownProbe {
        /// The name asked for.
        name: String,
        /// The probes that exist, comma-separated.
        known: String,
    },
    /// The model needs exactly one exciter patch.
    #[error("the rig needs exactly one exciter patch (role = \"exciter\"), the scenario has {count}")]
    ExciterCount {
        /// Exciter patches found.
        count: usize,
    },
    /// The biased equilibrium or the initial state could not be computed.
    #[error("full model: {0}")]
    Dynamics(#[from] DynamicsError),
}

/// The reduced FE model on the rig: its plant layout with the laser at probe `laser_probe`
/// (channels named after the scenario's patches and probe), sampled exactly at
/// `sample_time_s` \[s\] (optionally in substeps of `substep_s` \[s\], key `plant.substep_s`).
pub fn reduced_plant(
    reduced: &ReducedModel,
    laser_probe: &str,
    sample_time_s: f64,
    substep_s: Option<f64>,
) -> Result<StateSpacePlant, FePlantError> {
    let (model, channels) = reduced.plant_model(laser_probe)?;
    Ok(StateSpacePlant::new(&model, channels, sample_time_s, substep_s)?)
}

/// Settings of [`FullFePlant`].
#[derive(Debug, Clone, PartialEq)]
pub struct FullPlantConfig {
    /// Probe read by the laser (default `tip`).
    pub laser_probe: String,
    /// DAQ sample time T \[s\] (default 1e-3).
    pub sample_time_s: f64,
    /// Integration step h \[s\], dividing T (default: T, one step per sample; key
    /// `plant.substep_s`).
    pub substep_s: Option<f64>,
    /// Spectral radius ρ∞ of generalized-α (default 0.9).
    pub rho_inf: f64,
    /// Load steps of the static solve under the model's loads (default 2).
    pub load_steps: usize,
    /// Newton settings of each integration step (default: quell-dynamics' defaults).
    pub newton: StepNewtonConfig,
}

impl Default for FullPlantConfig {
    fn default() -> Self {
        Self {
            laser_probe: "tip".into(),
            sample_time_s: 1e-3,
            substep_s: None,
            rho_inf: 0.9,
            load_steps: 2,
            newton: StepNewtonConfig::default(),
        }
    }
}

/// The full nonlinear FE model on the rig (see the module documentation).
#[derive(Debug)]
pub struct FullFePlant<'a> {
    model: &'a Model,
    sensors: Vec<&'a Patch>,
    /// Model channel of each plant input (actuators, then the exciter).
    input_channels: Vec<usize>,
    /// The deviation of every model channel (the held inputs on the input channels, 0 on the
    /// others) \[V\].
    deviation_v: Vec<f64>,
    probe: usize,
    axis: [f64; 3],
    /// A modal damping force added to the model's forces, if any.
    damping: Option<ModalDampingTerm>,
    integrator: GeneralizedAlpha,
    equilibrium: DynamicState,
    state: DynamicState,
    /// Outputs at the equilibrium [m, V].
    rest_outputs: Vec<f64>,
    sample_time_s: f64,
    steps: u64,
    channels: PlantChannels,
}

impl<'a> FullFePlant<'a> {
    /// The plant at rest in the static equilibrium of `built` under its own loads, with the
    /// model's own damping.
    pub fn new(built: &'a BuiltModel, config: &FullPlantConfig) -> Result<Self, FePlantError> {
        Self::build(built, None, config)
    }

    /// As [`new`](Self::new) with the modal damping force `damping` added to the forces of
    /// `built`, which should then carry no Rayleigh damping itself.
    pub fn with_modal_damping(
        built: &'a BuiltModel,
        damping: ModalDampingTerm,
        config: &FullPlantConfig,
    ) -> Result<Self, FePlantError> {
        assert_eq!(damping.dof(), built.model.free_dof(), "damping vectors' length");
        Self::build(built, Some(damping), config)
    }

    fn build(
        built: &'a BuiltModel,
        damping: Option<ModalDampingTerm>,
        config: &FullPlantConfig,
    ) -> Result<Self, FePlantError> {
        let model = &built.model;
        let t =
            ConfigError::positive("plant.sample_time_s", config.sample_time_s).map_err(PlantError::from)?;
        let substeps = substep_count(t, config.substep_s).map_err(PlantError::from)?;
        let probe = model
            .probes()
            .iter()
            .position(|p| p.name == config.laser_probe)
            .ok_or_else(|| FePlantError::UnknownProbe {
                name: config.laser_probe.clone(),
                known: model
                    .probes()
                    .iter()
                    .map(|p| p.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        let with_role = |role: Role| built.patches.iter().filter(move |p| p.role == role);
        let actuators: Vec<&Patch> = with_role(Role::Actuator).collect();
        let exciters: Vec<&Patch> = with_role(Role::Exciter).collect();
        let [exciter] = exciters[..] else {
            return Err(FePlantError::ExciterCount {
                count: exciters.len(),
            });
        };
        let sensors: Vec<&Patch> = with_role(Role::Sensor).collect();
        let q0 = solve_static(
            model,
            &model.reference_coordinates(),
            &static_config(config.load_steps.max(1)),
        )?
        .q;
        let drive = Drive::new(model);
        let v0 = vec![0.0; q0.len()];
        let equilibrium = match &damping {
            Some(term) => DynamicState::consistent(&ModalDamped::with_term(&drive, term)?, &q0, &v0, 0.0)?,
            None => DynamicState::consistent(&drive, &q0, &v0, 0.0)?,
        };
        let integrator = GeneralizedAlpha::new(IntegratorConfig {
            rho_inf: config.rho_inf,
            step_s: t,
            substeps,
            max_step_halvings: 3,
            newton: config.newton,
            ..IntegratorConfig::default()
        })?;
        let panel = model.mesh().elements[model.probes()[probe].element].panel;
        let mut plant = Self {
            model,
            input_channels: actuators.iter().chain([&exciter]).map(|p| p.channel).collect(),
            channels: PlantChannels {
                actuators: actuators.iter().map(|p| p.name.clone()).collect(),
                exciter: exciter.name.clone(),
                laser: config.laser_probe.clone(),
                sensors: sensors.iter().map(|p| p.name.clone()).collect(),
            },
            sensors,
            deviation_v: model.zero_volts(),
            probe,
            axis: model.mesh().panels[panel].normal(),
            damping,
            integrator,
            state: equilibrium.clone(),
            equilibrium,
            rest_outputs: Vec::new(),
            sample_time_s: t,
            steps: 0,
        };
        plant.rest_outputs = plant.absolute_outputs();
        Ok(plant)
    }

    /// The free coordinates of the biased equilibrium.
    pub fn equilibrium(&self) -> &[f64] {
        &self.equilibrium.q
    }

    /// The laser reading and the sensor voltages at the current state, not offset [m, V].
    fn absolute_outputs(&self) -> Vec<f64> {
        let q = &self.state.q;
        let u = self.model.probe_displacement(q, self.probe);
        let laser = (0..3).map(|c| u[c] * self.axis[c]).sum::<f64>();
        std::iter::once(laser)
            .chain(self.sensors.iter().map(|p| sensor_voltage(self.model, q, p)))
            .collect()
    }
}

// Why the modal damping term is declared as low-rank (quell_dynamics::ModalDamped) rather
// than added to the sparse iteration matrix: its share there, γh·cᵢ against the mass term (up
// to 0.2 for the modes at the rate cap), was the contraction of every Newton iteration: seven
// or eight iterations per sample under the rig's noisy PID command on the single board.

/// A failed step as the plant reports it, with the coordinate named on the mesh.
fn step_error(model: &Model, e: DynamicsError, time_s: f64) -> PlantError {
    match e {
        DynamicsError::NonFiniteState { quantity, index, .. } => PlantError::NonFinite {
            time_s,
            channel: format!(
                "full-model {quantity} at {}",
                model.describe_free_coordinate(index)
            ),
            value: f64::NAN,
        },
        DynamicsError::StepNotConverged { worst_coordinate, .. } => PlantError::Diverged {
            time_s,
            detail: format!(
                "{e}; the coordinate is {}",
                model.describe_free_coordinate(worst_coordinate)
            ),
        },
        other => PlantError::Diverged {
            time_s,
            detail: other.to_string(),
        },
    }
}

impl Plant for FullFePlant<'_> {
    fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }

    fn channels(&self) -> &PlantChannels {
        &self.channels
    }

    fn reset(&mut self) {
        self.state = self.equilibrium.clone();
        self.deviation_v.fill(0.0);
        self.steps = 0;
    }

    fn time_s(&self) -> f64 {
        self.steps as f64 * self.sample_time_s
    }

    fn step(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), PlantError> {
        assert_eq!(inputs.len(), self.input_channels.len(), "plant inputs");
        assert_eq!(outputs.len(), self.channels.n_outputs(), "plant outputs");
        for (&c, &u) in self.input_channels.iter().zip(inputs) {
            self.deviation_v[c] = u;
        }
        let drive = Drive {
            model: self.model,
            deviation_v: self.deviation_v.clone(),
            load_gain: 1.0,
        };
        let t_end = (self.steps + 1) as f64 * self.sample_time_s;
        let (h, state) = (self.sample_time_s, &mut self.state);
        match &self.damping {
            Some(term) => ModalDamped::with_term(&drive, term)
                .and_then(|system| self.integrator.step_by(&system, state, h)),
            None => self.integrator.step_by(&drive, state, h),
        }
        .map_err(|e| step_error(self.model, e, t_end))?;
        self.steps += 1;
        for (k, (y, y0)) in self.absolute_outputs().iter().zip(&self.rest_outputs).enumerate() {
            let v = y - y0;
            if !v.is_finite() {
                return Err(PlantError::NonFinite {
                    time_s: t_end,
                    channel: self.channels.output_name(k).to_string(),
                    value: v,
                });
            }
            outputs[k] = v;
        }
        Ok(())
    }
}
