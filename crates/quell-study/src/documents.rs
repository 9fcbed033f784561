//! The JSON documents of the stand-alone identification and tuning, one schema each for every
//! caller: a free-decay identification (`quell identify --json`, Python's `identify`,
//! `identify_record`) and a PID auto-tuning (`quell tune-tf --json`, Python's `tune_tf`). The
//! callers add their own context keys (file, channel, sample rate, warnings).

use quell_control::tune::{PidStructure, PidTuning};
use quell_ident::{FreeDecay, SecondOrder, TwoPoint};
use serde_json::{Value, json};

/// H(s) of the paper's Eq. (67) as its coefficient vectors, highest power first.
pub fn second_order(h: &SecondOrder) -> Value {
    json!({ "num": h.numerator(), "den": h.denominator() })
}

/// The two-point estimate (first and last peak; ζ, T \[s\], f \[Hz\], ωₙ \[rad/s\]).
pub fn two_point(r: &TwoPoint) -> Value {
    json!({
        "damping_ratio": r.damping_ratio,
        "period_s": r.period_s,
        "frequency_hz": r.frequency_hz,
        "natural_frequency_rad_s": r.natural_frequency_rad_s,
    })
}

/// A free-decay identification: ζ with its standard error, T \[s\], f \[Hz\], ωₙ \[rad/s\],
/// the decay rate \[1/s\], H(s), the two-point estimate and every peak used.
pub fn free_decay(d: &FreeDecay) -> Value {
    let peaks: Vec<Value> = d
        .peaks
        .iter()
        .map(|p| {
            json!({ "time_s": p.time_s, "amplitude": p.amplitude, "std_error": p.std_error,
                    "cycle": p.cycle, "crest": p.crest })
        })
        .collect();
    json!({
        "method": "free_decay",
        "damping_ratio": d.damping_ratio,
        "damping_ratio_std_error": d.damping_ratio_std_error,
        "period_s": d.period_s,
        "frequency_hz": d.frequency_hz,
        "spectral_frequency_hz": d.spectral_frequency_hz,
        "natural_frequency_rad_s": d.natural_frequency_rad_s,
        "decay_rate_per_s": d.decay_rate_per_s,
        "transfer_function": second_order(&d.second_order()),
        "peaks_used": d.peaks.len(),
        "two_point": two_point(&d.two_point),
        "peaks": peaks,
    })
}

/// The name of a PID structure in documents (`pid`, `pi`).
pub fn structure_name(s: PidStructure) -> &'static str {
    match s {
        PidStructure::Pid => "pid",
        PidStructure::Pi => "pi",
    }
}

/// A PID auto-tuning: the gains of C(s) = P + I/s + D·N·s/(s + N) (`kp` [V/unit], `ki`
/// \[1/s\], `kd` \[s\], `n` \[rad/s\]), the margins (phase \[deg\], gain \[dB\]) and crossovers
/// \[rad/s\], the closed-loop poles, the unit-step figures and the crossover search range.
pub fn pid_tuning(t: &PidTuning) -> Value {
    let gm = t.margins.gain_margin();
    let phase_crossovers: Vec<Value> = t
        .margins
        .phase_crossovers
        .iter()
        .map(|c| json!({ "frequency_rad_s": c.frequency_rad_s, "gain_margin_db": 20.0 * c.margin.log10() }))
        .collect();
    let poles: Vec<Value> = t
        .closed_loop_poles
        .iter()
        .map(|p| json!({ "re": p.re, "im": p.im }))
        .collect();
    json!({
        "form": "C(s) = P + I/s + D*N*s/(s + N)",
        "kp": t.gains.kp,
        "ki": t.gains.ki,
        "kd": t.gains.kd,
        "n": t.n_rad_s,
        "structure": structure_name(t.structure),
        "phase_margin_deg": t.margins.phase_margin_deg(),
        "gain_margin_db": t.margins.gain_margin_db(),
        "crossover_rad_s": t.crossover_rad_s,
        "phase_crossover_rad_s": gm.map(|c| c.frequency_rad_s),
        "phase_crossovers": phase_crossovers,
        "closed_loop_poles": poles,
        "step": {
            "rise_time_s": t.step.rise_time_s,
            "overshoot_pct": t.step.overshoot_pct,
            "settling_time_s": t.step.settling_time_s,
            "peak": t.step.peak,
            "peak_time_s": t.step.peak_time_s,
        },
        "search_range_rad_s": [t.search_range_rad_s.0, t.search_range_rad_s.1],
    })
}
