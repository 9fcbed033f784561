//! The sampled closed loop (`analyze_loop`) against closed forms: the poles of a ZOH-sampled
//! oscillator under proportional feedback (characteristic polynomial derived by hand), the
//! damping added and removed by velocity feedback on a two-mode plant (first-order modal
//! perturbation), and the margins of a textbook loop in the fast-sampling limit.

use nalgebra::DMatrix;
use quell_control::analysis::{SampledPlant, analyze_loop, margins};
use quell_control::controller::{Derivative, IntegrationMethod, PidConfig, PidGains};
use quell_control::lti::{Discretization, StateSpace, TransferFunction};
use quell_control::poly::{self, C64};

fn gain(k: f64, t: f64) -> StateSpace {
    StateSpace::discrete(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, 1),
        DMatrix::zeros(1, 0),
        DMatrix::from_element(1, 1, k),
        t,
    )
    .unwrap()
}

/// G(s) = ω²/(s² + ω²), state [x, ẋ], output x.
fn undamped_oscillator(w: f64) -> StateSpace {
    StateSpace::continuous(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, 0.0]),
        DMatrix::from_column_slice(2, 1, &[0.0, w * w]),
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
}

fn sorted(mut p: Vec<C64>) -> Vec<C64> {
    p.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    p
}

fn assert_same_poles(found: Vec<C64>, expected: Vec<C64>) {
    assert_eq!(found.len(), expected.len());
    for (f, e) in sorted(found).iter().zip(sorted(expected)) {
        assert!((f - e).norm() < 1e-9, "pole {f} vs closed form {e}");
    }
}

#[test]
fn p_feedback_on_a_sampled_oscillator_has_the_hand_derived_poles() {
    // ZOH of ω²/(s² + ω²) at T: G(z) = (1 − c)(z + 1)/(z² − 2cz + 1), c = cos ωT (Franklin,
    // Powell & Workman, Digital Control, table of ZOH equivalents). With u = −k·y and no delay,
    // 1 + kG = 0 gives z² + (k(1 − c) − 2c)z + 1 + k(1 − c) = 0, so |z|² = 1 + k(1 − c) > 1:
    // the hold's half-sample lag destabilises an undamped mode under position feedback. With
    // one sample of delay: z³ − 2cz² + (1 + k(1 − c))z + k(1 − c) = 0.
    let (w, t, k) = (2.0 * std::f64::consts::PI * 5.0, 0.01, 0.8);
    let c = (w * t).cos();
    let a1 = k * (1.0 - c) - 2.0 * c;
    let a0 = 1.0 + k * (1.0 - c);
    let disc = C64::new(a1 * a1 - 4.0 * a0, 0.0).sqrt();
    let quadratic = vec![(-a1 + disc) / 2.0, (-a1 - disc) / 2.0];
    let plant = undamped_oscillator(w);
    let none = analyze_loop(&plant, &gain(k, t), 0).unwrap();
    assert_same_poles(none.poles.clone(), quadratic.clone());
    assert!(!none.is_stable());
    assert!((none.spectral_radius() - a0.sqrt()).abs() < 1e-12);
    // The tracked mode is the upper root; its damping from s = ln(z)/T is negative.
    let mode = none.modes[0];
    let upper = quadratic.into_iter().find(|p| p.im > 0.0).unwrap();
    assert!((mode.closed_loop.pole - upper).norm() < 1e-9);
    let s = upper.ln() / t;
    assert!((mode.closed_loop.damping_ratio - (-s.re / s.norm())).abs() < 1e-12);
    assert!((mode.closed_loop.frequency_hz - s.norm() / (2.0 * std::f64::consts::PI)).abs() < 1e-9);
    assert!(mode.open_loop.damping_ratio.abs() < 1e-12);
    assert_eq!(none.spillover(1e-6).len(), 1);

    let cubic = poly::roots(&[1.0, -2.0 * c, 1.0 + k * (1.0 - c), k * (1.0 - c)]).unwrap();
    let delayed = analyze_loop(&plant, &gain(k, t), 1).unwrap();
    assert_same_poles(delayed.poles, cubic);
}

/// Two modes in modal coordinates [η₁, η₂, η̇₁, η̇₂]: η̈ᵢ + 2ζᵢωᵢη̇ᵢ + ωᵢ²ηᵢ = bᵢu, y = Σcᵢηᵢ.
fn two_modes(w: [f64; 2], zeta: [f64; 2], b: [f64; 2], c: [f64; 2]) -> StateSpace {
    let mut a = DMatrix::zeros(4, 4);
    for i in 0..2 {
        a[(i, 2 + i)] = 1.0;
        a[(2 + i, i)] = -w[i] * w[i];
        a[(2 + i, 2 + i)] = -2.0 * zeta[i] * w[i];
    }
    StateSpace::continuous(
        a,
        DMatrix::from_column_slice(4, 1, &[0.0, 0.0, b[0], b[1]]),
        DMatrix::from_row_slice(1, 4, &[c[0], c[1], 0.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap()
}

#[test]
fn velocity_feedback_adds_and_spills_damping_as_the_modal_perturbation_predicts() {
    // u = −g·ẏ on uncoupled modes changes each damping ratio by Δζᵢ = g·bᵢcᵢ/(2ωᵢ) to first
    // order (Preumont, Vibration Control of Active Structures, §13 on spillover): a mode whose
    // actuator and sensor participations have opposite signs loses damping. The derivative is
    // Simulink's filtered one at T = 0.1 ms, N = 5000 rad/s: its phase lag ω(T/2 + 1/N) ≤
    // 0.024 rad scales the damping term by cos ≥ 0.9997, and the modal coupling is of second
    // order (g²bc/(ω₂² − ω₁²) relative), so 2 % on each change covers both.
    let two_pi = 2.0 * std::f64::consts::PI;
    let (w, zeta) = ([two_pi * 2.0, two_pi * 15.0], [0.01, 0.01]);
    let (b, c) = ([1.0, 1.0], [1.0, -1.0]);
    let g = 0.04 * w[0];
    let t = 1e-4;
    let mut pid = PidConfig::new(PidGains::new(0.0, 0.0, g), t);
    pid.derivative = Derivative::Filtered {
        n_rad_s: 5000.0,
        method: IntegrationMethod::BackwardEuler,
    };
    let controller = pid.discrete_tf().unwrap().to_ss().unwrap();
    let result = analyze_loop(&two_modes(w, zeta, b, c), &controller, 0).unwrap();
    assert!(result.is_stable());
    assert_eq!(result.modes.len(), 2);
    for i in 0..2 {
        let expected = g * b[i] * c[i] / (2.0 * w[i]);
        let change = result.modes[i].damping_change();
        assert!(
            (change - expected).abs() < 0.02 * expected.abs(),
            "mode {}: Δζ = {change}, first order {expected}",
            i + 1
        );
        assert!((result.modes[i].open_loop.damping_ratio - zeta[i]).abs() < 1e-9);
    }
    let spilled = result.spillover(1e-4);
    assert_eq!(spilled.len(), 1);
    assert!((spilled[0].open_loop.frequency_hz - 15.0).abs() < 1e-6);
}

#[test]
fn margins_approach_the_continuous_loop_with_the_hold_and_delay_lag() {
    // L(s) = 2/(s + 1)³: phase crossover at ω = √3 where |L| = 2/8, so GM = 4 (12.041 dB);
    // gain crossover at ω_c = √(2^{2/3} − 1), PM = 180° − 3·atan(ω_c). Sampled with a ZOH and d
    // samples of delay, the loop gains the lag ω(d + ½)T with an error O((ωT)²) (Franklin,
    // Powell & Workman §4.3), so PM_d = PM − ω_c(d + ½)T.
    let plant = TransferFunction::continuous(vec![1.0], vec![1.0, 3.0, 3.0, 1.0])
        .unwrap()
        .to_ss()
        .unwrap();
    let wc = (2f64.powf(2.0 / 3.0) - 1.0).sqrt();
    let pm_continuous = 180.0 - 3.0 * wc.atan().to_degrees();
    for t in [1e-4, 1e-2] {
        let m = analyze_loop(&plant, &gain(2.0, t), 1).unwrap().margins;
        let pm = m.phase_margin().unwrap();
        let expected = pm_continuous - (wc * 1.5 * t).to_degrees();
        assert!(
            (pm.margin - expected).abs() < 0.01,
            "T = {t}: PM {} vs {expected}",
            pm.margin
        );
        assert!((pm.frequency_rad_s - wc).abs() < 1e-3);
    }
    let m = analyze_loop(&plant, &gain(2.0, 1e-4), 1).unwrap().margins;
    assert!((m.gain_margin_db().unwrap() - 20.0 * 4f64.log10()).abs() < 0.01);
    assert!((m.gain_margin().unwrap().frequency_rad_s - 3f64.sqrt()).abs() < 1e-3);
}

#[test]
fn margins_agree_with_the_transfer_function_path() {
    // The same discrete loop through polynomials: 2·z⁻¹·G_zoh(z) with the existing `margins`.
    let t = 0.05;
    let g = TransferFunction::continuous(vec![1.0], vec![1.0, 3.0, 3.0, 1.0]).unwrap();
    let loop_tf = g
        .c2d(t, Discretization::Zoh)
        .unwrap()
        .series(&TransferFunction::discrete(vec![2.0], vec![1.0, 0.0], t).unwrap())
        .unwrap();
    let reference = margins(&loop_tf).unwrap();
    let found = analyze_loop(&g.to_ss().unwrap(), &gain(2.0, t), 1)
        .unwrap()
        .margins;
    let (a, b) = (found.phase_margin().unwrap(), reference.phase_margin().unwrap());
    assert!((a.margin - b.margin).abs() < 1e-6 && (a.frequency_rad_s - b.frequency_rad_s).abs() < 1e-6);
    let (a, b) = (found.gain_margin().unwrap(), reference.gain_margin().unwrap());
    assert!((a.margin - b.margin).abs() < 1e-6 && (a.frequency_rad_s - b.frequency_rad_s).abs() < 1e-6);
}

#[test]
fn a_sampled_plant_gives_the_poles_and_margins_of_the_full_analysis() {
    // SampledPlant precomputes the plant's response once; with a PID (integrator, filtered
    // derivative) on two modes of opposite sign behind one sample of delay, its closed-loop
    // poles and margins equal analyze_loop's (the reference, tested above against closed forms).
    let t = 1e-3;
    let plant = two_modes([14.8, 91.6], [0.023, 0.01], [3e-3, -2e-3], [1.0, 0.3]);
    let mut pid = PidConfig::new(PidGains::new(0.8, 0.5, 0.06), t);
    pid.derivative = Derivative::Filtered {
        n_rad_s: 150.0,
        method: IntegrationMethod::Trapezoidal,
    };
    pid.integrator = IntegrationMethod::Trapezoidal;
    let tf = pid.discrete_tf().unwrap();
    let reference = analyze_loop(&plant, &tf.to_ss().unwrap(), 1).unwrap();
    let (poles, margins) = SampledPlant::new(&plant, t, 1)
        .unwrap()
        .poles_and_margins(&tf)
        .unwrap();
    assert_same_poles(poles, reference.poles.clone());
    let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() < 1e-6 * b.abs().max(1.0),
        (None, None) => true,
        _ => false,
    };
    assert!(
        close(margins.gain_margin_db(), reference.margins.gain_margin_db()),
        "{:?} vs {:?}",
        margins.gain_margin_db(),
        reference.margins.gain_margin_db()
    );
    assert!(
        close(margins.phase_margin_deg(), reference.margins.phase_margin_deg()),
        "{:?} vs {:?}",
        margins.phase_margin_deg(),
        reference.margins.phase_margin_deg()
    );
    assert!(reference.margins.gain_margin_db().is_some() || reference.margins.phase_margin_deg().is_some());
}
