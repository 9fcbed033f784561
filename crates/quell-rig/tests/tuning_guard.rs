//! The tuner's closed-loop guard: its violation against the formula written out by hand, and
//! the GA with the guard on two modes of opposite modal sign (the second spills over under
//! derivative action) returning a PID whose sampled loop meets the limits the guard was given.

mod common;

use quell_rig::plant::{ModalModel, ModeSpec};
use quell_rig::protocol::TestKind;
use quell_rig::rig::{LoopSummary, ModeDamping, loop_plant};
use quell_rig::tuning::{
    GaConfig, InitialPidConfig, LoopGuard, LoopLimits, TuningPlant, TuningTests, initial_pid, tune_pid_ga,
};

fn mode(f: f64, zeta: f64, actuator: f64, exciter: f64, laser: f64) -> ModeSpec {
    ModeSpec {
        frequency_hz: f,
        damping_ratio: zeta,
        input_gain: vec![actuator, exciter],
        laser_gain_m: laser,
        sensor_gain_v: vec![200.0],
    }
}

fn summary(stable: bool, radius: f64, gm: Option<f64>, pm: Option<f64>) -> LoopSummary {
    LoopSummary {
        stable,
        spectral_radius: radius,
        gain_margin_db: gm,
        phase_margin_deg: pm,
        modes: vec![
            ModeDamping {
                open_frequency_hz: 2.0,
                open_damping_ratio: 0.02,
                closed_frequency_hz: 2.0,
                closed_damping_ratio: 0.05,
            },
            ModeDamping {
                open_frequency_hz: 14.0,
                open_damping_ratio: 0.02,
                closed_frequency_hz: 14.0,
                closed_damping_ratio: 0.01,
            },
        ],
    }
}

#[test]
fn violation_sums_the_shortfalls_as_written() {
    // Each missed limit costs 1 + its relative shortfall. Mode 2 loses half its damping:
    // 1 + (0.5 − 0.2) over the tolerance; GM 3 of 6 dB: 1 + 0.5; PM 15 of 30°: 1 + 0.5; mode 1
    // gains damping: 0. Total 4.3.
    let limits = LoopLimits {
        min_gain_margin_db: 6.0,
        min_phase_margin_deg: 30.0,
        damping_loss_tolerance: 0.2,
        penalty: 1000.0,
    };
    let s = summary(true, 0.999, Some(3.0), Some(15.0));
    assert!(
        (limits.violation(&s) - 4.3).abs() < 1e-12,
        "{}",
        limits.violation(&s)
    );
    // Tolerance 1: the loss is not penalised.
    let lenient = LoopLimits {
        damping_loss_tolerance: 1.0,
        ..limits
    };
    assert!((lenient.violation(&s) - 3.0).abs() < 1e-12);
    // A limit met exactly costs nothing; missed by a hair, at least 1.
    let at_limit = summary(true, 0.999, Some(6.0), Some(30.0));
    assert_eq!(lenient.violation(&at_limit), 0.0);
    let hair = summary(true, 0.999, Some(6.0 - 1e-9), Some(30.0));
    assert!(lenient.violation(&hair) >= 1.0);
    // Unstable with spectral radius 1.01: 1 + 100·0.01 more; infinite GM and no gain
    // crossover add nothing.
    let u = summary(false, 1.01, None, None);
    assert!(
        (lenient.violation(&u) - 2.0).abs() < 1e-12,
        "{}",
        lenient.violation(&u)
    );
    for bad in [-0.1, 1.5, f64::NAN] {
        let l = LoopLimits {
            damping_loss_tolerance: bad,
            ..limits
        };
        assert!(l.validate().is_err(), "{bad}");
    }
}

#[test]
fn the_guarded_ga_meets_its_margins_on_two_modes_of_opposite_sign() {
    let modes = vec![
        mode(2.36, 0.023, 3e-5, 2e-4, 1.0),
        mode(7.70, 0.01, -2e-5, 1e-4, 0.3),
    ];
    let rig = common::modal_rig(modes.clone(), 0.0);
    let plant = ModalModel { modes }.to_state_space().unwrap();
    let free = TestKind::Free {
        excite_cycles: 10,
        record_s: 10.0,
    };
    let init = initial_pid(&rig, &free, &InitialPidConfig::default()).unwrap();
    let guard = LoopGuard::new(
        loop_plant(rig.config(), &plant).unwrap(),
        rig.sample_time_s(),
        rig.config().daq.delay_samples,
        LoopLimits::default(),
    )
    .unwrap();
    let ga = GaConfig {
        population: 12,
        generations: 8,
        seed: 5,
        ..GaConfig::default()
    };
    let plants = [TuningPlant {
        rig,
        guard: Some(guard.clone()),
    }];
    let tuned = tune_pid_ga(
        &plants,
        &TuningTests::free(free),
        &init.config,
        init.gains,
        &ga,
        &|_, _, _| {},
    )
    .unwrap();
    let s = guard.summary(&tuned.pid_config(&init.config)).unwrap();
    eprintln!("guarded GA: {:?} → {s:?}", tuned.gains);
    assert!(s.stable);
    assert!(s.gain_margin_db.is_none_or(|gm| gm >= 6.0), "{s:?}");
    assert!(s.phase_margin_deg.is_none_or(|pm| pm >= 30.0), "{s:?}");
    // The tuned PID still damps the first mode.
    assert!(s.modes[0].closed_damping_ratio > 0.023, "{s:?}");
}
