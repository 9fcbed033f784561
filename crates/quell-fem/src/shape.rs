//! Bicubic Hermite shape functions of the 48-coordinate ANCF thin-plate element
//! (paper Eqs. 5–8) and their first and second derivatives in element coordinates.
//!
//! ```text
//!   y ↑
//!   4 (0,b) ●───────● 3 (a,b)      node k carries q_k = [r, r_x, r_y, r_xy]   (Eq. 9)
//!           │       │              element vector q_e = [q_1, q_2, q_3, q_4]  (Eq. 6)
//!           │       │              scalar shape function i ↔ 3-vector block i of q_e
//!   1 (0,0) ●───────● 2 (a,0) → x  (i = 4·(k−1) + slot, slot 0 = r, 1 = r_x, 2 = r_y, 3 = r_xy)
//! ```
//!
//! With ξ = x/a, η = y/b (Eq. 8), the 1-D Hermite cubics are
//! S₁ = 1 − 3ξ² + 2ξ³, S₂ = a(ξ − 2ξ² + ξ³), S₃ = 3ξ² − 2ξ³, S₄ = a(ξ³ − ξ²), and V₁…V₄ the
//! same in η with b. Eq. (7) pairs them as listed in [`PAIRS`]. The element is C¹-conforming:
//! r and its slopes are continuous across element edges.

/// Number of scalar shape functions (16 vector blocks of 3 coordinates: 48 coordinates).
pub const SHAPE_COUNT: usize = 16;

/// Eq. (7): the (S-index, V-index) pair, 0-based, of each of the 16 shape functions.
pub const PAIRS: [(usize, usize); SHAPE_COUNT] = [
    (0, 0),
    (1, 0),
    (0, 1),
    (1, 1),
    (2, 0),
    (3, 0),
    (2, 1),
    (3, 1),
    (2, 2),
    (3, 2),
    (2, 3),
    (3, 3),
    (0, 2),
    (1, 2),
    (0, 3),
    (1, 3),
];

/// Index of each derivative slot in a [`ShapeDerivatives`] table.
pub mod slot {
    /// ∂/∂x.
    pub const X: usize = 0;
    /// ∂/∂y.
    pub const Y: usize = 1;
    /// ∂²/∂x².
    pub const XX: usize = 2;
    /// ∂²/∂y².
    pub const YY: usize = 3;
    /// ∂²/∂x∂y.
    pub const XY: usize = 4;
}

/// Number of derivative slots the strain energy needs (r_x, r_y, r_xx, r_yy, r_xy).
pub const SLOT_COUNT: usize = 5;

/// Derivatives of the 16 shape functions at one point, `[slot][shape]`, in 1/m and 1/m².
pub type ShapeDerivatives = [[f64; SHAPE_COUNT]; SLOT_COUNT];

/// 1-D Hermite cubics on an interval of length `h` at `t = x/h`: values, d/dx, d²/dx².
pub fn hermite_1d(t: f64, h: f64) -> [[f64; 4]; 3] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        [
            1.0 - 3.0 * t2 + 2.0 * t3,
            h * (t - 2.0 * t2 + t3),
            3.0 * t2 - 2.0 * t3,
            h * (t3 - t2),
        ],
        [
            (-6.0 * t + 6.0 * t2) / h,
            1.0 - 4.0 * t + 3.0 * t2,
            (6.0 * t - 6.0 * t2) / h,
            3.0 * t2 - 2.0 * t,
        ],
        [
            (-6.0 + 12.0 * t) / (h * h),
            (-4.0 + 6.0 * t) / h,
            (6.0 - 12.0 * t) / (h * h),
            (6.0 * t - 2.0) / h,
        ],
    ]
}

/// Shape-function values N_i at (ξ, η) of an a × b element (Eq. 7).
pub fn values(xi: f64, eta: f64, a: f64, b: f64) -> [f64; SHAPE_COUNT] {
    let s = hermite_1d(xi, a);
    let v = hermite_1d(eta, b);
    std::array::from_fn(|i| {
        let (p, q) = PAIRS[i];
        s[0][p] * v[0][q]
    })
}

/// Shape-function derivatives at (ξ, η) of an a × b element, in physical coordinates.
pub fn derivatives(xi: f64, eta: f64, a: f64, b: f64) -> ShapeDerivatives {
    let s = hermite_1d(xi, a);
    let v = hermite_1d(eta, b);
    let mut d = [[0.0; SHAPE_COUNT]; SLOT_COUNT];
    for (i, &(p, q)) in PAIRS.iter().enumerate() {
        d[slot::X][i] = s[1][p] * v[0][q];
        d[slot::Y][i] = s[0][p] * v[1][q];
        d[slot::XX][i] = s[2][p] * v[0][q];
        d[slot::YY][i] = s[0][p] * v[2][q];
        d[slot::XY][i] = s[1][p] * v[1][q];
    }
    d
}

/// Value and the two first derivatives of N_i at (ξ, η): `[value, ∂/∂x, ∂/∂y][shape]`.
pub fn values_and_slopes(xi: f64, eta: f64, a: f64, b: f64) -> [[f64; SHAPE_COUNT]; 3] {
    let s = hermite_1d(xi, a);
    let v = hermite_1d(eta, b);
    let mut out = [[0.0; SHAPE_COUNT]; 3];
    for (i, &(p, q)) in PAIRS.iter().enumerate() {
        out[0][i] = s[0][p] * v[0][q];
        out[1][i] = s[1][p] * v[0][q];
        out[2][i] = s[0][p] * v[1][q];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the Kronecker property of Hermite interpolation — at node k the position
    /// function of node k is 1, all others 0; the slope functions give unit slopes.
    #[test]
    fn kronecker_property_at_nodes() {
        let (a, b) = (0.3, 0.2);
        let nodes = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        for (k, &(xi, eta)) in nodes.iter().enumerate() {
            let n = values_and_slopes(xi, eta, a, b);
            let d = derivatives(xi, eta, a, b);
            for i in 0..SHAPE_COUNT {
                let is = |s: usize| if i == 4 * k + s { 1.0 } else { 0.0 };
                assert!((n[0][i] - is(0)).abs() < 1e-14, "value of {i} at node {k}");
                assert!((n[1][i] - is(1)).abs() < 1e-14, "x-slope of {i} at node {k}");
                assert!((n[2][i] - is(2)).abs() < 1e-14, "y-slope of {i} at node {k}");
                assert!((d[slot::XY][i] - is(3)).abs() < 1e-12, "xy of {i} at node {k}");
            }
        }
    }

    /// Reference: finite differences of the analytic values.
    #[test]
    fn derivatives_match_finite_differences() {
        let (a, b) = (0.7, 0.4);
        let (xi, eta) = (0.37, 0.61);
        let h = 1e-6;
        let d = derivatives(xi, eta, a, b);
        let f = |x: f64, y: f64| values(x, y, a, b);
        for i in 0..SHAPE_COUNT {
            let dx = (f(xi + h, eta)[i] - f(xi - h, eta)[i]) / (2.0 * h * a);
            let dy = (f(xi, eta + h)[i] - f(xi, eta - h)[i]) / (2.0 * h * b);
            assert!((d[slot::X][i] - dx).abs() < 1e-7, "dx {i}");
            assert!((d[slot::Y][i] - dy).abs() < 1e-7, "dy {i}");
            let g = |x: f64, y: f64| derivatives(x, y, a, b);
            let dxx = (g(xi + h, eta)[slot::X][i] - g(xi - h, eta)[slot::X][i]) / (2.0 * h * a);
            let dyy = (g(xi, eta + h)[slot::Y][i] - g(xi, eta - h)[slot::Y][i]) / (2.0 * h * b);
            let dxy = (g(xi, eta + h)[slot::X][i] - g(xi, eta - h)[slot::X][i]) / (2.0 * h * b);
            assert!((d[slot::XX][i] - dxx).abs() < 1e-6, "dxx {i}");
            assert!((d[slot::YY][i] - dyy).abs() < 1e-6, "dyy {i}");
            assert!((d[slot::XY][i] - dxy).abs() < 1e-6, "dxy {i}");
        }
    }
}
