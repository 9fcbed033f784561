//! The scenario layer: the versioned TOML schema, its parsing and validation into a plain-data
//! [`Scenario`], its serialisation, and the scenarios shipped with Quell ([`embedded`]). It
//! reads and writes strings only (file access is the CLI's job). It describes with the types of
//! the layers it configures — `quell_fem`'s materials and time functions, `quell_rig`'s device
//! and tuning configs — and builds or runs nothing (the study does).
//!
//! # Schema, version 1
//!
//! Every table rejects keys it does not list here. All quantities are SI; the unit is in the
//! key name. "required" keys have no default. Errors name the origin (file name), the key path
//! (`panels[0].thickness_m`), the value and the source line.
//!
//! ## Top level
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `schema_version` | integer | required | must be 1 ([`SCHEMA_VERSION`]) |
//! | `name` | string | required | non-empty |
//! | `description` | string | none | one line, shown by `quell scenarios` |
//!
//! ## `[analysis]` (optional table)
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `modes` | integer, number of vibration modes | 10 | ≥ 1 |
//! | `load_steps` | integer, load increments of a static solve | 10 | ≥ 1 |
//!
//! ## `[[materials]]`
//! Exactly one elastic form: isotropic (`youngs_modulus_pa`, `poisson_ratio`) or orthotropic
//! (`e1_pa`, `e2_pa`, `nu12`, `g12_pa`, direction 1 along the panel's x axis). Mixing keys of
//! both forms, or giving part of a form, is an error naming the key.
//!
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `name` | string | required | non-empty, unique among materials |
//! | `density_kg_m3` | float, kg/m³ | required | > 0 |
//! | `youngs_modulus_pa` | float, Pa | (isotropic) | > 0 |
//! | `poisson_ratio` | float, - | (isotropic) | in (−1, 0.5) |
//! | `e1_pa`, `e2_pa` | float, Pa | (orthotropic) | > 0 |
//! | `nu12` | float, - | (orthotropic) | 1 − ν12·ν21 > 0, ν21 = ν12·E2/E1 |
//! | `g12_pa` | float, Pa | (orthotropic) | > 0 |
//!
//! ## `[[panels]]` (at least one)
//! A flat rectangle. Panel coordinates (ξ, η) ∈ [0, `length_m`] × [0, `width_m`] map to
//! `origin_m + ξ·x_axis + η·y_axis`; the normal is `x_axis × y_axis`. The axes are not
//! normalised: each must have unit length and they must be orthogonal, within
//! [`AXIS_TOLERANCE`].
//!
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `name` | string | required | non-empty, unique among panels |
//! | `length_m` | float, m (along x) | required | > 0 |
//! | `width_m` | float, m (along y) | required | > 0 |
//! | `thickness_m` | float, m | required | > 0 |
//! | `material` | string | required | a material's name |
//! | `elements` | [integer, integer], along x and along y | required | each in 1..=[`MAX_ELEMENTS_PER_SIDE`] |
//! | `origin_m` | [float; 3], m | `[0, 0, 0]` | finite |
//! | `x_axis` | [float; 3], unit vector | `[1, 0, 0]` | unit length |
//! | `y_axis` | [float; 3], unit vector | `[0, 1, 0]` | unit length, ⟂ `x_axis` |
//!
//! ## `[[supports]]`
//! | key | type | default | rule |
//! |---|---|---|---|
//! | `panel` | string | required | a panel's name |
//! | `edge` | string | required | `x-min` (ξ = 0), `x-max` (ξ = length), `y-min` (η = 0), `y-max` (η = width) |
//! | `kind` | string | required | `clamped` (all displacements and slopes of the edge fixed) |
//!
//! ## `[[probes]]`
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `name` | string | required | non-empty, unique among probes |
//! | `panel` | string | required | a panel's name |
//! | `at_m` | [float; 2], m, panel coordinates (ξ, η) | required | inside the panel within [`POINT_TOLERANCE_M`] |
//!
//! ## `[[loads]]`
//! `kind` decides which keys the load takes; any other key is an error. Forces and
//! accelerations are in global axes. Every load may carry `label` (string, non-empty, unique
//! among all loads; default none) and `time` (a time function, below; default constant 1).
//!
//! | `kind` | keys (all required) | meaning |
//! |---|---|---|
//! | `point-force` | `panel`, `at_m` ([float; 2], m, inside the panel), `force_n` ([float; 3], N) | a force at one point |
//! | `edge-force` | `panel`, `edge`, `force_n` ([float; 3], N) | total force, spread uniformly along the edge |
//! | `edge-moment` | `panel`, `edge`, `moment_n_m` (float, N·m) | total moment, spread uniformly along the edge; its vector is `moment_n_m` times the edge direction (`y_axis` for x-min/x-max, `x_axis` for y-min/y-max), so on the x-max edge of a panel clamped at x-min a positive value bends the free edge towards −normal |
//! | `gravity` | `acceleration_m_s2` ([float; 3], m/s²) | acts on the mass of every panel |
//! | `voltage` | `patch` (a patch's name, not a sensor), `volts` (float, V) | a voltage on the patch's electrodes; `volts` times every value of the time function must lie in the patch's window [`min_voltage_v`, `max_voltage_v`] (the sum of several loads on one patch is not checked) |
//!
//! Mechanical loads become [`Scenario::loads`], voltage loads [`Scenario::voltage_loads`], each
//! in file order.
//!
//! ### `time` of a load (an inline table, optional)
//! A factor f(t) multiplying the load. `kind` decides the keys; any other key is an error.
//!
//! | `kind` | keys | f(t) |
//! |---|---|---|
//! | `constant` (default) | — | 1 |
//! | `step` | `start_s` (float, s, default 0) | 0 for t < `start_s`, else 1 |
//! | `sine` | `frequency_hz` (float, Hz, required, > 0), `phase_deg` (float, deg, default 0), `start_s` (float, s, default 0) | 0 for t < `start_s`, else sin(2π·`frequency_hz`·(t − `start_s`) + `phase_deg`) |
//! | `table` | `t_s` (array of floats, s, required, ≥ 2 items, strictly increasing), `factor` (array of floats, required, as many items as `t_s`) | linear interpolation, constant beyond the ends |
//!
//! e.g. `time = { kind = "sine", frequency_hz = 2.36 }`.
//!
//! ## `[[patches]]`
//! Piezoelectric patches (MFC) bonded to a panel face. `kind` is a catalog part
//! (`M5628-P1`, `M4312-P1`: MFC P1, interdigitated electrodes; catalog data from
//! `quell_fem::piezo::catalog`) or `custom`. The FE piezo layout checks the footprint (off its
//! panel, overlapping patches on one face); here only the centre is checked.
//!
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `name` | string | required | non-empty, unique among patches |
//! | `kind` | string | required | `M5628-P1`, `M4312-P1` or `custom` |
//! | `role` | string | required | `actuator` (driven by the controller), `sensor` (read out, never driven), `exciter` (driven by the exciter signal; `disturbance`, its older name, reads the same) |
//! | `panel` | string | required | a panel's name |
//! | `side` | string | required | `top` (the face the panel normal points to) or `bottom` |
//! | `center_m` | [float; 2], m, panel coordinates (ξ, η) of the active area's centre | required | inside the panel within [`POINT_TOLERANCE_M`] |
//! | `angle_deg` | float, deg, of the long (fibre) axis from the panel's x axis, seen from the top | 0 | finite |
//! | `package_thickness_m` | float, m, whole package (active layer and covers) | the product's | > 0, ≥ `active_thickness_m` or `thickness_m` where given |
//! | `capacitance_f` | float, F | catalog: the catalog's | > 0; required for `custom` |
//! | `min_voltage_v` | float, V | −500 | finite, < `max_voltage_v` |
//! | `max_voltage_v` | float, V | +1500 | finite |
//! | `active_thickness_m` | float, m, active layer | the catalog's | > 0; catalog kinds only |
//! | `d33_m_per_v` | float, m/V | the catalog's | > 0; catalog kinds, or `custom` with interdigitated electrodes (then required) |
//! | `finger_spacing_m` | float, m | the catalog's | > 0; as `d33_m_per_v` |
//! | `length_m` | float, m, active length along the long axis | required | > 0; `custom` only |
//! | `width_m` | float, m, active width | required | > 0; `custom` only |
//! | `material` | string | required | a material's name (its elasticity is the active layer's, direction 1 along the patch's long axis); `custom` only |
//! | `thickness_m` | float, m, active layer (and electrode gap of through-thickness electrodes) | required | > 0; `custom` only |
//! | `electrode` | string | required | `interdigitated` (d₃₃ mode) or `through-thickness` (d₃₁ mode); `custom` only |
//! | `d31_m_per_v` | float, m/V | required | > 0; `custom` with through-thickness electrodes only |
//!
//! The d-constants are magnitudes in the convention that a positive voltage makes the patch
//! expand along its long axis. A key of another kind or electrode is an error naming the key.
//!
//! ## `[[joints]]`
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `name` | string | required | non-empty, unique among joints |
//! | `kind` | string | required | `hinge` (same position, relative rotation about `axis` only), `rigid` (same position and orientation), `spherical` (the point fixed in space, free to rotate) |
//! | `panels` | array of strings | required | panel names: two different ones for `hinge` and `rigid`, one for `spherical` (to the ground) |
//! | `at_m` | array of [float; 2], m | required | the joint point in each panel's own coordinates, one per panel, inside it within [`POINT_TOLERANCE_M`]; the two points coincide in space within [`JOINT_TOLERANCE_M`] |
//! | `mass_kg` | float, kg, lumped mass at the joint | 0 | ≥ 0 |
//! | `stiffness_n_m_per_rad` | float, N·m/rad, rotational spring about the axis | 0 | ≥ 0; `hinge` only |
//! | `damping_n_m_s_per_rad` | float, N·m·s/rad, rotational damper about the axis | 0 | ≥ 0; `hinge` only |
//! | `axis` | [float; 3], unit vector in space | the first panel's `y_axis` | unit length within [`AXIS_TOLERANCE`]; `hinge` only |
//!
//! ## `[damping]` (optional table; absent: no damping)
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `kind` | string | required | `rayleigh` (C = αM + βK), `modal` (a ratio per mode) or `none` (then no other key) |
//! | `zeta` | float, - | (ratio form; modal: every mode) | in (0, 1); rayleigh: with `frequency_hz` |
//! | `zeta_per_mode` | list of floats, - | (modal) | each in (0, 1), at least one; mode i takes entry i, the modes beyond the list its last |
//! | `frequency_hz` | float, Hz | (ratio form) | > 0, with `zeta` |
//! | `split` | string | `mass-and-stiffness` | ratio form only: `mass-and-stiffness` (α = ζω, β = ζ/ω, ω = 2π·`frequency_hz`) or `stiffness` (α = 0, β = 2ζ/ω) |
//! | `alpha_per_s` | float, 1/s | (coefficient form) | ≥ 0, with `beta_s` |
//! | `beta_s` | float, s | (coefficient form) | ≥ 0, with `alpha_per_s` |
//!
//! `rayleigh` takes exactly one form, the ratio (`zeta`, `frequency_hz`) or the coefficients
//! (`alpha_per_s`, `beta_s`); both or neither is an error. `modal` takes exactly one of `zeta`
//! and `zeta_per_mode`; it is applied by the study (`quell run`, `quell demo`) to the rig's
//! modes (the full model's modal damping force and the reduced model), and `quell simulate`
//! refuses it (exit 2).
//!
//! ## `[simulation]` (optional table; absent: [`Scenario::simulation`] is `None`)
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `duration_s` | float, s | required | > 0 |
//! | `dt_s` | float, s, output step | 0.001 (the DAQ rate) | > 0, ≤ `duration_s` |
//! | `rho_inf` | float, spectral radius of generalized-α at infinite frequency | 0.9 | in [0, 1] |
//! | `substeps` | integer, integrator steps per output step | 1 | ≥ 1 |
//! | `initial` | string | `rest` | `rest` (undeformed, at rest), `release` (at rest in the static equilibrium under the mechanical loads, which are removed at t = 0: a free decay), `mode` (undeformed, with a mode's velocity field) |
//! | `mode` | integer, mode number, 1 = lowest | 1 | `initial = "mode"` only; ≥ 1, ≤ `analysis.modes` |
//! | `mode_velocity_m_s` | float, m/s, peak velocity of the scaled mode shape | required with `initial = "mode"` | `initial = "mode"` only; > 0 |
//!
//! ## The study tables (all optional; absent, they reproduce the paper's protocol)
//! Read by `quell run` / `quell demo` (`quell_study::job`). "f₁" is the first natural frequency of
//! the rig's model (the model linearised about the amplifier bias), ζ₁ its damping ratio and
//! T_s = ln(1/0.03)/(ζ₁·2πf₁) the uncontrolled 3 %-settling estimate (60 cycles of f₁ when
//! ζ₁ = 0). Defaults marked "model" are resolved from the built model. Names the study tables
//! give to the model's probes and patches are checked when a study runs (`quell run`), not
//! when the file is read, so `quell static`, `modal` and `simulate` take any model whatever
//! its probes are called.
//!
//! ### `[rig]`
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `laser_probe` | string | `tip` | a probe's name (checked by the study) |
//! | `feedback` | string | `laser` | `laser` (the laser displacement in mm) or `mfc` (a calibrated MFC sensor) |
//! | `feedback_sensor` | string | the first sensor patch | `feedback = "mfc"` only; a sensor patch's name (checked by the study; MFC feedback needs a sensor patch) |
//! | `gravity_m_s2` | [float; 3], m/s², global axes | none (no gravity on the rig) | finite; acts on every panel's mass in the rig's model: the biased equilibrium, the reduced model's linearisation and the full model (a hanging or horizontal test) |
//! | `actuator_polarity` | array of ±1, one per actuator patch | model: the sign of each actuator's first-mode coupling to the laser | each 1 or −1; one per actuator patch (checked by the study) |
//!
//! `[rig.laser]` (ZLDS103-250): `range_start_m` (0.065), `range_m` (0.250, > 0), `standoff_m`
//! (0.190, inside the range), `output_low_v` (0), `output_high_v` (10, above the low end),
//! `noise_rms_m` (25e-6, ≥ 0), `noise_seed` (1).
//!
//! `[rig.mfc_sensor]` (1 MΩ + 1 MΩ divider): `capacitance_f` (model: the feedback or first
//! sensor patch's), `series_resistance_ohm` (1e6, > 0), `measuring_resistance_ohm` (1e6, > 0).
//!
//! `[rig.daq]` (NI USB-6002): `sample_rate_hz` (1000, > 0), `resolution_bits` (16, 1..=32),
//! `input_range_v` (10, > 0), `output_range_v` (10, > 0), `delay_samples` (1).
//!
//! `[rig.amplifier]` (each actuator's AMD2012 channel) and `[rig.exciter.amplifier]`:
//! `gain_v_per_v` (200, ≠ 0), `bias_v` (500, inside the window), `min_output_v` (−500),
//! `max_output_v` (1500, above the minimum), `power_limit_w` (4, > 0), `load_capacitance_f`
//! (model: the driven patch's capacitance, > 0).
//!
//! `[rig.exciter]`: `drive_v` (5, the DAQ amplitude of the excitation), `frequency_hz` (model:
//! f₁; > 0, below the Nyquist frequency).
//!
//! ### `[plant]`
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `modes` | integer | 10 | ≥ 1; modes kept in the reduced model |
//! | `static_correction` | bool | false | residual flexibility of the dropped modes |
//! | `substep_s` | float, s | one step per DAQ sample | > 0 and divides 1/`rig.daq.sample_rate_hz` |
//! | `rho_inf` | float | 0.6 | in [0, 1]; generalized-α of the full model on the rig (see `PlantSettings::rho_inf`) |
//!
//! ### `[[controllers]]` (laws run in every test besides `none`, `initial_pid`, `tuned_pid`)
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `name` | string | required | non-empty, unique, not `none`, `initial_pid` or `tuned_pid` |
//! | `kind` | string | required | `pid`, `velocity-feedback` or `ppf`; only its keys below |
//! | `kp`, `ki`, `kd` | float, V/mm, V/(mm·s), V·s/mm | required | `pid`; ≥ 0 |
//! | `filter_n_rad_s` | float, rad/s | the initial PID's N | `pid`; > 0 |
//! | `gain` | float, V·s/mm (`velocity-feedback`) or V/mm (`ppf`) | required | finite |
//! | `cutoff_rad_s` | float, rad/s | 10·2πf₁ | `velocity-feedback`; > 0 |
//! | `frequency_rad_s` | float, rad/s | 2πf₁ | `ppf`; > 0 |
//! | `damping_ratio` | float | 0.3 | `ppf`; > 0 |
//!
//! ### `[tuning]`
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `population` | integer | 24 | ≥ 2 |
//! | `generations` | integer | 30 | ≥ 1 (including the initial one) |
//! | `seed` | integer | 1 | the GA's random streams |
//! | `objective` | string | `itae` | `itae` (∫ t·\|y\| dt of the laser displacement over the decay, whatever the feedback) or `settling-time` (of the laser displacement) |
//! | `free_weight`, `sine_weight`, `noise_weight` | float | 1, 1, 1 | ≥ 0, not all 0; the GA scores w_free·F/F₀ + w_sine·S/S₀ + w_noise·N/N₀ (free-decay score, sine and noise residuals, each over its uncontrolled value; 0 leaves a test out) plus the penalties (`quell_rig::tuning::PidObjective`) |
//! | `spillover_weight` | float | 1 | ≥ 0; adds w·Σᵢ max(lᵢ, 0), lᵢ the relative loss of closed-loop mode i's damping ratio (charged below `[tuning.loop] damping_loss_tolerance` too) |
//! | `test_window_s` | float, s | the GA's decay (`decay_s`) | > 0; the GA's sine and noise copies: the protocol's test without control up to its last `test_window_s`, then each candidate, residual over the window's second half |
//! | `saturation_penalty` | float, objective units per clamped sample | 0.01 | ≥ 0 |
//! | `scale` | string | `log` | gene encoding: `log` (needs min > 0) or `linear` |
//! | `elite` | integer | 2 | < `population` |
//! | `crossover_probability`, `mutation_probability` | float | 0.9, 1/3 | in [0, 1] |
//! | `crossover_eta`, `mutation_eta` | float | 15, 20 | ≥ 0 |
//! | `phase_margin_deg` | float, deg | 60 | in (0, 90); the initial PID's design margin |
//! | `filter_ratio`, `integral_ratio` | float | 10, 10 | > 0; the initial PID's N/ω_c and ω_c/ω_i |
//! | `excite_cycles` | integer | 5 | ≥ 1; excitation of the free test the GA scores |
//! | `decay_s` | float, s | T_s/2 | > 0; the decay the GA scores |
//! | `confirm` | bool | true | confirm the tuned PID on the full nonlinear model |
//! | `confirm_excite_cycles` | integer | `excite_cycles` | ≥ 1 |
//! | `confirm_decay_s` | float, s | 1.5 × the tuned PID's settling time on the reduced model + 1 s | > 0 |
//!
//! `[tuning.bounds]`: `kp`, `ki`, `kd`, each [min, max] (default [0.001, 10], the paper's),
//! finite, min < max (min > 0 with the log scale).
//!
//! `[tuning.loop]`: the closed-loop limits the GA holds every candidate to (its sampled loop on
//! the reduced plant with the DAQ delay and hold, `quell_rig::tuning::LoopLimits`); the study's
//! check "tuned PID closed loop" uses the same margins.
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `min_gain_margin_db` | float, dB | 6 | ≥ 0 |
//! | `min_phase_margin_deg` | float, deg | 30 | ≥ 0 |
//! | `damping_loss_tolerance` | float, - | 0.05 | in [0, 1]: the largest loss of any mode's damping ratio relative to open loop that the check accepts and the GA treats as a hard limit (every smaller loss still costs its size; 1: spillover is not penalised) |
//! | `penalty` | float, objective units per unit of violation | 1000 | ≥ 0 (0: no guard) |
//!
//! `[tuning.robust]`: the GA scores every candidate on the nominal plant and `samples` sampled
//! plants (`quell_scenario::RobustSettings`: each sample's factors 1 + s·(2u − 1), u uniform
//! from the ChaCha8 stream of `seed` and the sample's index; its reduced model is built before
//! the GA).
//! | key | type, unit | default | rule |
//! |---|---|---|---|
//! | `samples` | integer | 0 (off) | sampled plants besides the nominal one |
//! | `thickness`, `modulus`, `hinge_stiffness`, `damping` | float, relative | 0.05, 0.05, 0.2, 0.3 | in [0, 1); every panel's thickness, every material's moduli, every hinge's spring, the structural damping (ζ, Rayleigh coefficients or modal ratios) |
//! | `delay_samples` | integer, samples | 1 | extra DAQ delay drawn uniformly from 0..=`delay_samples` |
//! | `seed` | integer | 1 | the draws |
//! | `aggregate` | string | `mean` | `mean` or `worst`: how the plants' scores combine |
//!
//! ### `[[tests]]` (absent: one of each kind with its defaults)
//! | `kind` | keys (all optional) | meaning |
//! |---|---|---|
//! | `free` | `excite_cycles` (5, ≥ 1), `record_s` (release + 1.5·T_s; must exceed the release excite_cycles/f_exc) | excite at the exciter frequency with its drive, release, record the decay |
//! | `sine` | `duration_s` (1.2·T_s + 10 s), `drive_v` (the exciter drive), `frequency_hz` (the exciter frequency, below Nyquist) | a continuous sine disturbance |
//! | `noise` | `duration_s` (1.2·T_s + 10 s), `rms_v` (1.5, > 0), `band_hz` ([0.1, 20], 0 ≤ low < high ≤ Nyquist), `seed` (1) | continuous band-limited Gaussian noise |
//!
//! Every float anywhere must be finite (TOML's `nan` and `inf` are rejected).

pub mod embedded;
mod error;
mod model;
mod overrides;
mod parse;
mod raw;
mod source;
mod validate;

pub use error::{Problem, ScenarioError};
pub use model::{
    AmplifierSettings, ControlLaw, ControllerSetting, FeedbackSetting, PlantSettings, RigSettings,
    RobustSettings, Study, TestSetting, TuningSettings,
};
pub use model::{
    Analysis, CatalogOverrides, CustomPatch, Damping, Edge, Elasticity, InitialCondition, Joint, JointKind,
    JointPoint, Load, LoadKind, Material, Panel, Patch, PatchElectrode, PatchKind, Probe, RayleighSplit,
    Role, Scenario, Side, Simulation, Support, SupportKind, TimeFunction, VoltageLoad,
};
pub use overrides::value_from_text;
/// A TOML value, as set at a key path by [`Scenario::with_values`].
pub use toml::Value;

/// The schema version this reader understands and writes.
pub const SCHEMA_VERSION: i64 = 1;
/// Largest number of elements along one side of a panel.
pub const MAX_ELEMENTS_PER_SIDE: usize = 200;
/// Tolerance on the unit length and orthogonality of panel axes \[-\].
pub const AXIS_TOLERANCE: f64 = 1e-9;
/// How far outside its panel a probe, load, patch-centre or joint point may lie \[m\] (rounding
/// of written coordinates such as 0.66).
pub const POINT_TOLERANCE_M: f64 = 1e-9;
/// How far apart in space the two points of a hinge or rigid joint may lie \[m\] (rounding of
/// written panel origins, axes and coordinates).
pub const JOINT_TOLERANCE_M: f64 = 1e-6;

impl Scenario {
    /// Parses and validates a scenario; `origin` (usually the file name) prefixes every error.
    ///
    /// # Example
    /// The smallest scenario is one material and one panel; every other table takes its
    /// defaults. A broken rule names the origin, the key path and the source line:
    /// ```
    /// use quell_scenario::Scenario;
    ///
    /// let text = r#"
    /// schema_version = 1
    /// name = "plate"
    ///
    /// [[materials]]
    /// name = "steel"
    /// youngs_modulus_pa = 210e9
    /// poisson_ratio = 0.3
    /// density_kg_m3 = 7850.0
    ///
    /// [[panels]]
    /// name = "board"
    /// length_m = 1.0
    /// width_m = 0.5
    /// thickness_m = 0.01
    /// material = "steel"
    /// elements = [4, 2]
    /// "#;
    /// let scenario = Scenario::from_toml_str(text, "plate.toml")?;
    /// assert_eq!(scenario.panels[0].elements, [4, 2]);
    /// assert_eq!(scenario.analysis.modes, 10);
    ///
    /// let bad = text.replace("thickness_m = 0.01", "thickness_m = -0.01");
    /// let message = Scenario::from_toml_str(&bad, "plate.toml").unwrap_err().to_string();
    /// assert!(message.starts_with("plate.toml: panels[0].thickness_m = -0.01"), "{message}");
    /// assert!(message.ends_with("(line 15)"), "{message}");
    /// # Ok::<(), quell_scenario::ScenarioError>(())
    /// ```
    pub fn from_toml_str(source: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let parsed = parse::parse(source, origin)?;
        validate::scenario(parsed.raw, origin, &parsed.map)
    }

    /// The scenario as TOML with every default written out; [`Scenario::from_toml_str`] reads
    /// it back to an equal value (comments of the original are not kept).
    pub fn to_toml_string(&self) -> String {
        let raw = raw::RawScenario::from(self);
        // The raw structs hold only strings, numbers, arrays and tables in an order TOML can
        // express (plain keys before tables), so serialisation cannot fail.
        toml::to_string(&raw).expect("a scenario always serialises to TOML")
    }
}
