//! Pointwise strain state, resultants and strain gradient of the Kirchhoff ANCF plate for four
//! quadrature points at once: every quantity is an `f64x4` with one point per lane. The
//! formulas are those of [`crate::kernel`] (Eqs. 20–21 with the errata of the reference README),
//! with the strain Jacobian contracted in closed form instead of as a 6 × 5 table.

use wide::f64x4;

use crate::laminate::Section;

/// A 3-vector, one point per lane.
pub type V3 = [f64x4; 3];

/// Weight of each curvature's director: κ_xy enters as 2 r_xy·u (as in [`crate::kernel`]).
const CURVATURE_FACTOR: [f64; 3] = [1.0, 1.0, 2.0];

#[inline(always)]
fn dot(a: &V3, b: &V3) -> f64x4 {
    a[0].mul_add(b[0], a[1].mul_add(b[1], a[2] * b[2]))
}

#[inline(always)]
fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1].mul_sub(b[2], a[2] * b[1]),
        a[2].mul_sub(b[0], a[0] * b[2]),
        a[0].mul_sub(b[1], a[1] * b[0]),
    ]
}

#[inline(always)]
fn scale(s: f64x4, a: &V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}

/// Generalized strains of four points and what their derivatives need.
pub struct LaneStrains {
    /// e = [ε_xx, ε_yy, γ_xy, κ_xx, κ_yy, 2κ_xy] (Eqs. 20–21).
    pub strains: [f64x4; 6],
    /// Unit normal u = n/|n|, n = r_x × r_y.
    pub normal: V3,
    /// g_i = ∂κ_i/∂n = (d_i − κ_i u)/|n| for the three curvatures.
    pub curvature_normal_gradients: [V3; 3],
}

/// Eqs. (20)–(21) at four points; `d` = (r_x, r_y, r_xx, r_yy, r_xy).
#[inline(always)]
pub fn strains(d: &[V3; 5]) -> LaneStrains {
    let [rx, ry, rxx, ryy, rxy] = d;
    let n = cross(rx, ry);
    let inv_len = f64x4::ONE / dot(&n, &n).sqrt();
    let u = scale(inv_len, &n);
    let two = f64x4::splat(2.0);
    let directors = [*rxx, *ryy, scale(two, rxy)];
    let mut kappa = [f64x4::ZERO; 3];
    let mut g = [[f64x4::ZERO; 3]; 3];
    for i in 0..3 {
        kappa[i] = dot(&directors[i], &u);
        for c in 0..3 {
            g[i][c] = (directors[i][c] - kappa[i] * u[c]) * inv_len;
        }
    }
    let half = f64x4::splat(0.5);
    LaneStrains {
        strains: [
            half * (dot(rx, rx) - f64x4::ONE),
            half * (dot(ry, ry) - f64x4::ONE),
            dot(rx, ry),
            kappa[0],
            kappa[1],
            kappa[2],
        ],
        normal: u,
        curvature_normal_gradients: g,
    }
}

/// Strain rates ė = J(d) ḋ: ε̇ from the membrane terms, κ̇_i = g_i·ṅ + f_i u·ḋ_{2+i} with
/// ṅ = ṙ_x × r_y + r_x × ṙ_y (erratum 3 of the reference README).
#[inline(always)]
pub fn strain_rates(d: &[V3; 5], rate: &[V3; 5], st: &LaneStrains) -> [f64x4; 6] {
    let [rx, ry, ..] = d;
    let n_rate = {
        let a = cross(&rate[0], ry);
        let b = cross(rx, &rate[1]);
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    };
    let mut e = [
        dot(rx, &rate[0]),
        dot(ry, &rate[1]),
        dot(rx, &rate[1]) + dot(ry, &rate[0]),
        f64x4::ZERO,
        f64x4::ZERO,
        f64x4::ZERO,
    ];
    for i in 0..3 {
        let director = f64x4::splat(CURVATURE_FACTOR[i]) * dot(&st.normal, &rate[2 + i]);
        e[3 + i] = dot(&st.curvature_normal_gradients[i], &n_rate) + director;
    }
    e
}

/// G x for the section's 6 × 6 stiffness (the same for all four lanes).
#[inline(always)]
pub fn stiffness_times(section: &Section, x: &[f64x4; 6]) -> [f64x4; 6] {
    std::array::from_fn(|a| {
        let row = &section.stiffness[a];
        let mut s = f64x4::splat(row[0]) * x[0];
        for b in 1..6 {
            s = f64x4::splat(row[b]).mul_add(x[b], s);
        }
        s
    })
}

/// ∂W/∂d = Jᵀ s in closed form, with m = Σ_i s_{3+i} g_i:
/// ∂W/∂r_x = s₀ r_x + s₂ r_y + r_y × m, ∂W/∂r_y = s₁ r_y + s₂ r_x + m × r_x,
/// ∂W/∂d_{2+i} = f_i s_{3+i} u.
#[inline(always)]
pub fn gradient(d: &[V3; 5], st: &LaneStrains, s: &[f64x4; 6]) -> [V3; 5] {
    let [rx, ry, ..] = d;
    let g = &st.curvature_normal_gradients;
    let m: V3 = std::array::from_fn(|c| s[3].mul_add(g[0][c], s[4].mul_add(g[1][c], s[5] * g[2][c])));
    let ry_m = cross(ry, &m);
    let m_rx = cross(&m, rx);
    let mut grad = [[f64x4::ZERO; 3]; 5];
    for c in 0..3 {
        grad[0][c] = s[0].mul_add(rx[c], s[2].mul_add(ry[c], ry_m[c]));
        grad[1][c] = s[1].mul_add(ry[c], s[2].mul_add(rx[c], m_rx[c]));
    }
    for i in 0..3 {
        let w = f64x4::splat(CURVATURE_FACTOR[i]) * s[3 + i];
        grad[2 + i] = scale(w, &st.normal);
    }
    grad
}
