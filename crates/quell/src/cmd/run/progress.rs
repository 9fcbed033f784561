//! Progress of the study on stderr: one indicatif bar per stage (model, identification, GA
//! tuning in generations, tests in runs, full model in samples), created when the stage
//! reports first (indicatif draws nothing when stderr is not a terminal), and the one-line
//! stage summary printed after every run.

use std::sync::{Mutex, PoisonError};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use quell_study::job::{Progress, Stage, StudyResult};

/// The stages in order, for the bar slots.
const STAGES: [Stage; 5] = [
    Stage::Model,
    Stage::Identification,
    Stage::Tuning,
    Stage::Tests,
    Stage::Confirmation,
];

/// The bars of one study; `update` may be called from any thread.
pub struct StageBars {
    multi: MultiProgress,
    bars: Mutex<[Option<ProgressBar>; 5]>,
}

impl StageBars {
    /// No bars yet.
    pub fn new() -> Self {
        Self {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
            bars: Mutex::new(Default::default()),
        }
    }

    /// Shows `p` on its stage's bar (positions only move forward: parallel runs may report
    /// out of order).
    pub fn update(&self, p: Progress) {
        let Some(slot) = STAGES.iter().position(|s| *s == p.stage) else {
            return;
        };
        let mut bars = self.bars.lock().unwrap_or_else(PoisonError::into_inner);
        let bar = bars[slot].get_or_insert_with(|| {
            let bar = self.multi.add(ProgressBar::new(p.total.max(1)));
            bar.set_style(style(p.stage));
            bar.set_prefix(p.stage.label());
            bar
        });
        if bar.length() != Some(p.total.max(1)) {
            bar.set_length(p.total.max(1));
        }
        if p.done > bar.position() {
            bar.set_position(p.done);
        }
        if p.done >= p.total && !bar.is_finished() {
            bar.finish();
        }
        // The job has moved on: the earlier stages are done.
        for earlier in bars[..slot].iter().flatten() {
            if !earlier.is_finished() {
                earlier.finish();
            }
        }
    }

    /// Stops drawing and removes the bars (the stage line follows).
    pub fn finish(&self) {
        let bars = self.bars.lock().unwrap_or_else(PoisonError::into_inner);
        for bar in bars.iter().flatten() {
            bar.finish();
        }
        let _ = self.multi.clear();
    }
}

fn style(stage: Stage) -> ProgressStyle {
    let unit = match stage {
        Stage::Model | Stage::Identification => "steps",
        Stage::Tuning => "generations",
        Stage::Tests => "runs",
        Stage::Confirmation => "samples",
    };
    ProgressStyle::with_template(&format!(
        "{{prefix:>14}} {{bar:32}} {{pos:>6}}/{{len:<6}} {unit} {{elapsed:>4}} eta {{eta}}"
    ))
    .unwrap_or_else(|_| ProgressStyle::default_bar())
}

/// `single-board: model 0.4 s, identification 0.2 s, GA tuning 1.1 s (8 × 3), tests 0.5 s
/// (9 runs), full model 18.0 s, total 20.3 s`.
pub fn stage_line(scenario: &str, r: &StudyResult) -> String {
    let t = &r.timing;
    let ga = &r.tuning.ga;
    let full = match &r.confirmation {
        Some(_) => format!("{} {:.1} s", Stage::Confirmation.label(), t.confirmation_s),
        None => format!("{} skipped", Stage::Confirmation.label()),
    };
    format!(
        "{scenario}: {} {:.1} s, {} {:.1} s, {} {:.1} s ({} generations, {} evaluations), {} {:.1} s ({} runs), {full}, total {:.1} s",
        Stage::Model.label(),
        t.model_s,
        Stage::Identification.label(),
        t.identification_s,
        Stage::Tuning.label(),
        t.tuning_s,
        ga.history.len(),
        ga.evaluations,
        Stage::Tests.label(),
        t.tests_s,
        r.tests.len(),
        t.total_s
    )
}
