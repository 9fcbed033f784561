//! Modal analysis against closed forms: fixed–fixed and free–free spring–mass chains, a
//! consistent-mass chain, a chain with two masses tied by a constraint (against the merged
//! chain), a square 2-D grid with double eigenvalues, and mass normalisation — each on both
//! the dense and the shift-invert block Lanczos path; and a decoupled stiff plate-like pencil
//! (ω² from 1e3 to 1e14) with a closed-form spectrum on both paths.

mod common;

use common::{chain_stiffness, diagonal};
use quell_dynamics::modal::{ModalMethod, ModalPath};
use quell_dynamics::sparse::{from_triplets, mul, to_dense};
use quell_dynamics::{ModalConfig, ModalResult, SparseMatrix, modal_analysis};
use std::f64::consts::PI;

const METHODS: [ModalMethod; 2] = [ModalMethod::Dense, ModalMethod::Lanczos];

fn solve(
    k: &SparseMatrix,
    m: &SparseMatrix,
    g: Option<&SparseMatrix>,
    count: usize,
    method: ModalMethod,
) -> ModalResult {
    let config = ModalConfig {
        mode_count: count,
        method,
        ..Default::default()
    };
    modal_analysis(k, m, g, &config).unwrap()
}

fn assert_omegas(result: &ModalResult, expected: &[f64], rtol: f64, what: &str) {
    assert_eq!(result.modes.len(), expected.len());
    for (mode, &w) in result.modes.iter().zip(expected) {
        let err = (mode.omega_rad_per_s - w).abs() / w;
        assert!(
            err < rtol,
            "{what}: ω = {} vs exact {w} (rel {err:e})",
            mode.omega_rad_per_s
        );
        assert!((mode.frequency_hz - mode.omega_rad_per_s / (2.0 * PI)).abs() < 1e-15 * w.max(1.0));
    }
}

#[test]
fn fixed_fixed_chain_matches_the_closed_form() {
    // Reference: n equal masses m between n + 1 springs k (both ends fixed):
    // ω_j = 2 √(k/m) sin(jπ / (2(n + 1))). The Rayleigh quotient of a converged vector is
    // exact to round-off (≈ ε‖K‖/ω₁² ≈ 1e-13 relative), so 1e-10 is a safe bound.
    let (n, k, m) = (50, 3.0e4, 0.2);
    let stiffness = chain_stiffness(n, k, k, k);
    let mass = diagonal(&vec![m; n]);
    let exact: Vec<f64> = (1..=10)
        .map(|j| 2.0 * (k / m).sqrt() * (j as f64 * PI / (2.0 * (n + 1) as f64)).sin())
        .collect();
    for method in METHODS {
        let r = solve(&stiffness, &mass, None, 10, method);
        assert_omegas(&r, &exact, 1e-10, &format!("{method:?}"));
        assert!(r.diagnostics.max_relative_residual < 1e-8, "{:?}", r.diagnostics);
    }
}

#[test]
fn lanczos_uses_cholesky_without_constraints_and_reports_residuals() {
    let (n, k, m) = (50, 1.0, 1.0);
    let r = solve(
        &chain_stiffness(n, k, k, k),
        &diagonal(&vec![m; n]),
        None,
        10,
        ModalMethod::Lanczos,
    );
    assert_eq!(r.diagnostics.path, ModalPath::LanczosCholesky);
    assert!(r.diagnostics.shift < 0.0);
    assert!(r.diagnostics.operator_applications > 0);
    for mode in &r.modes {
        // Reference: the residual definition ‖Kφ − ω²Mφ‖ / ‖Kφ‖, recomputed here.
        let kphi = mul(&chain_stiffness(n, k, k, k), &mode.shape);
        let res: f64 = kphi
            .iter()
            .zip(&mode.shape)
            .map(|(a, b)| (a - mode.eigenvalue * m * b).powi(2))
            .sum::<f64>()
            .sqrt()
            / kphi.iter().map(|a| a * a).sum::<f64>().sqrt();
        assert!((res - mode.relative_residual).abs() < 1e-12);
        assert!(res < 1e-8);
    }
}

#[test]
fn consistent_mass_chain_matches_the_toeplitz_closed_form() {
    // Reference: K = (k)(tridiag(−1, 2, −1)), M = (m/6)(tridiag(1, 4, 1)) share the
    // eigenvectors sin(ijθ_j), θ_j = jπ/(n + 1), so ω_j² = 6k(1 − cos θ_j) / (m(2 + cos θ_j)).
    let (n, k, m) = (60, 2.0, 0.5);
    let stiffness = chain_stiffness(n, k, k, k);
    let mut t = Vec::new();
    for i in 0..n {
        t.push((i, i, 4.0 * m / 6.0));
        if i + 1 < n {
            t.push((i, i + 1, m / 6.0));
            t.push((i + 1, i, m / 6.0));
        }
    }
    let mass = from_triplets(n, n, &t);
    let exact: Vec<f64> = (1..=8)
        .map(|j| {
            let c = (j as f64 * PI / (n + 1) as f64).cos();
            (6.0 * k * (1.0 - c) / (m * (2.0 + c))).sqrt()
        })
        .collect();
    for method in METHODS {
        assert_omegas(
            &solve(&stiffness, &mass, None, 8, method),
            &exact,
            1e-10,
            &format!("{method:?}"),
        );
    }
}

#[test]
fn free_free_chain_has_one_zero_mode() {
    // Reference: free–free chain of n masses: ω_j = 2 √(k/m) sin(jπ / (2n)), j = 0 … n − 1;
    // j = 0 is the rigid translation φ ∝ (1, …, 1), φᵀMφ = 1 ⇒ φ_i = 1/√(n m).
    let (n, k, m) = (50, 1.0e3, 2.0);
    let stiffness = chain_stiffness(n, k, 0.0, 0.0);
    let mass = diagonal(&vec![m; n]);
    for method in METHODS {
        let r = solve(&stiffness, &mass, None, 6, method);
        let rigid = &r.modes[0];
        // Normwise backward error: round-off (n ε) for the dense path, the Ritz tolerance
        // (1e-10) for Lanczos — also for the rigid mode, whose relative residual is not
        // meaningful.
        let bound = if method == ModalMethod::Dense {
            n as f64 * f64::EPSILON
        } else {
            1e-10
        };
        assert!(
            r.diagnostics.max_backward_error < bound,
            "{method:?}: {:?}",
            r.diagnostics
        );
        assert!(
            rigid.eigenvalue.abs() < 1e-9 * k / m,
            "{method:?}: ω₀² = {}",
            rigid.eigenvalue
        );
        for &phi in &rigid.shape {
            assert!(
                (phi - 1.0 / (n as f64 * m).sqrt()).abs() < 1e-9,
                "{method:?}: rigid shape {phi}"
            );
        }
        let exact: Vec<f64> = (1..6)
            .map(|j| 2.0 * (k / m).sqrt() * (j as f64 * PI / (2.0 * n as f64)).sin())
            .collect();
        let flexible = ModalResult {
            modes: r.modes[1..].to_vec(),
            diagnostics: r.diagnostics.clone(),
        };
        assert_omegas(&flexible, &exact, 1e-10, &format!("{method:?}"));
    }
}

/// Eigenvalues ω² of the merged chain with diagonal mass, computed independently with faer's
/// dense symmetric solver on D^{−½} K D^{−½}.
fn merged_chain_eigenvalues(k_merged: &SparseMatrix, masses: &[f64]) -> Vec<f64> {
    let kd = to_dense(k_merged);
    let n = masses.len();
    let a = faer::Mat::<f64>::from_fn(n, n, |i, j| kd[(i, j)] / (masses[i] * masses[j]).sqrt());
    a.self_adjoint_eigenvalues(faer::Side::Lower).unwrap()
}

#[test]
fn tied_masses_behave_as_one_merged_mass() {
    // Reference: tying masses a and a + 1 of a fixed–fixed chain by q_a − q_{a+1} = 0 removes
    // the spring between them and merges them into one mass 2m: the n − 1 chain with that
    // mass, whose eigenvalues come from faer's dense solver (independent of this crate).
    let (n, k, m, a) = (40, 5.0, 1.5, 17);
    let stiffness = chain_stiffness(n, k, k, k);
    let mass = diagonal(&vec![m; n]);
    let g = from_triplets(1, n, &[(0, a, 1.0), (0, a + 1, -1.0)]);
    let mut masses = vec![m; n - 1];
    masses[a] = 2.0 * m;
    // The merged chain: node a connects to a − 1 and (old a + 2 =) new a + 1 with springs k.
    let k_merged = chain_stiffness(n - 1, k, k, k);
    let exact: Vec<f64> = merged_chain_eigenvalues(&k_merged, &masses)[..10]
        .iter()
        .map(|l| l.sqrt())
        .collect();
    for method in METHODS {
        let r = solve(&stiffness, &mass, Some(&g), 10, method);
        assert_omegas(&r, &exact, 1e-9, &format!("{method:?}"));
        if method == ModalMethod::Lanczos {
            // K − σM is definite: its Cholesky factor with the Schur complement of the tie.
            assert_eq!(r.diagnostics.path, ModalPath::LanczosCholesky);
        }
        for mode in &r.modes {
            assert!(
                (mode.shape[a] - mode.shape[a + 1]).abs() < 1e-12,
                "{method:?}: constraint violated"
            );
            assert!(
                mode.relative_residual < 1e-8,
                "{method:?}: residual {}",
                mode.relative_residual
            );
        }
    }
}

#[test]
fn modes_are_mass_normalised() {
    // Reference: φᵢᵀ M φⱼ = δᵢⱼ (to 1e-10 as required), with a non-diagonal M.
    let n = 80;
    let stiffness = chain_stiffness(n, 7.0, 7.0, 0.0);
    let mut t = Vec::new();
    for i in 0..n {
        t.push((i, i, 1.0 + 0.01 * i as f64));
        if i + 1 < n {
            t.push((i, i + 1, 0.2));
            t.push((i + 1, i, 0.2));
        }
    }
    let mass = from_triplets(n, n, &t);
    for method in METHODS {
        let r = solve(&stiffness, &mass, None, 10, method);
        assert!(
            r.diagnostics.max_orthonormality_error < 1e-10,
            "{method:?}: {:?}",
            r.diagnostics
        );
        for mode in &r.modes {
            let mphi = mul(&mass, &mode.shape);
            let norm: f64 = mode.shape.iter().zip(&mphi).map(|(a, b)| a * b).sum();
            assert!((norm - 1.0).abs() < 1e-10);
        }
    }
}

#[test]
fn square_grid_double_eigenvalues_are_all_found() {
    // Reference: 5-point Laplacian on an N × N grid with Dirichlet boundary, M = I:
    // λ_{ij} = s_i + s_j, s_i = 2 − 2 cos(iπ/(N + 1)). Off the diagonal i = j every
    // eigenvalue is double; the block Lanczos must return both copies.
    let nn = 20;
    let n = nn * nn;
    let idx = |i: usize, j: usize| i * nn + j;
    let mut t = Vec::new();
    for i in 0..nn {
        for j in 0..nn {
            t.push((idx(i, j), idx(i, j), 4.0));
            if i + 1 < nn {
                t.push((idx(i, j), idx(i + 1, j), -1.0));
                t.push((idx(i + 1, j), idx(i, j), -1.0));
            }
            if j + 1 < nn {
                t.push((idx(i, j), idx(i, j + 1), -1.0));
                t.push((idx(i, j + 1), idx(i, j), -1.0));
            }
        }
    }
    let stiffness = from_triplets(n, n, &t);
    let mass = diagonal(&vec![1.0; n]);
    let s: Vec<f64> = (1..=nn)
        .map(|i| 2.0 - 2.0 * (i as f64 * PI / (nn + 1) as f64).cos())
        .collect();
    let mut all: Vec<f64> = s.iter().flat_map(|a| s.iter().map(move |b| a + b)).collect();
    all.sort_by(f64::total_cmp);
    let count = 12;
    let exact: Vec<f64> = all[..count].iter().map(|l| l.sqrt()).collect();
    assert!(
        (exact[1] - exact[2]).abs() < 1e-12,
        "the reference has a double eigenvalue"
    );
    let r = solve(&stiffness, &mass, None, count, ModalMethod::Lanczos);
    assert_omegas(&r, &exact, 1e-10, "grid");
}

/// A flat-plate-like pencil with a closed-form spectrum: an nx × ny grid of nodes with three
/// coordinates each (in-plane u, v and transverse w, interleaved per node as in a plate
/// model), membrane stiffness `km·L` on u and v, bending stiffness `kb·L²` on w, with L the
/// 5-point Dirichlet Laplacian, and the tensor-product consistent mass M₁ ⊗ M₁ of linear
/// elements, M₁ = tridiag(1, 4, 1)/6. All blocks are functions of the same 1-D second
/// differences T, so with μ_i = 4 sin²(iπ/(2(nx+1))), ν_j likewise:
/// ω²_membrane = km(μ_i + ν_j)/m_ij (twice), ω²_bending = kb(μ_i + ν_j)²/m_ij,
/// m_ij = (1 − μ_i/6)(1 − ν_j/6). Returns (K, M, all ω² ascending).
fn plate_pencil(nx: usize, ny: usize, km: f64, kb: f64) -> (SparseMatrix, SparseMatrix, Vec<f64>) {
    let node = |i: usize, j: usize| i * ny + j;
    // The Laplacian L, L² and the mass on the node grid as (node, node, value) lists.
    let mut lap = std::collections::BTreeMap::<(usize, usize), f64>::new();
    let mut mass = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            *lap.entry((node(i, j), node(i, j))).or_default() += 4.0;
            for (di, dj) in [(1usize, 0usize), (0, 1)] {
                if i + di < nx && j + dj < ny {
                    *lap.entry((node(i, j), node(i + di, j + dj))).or_default() -= 1.0;
                    *lap.entry((node(i + di, j + dj), node(i, j))).or_default() -= 1.0;
                }
            }
            for a in i.saturating_sub(1)..(i + 2).min(nx) {
                for b in j.saturating_sub(1)..(j + 2).min(ny) {
                    let w = |d: usize| if d == 0 { 4.0 / 6.0 } else { 1.0 / 6.0 };
                    mass.push((node(i, j), node(a, b), w(a.abs_diff(i)) * w(b.abs_diff(j))));
                }
            }
        }
    }
    let mut lap2 = std::collections::BTreeMap::<(usize, usize), f64>::new();
    for (&(p, q), &a) in &lap {
        for (&(_, r), &b) in lap.range((q, 0)..(q + 1, 0)) {
            *lap2.entry((p, r)).or_default() += a * b;
        }
    }
    let mut tk = Vec::new();
    let mut tm = Vec::new();
    for (&(p, q), &v) in &lap {
        tk.push((3 * p, 3 * q, km * v));
        tk.push((3 * p + 1, 3 * q + 1, km * v));
    }
    for (&(p, q), &v) in &lap2 {
        tk.push((3 * p + 2, 3 * q + 2, kb * v));
    }
    for &(p, q, v) in &mass {
        for c in 0..3 {
            tm.push((3 * p + c, 3 * q + c, v));
        }
    }
    let s = |i: usize, n: usize| 4.0 * (i as f64 * PI / (2.0 * (n + 1) as f64)).sin().powi(2);
    let mut omega2 = Vec::new();
    for i in 1..=nx {
        for j in 1..=ny {
            let (mu, nu) = (s(i, nx), s(j, ny));
            let m = (1.0 - mu / 6.0) * (1.0 - nu / 6.0);
            omega2.extend([km * (mu + nu) / m, km * (mu + nu) / m, kb * (mu + nu).powi(2) / m]);
        }
    }
    omega2.sort_by(f64::total_cmp);
    let n = 3 * nx * ny;
    (from_triplets(n, n, &tk), from_triplets(n, n, &tm), omega2)
}

#[test]
fn dense_path_is_exact_on_a_decoupled_stiff_plate_pencil() {
    // Reference: the closed-form spectrum of `plate_pencil` (10 × 8 nodes, n = 240 as the
    // 4 × 4 ANCF cantilever; ω² from 1.0e3 (bending) to 1.0e14 (membrane)). faer's divide-and-
    // conquer eigensolver returned eigenvalues off by factors of 2–700 here, and the mass-
    // reduced form L_M⁻¹ K L_M⁻ᵀ even with the QR algorithm has an absolute error ε‖K‖/‖M‖ ≈
    // 0.02 rad²/s², 1e-5 relative to ω₁². The shift-inverted dense form is exact to relative
    // round-off (≈ n ε ≈ 5e-14 in ω²), so 1e-11 in ω holds with margin; Lanczos likewise.
    let (k, m, omega2) = plate_pencil(10, 8, 1.5e12, 2.4e4);
    assert!(omega2[0] > 9e2 && omega2[0] < 1.1e3, "ω₁² = {}", omega2[0]);
    assert!(
        omega2[omega2.len() - 1] > 9e13,
        "ω²_max = {}",
        omega2[omega2.len() - 1]
    );
    let exact: Vec<f64> = omega2[..8].iter().map(|l| l.sqrt()).collect();
    for method in METHODS {
        let r = solve(&k, &m, None, 8, method);
        assert_omegas(&r, &exact, 1e-11, &format!("{method:?}"));
    }
}

#[test]
fn lanczos_converges_on_a_large_stiff_plate_pencil() {
    // Reference: the closed-form spectrum of `plate_pencil` on 40 × 30 nodes (n = 3600, about
    // the 16 × 16 ANCF plate; ω² from 3.6e1 to 1e14). Before the restart residual block was
    // orthogonalised against the whole old basis, block Lanczos stalled here at relative Ritz
    // residuals 1e-7–1e-3 after 50 restarts (EigenNotConverged). Converged Ritz values are
    // exact to round-off relative to θ_max, so 1e-10 in ω.
    let (k, m, omega2) = plate_pencil(40, 30, 1.5e12, 2.4e4);
    let exact: Vec<f64> = omega2[..10].iter().map(|l| l.sqrt()).collect();
    let r = solve(&k, &m, None, 10, ModalMethod::Lanczos);
    assert_omegas(&r, &exact, 1e-10, "40 × 30 plate pencil");
    assert_eq!(r.diagnostics.path, ModalPath::LanczosCholesky);
}

#[test]
fn automatic_shift_beyond_the_lowest_mode_is_corrected() {
    // Reference: the closed-form spectrum of `plate_pencil` with an extreme membrane stiffness
    // (ω² from 1e3 to 1e17): the automatic shift σ₀ = −1e-10·max K_jj/M_jj ≈ −1.4e7 lies far
    // beyond ω₁² = 1e3, where θ = 1/(ω² − σ) no longer separates the wanted modes (relative
    // gaps ≈ 1e-4). Both paths must move the shift towards −½ω₁² (from an estimate of ω₁², so
    // within 100 ω₁² rather than 1.4e4 ω₁²) and return the modes to relative round-off of the
    // shift-inverted problem (1e-10 in ω).
    let (k, m, omega2) = plate_pencil(10, 8, 1.5e16, 2.4e4);
    let exact: Vec<f64> = omega2[..6].iter().map(|l| l.sqrt()).collect();
    for method in METHODS {
        let r = solve(&k, &m, None, 6, method);
        assert_omegas(&r, &exact, 1e-10, &format!("{method:?}"));
        assert!(
            r.diagnostics.shift.abs() < 1e2 * omega2[0],
            "{method:?}: σ = {}",
            r.diagnostics.shift
        );
    }
}
