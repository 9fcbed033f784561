//! The rig's devices against closed forms: laser mapping, DAQ quantisation, the MFC chain's
//! high-pass and divider, the amplifier window and power limit, the sensor calibration.

mod common;

use std::f64::consts::PI;

use quell_control::controller::{OutputLimits, VelocityFeedback, VelocityFeedbackConfig};
use quell_rig::plant::{ModeSpec, Plant, PlantChannels, PlantError, StateSpacePlant};
use quell_rig::protocol::{TestKind, run_test};
use quell_rig::rig::{
    DaqConfig, LaserConfig, MfcSensorConfig, ModalCoupling, Rig, RigConfig, SensorCalibrationConfig,
    calibrate_sensor, quantize,
};

const T: f64 = 1e-3;

/// A "plant" that is a signal generator: the laser reads 0 and sensor 1's open-circuit voltage
/// is amplitude·sin(2πf·t_k) at sample k.
#[derive(Clone)]
struct SineSource {
    channels: PlantChannels,
    steps: u64,
    amplitude_v: f64,
    frequency_hz: f64,
}

impl Plant for SineSource {
    fn sample_time_s(&self) -> f64 {
        T
    }
    fn channels(&self) -> &PlantChannels {
        &self.channels
    }
    fn reset(&mut self) {
        self.steps = 0;
    }
    fn time_s(&self) -> f64 {
        self.steps as f64 * T
    }
    fn step(&mut self, _inputs: &[f64], outputs: &mut [f64]) -> Result<(), PlantError> {
        self.steps += 1;
        outputs[0] = 0.0;
        outputs[1] = self.amplitude_v * (2.0 * PI * self.frequency_hz * self.time_s()).sin();
        Ok(())
    }
}

/// One mode at f = 2.36 Hz, ζ = 0.023; actuator and exciter 2e-4 (m/s²)/V, laser 1 m/m,
/// sensor 200 V/m.
fn one_mode_rig(noise_rms_m: f64) -> Rig<StateSpacePlant> {
    common::modal_rig(vec![common::board_mode()], noise_rms_m)
}

/// The divider chain at `f_hz` written out by hand (not the code under test): τ = (1 MΩ + 1 MΩ)
/// × 4.7 nF, V_m/V_oc = ½·jωτ/(1 + jωτ): (gain, lead [rad]).
fn chain_by_hand(f_hz: f64) -> (f64, f64) {
    let wt = 2.0 * PI * f_hz * 2e6 * 4.7e-9;
    (0.5 * wt / (1.0 + wt * wt).sqrt(), (1.0 / wt).atan())
}

fn one_mode_rig_with_sensor_gain(sensor_gain_v: f64) -> Rig<StateSpacePlant> {
    let mode = ModeSpec {
        sensor_gain_v: vec![sensor_gain_v],
        ..common::board_mode()
    };
    common::modal_rig(vec![mode], 0.0)
}

/// Least-squares phasor (re, im) of x ≈ a + Re{X e^{jωt}} (reference implementation).
fn phasor(t: &[f64], x: &[f64], w: f64) -> (f64, f64) {
    // Normal equations of [1, cos, sin] solved by Cramer's rule.
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (&ti, &xi) in t.iter().zip(x) {
        let b = [1.0, (w * ti).cos(), (w * ti).sin()];
        for i in 0..3 {
            r[i] += b[i] * xi;
            for j in 0..3 {
                m[i][j] += b[i] * b[j];
            }
        }
    }
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&m);
    let coef = |col: usize| {
        let mut mc = m;
        for i in 0..3 {
            mc[i][col] = r[i];
        }
        det(&mc) / d
    };
    (coef(1), -coef(2))
}

#[test]
fn laser_mapping_round_trips_and_matches_the_datasheet_span() {
    // ZLDS103-250: 65 mm → 0 V, 315 mm → 10 V, stand-off 190 mm (mid-range) → 5 V.
    let laser = LaserConfig::default();
    assert!((laser.to_volts(0.0) - 5.0).abs() < 1e-12);
    assert!((laser.to_volts(-0.125) - 0.0).abs() < 1e-12);
    assert!((laser.to_volts(0.125) - 10.0).abs() < 1e-12);
    assert!((laser.volts_per_m() - 40.0).abs() < 1e-12);
    let worst = (-100..=100)
        .map(|i| i as f64 * 1e-3)
        .map(|d| (laser.to_displacement_m(laser.to_volts(d)) - d).abs())
        .fold(0.0_f64, f64::max);
    assert!(worst < 1e-15, "round trip error {worst:e} m");
}

#[test]
fn daq_quantisation_step_is_20_v_over_2_to_the_16() {
    let daq = DaqConfig::default();
    let q = 20.0 / 65536.0;
    assert_eq!(daq.input_step_v(), q);
    assert_eq!(daq.output_step_v(), q);
    // Level k·q: values within ±0.49 q read as that level; levels are q apart.
    for k in [-1000_i32, -3, 0, 1, 7, 12345] {
        let level = k as f64 * q;
        assert!((daq.read(level + 0.49 * q) - level).abs() < 1e-12);
        assert!((daq.read(level - 0.49 * q) - level).abs() < 1e-12);
        assert!((daq.read(level + 0.51 * q) - (level + q)).abs() < 1e-12);
    }
    // Clipping at the range: −10 V … 10 V − q.
    assert_eq!(quantize(25.0, 10.0, 16), 10.0 - q);
    assert_eq!(quantize(-25.0, 10.0, 16), -10.0);
}

#[test]
fn mfc_chain_gain_and_phase_at_2_36_hz_match_the_closed_form() {
    // V_m/V_oc = ½·jωτ/(1 + jωτ), τ = 2 MΩ·4.7 nF: gain and lead from the closed form; the rig
    // (FOH-discretised filter, 16-bit DAQ) must match within 1e-3 (relative gain, radians).
    let f = 2.36;
    let sensor = MfcSensorConfig::default();
    let wt = 2.0 * PI * f * 2e6 * 4.7e-9;
    let gain_ref = 0.5 * wt / (1.0 + wt * wt).sqrt();
    let phase_ref = PI / 2.0 - wt.atan();
    let (g, p) = sensor.response(f);
    assert!((g - gain_ref).abs() < 1e-15 && (p - phase_ref).abs() < 1e-15);
    assert!((sensor.corner_frequency_hz() - 16.93).abs() < 0.01);

    let source = SineSource {
        channels: PlantChannels::numbered(1, 1),
        steps: 0,
        amplitude_v: 5.0,
        frequency_hz: f,
    };
    let mut rig = Rig::new(source, RigConfig::default()).unwrap();
    let (mut t, mut v) = (Vec::new(), Vec::new());
    for _ in 0..6000 {
        let s = rig.step(None, 0.0).unwrap();
        if s.time_s >= 1.0 {
            t.push(s.time_s);
            v.push(rig.sensor_v()[0]);
        }
    }
    let (re, im) = phasor(&t, &v, 2.0 * PI * f);
    let gain = re.hypot(im) / 5.0;
    // The source is 5·sin(ωt) = Re{−5j·e^{jωt}}: phase −90°.
    let lead = im.atan2(re) + PI / 2.0;
    eprintln!("MFC chain: gain {gain:.6} (closed form {gain_ref:.6}), lead {lead:.6} rad ({phase_ref:.6})");
    assert!((gain / gain_ref - 1.0).abs() < 1e-3);
    assert!((lead - phase_ref).abs() < 1e-3);
}

#[test]
fn the_amplifier_never_leaves_its_window_and_counts_clamps() {
    // A velocity feedback with a huge gain (1000 V·s/mm) asks for far more than ±1000 V.
    let mut rig = one_mode_rig(0.0);
    let mut vf = VelocityFeedback::new(&VelocityFeedbackConfig {
        gain: 1000.0,
        cutoff_rad_s: 200.0,
        sample_time_s: T,
        limits: OutputLimits::UNLIMITED,
    })
    .unwrap();
    let test = TestKind::Sine {
        duration_s: 5.0,
        drive_v: 5.0,
        frequency_hz: 2.36,
    };
    let record = run_test(&mut rig, &test, Some(&mut vf)).unwrap();
    let (lo, hi) = rig.config().amplifier.deviation_window_v();
    assert_eq!((lo, hi), (-1000.0, 1000.0));
    let max_dev = record
        .actuator_deviation_v
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let outside = record
        .actuator_deviation_v
        .iter()
        .filter(|&&v| v < lo || v > hi)
        .count();
    eprintln!(
        "window: max |V − bias| = {max_dev} V, clamped samples {}",
        record.clamped_samples
    );
    assert_eq!(outside, 0);
    assert!(max_dev <= 1000.0);
    assert!(record.clamped_samples > 0);
}

#[test]
fn the_amplifier_power_stays_within_its_limit() {
    // Power into the patch C·V·dV/dt = d(½CV²)/dt ≤ 4 W: with a bang-bang-like command the
    // slew limit must act (some sample at the limit) and never be exceeded.
    let mut rig = one_mode_rig(0.0);
    let mut vf = VelocityFeedback::new(&VelocityFeedbackConfig {
        gain: 1000.0,
        cutoff_rad_s: 200.0,
        sample_time_s: T,
        limits: OutputLimits::UNLIMITED,
    })
    .unwrap();
    let test = TestKind::Sine {
        duration_s: 5.0,
        drive_v: 5.0,
        frequency_hz: 2.36,
    };
    let record = run_test(&mut rig, &test, Some(&mut vf)).unwrap();
    let peak = record.power_w.iter().fold(0.0_f64, |m, &p| m.max(p));
    // Independent check from the voltages: C·|V_k² sgn − V_{k−1}² sgn|/(2T) with V = 500 + dev.
    let c = rig.config().amplifier.load_capacitance_f;
    let s = |dev: f64| (500.0 + dev) * (500.0 + dev).abs();
    let from_voltages = record
        .actuator_deviation_v
        .windows(2)
        .map(|w| c * (s(w[1]) - s(w[0])).abs() / (2.0 * T))
        .fold(0.0_f64, f64::max);
    eprintln!("power: peak {peak} W, from the voltages {from_voltages} W");
    assert!(peak <= 4.0 * (1.0 + 1e-12));
    assert!(peak > 3.99);
    assert!(from_voltages <= 4.0 * (1.0 + 1e-9));
}

#[test]
fn the_sensor_calibration_gives_laser_millimetres_per_volt() {
    // Laser 1 m per unit q, sensor 200 V per unit q, chain ½jωτ/(1 + jωτ) at f₁ = 2.36 Hz:
    // mm/V = 1000/(200·|G|), lead ∠G = 90° − atan(ωτ). The model's scale is that formula (to
    // round-off); the sine test's measured ratio must meet it within 1e-3 relative and the lead
    // within 0.02° (chain discretisation 0.007°, remaining start-up transient < 0.005°).
    let mut rig = one_mode_rig(0.0);
    let coupling = ModalCoupling {
        sensor_v_per_m: 200.0,
    };
    let cal = calibrate_sensor(&mut rig, 0, coupling, &SensorCalibrationConfig::default()).unwrap();
    let (g, lead) = chain_by_hand(2.36);
    let expected = 1000.0 / (200.0 * g);
    eprintln!(
        "calibration: {} mm/V, measured {} (closed form {expected}), lead {}° ({}°)",
        cal.mm_per_v,
        cal.measured_mm_per_v,
        lead.to_degrees(),
        cal.phase_deg,
    );
    assert!((cal.mm_per_v / expected - 1.0).abs() < 1e-12);
    assert!((cal.measured_mm_per_v / expected - 1.0).abs() < 1e-3);
    assert!((cal.phase_deg - lead.to_degrees()).abs() < 0.02);
}

#[test]
fn a_sensor_that_reads_inverted_gets_a_negative_scale_whatever_its_phase() {
    // The same mode read by a sensor on the far face (−200 V per unit q): the scale is the
    // negative of the one above, measured and modelled alike, and the chain's lead is the
    // inverted signal's (lead − 180°), so a sign from cos(lead) would say the same as above
    // only by accident of the lead's quadrant.
    let mut rig = one_mode_rig_with_sensor_gain(-200.0);
    let coupling = ModalCoupling {
        sensor_v_per_m: -200.0,
    };
    let cal = calibrate_sensor(&mut rig, 0, coupling, &SensorCalibrationConfig::default()).unwrap();
    let (g, lead) = chain_by_hand(2.36);
    let expected = -1000.0 / (200.0 * g);
    assert!((cal.mm_per_v / expected - 1.0).abs() < 1e-12);
    assert!((cal.measured_mm_per_v / expected - 1.0).abs() < 1e-3);
    assert!((cal.phase_deg - (lead.to_degrees() - 180.0)).abs() < 0.02);
}

#[test]
fn a_sensor_the_model_says_cannot_see_the_mode_is_refused() {
    let mut rig = one_mode_rig(0.0);
    let coupling = ModalCoupling { sensor_v_per_m: 0.0 };
    let err = calibrate_sensor(&mut rig, 0, coupling, &SensorCalibrationConfig::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("sensor 1 does not see the calibration mode"),
        "{err}"
    );
}

#[test]
fn sensor_samples_beyond_the_daq_input_range_are_clipped_and_counted() {
    // A sine at f₁ on a sensor 1000× as sensitive as the board's (≈ 4 mm at the laser, 0.8 V
    // open circuit, 0.055 V through the chain for the board's) drives the divider output past
    // the converter's span [−10 V, 10 V − q]. Every clipped sample reads at an end code, and
    // an end-code sample that was not clipped can only be one quantised into the end code on
    // the way to or from the rail (at most one on each side of each run at the rail). The count
    // reaches the test's metrics. With the board's own sensor nothing is counted.
    let sine = TestKind::Sine {
        duration_s: 20.0,
        drive_v: 1.0,
        frequency_hz: 2.36,
    };
    let q = 20.0 / 65536.0;
    let at_end_code = |v: &f64| *v <= -10.0 || *v >= 10.0 - q;
    let mut loud = one_mode_rig_with_sensor_gain(200.0 * 1000.0);
    let record = run_test(&mut loud, &sine, None).unwrap();
    let ends: Vec<bool> = record.sensor_v[0].iter().map(at_end_code).collect();
    let at_rail = ends.iter().filter(|&&e| e).count() as u64;
    let runs = ends.windows(2).filter(|w| w[1] && !w[0]).count() as u64 + u64::from(ends[0]);
    let clipped = loud.sensor_clipped_samples();
    eprintln!("{at_rail} samples at an end code in {runs} runs; {clipped} clipped");
    assert!(clipped > 100, "the loud sensor clips in {clipped} samples");
    assert!(clipped <= at_rail && at_rail - clipped <= 2 * runs);
    assert_eq!(record.sensor_clipped_samples, clipped);

    let mut quiet = one_mode_rig(0.0);
    let record = run_test(&mut quiet, &sine, None).unwrap();
    assert!(!record.sensor_v[0].iter().any(at_end_code));
    assert_eq!(record.sensor_clipped_samples, 0);
}
