//! The study layer: building the finite-element model from a validated scenario
//! (`quell-scenario`), the analyses a study runs on it (statics, modes), time simulation,
//! patch placement, the reduced state-space model, the FE plants that implement the rig's
//! plant contract (`quell-rig`), the main job and the study report's assembly. Composes the FE,
//! dynamics, identification, control and rig crates; knows nothing of the CLI.

pub mod analysis;
pub mod bench;
pub mod build;
pub mod calibrate;
pub mod documents;
pub mod fe_plant;
pub mod job;
pub mod placement;
pub mod reduced;
pub mod report;
pub mod simulate;
pub mod sweep;
pub mod tune_inputs;
