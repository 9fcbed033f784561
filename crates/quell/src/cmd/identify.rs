//! `quell identify`: damping ratio, period, frequency and the second-order transfer function
//! of a free-decay record (CSV/TXT, LabVIEW LVM or TDMS, chosen by extension), or the
//! paper's two-point decrement, Eqs. (71)–(74), from two printed peaks.
//!
//! Exit codes: 2 for unusable input (unreadable file, unknown type, no numeric data, NaN,
//! unknown channel, corrupt file), 3 when the record cannot be identified (fewer than three
//! peaks above the noise, a growing oscillation).

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use quell_ident::record::{ChannelSelector, Format, parse_record};
use quell_ident::{
    DampedMode, ErrorKind, FreeDecay, FreeDecayConfig, IdentError, PencilConfig, Polarity, SecondOrder,
    identify_free_decay, identify_modes, two_point_decrement,
};
use quell_study::documents;
use serde_json::{Value, json};

use crate::exit::{Failure, Outcome};

/// Arguments of `quell identify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Free-decay record: .csv/.txt/.tsv/.dat (delimited text), .lvm (LabVIEW) or .tdms.
    #[arg(required_unless_present = "two_point", conflicts_with = "two_point")]
    file: Option<PathBuf>,
    /// Channel: a name (TDMS: NAME or GROUP/NAME) or a 0-based index among the data channels
    /// (the time column excluded). Default: the first data channel.
    #[arg(long, value_name = "NAME|INDEX")]
    channel: Option<String>,
    /// Sample rate \[Hz\]; overrides the file's time column or channel increment.
    #[arg(long, value_name = "HZ")]
    sample_rate: Option<f64>,
    /// Use troughs as well as crests.
    #[arg(long)]
    both_signs: bool,
    /// Also fit N modes by the matrix pencil method.
    #[arg(long, value_name = "N")]
    modes: Option<usize>,
    /// The paper's two-point decrement, Eqs. (71)–(74): sample numbers and peak values of two
    /// peaks K periods apart.
    #[arg(
        long,
        value_name = "N1,Y1,N2,Y2,K",
        requires = "sample_time",
        allow_hyphen_values = true
    )]
    two_point: Option<String>,
    /// Sampling period T_c \[s\] for --two-point.
    #[arg(long, value_name = "S")]
    sample_time: Option<f64>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Outcome {
    match (&args.two_point, &args.file) {
        (Some(points), _) => run_two_point(points, args.sample_time, args.json),
        (None, Some(file)) => run_file(file, &args),
        (None, None) => Err(Failure::input(anyhow!("give a record FILE or --two-point"))),
    }
}

/// Maps an identification error to its exit class, with `context` in front.
fn failure(error: IdentError, context: String) -> Failure {
    let kind = error.kind();
    let error = anyhow::Error::new(error).context(context);
    match kind {
        ErrorKind::Input => Failure::input(error),
        ErrorKind::NotIdentifiable => Failure::numerical(error),
    }
}

fn run_two_point(points: &str, sample_time: Option<f64>, as_json: bool) -> Outcome {
    let values: Vec<f64> = points
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| Failure::input(anyhow!("--two-point {points:?}: {e}")))?;
    let [n1, y1, n2, y2, k] = values[..] else {
        return Err(Failure::input(anyhow!(
            "--two-point needs 5 numbers N1,Y1,N2,Y2,K, got {}",
            values.len()
        )));
    };
    let tc = sample_time.ok_or_else(|| Failure::input(anyhow!("--two-point needs --sample-time")))?;
    let r = two_point_decrement(n1, y1, n2, y2, k, tc)
        .map_err(|e| failure(e, format!("two-point decrement of {points}")))?;
    let h = r.second_order();
    if as_json {
        let mut doc = documents::two_point(&r);
        doc["method"] = json!("two_point");
        doc["transfer_function"] = documents::second_order(&h);
        doc["peaks_used"] = json!(2);
        doc["inputs"] = json!({ "n1": n1, "y1": y1, "n2": n2, "y2": y2, "k": k, "sample_time_s": tc });
        print_json(&doc)
    } else {
        println!("two-point logarithmic decrement, Eqs. (71)-(74)");
        println!("  damping ratio ζ        {:.6}", r.damping_ratio);
        println!("  damped period T        {:.6} s", r.period_s);
        println!("  damped frequency f     {:.5} Hz", r.frequency_hz);
        println!("  natural frequency ωn   {:.4} rad/s", r.natural_frequency_rad_s);
        println!("  transfer function      {}", tf_text(&h));
        Ok(())
    }
}

fn run_file(path: &Path, args: &Args) -> Outcome {
    let shown = path.display().to_string();
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    let format = Format::from_extension(ext).ok_or_else(|| {
        Failure::input(anyhow!(
            "{shown}: unknown file type {ext:?}; use .csv, .txt, .lvm or .tdms"
        ))
    })?;
    let bytes = std::fs::read(path).map_err(|e| Failure::input(anyhow!("{shown}: cannot read: {e}")))?;
    let record = parse_record(&bytes, format).map_err(|e| failure(e, shown.clone()))?;
    let selector = args.channel.as_deref().map(ChannelSelector::parse);
    let channel = record
        .channel(selector.as_ref())
        .map_err(|e| failure(e, shown.clone()))?;
    let samples = record
        .finite_samples(channel)
        .map_err(|e| failure(e, shown.clone()))?;
    let sample_rate_hz = match args.sample_rate {
        Some(fs) if fs.is_finite() && fs > 0.0 => fs,
        Some(fs) => {
            return Err(Failure::input(anyhow!(
                "--sample-rate {fs}: must be finite and > 0"
            )));
        }
        None => record
            .sample_rate_hz(channel)
            .map_err(|e| failure(e, shown.clone()))?,
    };
    let context = format!("{shown}, channel {:?}", channel.name);
    let polarity = if args.both_signs {
        Polarity::Both
    } else {
        Polarity::Positive
    };
    let config = FreeDecayConfig {
        polarity,
        ..FreeDecayConfig::default()
    };
    let decay =
        identify_free_decay(samples, sample_rate_hz, &config).map_err(|e| failure(e, context.clone()))?;
    let modes = match args.modes {
        Some(n) => Some(
            identify_modes(
                samples,
                sample_rate_hz,
                &PencilConfig {
                    modes: n,
                    ..PencilConfig::default()
                },
            )
            .map_err(|e| failure(e, context.clone()))?,
        ),
        None => None,
    };
    let mut warnings = record.warnings.clone();
    warnings.extend(decay.warnings.iter().cloned());
    if args.json {
        let mut doc = documents::free_decay(&decay);
        doc["file"] = json!(shown);
        doc["channel"] = json!(channel.name);
        doc["sample_rate_hz"] = json!(sample_rate_hz);
        doc["samples"] = json!(samples.len());
        doc["warnings"] = json!(warnings);
        if let Some(modes) = &modes {
            doc["modes"] = Value::Array(modes.iter().map(mode_json).collect());
        }
        print_json(&doc)
    } else {
        print_table(
            &shown,
            &channel.name,
            sample_rate_hz,
            samples.len(),
            &decay,
            modes.as_deref(),
            &warnings,
        );
        Ok(())
    }
}

fn print_json(doc: &Value) -> Outcome {
    let text = serde_json::to_string_pretty(doc).map_err(Failure::numerical)?;
    println!("{text}");
    Ok(())
}

fn tf_text(h: &SecondOrder) -> String {
    let (num, den) = (h.numerator(), h.denominator());
    format!("H(s) = {:.6} / (s^2 + {:.6} s + {:.6})", num[0], den[1], den[2])
}

fn mode_json(m: &DampedMode) -> Value {
    json!({
        "frequency_hz": m.frequency_hz,
        "natural_frequency_rad_s": m.natural_frequency_rad_s,
        "damping_ratio": m.damping_ratio,
        "amplitude": m.amplitude,
        "phase_rad": m.phase_rad,
    })
}

fn print_table(
    file: &str,
    channel: &str,
    fs: f64,
    samples: usize,
    d: &FreeDecay,
    modes: Option<&[DampedMode]>,
    warnings: &[String],
) {
    println!("{file}: channel {channel:?}, {samples} samples at {fs} Hz");
    println!(
        "  damping ratio ζ        {:.6} ± {:.6}",
        d.damping_ratio, d.damping_ratio_std_error
    );
    println!("  damped period T        {:.6} s", d.period_s);
    println!(
        "  damped frequency f     {:.5} Hz (spectral peak {:.5} Hz)",
        d.frequency_hz, d.spectral_frequency_hz
    );
    println!("  natural frequency ωn   {:.4} rad/s", d.natural_frequency_rad_s);
    println!("  transfer function      {}", tf_text(&d.second_order()));
    println!("  peaks used             {}", d.peaks.len());
    let t = &d.two_point;
    println!(
        "  two-point, Eq. (71-74) ζ = {:.6}, T = {:.6} s, ωn = {:.4} rad/s (first and last peak)",
        t.damping_ratio, t.period_s, t.natural_frequency_rad_s
    );
    for (i, m) in modes.unwrap_or(&[]).iter().enumerate() {
        println!(
            "  mode {}                 f = {:.5} Hz, ζ = {:.6}, amplitude {:.6}",
            i + 1,
            m.frequency_hz,
            m.damping_ratio,
            m.amplitude
        );
    }
    for w in warnings {
        println!("  warning: {w}");
    }
}
