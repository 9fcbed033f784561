//! The Simulink-form PID: closed-loop poles with the paper's gains, sampled vs continuous
//! loop, recursion vs discrete transfer function, anti-windup, clamping and rate limit.

use quell_control::ControlError;
use quell_control::analysis::step_info;
use quell_control::controller::{
    AntiWindup, Controller, Derivative, IntegrationMethod, OutputLimits, Pid, PidConfig, PidGains, Saturation,
};
use quell_control::lti::TransferFunction;
use quell_control::sim::{SampledPlant, simulate_loop};

const METHODS: [IntegrationMethod; 3] = [
    IntegrationMethod::ForwardEuler,
    IntegrationMethod::BackwardEuler,
    IntegrationMethod::Trapezoidal,
];

/// The paper's double-board model H_D(s) = 13.528/(s² + 0.241s + 13.528), Eq. (79).
fn h_d() -> TransferFunction {
    TransferFunction::continuous(vec![13.528], vec![1.0, 0.241, 13.528]).unwrap()
}

/// The paper's GA-tuned gains (K_p, K_i, K_d) = (0.424, 0.724, 0.512) with ideal derivative.
fn paper_pid(t: f64, integrator: IntegrationMethod) -> PidConfig {
    let mut c = PidConfig::new(PidGains::new(0.424, 0.724, 0.512), t);
    c.derivative = Derivative::Ideal;
    c.integrator = integrator;
    c
}

#[test]
fn paper_gains_give_the_printed_closed_loop_poles() {
    // 1 + C·H_D = 0 with C = (K_d s² + K_p s + K_i)/s:
    // s(s² + 0.241s + 13.528) + 13.528(0.512s² + 0.424s + 0.724)
    //   = s³ + (0.241 + 6.926336)s² + (13.528 + 5.735872)s + 9.794272
    //   = s³ + 7.167336s² + 19.263872s + 9.794272,
    // whose roots are −3.257 ± 2.098j and −0.652 to three decimals (reference values).
    let cl = paper_pid(1e-3, IntegrationMethod::ForwardEuler)
        .continuous_tf()
        .unwrap()
        .series(&h_d())
        .unwrap()
        .unity_feedback()
        .unwrap()
        .normalized();
    for (got, want) in cl.den().iter().zip([1.0, 7.167336, 19.263872, 9.794272]) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    let mut poles = cl.poles().unwrap();
    poles.sort_by(|a, b| a.im.total_cmp(&b.im));
    let printed = [(-3.257, -2.098), (-0.652, 0.0), (-3.257, 2.098)];
    for (p, (re, im)) in poles.iter().zip(printed) {
        assert!(
            (p.re - re).abs() <= 5e-4 && (p.im - im).abs() <= 5e-4,
            "{p} vs {re} {im:+}j"
        );
    }
}

#[test]
fn sampled_pid_tracks_continuous_closed_loop_at_1_ms() {
    // Continuous reference: the exact step response of C·H_D/(1 + C·H_D) (ZOH of a step is
    // exact). Sampled loop: H_D under ZOH, discrete PID at T = 1 ms. The difference over 10 s
    // must stay below 1 % of the final value 1 for every integrator discretisation.
    let t = 1e-3;
    let n = 10_001;
    let cl = paper_pid(t, IntegrationMethod::ForwardEuler)
        .continuous_tf()
        .unwrap()
        .series(&h_d())
        .unwrap()
        .unity_feedback()
        .unwrap();
    let reference = cl.step_response(t, n).unwrap();
    for method in METHODS {
        let mut plant = SampledPlant::new(&h_d().to_ss().unwrap(), t).unwrap();
        let mut pid = Pid::new(&paper_pid(t, method)).unwrap();
        let sampled = simulate_loop(&mut plant, &mut pid, &vec![1.0; n]).unwrap();
        let worst = sampled
            .output
            .iter()
            .zip(&reference.output)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.01, "{method:?}: max deviation {worst}");
    }
}

#[test]
fn recursion_matches_simulink_discrete_transfer_function() {
    // The recursion must equal C(z) = P + I·α_I(z) + D·N/(1 + N·α_F(z)) (Simulink's discrete
    // PID) for every method pair; the reference runs the TF through its state-space realisation.
    let t = 0.01;
    let input: Vec<f64> = (0..2000)
        .map(|k| (0.37 * k as f64).sin() + 0.5 * (0.05 * k as f64).cos())
        .collect();
    for int_method in METHODS {
        for filt_method in METHODS {
            let mut cfg = PidConfig::new(PidGains::new(2.962, 0.869, 1.064), t);
            cfg.integrator = int_method;
            cfg.derivative = Derivative::Filtered {
                n_rad_s: 50.0,
                method: filt_method,
            };
            let want = cfg.discrete_tf().unwrap().lsim(&input, t).unwrap();
            let mut pid = Pid::new(&cfg).unwrap();
            for (k, (&e, w)) in input.iter().zip(&want.output).enumerate() {
                let u = pid.update(e, 0.0);
                assert!(
                    (u - w).abs() < 1e-9 * w.abs().max(1.0),
                    "{int_method:?}/{filt_method:?} k = {k}: {u} vs {w}"
                );
            }
        }
    }
}

#[test]
fn ideal_derivative_is_a_backward_difference() {
    // D·(e_k − e_{k−1})/T on a ramp e_k = k·T gives D from the second sample on (P = I = 0).
    let t = 0.002;
    let mut cfg = PidConfig::new(PidGains::new(0.0, 0.0, 0.75), t);
    cfg.derivative = Derivative::Ideal;
    let mut pid = Pid::new(&cfg).unwrap();
    pid.update(0.0, 0.0);
    for k in 1..10 {
        assert!((pid.update(k as f64 * t, 0.0) - 0.75).abs() < 1e-12);
    }
}

/// Plant 1/(s + 1), PI (P, I) = (1, 5 s⁻¹), output limited to ±1.2, unit step: the
/// steady-state output 1 is inside the limits but the transient saturates.
fn windup_case(anti_windup: AntiWindup) -> (f64, f64) {
    let t = 1e-3;
    let plant = TransferFunction::continuous(vec![1.0], vec![1.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let mut cfg = PidConfig::new(PidGains::new(1.0, 5.0, 0.0), t);
    cfg.limits = OutputLimits::symmetric(1.2).unwrap();
    cfg.anti_windup = anti_windup;
    let mut sampled = SampledPlant::new(&plant, t).unwrap();
    let mut pid = Pid::new(&cfg).unwrap();
    let r = simulate_loop(&mut sampled, &mut pid, &vec![1.0; 30_000]).unwrap();
    let info = step_info(&r.time_s, &r.output, 1.0).unwrap();
    (
        info.overshoot_pct,
        info.settling_time_s.expect("settles within 30 s"),
    )
}

#[test]
fn back_calculation_recovers_at_least_twice_as_fast() {
    // Measured: without anti-windup 18.8 % overshoot and 6.72 s 2 %-settling; back-calculation
    // with the default K_b = I/P = 5 s⁻¹: 5.1 % and 3.00 s. Required: both ≥ 2× smaller.
    let (os_none, ts_none) = windup_case(AntiWindup::None);
    let (os_bc, ts_bc) = windup_case(AntiWindup::BackCalculation { gain_per_s: None });
    assert!(os_none >= 2.0 * os_bc, "overshoot {os_none} vs {os_bc}");
    assert!(ts_none >= 2.0 * ts_bc, "settling {ts_none} vs {ts_bc}");
}

#[test]
fn clamping_recovers_at_least_twice_as_fast() {
    // Measured: clamping gives 4.6 % overshoot and 2.97 s settling (vs 18.8 %, 6.72 s).
    let (os_none, ts_none) = windup_case(AntiWindup::None);
    let (os_cl, ts_cl) = windup_case(AntiWindup::Clamping);
    assert!(os_none >= 2.0 * os_cl, "overshoot {os_none} vs {os_cl}");
    assert!(ts_none >= 2.0 * ts_cl, "settling {ts_none} vs {ts_cl}");
}

#[test]
fn saturation_state_is_reported() {
    let mut cfg = PidConfig::new(PidGains::new(10.0, 0.0, 0.0), 0.01);
    cfg.limits = OutputLimits::new(-1.0, 2.0).unwrap();
    let mut pid = Pid::new(&cfg).unwrap();
    assert_eq!(pid.update(1.0, 0.0), 2.0);
    assert_eq!(pid.saturation(), Saturation::Upper);
    assert_eq!(pid.update(-1.0, 0.0), -1.0);
    assert_eq!(pid.saturation(), Saturation::Lower);
    assert_eq!(pid.update(0.05, 0.0), 0.5);
    assert_eq!(pid.saturation(), Saturation::Unsaturated);
    pid.reset();
    assert_eq!(pid.last_output(), 0.0);
}

#[test]
fn rate_limit_bounds_every_output_step() {
    // 100 V/s at T = 1 ms: |u_k − u_{k−1}| ≤ 0.1 V, so a step demand of 10 V takes 100 samples.
    let mut cfg = PidConfig::new(PidGains::new(10.0, 0.0, 0.0), 1e-3);
    cfg.rate_limit_per_s = Some(100.0);
    let mut pid = Pid::new(&cfg).unwrap();
    let mut last = 0.0;
    for k in 0..99 {
        let u = pid.update(1.0, 0.0);
        assert!((u - last).abs() <= 0.1 + 1e-12, "k = {k}");
        assert_eq!(pid.saturation(), Saturation::RateLimited);
        last = u;
    }
    pid.update(1.0, 0.0);
    assert!((pid.update(1.0, 0.0) - 10.0).abs() < 1e-9);
    assert_eq!(pid.saturation(), Saturation::Unsaturated);
}

#[test]
fn default_back_calculation_gain_follows_astrom_hagglund() {
    // T_t = √(T_i·T_d) = √((P/I)(D/P)) = √(D/I) ⇒ K_b = √(I/D); without D, T_t = T_i ⇒ K_b = I/P.
    assert!(
        (PidConfig::new(PidGains::new(0.424, 0.724, 0.512), 1e-3).back_calculation_gain_per_s()
            - (0.724f64 / 0.512).sqrt())
        .abs()
            < 1e-15
    );
    assert!(
        (PidConfig::new(PidGains::new(2.0, 3.0, 0.0), 1e-3).back_calculation_gain_per_s() - 1.5).abs()
            < 1e-15
    );
}

#[test]
fn unstable_forward_euler_filter_is_rejected() {
    // Forward Euler puts the filter pole at 1 − N·T: N·T ≥ 2 is outside the unit circle.
    let mut cfg = PidConfig::new(PidGains::new(1.0, 1.0, 1.0), 0.01);
    cfg.derivative = Derivative::Filtered {
        n_rad_s: 250.0,
        method: IntegrationMethod::ForwardEuler,
    };
    assert!(matches!(
        Pid::new(&cfg),
        Err(ControlError::InvalidParameter { .. })
    ));
    cfg.derivative = Derivative::Filtered {
        n_rad_s: 250.0,
        method: IntegrationMethod::Trapezoidal,
    };
    assert!(Pid::new(&cfg).is_ok());
}

#[test]
fn controllers_are_clone_and_send() {
    fn assert_traits<T: Clone + Send + 'static>() {}
    assert_traits::<Pid>();
    assert_traits::<quell_control::controller::Ppf>();
    assert_traits::<quell_control::controller::VelocityFeedback>();
}
