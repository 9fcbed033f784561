//! `quell export controller FILE --format c|json [--law NAME] [--out PATH] [--limits LO,HI]
//! [--slew V_PER_S]`: a study's PID (from its summary.json) as the discrete controller at the
//! DAQ rate, as C99 source + header or JSON; `quell export fmu SCENARIO --out FILE.fmu
//! [--check-csv FILE]`: the scenario's reduced plant on the rig as an FMI 2.0 co-simulation FMU
//! (compiled with the machine's `cc`), optionally with Quell's own response of the plant to a
//! fixed multi-sine input for cross-checking an FMU importer.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, anyhow};
use quell_control::controller::{AntiWindup, OutputLimits};
use quell_live::export::controller::DiscretePid;
use quell_live::export::fmu::{FmuPlant, build_fmu};
use quell_rig::plant::Plant;
use quell_rig::rig::ControllerSpec;
use quell_study::job::study_rig;

use crate::exit::{Failure, Outcome};

/// Arguments of `quell export`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: ExportCommand,
}

#[derive(Debug, clap::Subcommand)]
enum ExportCommand {
    /// The study's discrete PID as C99 (source + header) or JSON.
    Controller(ControllerArgs),
    /// The reduced plant as an FMI 2.0 co-simulation FMU (Linux x86-64).
    Fmu(FmuArgs),
}

/// The export formats of a controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// `PATH.c` and `PATH.h`.
    C,
    /// `PATH.json`.
    Json,
}

/// Arguments of `quell export controller`.
#[derive(Debug, clap::Args)]
pub struct ControllerArgs {
    /// A study's summary.json.
    file: PathBuf,
    /// Output format.
    #[arg(long, value_enum)]
    format: Format,
    /// Which controller: tuned, initial, or an extra PID law's name.
    #[arg(long, default_value = "tuned", value_name = "NAME")]
    law: String,
    /// Output path without extension (default: quell_pid in the current folder); its file name
    /// is the C prefix.
    #[arg(long, value_name = "PATH", default_value = "quell_pid")]
    out: PathBuf,
    /// Output saturation LO,HI [DAQ V] (back-calculation anti-windup).
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    limits: Option<String>,
    /// Output rate limit [DAQ V/s].
    #[arg(long, value_name = "V_PER_S")]
    slew: Option<f64>,
    /// DAQ sample rate \[Hz\] (default: the summary's `rig.daq.sample_rate_hz`).
    #[arg(long, value_name = "HZ")]
    sample_rate: Option<f64>,
}

/// Arguments of `quell export fmu`.
#[derive(Debug, clap::Args)]
pub struct FmuArgs {
    /// Scenario file, or the name of an embedded scenario.
    scenario: String,
    /// The FMU file to write.
    #[arg(long, value_name = "FILE.fmu")]
    out: PathBuf,
    /// Also write Quell's response of the reduced plant to a fixed multi-sine input (CSV:
    /// time_s, the inputs \[V\], the outputs) for cross-checking an importer.
    #[arg(long, value_name = "FILE")]
    check_csv: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Outcome {
    match args.command {
        ExportCommand::Controller(a) => run_controller(a),
        ExportCommand::Fmu(a) => run_fmu(a),
    }
}

fn write(path: &Path, text: &[u8]) -> Outcome {
    std::fs::write(path, text)
        .with_context(|| format!("writing {}", path.display()))
        .map_err(Failure::input)
}

fn run_controller(args: ControllerArgs) -> Outcome {
    let spec = super::control::spec_from_summary(&args.file, &args.law)?;
    let ControllerSpec::Pid(pid) = spec else {
        return Err(Failure::input(anyhow!(
            "--law {}: only PID laws export",
            args.law
        )));
    };
    if pid.rolloff.is_some() {
        return Err(Failure::input(anyhow!(
            "--law {}: the PID has a low-pass roll-off (controllers.*.rolloff), which the C and \
             FMU export does not generate; exporting the PID without it would change the law",
            args.law
        )));
    }
    let fs = match args.sample_rate {
        Some(fs) => fs,
        None => summary_sample_rate(&args.file)?,
    };
    let mut config = pid.config(1.0 / fs);
    if let Some(text) = &args.limits {
        let v: Vec<f64> = text
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| Failure::input(anyhow!("--limits {text}: {e}")))?;
        let [lo, hi] = v[..] else {
            return Err(Failure::input(anyhow!("--limits {text}: needs LO,HI")));
        };
        config.limits =
            OutputLimits::new(lo, hi).map_err(|e| Failure::input(anyhow!("--limits {text}: {e}")))?;
        config.anti_windup = AntiWindup::BackCalculation { gain_per_s: None };
    }
    config.rate_limit_per_s = args.slew;
    let pid = DiscretePid::new(&config).map_err(Failure::input)?;
    let stem = args
        .out
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or("quell_pid")
        .to_owned();
    match args.format {
        Format::Json => {
            let path = args.out.with_extension("json");
            write(&path, pid.to_json().as_bytes())?;
            println!("wrote {}", path.display());
        }
        Format::C => {
            let (header, source) = pid
                .to_c(&stem)
                .map_err(|e| Failure::input(anyhow!("--out: {e}")))?;
            let (h, c) = (args.out.with_extension("h"), args.out.with_extension("c"));
            write(&h, header.as_bytes())?;
            write(&c, source.as_bytes())?;
            println!("wrote {} and {}", c.display(), h.display());
        }
    }
    Ok(())
}

fn summary_sample_rate(path: &Path) -> Result<f64, Failure> {
    let text =
        std::fs::read_to_string(path).map_err(|e| Failure::input(anyhow!("{}: {e}", path.display())))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Failure::input(anyhow!("{}: {e}", path.display())))?;
    v["rig"]["daq"]["sample_rate_hz"]
        .as_f64()
        .ok_or_else(|| Failure::input(anyhow!("{}: rig.daq.sample_rate_hz is missing", path.display())))
}

fn run_fmu(args: FmuArgs) -> Outcome {
    let scenario = super::scenarios::load(&args.scenario)?;
    let rig = study_rig(&scenario).map_err(super::run::job_failure)?;
    let t = rig.rig.sample_time_s();
    let laser = &scenario.study.rig.laser_probe;
    let (model, channels) = rig
        .reduced()
        .plant_model(laser)
        .map_err(|e| Failure::input(anyhow!("scenario {}: {e}", scenario.name)))?;
    let plant = FmuPlant::new(&scenario.name, &model, channels, t).map_err(Failure::numerical)?;
    let work = std::env::temp_dir().join(format!("quell-fmu-{}", std::process::id()));
    std::fs::create_dir_all(&work)
        .with_context(|| format!("creating {}", work.display()))
        .map_err(Failure::input)?;
    let built = build_fmu(&plant, &work);
    let _ = std::fs::remove_dir_all(&work);
    write(&args.out, &built.map_err(Failure::numerical)?)?;
    println!("wrote {}", args.out.display());
    if let Some(path) = &args.check_csv {
        let mut p = rig.rig.plant().clone();
        write(
            path,
            check_response(&mut p).map_err(Failure::numerical)?.as_bytes(),
        )?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The check input: input j is 20·(j+1) V · sin(2π·f_j·t) with f_j = 3·(j+1) + 0.5 Hz, plus a
/// 10 V step on input 0 at 0.5 s; 2 s of samples from rest.
fn check_response(plant: &mut dyn Plant) -> Result<String, quell_rig::plant::PlantError> {
    plant.reset();
    let t = plant.sample_time_s();
    let (m, r) = (plant.channels().n_inputs(), plant.channels().n_outputs());
    let mut out = String::from("time_s");
    (0..m).for_each(|j| out.push_str(&format!(",u{j}")));
    (0..r).for_each(|k| out.push_str(&format!(",y{k}")));
    out.push('\n');
    let mut y = vec![0.0; r];
    let n = (2.0 / t).round() as usize;
    for k in 0..n {
        let time = k as f64 * t;
        let u: Vec<f64> = (0..m)
            .map(|j| {
                let f = 3.0 * (j + 1) as f64 + 0.5;
                let step = if j == 0 && time >= 0.5 { 10.0 } else { 0.0 };
                20.0 * (j + 1) as f64 * (std::f64::consts::TAU * f * time).sin() + step
            })
            .collect();
        plant.step(&u, &mut y)?;
        let _ = write!(out, "{time:e}");
        u.iter().chain(&y).for_each(|v| {
            let _ = write!(out, ",{v:e}");
        });
        out.push('\n');
    }
    Ok(out)
}
