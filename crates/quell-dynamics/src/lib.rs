//! Solvers for constrained mechanical systems: Newton with line search, static equilibrium with
//! load stepping, the implicit index-3 DAE integrator, modal analysis and linearisation to a
//! reduced state-space model. Knows nothing of ANCF, piezo layers or control.

mod dense_lu;
pub mod error;
mod forward;
pub mod integrator;
pub mod linsolve;
pub mod modal;
pub mod modal_damping;
pub mod newton;
pub mod rayleigh;
pub mod reduce;
mod saddle;
pub mod sparse;
pub mod statics;
pub mod system;

pub use error::{DynamicsError, Result};
pub use integrator::{DynamicState, GeneralizedAlpha, IntegratorConfig, StepReport};
pub use modal::{ModalConfig, ModalResult, Mode, modal_analysis};
pub use modal_damping::{ModalDamped, ModalDampingTerm, ModalRatios};
pub use newton::{LineSearchConfig, LineSearchKind, NewtonConfig, NewtonProblem, NewtonReport, NewtonSolver};
pub use rayleigh::{RayleighCoefficients, RayleighDamped};
pub use reduce::{ReductionConfig, ReductionInput, StateSpaceModel, linearize, reduce};
pub use sparse::SparseMatrix;
pub use statics::{StaticConfig, StaticSolution, solve_static};
pub use system::{Coordinates, LowRankDamping, MatrixWeights, MechanicalSystem, StaticSystem};
