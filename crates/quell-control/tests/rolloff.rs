//! The PID's low-pass roll-off R(s) = ω_r²/(s² + 2ζ_r·ω_r·s + ω_r²) on the error: its Tustin
//! section against the closed form (prewarped: exact at ω_r, where R(jω_r) = 1/(2jζ_r);
//! unit static gain; equal to R on Tustin's warped frequency axis), the PID recursion with the filter
//! against C(z)·R(z) run through its state-space realisation, and the validation.

use quell_control::ControlError;
use quell_control::controller::{
    Controller, Derivative, IntegrationMethod, Pid, PidConfig, PidGains, Rolloff,
};
use quell_control::poly::C64;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

const T: f64 = 1e-3;

fn rolloff() -> Rolloff {
    Rolloff {
        frequency_rad_s: TAU * 5.88,
        damping_ratio: FRAC_1_SQRT_2,
    }
}

/// R(jω) from the closed form.
fn closed_form(r: &Rolloff, w: f64) -> C64 {
    let (wr, z) = (r.frequency_rad_s, r.damping_ratio);
    let den = C64::new(wr * wr - w * w, 2.0 * z * wr * w);
    C64::new(wr * wr, 0.0) / den
}

#[test]
fn the_section_equals_the_closed_form_at_the_corner_and_has_unit_static_gain() {
    let r = rolloff();
    let rd = r.discrete_tf(T).unwrap();
    let at_corner = rd.freq_response(r.frequency_rad_s);
    // R(jω_r) = 1/(2jζ_r) = −j/(2ζ_r): modulus 0.7071 for ζ_r = 1/√2, phase −90°.
    let want = C64::new(0.0, -1.0 / (2.0 * r.damping_ratio));
    assert!((at_corner - want).norm() < 1e-12, "{at_corner} vs {want}");
    assert!((rd.dc_gain() - 1.0).abs() < 1e-12, "{}", rd.dc_gain());
    assert!((r.continuous_tf().unwrap().dc_gain() - 1.0).abs() < 1e-15);
}

#[test]
fn the_section_is_the_closed_form_on_tustins_warped_frequency_axis() {
    // The bilinear map s = (2/h)(z − 1)/(z + 1) with the prewarped h = 2·tan(ω_r·T/2)/ω_r sends
    // z = e^{jωT} to s = j·(2/h)·tan(ωT/2): the discrete response at ω is the continuous one at
    // ω' = (2/h)·tan(ωT/2), exactly, at every frequency below Nyquist.
    let r = rolloff();
    let rd = r.discrete_tf(T).unwrap();
    let h = 2.0 * (r.frequency_rad_s * T / 2.0).tan() / r.frequency_rad_s;
    for f in [0.5, 1.0, 2.37, 5.88, 14.58, 31.1, 100.0, 400.0] {
        let w = TAU * f;
        let warped = 2.0 / h * (w * T / 2.0).tan();
        let (got, want) = (rd.freq_response(w), closed_form(&r, warped));
        assert!(
            (got - want).norm() < 1e-10 * want.norm().max(1e-3),
            "{f} Hz: {got} vs {want}"
        );
    }
}

#[test]
fn the_recursion_with_the_roll_off_equals_the_series_transfer_function() {
    let input: Vec<f64> = (0..3000)
        .map(|k| (0.037 * k as f64).sin() + 0.5 * (0.005 * k as f64).cos())
        .collect();
    let mut cfg = PidConfig::new(PidGains::new(0.01, 0.05, 0.05), T);
    cfg.integrator = IntegrationMethod::Trapezoidal;
    cfg.derivative = Derivative::Filtered {
        n_rad_s: 300.0,
        method: IntegrationMethod::Trapezoidal,
    };
    cfg.rolloff = Some(rolloff());
    let want = cfg.discrete_tf().unwrap().lsim(&input, T).unwrap();
    let plain = PidConfig { rolloff: None, ..cfg };
    let series = plain
        .discrete_tf()
        .unwrap()
        .series(&rolloff().discrete_tf(T).unwrap())
        .unwrap();
    let again = series.lsim(&input, T).unwrap();
    let mut pid = Pid::new(&cfg).unwrap();
    for (k, (&e, w)) in input.iter().zip(&want.output).enumerate() {
        let u = pid.update(e, 0.0);
        assert!((u - w).abs() < 1e-9 * w.abs().max(1.0), "k = {k}: {u} vs {w}");
        assert!((again.output[k] - w).abs() < 1e-9 * w.abs().max(1.0));
    }
    // After a reset the filter starts from rest again.
    pid.reset();
    let first = pid.update(input[0], 0.0);
    assert!((first - want.output[0]).abs() < 1e-12);
    // The continuous law is C(s)·R(s): its static gain is the PID's (integrator aside) and
    // its order two higher.
    let c = cfg.continuous_tf().unwrap();
    let p = plain.continuous_tf().unwrap();
    assert_eq!(c.order(), p.order() + 2);
}

#[test]
fn a_corner_at_or_above_nyquist_or_a_non_positive_damping_is_rejected() {
    for (w, z) in [
        (PI / T, 0.7),
        (2.0 * PI / T, 0.7),
        (10.0, 0.0),
        (10.0, -0.5),
        (0.0, 0.7),
    ] {
        let mut cfg = PidConfig::new(PidGains::new(0.01, 0.0, 0.05), T);
        cfg.rolloff = Some(Rolloff {
            frequency_rad_s: w,
            damping_ratio: z,
        });
        assert!(
            matches!(Pid::new(&cfg), Err(ControlError::InvalidParameter { .. })),
            "{w} rad/s, ζ {z}"
        );
    }
}
