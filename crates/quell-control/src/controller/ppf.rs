//! Positive position feedback (Goh & Caughey): the position deviation y − r passes the
//! second-order filter F(s) = g·ω_f²/(s² + 2ζ_f ω_f s + ω_f²) and is fed back positively,
//! u = +F·(y − r). Discretised by Tustin prewarped at ω_f, so the discrete filter matches the
//! continuous one exactly at ω_f; output saturation as for every controller.

use super::biquad::{Biquad, prewarped_k};
use super::filter_law::{FilterConfig, FilterLaw};
use super::output::OutputLimits;
use super::{check_below_nyquist, check_finite, check_positive};
use crate::error::Result;
use crate::lti::TransferFunction;

/// Plain configuration of a [`Ppf`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PpfConfig {
    /// Filter DC gain g (for ω_n²-normalised plants g < 1 keeps the loop stable).
    pub gain: f64,
    /// Filter frequency ω_f [rad/s], usually tuned near the targeted mode; ω_f·T < π.
    pub frequency_rad_s: f64,
    /// Filter damping ratio ζ_f (> 0), typically 0.1–0.5.
    pub damping_ratio: f64,
    /// Sample time T \[s\].
    pub sample_time_s: f64,
    /// Output saturation.
    pub limits: OutputLimits,
}

impl PpfConfig {
    /// The continuous filter g·ω_f²/(s² + 2ζ_f ω_f s + ω_f²).
    pub fn continuous_tf(&self) -> Result<TransferFunction> {
        let w = self.frequency_rad_s;
        TransferFunction::continuous(
            vec![self.gain * w * w],
            vec![1.0, 2.0 * self.damping_ratio * w, w * w],
        )
    }

    fn validate(&self) -> Result<()> {
        check_finite("PPF gain g", self.gain)?;
        check_positive("PPF damping ratio ζ_f", self.damping_ratio)?;
        check_positive("sample time [s]", self.sample_time_s)?;
        check_below_nyquist(
            "PPF frequency ω_f [rad/s]",
            self.frequency_rad_s,
            self.sample_time_s,
        )
    }
}

/// Discrete positive-position-feedback controller.
pub type Ppf = FilterLaw<PpfConfig>;

impl FilterConfig for PpfConfig {
    const ORDER: usize = 2;
    fn sample_time_s(&self) -> f64 {
        self.sample_time_s
    }
    fn limits(&self) -> OutputLimits {
        self.limits
    }
}

impl Ppf {
    /// A controller in its reset state.
    pub fn new(config: &PpfConfig) -> Result<Self> {
        config.validate()?;
        let w = config.frequency_rad_s;
        let k = prewarped_k(w, config.sample_time_s);
        let (num, den) = Biquad::tustin(
            [0.0, 0.0, config.gain * w * w],
            [1.0, 2.0 * config.damping_ratio * w, w * w],
            k,
        );
        Self::with_filter(config, Biquad::new(num, den))
    }
}
