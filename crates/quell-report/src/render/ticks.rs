//! Axis ranges and tick marks: "nice" 1–2–2.5–5 steps on linear axes, decades (with 2…9
//! minor ticks) on logarithmic axes, and tick labels with consistent decimals.

/// A laid-out axis in plot coordinates (log10 of the data value on a log axis).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Axis {
    /// Lower end of the axis.
    pub lo: f64,
    /// Upper end of the axis.
    pub hi: f64,
    /// Labelled tick positions, inside `[lo, hi]`.
    pub ticks: Vec<f64>,
    /// Unlabelled minor grid positions.
    pub minor: Vec<f64>,
    /// One label per tick.
    pub labels: Vec<String>,
}

impl Axis {
    /// An axis over `[lo, hi]` with labelled `ticks` and no minor grid.
    pub fn labelled(lo: f64, hi: f64, ticks: Vec<f64>, labels: Vec<String>) -> Self {
        Self {
            lo,
            hi,
            ticks,
            minor: Vec::new(),
            labels,
        }
    }

    /// The label of the tick nearest to `value` (plotters passes tick values back).
    pub fn label_at(&self, value: f64) -> String {
        let tol = 1e-9 * (self.hi - self.lo).abs();
        self.ticks
            .iter()
            .position(|t| (t - value).abs() <= tol)
            .map(|i| self.labels[i].clone())
            .unwrap_or_default()
    }
}

/// Step of about `span / target` rounded to 1, 2, 2.5 or 5 × 10^e; returns (mantissa, e).
fn nice_step(span: f64, target: usize) -> (f64, i32) {
    let raw = span / target.max(1) as f64;
    let e = raw.log10().floor() as i32;
    let norm = raw / 10f64.powi(e);
    match norm {
        n if n <= 1.0 => (1.0, e),
        n if n <= 2.0 => (2.0, e),
        n if n <= 2.5 => (2.5, e),
        n if n <= 5.0 => (5.0, e),
        _ => (1.0, e + 1),
    }
}

/// A linear axis over `[lo, hi]` with about `target` labelled ticks.
pub(crate) fn linear(lo: f64, hi: f64, target: usize) -> Axis {
    let (m, e) = nice_step(hi - lo, target);
    let step = m * 10f64.powi(e);
    let eps = 1e-9 * (hi - lo);
    let k0 = ((lo - eps) / step).ceil() as i64;
    let k1 = ((hi + eps) / step).floor() as i64;
    let ticks: Vec<f64> = (k0..=k1).map(|k| k as f64 * step).collect();
    let max_abs = ticks.iter().fold(0.0_f64, |a, t| a.max(t.abs()));
    let scientific = max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-3);
    let extra = i32::from(m == 2.5);
    let labels = (k0..=k1)
        .map(|k| {
            let v = k as f64 * step;
            let text = if k == 0 && scientific {
                "0".to_owned()
            } else if scientific {
                let exp_v = v.abs().log10().floor() as i32;
                format!("{:.*e}", (exp_v - e + extra).max(0) as usize, v)
            } else {
                format!("{:.*}", (extra - e).max(0) as usize, v)
            };
            minus_sign(&text)
        })
        .collect();
    Axis::labelled(lo, hi, ticks, labels)
}

/// A logarithmic axis over `[lo, hi]` given in log10 units, with about `target` labels.
pub(crate) fn logarithmic(lo: f64, hi: f64, target: usize) -> Axis {
    let eps = 1e-9;
    let d0 = (lo - eps).ceil() as i32;
    let d1 = (hi + eps).floor() as i32;
    let decades = d1 - d0 + 1;
    let in_range = |v: f64| v >= lo - eps && v <= hi + eps;
    let all_minor = |skip: &dyn Fn(f64) -> bool| -> Vec<f64> {
        let (a, b) = (lo.floor() as i32, hi.ceil() as i32);
        (a..=b)
            .flat_map(|d| (1..=9).map(move |m| d as f64 + f64::from(m).log10()))
            .filter(|&v| in_range(v) && !skip(v))
            .collect()
    };
    if decades >= 2 {
        let every = (decades as usize).div_ceil(target.max(2)).max(1) as i32;
        let ticks: Vec<f64> = (d0..=d1)
            .filter(|d| (d - d0) % every == 0)
            .map(f64::from)
            .collect();
        let plain = ticks.iter().all(|&d| (-3.0..=4.0).contains(&d));
        let labels = ticks
            .iter()
            .map(|&d| {
                if plain {
                    shortest(10f64.powi(d as i32))
                } else {
                    power_of_ten(d as i32)
                }
            })
            .collect();
        let minor = if every == 1 {
            all_minor(&|v| ticks.iter().any(|t| (t - v).abs() < 1e-9))
        } else {
            (d0..=d1).map(f64::from).filter(|v| !ticks.contains(v)).collect()
        };
        return Axis {
            lo,
            hi,
            ticks,
            minor,
            labels,
        };
    }
    // Less than two decades: label 1, 2 and 5 times powers of ten.
    let (a, b) = (lo.floor() as i32, hi.ceil() as i32);
    let candidates: Vec<(f64, f64)> = (a..=b)
        .flat_map(|d| [1.0, 2.0, 5.0].map(move |m: f64| (d as f64 + m.log10(), m * 10f64.powi(d))))
        .filter(|(v, _)| in_range(*v))
        .collect();
    if candidates.len() < 2 {
        return narrow_logarithmic(lo, hi, target);
    }
    let ticks: Vec<f64> = candidates.iter().map(|c| c.0).collect();
    let labels = candidates
        .iter()
        .map(|(_, value)| minus_sign(&shortest(*value)))
        .collect();
    let minor = all_minor(&|v| ticks.iter().any(|t| (t - v).abs() < 1e-9));
    Axis {
        lo,
        hi,
        ticks,
        minor,
        labels,
    }
}

/// A log axis spanning less than a 1–2–5 step (e.g. 72 to 81): the nice linear ticks of the
/// data values, placed at their logarithms.
fn narrow_logarithmic(lo: f64, hi: f64, target: usize) -> Axis {
    let values = linear(10f64.powf(lo), 10f64.powf(hi), target);
    let (ticks, labels) = values
        .ticks
        .iter()
        .zip(values.labels)
        .filter(|(v, _)| **v > 0.0)
        .map(|(v, l)| (v.log10(), l))
        .unzip();
    Axis::labelled(lo, hi, ticks, labels)
}

/// `10` with a superscript exponent, e.g. `10¯⁵` (the embedded font has no U+207B
/// superscript minus; the macron, APL's "high minus", stands in for it).
fn power_of_ten(exp: i32) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let digits: String = exp
        .unsigned_abs()
        .to_string()
        .chars()
        .map(|c| SUP[c.to_digit(10).unwrap_or(0) as usize])
        .collect();
    let sign = if exp < 0 { "¯" } else { "" };
    format!("10{sign}{digits}")
}

/// The shortest decimal text of a 1/2/5 × 10^d value (no floating-point noise).
fn shortest(value: f64) -> String {
    let text = crate::format::significant(value, 1);
    if text.contains('e') {
        format!("{value:e}")
    } else {
        text
    }
}

/// Replaces a leading hyphen-minus by the typographic minus sign.
fn minus_sign(text: &str) -> String {
    match text.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => text.to_owned(),
    }
}

/// Data range `[min, max]` padded by `pad` of its span on both sides; a zero span is
/// widened to ±(10 % of the value, or 1 if the value is zero).
pub(crate) fn padded(min: f64, max: f64, pad: f64) -> (f64, f64) {
    if max > min {
        let d = (max - min) * pad;
        (min - d, max + d)
    } else {
        let d = if min == 0.0 { 1.0 } else { 0.1 * min.abs() };
        (min - d, max + d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_use_nice_steps_and_consistent_decimals() {
        let a = linear(0.0, 1.0, 5);
        assert_eq!(a.labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let a = linear(-0.12, 0.12, 5);
        assert_eq!(a.labels, ["\u{2212}0.10", "\u{2212}0.05", "0.00", "0.05", "0.10"]);
        let a = linear(0.0, 10.0, 4);
        assert_eq!(a.labels, ["0.0", "2.5", "5.0", "7.5", "10.0"]);
        let a = linear(0.0, 3.0e-5, 3);
        assert_eq!(a.labels, ["0", "1e-5", "2e-5", "3e-5"]);
    }

    #[test]
    fn ticks_stay_inside_the_range() {
        let a = linear(0.03, 0.97, 6);
        assert!(a.ticks.iter().all(|&t| (0.03..=0.97).contains(&t)));
        assert_eq!(a.ticks.len(), a.labels.len());
    }

    #[test]
    fn log_ticks_are_decades_with_minor_lines() {
        let a = logarithmic(-3.0, 1.0, 6);
        assert_eq!(a.labels, ["0.001", "0.01", "0.1", "1", "10"]);
        assert_eq!(a.minor.len(), 4 * 8);
        let a = logarithmic(-0.5, 0.5, 6);
        assert_eq!(a.labels, ["0.5", "1", "2"]);
        let a = logarithmic(-12.0, 0.0, 6);
        assert_eq!(a.labels, ["10¯¹²", "10¯⁹", "10¯⁶", "10¯³", "10⁰"]);
    }

    #[test]
    fn narrow_log_axis_gets_linear_value_ticks() {
        // 72 to 81 holds no 1-2-5 value: ticks at 72, 74, … 80 placed at their logarithms.
        let a = logarithmic(72f64.log10(), 81f64.log10(), 5);
        assert!(a.ticks.len() >= 2, "{a:?}");
        assert_eq!(a.labels.first().map(String::as_str), Some("72"));
        assert!((a.ticks[0] - 72f64.log10()).abs() < 1e-12);
        assert!(a.ticks.iter().all(|&t| t >= a.lo - 1e-12 && t <= a.hi + 1e-12));
    }

    #[test]
    fn padding_handles_constant_data() {
        assert_eq!(padded(0.0, 0.0, 0.05), (-1.0, 1.0));
        assert_eq!(padded(0.0, 10.0, 0.05), (-0.5, 10.5));
    }
}
