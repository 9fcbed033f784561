//! The device and the controller runtime over 127.0.0.1, on a synthetic rig with a known
//! plant: one mode at 5 Hz, ζ = 0.05 (uncontrolled 3 % settling ≈ ln(1/0.03)/(ζω) = 2.2 s), a
//! derivative feedback that adds damping. References nobody tuned: the same rig, the same PID
//! and the same free test simulated offline by `quell_rig::protocol::run_test` (no network),
//! and the uncontrolled run. Every run checks, on the device's side from what it received,
//! that no command left the window or exceeded the slew limit and that no sample was answered
//! twice. Each run lasts 1.6 s of real time. The stop flag (what Ctrl-C raises) ramps to the
//! safe value as a trip does.

use std::net::UdpSocket;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

use quell_control::controller::{Controller, Pid, PidConfig, PidGains};
use quell_ident::record::{Format, parse_record};
use quell_live::device::{DeviceConfig, DeviceReport, Faults, describe, serve};
use quell_live::runtime::{self, Ending, Log, RuntimeConfig, RuntimeReport};
use quell_live::safety::{SafetyConfig, Trip};
use quell_rig::protocol::{TestKind, evaluate, run_test};

mod common;
use common::rig;

const TEST: TestKind = TestKind::Free {
    excite_cycles: 4,
    record_s: 1.6,
};

fn pid() -> Pid {
    let spec = PidConfig::trapezoidal(PidGains::new(0.0, 0.0, 0.008), 100.0, 1e-3);
    Pid::new(&spec).unwrap()
}

/// Settling time [s] of the offline free test with `controller` over a record of `record_s`.
fn offline_settling(controller: Option<&mut dyn Controller>, record_s: f64) -> f64 {
    let test = TestKind::Free {
        excite_cycles: 4,
        record_s,
    };
    let record = run_test(&mut rig(), &test, controller).unwrap();
    let metrics = evaluate(&record, &Default::default()).unwrap();
    metrics.settling.unwrap().time_s.expect("settles")
}

struct Outcome {
    device: DeviceReport,
    runtime: RuntimeReport,
    log: String,
}

/// One loopback run at a time: each is a real-time loop, and the machine has two cores.
static SERIAL: Mutex<()> = Mutex::new(());

fn loopback(faults: Faults, safety: SafetyConfig) -> Outcome {
    loopback_stopped_after(faults, safety, None)
}

/// As [`loopback`], with the runtime's stop flag (what Ctrl-C sets) raised `stop_after_s`
/// seconds after the loop starts, if given.
fn loopback_stopped_after(faults: Faults, safety: SafetyConfig, stop_after_s: Option<f64>) -> Outcome {
    let _one_at_a_time = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let device_socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    let address = device_socket.local_addr().unwrap();
    let rig = rig();
    let description = describe("synthetic", &rig, &[(-500.0, 1500.0)]);
    let config = DeviceConfig {
        faults,
        wait_s: 5.0,
        check_slew_v_per_s: Some(safety.slew_v_per_s),
    };
    let d = description.clone();
    let device = thread::spawn(move || serve(&device_socket, rig, &TEST, &d, &config).unwrap());
    let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
    socket.connect(address).unwrap();
    let described = runtime::connect(&socket, 5.0).unwrap();
    assert_eq!(described, description);
    let mut controller = pid();
    let mut log_bytes = Vec::new();
    let config = RuntimeConfig {
        safety,
        duration_s: None,
    };
    let runtime = {
        let mut log = Log::new(&mut log_bytes);
        let stop = AtomicBool::new(false);
        thread::scope(|scope| {
            if let Some(after_s) = stop_after_s {
                let stop = &stop;
                scope.spawn(move || {
                    thread::sleep(Duration::from_secs_f64(after_s));
                    stop.store(true, Ordering::SeqCst);
                });
            }
            runtime::run(&socket, &described, &mut controller, &config, &mut log, &stop).unwrap()
        })
    };
    let device = device.join().unwrap();
    assert_eq!(device.window_violations, 0, "a command outside the window");
    assert_eq!(device.slew_violations, 0, "a command beyond the slew limit");
    assert_eq!(device.repeated_answers, 0, "two commands for one sample");
    assert!(device.max_step_v <= 1.0 + 1e-12);
    Outcome {
        device,
        runtime,
        log: String::from_utf8(log_bytes).unwrap(),
    }
}

/// The settings of the runs that must not trip: the watchdog and the gap limit widened to
/// 200 ms / 200 samples, because this shared, non-real-time test machine (two cores, parallel
/// builds) can deschedule a thread for tens of milliseconds; the trip tests keep the defaults.
fn tolerant() -> SafetyConfig {
    SafetyConfig {
        watchdog_s: 0.2,
        max_gap: 200,
        ..SafetyConfig::default()
    }
}

fn settling(o: &Outcome) -> f64 {
    let m = o.device.metrics.as_ref().expect("the device ran to the end");
    m.settling
        .as_ref()
        .unwrap()
        .time_s
        .expect("settles within the record")
}

/// After a trip: the ramp reached the safe value (0 V) within the configured 50 ms (+ the
/// runtime's sleep granularity), the log parses as a CSV record with a time column.
fn assert_tripped_safely(o: &Outcome) {
    assert!(
        matches!(o.runtime.ending, Ending::Tripped(_)),
        "{:?}",
        o.runtime.ending
    );
    let (t_last, last) = o.runtime.ramp.last().expect("a ramp was sent");
    assert_eq!(last, &vec![0.0]);
    assert_eq!(o.runtime.ramp.len(), 50);
    assert!(*t_last < 0.05 + 0.01, "ramp took {t_last} s");
    assert!(o.log.contains("# trip: "), "the log names the trip");
    assert!(o.log.contains("# end: "), "the log ends with its statistics");
    let rows = o.log.lines().filter(|l| !l.starts_with('#'));
    assert!(
        rows.clone().all(|l| !l.to_lowercase().contains("nan")),
        "no NaN in the data rows"
    );
    assert!(rows.count() > 500);
    let record = parse_record(o.log.as_bytes(), Format::Csv).expect("the log parses");
    assert!(record.channels[0].samples.len() > 500);
}

#[test]
fn nominal_loop_reproduces_the_offline_simulation() {
    let o = loopback(Faults::default(), tolerant());
    assert_eq!(o.runtime.ending, Ending::DeviceDone);
    let reference = offline_settling(Some(&mut pid()), 1.6);
    let live = settling(&o);
    // The criterion: within 10 % of the simulated settling time.
    assert!(
        (live - reference).abs() <= 0.10 * reference,
        "live {live} s, offline {reference} s"
    );
    let m = o.device.metrics.as_ref().unwrap();
    let offline = evaluate(
        &run_test(&mut rig(), &TEST, Some(&mut pid())).unwrap(),
        &Default::default(),
    )
    .unwrap();
    assert!(
        (m.peak_actuator_deviation_v - offline.peak_actuator_deviation_v).abs()
            <= 0.05 * offline.peak_actuator_deviation_v
    );
    eprintln!(
        "nominal: live settling {live:.4} s, offline {reference:.4} s; peak {:.2} V vs {:.2} V; round trip p99 {:.0} us, latency p99 {:.0} us, late {}",
        m.peak_actuator_deviation_v,
        offline.peak_actuator_deviation_v,
        1e6 * o.device.round_trip.p99_s,
        1e6 * o.runtime.latency.p99_s,
        o.runtime.late
    );
}

#[test]
fn loss_and_jitter_still_damp() {
    let faults = Faults {
        drop: 0.05,
        jitter_s: 0.002,
        seed: 7,
        ..Faults::default()
    };
    let o = loopback(faults, tolerant());
    assert_eq!(o.runtime.ending, Ending::DeviceDone);
    let uncontrolled = offline_settling(None, 6.0);
    let live = settling(&o);
    assert!(
        live <= 0.5 * uncontrolled,
        "live {live} s, uncontrolled {uncontrolled} s"
    );
    assert!(
        o.device.frames_dropped > 30,
        "{} dropped",
        o.device.frames_dropped
    );
    assert!(o.runtime.lost >= o.device.frames_dropped, "losses counted");
    eprintln!(
        "loss+jitter: settling {live:.3} s vs uncontrolled {uncontrolled:.3} s; dropped {}, lost {}, stale {}, late {}",
        o.device.frames_dropped, o.runtime.lost, o.runtime.stale, o.runtime.late
    );
}

#[test]
fn duplicates_and_reorders_never_answer_a_sample_twice() {
    let faults = Faults {
        duplicate: 0.2,
        reorder: 0.2,
        seed: 3,
        ..Faults::default()
    };
    let o = loopback(faults, tolerant());
    assert_eq!(o.runtime.ending, Ending::DeviceDone);
    assert!(o.runtime.stale > 100, "{} stale", o.runtime.stale);
    assert_eq!(o.runtime.commands, o.runtime.frames);
}

#[test]
fn a_stall_trips_the_watchdog_and_ramps_to_safe() {
    let faults = Faults {
        stall_at_s: Some(1.0),
        stall_s: 0.05,
        ..Faults::default()
    };
    let o = loopback(faults, SafetyConfig::default());
    assert!(matches!(o.runtime.ending, Ending::Tripped(Trip::NoFrame { .. })));
    assert_tripped_safely(&o);
    // The device, back from its stall, received the whole ramp.
    assert_eq!(o.device.last_command, Some(vec![0.0]));
}

#[test]
fn a_nan_sample_trips_and_ramps_to_safe() {
    let faults = Faults {
        nan_at_s: Some(1.0),
        ..Faults::default()
    };
    let o = loopback(faults, SafetyConfig::default());
    assert!(matches!(
        o.runtime.ending,
        Ending::Tripped(Trip::NonFinite { seq: 1000, .. })
    ));
    assert_tripped_safely(&o);
    assert_eq!(o.device.last_command, Some(vec![0.0]));
}

#[test]
fn the_device_exiting_trips_and_ramps_to_safe() {
    let faults = Faults {
        exit_at_s: Some(1.0),
        ..Faults::default()
    };
    let o = loopback(faults, SafetyConfig::default());
    assert!(o.device.exited_early);
    assert!(matches!(o.runtime.ending, Ending::Tripped(Trip::NoFrame { .. })));
    assert_tripped_safely(&o);
}

#[test]
fn a_stop_request_ramps_to_safe_like_a_trip() {
    // What Ctrl-C does to `quell control`: the handler raises the stop flag.
    let o = loopback_stopped_after(Faults::default(), tolerant(), Some(1.0));
    assert!(matches!(o.runtime.ending, Ending::Tripped(Trip::Interrupted)));
    assert_tripped_safely(&o);
    assert_eq!(o.device.last_command, Some(vec![0.0]));
}
