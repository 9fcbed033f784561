//! The study layer: the versioned scenario schema and its validation, building the
//! finite-element model from a scenario, the analyses a study runs on it (statics, modes), and
//! (later) the rig, the test protocol and tuning. Composes the FE, dynamics, identification and
//! control crates; knows nothing of the CLI or plotting.

pub mod analysis;
pub mod build;
pub mod fe_plant;
pub mod job;
pub mod placement;
pub mod plant;
pub mod protocol;
pub mod reduced;
pub mod rig;
pub mod scenario;
pub mod simulate;
pub mod tuning;
