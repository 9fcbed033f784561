//! The rig's linear loop against closed forms on one mode q̈ + 2ζωq̇ + ω²q = b·u_patch,
//! y = c·q (laser) [m], V_oc = s·q (sensor) [V]:
//! - laser path: the DAQ command reaches the patch times the amplifier gain (200 V/V) and the
//!   controller sees 1000·y [mm], so the static gain is 1000·200·b·c/ω²;
//! - MFC path: the divider's high-pass r·jωτ/(1 + jωτ) times the calibration's mm/V on V_oc
//!   (the chain derived in `rig::mfc`);
//! - velocity feedback u = −g·ẏ_mm adds 2Δζω = 1000·200·b·c·g to the mode, Δζ = 100 000·b·c·g/ω
//!   (first-order modal perturbation, Preumont, *Vibration Control of Active Structures*,
//!   3rd ed., §13.2), times the real part of the filtered derivative ω_c/(jω + ω_c)·jω over jω,
//!   ω_c²/(ω² + ω_c²), and the low-frequency gain of its Tustin form prewarped at ω_c,
//!   (ω_cT/2)/tan(ω_cT/2); the 1.5-sample lag of delay and hold changes it by
//!   cos(1.5ωT) ≈ 1 − 2.5e-4.

use std::f64::consts::TAU;

use quell_control::poly::C64;
use quell_rig::plant::{ModalModel, ModeSpec};
use quell_rig::rig::{
    ControllerSpec, Feedback, RigConfig, SensorCalibration, analyze_controller, loop_plant,
};

const F_HZ: f64 = 2.36;
const ZETA: f64 = 0.023;
const B: f64 = 2e-4;
const C: f64 = 1.0;
const S: f64 = 200.0;

fn plant() -> quell_control::lti::StateSpace {
    let mode = ModeSpec {
        frequency_hz: F_HZ,
        damping_ratio: ZETA,
        input_gain: vec![B, B],
        laser_gain_m: C,
        sensor_gain_v: vec![S],
    };
    ModalModel { modes: vec![mode] }.to_state_space().unwrap()
}

#[test]
fn laser_path_has_the_amplifier_and_millimetre_gain() {
    let w = TAU * F_HZ;
    let path = loop_plant(&RigConfig::default(), &plant()).unwrap();
    let dc = path.dc_gain().unwrap()[(0, 0)];
    let expected = 1000.0 * 200.0 * B * C / (w * w);
    assert!((dc - expected).abs() < 1e-9 * expected, "{dc} vs {expected}");
}

#[test]
fn mfc_path_has_the_divider_high_pass_and_the_calibration() {
    let config = RigConfig {
        feedback: Feedback::Mfc {
            sensor: 0,
            calibration: SensorCalibration {
                mm_per_v: 3.0,
                measured_mm_per_v: 3.0,
                phase_deg: 0.0,
                frequency_hz: F_HZ,
            },
        },
        ..RigConfig::default()
    };
    let path = loop_plant(&config, &plant()).unwrap();
    let w = 2.0 * TAU * F_HZ;
    let got = path.freq_response(w).unwrap()[(0, 0)];
    let tau = 2e6 * 4.7e-9;
    let mode = 200.0 * B * S / C64::new(TAU * TAU * F_HZ * F_HZ - w * w, 2.0 * ZETA * TAU * F_HZ * w);
    let chain = 0.5 * 3.0 * C64::new(0.0, w * tau) / C64::new(1.0, w * tau);
    let expected = mode * chain;
    assert!(
        (got - expected).norm() < 1e-9 * expected.norm(),
        "{got} vs {expected}"
    );
}

#[test]
fn velocity_feedback_adds_the_modal_perturbation_damping() {
    let w = TAU * F_HZ;
    let g = 0.0148;
    let spec = ControllerSpec::VelocityFeedback {
        gain: g,
        cutoff_rad_s: 200.0,
    };
    let summary = analyze_controller(&RigConfig::default(), &plant(), &spec)
        .unwrap()
        .expect("a controller");
    assert!(summary.stable);
    let [mode] = summary.modes[..] else {
        panic!("one mode: {:?}", summary.modes)
    };
    assert!((mode.open_damping_ratio - ZETA).abs() < 1e-9, "{mode:?}");
    let (wc, t) = (200.0, 1e-3);
    let expected =
        1e5 * B * C * g / w * (wc * wc / (w * w + wc * wc)) * ((wc * t / 2.0) / (wc * t / 2.0).tan());
    let added = mode.damping_change();
    assert!(
        (added - expected).abs() < 0.01 * expected,
        "{added} vs {expected}"
    );
    assert_eq!(summary.spillover(0.0).count(), 0);
    assert!((summary.worst_damping_change() - 0.0).abs() < 1e-15);
    assert!(ControllerSpec::None.loop_tf(1e-3).unwrap().is_none());
}
