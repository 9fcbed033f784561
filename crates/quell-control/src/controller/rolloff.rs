//! The optional roll-off in series with the PID: a second-order low-pass on the error,
//! R(s) = ω_r²/(s² + 2ζ_r·ω_r·s + ω_r²), discretised by Tustin prewarped at ω_r (so the
//! discrete filter's response equals R(jω_r) exactly there), unit static gain.
//!
//! Why a controller wants it. Above ω_r the filter turns the PID's phase by up to −180°; a
//! plant mode whose modal sign is opposite to the mode the PID damps sees −C(jω), and
//! with C ≈ K_d·jω it loses damping, while with the filter's lag it sees a phase near +90°
//! and gains damping. The filter also lowers the loop gain on the higher modes by
//! (ω_r/ω)². It acts on the error, ahead of the PID, so the PID's limits and anti-windup
//! see the controller's actual output.

use super::biquad::{Biquad, prewarped_k};
use super::{check_below_nyquist, check_positive};
use crate::error::Result;
use crate::lti::{Domain, TransferFunction};

/// A second-order low-pass roll-off (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rolloff {
    /// Corner ω_r [rad/s], 0 < ω_r·T < π.
    pub frequency_rad_s: f64,
    /// Damping ratio ζ_r \[1\], > 0 (1/√2: Butterworth).
    pub damping_ratio: f64,
}

impl Rolloff {
    /// Checks ω_r > 0 below the Nyquist frequency π/T and ζ_r > 0.
    pub fn validate(&self, sample_time_s: f64) -> Result<()> {
        check_positive("roll-off frequency [rad/s]", self.frequency_rad_s)?;
        check_positive("roll-off damping ratio", self.damping_ratio)?;
        check_below_nyquist("roll-off frequency [rad/s]", self.frequency_rad_s, sample_time_s)
    }

    /// The continuous R(s).
    pub fn continuous_tf(&self) -> Result<TransferFunction> {
        let (w, z) = (self.frequency_rad_s, self.damping_ratio);
        TransferFunction::new(vec![w * w], vec![1.0, 2.0 * z * w, w * w], Domain::Continuous)
    }

    /// The section's Tustin coefficients (num, den) in z, highest power first.
    fn coefficients(&self, sample_time_s: f64) -> ([f64; 3], [f64; 3]) {
        let (w, z) = (self.frequency_rad_s, self.damping_ratio);
        let k = prewarped_k(w, sample_time_s);
        Biquad::tustin([0.0, 0.0, w * w], [1.0, 2.0 * z * w, w * w], k)
    }

    /// The recursion at sample time T \[s\].
    pub(crate) fn biquad(&self, sample_time_s: f64) -> Biquad {
        let (num, den) = self.coefficients(sample_time_s);
        Biquad::new(num, den)
    }

    /// The discrete R(z) at sample time T \[s\].
    pub fn discrete_tf(&self, sample_time_s: f64) -> Result<TransferFunction> {
        let (num, den) = self.biquad(sample_time_s).coefficients();
        TransferFunction::new(num.to_vec(), den.to_vec(), Domain::discrete(sample_time_s)?)
    }
}
