//! Why the study job failed: invalid settings (naming their key) and failures of the model,
//! the plants, the rig or the tuner, each marked as the user's input or the numerics.

use quell_dynamics::DynamicsError;

use crate::build::BuildError;
use crate::fe_plant::FePlantError;
use crate::reduced::ReducedError;
use quell_rig::plant::ConfigError;
use quell_rig::rig::RigError;

/// A failure of [`super::run_study`].
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The scenario's model could not be built (patch footprints, joints).
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A study setting is invalid; names its key and value.
    #[error("invalid setting {0}")]
    Setting(#[from] ConfigError),
    /// The scenario lacks what the rig needs (actuators, one exciter).
    #[error("scenario \"{scenario}\": {reason}")]
    Incomplete {
        /// Scenario name.
        scenario: String,
        /// What is missing.
        reason: String,
    },
    /// The modal analysis of the scenario's model failed.
    #[error("modal analysis: {0}")]
    Modes(#[from] DynamicsError),
    /// The reduced model could not be built.
    #[error(transparent)]
    Reduced(#[from] ReducedError),
    /// A plant could not be built.
    #[error(transparent)]
    Plant(#[from] FePlantError),
    /// A rig run, the identification or the tuning failed.
    #[error(transparent)]
    Rig(#[from] RigError),
}

impl JobError {
    /// Whether the user's input is to blame (exit code 2), rather than the numerics (3).
    pub fn is_input(&self) -> bool {
        match self {
            Self::Build(_) | Self::Setting(_) | Self::Incomplete { .. } => true,
            Self::Rig(e) => e.config_key().is_some(),
            Self::Plant(FePlantError::UnknownProbe { .. } | FePlantError::ExciterCount { .. }) => true,
            Self::Reduced(ReducedError::InvalidConfig { .. } | ReducedError::UnknownChannel { .. }) => true,
            _ => false,
        }
    }

    /// [`error_message`] of this error: what the CLI prints and the Python layer raises.
    pub fn message(&self) -> String {
        error_message(self)
    }

    /// The key of a rejected setting, if this is one.
    pub fn config_key(&self) -> Option<&str> {
        match self {
            Self::Setting(e) => Some(&e.key),
            Self::Rig(e) => e.config_key(),
            _ => None,
        }
    }
}

/// The error and its causes joined by ": ", leaving out a cause whose text the message already
/// holds (`JobError::Setting` shows its source in its own text).
pub fn error_message(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        let part = cause.to_string();
        if !text.contains(&part) {
            text = format!("{text}: {part}");
        }
        source = cause.source();
    }
    text
}
