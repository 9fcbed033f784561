//! The time series of one test, sample by sample as the rig produced them.

use serde::Serialize;

use super::TestKind;
use crate::rig::RigSample;

/// Recorded samples of a test (index k at t_k = k/fs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TestRecord {
    /// The test.
    pub test: TestKind,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// The structure's first frequency (the exciter's) \[Hz\].
    pub first_frequency_hz: f64,
    /// Sample at which the exciter was switched off (free test only).
    pub release_index: Option<usize>,
    /// t_k \[s\].
    pub time_s: Vec<f64>,
    /// True laser-point displacement \[m\].
    pub displacement_m: Vec<f64>,
    /// Laser displacement as measured by the DAQ \[mm\].
    pub laser_mm: Vec<f64>,
    /// The controller's feedback signal \[mm\].
    pub measurement_mm: Vec<f64>,
    /// Each MFC sensor's DAQ voltage \[V\], one series per sensor.
    pub sensor_v: Vec<Vec<f64>>,
    /// The command: the controller's output [V at the DAQ output].
    pub command_v: Vec<f64>,
    /// First actuator's deviation: the voltage at the patch minus the bias \[V\]. Serialised as
    /// `control_v`, the key (and CSV column) of the files written before the rename.
    #[serde(rename = "control_v")]
    pub actuator_deviation_v: Vec<f64>,
    /// The exciter's deviation: the voltage at the exciter patch minus its bias \[V\].
    /// Serialised as `exciter_v`, the key of the files written before the rename.
    #[serde(rename = "exciter_v")]
    pub exciter_deviation_v: Vec<f64>,
    /// Power into the actuator patches \[W\].
    pub power_w: Vec<f64>,
    /// Samples with an actuator command clamped to the window.
    pub clamped_samples: u64,
    /// Samples with the exciter command clamped.
    pub exciter_clamped_samples: u64,
    /// Samples in which an MFC sensor input clipped at the DAQ range.
    pub sensor_clipped_samples: u64,
}

impl TestRecord {
    /// An empty record of `test` with `sensors` sensor series.
    pub fn new(test: TestKind, sample_rate_hz: f64, first_frequency_hz: f64, sensors: usize) -> Self {
        Self {
            test,
            sample_rate_hz,
            first_frequency_hz,
            release_index: None,
            time_s: Vec::new(),
            displacement_m: Vec::new(),
            laser_mm: Vec::new(),
            measurement_mm: Vec::new(),
            sensor_v: vec![Vec::new(); sensors],
            command_v: Vec::new(),
            actuator_deviation_v: Vec::new(),
            exciter_deviation_v: Vec::new(),
            power_w: Vec::new(),
            clamped_samples: 0,
            exciter_clamped_samples: 0,
            sensor_clipped_samples: 0,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Appends one rig sample and the sensors' DAQ voltages.
    pub fn push(&mut self, s: &RigSample, sensor_v: &[f64]) {
        self.time_s.push(s.time_s);
        self.displacement_m.push(s.displacement_m);
        self.laser_mm.push(s.laser_mm);
        self.measurement_mm.push(s.measurement_mm);
        for (series, &v) in self.sensor_v.iter_mut().zip(sensor_v) {
            series.push(v);
        }
        self.command_v.push(s.command_v);
        self.actuator_deviation_v.push(s.actuator_deviation_v);
        self.exciter_deviation_v.push(s.exciter_deviation_v);
        self.power_w.push(s.power_w);
        self.clamped_samples += u64::from(s.clamped);
        self.exciter_clamped_samples += u64::from(s.exciter_clamped);
        self.sensor_clipped_samples += u64::from(s.sensor_clipped);
    }
}
