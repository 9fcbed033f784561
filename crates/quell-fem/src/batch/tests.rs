//! The batched residual kernels against the scalar element kernels (which the element tests
//! verify by finite differences) and against finite differences of their own energies.

use super::*;
use crate::element;
use crate::kernel;
use crate::laminate::{Layer, test_orthotropic};
use crate::shape;

/// Two sections: a symmetric base plate and an offset, voltage-driven layer with eigen
/// resultants (membrane–bending coupling), so every term is exercised.
fn sections() -> Vec<Section> {
    let mut base = Section::empty();
    base.add_layer(&Layer::new(&test_orthotropic(), 0.0, -0.0005, 0.0005));
    let mut patch = Section::empty();
    patch.add_layer(&Layer::new(&test_orthotropic(), 0.4, 0.0005, 0.0008));
    patch.initial_resultants = [1e3, -2e3, 5e2, 3.0, -1.0, 2.0];
    patch.voltage_channel = Some(0);
    patch.resultants_per_volt = [-2.0, -0.5, 0.1, -1e-3, -2e-4, 0.0];
    vec![base, patch]
}

const SIZE: [f64; 2] = [0.08, 0.06];

const SUB_XI: [f64; 2] = [0.2, 0.7];
const SUB_ETA: [f64; 2] = [0.1, 0.6];

/// A point at (ξ, η) of the a × b element with weight × area `w` [m²].
fn point(xi: f64, eta: f64, w: f64, section: usize) -> QuadPoint {
    let [a, b] = SIZE;
    QuadPoint {
        derivatives: shape::derivatives(xi, eta, a, b),
        values: shape::values(xi, eta, a, b),
        weight_m2: w,
        section,
    }
}

/// The scalar kernels' points: 16 base points (4 × 4 Gauss on the element), 16 points of the
/// patch section on a sub-rectangle, and 7 patch points without tensor structure (not a
/// multiple of four, so padding is exercised).
fn points() -> Vec<QuadPoint> {
    let area = SIZE[0] * SIZE[1];
    let mut out: Vec<QuadPoint> = crate::quadrature::gauss_rectangle(0.0, 1.0, 0.0, 1.0, 4)
        .into_iter()
        .map(|(p, w)| point(p[0], p[1], w * area, 0))
        .collect();
    let sub = crate::quadrature::gauss_rectangle(SUB_XI[0], SUB_XI[1], SUB_ETA[0], SUB_ETA[1], 4);
    out.extend(sub.into_iter().map(|(p, w)| point(p[0], p[1], w * area, 1)));
    out.extend(scattered_points());
    out
}

fn scattered_points() -> Vec<QuadPoint> {
    (0..7)
        .map(|k| {
            let t = (k as f64 + 0.5) / 7.0;
            point(0.2 + 0.5 * t, 0.7 - 0.4 * t, 1e-4 * (1.0 + t), 1)
        })
        .collect()
}

/// The same points as the batched kernels see them: two tensor blocks and the scattered run.
fn rule() -> ElementRule {
    let mut rule = ElementRule::default();
    rule.add_tensor(TensorBlock::gauss([0.0, 1.0], [0.0, 1.0], SIZE, 0));
    rule.add_tensor(TensorBlock::gauss(SUB_XI, SUB_ETA, SIZE, 1));
    rule.add_points(&scattered_points());
    rule
}

/// A large, smooth deformation of the a × b element: bent, stretched and rotated.
fn deformed() -> [f64; ELEMENT_DOF] {
    let [a, b] = SIZE;
    let corners = [[0.0, 0.0], [a, 0.0], [a, b], [0.0, b]];
    let mut q = [0.0; ELEMENT_DOF];
    for (node, [x, y]) in corners.iter().enumerate() {
        let r = [x * 0.98 + 0.1 * y, y * 1.03 - 0.05 * x, 0.4 * x * x + 0.2 * x * y];
        let rx = [0.98, -0.05, 0.8 * x + 0.2 * y];
        let ry = [0.1, 1.03, 0.2 * x];
        let rxy = [0.0, 0.0, 0.2];
        for (slot, v) in [r, rx, ry, rxy].iter().enumerate() {
            for c in 0..3 {
                q[12 * node + 3 * slot + c] = v[c] + 1e-3 * ((12 * node + 3 * slot + c) as f64).sin();
            }
        }
    }
    q
}

fn velocity() -> [f64; ELEMENT_DOF] {
    std::array::from_fn(|k| 0.3 * (k as f64 * 0.71).cos())
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

const VOLTS: [f64; 1] = [150.0];

/// Reference: the scalar kernels, point by point.
#[test]
fn energy_and_force_equal_the_scalar_kernels() {
    let (points, sections, q) = (points(), sections(), deformed());
    let batches = rule();
    assert_eq!(
        batches.batch_count(),
        4 + 4 + 2,
        "two 4 × 4 blocks and 7 points in batches of four"
    );
    let u_ref = element::strain_energy(&points, &sections, &q, &VOLTS);
    let u = strain_energy(&batches, &sections, &q, &VOLTS);
    assert!((u - u_ref).abs() <= 1e-12 * u_ref.abs(), "{u} vs {u_ref}");
    let mut f_ref = [0.0; ELEMENT_DOF];
    element::internal_force(&points, &sections, &q, &VOLTS, &mut f_ref);
    let mut f = [0.0; ELEMENT_DOF];
    let u_f = internal_force(&batches, &sections, &q, None, &VOLTS, &mut f);
    assert!((u_f - u_ref).abs() <= 1e-12 * u_ref.abs());
    let scale = max_abs(&f_ref);
    for k in 0..ELEMENT_DOF {
        assert!(
            (f[k] - f_ref[k]).abs() <= 1e-12 * scale,
            "{k}: {} vs {}",
            f[k],
            f_ref[k]
        );
    }
}

/// Reference: the scalar elastic force plus the scalar Kelvin–Voigt force.
#[test]
fn fused_damping_equals_the_scalar_viscous_force() {
    let (points, sections, q, v) = (points(), sections(), deformed(), velocity());
    let beta = 2.5e-3;
    let mut f_el = [0.0; ELEMENT_DOF];
    element::internal_force(&points, &sections, &q, &VOLTS, &mut f_el);
    let mut f_visc = [0.0; ELEMENT_DOF];
    element::viscous_force(&points, &sections, &q, &v, beta, &mut f_visc);
    let mut f = [0.0; ELEMENT_DOF];
    internal_force(&rule(), &sections, &q, Some((&v, beta)), &VOLTS, &mut f);
    let scale = max_abs(&f_el).max(max_abs(&f_visc));
    for k in 0..ELEMENT_DOF {
        let expected = f_el[k] + f_visc[k];
        assert!(
            (f[k] - expected).abs() <= 1e-12 * scale,
            "{k}: {} vs {expected}",
            f[k]
        );
    }
}

/// Reference: central differences of the batched energy (step 1e-7 on coordinates of order 1:
/// truncation error ≈ 1e-14 relative, round-off ≈ 1e-9 relative to the force scale).
#[test]
fn force_equals_energy_differences() {
    let (sections, q) = (sections(), deformed());
    let batches = rule();
    let mut f = [0.0; ELEMENT_DOF];
    internal_force(&batches, &sections, &q, None, &VOLTS, &mut f);
    let scale = max_abs(&f);
    let h = 1e-7;
    for k in 0..ELEMENT_DOF {
        let (mut qp, mut qm) = (q, q);
        qp[k] += h;
        qm[k] -= h;
        let fd = (strain_energy(&batches, &sections, &qp, &VOLTS)
            - strain_energy(&batches, &sections, &qm, &VOLTS))
            / (2.0 * h);
        assert!((fd - f[k]).abs() <= 2e-7 * scale, "{k}: {fd} vs {}", f[k]);
    }
}

/// Reference: the Kelvin–Voigt force is ∂D/∂v of the dissipation function
/// D(v) = ½ β Σ_p w_p ėᵀ G ė, with the strain rates ė = d e(q + εv)/dε taken by central
/// differences of the scalar strains — no strain Jacobian involved. D is quadratic in v, so
/// its central difference in v is exact up to round-off.
#[test]
fn damping_force_is_the_gradient_of_the_dissipation_function() {
    let (points, sections, q, v) = (points(), sections(), deformed(), velocity());
    let beta = 2.5e-3;
    let dissipation = |v: &[f64; ELEMENT_DOF]| -> f64 {
        let eps = 1e-6;
        let at = |s: f64| -> [f64; ELEMENT_DOF] { std::array::from_fn(|k| q[k] + s * v[k]) };
        let (qp, qm) = (at(eps), at(-eps));
        points
            .iter()
            .map(|p| {
                let d = |x: &[f64; ELEMENT_DOF]| -> kernel::Derivatives {
                    std::array::from_fn(|k| {
                        std::array::from_fn(|c| (0..16).map(|i| p.derivatives[k][i] * x[3 * i + c]).sum())
                    })
                };
                let (ep, em) = (
                    kernel::strain_state(&d(&qp)).strains,
                    kernel::strain_state(&d(&qm)).strains,
                );
                let rate: [f64; 6] = std::array::from_fn(|a| (ep[a] - em[a]) / (2.0 * eps));
                let g = &sections[p.section].stiffness;
                let quad: f64 = (0..6)
                    .map(|a| (0..6).map(|b| rate[a] * g[a][b] * rate[b]).sum::<f64>())
                    .sum();
                0.5 * beta * p.weight_m2 * quad
            })
            .sum()
    };
    let batches = rule();
    let mut f_el = [0.0; ELEMENT_DOF];
    internal_force(&batches, &sections, &q, None, &VOLTS, &mut f_el);
    let mut f = [0.0; ELEMENT_DOF];
    internal_force(&batches, &sections, &q, Some((&v, beta)), &VOLTS, &mut f);
    let viscous: Vec<f64> = f.iter().zip(&f_el).map(|(a, b)| a - b).collect();
    let scale = max_abs(&viscous);
    assert!(scale > 0.0);
    let h = 1e-3;
    for k in 0..ELEMENT_DOF {
        let (mut vp, mut vm) = (v, v);
        vp[k] += h;
        vm[k] -= h;
        let fd = (dissipation(&vp) - dissipation(&vm)) / (2.0 * h);
        assert!(
            (fd - viscous[k]).abs() <= 1e-6 * scale,
            "{k}: {fd} vs {}",
            viscous[k]
        );
    }
}

/// Reference: the portable bodies. The copies compiled for AVX-512VL (used when the CPU has
/// it) must give bitwise the same numbers: the same instructions, more registers.
#[test]
fn wide_register_copies_are_bitwise_the_portable_kernels() {
    let (sections, q, v) = (sections(), deformed(), velocity());
    let rule = rule();
    let (mut f, mut f_body) = ([0.0; ELEMENT_DOF], [0.0; ELEMENT_DOF]);
    let u = internal_force(&rule, &sections, &q, Some((&v, 2.5e-3)), &VOLTS, &mut f);
    let inputs = Inputs {
        rule: &rule,
        sections: &sections,
        q: &q,
        rate: Some((&v, 2.5e-3)),
        volts: &VOLTS,
    };
    let u_body = internal_force_body(&inputs, &mut f_body);
    assert_eq!(u.to_bits(), u_body.to_bits());
    assert!(f.iter().zip(&f_body).all(|(a, b)| a.to_bits() == b.to_bits()));
    let e = strain_energy(&rule, &sections, &q, &VOLTS);
    let without_rate = Inputs { rate: None, ..inputs };
    assert_eq!(e.to_bits(), strain_energy_body(&without_rate).to_bits());
}
