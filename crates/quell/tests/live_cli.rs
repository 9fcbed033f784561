//! `quell rig serve` + `quell control` as processes over 127.0.0.1 on the embedded single
//! board: the device exits abruptly 3 s into its free test (0.9 s after the release), so the
//! controller's watchdog trips: `quell control` exits with the trip code 5 after ramping to the
//! safe value, its log is complete (statistics line) and `quell identify` reads it; the device
//! saw no command outside the window or beyond the slew limit. The study's tuned controller
//! over loopback reproduces the study's simulated free test. Also `quell control` against
//! nobody exits 2, and `quell export controller` writes compilable C.

use std::net::UdpSocket;
use std::process::{Command, Stdio};

fn quell() -> Command {
    Command::new(env!("CARGO_BIN_EXE_quell"))
}

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("quell-live-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `quell rig serve single-board --listen ADDR --check-slew 1000 --json` and `extra`, running.
fn spawn_device(address: &str, extra: &[&str]) -> std::process::Child {
    quell()
        .args(["rig", "serve", "single-board", "--listen", address])
        .args(["--check-slew", "1000", "--json"])
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

/// The device's report after it ended: it exited 0 and received no command outside the window,
/// beyond the slew limit or answering a sample twice.
fn clean_device_report(device: std::process::Child) -> serde_json::Value {
    let device = device.wait_with_output().unwrap();
    assert!(
        device.status.success(),
        "device: {}",
        String::from_utf8_lossy(&device.stderr)
    );
    let seen: serde_json::Value = serde_json::from_slice(&device.stdout).unwrap();
    assert_eq!(seen["window_violations"], 0);
    assert_eq!(seen["slew_violations"], 0);
    assert_eq!(seen["repeated_answers"], 0);
    seen
}

#[test]
fn device_exit_trips_the_controller_with_code_5_and_a_readable_log() {
    let dir = scratch("trip");
    let address = format!("127.0.0.1:{}", free_port());
    let device = spawn_device(&address, &["--exit-at", "3", "--wait-s", "30"]);
    let log = dir.join("log.csv");
    let control = quell()
        .args([
            "control",
            "--device",
            &address,
            "--pid",
            "0.2,0.0,0.0175,300",
            "--connect-s",
            "30",
            "--json",
        ])
        .arg("--log")
        .arg(&log)
        .output()
        .unwrap();
    let report = clean_device_report(device);
    assert_eq!(report["exited_early"], true);
    assert_eq!(
        control.status.code(),
        Some(5),
        "{}",
        String::from_utf8_lossy(&control.stderr)
    );
    let stderr = String::from_utf8_lossy(&control.stderr);
    assert!(stderr.contains("no valid frame"), "{stderr}");
    let stats: serde_json::Value = serde_json::from_slice(&control.stdout).unwrap();
    let ramp = stats["ramp"].as_array().unwrap();
    assert_eq!(ramp.last().unwrap()["outputs"], serde_json::json!([0.0]));
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.lines().last().unwrap().starts_with("# end: tripped"));
    let identify = quell().arg("identify").arg(&log).arg("--json").output().unwrap();
    assert_ne!(
        identify.status.code(),
        Some(2),
        "identify could not read the log: {}",
        String::from_utf8_lossy(&identify.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_device_is_invalid_input() {
    let address = format!("127.0.0.1:{}", free_port());
    let out = quell()
        .args([
            "control",
            "--device",
            &address,
            "--pid",
            "1,0,0",
            "--connect-s",
            "0.3",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains(&address));
}

/// The tuned free test of a study's summary.json: settling time [s] and peak control voltage
/// [V], as the study's simulation found them.
fn study_free_test(summary: &serde_json::Value) -> (f64, f64) {
    let test = summary["tests"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["controller"] == "tuned_pid" && t["kind"]["kind"] == "free")
        .expect("the study ran the tuned PID's free test");
    let metrics = &test["metrics"];
    (
        metrics["settling"]["time_s"].as_f64().expect("it settled"),
        metrics["peak_control_v"].as_f64().unwrap(),
    )
}

/// The loopback acceptance: `quell run single-board` tunes the PID; `quell rig serve
/// single-board` (the same reduced plant, real time at 1 kS/s) and `quell control --controller
/// summary.json` run the free test over 127.0.0.1. The reference nobody tuned is the study's own
/// simulated free test with the same controller: settling time within 10 %, peak control
/// voltage within 5 % (the criteria). The watchdog is widened to 200 ms because the
/// test machine is shared and not real-time (a descheduled thread is not what is tested here);
/// the device checks every command it received against the window and the slew limit.
#[test]
fn study_tuned_controller_over_loopback_reproduces_the_simulated_free_test() {
    let dir = scratch("study");
    let out = dir.join("study");
    let study = quell()
        .args(["run", "single-board", "--no-confirm", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        study.status.success(),
        "quell run: {}",
        String::from_utf8_lossy(&study.stderr)
    );
    let summary_path = out.join("summary.json");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary_path).unwrap()).unwrap();
    let (simulated_settling, simulated_peak) = study_free_test(&summary);

    let address = format!("127.0.0.1:{}", free_port());
    let device = spawn_device(&address, &["--wait-s", "30"]);
    let control = quell()
        .args(["control", "--device", &address, "--connect-s", "30"])
        .args(["--watchdog-ms", "200", "--max-gap", "200", "--json"])
        .arg("--controller")
        .arg(&summary_path)
        .output()
        .unwrap();
    assert!(
        control.status.success(),
        "control: {}",
        String::from_utf8_lossy(&control.stderr)
    );
    let seen = clean_device_report(device);
    let live_settling = seen["settling_time_s"].as_f64().expect("settled live");
    let live_peak = seen["peak_control_v"].as_f64().unwrap();
    assert!(
        (live_settling - simulated_settling).abs() <= 0.10 * simulated_settling,
        "settling: live {live_settling} s, simulated {simulated_settling} s"
    );
    assert!(
        (live_peak - simulated_peak).abs() <= 0.05 * simulated_peak,
        "peak: live {live_peak} V, simulated {simulated_peak} V"
    );
    let stats: serde_json::Value = serde_json::from_slice(&control.stdout).unwrap();
    assert_eq!(stats["ending"]["kind"], "device-done");
    assert!(stats["frames"].as_u64().unwrap() > 17_000);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `quell rig serve --full`: the full nonlinear FE model as the device, for the first second of
/// the excitation (then the device exits and the controller trips, exit 5). Every frame came
/// from the model, the laser saw the exciter's motion, and the device saw no bad command.
#[test]
fn the_full_model_serves_as_a_device() {
    let dir = scratch("full");
    let log = dir.join("log.csv");
    let address = format!("127.0.0.1:{}", free_port());
    let device = spawn_device(&address, &["--full", "--exit-at", "1", "--wait-s", "60"]);
    let control = quell()
        .args(["control", "--device", &address, "--connect-s", "60"])
        .args(["--pid", "0.2,0.0,0.0175,300", "--watchdog-ms", "200", "--json"])
        .arg("--log")
        .arg(&log)
        .output()
        .unwrap();
    let seen = clean_device_report(device);
    assert_eq!(seen["exited_early"], true);
    assert_eq!(seen["samples"], 1000);
    assert_eq!(control.status.code(), Some(5));
    let record = std::fs::read_to_string(&log).unwrap();
    let laser: Vec<f64> = record
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .filter_map(|l| l.split(',').nth(1)?.parse().ok())
        .collect();
    assert!(laser.len() >= 900, "{} logged samples", laser.len());
    let swing = laser.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    eprintln!("full-model device: largest |laser| {swing} mm in the first second");
    // The laser noise is ~0.05 mm; the exciter drives the tip by millimetres within a second.
    assert!(
        swing > 1.0,
        "the laser saw the excitation: largest |reading| {swing} mm"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Ctrl-C (SIGINT) to `quell control` does what a trip does: the outputs ramp to the safe
/// value, the exit is the trip code 5 naming the interruption, and the log is complete and
/// readable by `quell identify`.
#[test]
fn ctrl_c_ramps_to_safe_and_exits_with_the_trip_code() {
    let dir = scratch("sigint");
    let log = dir.join("log.csv");
    let address = format!("127.0.0.1:{}", free_port());
    let device = spawn_device(&address, &["--exit-at", "6", "--wait-s", "30"]);
    let control = quell()
        .args(["control", "--device", &address, "--connect-s", "30"])
        .args(["--pid", "0.2,0.0,0.0175,300", "--watchdog-ms", "200", "--json"])
        .arg("--log")
        .arg(&log)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // `quell control` creates its log after it installs the Ctrl-C handler: wait for the log
    // (a loaded machine can take seconds to start the binary), then let the loop run a while.
    let started = std::time::Instant::now();
    while !log.exists() && started.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(log.exists(), "quell control never created its log");
    std::thread::sleep(std::time::Duration::from_secs(1));
    let signalled = Command::new("kill")
        .args(["-INT", &control.id().to_string()])
        .status()
        .unwrap();
    assert!(signalled.success());
    let control = control.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&control.stderr);
    assert_eq!(control.status.code(), Some(5), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    let stats: serde_json::Value = serde_json::from_slice(&control.stdout).unwrap();
    let ramp = stats["ramp"].as_array().unwrap();
    assert_eq!(ramp.last().unwrap()["outputs"], serde_json::json!([0.0]));
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.lines().last().unwrap().starts_with("# end: tripped"));
    let identify = quell().arg("identify").arg(&log).arg("--json").output().unwrap();
    assert_ne!(identify.status.code(), Some(2), "identify could not read the log");
    let seen = clean_device_report(device);
    assert_eq!(seen["last_command"], serde_json::json!([0.0]));
    let _ = std::fs::remove_dir_all(&dir);
}
