//! `quell bench [--json] [--runs N] [--large]`: in-process timings on embedded scenarios —
//! element kernels, global assembly, modal analysis of the single board and of a 32 × 24 mesh
//! of it, the full and the reduced model in real time, and issue 12's rows (the 16 × 8 panel's
//! release, the four-panel wing stepped and its 10 and 50 modes; `--large`: the eight-panel
//! wing of 24 × 18 per panel and the process's peak memory) (`quell_study::bench`). Each figure
//! is the median of repeated runs (wall clock, release build), issue 12's rows with the
//! smallest and largest of `--runs` runs. The criterion benches in `crates/*/benches` measure
//! the same kernels with statistics.

use quell_study::bench::{BenchError, BenchOptions, Timing, run_benchmarks};
use serde_json::json;

use crate::exit::{Failure, Outcome};

/// Arguments of `quell bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print one JSON document on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Runs of each of issue 12's rows (the spread is over these).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u16).range(1..))]
    pub runs: u16,
    /// Also the eight-panel wing (24 × 18 per panel, ≈ 48 000 coordinates) and the peak memory.
    #[arg(long)]
    pub large: bool,
}

/// The embedded scenario's failures exit 2, the numerics 3.
fn bench_failure(e: BenchError) -> Failure {
    if e.is_input() {
        Failure::input(e)
    } else {
        Failure::numerical(e)
    }
}

/// The process's peak resident memory \[MiB\] (Linux `VmHWM`), if readable.
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn json_row(t: &Timing) -> serde_json::Value {
    match t.spread {
        Some(s) => json!({"value": t.value, "unit": t.unit, "min": s.min, "max": s.max, "runs": s.runs}),
        None => json!(t.value),
    }
}

/// Runs `quell bench`.
pub fn run(args: Args) -> Outcome {
    let options = BenchOptions {
        runs: usize::from(args.runs),
        large: args.large,
    };
    let mut timings = run_benchmarks(&options).map_err(bench_failure)?;
    if let (true, Some(mib)) = (args.large, peak_memory_mib()) {
        timings.push(Timing {
            key: "peak_memory_mib",
            value: mib,
            unit: "MiB",
            what: "peak resident memory of the whole bench process (VmHWM)",
            spread: None,
        });
    }
    if args.json {
        let doc: serde_json::Map<String, serde_json::Value> =
            timings.iter().map(|t| (t.key.to_string(), json_row(t))).collect();
        println!("{}", serde_json::Value::Object(doc));
    } else {
        for t in &timings {
            let spread = t.spread.map_or(String::new(), |s| {
                format!(" [{:.3} – {:.3} over {} runs]", s.min, s.max, s.runs)
            });
            println!("{:<40} {:>12.3} {:<3} {}{spread}", t.key, t.value, t.unit, t.what);
        }
    }
    Ok(())
}
