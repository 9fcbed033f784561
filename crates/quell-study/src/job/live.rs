//! The study's rig of a scenario without the rest of the study, for callers that drive the
//! rig themselves (the live device, the plant export): the reduced plant on the rig with the
//! resolved settings and the protocol's tests, built exactly as [`super::run_study`] builds
//! them (laser feedback; no calibration, identification or tuning), and the full nonlinear
//! model on the same rig, as the study's confirmation builds it.

use quell_rig::plant::StateSpacePlant;
use quell_rig::protocol::TestKind;
use quell_rig::rig::Rig;
use quell_scenario::Scenario;

use super::confirm::full_plant;
use super::plants::RigModel;
use super::{JobConfig, JobError};
use crate::fe_plant::FullFePlant;
use crate::reduced::ReducedModel;
use quell_scenario::PlantSettings;

/// The rig of a scenario as the study drives it.
#[derive(Debug, Clone)]
pub struct StudyRig {
    /// The reduced plant on the rig with the resolved rig settings (laser feedback).
    pub rig: Rig<StateSpacePlant>,
    /// The protocol's tests with their model-dependent defaults, in scenario order.
    pub tests: Vec<TestKind>,
    model: RigModel,
    laser_probe: String,
    plant: PlantSettings,
}

impl StudyRig {
    /// The reduced model behind the plant (its channels and continuous matrices).
    pub fn reduced(&self) -> &ReducedModel {
        &self.model.reduced
    }

    /// The full nonlinear model at rest in its biased equilibrium on the same rig (the
    /// `[plant]` settings' substep and ρ∞, the study's Newton tolerances), as the study's
    /// confirmation of the tuned PID drives it.
    pub fn full_rig(&self) -> Result<Rig<FullFePlant<'_>>, JobError> {
        let config = self.rig.config();
        let plant = full_plant(&self.model, config, &self.laser_probe, &self.plant)?;
        Ok(Rig::new(plant, config.clone())?)
    }
}

/// The study's rig of `scenario` (see the module documentation).
pub fn study_rig(scenario: &Scenario) -> Result<StudyRig, JobError> {
    let setup = super::setup(scenario, &JobConfig::default())?;
    Ok(StudyRig {
        rig: setup.rig,
        tests: setup.settings.tests,
        model: setup.model,
        laser_probe: scenario.study.rig.laser_probe.clone(),
        plant: scenario.study.plant,
    })
}
