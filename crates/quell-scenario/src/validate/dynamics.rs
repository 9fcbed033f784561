//! `[damping]` (a known kind; for Rayleigh exactly one of the ratio and coefficient forms, ζ in
//! (0, 1), f > 0, α, β ≥ 0; for modal exactly one of `zeta` and a non-empty `zeta_per_mode`,
//! each in (0, 1)) and `[simulation]` (positive duration and step with dt ≤ duration,
//! ρ∞ in [0, 1], at least one substep, a known initial condition whose mode keys appear only
//! with `initial = "mode"`, and a mode number among the computed modes).

use super::{Checker, written};
use crate::error::{Problem, ScenarioError, number, numbers, string};
use crate::model::{Analysis, Damping, InitialCondition, RayleighSplit, Simulation};
use crate::raw::{DampingTag, InitialTag, RawDamping, RawSimulation, Word};

const FORMS_HINT: &str = "give zeta and frequency_hz (a damping ratio at a frequency) or \
                          alpha_per_s and beta_s (the coefficients)";
const MODE: &str = "initial = \"mode\"";
const MODAL_HINT: &str = "give zeta (one damping ratio for every mode) or zeta_per_mode (a list \
                          from the first mode; modes beyond it take the last)";

pub(super) fn damping(c: &Checker<'_>, raw: Option<RawDamping>) -> Result<Damping, ScenarioError> {
    let Some(d) = raw else {
        return Ok(Damping::None);
    };
    if let (Some(DampingTag::Rayleigh), Some(list)) = (DampingTag::from_word(&d.kind), &d.zeta_per_mode) {
        return Err(c.invalid(
            "damping.zeta_per_mode",
            numbers(list),
            Problem::OnlyWith {
                condition: "kind = \"modal\"",
            },
        ));
    }
    match c.tag::<DampingTag>("damping", &d.kind, present(&d))? {
        DampingTag::None => Ok(Damping::None),
        DampingTag::Rayleigh => rayleigh(c, &d),
        DampingTag::Modal => modal(c, &d),
    }
}

/// The optional keys written in `[damping]`, with their values as TOML.
fn present(d: &RawDamping) -> Vec<(&'static str, String)> {
    written([
        ("zeta", d.zeta.map(number)),
        ("frequency_hz", d.frequency_hz.map(number)),
        ("alpha_per_s", d.alpha_per_s.map(number)),
        ("beta_s", d.beta_s.map(number)),
        ("split", d.split.as_deref().map(string)),
        ("zeta_per_mode", d.zeta_per_mode.as_deref().map(numbers)),
    ])
}

/// `kind = "modal"` (its keys checked): `zeta` or `zeta_per_mode`, each ratio in (0, 1).
fn modal(c: &Checker<'_>, d: &RawDamping) -> Result<Damping, ScenarioError> {
    let (key, list) = match (d.zeta, &d.zeta_per_mode) {
        (Some(_), Some(list)) => {
            return Err(c.invalid(
                "damping.zeta_per_mode",
                numbers(list),
                Problem::ExclusiveKeys {
                    other_key: "zeta",
                    hint: MODAL_HINT,
                },
            ));
        }
        (None, None) => return Err(c.missing("damping", "zeta", Some(MODAL_HINT.to_owned()))),
        (Some(zeta), None) => ("damping.zeta", vec![zeta]),
        (None, Some(list)) if list.is_empty() => {
            return Err(c.invalid("damping.zeta_per_mode", numbers(list), Problem::Empty));
        }
        (None, Some(list)) => ("damping.zeta_per_mode", list.clone()),
    };
    for &zeta in &list {
        ratio_in_range(c, key, zeta)?;
    }
    Ok(Damping::Modal { zeta_per_mode: list })
}

/// A damping ratio: finite and strictly between 0 and 1.
fn ratio_in_range(c: &Checker<'_>, key: &str, zeta: f64) -> Result<f64, ScenarioError> {
    if !(0.0 < c.finite(key, zeta)? && zeta < 1.0) {
        return Err(c.invalid(
            key,
            number(zeta),
            Problem::OutOfRange {
                min: 0.0,
                max: 1.0,
                closed: false,
            },
        ));
    }
    Ok(zeta)
}

/// `kind = "rayleigh"` (its keys checked): exactly one of the ratio and coefficient forms.
fn rayleigh(c: &Checker<'_>, d: &RawDamping) -> Result<Damping, ScenarioError> {
    let ratio = [("zeta", d.zeta), ("frequency_hz", d.frequency_hz)];
    let coefficients = [("alpha_per_s", d.alpha_per_s), ("beta_s", d.beta_s)];
    let need =
        |key: &str, x: Option<f64>| x.ok_or_else(|| c.missing("damping", key, Some(FORMS_HINT.to_owned())));
    match (first_written(ratio), first_written(coefficients)) {
        (Some((ratio_key, _)), Some((key, value))) => Err(c.invalid(
            &format!("damping.{key}"),
            number(value),
            Problem::ExclusiveKeys {
                other_key: ratio_key,
                hint: FORMS_HINT,
            },
        )),
        (None, None) => Err(c.missing("damping", "zeta", Some(FORMS_HINT.to_owned()))),
        (Some(_), None) => {
            let zeta = ratio_in_range(c, "damping.zeta", need("zeta", d.zeta)?)?;
            let frequency_hz = c.positive("damping.frequency_hz", need("frequency_hz", d.frequency_hz)?)?;
            let split = match &d.split {
                Some(name) => c.word("damping.split", name)?,
                None => RayleighSplit::default(),
            };
            Ok(Damping::RayleighRatio {
                zeta,
                frequency_hz,
                split,
            })
        }
        (None, Some(_)) => {
            if let Some(split) = &d.split {
                return Err(c.invalid(
                    "damping.split",
                    string(split),
                    Problem::OnlyWith {
                        condition: "zeta and frequency_hz",
                    },
                ));
            }
            Ok(Damping::RayleighCoefficients {
                alpha_per_s: c.non_negative("damping.alpha_per_s", need("alpha_per_s", d.alpha_per_s)?)?,
                beta_s: c.non_negative("damping.beta_s", need("beta_s", d.beta_s)?)?,
            })
        }
    }
}

pub(super) fn simulation(
    c: &Checker<'_>,
    raw: Option<RawSimulation>,
    analysis: &Analysis,
) -> Result<Option<Simulation>, ScenarioError> {
    let Some(s) = raw else {
        return Ok(None);
    };
    let duration_s = c.positive("simulation.duration_s", s.duration_s)?;
    let defaults = Simulation::with_duration(duration_s);
    let dt_s = c.positive("simulation.dt_s", s.dt_s.unwrap_or(defaults.dt_s))?;
    if dt_s > duration_s {
        return Err(c.invalid(
            "simulation.dt_s",
            number(dt_s),
            Problem::NotInOrder {
                relation: "at most",
                other_key: "simulation.duration_s".to_owned(),
                other: number(duration_s),
            },
        ));
    }
    let rho_inf = c.finite("simulation.rho_inf", s.rho_inf.unwrap_or(defaults.rho_inf))?;
    if !(0.0..=1.0).contains(&rho_inf) {
        return Err(c.invalid(
            "simulation.rho_inf",
            number(rho_inf),
            Problem::OutOfRange {
                min: 0.0,
                max: 1.0,
                closed: true,
            },
        ));
    }
    let substeps = c.count("simulation.substeps", s.substeps.unwrap_or(defaults.substeps))?;
    Ok(Some(Simulation {
        duration_s,
        dt_s,
        rho_inf,
        substeps,
        initial: initial(c, &s, analysis)?,
    }))
}

fn initial(
    c: &Checker<'_>,
    s: &RawSimulation,
    analysis: &Analysis,
) -> Result<InitialCondition, ScenarioError> {
    let kind = match &s.initial {
        Some(name) => c.word("simulation.initial", name)?,
        None => InitialTag::of(&InitialCondition::default()),
    };
    if kind != InitialTag::Mode {
        let mode_keys = [
            ("mode", s.mode.map(|m| m.to_string())),
            ("mode_velocity_m_s", s.mode_velocity_m_s.map(number)),
        ];
        if let Some((key, value)) = mode_keys.into_iter().find_map(|(k, v)| v.map(|v| (k, v))) {
            return Err(c.invalid(
                &format!("simulation.{key}"),
                value,
                Problem::OnlyWith { condition: MODE },
            ));
        }
    }
    match kind {
        InitialTag::Rest => Ok(InitialCondition::Rest),
        InitialTag::Release => Ok(InitialCondition::Release),
        InitialTag::Mode => Ok(InitialCondition::Mode {
            mode: mode_number(c, s, analysis)?,
            velocity_m_s: mode_velocity(c, s)?,
        }),
    }
}

/// `simulation.mode`: ≥ 1 and among the `analysis.modes` computed modes.
fn mode_number(c: &Checker<'_>, s: &RawSimulation, analysis: &Analysis) -> Result<usize, ScenarioError> {
    let mode = c.count("simulation.mode", s.mode.unwrap_or(Simulation::DEFAULT_MODE))?;
    if mode > analysis.modes {
        return Err(c.invalid(
            "simulation.mode",
            mode.to_string(),
            Problem::NotInOrder {
                relation: "at most",
                other_key: "analysis.modes".to_owned(),
                other: analysis.modes.to_string(),
            },
        ));
    }
    Ok(mode)
}

/// `simulation.mode_velocity_m_s`: required with a mode initial condition, > 0.
fn mode_velocity(c: &Checker<'_>, s: &RawSimulation) -> Result<f64, ScenarioError> {
    let velocity = s.mode_velocity_m_s.ok_or_else(|| {
        c.missing(
            "simulation",
            "mode_velocity_m_s",
            Some(format!("{MODE} needs the peak velocity of the mode shape")),
        )
    })?;
    c.positive("simulation.mode_velocity_m_s", velocity)
}

/// The first key of a form that is written, with its value.
fn first_written(form: [(&'static str, Option<f64>); 2]) -> Option<(&'static str, f64)> {
    form.into_iter().find_map(|(k, v)| v.map(|v| (k, v)))
}
