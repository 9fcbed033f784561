//! The strain-energy density of the Kirchhoff ANCF plate at one quadrature point, its gradient
//! and its Hessian with respect to the five derivative vectors d = (r_x, r_y, r_xx, r_yy, r_xy).
//!
//! Energy-based element in the manner of Exudyn's ANCF thin plate: since d = S q is linear in
//! the element coordinates, the element force is Sᵀ ∂W/∂d and the tangent Sᵀ (∂²W/∂d²) S. The
//! paper's Eqs. (20)–(42) give the same quantities with the errata of the reference README
//! corrected (no ½ in the virtual work; the sign of G₃ in Eq. 36; δn = −r̃_y δr_x + r̃_x δr_y).
//!
//! Generalized strains (Eq. 20 membrane Green strain, Eq. 21 curvature with the unit normal):
//! ```text
//!   ε_xx = ½(r_x·r_x − 1),  ε_yy = ½(r_y·r_y − 1),  γ_xy = r_x·r_y,
//!   n = r_x × r_y,  u = n/|n|,  κ_xx = r_xx·u,  κ_yy = r_yy·u,  2κ_xy = 2 r_xy·u.
//! ```
//! With e = [ε₀; κ], the section's G and the eigen-resultants s₀ (initial and piezoelectric, see
//! [`Section::eigen_resultants`]): W = ½ eᵀ G e + s₀ᵀ e, resultants s = G e + s₀.

use crate::laminate::Section;

/// A 3-vector.
pub type Vec3 = [f64; 3];
/// A 3 × 3 matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// The five derivative vectors at a point, `[slot]` in the order of `shape::slot`.
pub type Derivatives = [Vec3; 5];
/// ∂W/∂d, `[slot][component]`.
pub type Gradient = [Vec3; 5];
/// ∂²W/∂d², `[slot_a][slot_b]` 3 × 3 blocks.
pub type Hessian = [[Mat3; 5]; 5];

#[inline]
fn dot(a: &Vec3, b: &Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn skew(a: &Vec3) -> Mat3 {
    // Eq. (2).
    [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]
}

#[inline]
fn matmul(a: &Mat3, b: &Mat3) -> Mat3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

#[inline]
fn transpose(a: &Mat3) -> Mat3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i]))
}

#[inline]
fn add_scaled(acc: &mut Mat3, s: f64, a: &Mat3) {
    for i in 0..3 {
        for j in 0..3 {
            acc[i][j] += s * a[i][j];
        }
    }
}

/// Weight of each curvature's director: κ_xy enters as 2 r_xy·u.
const CURVATURE_FACTOR: [f64; 3] = [1.0, 1.0, 2.0];

/// Generalized strains and the geometric quantities their derivatives need.
#[derive(Debug, Clone, Copy)]
pub struct StrainState {
    /// e = [ε_xx, ε_yy, γ_xy, κ_xx, κ_yy, 2κ_xy].
    pub strains: [f64; 6],
    /// Unit normal u.
    pub normal: Vec3,
    /// |r_x × r_y|.
    pub normal_length: f64,
    /// g_i = ∂κ_i/∂n = (d_i − κ_i u)/|n| for the three curvatures.
    pub curvature_normal_gradients: [Vec3; 3],
}

/// Eqs. (20)–(21): strains at a point.
pub fn strain_state(d: &Derivatives) -> StrainState {
    let [rx, ry, rxx, ryy, rxy] = d;
    let n = cross(rx, ry);
    let s = dot(&n, &n).sqrt();
    let u = [n[0] / s, n[1] / s, n[2] / s];
    let directors = [*rxx, *ryy, [2.0 * rxy[0], 2.0 * rxy[1], 2.0 * rxy[2]]];
    let mut kappa = [0.0; 3];
    let mut g = [[0.0; 3]; 3];
    for i in 0..3 {
        kappa[i] = dot(&directors[i], &u);
        for c in 0..3 {
            g[i][c] = (directors[i][c] - kappa[i] * u[c]) / s;
        }
    }
    StrainState {
        strains: [
            0.5 * (dot(rx, rx) - 1.0),
            0.5 * (dot(ry, ry) - 1.0),
            dot(rx, ry),
            kappa[0],
            kappa[1],
            kappa[2],
        ],
        normal: u,
        normal_length: s,
        curvature_normal_gradients: g,
    }
}

/// Stress resultants s = G e + s₀ and the energy density W = ½ eᵀ G e + s₀ᵀ e [J/m²].
fn resultants(e: &[f64; 6], section: &Section, eigen: &[f64; 6]) -> ([f64; 6], f64) {
    let mut s = *eigen;
    let mut w = 0.0;
    for i in 0..6 {
        let mut ge = 0.0;
        for j in 0..6 {
            ge += section.stiffness[i][j] * e[j];
        }
        s[i] += ge;
        w += e[i] * (0.5 * ge + eigen[i]);
    }
    (s, w)
}

/// The strain Jacobian J = ∂e/∂d, `[strain][slot]` 3-vectors.
fn strain_jacobian(d: &Derivatives, st: &StrainState) -> [[Vec3; 5]; 6] {
    let [rx, ry, ..] = d;
    let z = [0.0; 3];
    let mut j = [[z; 5]; 6];
    j[0][0] = *rx;
    j[1][1] = *ry;
    j[2][0] = *ry;
    j[2][1] = *rx;
    for i in 0..3 {
        let g = &st.curvature_normal_gradients[i];
        // dκ = gᵀ dn, dn = −r̃_y dr_x + r̃_x dr_y (erratum 3) ⇒ ∂κ/∂r_x = r_y × g, ∂κ/∂r_y = g × r_x.
        j[3 + i][0] = cross(ry, g);
        j[3 + i][1] = cross(g, rx);
        let f = CURVATURE_FACTOR[i];
        j[3 + i][2 + i] = [f * st.normal[0], f * st.normal[1], f * st.normal[2]];
    }
    j
}

/// Energy density W [J/m²] at a point.
pub fn energy_density(d: &Derivatives, section: &Section, eigen: &[f64; 6]) -> f64 {
    let st = strain_state(d);
    resultants(&st.strains, section, eigen).1
}

/// Energy density W and its gradient ∂W/∂d = Jᵀ s.
pub fn gradient(d: &Derivatives, section: &Section, eigen: &[f64; 6]) -> (f64, Gradient) {
    let st = strain_state(d);
    let (s, w) = resultants(&st.strains, section, eigen);
    let j = strain_jacobian(d, &st);
    let mut grad = [[0.0; 3]; 5];
    for (a, row) in j.iter().enumerate() {
        for k in 0..5 {
            for c in 0..3 {
                grad[k][c] += s[a] * row[k][c];
            }
        }
    }
    (w, grad)
}

/// Kelvin–Voigt (strain-rate) damping at a point: the viscous resultants β·G·ė with
/// ė = J(d)·ḋ, mapped back as Jᵀ(β G ė). Objective — a rigid motion has ė = 0 — and equal to
/// β·K_mat(q)·v, the stiffness-proportional Rayleigh term with the current material stiffness.
pub fn viscous_gradient(d: &Derivatives, d_rate: &Derivatives, section: &Section, beta_s: f64) -> Gradient {
    let st = strain_state(d);
    let j = strain_jacobian(d, &st);
    let mut e_rate = [0.0; 6];
    for (a, row) in j.iter().enumerate() {
        for k in 0..5 {
            for c in 0..3 {
                e_rate[a] += row[k][c] * d_rate[k][c];
            }
        }
    }
    let mut s = [0.0; 6];
    for a in 0..6 {
        for b in 0..6 {
            s[a] += beta_s * section.stiffness[a][b] * e_rate[b];
        }
    }
    let mut grad = [[0.0; 3]; 5];
    for (a, row) in j.iter().enumerate() {
        for k in 0..5 {
            for c in 0..3 {
                grad[k][c] += s[a] * row[k][c];
            }
        }
    }
    grad
}

/// Energy density, gradient and Hessian ∂²W/∂d² = Jᵀ G J + Σ_a s_a ∂²e_a/∂d².
pub fn hessian(d: &Derivatives, section: &Section, eigen: &[f64; 6]) -> (f64, Gradient, Hessian) {
    let [rx, ry, ..] = d;
    let st = strain_state(d);
    let (s, w) = resultants(&st.strains, section, eigen);
    let j = strain_jacobian(d, &st);
    let mut grad = [[0.0; 3]; 5];
    // GJ[a][k][c] = Σ_b G[a][b] J[b][k][c].
    let mut gj = [[[0.0; 3]; 5]; 6];
    for a in 0..6 {
        for b in 0..6 {
            let gab = section.stiffness[a][b];
            if gab == 0.0 {
                continue;
            }
            for k in 0..5 {
                for c in 0..3 {
                    gj[a][k][c] += gab * j[b][k][c];
                }
            }
        }
        for k in 0..5 {
            for c in 0..3 {
                grad[k][c] += s[a] * j[a][k][c];
            }
        }
    }
    let mut h = [[[[0.0; 3]; 3]; 5]; 5];
    for k in 0..5 {
        for l in k..5 {
            let mut blk = [[0.0; 3]; 3];
            for a in 0..6 {
                for c in 0..3 {
                    let jac = j[a][k][c];
                    if jac == 0.0 {
                        continue;
                    }
                    for cc in 0..3 {
                        blk[c][cc] += jac * gj[a][l][cc];
                    }
                }
            }
            h[k][l] = blk;
        }
    }
    // Membrane geometric stiffness: N_xx I (r_x,r_x), N_yy I (r_y,r_y), N_xy I (r_x,r_y) and (r_y,r_x).
    for c in 0..3 {
        h[0][0][c][c] += s[0];
        h[1][1][c][c] += s[1];
        h[0][1][c][c] += s[2];
    }
    add_bending_geometric(&mut h, rx, ry, &st, &s);
    for k in 0..5 {
        for l in 0..k {
            h[k][l] = transpose(&h[l][k]);
        }
    }
    (w, grad, h)
}

/// Σ_i M_i ∂²κ_i/∂d² into the upper block triangle of `h`.
fn add_bending_geometric(h: &mut Hessian, rx: &Vec3, ry: &Vec3, st: &StrainState, s: &[f64; 6]) {
    let u = &st.normal;
    let len = st.normal_length;
    let mut m = [0.0; 3];
    let mut mu = 0.0;
    for i in 0..3 {
        mu += s[3 + i] * st.strains[3 + i];
        for c in 0..3 {
            m[c] += s[3 + i] * st.curvature_normal_gradients[i][c];
        }
    }
    // P = I − u uᵀ; ∂²κ/∂n² summed: F = −(u mᵀ + m uᵀ)/|n| − μ P/|n|².
    let p: Mat3 = std::array::from_fn(|a| std::array::from_fn(|b| f64::from(u8::from(a == b)) - u[a] * u[b]));
    let f: Mat3 = std::array::from_fn(|a| {
        std::array::from_fn(|b| -(u[a] * m[b] + m[a] * u[b]) / len - mu * p[a][b] / (len * len))
    });
    let nx = skew(ry).map(|r| r.map(|v| -v)); // ∂n/∂r_x = −r̃_y
    let ny = skew(rx); // ∂n/∂r_y = r̃_x
    let (nxt, nyt) = (transpose(&nx), transpose(&ny));
    add_scaled(&mut h[0][0], 1.0, &matmul(&nxt, &matmul(&f, &nx)));
    add_scaled(&mut h[1][1], 1.0, &matmul(&nyt, &matmul(&f, &ny)));
    add_scaled(&mut h[0][1], 1.0, &matmul(&nxt, &matmul(&f, &ny)));
    // Bilinear n(r_x, r_y): ∂²(mᵀn)/∂r_x∂r_y = −m̃.
    add_scaled(&mut h[0][1], -1.0, &skew(&m));
    // Cross terms with the directors: ∂²κ_i/∂d_i∂n = P/|n|.
    let pnx = matmul(&p, &nx);
    let pny = matmul(&p, &ny);
    for i in 0..3 {
        let w = s[3 + i] * CURVATURE_FACTOR[i] / len;
        // Upper triangle holds (slot r_x or r_y, slot director): transpose of (director, r).
        add_scaled(&mut h[0][2 + i], w, &transpose(&pnx));
        add_scaled(&mut h[1][2 + i], w, &transpose(&pny));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laminate::{Layer, test_orthotropic};

    /// A section with membrane–bending coupling (an offset layer) and eigen-resultants, so that
    /// every term of the Hessian is exercised.
    fn coupled_section() -> Section {
        let mat = test_orthotropic();
        let mut s = Section::empty();
        s.add_layer(&Layer::new(&mat, 0.4, -0.002, 0.001));
        s.add_layer(&Layer::new(&mat, -0.9, 0.001, 0.0015));
        s.initial_resultants = [1e3, -2e3, 5e2, 3.0, -1.0, 2.0];
        s
    }

    fn state() -> Derivatives {
        [
            [0.95, 0.2, -0.15],
            [-0.1, 1.05, 0.3],
            [0.3, -0.7, 1.1],
            [-0.4, 0.2, 0.8],
            [0.5, 0.6, -0.3],
        ]
    }

    /// Reference: central differences of the energy density (step 1e-6, error O(h²) ≈ 1e-10
    /// relative to the gradient scale).
    #[test]
    fn gradient_equals_energy_differences() {
        let sec = coupled_section();
        let d = state();
        let (_, g) = gradient(&d, &sec, &sec.initial_resultants);
        let h = 1e-6;
        let scale = g.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..5 {
            for c in 0..3 {
                let (mut dp, mut dm) = (d, d);
                dp[k][c] += h;
                dm[k][c] -= h;
                let fd = (energy_density(&dp, &sec, &sec.initial_resultants)
                    - energy_density(&dm, &sec, &sec.initial_resultants))
                    / (2.0 * h);
                assert!(
                    (fd - g[k][c]).abs() < 1e-7 * scale,
                    "slot {k} comp {c}: {fd} vs {}",
                    g[k][c]
                );
            }
        }
    }

    /// Reference: central differences of the analytic gradient.
    #[test]
    fn hessian_equals_gradient_differences() {
        let sec = coupled_section();
        let d = state();
        let (_, _, hs) = hessian(&d, &sec, &sec.initial_resultants);
        let h = 1e-6;
        let scale = hs
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for l in 0..5 {
            for cc in 0..3 {
                let (mut dp, mut dm) = (d, d);
                dp[l][cc] += h;
                dm[l][cc] -= h;
                let (gp, gm) = (
                    gradient(&dp, &sec, &sec.initial_resultants).1,
                    gradient(&dm, &sec, &sec.initial_resultants).1,
                );
                for k in 0..5 {
                    for c in 0..3 {
                        let fd = (gp[k][c] - gm[k][c]) / (2.0 * h);
                        let an = hs[k][l][c][cc];
                        assert!(
                            (fd - an).abs() < 1e-7 * scale,
                            "({k},{c})x({l},{cc}): {fd} vs {an}"
                        );
                    }
                }
            }
        }
    }

    /// Reference: the flat reference state r_x = e₁, r_y = e₂ is strain free.
    #[test]
    fn reference_state_is_strain_free() {
        let d = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0; 3], [0.0; 3], [0.0; 3]];
        let st = strain_state(&d);
        assert!(st.strains.iter().all(|e| e.abs() < 1e-15));
    }
}
