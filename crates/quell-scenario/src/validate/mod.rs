//! Semantic validation: raw structs → [`Scenario`], checking every number (finite, in range),
//! every name (non-empty, unique, resolving) and every point (inside its panel). The first
//! broken rule is returned, located by key path and source line. Tables are checked in the
//! order they depend on each other: materials, panels, patches (on panels, of materials),
//! supports, probes, loads (on panels and patches), joints, damping, simulation (its mode among
//! the analysis' modes), and the study tables (rig, plant, controllers, tuning, tests; their
//! references into the model are resolved by the study job).

mod attachments;
mod dynamics;
mod joints;
mod loads;
mod materials;
mod panels;
mod patches;
mod study;
mod time;

use crate::error::{Problem, ScenarioError, number, numbers, string};
use crate::model::{Analysis, Scenario, Study};
use crate::raw::{RawAnalysis, RawScenario, Tag, Word};
use crate::source::SourceMap;

/// Validates `raw`, parsed from a source indexed by `map`.
pub(super) fn scenario(
    raw: RawScenario,
    origin: &str,
    map: &SourceMap<'_>,
) -> Result<Scenario, ScenarioError> {
    let c = Checker { origin, map };
    c.name("name", &raw.name)?;
    if raw.panels.is_empty() {
        return Err(ScenarioError::NoPanels {
            origin: origin.to_owned(),
        });
    }
    let analysis = analysis(&c, raw.analysis.unwrap_or_default())?;
    let materials = materials::materials(&c, raw.materials)?;
    let panels = panels::panels(&c, raw.panels, &materials)?;
    let patches = patches::patches(&c, raw.patches, &panels, &materials)?;
    let supports = attachments::supports(&c, raw.supports, &panels)?;
    let probes = attachments::probes(&c, raw.probes, &panels)?;
    let loads = loads::loads(&c, raw.loads, &panels, &patches)?;
    let joints = joints::joints(&c, raw.joints, &panels)?;
    let damping = dynamics::damping(&c, raw.damping)?;
    let simulation = dynamics::simulation(&c, raw.simulation, &analysis)?;
    let rig = study::rig(&c, raw.rig)?;
    let study = Study {
        plant: study::plant(&c, raw.plant, &rig.daq)?,
        controllers: study::controllers(&c, raw.controllers)?,
        tuning: study::tuning(&c, raw.tuning)?,
        tests: study::tests(&c, raw.tests, &rig.daq)?,
        rig,
    };
    Ok(Scenario {
        name: raw.name,
        description: raw.description,
        analysis,
        materials,
        panels,
        supports,
        probes,
        loads: loads.mechanical,
        patches,
        voltage_loads: loads.voltage,
        joints,
        damping,
        simulation,
        study,
    })
}

fn analysis(c: &Checker<'_>, raw: RawAnalysis) -> Result<Analysis, ScenarioError> {
    let defaults = Analysis::default();
    Ok(Analysis {
        modes: c.count("analysis.modes", raw.modes.unwrap_or(defaults.modes))?,
        load_steps: c.count(
            "analysis.load_steps",
            raw.load_steps.unwrap_or(defaults.load_steps),
        )?,
    })
}

/// The keys of `keys` that are written, with their values as TOML, in the given order.
fn written<const N: usize>(keys: [(&'static str, Option<String>); N]) -> Vec<(&'static str, String)> {
    keys.into_iter().filter_map(|(k, v)| v.map(|v| (k, v))).collect()
}

/// The origin and source map every check needs to build its error.
pub(super) struct Checker<'a> {
    origin: &'a str,
    map: &'a SourceMap<'a>,
}

impl Checker<'_> {
    /// An [`ScenarioError::Invalid`] at `path`.
    fn invalid(&self, path: &str, value: String, problem: Problem) -> ScenarioError {
        ScenarioError::Invalid {
            origin: self.origin.to_owned(),
            path: path.to_owned(),
            value,
            problem: Box::new(problem),
            line: self.map.line_of(path),
        }
    }

    /// A [`ScenarioError::MissingKey`] for `key` of the table at `table`.
    fn missing(&self, table: &str, key: &str, hint: Option<String>) -> ScenarioError {
        ScenarioError::MissingKey {
            origin: self.origin.to_owned(),
            path: crate::parse::join(table, key),
            hint,
            line: self.map.line_of(table),
        }
    }

    /// `x` if finite.
    fn finite(&self, path: &str, x: f64) -> Result<f64, ScenarioError> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.invalid(path, number(x), Problem::NotFinite))
        }
    }

    /// `x` if finite and > 0.
    fn positive(&self, path: &str, x: f64) -> Result<f64, ScenarioError> {
        if self.finite(path, x)? > 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(path, number(x), Problem::NotPositive))
        }
    }

    /// `x` if finite and ≥ 0.
    fn non_negative(&self, path: &str, x: f64) -> Result<f64, ScenarioError> {
        if self.finite(path, x)? >= 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(path, number(x), Problem::Negative))
        }
    }

    /// `x`, if given, finite and > 0.
    fn positive_opt(&self, path: &str, x: Option<f64>) -> Result<Option<f64>, ScenarioError> {
        x.map(|x| self.positive(path, x)).transpose()
    }

    /// `Ok` if every item of `xs` is finite.
    fn finite_slice(&self, path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
        if xs.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.invalid(path, numbers(xs), Problem::NotFinite))
        }
    }

    /// The item spelled `name` (by `from_name`), or an error listing the `expected` spellings.
    fn choice<T>(
        &self,
        path: &str,
        name: &str,
        from_name: impl Fn(&str) -> Option<T>,
        expected: &'static [&'static str],
    ) -> Result<T, ScenarioError> {
        from_name(name).ok_or_else(|| self.unknown_choice(path, name, expected.to_vec()))
    }

    /// The value of `W` spelled `name` at `path`, or an error listing every spelling of `W`.
    fn word<W: Word>(&self, path: &str, name: &str) -> Result<W, ScenarioError> {
        W::from_word(name).ok_or_else(|| self.unknown_choice(path, name, W::words()))
    }

    /// The `kind` of the table at `base`, spelled `name`; an error naming the first key of
    /// `present` (the optional keys written, with their values) that this kind does not take.
    fn tag<T: Tag>(
        &self,
        base: &str,
        name: &str,
        present: Vec<(&'static str, String)>,
    ) -> Result<T, ScenarioError> {
        let tag = self.word::<T>(&crate::parse::join(base, "kind"), name)?;
        let allowed = tag.keys();
        match present.into_iter().find(|(k, _)| !allowed.contains(k)) {
            Some((key, value)) => Err(self.invalid(
                &crate::parse::join(base, key),
                value,
                Problem::NotForKind {
                    kind: tag.word(),
                    item: T::ITEMS,
                    allowed,
                },
            )),
            None => Ok(tag),
        }
    }

    /// A [`Problem::UnknownChoice`] for `name` at `path`.
    fn unknown_choice(&self, path: &str, name: &str, expected: Vec<&'static str>) -> ScenarioError {
        self.invalid(path, string(name), Problem::UnknownChoice { expected })
    }

    /// `xs` if every component is finite.
    fn finite_all<const N: usize>(&self, path: &str, xs: [f64; N]) -> Result<[f64; N], ScenarioError> {
        if xs.iter().all(|x| x.is_finite()) {
            Ok(xs)
        } else {
            Err(self.invalid(path, numbers(&xs), Problem::NotFinite))
        }
    }

    /// `n` if ≥ 1.
    fn count(&self, path: &str, n: usize) -> Result<usize, ScenarioError> {
        if n >= 1 {
            Ok(n)
        } else {
            Err(self.invalid(path, n.to_string(), Problem::Zero))
        }
    }

    /// `Ok` if the name is not empty.
    fn name(&self, path: &str, name: &str) -> Result<(), ScenarioError> {
        if name.is_empty() {
            Err(self.invalid(path, string(name), Problem::Empty))
        } else {
            Ok(())
        }
    }

    /// `Ok` if the name of item `i` of the array `table` (`panels`) is not empty and not the
    /// name of an `earlier` item.
    fn item_name<'n>(
        &self,
        table: &str,
        i: usize,
        name: &str,
        earlier: impl IntoIterator<Item = &'n str>,
    ) -> Result<(), ScenarioError> {
        let path = format!("{table}[{i}].name");
        self.name(&path, name)?;
        self.unique(&path, name, earlier, |j| format!("{table}[{j}].name"))
    }

    /// `Ok` if `name` (at `path`) is not among the `earlier` ones (at `earlier_path(i)`).
    fn unique<'n>(
        &self,
        path: &str,
        name: &str,
        earlier: impl IntoIterator<Item = &'n str>,
        earlier_path: impl Fn(usize) -> String,
    ) -> Result<(), ScenarioError> {
        match earlier.into_iter().position(|n| n == name) {
            Some(i) => Err(self.invalid(
                path,
                string(name),
                Problem::Duplicate {
                    first: earlier_path(i),
                },
            )),
            None => Ok(()),
        }
    }
}
