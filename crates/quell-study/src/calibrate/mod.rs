//! Model updating: fit scenario values (key paths, `[*]` tied across items, with bounds) to a
//! board's measured modes ([`target`]: frequencies, damping ratios, mode shapes at probes for
//! pairing by MAC) and static deflections at probes under stated loads, by bounded
//! Levenberg–Marquardt ([`solver`]) on eigenvalue sensitivities ([`model`]) and differences
//! of static solutions ([`statics`]); the standard errors and correlation of the fitted values from the Jacobian;
//! problems that cannot be identified (more parameters than target values, a parameter
//! without effect, parameters that act only together) refused naming the parameters. Plain
//! data in and out; the CLI reads the files and writes the updated scenario.

pub mod model;
pub mod solver;
pub mod statics;
pub mod target;

use nalgebra::{DMatrix, DVector};
use quell_dynamics::DynamicsError;
use quell_scenario::{Scenario, ScenarioError, Value};
use serde::Serialize;

pub use model::{ModesAt, Resolved, Setup};
pub use solver::Stop;
pub use target::{ModeTarget, Parameter, StaticTarget, Target};

use crate::build::BuildError;

/// Why a calibration failed. [`CalibrateError::is_input`] tells exit 2 from exit 3.
#[derive(Debug, thiserror::Error)]
pub enum CalibrateError {
    /// The target file is invalid.
    #[error("{origin}: {message}")]
    Target {
        /// File name.
        origin: String,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A fitted value makes an invalid scenario (unknown key, value out of range).
    #[error(transparent)]
    Scenario(ScenarioError),
    /// A fitted key does not hold a number.
    #[error("parameter {key}: the scenario value at {path} is {value}, not a number")]
    NotANumber {
        /// The target's key.
        key: String,
        /// The concrete path.
        path: String,
        /// What is there.
        value: String,
    },
    /// The model cannot be built at some value.
    #[error(transparent)]
    Build(BuildError),
    /// A fitted value changes the mesh (number of coordinates): mode shapes do not compare.
    #[error("parameter {key} changes the model's coordinates; only values that keep the mesh can be fitted")]
    MeshChanged {
        /// The target's key.
        key: String,
    },
    /// Modes could not be paired (a probe unknown, a mode taken twice, too few modes).
    #[error("mode pairing: {0}")]
    Pairing(String),
    /// The targets cannot determine the parameters.
    #[error("not identifiable: {reason}: {}", .parameters.join(", "))]
    Unidentifiable {
        /// Why.
        reason: String,
        /// The parameters concerned.
        parameters: Vec<String>,
    },
    /// The eigen-solution failed.
    #[error("modal analysis: {0}")]
    Modes(DynamicsError),
    /// The static solution of a `[[static]]` entry failed.
    #[error("static solution ({case}): {error}")]
    Statics {
        /// Which entry.
        case: String,
        /// The solver's error.
        error: DynamicsError,
    },
}

impl CalibrateError {
    /// Whether the input is to blame (exit 2) rather than the numerics (exit 3).
    pub fn is_input(&self) -> bool {
        !matches!(self, Self::Modes(_) | Self::Statics { .. })
    }
}

/// Work done: eigen-solutions (one per point the solver visits), static solutions (one per
/// `[[static]]` entry and point, two more per entry and parameter for the sensitivities) and
/// model builds (the point and two per parameter for the eigenvalue sensitivities, one per
/// static solution).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    /// Modal analyses.
    pub eigen_solutions: usize,
    /// Models built (and their stiffness assembled).
    pub builds: usize,
    /// Nonlinear static solutions.
    pub static_solves: usize,
}

/// Reported after every accepted step.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Accepted steps so far.
    pub iteration: usize,
    /// Points evaluated so far.
    pub evaluations: usize,
    /// ½‖r‖² at the current point.
    pub cost: f64,
    /// The current values, in parameter order.
    pub values: Vec<f64>,
}

/// A fitted value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FittedParameter {
    /// The target's key.
    pub key: String,
    /// The concrete paths it set.
    pub paths: Vec<String>,
    /// Start value.
    pub start: f64,
    /// Fitted value.
    pub value: f64,
    /// Standard error (`None` when the residuals leave no degree of freedom to estimate it).
    pub std_error: Option<f64>,
    /// Bounds.
    pub bounds: [f64; 2],
    /// Whether the value ended on a bound (its standard error then describes the unbounded
    /// fit).
    pub at_bound: bool,
}

/// A measured mode and its model mode at the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeResidual {
    /// The target entry (0-based).
    pub target: usize,
    /// The paired model mode, 1 = lowest.
    pub model_mode: usize,
    /// Modal assurance criterion of the pairing (entries with a shape).
    pub mac: Option<f64>,
    /// Measured frequency \[Hz\].
    pub measured_hz: f64,
    /// Model frequency \[Hz\].
    pub model_hz: f64,
    /// Measured damping ratio, if given.
    pub measured_zeta: Option<f64>,
    /// Model damping ratio.
    pub model_zeta: f64,
}

/// A measured static deflection and the model's at the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticResidual {
    /// The target entry (0-based).
    pub target: usize,
    /// The probe.
    pub probe: String,
    /// Measured transverse deflection \[m\].
    pub measured_m: f64,
    /// Model transverse deflection \[m\].
    pub model_m: f64,
    /// The residual entering the fit: (model − measured)/σ·weight, σ = `std_m` or |measured|.
    pub residual: f64,
}

/// The result of a calibration.
#[derive(Debug, Clone, Serialize)]
pub struct ModelCalibration {
    /// The target's name.
    pub target: String,
    /// The fitted values.
    pub parameters: Vec<FittedParameter>,
    /// Correlation of the fitted values (when standard errors exist).
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Each measured mode at the fit.
    pub modes: Vec<ModeResidual>,
    /// Each measured static deflection at the fit.
    pub statics: Vec<StaticResidual>,
    /// ½‖r‖² at the fit (residuals in standard deviations, or relative).
    pub cost: f64,
    /// Accepted solver steps.
    pub iterations: usize,
    /// Points evaluated.
    pub evaluations: usize,
    /// Eigen-solutions and builds.
    pub counts: Counts,
    /// Whether the solver converged (else it ran out of steps).
    pub converged: bool,
    /// What the standard errors rest on.
    pub uncertainty: String,
    /// The scenario with the fitted values.
    #[serde(skip)]
    pub scenario: Scenario,
}

/// Relative difference step of the sensitivities (central differences: error ~1e-8).
const DIFFERENCE_STEP: f64 = 1e-4;

/// Fits `target`'s parameters of `scenario` to its modes; `origin` names the scenario in
/// messages; `progress` sees every accepted step.
pub fn calibrate(
    scenario: &Scenario,
    target: &Target,
    origin: &str,
    progress: &mut dyn FnMut(&Progress),
) -> Result<ModelCalibration, CalibrateError> {
    let (parameters, starts) = resolve(scenario, target, origin)?;
    let probe_names = shape_probes(target);
    let model_probes = scenario_probe_indices(scenario, &probe_names)?;
    let needed = target
        .modes
        .iter()
        .map(|m| m.mode + 1)
        .max()
        .unwrap_or(0)
        .max(target.modes.len());
    let setup = Setup {
        base: scenario,
        parameters,
        probes: model_probes,
        // No eigen-solution for a target of static deflections only.
        count: if target.modes.is_empty() { 0 } else { needed + 2 },
        origin,
    };
    let cases = statics::cases(scenario, target, origin)?;
    let scale: Vec<f64> = starts
        .iter()
        .zip(&target.parameters)
        .map(|(s, p)| if *s != 0.0 { s.abs() } else { p.max - p.min })
        .collect();
    let steps: Vec<f64> = scale.iter().map(|s| DIFFERENCE_STEP * s).collect();
    let lo: Vec<f64> = target
        .parameters
        .iter()
        .zip(&scale)
        .map(|(p, s)| p.min / s)
        .collect();
    let hi: Vec<f64> = target
        .parameters
        .iter()
        .zip(&scale)
        .map(|(p, s)| p.max / s)
        .collect();
    let x0: Vec<f64> = starts.iter().zip(&scale).map(|(v, s)| v / s).collect();
    let names: Vec<String> = target.parameters.iter().map(|p| p.key.clone()).collect();

    let mut counts = Counts::default();
    let mut checked = false;
    // The last point solved: a trial point accepted by the solver gets its Jacobian without
    // a second eigen-solution.
    let mut last: Option<(model::Point, statics::DeflectionsAt)> = None;
    let mut evaluate = |x: &[f64], with_jacobian: bool| -> Result<solver::Evaluation, CalibrateError> {
        let values: Vec<f64> = x.iter().zip(&scale).map(|(x, s)| x * s).collect();
        let (mut at, mut deflections) = match last.take() {
            Some((p, d)) if p.values == values => (p, d),
            _ => (
                model::point(&setup, &values, &mut counts)?,
                statics::deflections(&cases, &setup.parameters, &values, &mut counts)?,
            ),
        };
        let pairing = pair(target, &probe_names, &at.observed)?;
        let jacobian = if with_jacobian {
            model::sensitivities(&setup, &mut at, &steps, &mut counts)?;
            statics::sensitivities(&cases, &setup.parameters, &mut deflections, &steps, &mut counts)?;
            let (_, mut jacobian) = residuals(target, &at.observed, &pairing, &deflections);
            for (j, s) in scale.iter().enumerate() {
                jacobian.column_mut(j).scale_mut(*s);
            }
            if !checked {
                identifiable(&names, &jacobian)?;
                checked = true;
            }
            jacobian
        } else {
            DMatrix::zeros(0, 0)
        };
        let (residuals, _) = residuals(target, &at.observed, &pairing, &deflections);
        last = Some((at, deflections));
        Ok(solver::Evaluation { residuals, jacobian })
    };
    let mut report = |iteration, evaluations, cost, x: &[f64]| {
        let values = x.iter().zip(&scale).map(|(x, s)| x * s).collect();
        progress(&Progress {
            iteration,
            evaluations,
            cost,
            values,
        })
    };
    let solution = solver::solve(
        &x0,
        &lo,
        &hi,
        &solver::Settings::default(),
        &mut evaluate,
        &mut report,
    )?;
    identifiable(&names, &solution.at.jacobian)?;
    let values: Vec<f64> = solution.x.iter().zip(&scale).map(|(x, s)| x * s).collect();
    // The final point (the solver's last evaluation may have been a rejected trial).
    let at = model::point(&setup, &values, &mut counts)?.observed;
    let pairing = pair(target, &probe_names, &at)?;
    let deflections = statics::deflections(&cases, &setup.parameters, &values, &mut counts)?;
    let (final_residuals, _) = residuals(target, &at, &pairing, &deflections);
    let static_rows = final_residuals.len() - target.statics.len();
    let statics = target
        .statics
        .iter()
        .zip(&deflections.deflection_m)
        .enumerate()
        .map(|(i, (s, w))| StaticResidual {
            target: i,
            probe: s.probe.clone(),
            measured_m: s.deflection_m,
            model_m: *w,
            residual: final_residuals[static_rows + i],
        })
        .collect();
    let (covariance, uncertainty) = covariance(target, &solution.at);
    let parameters = target
        .parameters
        .iter()
        .zip(&setup.parameters)
        .enumerate()
        .map(|(j, (p, r))| FittedParameter {
            key: p.key.clone(),
            paths: r.paths.clone(),
            start: starts[j],
            value: values[j],
            std_error: covariance.as_ref().map(|c| c[(j, j)].sqrt() * scale[j]),
            bounds: [p.min, p.max],
            at_bound: solution.x[j] <= lo[j] || solution.x[j] >= hi[j],
        })
        .collect();
    let correlation = covariance.as_ref().map(|c| {
        let n = c.nrows();
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|k| c[(i, k)] / (c[(i, i)] * c[(k, k)]).sqrt())
                    .collect()
            })
            .collect()
    });
    let modes = target
        .modes
        .iter()
        .zip(&pairing)
        .enumerate()
        .map(|(i, (m, (k, mac)))| ModeResidual {
            target: i,
            model_mode: k + 1,
            mac: *mac,
            measured_hz: m.frequency_hz,
            model_hz: at.frequency_hz[*k],
            measured_zeta: m.zeta,
            model_zeta: at.zeta[*k],
        })
        .collect();
    Ok(ModelCalibration {
        target: target.name.clone(),
        parameters,
        correlation,
        modes,
        statics,
        cost: 0.5 * solution.at.residuals.norm_squared(),
        iterations: solution.iterations,
        evaluations: solution.evaluations,
        counts,
        converged: solution.stop != Stop::Exhausted,
        uncertainty,
        scenario: model::scenario_at(scenario, &setup.parameters, &values, origin)?,
    })
}

/// Each parameter's concrete paths and start value.
fn resolve(
    scenario: &Scenario,
    target: &Target,
    origin: &str,
) -> Result<(Vec<Resolved>, Vec<f64>), CalibrateError> {
    let mut resolved: Vec<Resolved> = Vec::new();
    let mut starts = Vec::new();
    for p in &target.parameters {
        let paths = scenario
            .expand_key(&p.key, origin)
            .map_err(CalibrateError::Scenario)?;
        if let Some(path) = paths
            .iter()
            .find(|path| resolved.iter().any(|r| r.paths.contains(path)))
        {
            return Err(CalibrateError::Unidentifiable {
                reason: format!("{path} is fitted by two parameters"),
                parameters: resolved
                    .iter()
                    .filter(|r| r.paths.contains(path))
                    .map(|r| r.key.clone())
                    .chain([p.key.clone()])
                    .collect(),
            });
        }
        let first = scenario
            .value_at(&paths[0], origin)
            .map_err(CalibrateError::Scenario)?;
        let current = match first {
            Value::Float(x) => x,
            Value::Integer(i) => i as f64,
            other => {
                return Err(CalibrateError::NotANumber {
                    key: p.key.clone(),
                    path: paths[0].clone(),
                    value: other.to_string(),
                });
            }
        };
        starts.push(p.start.unwrap_or(current).clamp(p.min, p.max));
        resolved.push(Resolved {
            key: p.key.clone(),
            paths,
        });
    }
    Ok((resolved, starts))
}

/// The probes named by any shape, in name order.
fn shape_probes(target: &Target) -> Vec<String> {
    let mut names: Vec<String> = target
        .modes
        .iter()
        .flat_map(|m| m.shape.iter().map(|(p, _)| p.clone()))
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The index of each named probe among the scenario's probes (the model keeps their order).
fn scenario_probe_indices(scenario: &Scenario, names: &[String]) -> Result<Vec<usize>, CalibrateError> {
    names
        .iter()
        .map(|n| {
            scenario.probes.iter().position(|p| &p.name == n).ok_or_else(|| {
                let known: Vec<&str> = scenario.probes.iter().map(|p| p.name.as_str()).collect();
                CalibrateError::Pairing(format!(
                    "shape probe \"{n}\" is not a probe of the scenario ({})",
                    known.join(", ")
                ))
            })
        })
        .collect()
}

/// The modal assurance criterion |aᵀb|²/(aᵀa · bᵀb) (Allemang & Brown 1982).
pub fn mac(a: &[f64], b: &[f64]) -> f64 {
    let ab: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let aa: f64 = a.iter().map(|x| x * x).sum();
    let bb: f64 = b.iter().map(|x| x * x).sum();
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab * ab / (aa * bb)
    }
}

/// The model mode (0-based) of every target entry and its MAC: entries with a shape greedily
/// by the highest MAC first, the others by their mode number.
fn pair(
    target: &Target,
    probes: &[String],
    at: &ModesAt,
) -> Result<Vec<(usize, Option<f64>)>, CalibrateError> {
    let count = at.frequency_hz.len();
    let mut taken = vec![None::<usize>; count];
    let mut out = vec![None; target.modes.len()];
    let mut candidates = Vec::new();
    for (t, m) in target
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.shape.is_empty())
    {
        let measured: Vec<f64> = m.shape.iter().map(|(_, x)| *x).collect();
        for k in 0..count {
            let model: Vec<f64> = m
                .shape
                .iter()
                .map(|(p, _)| at.shape[k][probes.iter().position(|q| q == p).expect("a shape probe")])
                .collect();
            candidates.push((mac(&measured, &model), t, k));
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (value, t, k) in candidates {
        if out[t].is_none() && taken[k].is_none() {
            out[t] = Some((k, Some(value)));
            taken[k] = Some(t);
        }
    }
    for (t, m) in target
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.shape.is_empty())
    {
        if m.mode >= count {
            return Err(CalibrateError::Pairing(format!(
                "modes[{t}]: model mode {} is beyond the {count} solved",
                m.mode + 1
            )));
        }
        if let Some(other) = taken[m.mode] {
            return Err(CalibrateError::Pairing(format!(
                "modes[{t}] and modes[{other}] both pair with model mode {}; give a shape or another mode number",
                m.mode + 1
            )));
        }
        taken[m.mode] = Some(t);
        out[t] = Some((m.mode, None));
    }
    Ok(out.into_iter().map(|p| p.expect("every entry paired")).collect())
}

/// The residuals (frequency, then damping where given, per mode entry; then one per static
/// entry) and ∂r/∂p.
fn residuals(
    target: &Target,
    at: &ModesAt,
    pairing: &[(usize, Option<f64>)],
    deflections: &statics::DeflectionsAt,
) -> (DVector<f64>, DMatrix<f64>) {
    let n = at.dfrequency.ncols();
    let mut r = Vec::new();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (m, (k, _)) in target.modes.iter().zip(pairing) {
        let sigma = m.std_hz.unwrap_or(m.frequency_hz) / m.weight;
        r.push((at.frequency_hz[*k] - m.frequency_hz) / sigma);
        rows.push((0..n).map(|j| at.dfrequency[(*k, j)] / sigma).collect());
        if let Some(zeta) = m.zeta {
            let sigma = m.zeta_std.unwrap_or(zeta) / m.weight;
            r.push((at.zeta[*k] - zeta) / sigma);
            rows.push((0..n).map(|j| at.dzeta[(*k, j)] / sigma).collect());
        }
    }
    for (i, s) in target.statics.iter().enumerate() {
        let sigma = s.std_m.unwrap_or(s.deflection_m.abs()) / s.weight;
        r.push((deflections.deflection_m[i] - s.deflection_m) / sigma);
        let has = deflections.ddeflection.nrows() > i;
        rows.push(
            (0..n)
                .map(|j| {
                    if has {
                        deflections.ddeflection[(i, j)] / sigma
                    } else {
                        0.0
                    }
                })
                .collect(),
        );
    }
    let jacobian = DMatrix::from_fn(rows.len(), n, |i, j| rows[i][j]);
    (DVector::from_vec(r), jacobian)
}

/// Refuses a Jacobian (in scaled parameters) that cannot determine every parameter.
fn identifiable(names: &[String], j: &DMatrix<f64>) -> Result<(), CalibrateError> {
    let (m, n) = j.shape();
    if n > m {
        return Err(CalibrateError::Unidentifiable {
            reason: format!("{n} parameters but only {m} target values"),
            parameters: names.to_vec(),
        });
    }
    let norms: Vec<f64> = (0..n).map(|c| j.column(c).norm()).collect();
    let largest = norms.iter().copied().fold(0.0, f64::max);
    let idle: Vec<String> = (0..n)
        .filter(|&c| norms[c] <= 1e-9 * largest || norms[c] == 0.0)
        .map(|c| names[c].clone())
        .collect();
    if !idle.is_empty() {
        return Err(CalibrateError::Unidentifiable {
            reason: "no effect on any target".into(),
            parameters: idle,
        });
    }
    // Columns scaled to unit length, so the test is on their directions only.
    let unit = DMatrix::from_fn(m, n, |r, c| j[(r, c)] / norms[c]);
    let svd = unit.svd(false, true);
    let (smallest, index) =
        svd.singular_values
            .iter()
            .enumerate()
            .fold(
                (f64::INFINITY, 0),
                |best, (i, &s)| if s < best.0 { (s, i) } else { best },
            );
    if smallest < 1e-6 {
        let v_t = svd.v_t.expect("requested");
        let involved: Vec<String> = (0..n)
            .filter(|&c| v_t[(index, c)].abs() > 0.1)
            .map(|c| names[c].clone())
            .collect();
        return Err(CalibrateError::Unidentifiable {
            reason: "only a combination of these acts on the targets".into(),
            parameters: involved,
        });
    }
    Ok(())
}

/// (JᵀJ)⁻¹ in scaled parameters, scaled by the residual variance unless every residual is
/// in standard deviations; and what it rests on.
fn covariance(target: &Target, at: &solver::Evaluation) -> (Option<DMatrix<f64>>, String) {
    let (m, n) = at.jacobian.shape();
    let known = target
        .modes
        .iter()
        .all(|t| t.std_hz.is_some() && (t.zeta.is_none() || t.zeta_std.is_some()))
        && target.statics.iter().all(|s| s.std_m.is_some());
    let Some(inverse) = (at.jacobian.transpose() * &at.jacobian).try_inverse() else {
        return (None, "the Jacobian is singular: no standard errors".into());
    };
    if known {
        return (
            Some(inverse),
            "the targets' standard deviations (std_hz, zeta_std, std_m)".into(),
        );
    }
    if m <= n {
        return (
            None,
            format!(
                "none: {m} target values for {n} parameters leave no residual to estimate the noise from; give std_hz (and zeta_std, std_m)"
            ),
        );
    }
    let variance = at.residuals.norm_squared() / (m - n) as f64;
    (
        Some(inverse * variance),
        format!("the residual variance of the fit ({} degrees of freedom)", m - n),
    )
}

impl ModelCalibration {
    /// The updated scenario as TOML, headed by comments saying what was fitted (the
    /// original's comments are not kept: `Scenario::to_toml_string`).
    pub fn updated_toml(&self, scenario_origin: &str, target_origin: &str) -> String {
        let mut head = format!(
            "# Calibrated by `quell calibrate {scenario_origin} --target {target_origin}` (target \"{}\"):\n",
            self.target
        );
        for p in &self.parameters {
            let error = p.std_error.map_or("no standard error".to_owned(), |s| {
                format!("standard error {s:.4e}")
            });
            head.push_str(&format!(
                "#   {} = {:e} (start {:e}, {error}{})\n",
                p.key,
                p.value,
                p.start,
                if p.at_bound { ", at a bound" } else { "" }
            ));
        }
        for m in &self.modes {
            head.push_str(&format!(
                "#   measured mode {}: {} Hz, model mode {} at {:.6} Hz{}\n",
                m.target + 1,
                m.measured_hz,
                m.model_mode,
                m.model_hz,
                m.mac.map_or(String::new(), |mac| format!(", MAC {mac:.4}"))
            ));
        }
        for s in &self.statics {
            head.push_str(&format!(
                "#   measured static deflection {} at probe {}: {:e} m, model {:e} m\n",
                s.target + 1,
                s.probe,
                s.measured_m,
                s.model_m
            ));
        }
        head + &self.scenario.to_toml_string()
    }
}
