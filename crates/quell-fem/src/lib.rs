//! The ANCF thin-plate finite-element core: the 48-coordinate Kirchhoff plate element (bicubic
//! Hermite shape functions, Green membrane strain, curvature with the unit normal), laminated
//! sections, meshing of rectangular panels, supports, loads and probes, and the immutable
//! [`Model`] that implements the solver contracts of `quell-dynamics`.
//! Knows nothing of control, identification, optimisation or files.

// Element kernels index small fixed-size arrays by several loop variables at once (i, j, c, k);
// index loops state that structure more plainly than zipped iterators.
#![allow(clippy::needless_range_loop)]

pub mod batch;
pub mod element;
pub mod error;
pub mod kernel;
pub mod laminate;
pub mod loads;
pub mod mesh;
pub mod model;
pub mod piezo;
pub mod quadrature;
pub mod shape;
pub mod spec;
pub mod time_function;

pub use error::FemError;
pub use model::Model;
