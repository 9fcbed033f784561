//! The low-rank damping contract (`MechanicalSystem::low_rank_damping`): a damping term
//! `U diag(c) Uᵀ` declared low-rank and left out of the sparse iteration matrix must give the
//! same trajectory, with the same Newton iterations, as the same matrix assembled into the
//! iteration matrix (the Sherman–Morrison–Woodbury solve is exact), with and without
//! constraints; and leaving it out undeclared must cost iterations (the reason it exists).

mod common;

use common::{LinearSystem, chain_stiffness, diagonal};
use quell_dynamics::sparse::{from_triplets, mul_add};
use quell_dynamics::{
    Coordinates, DynamicState, GeneralizedAlpha, IntegratorConfig, LowRankDamping, MatrixWeights,
    MechanicalSystem, SparseMatrix,
};

const N: usize = 6;

/// Two dense damping vectors and their rates.
fn damping_vectors() -> (Vec<Vec<f64>>, Vec<f64>) {
    let u1: Vec<f64> = (0..N).map(|i| ((i + 1) as f64 * 0.7).sin()).collect();
    let u2: Vec<f64> = (0..N).map(|i| ((i + 1) as f64 * 1.9).cos()).collect();
    (vec![u1, u2], vec![300.0, 40.0])
}

/// Σ cᵢ uᵢuᵢᵀ as a (dense) sparse matrix.
fn dense_damping(u: &[Vec<f64>], c: &[f64]) -> SparseMatrix {
    let mut t = Vec::new();
    for i in 0..N {
        for j in 0..N {
            let v: f64 = u.iter().zip(c).map(|(uk, ck)| ck * uk[i] * uk[j]).sum();
            t.push((i, j, v));
        }
    }
    from_triplets(N, N, &t)
}

/// The chain with the damping as a low-rank term (declared, or, with `declare = false`,
/// hidden: in the force but in neither the matrix nor the contract).
struct LowRank {
    base: LinearSystem,
    vectors: Vec<Vec<f64>>,
    rates: Vec<f64>,
    declare: bool,
}

impl Coordinates for LowRank {
    fn dof(&self) -> usize {
        self.base.dof()
    }
    fn constraint_count(&self) -> usize {
        self.base.constraint_count()
    }
    fn constraint_residual(&self, q: &[f64], out: &mut [f64]) {
        self.base.constraint_residual(q, out)
    }
    fn constraint_jacobian(&self, q: &[f64]) -> SparseMatrix {
        self.base.constraint_jacobian(q)
    }
    fn constraint_jacobian_is_constant(&self) -> bool {
        true
    }
}

impl MechanicalSystem for LowRank {
    fn mass_matrix(&self) -> &SparseMatrix {
        self.base.mass_matrix()
    }
    fn force_residual(&self, q: &[f64], v: &[f64], t: f64, out: &mut [f64]) {
        self.base.force_residual(q, v, t, out);
        let c = dense_damping(&self.vectors, &self.rates);
        mul_add(&c, v, 1.0, out);
    }
    fn iteration_matrix(&self, q: &[f64], v: &[f64], t: f64, w: MatrixWeights) -> SparseMatrix {
        self.base.iteration_matrix(q, v, t, w)
    }
    fn low_rank_damping(&self) -> Option<LowRankDamping<'_>> {
        self.declare.then_some(LowRankDamping {
            vectors: &self.vectors,
            rates: &self.rates,
        })
    }
}

fn chain(constrained: bool) -> LinearSystem {
    let masses: Vec<f64> = (0..N).map(|i| 1.0 + 0.1 * i as f64).collect();
    let mut s = LinearSystem::new(diagonal(&masses), chain_stiffness(N, 4.0e4, 4.0e4, 0.0));
    if constrained {
        // q₂ = q₄: a rigid link between two masses.
        s.constraints = Some(from_triplets(1, N, &[(0, 2, 1.0), (0, 4, -1.0)]));
    }
    s.load = Box::new(|t, f| {
        f.fill(0.0);
        f[N - 1] = 100.0 * (37.0 * t).sin() + if t > 0.01 { 50.0 } else { 0.0 };
    });
    s
}

/// Integrates 300 steps of 1 ms; returns the final state and the Newton iterations.
fn run(system: &dyn MechanicalSystem) -> (DynamicState, usize) {
    let mut integrator = GeneralizedAlpha::new(IntegratorConfig::default()).expect("valid config");
    let zeros = vec![0.0; N];
    let mut state = DynamicState::consistent(system, &zeros, &zeros, 0.0).expect("consistent start");
    let mut iterations = 0;
    for _ in 0..300 {
        iterations += integrator
            .step(system, &mut state)
            .expect("step converges")
            .newton_iterations;
    }
    (state, iterations)
}

fn compare(constrained: bool) {
    let (vectors, rates) = damping_vectors();
    let mut assembled = chain(constrained);
    assembled.damping = Some(dense_damping(&vectors, &rates));
    let low_rank = |declare| LowRank {
        base: chain(constrained),
        vectors: vectors.clone(),
        rates: rates.clone(),
        declare,
    };
    let (reference, reference_iterations) = run(&assembled);
    let (declared, declared_iterations) = run(&low_rank(true));
    let (_, hidden_iterations) = run(&low_rank(false));
    let scale = reference.q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for (a, b) in reference.q.iter().zip(&declared.q) {
        // Same Newton iterates up to round-off: the Woodbury solve equals the assembled one.
        assert!((a - b).abs() <= 1e-9 * scale, "q {a} vs {b} (scale {scale})");
    }
    assert_eq!(
        declared_iterations, reference_iterations,
        "same Newton iterations"
    );
    assert!(
        hidden_iterations > reference_iterations,
        "leaving the term out must slow Newton: {hidden_iterations} vs {reference_iterations}"
    );
}

#[test]
fn declared_low_rank_damping_equals_the_assembled_matrix() {
    compare(false);
}

#[test]
fn declared_low_rank_damping_equals_the_assembled_matrix_with_constraints() {
    compare(true);
}
