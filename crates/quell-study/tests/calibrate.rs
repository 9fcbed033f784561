//! Model updating (`quell_study::calibrate`) against references nobody tuned: the
//! sensitivities against central differences of re-solved frequencies; synthetic targets
//! computed from a scenario with known perturbations (recovered from the unperturbed start,
//! and with seeded 0.5 % noise covered by the reported 2σ); the two hand calibrations of the
//! embedded boards (the single board's 1.03010 mm from 2.3605 Hz by secant steps, the double
//! board's 4.525 N·m/rad from 0.584 Hz by trial; scenarios' comments and
//! /work/shared/reference/README.md); mode pairing by MAC with modes listed out of order;
//! problems that cannot be identified; and static-deflection targets (the strip's modulus from
//! its Euler–Bernoulli tip deflection, thickness and modulus from a frequency and a deflection). Coarse meshes where the reference allows (the synthetic
//! tests compare the method with itself on one mesh), the embedded meshes where the number
//! belongs to them.

use quell_scenario::{Scenario, Value, embedded};
use quell_study::analysis::solve_modes;
use quell_study::build::build_model;
use quell_study::calibrate::{CalibrateError, ModelCalibration, Target, calibrate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn board(name: &str) -> Scenario {
    Scenario::from_toml_str(embedded::get(name).unwrap(), name).unwrap()
}

fn with(s: &Scenario, values: &[(&str, Value)]) -> Scenario {
    let pairs: Vec<(String, Value)> = values.iter().map(|(k, v)| (k.to_string(), v.clone())).collect();
    s.with_values(&pairs, "test").unwrap()
}

/// The double board on 4 × 3 elements per panel.
fn coarse_double() -> Scenario {
    let e = Value::Array(vec![Value::Integer(4), Value::Integer(3)]);
    with(
        &board("double-board"),
        &[("panels[0].elements", e.clone()), ("panels[1].elements", e)],
    )
}

/// Natural frequencies [Hz] of `s` by a full modal solution.
fn frequencies(s: &Scenario, count: usize) -> Vec<f64> {
    let model = build_model(s).unwrap().model;
    let modes = solve_modes(&model, &model.reference_coordinates(), count, 0.0).unwrap();
    modes.iter().map(|m| m.frequency_hz).collect()
}

/// A target fitting `parameters` (TOML `[[parameters]]` tables) to `modes` (TOML `[[modes]]`).
fn target(parameters: &str, modes: &[String]) -> Target {
    let text = format!(
        "schema_version = 1\nname = \"test\"\n{parameters}\n{}",
        modes.join("\n")
    );
    Target::from_toml_str(&text, "target.toml").unwrap()
}

fn mode(k: usize, f: f64, extra: &str) -> String {
    format!("[[modes]]\nmode = {k}\nfrequency_hz = {f:?}\n{extra}\n")
}

fn fit(s: &Scenario, t: &Target) -> Result<ModelCalibration, CalibrateError> {
    calibrate(s, t, "test", &mut |_| {})
}

const THREE: &str = r#"
[[parameters]]
key = "panels[*].thickness_m"
min = 0.5e-3
max = 2.5e-3
[[parameters]]
key = "materials[0].youngs_modulus_pa"
min = 30e9
max = 130e9
[[parameters]]
key = "joints[*].stiffness_n_m_per_rad"
min = 0.1
max = 100.0
"#;

/// The perturbed truth of the synthetic tests: thickness −7 %, modulus +4 %, hinges ×2.5.
fn perturbed(s: &Scenario) -> (Scenario, [f64; 3]) {
    let truth = [s.panels[0].thickness_m * 0.93, 64.64e9 * 1.04, 4.525 * 2.5];
    let t = with(
        s,
        &[
            ("panels[0].thickness_m", truth[0].into()),
            ("panels[1].thickness_m", truth[0].into()),
            ("materials[0].youngs_modulus_pa", truth[1].into()),
            ("joints[0].stiffness_n_m_per_rad", truth[2].into()),
            ("joints[1].stiffness_n_m_per_rad", truth[2].into()),
        ],
    );
    (t, truth)
}

#[test]
fn frequency_sensitivities_match_differences_of_resolved_modes() {
    // The reference: central differences of fully re-solved frequencies, step 1e-3 relative
    // (truncation ~1e-6 relative), against the sensitivity formula with its own 1e-4 step.
    let s = coarse_double();
    let f0 = frequencies(&s, 4);
    let cases = [
        ("panels[*].thickness_m", s.panels[0].thickness_m),
        ("materials[0].youngs_modulus_pa", 64.64e9),
        ("joints[*].stiffness_n_m_per_rad", 4.525),
    ];
    for (j, (key, p)) in cases.iter().enumerate() {
        let h = 1e-3 * p;
        let paths = s.expand_key(key, "t").unwrap();
        let at = |v: f64| {
            let values: Vec<(&str, Value)> = paths.iter().map(|q| (q.as_str(), Value::Float(v))).collect();
            frequencies(&with(&s, &values), 4)
        };
        let (up, down) = (at(p + h), at(p - h));
        let reference: Vec<f64> = up.iter().zip(&down).map(|(a, b)| (a - b) / (2.0 * h)).collect();
        let setup = quell_study::calibrate::Setup {
            base: &s,
            parameters: vec![quell_study::calibrate::Resolved {
                key: key.to_string(),
                paths: paths.clone(),
            }],
            probes: vec![],
            count: 4,
            origin: "t",
        };
        let mut counts = Default::default();
        let modes = quell_study::calibrate::model::modes_at(&setup, &[*p], &[1e-4 * p], &mut counts).unwrap();
        for k in 0..4 {
            assert!((modes.frequency_hz[k] - f0[k]).abs() <= 1e-12 * f0[k]);
            let got = modes.dfrequency[(k, 0)];
            let scale = reference.iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert!(
                (got - reference[k]).abs() <= 1e-5 * scale,
                "{key} mode {}: {got} vs {} (parameter {j})",
                k + 1,
                reference[k]
            );
        }
        assert_eq!(
            counts.eigen_solutions, 1,
            "one eigen-solution, not one per parameter"
        );
    }
}

#[test]
fn synthetic_perturbations_are_recovered_within_a_tenth_of_a_percent() {
    let s = coarse_double();
    let (truth_scenario, truth) = perturbed(&s);
    let f = frequencies(&truth_scenario, 5);
    let modes: Vec<String> = f.iter().enumerate().map(|(k, f)| mode(k + 1, *f, "")).collect();
    let result = fit(&s, &target(THREE, &modes)).unwrap();
    assert!(result.converged);
    for (p, want) in result.parameters.iter().zip(truth) {
        assert!(
            (p.value - want).abs() <= 1e-3 * want,
            "{}: {} vs {want}",
            p.key,
            p.value
        );
    }
    assert_eq!(
        result.scenario.panels[1].thickness_m, result.parameters[0].value,
        "[*] ties both panels"
    );
}

#[test]
fn noisy_targets_are_covered_by_the_reported_two_sigma() {
    // 40 seeded trials, 0.5 % Gaussian noise on five frequencies with std_hz = 0.5 % as a lab
    // would state it; each fitted value checked against its own reported 2σ. For a linear
    // Gaussian model 95.4 % of the checks fall inside; at least 90 % must.
    let s = coarse_double();
    let (truth_scenario, truth) = perturbed(&s);
    let f = frequencies(&truth_scenario, 5);
    let mut inside = 0;
    let mut checks = 0;
    let mut evaluations = 0;
    for seed in 0..40 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let modes: Vec<String> = f
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let z: f64 = StandardNormal.sample(&mut rng);
                let measured = f * (1.0 + 0.005 * z);
                mode(k + 1, measured, &format!("std_hz = {:?}", 0.005 * measured))
            })
            .collect();
        let result = fit(&s, &target(THREE, &modes)).unwrap();
        evaluations += result.evaluations;
        for (p, want) in result.parameters.iter().zip(truth) {
            let sigma = p.std_error.expect("standard deviations given");
            checks += 1;
            if (p.value - want).abs() <= 2.0 * sigma {
                inside += 1;
            }
        }
    }
    let share = inside as f64 / checks as f64;
    eprintln!("inside 2σ: {inside} of {checks}; {evaluations} evaluations in 40 fits");
    assert!(share >= 0.90, "{inside} of {checks} inside 2σ");
}

#[test]
fn single_board_thickness_from_its_first_frequency_is_the_embedded_one() {
    // The embedded 1.03010 mm was found by secant steps on this mesh to f1 = 2.3605 Hz.
    let s = board("single-board");
    let t = target(
        "[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\nstart = 1.08e-3\n",
        &[mode(1, 2.3605, "")],
    );
    let result = fit(&s, &t).unwrap();
    let h = result.parameters[0].value;
    assert!((h - 1.03010e-3).abs() <= 1e-4 * 1.03010e-3, "{h}");
    eprintln!("single board: h = {h:e} m in {} evaluations", result.evaluations);
}

#[test]
fn double_board_hinge_stiffness_from_its_first_frequency_is_the_embedded_one() {
    // The embedded 4.525 N·m/rad was found by trial to f1 = 0.584 Hz (the paper's measurement).
    let s = board("double-board");
    let t = target(
        "[[parameters]]\nkey = \"joints[*].stiffness_n_m_per_rad\"\nmin = 0.01\nmax = 100.0\nstart = 1.0\n",
        &[mode(1, 0.584, "")],
    );
    let result = fit(&s, &t).unwrap();
    let k = result.parameters[0].value;
    assert!((k - 4.525).abs() <= 0.01 * 4.525, "{k}");
    eprintln!(
        "double board: k = {k} N·m/rad in {} evaluations",
        result.evaluations
    );
}

/// The transverse shape of each mode at the named probes of `s`.
fn probe_shapes(s: &Scenario, count: usize) -> Vec<Vec<f64>> {
    let model = build_model(s).unwrap().model;
    let q0 = model.reference_coordinates();
    let modes = solve_modes(&model, &q0, count, 0.0).unwrap();
    modes
        .iter()
        .map(|m| {
            let q: Vec<f64> = q0.iter().zip(&m.shape).map(|(a, b)| a + b).collect();
            (0..model.probes().len())
                .map(|i| model.probe_displacement(&q, i)[2])
                .collect()
        })
        .collect()
}

#[test]
fn modes_listed_out_of_order_are_paired_by_their_shapes() {
    // The single board (coarse) with probes along the free edge and the middle: mode 2
    // (torsion) and mode 3 (second bending) have clearly different shapes there.
    let mut text = embedded::get("single-board")
        .unwrap()
        .replace("elements = [8, 6]", "elements = [4, 3]");
    for (name, at) in [
        ("mid-corner", "[0.33, 0.0]"),
        ("mid", "[0.33, 0.24]"),
        ("tip-other", "[0.66, 0.48]"),
    ] {
        text.push_str(&format!(
            "\n[[probes]]\nname = \"{name}\"\npanel = \"board\"\nat_m = {at}\n"
        ));
    }
    let s = Scenario::from_toml_str(&text, "probes").unwrap();
    let truth = with(&s, &[("panels[0].thickness_m", (1.1e-3).into())]);
    let f = frequencies(&truth, 3);
    let shapes = probe_shapes(&truth, 3);
    let names: Vec<&str> = truth.probes.iter().map(|p| p.name.as_str()).collect();
    let shape = |k: usize| {
        let cells: Vec<String> = names
            .iter()
            .zip(&shapes[k])
            .map(|(n, x)| format!("\"{n}\" = {x:?}"))
            .collect();
        format!("shape = {{ {} }}", cells.join(", "))
    };
    // Listed as 1, 3, 2: with shapes and no mode numbers.
    let entry = |k: usize| format!("[[modes]]\nfrequency_hz = {:?}\n{}\n", f[k], shape(k));
    let t = target(
        "[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\n",
        &[entry(0), entry(2), entry(1)],
    );
    let result = fit(&s, &t).unwrap();
    let paired: Vec<usize> = result.modes.iter().map(|m| m.model_mode).collect();
    assert_eq!(paired, [1, 3, 2]);
    assert!(
        result.modes.iter().all(|m| m.mac.unwrap() > 0.99),
        "{:?}",
        result.modes
    );
    assert!((result.parameters[0].value - 1.1e-3).abs() <= 1e-6 * 1.1e-3);
    // Without shapes the same list is taken in its order, and no thickness fits it.
    let plain = |k: usize| format!("[[modes]]\nfrequency_hz = {:?}\n", f[k]);
    let t = target(
        "[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\n",
        &[plain(0), plain(2), plain(1)],
    );
    assert!(fit(&s, &t).unwrap().cost > 1e-3);
}

fn unidentifiable(result: Result<ModelCalibration, CalibrateError>) -> (String, Vec<String>) {
    match result {
        Err(CalibrateError::Unidentifiable { reason, parameters }) => (reason, parameters),
        Err(e) => panic!("another error: {e}"),
        Ok(c) => panic!("fitted: {:?}", c.parameters),
    }
}

#[test]
fn problems_that_cannot_be_identified_are_refused_naming_the_parameters() {
    let s = coarse_double();
    let thicknesses = "[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\n\
                       [[parameters]]\nkey = \"panels[1].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\n";
    let (reason, names) = unidentifiable(fit(&s, &target(thicknesses, &[mode(1, 0.6, "")])));
    assert_eq!(
        names,
        ["panels[0].thickness_m", "panels[1].thickness_m"],
        "{reason}"
    );
    assert!(
        reason.contains("2 parameters but only 1 target values"),
        "{reason}"
    );

    let idle = "[[parameters]]\nkey = \"panels[*].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\n\
                [[parameters]]\nkey = \"joints[0].damping_n_m_s_per_rad\"\nmin = 0.0\nmax = 1.0\nstart = 0.1\n";
    let modes = [mode(1, 0.6, ""), mode(2, 4.0, "")];
    let (reason, names) = unidentifiable(fit(&s, &target(idle, &modes)));
    assert_eq!(names, ["joints[0].damping_n_m_s_per_rad"]);
    assert!(reason.contains("no effect"), "{reason}");

    // Density and modulus act on the frequencies only through E/ρ: one combination.
    let ratio = "[[parameters]]\nkey = \"materials[0].youngs_modulus_pa\"\nmin = 30e9\nmax = 130e9\n\
                 [[parameters]]\nkey = \"materials[0].density_kg_m3\"\nmin = 1000.0\nmax = 3000.0\n";
    // On the bare single board (no patches, whose catalog stiffness and mass do not scale).
    let single = embedded::get("single-board")
        .unwrap()
        .replace("elements = [8, 6]", "elements = [4, 3]");
    let bare = Scenario::from_toml_str(&strip_patches(&single), "bare").unwrap();
    let (reason, names) = unidentifiable(fit(
        &bare,
        &target(ratio, &[mode(1, 0.5, ""), mode(2, 3.0, ""), mode(3, 4.0, "")]),
    ));
    assert_eq!(
        names,
        ["materials[0].youngs_modulus_pa", "materials[0].density_kg_m3"],
        "{reason}"
    );
}

/// The scenario text without its `[[patches]]` tables (their catalog stiffness and mass do
/// not scale with the panel's material).
fn strip_patches(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skipping = line.trim() == "[[patches]]";
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// A `[[static]]` entry: the probe's deflection under one tip edge force on the strip.
fn tip_static(force_n: f64, deflection_m: f64) -> String {
    format!(
        "[[static]]\nprobe = \"tip\"\nload_steps = 1\ndeflection_m = {deflection_m:e}\n\
         loads = [{{ kind = \"edge-force\", panel = \"strip\", edge = \"x-max\", force_n = [0.0, 0.0, {force_n:e}] }}]\n"
    )
}

/// The strip's tip deflection [m] under a tip edge force `force_n` [N] (global z), solved
/// as the study solves statics, with the strip's own loads replaced.
fn strip_tip(s: &Scenario, force_n: f64) -> f64 {
    let edge = format!(
        "loads = [{{ kind = \"edge-force\", panel = \"strip\", edge = \"x-max\", force_n = [0.0, 0.0, {force_n:e}] }}]"
    );
    let loads = toml::from_str::<toml::Table>(&edge).unwrap()["loads"].clone();
    let loaded = with(s, &[("loads", loads)]);
    let model = build_model(&loaded).unwrap().model;
    let q = quell_study::analysis::solve_statics(&model, 1).unwrap().q;
    model.probe_displacement(&q, 0)[2]
}

/// Reference: Euler–Bernoulli, tip deflection P L³/(3 E I) of a cantilever, I = b h³/12
/// (the embedded `strip`: 1 m × 50 mm × 5 mm, ν = 0, clamped at x-min). The deflection of a
/// beam of E = 70 GPa under 0.1 N (δ/L ≈ 1e-3, linear) is the target; the fit starts from
/// 50 GPa and must find 70 GPa within the FE's agreement with beam theory, which the FE tests
/// hold to 0.5 % (crates/quell-fem/tests/strip.rs); and the fitted model must reproduce the
/// target deflection to 1e-6 (converged).
#[test]
fn a_static_tip_deflection_recovers_the_beam_modulus() {
    let strip = board("strip");
    let (p, l, b, h, e) = (0.1, 1.0, 0.05, 0.005, 70e9);
    let i = b * h * h * h / 12.0;
    let deflection = -p * l * l * l / (3.0 * e * i);
    let parameters =
        "[[parameters]]\nkey = \"materials[0].youngs_modulus_pa\"\nmin = 30e9\nmax = 130e9\nstart = 50e9\n";
    let t = target(parameters, &[tip_static(-p, deflection)]);
    let fit = fit(&strip, &t).unwrap();
    let fitted = fit.parameters[0].value;
    println!(
        "E fitted {fitted:.6e} Pa (beam theory {e:e}); tip {:.6e} m vs {deflection:.6e} m; {} steps, {} evaluations, {:?}",
        fit.statics[0].model_m, fit.iterations, fit.evaluations, fit.counts
    );
    assert!(fit.converged);
    assert_eq!(fit.counts.eigen_solutions, 0, "a static target needs no modes");
    assert!((fitted / e - 1.0).abs() < 0.005, "E = {fitted}");
    assert!(
        (fit.statics[0].model_m / deflection - 1.0).abs() < 1e-6,
        "{:?}",
        fit.statics[0]
    );
    assert!(fit.statics[0].residual.abs() < 1e-6);
}

/// Reference: the synthetic truth. Frequency and static deflection act differently on
/// thickness and modulus (f ∝ h √E, w ∝ 1/(E h³)), so one of each identifies both: targets
/// computed from the coarse strip with thickness −7 % and modulus +4 % (first frequency by a
/// full modal solution, tip deflection by a full static solution) are recovered within 0.1 %
/// from the unperturbed start; with the frequency alone the pair is refused.
#[test]
fn thickness_and_modulus_are_recovered_from_a_frequency_and_a_static_deflection() {
    let strip = with(
        &board("strip"),
        &[(
            "panels[0].elements",
            Value::Array(vec![Value::Integer(8), Value::Integer(1)]),
        )],
    );
    let truth = [0.005 * 0.93, 70e9 * 1.04];
    let perturbed = with(
        &strip,
        &[
            ("panels[0].thickness_m", Value::Float(truth[0])),
            ("materials[0].youngs_modulus_pa", Value::Float(truth[1])),
        ],
    );
    let f1 = frequencies(&perturbed, 1)[0];
    let w = strip_tip(&perturbed, -0.1);
    let parameters = "[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 2e-3\nmax = 8e-3\n\
                      [[parameters]]\nkey = \"materials[0].youngs_modulus_pa\"\nmin = 30e9\nmax = 130e9\n";
    let t = target(parameters, &[mode(1, f1, ""), tip_static(-0.1, w)]);
    let fit = fit(&strip, &t).unwrap();
    for (p, truth) in fit.parameters.iter().zip(truth) {
        println!(
            "{} = {:.9e} (truth {truth:.9e}, relative error {:.2e})",
            p.key,
            p.value,
            p.value / truth - 1.0
        );
        assert!(
            (p.value / truth - 1.0).abs() < 1e-3,
            "{}: {} vs {truth}",
            p.key,
            p.value
        );
    }
    assert!(fit.counts.static_solves >= 5, "{:?}", fit.counts);
    let alone = target(parameters, &[mode(1, f1, "")]);
    let (_, names) = unidentifiable(calibrate(&strip, &alone, "test", &mut |_| {}));
    assert_eq!(names.len(), 2, "{names:?}");
}

/// Invalid `[[static]]` entries are refused naming the entry and key.
#[test]
fn invalid_static_entries_name_the_key() {
    let head = "schema_version = 1\nname = \"t\"\n[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 1e-3\nmax = 9e-3\n";
    let parse = |entry: &str| Target::from_toml_str(&format!("{head}{entry}"), "target.toml");
    let message = parse(&tip_static(-0.1, 0.0)).unwrap_err().to_string();
    assert!(message.contains("static[0].deflection_m = 0"), "{message}");
    let message = parse("[[static]]\nprobe = \"tip\"\ndeflection_m = 1e-3\nloads = []\n")
        .unwrap_err()
        .to_string();
    assert!(message.contains("static[0].loads"), "{message}");
    let strip = board("strip");
    let unknown = parse(&tip_static(-0.1, -1e-3).replace("\"tip\"", "\"root\"")).unwrap();
    let message = fit(&strip, &unknown).unwrap_err().to_string();
    assert!(message.contains("static[0].probe = \"root\""), "{message}");
    let bad_load = parse(&tip_static(-0.1, -1e-3).replace("force_n", "force")).unwrap();
    let error = fit(&strip, &bad_load).unwrap_err();
    assert!(error.is_input());
    let message = error.to_string();
    println!("{message}");
    assert!(
        message.contains("static[0]") && message.contains("loads[0]"),
        "{message}"
    );
}

/// Under modal damping (`[damping] kind = "modal"`) the damping ratio of mode k is the
/// scenario's ratio itself: reference, the identity. A measured ζ of 0.023 on mode 1 fits
/// `damping.zeta` to 0.023 (with the thickness from the frequency of a −7 % board); with
/// `zeta_per_mode` the entry of each mode is fitted to its own target.
#[test]
fn damping_ratio_targets_fit_the_modal_damping_ratios() {
    let base = with(
        &board("single-board"),
        &[(
            "panels[0].elements",
            Value::Array(vec![Value::Integer(4), Value::Integer(3)]),
        )],
    );
    let modal = |text: &str| {
        let table = toml::from_str::<toml::Table>(text).unwrap();
        with(&base, &[("damping", Value::Table(table))])
    };
    let s = modal("kind = \"modal\"\nzeta = 0.01\n");
    let h = s.panels[0].thickness_m * 0.93;
    let f = frequencies(&with(&s, &[("panels[0].thickness_m", Value::Float(h))]), 2);
    let parameters = "[[parameters]]\nkey = \"panels[0].thickness_m\"\nmin = 0.5e-3\nmax = 2e-3\n\
                      [[parameters]]\nkey = \"damping.zeta\"\nmin = 0.001\nmax = 0.2\n";
    let fitted = fit(&s, &target(parameters, &[mode(1, f[0], "zeta = 0.023")])).unwrap();
    println!(
        "{:?}",
        fitted.parameters.iter().map(|p| p.value).collect::<Vec<_>>()
    );
    assert!((fitted.parameters[0].value / h - 1.0).abs() < 1e-3);
    assert!((fitted.parameters[1].value / 0.023 - 1.0).abs() < 1e-6);
    assert!((fitted.modes[0].model_zeta / 0.023 - 1.0).abs() < 1e-6);

    let s = modal("kind = \"modal\"\nzeta_per_mode = [0.01, 0.01]\n");
    let per_mode = "[[parameters]]\nkey = \"damping.zeta_per_mode[0]\"\nmin = 0.001\nmax = 0.2\n\
                    [[parameters]]\nkey = \"damping.zeta_per_mode[1]\"\nmin = 0.001\nmax = 0.2\n";
    let modes = [mode(1, f[0], "zeta = 0.023"), mode(2, f[1], "zeta = 0.031")];
    let fitted = fit(&s, &target(per_mode, &modes)).unwrap();
    println!(
        "{:?}",
        fitted.parameters.iter().map(|p| p.value).collect::<Vec<_>>()
    );
    assert!((fitted.parameters[0].value / 0.023 - 1.0).abs() < 1e-6);
    assert!((fitted.parameters[1].value / 0.031 - 1.0).abs() < 1e-6);
}
