//! `quell rig serve SCENARIO --listen ADDR [--full] [faults…] [--json]`: the study's rig of a
//! scenario as a network device speaking the rig protocol (`docs/rig-protocol.md`): the reduced
//! plant (or with `--full` the full nonlinear model) stepped in real time at the DAQ rate
//! through the scenario's first free test, with injectable faults. Prints what the device saw (commands received and their checks against the window
//! and `--check-slew`, round trips, the free test's settling time and peak voltage).

use std::net::UdpSocket;

use anyhow::anyhow;
use quell_live::LiveError;
use quell_live::device::{DeviceConfig, DeviceReport, Faults, describe, serve};
use quell_rig::protocol::TestKind;
use quell_rig::rig::RigError;
use quell_scenario::Role;
use quell_study::job::study_rig;
use serde_json::json;

use crate::exit::{Failure, Outcome};

/// Arguments of `quell rig`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: RigCommand,
}

#[derive(Debug, clap::Subcommand)]
enum RigCommand {
    /// Serve the scenario's rig as a device on a UDP address.
    Serve(ServeArgs),
}

/// Arguments of `quell rig serve`.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// Scenario file, or the name of an embedded scenario.
    scenario: String,
    /// UDP address to listen on, e.g. 127.0.0.1:47000.
    #[arg(long, value_name = "ADDR")]
    listen: String,
    /// Step the full nonlinear FE model instead of the reduced plant (the study's confirmation
    /// model; it must step faster than the DAQ rate, or frames arrive late).
    #[arg(long)]
    full: bool,
    /// Longest wait for the controller's hello \[s\].
    #[arg(long, default_value_t = 60.0, value_name = "S")]
    wait_s: f64,
    /// Check every command received against this slew limit [DAQ V/s].
    #[arg(long, value_name = "V_PER_S")]
    check_slew: Option<f64>,
    /// Probability of dropping each frame.
    #[arg(long, default_value_t = 0.0, value_name = "P")]
    drop: f64,
    /// Delay of every frame \[ms\].
    #[arg(long, default_value_t = 0.0, value_name = "MS")]
    delay_ms: f64,
    /// Extra uniform delay of every frame, 0 … J \[ms\].
    #[arg(long, default_value_t = 0.0, value_name = "J")]
    jitter_ms: f64,
    /// Stall (no sampling, sending or receiving) at this device time \[s\] …
    #[arg(long, value_name = "S", requires = "stall_ms")]
    stall_at: Option<f64>,
    /// … for this long \[ms\].
    #[arg(long, default_value_t = 0.0, value_name = "MS")]
    stall_ms: f64,
    /// Send a NaN laser reading at this device time \[s\].
    #[arg(long, value_name = "S")]
    nan_at: Option<f64>,
    /// Probability of sending a frame twice.
    #[arg(long, default_value_t = 0.0, value_name = "P")]
    duplicate: f64,
    /// Probability of holding a frame back behind the next one.
    #[arg(long, default_value_t = 0.0, value_name = "P")]
    reorder: f64,
    /// Exit abruptly (no last frame) at this device time \[s\].
    #[arg(long, value_name = "S")]
    exit_at: Option<f64>,
    /// Seed of the random faults.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Outcome {
    match args.command {
        RigCommand::Serve(a) => run_serve(a),
    }
}

fn run_serve(args: ServeArgs) -> Outcome {
    let faults = Faults {
        drop: args.drop,
        delay_s: 1e-3 * args.delay_ms,
        jitter_s: 1e-3 * args.jitter_ms,
        duplicate: args.duplicate,
        reorder: args.reorder,
        stall_at_s: args.stall_at,
        stall_s: 1e-3 * args.stall_ms,
        nan_at_s: args.nan_at,
        exit_at_s: args.exit_at,
        seed: args.seed,
    };
    faults.validate().map_err(|e| Failure::input(anyhow!(e)))?;
    if !(args.wait_s.is_finite() && args.wait_s > 0.0) {
        return Err(Failure::input(anyhow!("--wait-s = {}: must be > 0", args.wait_s)));
    }
    let scenario = super::scenarios::load(&args.scenario)?;
    let rig = study_rig(&scenario).map_err(super::run::job_failure)?;
    let test = rig
        .tests
        .iter()
        .find(|t| matches!(t, TestKind::Free { .. }))
        .copied()
        .ok_or_else(|| Failure::input(anyhow!("scenario {}: no free test to serve", scenario.name)))?;
    let windows: Vec<(f64, f64)> = scenario
        .patches
        .iter()
        .filter(|p| p.role == Role::Actuator)
        .map(|p| (p.min_voltage_v, p.max_voltage_v))
        .collect();
    let description = describe(&scenario.name, &rig.rig, &windows);
    let socket = UdpSocket::bind(&args.listen)
        .map_err(|e| Failure::input(anyhow!("--listen {}: {e}", args.listen)))?;
    let config = DeviceConfig {
        faults,
        wait_s: args.wait_s,
        check_slew_v_per_s: args.check_slew,
    };
    let report = if args.full {
        let full = rig.full_rig().map_err(super::run::job_failure)?;
        serve(&socket, full, &test, &description, &config)
    } else {
        serve(&socket, rig.rig, &test, &description, &config)
    }
    .map_err(serve_failure)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report)).map_err(Failure::numerical)?
        );
    } else {
        print_report(&report);
    }
    Ok(())
}

/// A plant that fails to step is a numerical failure (exit 3); settings and the network are
/// the caller's input (exit 2).
fn serve_failure(e: LiveError) -> Failure {
    match e {
        LiveError::Rig(RigError::Plant(_)) => Failure::numerical(anyhow!("rig serve: {e}")),
        other => Failure::input(anyhow!("rig serve: {other}")),
    }
}

fn report_json(r: &DeviceReport) -> serde_json::Value {
    let metrics = r.metrics.as_ref();
    json!({
        "samples": r.samples,
        "frames_sent": r.frames_sent,
        "frames_dropped": r.frames_dropped,
        "commands": r.commands,
        "malformed": r.malformed,
        "repeated_answers": r.repeated_answers,
        "stale_commands": r.stale_commands,
        "window_violations": r.window_violations,
        "slew_violations": r.slew_violations,
        "max_step_v": r.max_step_v,
        "last_command": r.last_command,
        "on_time": r.on_time,
        "round_trip": r.round_trip,
        "exited_early": r.exited_early,
        "settling_time_s": metrics.and_then(|m| m.settling.as_ref()).and_then(|s| s.time_s),
        "peak_control_v": metrics.map(|m| m.peak_actuator_deviation_v),
    })
}

fn print_report(r: &DeviceReport) {
    println!(
        "samples {}, frames sent {} (dropped {}), commands {} (repeated answers {}, stale {}), malformed {}",
        r.samples,
        r.frames_sent,
        r.frames_dropped,
        r.commands,
        r.repeated_answers,
        r.stale_commands,
        r.malformed
    );
    println!(
        "window violations {}, slew violations {}, largest step {:.4} V/sample, on time {}",
        r.window_violations, r.slew_violations, r.max_step_v, r.on_time
    );
    println!(
        "round trip p50 {:.1} us, p99 {:.1} us, max {:.1} us",
        1e6 * r.round_trip.p50_s,
        1e6 * r.round_trip.p99_s,
        1e6 * r.round_trip.max_s
    );
    if let Some(m) = &r.metrics {
        let settling = m.settling.as_ref().and_then(|s| s.time_s);
        println!(
            "free test: settling {}, peak control voltage {:.2} V",
            settling.map_or("not settled".to_owned(), |t| format!("{t:.3} s")),
            m.peak_actuator_deviation_v
        );
    }
    if r.exited_early {
        println!("exited early (--exit-at)");
    }
}
