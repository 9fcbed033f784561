//! A load's `time`: a known `kind` with only its own keys, finite values, a positive sine
//! frequency, and tables of at least two strictly increasing times with one factor each.

use super::Checker;
use crate::error::{Problem, ScenarioError, number, numbers, string};
use crate::model::TimeFunction;
use crate::raw::RawTime;

/// Each time-function kind with every key it takes.
const TIME_KEYS: [(&str, &[&str]); 4] = [
    ("constant", &["kind"]),
    ("step", &["kind", "start_s"]),
    ("sine", &["kind", "frequency_hz", "phase_deg", "start_s"]),
    ("table", &["kind", "t_s", "factor"]),
];

/// The time function written at `base` (e.g. `loads[2].time`).
pub(super) fn function(c: &Checker<'_>, base: &str, t: RawTime) -> Result<TimeFunction, ScenarioError> {
    let path = |key: &str| format!("{base}.{key}");
    let (kind, allowed) = TIME_KEYS.into_iter().find(|(k, _)| *k == t.kind).ok_or_else(|| {
        c.invalid(
            &path("kind"),
            string(&t.kind),
            Problem::UnknownChoice {
                expected: TimeFunction::NAMES.to_vec(),
            },
        )
    })?;
    if let Some((key, value)) = present(&t).into_iter().find(|(k, _)| !allowed.contains(k)) {
        return Err(c.invalid(
            &path(key),
            value,
            Problem::NotForKind {
                kind,
                item: "time functions",
                allowed,
            },
        ));
    }
    let start_s = || c.finite(&path("start_s"), t.start_s.unwrap_or(0.0));
    Ok(match kind {
        "constant" => TimeFunction::Constant,
        "step" => TimeFunction::Step { start_s: start_s()? },
        "sine" => TimeFunction::Sine {
            frequency_hz: c.positive(
                &path("frequency_hz"),
                t.frequency_hz
                    .ok_or_else(|| c.missing(base, "frequency_hz", None))?,
            )?,
            phase_deg: c.finite(&path("phase_deg"), t.phase_deg.unwrap_or(0.0))?,
            start_s: start_s()?,
        },
        _ => table(c, base, t)?,
    })
}

fn table(c: &Checker<'_>, base: &str, t: RawTime) -> Result<TimeFunction, ScenarioError> {
    let t_path = format!("{base}.t_s");
    let factor_path = format!("{base}.factor");
    let t_s = t.t_s.ok_or_else(|| c.missing(base, "t_s", None))?;
    let factor = t.factor.ok_or_else(|| c.missing(base, "factor", None))?;
    c.finite_slice(&t_path, &t_s)?;
    c.finite_slice(&factor_path, &factor)?;
    if t_s.len() < 2 {
        return Err(c.invalid(&t_path, numbers(&t_s), Problem::TooFew { min: 2 }));
    }
    if factor.len() != t_s.len() {
        return Err(c.invalid(
            &factor_path,
            numbers(&factor),
            Problem::WrongCount {
                expected: t_s.len(),
                found: factor.len(),
                what: "factors, one per time in t_s",
            },
        ));
    }
    if let Some(index) = (1..t_s.len()).find(|&i| t_s[i] <= t_s[i - 1]) {
        return Err(c.invalid(&t_path, numbers(&t_s), Problem::NotIncreasing { index }));
    }
    Ok(TimeFunction::Table { t_s, factor })
}

/// The optional keys written in a time function, with their values as TOML.
fn present(t: &RawTime) -> Vec<(&'static str, String)> {
    [
        ("start_s", t.start_s.map(number)),
        ("frequency_hz", t.frequency_hz.map(number)),
        ("phase_deg", t.phase_deg.map(number)),
        ("t_s", t.t_s.as_deref().map(numbers)),
        ("factor", t.factor.as_deref().map(numbers)),
    ]
    .into_iter()
    .filter_map(|(k, v)| v.map(|v| (k, v)))
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_time_kind_has_its_keys() {
        let names: Vec<&str> = TIME_KEYS.iter().map(|(k, _)| *k).collect();
        assert_eq!(names, TimeFunction::NAMES);
    }
}
