//! The model as the solvers see it: [`Coordinates`] (free coordinates and the joint
//! constraints), [`StaticSystem`] (proportional loading) and [`MechanicalSystem`] (loads with
//! their time functions, Rayleigh damping, hinge springs and dampers, and the voltages of the
//! input channels). A [`Drive`] adds what a study sets from outside at each step: actuator
//! voltages, and a gain on the scenario's loads (0 after a release).

use quell_dynamics::{Coordinates, MatrixWeights, MechanicalSystem, SparseMatrix, StaticSystem};

use super::Model;

/// The model with inputs set from outside (immutable while a step is taken).
#[derive(Debug, Clone)]
pub struct Drive<'a> {
    /// The model.
    pub model: &'a Model,
    /// Each channel's deviation: its voltage minus the sum of the scenario's voltage loads on
    /// it \[V\], added to them (on the rig, whose amplifier bias is a voltage load, the deviation
    /// from the bias).
    pub deviation_v: Vec<f64>,
    /// Factor on every scenario load, times its time function (1 = as specified).
    pub load_gain: f64,
}

impl<'a> Drive<'a> {
    /// The model with its own loads and no deviation.
    pub fn new(model: &'a Model) -> Self {
        Self {
            model,
            deviation_v: model.zero_volts(),
            load_gain: 1.0,
        }
    }

    fn inputs_at(&self, t_s: f64) -> (Vec<f64>, Vec<f64>) {
        let factors = self.model.load_factors_at(t_s, self.load_gain);
        let volts = self.model.load_volts(&factors, Some(&self.deviation_v));
        (factors, volts)
    }
}

impl Coordinates for Model {
    fn dof(&self) -> usize {
        self.free_dof()
    }
    fn constraint_count(&self) -> usize {
        self.constraints.len()
    }
    fn constraint_residual(&self, q: &[f64], out: &mut [f64]) {
        let full = self.full_coordinates(q);
        for (o, row) in out.iter_mut().zip(&self.constraints) {
            *o = row.terms.iter().map(|&(k, c)| c * full[k]).sum::<f64>() - row.rhs;
        }
    }
    fn constraint_jacobian(&self, _q: &[f64]) -> SparseMatrix {
        self.constraint_jacobian.clone()
    }
    /// Every joint constraint is linear in the nodal coordinates (r = S q), so Φ_q is constant.
    fn constraint_jacobian_is_constant(&self) -> bool {
        true
    }
}

impl StaticSystem for Model {
    fn static_residual(&self, q: &[f64], load_factor: f64, out: &mut [f64]) {
        let factors = self.static_load_factors(load_factor);
        self.internal_force_at(q, &self.load_volts(&factors, None), out);
        self.add_hinge_forces(q, &[], out);
        let mut f = vec![0.0; out.len()];
        self.applied_force_with(q, &factors, &mut f);
        for (o, fa) in out.iter_mut().zip(&f) {
            *o -= fa;
        }
    }
    fn static_tangent(&self, q: &[f64], load_factor: f64) -> SparseMatrix {
        self.weighted_tangent(q, load_factor, MatrixWeights::STIFFNESS)
    }
}

impl Coordinates for Drive<'_> {
    fn dof(&self) -> usize {
        self.model.free_dof()
    }
    fn constraint_count(&self) -> usize {
        self.model.constraint_count()
    }
    fn constraint_residual(&self, q: &[f64], out: &mut [f64]) {
        self.model.constraint_residual(q, out)
    }
    fn constraint_jacobian(&self, q: &[f64]) -> SparseMatrix {
        self.model.constraint_jacobian(q)
    }
    fn constraint_jacobian_is_constant(&self) -> bool {
        self.model.constraint_jacobian_is_constant()
    }
}

impl MechanicalSystem for Drive<'_> {
    fn mass_matrix(&self) -> &SparseMatrix {
        &self.model.mass
    }
    fn mass_mul_add(&self, x: &[f64], alpha: f64, y: &mut [f64]) {
        self.model.mass_mul_add(x, alpha, y)
    }
    fn force_residual(&self, q: &[f64], v: &[f64], t: f64, out: &mut [f64]) {
        let (factors, volts) = self.inputs_at(t);
        self.model.internal_and_damping_force(q, v, &volts, out);
        self.model.add_hinge_forces(q, v, out);
        if factors.iter().any(|&w| w != 0.0) {
            let mut f = vec![0.0; out.len()];
            self.model.applied_force_with(q, &factors, &mut f);
            for (o, fa) in out.iter_mut().zip(&f) {
                *o -= fa;
            }
        }
    }
    fn iteration_matrix(&self, q: &[f64], v: &[f64], t: f64, w: MatrixWeights) -> SparseMatrix {
        let (factors, volts) = self.inputs_at(t);
        self.model.iteration_matrix_with(q, v, &volts, &factors, w)
    }
}

impl MechanicalSystem for Model {
    fn mass_matrix(&self) -> &SparseMatrix {
        &self.mass
    }
    fn mass_mul_add(&self, x: &[f64], alpha: f64, y: &mut [f64]) {
        Model::mass_mul_add(self, x, alpha, y)
    }
    fn force_residual(&self, q: &[f64], v: &[f64], t: f64, out: &mut [f64]) {
        Drive::new(self).force_residual(q, v, t, out)
    }
    fn iteration_matrix(&self, q: &[f64], v: &[f64], t: f64, w: MatrixWeights) -> SparseMatrix {
        Drive::new(self).iteration_matrix(q, v, t, w)
    }
}
