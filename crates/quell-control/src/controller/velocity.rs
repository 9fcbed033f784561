//! Direct velocity feedback: u = −g·v̂ with v̂ the filtered derivative ω_c·s/(s + ω_c) of the
//! position deviation y − r, discretised by Tustin prewarped at the cut-off ω_c.

use super::biquad::{Biquad, prewarped_k};
use super::filter_law::{FilterConfig, FilterLaw};
use super::output::OutputLimits;
use super::{check_below_nyquist, check_finite, check_positive};
use crate::error::Result;
use crate::lti::TransferFunction;

/// Plain configuration of a [`VelocityFeedback`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityFeedbackConfig {
    /// Velocity gain g [unit·s per measurement unit].
    pub gain: f64,
    /// Differentiator cut-off ω_c [rad/s], well above the controlled modes; ω_c·T < π.
    pub cutoff_rad_s: f64,
    /// Sample time T \[s\].
    pub sample_time_s: f64,
    /// Output saturation.
    pub limits: OutputLimits,
}

impl VelocityFeedbackConfig {
    /// The continuous law −g·ω_c·s/(s + ω_c).
    pub fn continuous_tf(&self) -> Result<TransferFunction> {
        let w = self.cutoff_rad_s;
        TransferFunction::continuous(vec![-self.gain * w, 0.0], vec![1.0, w])
    }

    fn validate(&self) -> Result<()> {
        check_finite("velocity gain g", self.gain)?;
        check_positive("sample time [s]", self.sample_time_s)?;
        check_below_nyquist(
            "differentiator cut-off ω_c [rad/s]",
            self.cutoff_rad_s,
            self.sample_time_s,
        )
    }
}

/// Discrete direct-velocity-feedback controller.
pub type VelocityFeedback = FilterLaw<VelocityFeedbackConfig>;

impl FilterConfig for VelocityFeedbackConfig {
    const ORDER: usize = 1;
    fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }
    fn limits(&self) -> OutputLimits {
        self.limits
    }
}

impl VelocityFeedback {
    /// A controller in its reset state.
    pub fn new(config: &VelocityFeedbackConfig) -> Result<Self> {
        config.validate()?;
        let w = config.cutoff_rad_s;
        let k = prewarped_k(w, config.sample_time_s);
        // −g·ω_c·s/(s + ω_c) with s = K(z − 1)/(z + 1): −g·ω_c·K(z − 1)/((K + ω_c)z + ω_c − K).
        let b = -config.gain * w * k;
        Self::with_filter(config, Biquad::new([b, -b, 0.0], [k + w, w - k, 0.0]))
    }
}
