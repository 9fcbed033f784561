//! The piezo driver, a Smart Material AMD2012-CE2/3: a voltage amplifier of gain G riding on a
//! bias, with an output window and a power limit, driving the capacitive load of a patch.
//!
//! - Output V = V_bias + G·u for a DAQ command u, clamped to [V_min, V_max] (every clamped
//!   sample is counted; a patch is never driven outside its window). Defaults: G = 200 V/V,
//!   V_bias = +500 V, window −500 … +1500 V, so the control rides on the bias as 500 ± 1000 V
//!   (erratum 6) and ±5 V from the DAQ spans the window.
//! - Power limit P (4 W): charging the patch capacitance C_p takes the power
//!   p = C_p·V·dV/dt = d(½C_pV²)/dt, so |dV/dt| ≤ P/(C_p·|V|). In the variable s = V·|V|
//!   (monotone in V) this is exactly |ds/dt| ≤ 2P/C_p, so per sample the output moves towards
//!   the clamped command by at most |Δs| ≤ 2PT/C_p, crossing zero if needed; the reported
//!   power is C_p·|Δs|/(2T) ≤ P. A real driver slews continuously inside the sample; here the
//!   slewed value is held over the sample (the plant is stepped with held inputs).
//! - The plant sees the deviation V − V_bias: the static bias deflection is settled before a
//!   test, and the amplifier starts each test at the bias.

use serde::{Deserialize, Serialize};

use crate::plant::ConfigError;

/// Amplifier settings (one amplifier channel per patch).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AmplifierConfig {
    /// Voltage gain G [V/V] (default 200).
    pub gain_v_per_v: f64,
    /// Bias V_bias \[V\] (default +500).
    pub bias_v: f64,
    /// Lowest output V_min \[V\] (default −500, the MFC P1 and driver limit).
    pub min_output_v: f64,
    /// Highest output V_max \[V\] (default +1500).
    pub max_output_v: f64,
    /// Output power limit P \[W\] (default 4; infinity for none).
    pub power_limit_w: f64,
    /// Capacitance of the driven patch C_p \[F\] (default 4.7e-9, an M-5628-P1).
    pub load_capacitance_f: f64,
}

impl Default for AmplifierConfig {
    fn default() -> Self {
        Self {
            gain_v_per_v: 200.0,
            bias_v: 500.0,
            min_output_v: -500.0,
            max_output_v: 1500.0,
            power_limit_w: 4.0,
            load_capacitance_f: 4.7e-9,
        }
    }
}

impl AmplifierConfig {
    /// The largest deviations below and above the bias the window allows \[V\]: (−1000, +1000)
    /// by default.
    pub fn deviation_window_v(&self) -> (f64, f64) {
        (self.min_output_v - self.bias_v, self.max_output_v - self.bias_v)
    }

    /// Checks every setting by the amplifier's rules; the error names the key under `prefix`
    /// (`rig.amplifier`, `rig.exciter.amplifier`).
    pub fn validate(&self, prefix: &str) -> Result<(), ConfigError> {
        let key = |k: &str| format!("{prefix}.{k}");
        let g = ConfigError::finite(&key("gain_v_per_v"), self.gain_v_per_v)?;
        if g == 0.0 {
            return Err(ConfigError::new(key("gain_v_per_v"), g, "must not be zero"));
        }
        ConfigError::finite(&key("min_output_v"), self.min_output_v)?;
        if !(self.max_output_v.is_finite() && self.max_output_v > self.min_output_v) {
            return Err(ConfigError::new(
                key("max_output_v"),
                self.max_output_v,
                "must be finite and above min_output_v",
            ));
        }
        if !(self.bias_v >= self.min_output_v && self.bias_v <= self.max_output_v) {
            return Err(ConfigError::new(
                key("bias_v"),
                self.bias_v,
                "must lie inside the output window",
            ));
        }
        if self.power_limit_w.is_nan() || self.power_limit_w <= 0.0 {
            return Err(ConfigError::new(
                key("power_limit_w"),
                self.power_limit_w,
                "must be > 0",
            ));
        }
        ConfigError::positive(&key("load_capacitance_f"), self.load_capacitance_f)?;
        Ok(())
    }
}

/// One amplifier sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Drive {
    /// The deviation: the output (the voltage at the patch) minus the bias \[V\], what the
    /// plant sees.
    pub deviation_v: f64,
    /// Power into the patch capacitance over the sample [W].
    pub power_w: f64,
    /// Whether the command was clamped to the window.
    pub clamped: bool,
}

/// An amplifier channel with its output state.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Amplifier {
    config: AmplifierConfig,
    /// s = V·|V| of the output [V²].
    signed_square: f64,
    /// Largest |Δs| per sample, 2PT/C_p [V²].
    budget: f64,
    power_per_signed_square: f64,
}

impl Amplifier {
    pub(crate) fn new(config: AmplifierConfig, sample_time_s: f64) -> Self {
        let c = config.load_capacitance_f;
        Self {
            config,
            signed_square: signed_square(config.bias_v),
            budget: 2.0 * config.power_limit_w * sample_time_s / c,
            power_per_signed_square: c / (2.0 * sample_time_s),
        }
    }

    pub(crate) fn reset(&mut self) {
        self.signed_square = signed_square(self.config.bias_v);
    }

    /// Drives the DAQ command `command_v` [V at the DAQ output] for one sample.
    pub(crate) fn drive(&mut self, command_v: f64) -> Drive {
        let c = &self.config;
        let wanted = c.bias_v + c.gain_v_per_v * command_v;
        let target = wanted.clamp(c.min_output_v, c.max_output_v);
        let change = (signed_square(target) - self.signed_square).clamp(-self.budget, self.budget);
        self.signed_square += change;
        let output = self.signed_square.signum() * self.signed_square.abs().sqrt();
        // Guard the window against rounding in the square root.
        let output = output.clamp(c.min_output_v, c.max_output_v);
        Drive {
            deviation_v: output - c.bias_v,
            power_w: self.power_per_signed_square * change.abs(),
            clamped: wanted != target,
        }
    }
}

fn signed_square(v: f64) -> f64 {
    v * v.abs()
}
