//! The GA's search box for (K_p, K_i, K_d) and its encoding in genes z ∈ [0, 1]³: by default
//! logarithmic, z = (log g − log min)/(log max − log min), because the paper's box
//! [0.001, 10] spans four decades and a linear encoding would leave the lowest three with
//! 0.1 % of the volume.

use quell_control::controller::PidGains;
use serde::{Deserialize, Serialize};

use crate::plant::ConfigError;

/// Gene encoding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchScale {
    /// Uniform in log₁₀ of the gain (default; needs min > 0).
    #[default]
    Log,
    /// Uniform in the gain.
    Linear,
}

/// Closed intervals (min, max) of the three gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GainBounds {
    /// K_p range [V/mm] (default (0.001, 10), the paper's).
    pub kp: (f64, f64),
    /// K_i range [V/(mm·s)] (default (0.001, 10)).
    pub ki: (f64, f64),
    /// K_d range [V·s/mm] (default (0.001, 10)).
    pub kd: (f64, f64),
}

impl Default for GainBounds {
    fn default() -> Self {
        Self {
            kp: (0.001, 10.0),
            ki: (0.001, 10.0),
            kd: (0.001, 10.0),
        }
    }
}

impl GainBounds {
    fn ranges(&self) -> [(f64, f64); 3] {
        [self.kp, self.ki, self.kd]
    }

    /// Checks min < max, both finite (and min > 0 for the log scale); keys
    /// `tuning.bounds.kp` / `.ki` / `.kd`.
    pub fn validate(&self, scale: SearchScale) -> Result<(), ConfigError> {
        for (name, (lo, hi)) in ["kp", "ki", "kd"].into_iter().zip(self.ranges()) {
            let key = format!("tuning.bounds.{name}");
            let value = format!("[{lo}, {hi}]");
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(ConfigError::new(key, value, "needs finite min < max"));
            }
            if scale == SearchScale::Log && lo <= 0.0 {
                return Err(ConfigError::new(key, value, "the log search scale needs min > 0"));
            }
        }
        Ok(())
    }

    /// Whether every gain lies in its interval.
    pub fn contains(&self, gains: &PidGains) -> bool {
        self.ranges()
            .iter()
            .zip(gains.to_array())
            .all(|(&(lo, hi), g)| g >= lo && g <= hi)
    }

    /// The gains clamped into the box.
    pub fn clamp(&self, gains: &PidGains) -> PidGains {
        let (r, g) = (self.ranges(), gains.to_array());
        PidGains::from_array(std::array::from_fn(|i| g[i].clamp(r[i].0, r[i].1)))
    }

    /// Genes → gains.
    pub(crate) fn decode(&self, scale: SearchScale, genes: &[f64; 3]) -> PidGains {
        let r = self.ranges();
        PidGains::from_array(std::array::from_fn(|i| {
            let (lo, hi) = r[i];
            let z = genes[i].clamp(0.0, 1.0);
            match scale {
                SearchScale::Log => 10f64
                    .powf(lo.log10() + z * (hi.log10() - lo.log10()))
                    .clamp(lo, hi),
                SearchScale::Linear => lo + z * (hi - lo),
            }
        }))
    }

    /// Gains → genes (clamped into [0, 1]).
    pub(crate) fn encode(&self, scale: SearchScale, gains: &PidGains) -> [f64; 3] {
        let (r, gains) = (self.ranges(), gains.to_array());
        std::array::from_fn(|i| {
            let (lo, hi) = r[i];
            let g = gains[i].clamp(lo, hi);
            let z = match scale {
                SearchScale::Log => (g.log10() - lo.log10()) / (hi.log10() - lo.log10()),
                SearchScale::Linear => (g - lo) / (hi - lo),
            };
            z.clamp(0.0, 1.0)
        })
    }
}
