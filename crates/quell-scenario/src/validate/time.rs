//! A load's `time`: a known `kind` with only its own keys, finite values, a positive sine
//! frequency, and tables of at least two strictly increasing times with one factor each.

use super::{Checker, written};
use crate::error::{Problem, ScenarioError, number, numbers};
use crate::model::TimeFunction;
use crate::raw::{RawTime, TimeTag};

/// The time function written at `base` (e.g. `loads[2].time`).
pub(super) fn function(c: &Checker<'_>, base: &str, t: RawTime) -> Result<TimeFunction, ScenarioError> {
    let path = |key: &str| format!("{base}.{key}");
    let kind = c.tag::<TimeTag>(base, &t.kind, present(&t))?;
    let start_s = || c.finite(&path("start_s"), t.start_s.unwrap_or(0.0));
    Ok(match kind {
        TimeTag::Constant => TimeFunction::Constant,
        TimeTag::Step => TimeFunction::Step { start_s: start_s()? },
        TimeTag::Sine => TimeFunction::Sine {
            frequency_hz: c.positive(
                &path("frequency_hz"),
                t.frequency_hz
                    .ok_or_else(|| c.missing(base, "frequency_hz", None))?,
            )?,
            phase_deg: c.finite(&path("phase_deg"), t.phase_deg.unwrap_or(0.0))?,
            start_s: start_s()?,
        },
        TimeTag::Table => table(c, base, t)?,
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
    written([
        ("start_s", t.start_s.map(number)),
        ("frequency_hz", t.frequency_hz.map(number)),
        ("phase_deg", t.phase_deg.map(number)),
        ("t_s", t.t_s.as_deref().map(numbers)),
        ("factor", t.factor.as_deref().map(numbers)),
    ])
}
