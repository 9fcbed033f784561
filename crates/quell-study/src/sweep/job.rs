//! One case of a sweep run as a job, reduced to its figures of merit (named scalars in a
//! fixed order, derived from the base scenario so that every case and every shard has the
//! same columns): `modal` the natural frequencies, `static` the probe displacements at full
//! load, `simulate` each probe's peak and final transverse displacement over the scenario's
//! `[simulation]`, `run` the main study's identified mode, tuned gains and settling times.

use quell_scenario::{InitialCondition as ScenarioInitial, Scenario};

use crate::analysis::{solve_modes, solve_statics};
use crate::build::build_model;
use crate::job::{ControllerId, JobConfig, run_study};
use crate::simulate::{InitialCondition, SimulationSettings, simulate};

/// The job each case runs.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepJob {
    /// Natural frequencies of the `modes` lowest modes about the reference configuration.
    Modal {
        /// Number of modes.
        modes: usize,
    },
    /// Nonlinear statics under the scenario's loads (`analysis.load_steps` steps).
    Static,
    /// Time simulation as the scenario's `[simulation]` table says.
    Simulate,
    /// The whole study (`quell run`), with these overrides.
    Run(JobConfig),
}

/// A case that ran but failed: the message, and whether the input is to blame.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFailure {
    /// What failed, as the solver or the study says.
    pub message: String,
    /// True when the case's values make an invalid model (exit 2), false for a numerical
    /// failure (exit 3).
    pub input: bool,
}

impl CaseFailure {
    fn numerical(e: impl std::fmt::Display) -> Self {
        Self {
            message: e.to_string(),
            input: false,
        }
    }
    fn input(e: impl std::fmt::Display) -> Self {
        Self {
            message: e.to_string(),
            input: true,
        }
    }
}

/// The figures of merit of `job` on `scenario` (a case has the base scenario's probes), in
/// the order [`run_case`] returns them.
pub fn figure_names(job: &SweepJob, scenario: &Scenario) -> Vec<String> {
    let probes = || scenario.probes.iter().map(|p| p.name.as_str());
    match job {
        SweepJob::Modal { modes } => (1..=*modes).map(|k| format!("f{k}_hz")).collect(),
        SweepJob::Static => probes()
            .flat_map(|p| ["ux", "uy", "uz"].map(|c| format!("{p}.{c}_m")))
            .collect(),
        SweepJob::Simulate => probes()
            .flat_map(|p| [format!("{p}.peak_abs_uz_m"), format!("{p}.final_uz_m")])
            .collect(),
        SweepJob::Run(_) => [
            "f1_hz",
            "identified_zeta",
            "identified_frequency_hz",
            "tuned_kp",
            "tuned_ki",
            "tuned_kd",
            "free.none.settling_time_s",
            "free.tuned_pid.settling_time_s",
            "checks_failed",
        ]
        .map(str::to_owned)
        .to_vec(),
    }
}

/// Runs one case (its scenario, with the case's values set) and returns its figures in the
/// order of [`figure_names`]; `None` where a figure does not exist for the case (a mode the
/// model lacks, a decay that does not settle).
pub fn run_case(job: &SweepJob, scenario: &Scenario) -> Result<Vec<Option<f64>>, CaseFailure> {
    let built = || build_model(scenario).map_err(CaseFailure::input);
    match job {
        SweepJob::Run(config) => run_figures(scenario, config),
        SweepJob::Modal { modes } => {
            let model = built()?.model;
            let found = solve_modes(&model, &model.reference_coordinates(), *modes, 0.0)
                .map_err(CaseFailure::numerical)?;
            Ok((0..*modes)
                .map(|k| found.get(k).map(|m| m.frequency_hz))
                .collect())
        }
        SweepJob::Static => {
            let model = built()?.model;
            let result =
                solve_statics(&model, scenario.analysis.load_steps).map_err(CaseFailure::numerical)?;
            let last = result.steps.last().expect("at least one load step");
            Ok(last
                .probes
                .iter()
                .flat_map(|p| p.displacement_m.map(Some))
                .collect())
        }
        SweepJob::Simulate => {
            let settings = settings(scenario)?;
            let built = built()?;
            let history =
                simulate(&built.model, &built.patches, &settings, &|_| {}).map_err(CaseFailure::numerical)?;
            Ok(history
                .probe_displacement_m
                .iter()
                .flat_map(|series| {
                    let peak = series.iter().map(|u| u[2].abs()).fold(0.0, f64::max);
                    [Some(peak), series.last().map(|u| u[2])]
                })
                .collect())
        }
    }
}

/// The simulation settings of the scenario's `[simulation]` table.
fn settings(scenario: &Scenario) -> Result<SimulationSettings, CaseFailure> {
    let s = scenario.simulation.as_ref().ok_or_else(|| {
        CaseFailure::input(
            "--job simulate needs a [simulation] table in the scenario (simulation.duration_s)",
        )
    })?;
    Ok(SimulationSettings {
        duration_s: s.duration_s,
        dt_s: s.dt_s,
        rho_inf: s.rho_inf,
        substeps: s.substeps,
        initial: match s.initial {
            ScenarioInitial::Rest => InitialCondition::Rest,
            ScenarioInitial::Release => InitialCondition::Release {
                load_steps: scenario.analysis.load_steps,
            },
            ScenarioInitial::Mode { mode, velocity_m_s } => InitialCondition::Mode {
                mode,
                peak_velocity_m_s: velocity_m_s,
            },
        },
    })
}

fn run_figures(scenario: &Scenario, config: &JobConfig) -> Result<Vec<Option<f64>>, CaseFailure> {
    let result = run_study(scenario, config, &|_| {}).map_err(|e| CaseFailure {
        input: e.is_input(),
        message: e.to_string(),
    })?;
    let settling = |controller: ControllerId| {
        result
            .tests
            .iter()
            .find(|t| t.test == "free" && t.controller == controller)
            .and_then(|t| t.settling_time_s)
    };
    let gains = result.tuning.ga.gains;
    Ok(vec![
        result.modes_hz.first().copied(),
        Some(result.identified.damping_ratio),
        Some(result.identified.frequency_hz),
        Some(gains.kp),
        Some(gains.ki),
        Some(gains.kd),
        settling(ControllerId::None),
        settling(ControllerId::TunedPid),
        Some(result.checks.iter().filter(|c| !c.passed).count() as f64),
    ])
}
