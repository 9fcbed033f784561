//! `quell control --device ADDR (--controller summary.json [--law NAME] | --pid KP,KI,KD[,N])
//! [--duration S] [--log FILE] [safety settings] [--json]`: the real-time controller runtime
//! against a device speaking the rig protocol, one controller step per device frame, behind the
//! safety layer (window clamp, slew limit, watchdog, ramp to the safe value). Exit 0 when the
//! device finishes or the duration passes, 2 for invalid input (no device at ADDR, a bad
//! controller file), 5 when the safety layer tripped or Ctrl-C stopped the run (the outputs
//! were ramped to their safe values first; the log is complete).

use std::fs::File;
use std::io::BufWriter;
use std::net::UdpSocket;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, anyhow};
use quell_control::controller::{Controller, Derivative, IntegrationMethod, Pid, PidConfig, PidGains};
use quell_live::runtime::{self, Ending, Log, RuntimeConfig, RuntimeReport};
use quell_live::safety::SafetyConfig;
use quell_rig::rig::{ControllerSpec, PidSpec};
use serde_json::{Value, json};

use crate::exit::{Failure, Outcome};

/// Arguments of `quell control`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The device's UDP address, e.g. 127.0.0.1:47000.
    #[arg(long, value_name = "ADDR")]
    device: String,
    /// A study's summary.json whose controller to run.
    #[arg(
        long,
        value_name = "FILE",
        required_unless_present = "pid",
        conflicts_with = "pid"
    )]
    controller: Option<PathBuf>,
    /// Which of the summary's controllers: tuned (the GA's PID), initial, or an extra law's name.
    #[arg(long, default_value = "tuned", value_name = "NAME")]
    law: String,
    /// PID gains KP [V/mm], KI [V/(mm·s)], KD [V·s/mm] and optionally the derivative filter N
    /// [rad/s] (trapezoidal integrator and filter; without N an ideal derivative).
    #[arg(long, value_name = "KP,KI,KD[,N]", allow_hyphen_values = true)]
    pid: Option<String>,
    /// Stop after this much device time \[s\] (ramping the outputs to their safe values).
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Log file (CSV with a time column, as `quell identify` reads it).
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
    /// Slew limit of every output [DAQ V/s].
    #[arg(long, default_value_t = 1000.0, value_name = "V_PER_S")]
    slew: f64,
    /// Time to ramp to the safe values after a trip \[ms\].
    #[arg(long, default_value_t = 50.0, value_name = "MS")]
    ramp_ms: f64,
    /// Longest time without a valid frame \[ms\].
    #[arg(long, default_value_t = 20.0, value_name = "MS")]
    watchdog_ms: f64,
    /// Most consecutive lost samples tolerated.
    #[arg(long, default_value_t = 10, value_name = "N")]
    max_gap: u64,
    /// Trip when the feedback exceeds ± this level (input 0 in its unit, mm for the laser).
    #[arg(long, default_value_t = 50.0, value_name = "LEVEL")]
    trip_level: f64,
    /// Longest wait for the device's description \[s\].
    #[arg(long, default_value_t = 5.0, value_name = "S")]
    connect_s: f64,
    /// Print one JSON document.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Outcome {
    if let Some(d) = args.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(Failure::input(anyhow!("--duration = {d}: must be > 0")));
    }
    let socket = UdpSocket::bind("0.0.0.0:0")
        .and_then(|s| s.connect(&args.device).map(|()| s))
        .map_err(|e| Failure::input(anyhow!("--device {}: {e}", args.device)))?;
    let description = runtime::connect(&socket, args.connect_s)
        .map_err(|e| Failure::input(anyhow!("--device {}: {e}", args.device)))?;
    let sample_time_s = 1.0 / description.sample_rate_hz;
    let mut controller = controller(&args, sample_time_s)?;
    let config = RuntimeConfig {
        safety: SafetyConfig {
            slew_v_per_s: args.slew,
            ramp_s: 1e-3 * args.ramp_ms,
            watchdog_s: 1e-3 * args.watchdog_ms,
            max_gap: args.max_gap,
            trip_level: args.trip_level,
        },
        duration_s: args.duration,
    };
    config
        .safety
        .validate(&description)
        .map_err(|e| Failure::input(anyhow!(e)))?;
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .map_err(|e| Failure::numerical(anyhow!("installing the Ctrl-C handler: {e}")))?;
    let mut file = match &args.log {
        Some(path) => Some(BufWriter::new(
            File::create(path)
                .with_context(|| format!("--log {}", path.display()))
                .map_err(Failure::input)?,
        )),
        None => None,
    };
    let mut log = match file.as_mut() {
        Some(f) => Log::new(f),
        None => Log::none(),
    };
    let report = runtime::run(
        &socket,
        &description,
        controller.as_mut(),
        &config,
        &mut log,
        &stop,
    )
    .map_err(|e| Failure::input(anyhow!("control: {e}")))?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(&report)).map_err(Failure::numerical)?
        );
    } else {
        print_report(&report);
    }
    match &report.ending {
        Ending::Tripped(trip) => Err(Failure::trip(anyhow!(
            "safety trip: {trip}; the outputs were ramped to their safe values in {} ms",
            args.ramp_ms
        ))),
        _ => Ok(()),
    }
}

/// The controller from `--controller` (and `--law`) or `--pid`.
fn controller(args: &Args, sample_time_s: f64) -> Result<Box<dyn Controller>, Failure> {
    let spec = match (&args.pid, &args.controller) {
        (Some(text), _) => return pid_from_gains(text, sample_time_s),
        (None, Some(path)) => spec_from_summary(path, &args.law)?,
        (None, None) => {
            return Err(Failure::input(anyhow!(
                "give --controller FILE or --pid KP,KI,KD[,N]"
            )));
        }
    };
    spec.build(sample_time_s)
        .map_err(|e| Failure::input(anyhow!("--law {}: {e}", args.law)))?
        .ok_or_else(|| Failure::input(anyhow!("--law {}: the law is `none`", args.law)))
}

fn pid_from_gains(text: &str, sample_time_s: f64) -> Result<Box<dyn Controller>, Failure> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| Failure::input(anyhow!("--pid {text}: {e}")))?;
    let config = match values[..] {
        [kp, ki, kd, n] => PidConfig::trapezoidal(PidGains::new(kp, ki, kd), n, sample_time_s),
        [kp, ki, kd] => PidConfig {
            integrator: IntegrationMethod::Trapezoidal,
            derivative: Derivative::Ideal,
            ..PidConfig::new(PidGains::new(kp, ki, kd), sample_time_s)
        },
        _ => {
            return Err(Failure::input(anyhow!(
                "--pid {text}: needs KP,KI,KD or KP,KI,KD,N"
            )));
        }
    };
    Ok(Box::new(
        Pid::new(&config).map_err(|e| Failure::input(anyhow!("--pid {text}: {e}")))?,
    ))
}

/// The law named `law` in a study's summary.json.
pub(crate) fn spec_from_summary(path: &PathBuf, law: &str) -> Result<ControllerSpec, Failure> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("--controller {}", path.display()))
        .map_err(Failure::input)?;
    let summary: Value = serde_json::from_str(&text)
        .with_context(|| format!("--controller {}: not JSON", path.display()))
        .map_err(Failure::input)?;
    let controllers = &summary["controllers"];
    let bad = |what: &str| Failure::input(anyhow!("--controller {}: {what}", path.display()));
    let gains = |key: &str| -> Result<ControllerSpec, Failure> {
        let g = &controllers[key];
        let get = |k: &str| {
            g[k].as_f64()
                .ok_or_else(|| bad(&format!("controllers.{key}.{k} is missing or not a number")))
        };
        let rolloff = match &g["rolloff"] {
            Value::Null => None,
            r => Some(
                serde_json::from_value(r.clone())
                    .map_err(|e| bad(&format!("controllers.{key}.rolloff: {e}")))?,
            ),
        };
        Ok(ControllerSpec::Pid(PidSpec {
            gains: PidGains::new(get("kp")?, get("ki")?, get("kd")?),
            filter_n_rad_s: get("filter_n_rad_s")?,
            rolloff,
        }))
    };
    match law {
        "tuned" => gains("tuned_pid"),
        "initial" => gains("initial_pid"),
        name => {
            let extra = controllers["extra"]
                .as_array()
                .and_then(|laws| laws.iter().find(|l| l["name"] == name))
                .ok_or_else(|| {
                    bad(&format!(
                        "--law {name}: no such controller (tuned, initial or an extra law)"
                    ))
                })?;
            serde_json::from_value(extra["spec"].clone())
                .map_err(|e| bad(&format!("controllers.extra[{name}].spec: {e}")))
        }
    }
}

fn report_json(r: &RuntimeReport) -> Value {
    let ending = match &r.ending {
        Ending::DeviceDone => json!({"kind": "device-done"}),
        Ending::Duration => json!({"kind": "duration"}),
        Ending::Tripped(t) => json!({"kind": "trip", "reason": t.to_string()}),
    };
    json!({
        "frames": r.frames,
        "lost": r.lost,
        "stale": r.stale,
        "malformed": r.malformed,
        "late": r.late,
        "commands": r.commands,
        "clamped": r.clamped,
        "slew_limited": r.slew_limited,
        "latency": r.latency,
        "ramp": r.ramp.iter().map(|(t, v)| json!({"t_s": t, "outputs": v})).collect::<Vec<_>>(),
        "ending": ending,
    })
}

fn print_report(r: &RuntimeReport) {
    println!(
        "frames {}, lost {}, stale {}, malformed {}, late {}, commands {} (clamped {}, slew-limited {})",
        r.frames, r.lost, r.stale, r.malformed, r.late, r.commands, r.clamped, r.slew_limited
    );
    println!(
        "loop latency p50 {:.1} us, p99 {:.1} us, max {:.1} us",
        1e6 * r.latency.p50_s,
        1e6 * r.latency.p99_s,
        1e6 * r.latency.max_s
    );
    if let Some((t, v)) = r.ramp.last() {
        println!(
            "ramped to {v:?} V in {:.1} ms ({} commands)",
            1e3 * t,
            r.ramp.len()
        );
    }
}
