//! The checks of a stand-alone PID tuning's inputs (`quell tune-tf`, Python's `tune_tf`): one
//! set of rules and messages for every caller, which names the inputs in its own words (the
//! CLI's flags with the text typed, Python's argument names).

use quell_control::lti::TransferFunction;
use quell_control::tune::PidTuneConfig;

/// How a caller names the tuning's inputs in its messages.
#[derive(Debug, Clone, Copy)]
pub struct TuneInputNames<'a> {
    /// The numerator, e.g. `--num "1,0,0"` or `num`.
    pub num: &'a str,
    /// The denominator, e.g. `--den "0,1"` or `den`.
    pub den: &'a str,
    /// The phase-margin target, e.g. `--phase-margin` or `phase_margin_deg`.
    pub phase_margin: &'a str,
    /// The crossover cap, e.g. `--max-crossover` or `max_crossover_rad_s`.
    pub max_crossover: &'a str,
}

/// The plant H(s) = num/den (finite coefficients, highest power first) and the tuner's config
/// for a phase-margin target \[deg\] and an optional highest crossover [rad/s] (the search then
/// spans four decades below it), or the message of the first rule broken: a numerator that is
/// not identically zero, a non-zero leading denominator coefficient, a proper plant, a target
/// in (0, 90] degrees, a cap that is finite and > 0. Every broken rule is an input error.
///
/// ```
/// use quell_study::tune_inputs::{TuneInputNames, tune_inputs};
/// let names = TuneInputNames { num: "num", den: "den", phase_margin: "pm", max_crossover: "wc" };
/// let (plant, config) = tune_inputs(vec![13.5], vec![1.0, 0.24, 13.5], 60.0, None, &names).unwrap();
/// assert_eq!(config.phase_margin_deg, 60.0);
/// assert!(plant.require_proper().is_ok());
/// let err = tune_inputs(vec![1.0], vec![1.0, 1.0], 95.0, None, &names).unwrap_err();
/// assert_eq!(err, "pm = 95: must be in (0, 90] degrees");
/// ```
pub fn tune_inputs(
    num: Vec<f64>,
    den: Vec<f64>,
    phase_margin_deg: f64,
    max_crossover_rad_s: Option<f64>,
    names: &TuneInputNames<'_>,
) -> Result<(TransferFunction, PidTuneConfig), String> {
    if num.iter().all(|&c| c == 0.0) {
        return Err(format!("{}: the numerator is identically zero", names.num));
    }
    if den.first().is_none_or(|&c| c == 0.0) {
        return Err(format!(
            "{}: the leading coefficient is 0 (give coefficients highest power first)",
            names.den
        ));
    }
    let pm = phase_margin_deg;
    if !(pm > 0.0 && pm <= 90.0) {
        return Err(format!(
            "{} = {pm}: must be in (0, 90] degrees",
            names.phase_margin
        ));
    }
    let crossover_range_rad_s = match max_crossover_rad_s {
        None => None,
        Some(w) if w.is_finite() && w > 0.0 => Some((w * 1e-4, w)),
        Some(w) => {
            return Err(format!(
                "{} = {w}: must be finite and > 0 rad/s",
                names.max_crossover
            ));
        }
    };
    let plant =
        TransferFunction::continuous(num, den).map_err(|e| format!("{} / {}: {e}", names.num, names.den))?;
    plant
        .require_proper()
        .map_err(|e| format!("{} / {}: {e}; the plant must be proper", names.num, names.den))?;
    let config = PidTuneConfig {
        phase_margin_deg: pm,
        crossover_range_rad_s,
        ..PidTuneConfig::default()
    };
    Ok((plant, config))
}
