//! The discrete controllers that are one fixed filter on the deviation y − r followed by the
//! output stage: [`FilterLaw`], with the filter's config (PPF, velocity feedback) as its type
//! parameter. The laws differ only in how the config designs the filter.

use super::Controller;
use super::biquad::Biquad;
use super::output::{OutputLimits, OutputStage, Saturation};
use crate::error::Result;
use crate::lti::TransferFunction;

/// What a filter law's config gives the law.
pub trait FilterConfig: Copy + Send {
    /// Order of the designed filter (1 or 2): the coefficients its transfer function keeps.
    const ORDER: usize;
    /// Sample time T \[s\].
    fn sample_time_s(&self) -> f64;
    /// Output saturation.
    fn limits(&self) -> OutputLimits;
}

/// A filter on the deviation y − r, u = F(z)·(y − r), followed by the output stage.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterLaw<C> {
    config: C,
    filter: Biquad,
    stage: OutputStage,
}

impl<C: FilterConfig> FilterLaw<C> {
    /// The law of `config` with its designed `filter`, in the reset state.
    pub(super) fn with_filter(config: &C, filter: Biquad) -> Result<Self> {
        Ok(Self {
            config: *config,
            filter,
            stage: OutputStage::new(config.limits(), None, config.sample_time_s())?,
        })
    }

    /// The discrete filter (without the output stage).
    pub fn discrete_tf(&self) -> Result<TransferFunction> {
        let (num, den) = self.filter.coefficients();
        let n = C::ORDER + 1;
        TransferFunction::discrete(num[..n].to_vec(), den[..n].to_vec(), self.config.sample_time_s())
    }
}

impl<C: FilterConfig> Controller for FilterLaw<C> {
    fn sample_time_s(&self) -> f64 {
        self.config.sample_time_s()
    }

    fn reset(&mut self) {
        self.filter.reset();
        self.stage.reset();
    }

    fn update(&mut self, setpoint: f64, measurement: f64) -> f64 {
        let u = self.filter.step(measurement - setpoint);
        self.stage.apply(u)
    }

    fn saturation(&self) -> Saturation {
        self.stage.state()
    }

    fn last_output(&self) -> f64 {
        self.stage.last()
    }
}
