//! Calibration of an MFC sensor to laser millimetres. The sign and the scale come from the
//! model: in the mode the calibration excites (the first), the sensor's open-circuit voltage
//! per laser metre s/c ([`ModalCoupling`], the reduced model's output rows of that mode) times
//! the divider chain's closed-form gain |H(jω₁)| at f₁ (see [`super::MfcSensorConfig`]) gives
//! the DAQ volts per laser millimetre, so mm/V = 10³·c/(s·|H(jω₁)|) with the sign of s/c. A
//! sensor on the far face reads inverted and gets a negative scale; two boards whose sensors
//! sit alike get the same sign.
//!
//! The paper's sine test is run beside it as the measurement that checks the model: the
//! exciter drives the structure at f₁ (no control); over the last whole cycles of the record
//! both the laser displacement [mm] and the sensor's DAQ voltage [V] are fitted by least
//! squares with a + b·cos(ωt) + c·sin(ωt), giving the measured amplitude ratio and the chain's
//! phase lead. The sign is not read from that phase: the high-pass (corner ≈ 17 Hz for an
//! M-5628-P1) leads by 80–90° at f₁, and other modes' quasi-static share shifts the phase by a
//! few degrees more, so cos(lead) is near zero and its sign is arbitrary (it flipped between
//! the two embedded boards). The lead is reported but not compensated: a calibrated sensor
//! used for feedback gives millimetres at f₁ with that lead, as on the real rig.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::{Rig, RigError};
use crate::plant::{ConfigError, Plant};

/// A sensor's scale to laser millimetres at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorCalibration {
    /// Laser millimetres per sensor volt (as read by the DAQ), from the model: sign and scale
    /// of the calibration mode's coupling (see the module documentation).
    pub mm_per_v: f64,
    /// The sine test's amplitude ratio laser mm / sensor V, with the model's sign: the
    /// measurement that checks `mm_per_v`.
    pub measured_mm_per_v: f64,
    /// Phase of the sensor signal relative to the displacement \[deg\] (positive: leads).
    pub phase_deg: f64,
    /// Calibration frequency \[Hz\].
    pub frequency_hz: f64,
}

/// How the model couples a sensor to the laser in the calibration mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModalCoupling {
    /// Open-circuit sensor voltage per metre of laser displacement in that mode, s/c \[V/m\]
    /// (the ratio of the mode's sensor and laser output gains).
    pub sensor_v_per_m: f64,
}

/// Calibration run settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorCalibrationConfig {
    /// Excitation cycles before the fitted window (default 40: the start-up transient, which
    /// decays as e^{−ζωt} and passes the high-pass with another phase, is then below 0.3 %).
    pub settle_cycles: usize,
    /// Cycles in the fitted window (default 10).
    pub measure_cycles: usize,
}

impl Default for SensorCalibrationConfig {
    fn default() -> Self {
        Self {
            settle_cycles: 40,
            measure_cycles: 10,
        }
    }
}

/// Calibrates sensor `sensor` (0-based) of the rig's plant: the scale and sign from the model's
/// `coupling` at the exciter frequency, checked by a sine excitation at that frequency with the
/// exciter's drive. The rig is reset before and after. A coupling that is zero or not finite
/// (a sensor on a nodal line of the mode) is an error.
pub fn calibrate_sensor<P: Plant>(
    rig: &mut Rig<P>,
    sensor: usize,
    coupling: ModalCoupling,
    config: &SensorCalibrationConfig,
) -> Result<SensorCalibration, RigError> {
    let n_sensors = rig.plant().channels().sensors.len();
    if sensor >= n_sensors {
        return Err(ConfigError::new(
            "rig.calibration.sensor",
            sensor,
            format!("the plant has {n_sensors} sensors"),
        )
        .into());
    }
    if config.measure_cycles == 0 {
        return Err(ConfigError::new("rig.calibration.measure_cycles", 0, "must be at least 1").into());
    }
    let s_per_c = coupling.sensor_v_per_m;
    if !(s_per_c.is_finite() && s_per_c != 0.0) {
        return Err(RigError::Calibration {
            reason: format!(
                "sensor {} does not see the calibration mode (model coupling {s_per_c} V/m)",
                sensor + 1
            ),
        });
    }
    let exciter = rig.config().exciter;
    let fs = rig.sample_rate_hz();
    let w = 2.0 * std::f64::consts::PI * exciter.frequency_hz;
    let samples_per_cycle = fs / exciter.frequency_hz;
    let start = (config.settle_cycles as f64 * samples_per_cycle).round() as usize;
    let end = ((config.settle_cycles + config.measure_cycles) as f64 * samples_per_cycle).round() as usize;
    rig.reset();
    let (mut laser, mut volts, mut time) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..end {
        let t = k as f64 / fs;
        let sample = rig.step(None, exciter.drive_v * (w * t).sin())?;
        if k >= start {
            laser.push(sample.laser_mm);
            volts.push(rig.sensor_v()[sensor]);
            time.push(t);
        }
    }
    rig.reset();
    let x_mm = phasor(&time, &laser, w);
    let x_v = phasor(&time, &volts, w);
    let (mag_v, mag_mm) = (x_v.0.hypot(x_v.1), x_mm.0.hypot(x_mm.1));
    if !(mag_v > 0.0 && mag_mm > 0.0) {
        return Err(RigError::Calibration {
            reason: format!(
                "no response at {} Hz (laser {mag_mm} mm, sensor {mag_v} V)",
                exciter.frequency_hz
            ),
        });
    }
    // Ratio X_v/X_mm = |·|e^{jφ}: φ the sensor's lead.
    let lead = x_v.1.atan2(x_v.0) - x_mm.1.atan2(x_mm.0);
    let lead = (lead + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    let (chain_gain, _) = rig.config().mfc_sensor.response(exciter.frequency_hz);
    Ok(SensorCalibration {
        mm_per_v: 1e3 / (s_per_c * chain_gain),
        measured_mm_per_v: s_per_c.signum() * mag_mm / mag_v,
        phase_deg: lead.to_degrees(),
        frequency_hz: exciter.frequency_hz,
    })
}

/// Phasor (re, im) of x at ω: the least-squares fit x ≈ a + b·cos ωt + c·sin ωt gives
/// x ≈ Re{(b − jc)e^{jωt}}; (0, 0) if the normal equations are singular.
pub(crate) fn phasor(time_s: &[f64], x: &[f64], w: f64) -> (f64, f64) {
    let mut m = Matrix3::zeros();
    let mut r = Vector3::zeros();
    for (&t, &v) in time_s.iter().zip(x) {
        let basis = Vector3::new(1.0, (w * t).cos(), (w * t).sin());
        m += basis * basis.transpose();
        r += basis * v;
    }
    match m.lu().solve(&r) {
        Some(c) => (c[1], -c[2]),
        None => (0.0, 0.0),
    }
}
