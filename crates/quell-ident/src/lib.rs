//! `quell-ident`: system identification from measured or simulated free-decay records,
//! independent of the FE model and the controllers.
//!
//! - [`two_point_decrement`]: the paper's two-peak logarithmic decrement, Eqs. (69)–(74).
//! - [`identify_free_decay`]: detrending, spectral frequency estimate, peak detection with a
//!   local least-squares measurement of each peak, the all-peaks fit of ln(amplitude) against
//!   time with a standard error on ζ, and the period from the peak spacing.
//! - [`identify_modes`]: several modes (fᵢ, ζᵢ, amplitudeᵢ) by the matrix pencil method.
//! - [`SecondOrder`]: ωₙ²/(s² + 2ζωₙs + ωₙ²) as coefficient vectors, Eq. (67).
//! - [`record`]: measurement files (CSV, LabVIEW LVM, TDMS) parsed from bytes.

mod error;
mod free_decay;
mod local_fit;
mod modal;
pub mod record;
mod second_order;
mod two_point;

pub use error::{ErrorKind, IdentError};
pub use free_decay::{DecayPeak, FreeDecay, FreeDecayConfig, Polarity, identify_free_decay};
pub use modal::{DampedMode, PencilConfig, identify_modes};
pub use second_order::SecondOrder;
pub use two_point::{TwoPoint, two_point_decrement};
