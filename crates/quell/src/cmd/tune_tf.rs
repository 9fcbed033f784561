//! `quell tune-tf --num … --den … [--phase-margin DEG] [--max-crossover RAD_S] [--json]`:
//! tunes a PID in Simulink's parallel form C(s) = P + I/s + D·N·s/(s + N) on a continuous
//! transfer function for a target phase margin (the paper's "initial PID") and prints the
//! gains with the verified margins, closed-loop poles and step-response figures.
//!
//! JSON keys: `kp`, `ki`, `kd`, `n` (N [rad/s]), `structure` ("pid" or "pi"),
//! `phase_margin_deg`, `gain_margin_db` (null when the phase never reaches −180°, i.e. an
//! infinite gain margin; negative when lowering the gain destabilises the loop),
//! `crossover_rad_s`, `phase_crossover_rad_s` (null with `gain_margin_db`),
//! `phase_crossovers` (every −180° crossing), `closed_loop_poles` ([{re, im}]), `step`
//! (rise_time_s, overshoot_pct, settling_time_s, peak, peak_time_s) and
//! `search_range_rad_s`. Exit 2 for invalid arguments, 3 if no crossover meets the target.

use anyhow::anyhow;
use quell_control::lti::TransferFunction;
use quell_control::tune::{PidTuneConfig, PidTuning, tune_pid};
use quell_control::{ControlError, ErrorKind};
use quell_study::documents;
use quell_study::tune_inputs::{TuneInputNames, tune_inputs};

use crate::exit::{Failure, Outcome};

const AFTER_HELP: &str = "\
Controller: C(s) = P + I/s + D*N*s/(s + N) with N = 10*w_c and integral corner I/P = w_c/10; the
tuner picks the highest crossover w_c (up to --max-crossover) meeting the phase margin with a
stable closed loop, falling back to a PI where the derivative would be negative.
JSON: gain_margin_db is null when the phase never reaches -180 degrees (infinite gain margin);
a negative value means that lowering the loop gain by that much destabilises the loop.
Exit codes: 2 invalid arguments, 3 no crossover meets the target.";

/// Arguments of `quell tune-tf`.
#[derive(Debug, clap::Args)]
#[command(after_help = AFTER_HELP)]
pub struct Args {
    /// Numerator coefficients in s, highest power first, comma-separated (e.g. 13.528).
    #[arg(long, value_name = "A,B,…", allow_hyphen_values = true)]
    num: String,
    /// Denominator coefficients in s, highest power first (e.g. 1,0.241,13.528).
    #[arg(long, value_name = "A,B,…", allow_hyphen_values = true)]
    den: String,
    /// Target phase margin \[deg\], in (0, 90].
    #[arg(long, value_name = "DEG", default_value_t = 60.0, allow_hyphen_values = true)]
    phase_margin: f64,
    /// Highest crossover frequency to consider [rad/s]; the search spans four decades below
    /// it (default: 10 × the largest plant pole/zero magnitude).
    #[arg(long, value_name = "RAD_S", allow_hyphen_values = true)]
    max_crossover: Option<f64>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    json: bool,
}

/// Tunes and prints; invalid arguments exit 2, an unreachable target exits 3.
pub fn run(args: Args) -> Outcome {
    let (plant, config) = plant_and_config(&args)?;
    let tuning = tune_pid(&plant, &config).map_err(|e| failure(e, "tuning"))?;
    if args.json {
        let text =
            serde_json::to_string_pretty(&documents::pid_tuning(&tuning)).map_err(Failure::numerical)?;
        println!("{text}");
    } else {
        print_text(&tuning);
    }
    Ok(())
}

fn failure(e: ControlError, what: &str) -> Failure {
    let e = anyhow::Error::new(e).context(format!("{what} failed"));
    match e.downcast_ref::<ControlError>().map(ControlError::kind) {
        Some(ErrorKind::Numerical) => Failure::numerical(e),
        _ => Failure::input(e),
    }
}

/// Comma-separated finite coefficients of the argument `flag`.
fn coefficients(flag: &str, text: &str) -> Result<Vec<f64>, Failure> {
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if fields.iter().all(|f| f.is_empty()) {
        return Err(Failure::input(anyhow!("{flag} {text:?}: no coefficients given")));
    }
    let mut out = Vec::with_capacity(fields.len());
    for (index, field) in fields.iter().enumerate() {
        let value: f64 = field.parse().map_err(|_| {
            Failure::input(anyhow!(
                "{flag} {text:?}: coefficient {index} = {field:?} is not a number"
            ))
        })?;
        if !value.is_finite() {
            return Err(Failure::input(anyhow!(
                "{flag} {text:?}: coefficient {index} = {value} is not finite"
            )));
        }
        out.push(value);
    }
    Ok(out)
}

/// The plant and the tuner's config from the arguments (the rules of
/// [`quell_study::tune_inputs`], worded with the flags and the text typed).
fn plant_and_config(args: &Args) -> Result<(TransferFunction, PidTuneConfig), Failure> {
    let num = coefficients("--num", &args.num)?;
    let den = coefficients("--den", &args.den)?;
    let (num_name, den_name) = (format!("--num {:?}", args.num), format!("--den {:?}", args.den));
    let names = TuneInputNames {
        num: &num_name,
        den: &den_name,
        phase_margin: "--phase-margin",
        max_crossover: "--max-crossover",
    };
    tune_inputs(num, den, args.phase_margin, args.max_crossover, &names)
        .map_err(|e| Failure::input(anyhow!(e)))
}

fn optional(value: Option<f64>, unit: &str) -> String {
    value.map_or_else(|| "—".to_string(), |v| format!("{v:.4} {unit}"))
}

fn print_text(t: &PidTuning) {
    println!(
        "PID (Simulink parallel form C(s) = P + I/s + D·N·s/(s + N)), {}",
        documents::structure_name(t.structure).to_uppercase()
    );
    println!("  P = {:.6}", t.gains.kp);
    println!("  I = {:.6} 1/s", t.gains.ki);
    println!("  D = {:.6} s", t.gains.kd);
    println!("  N = {:.4} rad/s", t.n_rad_s);
    println!("Crossover           {:.4} rad/s", t.crossover_rad_s);
    println!(
        "Phase margin        {}",
        optional(t.margins.phase_margin_deg(), "°")
    );
    match t.margins.gain_margin() {
        Some(c) => println!(
            "Gain margin         {:.4} dB at {:.4} rad/s",
            20.0 * c.margin.log10(),
            c.frequency_rad_s
        ),
        None => println!("Gain margin         infinite (phase never reaches −180°)"),
    }
    println!("Closed-loop poles");
    for p in &t.closed_loop_poles {
        println!("  {:.6} {:+.6}j", p.re, p.im);
    }
    println!("Unit step");
    println!("  rise time 10–90 %  {}", optional(t.step.rise_time_s, "s"));
    println!("  overshoot          {:.2} %", t.step.overshoot_pct);
    println!("  settling time 2 %  {}", optional(t.step.settling_time_s, "s"));
    println!(
        "  peak               {:.4} at {:.4} s",
        t.step.peak, t.step.peak_time_s
    );
}
