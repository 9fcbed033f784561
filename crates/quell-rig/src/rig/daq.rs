//! The DAQ, an NI USB-6002: 1 kS/s as used in the paper (T = 1 ms), 16-bit converters on the
//! ±10 V analog inputs and on the two ±10 V analog outputs (one for the control command, one
//! for the exciter), zero-order hold on the outputs, and one sample of computation delay: the
//! command computed from the samples read at t_k is written at t_{k+1}.
//!
//! Quantisation: step q = 2·range/2ᴺ (20 V/2¹⁶ = 0.305 mV); a voltage v maps to the code
//! round((v + range)/q) clamped to [0, 2ᴺ − 1], read back as −range + code·q (so the span is
//! −range … range − q, like a bipolar offset-binary converter).

use serde::{Deserialize, Serialize};

use crate::plant::ConfigError;

/// DAQ settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DaqConfig {
    /// Sample rate \[Hz\] (default 1000).
    pub sample_rate_hz: f64,
    /// Converter resolution \[bits\] (default 16).
    pub resolution_bits: u32,
    /// Analog input range ±\[V\] (default 10).
    pub input_range_v: f64,
    /// Analog output range ±\[V\] (default 10).
    pub output_range_v: f64,
    /// Samples between reading the sensors and writing the command (default 1).
    pub delay_samples: usize,
}

impl Default for DaqConfig {
    fn default() -> Self {
        Self {
            sample_rate_hz: 1000.0,
            resolution_bits: 16,
            input_range_v: 10.0,
            output_range_v: 10.0,
            delay_samples: 1,
        }
    }
}

impl DaqConfig {
    /// Sample time T = 1/fs \[s\].
    pub fn sample_time_s(&self) -> f64 {
        1.0 / self.sample_rate_hz
    }

    /// Input quantisation step \[V\].
    pub fn input_step_v(&self) -> f64 {
        2.0 * self.input_range_v / 2f64.powi(self.resolution_bits as i32)
    }

    /// Output quantisation step \[V\].
    pub fn output_step_v(&self) -> f64 {
        2.0 * self.output_range_v / 2f64.powi(self.resolution_bits as i32)
    }

    /// An analog input sample \[V\]: clipped to the range and quantised.
    pub fn read(&self, volts: f64) -> f64 {
        quantize(volts, self.input_range_v, self.resolution_bits)
    }

    /// Whether an analog input `volts` \[V\] lies outside the converter's span
    /// [−range, range − step] and is therefore clipped by [`read`](Self::read).
    pub fn input_clips(&self, volts: f64) -> bool {
        volts < -self.input_range_v || volts > self.input_range_v - self.input_step_v()
    }

    /// An analog output sample \[V\]: clipped to the range and quantised.
    pub fn write(&self, volts: f64) -> f64 {
        quantize(volts, self.output_range_v, self.resolution_bits)
    }

    /// Checks every setting by the DAQ's rules; the error names the key under `rig.daq`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::positive("rig.daq.sample_rate_hz", self.sample_rate_hz)?;
        if !(1..=32).contains(&self.resolution_bits) {
            return Err(ConfigError::new(
                "rig.daq.resolution_bits",
                self.resolution_bits,
                "must be 1 … 32",
            ));
        }
        ConfigError::positive("rig.daq.input_range_v", self.input_range_v)?;
        ConfigError::positive("rig.daq.output_range_v", self.output_range_v)?;
        Ok(())
    }
}

/// `volts` quantised by a bipolar `bits`-bit converter of range ±`range_v` (see the module
/// documentation); NaN maps to the lowest code (the rig rejects non-finite commands first).
pub fn quantize(volts: f64, range_v: f64, bits: u32) -> f64 {
    let levels = 2f64.powi(bits as i32);
    let step = 2.0 * range_v / levels;
    let code = ((volts + range_v) / step).round();
    let code = if code.is_nan() {
        0.0
    } else {
        code.clamp(0.0, levels - 1.0)
    };
    -range_v + code * step
}
