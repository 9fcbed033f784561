//! The main job, the paper's whole study (sections 3.1–3.4) as one function,
//! [`run_study`], following the data flow of the architecture:
//!
//! scenario → model → modes (+ the first mode's strain-energy map) → the rig's model (the
//! structure at the amplifier bias) and its reduced form on the rig → the MFC sensor's
//! calibration → a simulated free decay through the rig's sensor, identified (ζ, f, H(s)) →
//! the initial PID on H(s) → the GA on the reduced model → the free / sine / noise tests with
//! no control, the initial PID, the tuned PID and the scenario's extra laws (reduced model) →
//! the tuned PID confirmed on the full nonlinear model in a free test → metrics, reductions,
//! spectra and the study's checks.
//!
//! Plain data out ([`StudyResult`]); progress as events ([`Progress`]); nothing printed or
//! written here.

mod checks;
mod confirm;
mod error;
mod live;
mod plants;
mod progress;
mod references;
mod result;
mod robust;
mod runs;
mod settings;
mod shapes;

pub use checks::{MODEL_AGREEMENT_TARGET_PERCENT, SETTLING_RATIO_TARGET, SINE_REDUCTION_TARGET_PERCENT};
pub use error::{JobError, error_message};
pub use live::{StudyRig, study_rig};
pub use plants::{DAMPED_MODES, MAX_DAMPING_RATE_PER_STEP};
pub use progress::{Progress, ProgressFn, Stage};
pub use result::{
    Authority, Check, Confirmation, ControllerId, ControllerLoop, Controllers, ModeShape, NamedController,
    PanelGrid, PatchOutline, RigModelSummary, Run, StudyResult, TestSummary, Timing, TuningSummary,
};
pub use robust::{SampleDraw, draw, perturbed};
pub use settings::JobConfig;

use std::time::Instant;

use quell_control::controller::PidConfig;
use quell_fem::piezo::Role;

use crate::analysis::{ModeSummary, solve_modes};
use crate::fe_plant::reduced_plant;
use crate::placement::density_map;
use crate::reduced::ReducedModel;
use plants::RigModel;
use quell_rig::plant::{Plant, StateSpacePlant};
use quell_rig::protocol::SETTLING_DEFINITION;
use quell_rig::rig::{
    ControllerSpec, Feedback, ModalCoupling, PidSpec, Rig, analyze_controller, calibrate_sensor, loop_plant,
};
use quell_rig::tuning::{LoopGuard, TuningPlant, initial_pid, tune_pid_ga};
use quell_scenario::Scenario;
use settings::Settings;

/// Mode shapes drawn in the report.
const SHAPES_SHOWN: usize = 4;

/// Runs the study of `scenario` with the caller's overrides (see the module documentation).
pub fn run_study(
    scenario: &Scenario,
    config: &JobConfig,
    progress: ProgressFn<'_>,
) -> Result<StudyResult, JobError> {
    let started = Instant::now();
    let mut timing = Timing::default();
    let step = |stage, done, total| progress(Progress { stage, done, total });
    step(Stage::Model, 0, 3);
    let Setup {
        model,
        mut notes,
        settings,
        mut rig,
    } = setup(scenario, config)?;
    step(Stage::Model, 1, 3);
    let study = &scenario.study;
    let built = &model.built;
    let q_ref = built.model.reference_coordinates();
    let modes = solve_modes(&built.model, &q_ref, scenario.analysis.modes, 0.0)?;
    step(Stage::Model, 3, 3);
    timing.model_s = started.elapsed().as_secs_f64();

    let t = Instant::now();
    let calibration = calibrate(&mut rig, &model.reduced, &study.rig.laser_probe, &settings)?;
    step(Stage::Identification, 1, 3);
    let initial = initial_pid(&rig, &settings.identification, &settings.initial)?;
    step(Stage::Identification, 3, 3);
    timing.identification_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let generations = settings.ga.generations as u64;
    let on_generation = |done: usize, _: usize, _: f64| step(Stage::Tuning, done as u64, generations);
    let (plant_model, _) = model.reduced.plant_model(&study.rig.laser_probe)?;
    let path = loop_plant(rig.config(), &plant_model)?;
    let loop_static_gain_mm_per_v = path.dc_gain().map_or(f64::NAN, |g| g[(0, 0)]);
    let guard = LoopGuard::new(
        path,
        rig.sample_time_s(),
        rig.config().daq.delay_samples,
        settings.loop_limits,
    )?;
    let template = PidConfig {
        rolloff: settings.rolloff.map(|r| r.law()),
        ..initial.config
    };
    let mut plants = vec![TuningPlant {
        rig: rig.clone(),
        guard: Some(guard),
    }];
    plants.extend(robust::sampled_plants(scenario, &rig, settings.loop_limits)?);
    if plants.len() > 1 {
        let r = &study.tuning.robust;
        notes.push(format!(
            "the GA scored every candidate on the nominal plant and {} sampled plants ({:?} of \
             the scores; relative spreads: thickness {}, moduli {}, hinge springs {}, damping {}; \
             up to {} extra samples of DAQ delay; seed {})",
            plants.len() - 1,
            settings.ga.aggregate,
            r.thickness,
            r.modulus,
            r.hinge_stiffness,
            r.damping,
            r.delay_samples,
            r.seed
        ));
    }
    let ga = tune_pid_ga(
        &plants,
        &settings.tuning_tests,
        &template,
        initial.gains,
        &settings.ga,
        &on_generation,
    )?;
    let tuned = ga.pid_config(&template);
    timing.tuning_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let initial_pid = PidSpec {
        gains: initial.gains,
        filter_n_rad_s: initial.filter_n_rad_s,
        rolloff: None,
    };
    let tuned_pid = PidSpec {
        gains: ga.gains,
        rolloff: settings.rolloff,
        ..initial_pid
    };
    let controllers = controller_list(&settings, initial_pid, tuned_pid);
    let closed_loop = closed_loops(&model, rig.config(), &study.rig.laser_probe, &controllers)?;
    let ratings = patch_ratings(scenario);
    let (tests, runs) = runs::run_matrix(&rig, &settings.tests, &controllers, &ratings, progress)?;
    timing.tests_s = t.elapsed().as_secs_f64();

    let t = Instant::now();
    let confirmation = match settings.confirm {
        Some((excite_cycles, decay_s)) => Some(confirm::confirm(
            &rig,
            &model,
            &tuned,
            &confirm::ConfirmSettings {
                excite_cycles,
                decay_s,
                frequency_hz: settings.exciter_frequency_hz,
                settling_estimate_s: settings.settling_estimate_s,
                laser_probe: &study.rig.laser_probe,
                plant: &study.plant,
            },
            progress,
        )?),
        None => None,
    };
    timing.confirmation_s = t.elapsed().as_secs_f64();

    let authority = authority(&model, &settings, &study.rig.laser_probe)?;
    let (checks, check_notes) = checks::checks(
        &tests,
        &ga,
        confirmation.as_ref(),
        &authority,
        &closed_loop,
        &settings.loop_limits,
    );
    notes.extend(check_notes);
    if scenario.damping == quell_scenario::Damping::None {
        notes.push(
            "the scenario has no structural damping: the uncontrolled free decay does not settle".into(),
        );
    }
    timing.total_s = started.elapsed().as_secs_f64();
    Ok(StudyResult {
        scenario: scenario.name.clone(),
        modes_hz: modes.iter().map(|m| m.frequency_hz).collect(),
        rig_model: rig_model_summary(&model, &settings, &study.rig.laser_probe),
        rig: rig.config().clone(),
        identified: initial.identified.clone(),
        calibration,
        controllers: Controllers {
            initial_pid,
            initial_crossover_rad_s: initial.crossover_rad_s,
            initial_phase_margin_deg: initial.phase_margin_deg,
            loop_static_gain_mm_per_v,
            tuned_pid,
            extra: controllers
                .iter()
                .filter_map(|(id, spec)| match id {
                    ControllerId::Extra(name) => Some(NamedController {
                        name: name.clone(),
                        spec: *spec,
                    }),
                    _ => None,
                })
                .collect(),
        },
        tuning: TuningSummary {
            test: settings.tuning_test,
            ga,
        },
        confirmation,
        closed_loop,
        tests,
        checks,
        authority,
        notes,
        settling_definition: SETTLING_DEFINITION.to_owned(),
        timing,
        mode_shapes: shapes::mode_shapes(&model.built.model, &modes, SHAPES_SHOWN),
        strain_energy: strain_energy(&model.built.model, &modes),
        patches: shapes::outlines(&model.built.patches),
        runs,
    })
}

/// The rig's model of a scenario with the study's names checked against it, the resolved
/// settings, and the reduced plant on the rig (laser feedback).
pub(crate) struct Setup {
    pub model: RigModel,
    pub notes: Vec<String>,
    pub settings: Settings,
    pub rig: Rig<StateSpacePlant>,
}

/// Builds the [`Setup`] of `scenario`: one model build (the rig's model: the scenario's
/// structure with the amplifier bias and the rig's gravity as its loads), whose reference
/// modes are also the scenario's (the loads act at factor 0 there).
pub(crate) fn setup(scenario: &Scenario, config: &JobConfig) -> Result<Setup, JobError> {
    let study = &scenario.study;
    let (model, notes) = plants::rig_model(
        scenario,
        study.rig.amplifier.bias_v,
        study.rig.exciter_amplifier.bias_v,
        study.plant.modes,
        study.plant.static_correction,
        study.plant.substep_s.unwrap_or(study.rig.daq.sample_time_s()),
    )?;
    references::check_references(scenario, &model.built)?;
    settings::check_patches(scenario, &model)?;
    let settings = settings::resolve(scenario, config, &model)?;
    let plant = reduced_plant(
        &model.reduced,
        &study.rig.laser_probe,
        settings.rig.daq.sample_time_s(),
        study.plant.substep_s,
    )?;
    let rig = Rig::new(plant, settings.rig.clone())?;
    Ok(Setup {
        model,
        notes,
        settings,
        rig,
    })
}

/// Calibrates the first (or the feedback) sensor against the laser, with the sign and scale of
/// the reduced model's coupling in the calibration mode, and switches the rig to MFC feedback
/// if configured.
fn calibrate(
    rig: &mut Rig<StateSpacePlant>,
    reduced: &ReducedModel,
    laser_probe: &str,
    settings: &Settings,
) -> Result<Option<quell_rig::rig::SensorCalibration>, JobError> {
    if rig.plant().channels().sensors.is_empty() {
        return Ok(None);
    }
    let sensor = settings.mfc_feedback.unwrap_or(0);
    let (plant_model, _) = reduced.plant_model(laser_probe)?;
    let frequency_hz = rig.config().exciter.frequency_hz;
    let coupling = modal_coupling(&plant_model, &reduced.frequencies_hz, sensor, frequency_hz);
    let calibration = calibrate_sensor(rig, sensor, coupling, &Default::default())?;
    if settings.mfc_feedback.is_some() {
        rig.set_feedback(Feedback::Mfc { sensor, calibration })?;
    }
    Ok(Some(calibration))
}

/// Sensor `sensor`'s open-circuit volts per laser metre in the kept mode nearest
/// `frequency_hz` \[Hz\]: the ratio of that mode's columns in the plant's output rows (states
/// [η; η̇], outputs [laser, sensors…], see [`ReducedModel`]).
fn modal_coupling(
    plant_model: &quell_control::lti::StateSpace,
    frequencies_hz: &[f64],
    sensor: usize,
    frequency_hz: f64,
) -> ModalCoupling {
    let distance = |f: f64| (f - frequency_hz).abs();
    let mode = (0..frequencies_hz.len())
        .min_by(|&a, &b| distance(frequencies_hz[a]).total_cmp(&distance(frequencies_hz[b])))
        .unwrap_or(0);
    let c = plant_model.c();
    ModalCoupling {
        sensor_v_per_m: c[(1 + sensor, mode)] / c[(0, mode)],
    }
}

/// No control, the initial PID, the tuned PID (with the scenario's roll-off, if any), then the
/// scenario's laws.
fn controller_list(
    settings: &Settings,
    initial: PidSpec,
    tuned: PidSpec,
) -> Vec<(ControllerId, ControllerSpec)> {
    let mut list = vec![
        (ControllerId::None, ControllerSpec::None),
        (ControllerId::InitialPid, ControllerSpec::Pid(initial)),
        (ControllerId::TunedPid, ControllerSpec::Pid(tuned)),
    ];
    list.extend(settings.extra.iter().map(|(name, law)| {
        (
            ControllerId::Extra(name.clone()),
            settings::extra_spec(law, settings.exciter_frequency_hz, initial.filter_n_rad_s),
        )
    }));
    list
}

/// The rated windows of the scenario's driven patches (the tightest over the actuators).
fn patch_ratings(scenario: &Scenario) -> runs::PatchRatings {
    let window = |role: Role| {
        scenario
            .patches
            .iter()
            .filter(|p| p.role == role)
            .fold((f64::NEG_INFINITY, f64::INFINITY), |(lo, hi), p| {
                (lo.max(p.min_voltage_v), hi.min(p.max_voltage_v))
            })
    };
    runs::PatchRatings {
        actuator_v: window(Role::Actuator),
        exciter_v: window(Role::Exciter),
    }
}

/// The closed loop of every controller (no control left out) on the reduced plant with the
/// rig's delay, hold, gains and feedback chain, over every retained mode.
fn closed_loops(
    model: &RigModel,
    rig: &quell_rig::rig::RigConfig,
    laser_probe: &str,
    controllers: &[(ControllerId, ControllerSpec)],
) -> Result<Vec<ControllerLoop>, JobError> {
    let (plant, _) = model.reduced.plant_model(laser_probe)?;
    let mut loops = Vec::new();
    for (id, spec) in controllers {
        if let Some(summary) = analyze_controller(rig, &plant, spec)? {
            loops.push(ControllerLoop {
                controller: id.clone(),
                summary,
            });
        }
    }
    Ok(loops)
}

fn rig_model_summary(model: &RigModel, settings: &Settings, laser_probe: &str) -> RigModelSummary {
    RigModelSummary {
        linearization: model.linearization.clone(),
        gravity_m_s2: model.gravity_m_s2,
        frequencies_hz: model.reduced.frequencies_hz.clone(),
        damping_ratios: model.reduced.damping_ratios.clone(),
        settling_estimate_s: settings.settling_estimate_s,
        actuators: model.patches(Role::Actuator).map(str::to_owned).collect(),
        exciter: model.patches(Role::Exciter).next().unwrap_or_default().to_owned(),
        sensors: model.patches(Role::Sensor).map(str::to_owned).collect(),
        laser_probe: laser_probe.to_owned(),
    }
}

fn authority(model: &RigModel, settings: &Settings, laser_probe: &str) -> Result<Authority, JobError> {
    let (actuator_gain_m_per_v, exciter_gain_m_per_v) = model.gains_at_first_frequency(laser_probe)?;
    let (lo, hi) = settings.rig.amplifier.deviation_window_v();
    let actuator_amplitude_v = lo.abs().min(hi.abs());
    let e = &settings.rig.exciter;
    let (elo, ehi) = e.amplifier.deviation_window_v();
    let exciter_amplitude_v =
        (e.drive_v.abs() * e.amplifier.gain_v_per_v.abs()).min(elo.abs().max(ehi.abs()));
    let ratio = actuator_gain_m_per_v.iter().sum::<f64>() * actuator_amplitude_v
        / (exciter_gain_m_per_v * exciter_amplitude_v);
    Ok(Authority {
        actuator_gain_m_per_v,
        exciter_gain_m_per_v,
        actuator_amplitude_v,
        exciter_amplitude_v,
        ratio,
    })
}

fn strain_energy(model: &quell_fem::Model, modes: &[ModeSummary]) -> Vec<crate::placement::PanelDensity> {
    modes
        .first()
        .map(|m| density_map(model, &m.strain_energy_density_j_m2))
        .unwrap_or_default()
}
