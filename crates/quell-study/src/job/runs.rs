//! The test matrix: every test of the protocol with every controller, each on its own copy of
//! the reduced rig (run in parallel, collected in order, so the result does not depend on the
//! thread count), with its metrics, spectra and the reductions against no control.

use rayon::prelude::*;

use super::JobError;
use super::progress::{Progress, ProgressFn, Stage};
use super::result::{ControllerId, Run, TestSummary};
use quell_rig::plant::StateSpacePlant;
use quell_rig::protocol::{MetricsConfig, TestKind, TestRecord, compare, evaluate, run_test, spectra};
use quell_rig::rig::{ControllerSpec, Rig, RigConfig};

/// The rated voltage windows of the driven patches [V]: the tightest over the actuators, and
/// the exciter's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PatchRatings {
    /// (lowest, highest) voltage every actuator patch is rated for.
    pub actuator_v: (f64, f64),
    /// (lowest, highest) voltage the exciter patch is rated for.
    pub exciter_v: (f64, f64),
}

/// Every (test, controller) run: the summaries and the records, test-major; each run's
/// driven voltages are compared with the patches' `ratings`.
pub(crate) fn run_matrix(
    rig: &Rig<StateSpacePlant>,
    tests: &[TestKind],
    controllers: &[(ControllerId, ControllerSpec)],
    ratings: &PatchRatings,
    progress: ProgressFn<'_>,
) -> Result<(Vec<TestSummary>, Vec<Run>), JobError> {
    let jobs: Vec<(usize, usize)> = (0..tests.len())
        .flat_map(|t| (0..controllers.len()).map(move |c| (t, c)))
        .collect();
    let total = jobs.len() as u64;
    let done = std::sync::atomic::AtomicU64::new(0);
    let config = MetricsConfig::default();
    let outcomes: Vec<Result<(TestSummary, Run), JobError>> = jobs
        .par_iter()
        .map(|&(t, c)| {
            let (id, spec) = &controllers[c];
            let mut rig = rig.clone();
            let mut controller = spec.build(rig.sample_time_s())?;
            let record = run_test(&mut rig, &tests[t], controller.as_deref_mut())?;
            let summary = summarise(&record, t, id, rig.config(), ratings, &config)?;
            let spectra = spectra(&record, &config)?;
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(Progress {
                stage: Stage::Tests,
                done: n,
                total,
            });
            Ok((
                summary,
                Run {
                    test_index: t,
                    controller: id.clone(),
                    record,
                    spectra,
                },
            ))
        })
        .collect();
    let (mut summaries, mut runs) = (Vec::new(), Vec::new());
    for outcome in outcomes {
        let (s, r) = outcome?;
        summaries.push(s);
        runs.push(r);
    }
    add_reductions(&mut summaries)?;
    Ok((summaries, runs))
}

/// The summary of one run (reductions filled in later). Every actuator's voltage is the bias
/// plus its polarity times the recorded first channel's deviation (the channels share one
/// command and one amplifier setting).
pub(crate) fn summarise(
    record: &TestRecord,
    test_index: usize,
    controller: &ControllerId,
    rig: &RigConfig,
    ratings: &PatchRatings,
    config: &MetricsConfig,
) -> Result<TestSummary, JobError> {
    let metrics = evaluate(record, config)?;
    let (a, e) = (&rig.amplifier, &rig.exciter.amplifier);
    let range = |series: &[f64], bias: f64| {
        series
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], &v| {
                [lo.min(bias + v), hi.max(bias + v)]
            })
    };
    let actuator = range(&record.actuator_deviation_v, a.bias_v);
    let exciter = range(&record.exciter_deviation_v, e.bias_v);
    let inside = |r: [f64; 2], (lo, hi): (f64, f64)| r[0] >= lo && r[1] <= hi;
    let mirrored = [2.0 * a.bias_v - actuator[1], 2.0 * a.bias_v - actuator[0]];
    let reversed = rig.actuator_polarity.iter().any(|&p| p < 0.0);
    Ok(TestSummary {
        test: record.test.name(),
        test_index,
        controller: controller.clone(),
        settling_time_s: metrics.settling.as_ref().and_then(|s| s.time_s),
        residual_amplitude_m: 1e-3 * metrics.residual.envelope_mean_mm,
        residual_rms_amplitude_m: 1e-3 * metrics.residual.rms_sqrt2_mm,
        peak_voltage_v: metrics.peak_actuator_deviation_v,
        peak_power_w: metrics.peak_power_w,
        actuator_voltage_range_v: actuator,
        exciter_voltage_range_v: exciter,
        within_window: inside(actuator, ratings.actuator_v)
            && (!reversed || inside(mirrored, ratings.actuator_v))
            && inside(exciter, ratings.exciter_v),
        clamped_samples: metrics.clamped_samples,
        metrics,
        reduction: None,
        kind: record.test,
    })
}

/// Each controlled run against the uncontrolled run of the same test.
fn add_reductions(summaries: &mut [TestSummary]) -> Result<(), JobError> {
    let baselines: Vec<(usize, quell_rig::protocol::TestMetrics)> = summaries
        .iter()
        .filter(|s| s.controller == ControllerId::None)
        .map(|s| (s.test_index, s.metrics.clone()))
        .collect();
    for s in summaries
        .iter_mut()
        .filter(|s| s.controller != ControllerId::None)
    {
        if let Some((_, base)) = baselines.iter().find(|(t, _)| *t == s.test_index) {
            s.reduction = Some(compare(base, &s.metrics)?);
        }
    }
    Ok(())
}
