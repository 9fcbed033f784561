//! The study's outcome as plain data. `summary.json` is the `Serialize` form of
//! [`StudyResult`] (time series and figure data are skipped there; the report writer takes
//! them from the fields marked "not in the summary").

use std::fmt;

use serde::{Serialize, Serializer};

use crate::placement::PanelDensity;
use quell_rig::protocol::{Comparison, Spectra, TestKind, TestMetrics, TestRecord};
use quell_rig::rig::{ControllerSpec, LoopSummary, PidSpec, RigConfig, SensorCalibration};
use quell_rig::tuning::{GaResult, IdentifiedMode};

/// Everything the study found.
#[derive(Debug, Clone, Serialize)]
pub struct StudyResult {
    /// Scenario name.
    pub scenario: String,
    /// Natural frequencies of the scenario's model about the reference \[Hz\].
    pub modes_hz: Vec<f64>,
    /// The model on the rig.
    pub rig_model: RigModelSummary,
    /// The rig as configured (the devices' settings with the model's defaults filled in).
    pub rig: RigConfig,
    /// The identified first mode (ζ, f, H(s)).
    pub identified: IdentifiedMode,
    /// The MFC sensor's calibration against the laser (first sensor, or the feedback sensor).
    pub calibration: Option<SensorCalibration>,
    /// Controllers and their parameters.
    pub controllers: Controllers,
    /// The GA: objective values, convergence history.
    pub tuning: TuningSummary,
    /// The tuned PID on the full nonlinear model, if run.
    pub confirmation: Option<Confirmation>,
    /// Each controller's closed loop on the reduced plant (all retained modes, the DAQ's
    /// delay and hold, the feedback chain): stability, margins, damping per mode.
    pub closed_loop: Vec<ControllerLoop>,
    /// One entry per test and controller.
    pub tests: Vec<TestSummary>,
    /// Whether the targets of the study are met, with the numbers.
    pub checks: Vec<Check>,
    /// What the rated voltage window allows against the disturbance at f₁.
    pub authority: Authority,
    /// Remarks on the run (fallbacks, unreached targets).
    pub notes: Vec<String>,
    /// The settling-time definition every settling time uses.
    pub settling_definition: String,
    /// Wall-clock time per stage.
    pub timing: Timing,
    /// Mode shapes for the figures (not in the summary).
    #[serde(skip)]
    pub mode_shapes: Vec<ModeShape>,
    /// The first mode's strain-energy density per panel (not in the summary).
    #[serde(skip)]
    pub strain_energy: Vec<PanelDensity>,
    /// The patches' outlines (not in the summary).
    #[serde(skip)]
    pub patches: Vec<PatchOutline>,
    /// Every run's time series and spectra (not in the summary).
    #[serde(skip)]
    pub runs: Vec<Run>,
}

/// Which controller of the study's list a test, a loop or a run belongs to: no control, the
/// initial PID, the tuned PID (the runs every study makes) or one of the scenario's extra
/// laws. Serialized (and displayed) as its name, `none`, `initial_pid`, `tuned_pid` or the
/// extra law's own name (the scenario reserves the first three for the study).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ControllerId {
    /// No control (`none`).
    None,
    /// The initial PID from the identified H(s) (`initial_pid`).
    InitialPid,
    /// The GA-tuned PID (`tuned_pid`).
    TunedPid,
    /// A `[[controllers]]` law of the scenario, by its name.
    Extra(String),
}

impl ControllerId {
    /// The name in `summary.json`, the CSV file names and the scenario.
    pub fn name(&self) -> &str {
        match self {
            Self::None => "none",
            Self::InitialPid => "initial_pid",
            Self::TunedPid => "tuned_pid",
            Self::Extra(name) => name,
        }
    }
}

impl fmt::Display for ControllerId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for ControllerId {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// One controller's closed loop on the rig's reduced plant.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerLoop {
    /// The controller (as in [`TestSummary::controller`]).
    pub controller: ControllerId,
    /// Stability, margins and the damping of every mode before and after closing the loop.
    #[serde(flatten)]
    pub summary: LoopSummary,
}

/// The model the rig drives.
#[derive(Debug, Clone, Serialize)]
pub struct RigModelSummary {
    /// Where the reduced model is linearised.
    pub linearization: String,
    /// Gravity on the rig \[m/s²\], global axes (`None`: none).
    pub gravity_m_s2: Option<[f64; 3]>,
    /// Natural frequencies of the reduced model \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// Its modal damping ratios.
    pub damping_ratios: Vec<f64>,
    /// Uncontrolled settling estimate ln(1/0.03)/(ζ₁ω₁) \[s\].
    pub settling_estimate_s: f64,
    /// Actuator patches (plant inputs), in order.
    pub actuators: Vec<String>,
    /// The exciter patch.
    pub exciter: String,
    /// Sensor patches.
    pub sensors: Vec<String>,
    /// The laser probe.
    pub laser_probe: String,
}

/// The controllers of the study.
#[derive(Debug, Clone, Serialize)]
pub struct Controllers {
    /// From the identified transfer function (gains, filter N, no roll-off).
    pub initial_pid: PidSpec,
    /// Design crossover of the initial PID [rad/s].
    pub initial_crossover_rad_s: f64,
    /// Its phase margin on H(s) \[deg\].
    pub initial_phase_margin_deg: Option<f64>,
    /// The rig model's static gain from the DAQ command to the feedback signal [mm/V] (the
    /// initial design assumes 1, the unit static gain of the paper's H(s) in mm).
    pub loop_static_gain_mm_per_v: f64,
    /// From the GA (its gains, the initial PID's filter N, the scenario's roll-off if any).
    pub tuned_pid: PidSpec,
    /// Extra laws of the scenario.
    pub extra: Vec<NamedController>,
}

/// An extra law.
#[derive(Debug, Clone, Serialize)]
pub struct NamedController {
    /// Its name.
    pub name: String,
    /// The law and parameters.
    pub spec: ControllerSpec,
}

/// The GA's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct TuningSummary {
    /// The free test it scored.
    pub test: TestKind,
    /// The GA result (gains, objectives, history).
    pub ga: GaResult,
}

/// The tuned PID on both models in the same free test.
#[derive(Debug, Clone, Serialize)]
pub struct Confirmation {
    /// The test.
    pub test: TestKind,
    /// Settling time on the reduced model \[s\].
    pub reduced_settling_time_s: Option<f64>,
    /// Settling time on the full nonlinear model \[s\].
    pub full_settling_time_s: Option<f64>,
    /// 100·(full − reduced)/reduced [%].
    pub settling_difference_percent: Option<f64>,
    /// Metrics on the reduced model.
    pub reduced: TestMetrics,
    /// Metrics on the full model.
    pub full: TestMetrics,
    /// Largest |laser displacement difference| between the two runs \[m\].
    pub max_displacement_difference_m: f64,
    /// Peak |laser displacement| of the full run \[m\].
    pub peak_displacement_m: f64,
    /// Wall-clock time of the full-model run \[s\].
    pub full_model_wall_s: f64,
}

/// One test with one controller.
#[derive(Debug, Clone, Serialize)]
pub struct TestSummary {
    /// `free`, `sine` or `noise`.
    pub test: &'static str,
    /// Index of the test in the protocol.
    pub test_index: usize,
    /// The controller (`none`, `initial_pid`, `tuned_pid` or an extra law's name).
    pub controller: ControllerId,
    /// Free test: settling time from the release \[s\] (`None`: not settled in the record).
    pub settling_time_s: Option<f64>,
    /// Residual amplitude over the last window, mean of the peak envelope \[m\].
    pub residual_amplitude_m: f64,
    /// Residual amplitude as √2·RMS \[m\].
    pub residual_rms_amplitude_m: f64,
    /// Largest |actuator voltage − bias| \[V\].
    pub peak_voltage_v: f64,
    /// Largest power into the actuators \[W\].
    pub peak_power_w: f64,
    /// Lowest and highest voltage on the first actuator patch \[V\].
    pub actuator_voltage_range_v: [f64; 2],
    /// Lowest and highest voltage on the exciter patch \[V\].
    pub exciter_voltage_range_v: [f64; 2],
    /// Whether every sample kept every driven patch inside its rated window.
    pub within_window: bool,
    /// Samples in which the window clamped an actuator command.
    pub clamped_samples: u64,
    /// All metrics.
    pub metrics: TestMetrics,
    /// Against no control in the same test.
    pub reduction: Option<Comparison>,
    /// The test's settings.
    pub kind: TestKind,
}

/// A target of the study.
#[derive(Debug, Clone, Serialize)]
pub struct Check {
    /// What is checked.
    pub name: String,
    /// The target, in words.
    pub target: String,
    /// The value reached.
    pub value: Option<f64>,
    /// Whether it is met.
    pub passed: bool,
    /// The numbers behind it.
    pub detail: String,
}

/// Control authority at f₁: how much of the exciter's response the actuators can cancel
/// with the rated window.
#[derive(Debug, Clone, Serialize)]
pub struct Authority {
    /// |laser per actuator volt| at f₁ for each actuator [m/V].
    pub actuator_gain_m_per_v: Vec<f64>,
    /// |laser per exciter volt| at f₁ [m/V].
    pub exciter_gain_m_per_v: f64,
    /// Largest symmetric actuator deviation the window allows about the bias \[V\].
    pub actuator_amplitude_v: f64,
    /// Exciter deviation amplitude of the sine test \[V\].
    pub exciter_amplitude_v: f64,
    /// Σ|G_a|·V_a / (|G_e|·V_e): above 1 the actuators can cancel the sine disturbance.
    pub ratio: f64,
}

/// Wall-clock time per stage \[s\].
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Timing {
    /// Model, modes, reduced model.
    pub model_s: f64,
    /// Calibration, identification and initial PID.
    pub identification_s: f64,
    /// The GA.
    pub tuning_s: f64,
    /// The test matrix.
    pub tests_s: f64,
    /// The full-model confirmation.
    pub confirmation_s: f64,
    /// Everything.
    pub total_s: f64,
}

/// One run of the test matrix (not in the summary).
#[derive(Debug, Clone)]
pub struct Run {
    /// Index of the test.
    pub test_index: usize,
    /// The controller.
    pub controller: ControllerId,
    /// The time series.
    pub record: TestRecord,
    /// FFT and PSD of the analysed segment.
    pub spectra: Spectra,
}

/// A mode shape on the node grids of the panels.
#[derive(Debug, Clone)]
pub struct ModeShape {
    /// Mode number (1 = lowest).
    pub mode: usize,
    /// Frequency \[Hz\].
    pub frequency_hz: f64,
    /// One grid per panel.
    pub panels: Vec<PanelGrid>,
}

/// Nodal values on one panel.
#[derive(Debug, Clone)]
pub struct PanelGrid {
    /// Panel name.
    pub name: String,
    /// Length along x \[m\].
    pub length_m: f64,
    /// Width along y \[m\].
    pub width_m: f64,
    /// Nodes along x.
    pub nx: usize,
    /// Nodes along y.
    pub ny: usize,
    /// Displacement along the panel normal at node (i, j), `[j * nx + i]` (mass-normalised).
    pub values: Vec<f64>,
}

/// A patch's outline.
#[derive(Debug, Clone)]
pub struct PatchOutline {
    /// Patch name.
    pub name: String,
    /// What the patch is used for.
    pub role: quell_fem::piezo::Role,
    /// Panel index.
    pub panel: usize,
    /// Active-area corners in panel coordinates \[m\].
    pub polygon_m: Vec<[f64; 2]>,
}

#[cfg(test)]
mod tests {
    use super::ControllerId;

    #[test]
    fn the_studys_own_controller_names_are_the_ones_the_scenario_reserves() {
        // quell-scenario refuses an extra law named like a run every study makes
        // (`ControlLaw::RESERVED`); the names here must be exactly those, or an extra law could
        // take the name of one of them in summary.json.
        let own = [
            ControllerId::None,
            ControllerId::InitialPid,
            ControllerId::TunedPid,
        ];
        let names: Vec<&str> = own.iter().map(ControllerId::name).collect();
        assert_eq!(names, quell_scenario::ControlLaw::RESERVED);
        assert_eq!(ControllerId::Extra("ppf_1".into()).to_string(), "ppf_1");
        assert_eq!(serde_json::to_value(ControllerId::TunedPid).unwrap(), "tuned_pid");
    }
}
