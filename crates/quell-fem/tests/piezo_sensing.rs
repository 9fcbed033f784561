//! Sensing and reciprocity: the shorted charge of each patch against finite differences of the
//! generalized force per volt, and the open-circuit voltage under an imposed pure bending
//! against the layer integral.

mod piezo_util;

use piezo_util::*;
use quell_fem::Model;
use quell_fem::laminate::Elasticity;
use quell_fem::piezo::{
    Coupling, Electrode, Patch, PatchKind, PatchSpec, PatchType, PiezoMaterial, Role, Side, add_patches,
    sensor_charge, sensor_voltage, sensor_voltage_row,
};
use quell_fem::spec::ModelSpec;

const L: f64 = 0.3;
const W: f64 = 0.2;
const H: f64 = 0.001;

/// A PZT-5A-like film with face electrodes (d₃₁ mode): ν = 0.31, d₃₁ = d₃₂ = −1.7e-10 m/V.
fn pzt_film() -> PatchType {
    PatchType {
        name: "PZT film".into(),
        material: PiezoMaterial {
            mechanical: isotropic("PZT", 62e9, 0.31, 7750.0),
            coupling: Coupling::StrainConstants {
                d1_m_v: -1.7e-10,
                d2_m_v: -1.7e-10,
            },
        },
        electrode: Electrode::ThroughThickness {
            electrode_gap_m: 0.2e-3,
        },
        length_m: 0.03,
        width_m: 0.02,
        active_thickness_m: 0.2e-3,
        cover: None,
        capacitance_f: 40e-9,
        voltage_window_v: [-60.0, 200.0],
    }
}

fn spec(
    name: &str,
    kind: PatchKind,
    role: Role,
    side: Side,
    center_m: [f64; 2],
    angle_deg: f64,
) -> PatchSpec {
    PatchSpec {
        name: name.into(),
        kind,
        role,
        panel: 0,
        side,
        center_m,
        angle_deg,
        bond: None,
    }
}

/// A 300 × 200 × 1 mm aluminium plate (ν = 0.3, 6 × 4 elements) with an M5628-P1 on top, a
/// rotated M4312-P1 underneath and a rotated PZT film on top; patch edges fall inside elements.
fn plate(clamped: bool) -> (Model, Vec<Patch>) {
    let mut s: ModelSpec = cantilever(isotropic("aluminium", 70e9, 0.3, 2700.0), panel(L, W, H, [6, 4]));
    if !clamped {
        s.supports.clear();
    }
    let patches = add_patches(
        &mut s,
        &[
            spec(
                "actuator",
                PatchKind::Catalog("M5628-P1".into()),
                Role::Actuator,
                Side::Top,
                [0.07, 0.06],
                0.0,
            ),
            spec(
                "sensor",
                PatchKind::Catalog("M4312-P1".into()),
                Role::Sensor,
                Side::Bottom,
                [0.19, 0.12],
                30.0,
            ),
            spec(
                "exciter",
                PatchKind::Custom(Box::new(pzt_film())),
                Role::Exciter,
                Side::Top,
                [0.22, 0.05],
                -15.0,
            ),
        ],
    )
    .unwrap();
    (Model::build(&s).unwrap(), patches)
}

/// A smooth deformed configuration (1 mm bending, in-plane stretch and twist) so that the
/// nonlinear strain terms take part.
fn deformed(model: &Model) -> Vec<f64> {
    let full = model.full_coordinates(&model.reference_coordinates());
    let mut moved = full.clone();
    for node in 0..full.len() / 12 {
        let (x, y) = (full[12 * node], full[12 * node + 1]);
        let w = 1e-3 * ((x / L).powi(2) + 0.3 * x * y / (L * W));
        let (wx, wy) = (
            1e-3 * (2.0 * x / (L * L) + 0.3 * y / (L * W)),
            1e-3 * 0.3 * x / (L * W),
        );
        moved[12 * node] += 2e-4 * x;
        moved[12 * node + 2] += w;
        moved[12 * node + 3] += 2e-4;
        moved[12 * node + 5] += wx;
        moved[12 * node + 8] += wy;
        moved[12 * node + 11] += 1e-3 * 0.3 / (L * W);
    }
    model.full_indices().iter().map(|&k| moved[k]).collect()
}

/// Reference: central differences of the shorted charge Q(q) = `channel_charge` with step
/// 1e-6 (truncation ~(h/a)² ≈ 1e-9 of the element size a = 50 mm, round-off of the energy
/// difference ~1e-10) equal the force per volt b = −∂f_int/∂V (reciprocity, erratum 4), for
/// every coordinate and every patch, within 1e-8 of max |b|.
#[test]
fn sensor_charge_derivative_equals_force_per_volt() {
    let (model, patches) = plate(true);
    let q = deformed(&model);
    let h = 1e-6;
    for p in &patches {
        let b = model.channel_force_per_volt(&q, p.channel);
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut worst = 0.0f64;
        for i in 0..q.len() {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += h;
            qm[i] -= h;
            let fd = (sensor_charge(&model, &qp, p) - sensor_charge(&model, &qm, p)) / (2.0 * h);
            worst = worst.max((fd - b[i]).abs() / scale);
        }
        println!(
            "{}: max |∂Q/∂q − b| / max |b| = {worst:.2e} (max |b| = {scale:.3e} N/V)",
            p.name
        );
        assert!(worst < 1e-8, "{}: {worst}", p.name);
    }
}

/// Reference: the linearisation row of the sensor voltage is −b/C_p at the reference, and the
/// voltage of a small deformation δq (1e-7 m scale) is that row times δq: V(q₀ + δq) is smooth
/// and zero at q₀, so the remainder is second order, measured ≤ 7e-6 relative; bound 1e-3.
#[test]
fn sensor_voltage_row_linearises_the_voltage() {
    let (model, patches) = plate(true);
    let q0 = model.reference_coordinates();
    let q = deformed(&model);
    let eps = 1e-4;
    let dq: Vec<f64> = q.iter().zip(&q0).map(|(a, b)| eps * (a - b)).collect();
    let q_small: Vec<f64> = q0.iter().zip(&dq).map(|(a, d)| a + d).collect();
    for p in &patches {
        let row = sensor_voltage_row(&model, &q0, p);
        let b = model.channel_force_per_volt(&q0, p.channel);
        for (r, bi) in row.iter().zip(&b) {
            assert_eq!(*r, -bi / p.capacitance_f);
        }
        let linear: f64 = row.iter().zip(&dq).map(|(r, d)| r * d).sum();
        let v = sensor_voltage(&model, &q_small, p);
        println!("{}: V = {v:.6e} V, row · δq = {linear:.6e} V", p.name);
        assert!((v / linear - 1.0).abs() < 1e-3, "{}: {v} vs {linear}", p.name);
    }
}

/// Stress constant ê_xx in panel axes per unit field, by hand: MFC ê = [d₃₃ E₁/(1 − ν₁₂ν₂₁), 0, 0]
/// (paper), the film ê = E d₃₁/(1 − ν) in both directions; rotated, ê_xx = c² ê₁ + s² ê₂.
fn stress_constant_xx(p: &Patch) -> f64 {
    let t = &p.patch_type;
    let (e1, e2) = match (&t.material.coupling, &t.material.mechanical.elasticity) {
        (
            Coupling::FibreStress { d1_m_v, .. },
            Elasticity::Orthotropic {
                e1_pa, e2_pa, nu12, ..
            },
        ) => (d1_m_v * e1_pa / (1.0 - nu12 * nu12 * e2_pa / e1_pa), 0.0),
        (
            Coupling::StrainConstants { d1_m_v, .. },
            Elasticity::Isotropic {
                youngs_modulus_pa,
                poisson_ratio,
            },
        ) => {
            let e = youngs_modulus_pa * d1_m_v / (1.0 - poisson_ratio);
            (e, e)
        }
        _ => unreachable!(),
    };
    let (s, c) = p.angle_rad.sin_cos();
    c * c * e1 + s * s * e2
}

/// Reference: a free plate bent into a circular cylinder of radius R = 100 m about the y axis
/// (nodal coordinates set on the arc r = (R sin(x/R), y, R(1 − cos(x/R))), so ε₀ = 0,
/// κ_xx = 1/R, κ_yy = κ_xy = 0 up to the interpolation error ~(a/R)² ≈ 2e-7). The layer integral
/// gives the shorted charge Q = ∫ εᵀ ê f dV = −κ ê_xx f A (z₁² − z₀²)/2 and the open-circuit
/// voltage V = −Q/C_p (electrode charge Q + C_p V = 0); within 1e-5.
#[test]
fn open_circuit_voltage_under_pure_bending_matches_layer_integral() {
    let (model, patches) = plate(false);
    let r = 100.0;
    let full = model.full_coordinates(&model.reference_coordinates());
    let mut bent = full.clone();
    for node in 0..full.len() / 12 {
        let (x, y) = (full[12 * node], full[12 * node + 1]);
        let (s, c) = (x / r).sin_cos();
        bent[12 * node..12 * node + 12].copy_from_slice(&[
            r * s,
            y,
            r * (1.0 - c),
            c,
            0.0,
            s,
            0.0,
            1.0,
            0.0,
            0.0,
            0.0,
            0.0,
        ]);
    }
    let q: Vec<f64> = model.full_indices().iter().map(|&k| bent[k]).collect();
    for p in &patches {
        let layer = &p.active_layer;
        let f = layer.electrode.field_per_volt();
        let area = p.patch_type.length_m * p.patch_type.width_m;
        let z2 = layer.z_top_m.powi(2) - layer.z_bottom_m.powi(2);
        let charge = -(1.0 / r) * stress_constant_xx(p) * f * area * z2 / 2.0;
        let expected = -charge / p.capacitance_f;
        let v = sensor_voltage(&model, &q, p);
        println!("{}: V_oc = {v:.8e} V, layer integral {expected:.8e} V", p.name);
        assert!((v / expected - 1.0).abs() < 1e-5, "{}: {v} vs {expected}", p.name);
    }
}
