//! Rig configuration errors name their key and value; named controllers build; the free test
//! split at the release reproduces the whole run.

mod common;

use quell_control::controller::PidGains;
use quell_rig::plant::StateSpacePlant;
use quell_rig::protocol::{TestKind, excite_free, run_test};
use quell_rig::rig::{ControllerKind, ControllerSpec, DaqConfig, PidSpec, Rig, RigConfig};

fn plant(sample_time_s: f64) -> StateSpacePlant {
    common::modal_plant(vec![common::board_mode()], sample_time_s)
}

#[test]
fn an_unknown_controller_kind_is_rejected_by_key() {
    let err = "lqr-magic".parse::<ControllerKind>().unwrap_err();
    assert_eq!(err.key, "controller.kind");
    assert_eq!(err.value, "\"lqr-magic\"");
    assert!(err.reason.contains("velocity-feedback"));
    for name in ControllerKind::NAMES {
        assert!(name.parse::<ControllerKind>().is_ok());
    }
}

#[test]
fn a_plant_stepping_at_another_rate_than_the_daq_is_rejected_by_key() {
    let err = Rig::new(plant(2e-3), RigConfig::default()).unwrap_err();
    assert_eq!(err.config_key(), Some("rig.daq.sample_rate_hz"));
    let config = RigConfig {
        daq: DaqConfig {
            sample_rate_hz: 500.0,
            ..DaqConfig::default()
        },
        ..RigConfig::default()
    };
    assert!(Rig::new(plant(2e-3), config).is_ok());
}

#[test]
fn a_controller_at_another_sample_time_is_rejected_by_key() {
    let mut rig = Rig::new(plant(1e-3), RigConfig::default()).unwrap();
    let spec = ControllerSpec::VelocityFeedback {
        gain: 0.01,
        cutoff_rad_s: 200.0,
    };
    let mut c = spec.build(2e-3).unwrap().unwrap();
    let test = TestKind::Sine {
        duration_s: 1.0,
        drive_v: 1.0,
        frequency_hz: 2.0,
    };
    let err = run_test(&mut rig, &test, Some(c.as_mut())).unwrap_err();
    assert_eq!(err.config_key(), Some("controller.sample_time_s"));
}

#[test]
fn the_free_test_split_at_the_release_reproduces_the_whole_run() {
    // excite_free + finish must give the same record, bit for bit, as run_test (the tuner's
    // objective sees exactly the protocol's free test).
    let rig = Rig::new(plant(1e-3), RigConfig::default()).unwrap();
    let spec = ControllerSpec::Pid(PidSpec {
        gains: PidGains::new(0.1, 0.01, 0.03),
        filter_n_rad_s: 300.0,
        rolloff: None,
    });
    let test = TestKind::Free {
        excite_cycles: 5,
        record_s: 6.0,
    };
    let mut c1 = spec.build(1e-3).unwrap().unwrap();
    let whole = run_test(&mut rig.clone(), &test, Some(c1.as_mut())).unwrap();
    let mut c2 = spec.build(1e-3).unwrap().unwrap();
    let split = excite_free(&rig, &test)
        .unwrap()
        .finish(Some(c2.as_mut()))
        .unwrap();
    assert_eq!(whole, split);
    assert_eq!(spec.kind(), ControllerKind::Pid);
}

#[test]
fn a_pid_spec_keeps_its_flat_form_in_json() {
    // The form summary.json and `quell control --controller` use: the kind tag beside the gains
    // `kp`, `ki`, `kd`, the filter and the optional roll-off, all on one level.
    let spec = ControllerSpec::Pid(PidSpec {
        gains: PidGains::new(0.25, 0.5, 0.125),
        filter_n_rad_s: 300.0,
        rolloff: None,
    });
    let json = serde_json::to_value(spec).unwrap();
    assert_eq!(
        json,
        serde_json::json!({"kind": "pid", "kp": 0.25, "ki": 0.5, "kd": 0.125, "filter_n_rad_s": 300.0})
    );
    let back: ControllerSpec = serde_json::from_value(json).unwrap();
    assert_eq!(back, spec);
    let with_rolloff: ControllerSpec = serde_json::from_str(
        r#"{"kind": "pid", "kp": 1, "ki": 2, "kd": 3, "filter_n_rad_s": 40,
            "rolloff": {"frequency_hz": 50, "damping_ratio": 0.7}}"#,
    )
    .unwrap();
    let ControllerSpec::Pid(p) = with_rolloff else {
        panic!("a pid spec, got {with_rolloff:?}");
    };
    assert_eq!((p.gains, p.filter_n_rad_s), (PidGains::new(1.0, 2.0, 3.0), 40.0));
    assert_eq!(
        p.rolloff.map(|r| (r.frequency_hz, r.damping_ratio)),
        Some((50.0, 0.7))
    );
}
