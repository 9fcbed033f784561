//! The structure as the DAQ sees it: a discrete plant stepped one sample at a time, whose
//! inputs are patch voltages and whose outputs are the true physical quantities the rig's
//! sensors read. Owns the [`Plant`] contract, its channel layout, its errors (including the
//! shared [`ConfigError`]) and the linear implementation [`StateSpacePlant`] (with the modal
//! builder [`ModalModel`] for synthetic test plants). The FE reduced model and the full
//! nonlinear model implement the same trait elsewhere.
//!
//! Conventions:
//! - inputs `[actuator₁ … actuator_m, exciter]` \[V\]: each patch's voltage as a deviation from
//!   the amplifier bias (the static bias deflection is settled before a test, so the plant at
//!   rest with zero inputs is the biased equilibrium);
//! - outputs `[laser, sensor₁ … sensor_s]`: the laser probe's displacement \[m\] (positive away
//!   from the laser head) and each MFC sensor's open-circuit voltage \[V\], both deviations from
//!   the biased equilibrium (zero after [`Plant::reset`]);
//! - [`Plant::step`] holds the inputs over one sample [t_k, t_{k+1}) and returns the outputs at
//!   t_{k+1} (with a feedthrough term D, evaluated with the held inputs).

mod error;
mod modal;
mod modal_step;
mod state_space;

pub use error::{ConfigError, PlantError};
pub use modal::{ModalModel, ModeSpec};
pub use state_space::StateSpacePlant;
pub use state_space::substep_count;

/// Names of a plant's channels; their counts fix the input and output layout.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlantChannels {
    /// Control actuator patches (inputs 0 … m−1).
    pub actuators: Vec<String>,
    /// The exciter patch (input m).
    pub exciter: String,
    /// The laser probe point (output 0).
    pub laser: String,
    /// MFC sensor patches (outputs 1 … s).
    pub sensors: Vec<String>,
}

impl PlantChannels {
    /// Generic names `actuator 1`…, `exciter`, `laser`, `sensor 1`….
    pub fn numbered(actuators: usize, sensors: usize) -> Self {
        Self {
            actuators: (1..=actuators).map(|i| format!("actuator {i}")).collect(),
            exciter: "exciter".into(),
            laser: "laser".into(),
            sensors: (1..=sensors).map(|i| format!("sensor {i}")).collect(),
        }
    }

    /// Number of inputs: actuators + 1 (the exciter).
    pub fn n_inputs(&self) -> usize {
        self.actuators.len() + 1
    }

    /// Number of outputs: 1 (the laser) + sensors.
    pub fn n_outputs(&self) -> usize {
        1 + self.sensors.len()
    }

    /// Index of the exciter among the inputs.
    pub fn exciter_input(&self) -> usize {
        self.actuators.len()
    }

    /// Name of output `index` (laser first, then the sensors).
    pub fn output_name(&self, index: usize) -> &str {
        if index == 0 {
            &self.laser
        } else {
            &self.sensors[index - 1]
        }
    }
}

/// A structure sampled at a fixed rate (see the module documentation for the layout).
///
/// Implementations used for tuning are also `Clone` (one copy per candidate) and `Sync` (a
/// template shared by the worker threads).
pub trait Plant: Send {
    /// Sample time T \[s\] of one [`step`](Plant::step).
    fn sample_time_s(&self) -> f64;
    /// Channel names and counts.
    fn channels(&self) -> &PlantChannels;
    /// Returns to rest at the biased equilibrium, time 0 (outputs zero).
    fn reset(&mut self);
    /// Time \[s\] of the current state: samples stepped since the reset times T.
    fn time_s(&self) -> f64;
    /// Holds `inputs` \[V\] over one sample and writes the outputs at the end of it.
    ///
    /// Panics if the slice lengths differ from [`PlantChannels::n_inputs`] /
    /// [`PlantChannels::n_outputs`] (a wiring bug). A non-finite state or output is an error
    /// naming the time and the channel.
    fn step(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), PlantError>;
}
