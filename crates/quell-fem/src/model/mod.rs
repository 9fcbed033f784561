//! The immutable finite-element [`Model`]: mesh, supports by elimination of fixed coordinates,
//! the fixed sparsity pattern of all global matrices, the constant mass matrix, loads and probes.
//! The state (coordinates, velocities) is a separate value, so parallel studies share one model.
//!
//! Vectors named `q` are free coordinates (length [`Model::free_dof`]); `full` vectors hold all 12 per
//! node, with fixed coordinates at their reference values.

mod describe;
mod joints;
mod mass;
mod pattern;
mod slots;
mod system;

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use quell_dynamics::{MatrixWeights, SparseMatrix};
use rayon::prelude::*;

pub use self::joints::{ConstraintRow, HingeSpring};
use self::mass::NodeMass;
use self::pattern::FIXED;
use self::slots::NodeSlots;
pub use self::system::Drive;
use crate::batch;
use crate::element::{self, ELEMENT_DOF, ElementMatrix, TangentScratch};
use crate::error::FemError;
use crate::loads::{self, MomentPoint};
use crate::mesh::{self, Mesh, NODE_DOF};
use crate::shape::{self, SHAPE_COUNT};
use crate::spec::{LoadSpec, ModelSpec, SupportKind, TimeFunction};

/// Elements per parallel task of the residual (about 0.5 µs each): fewer would cost more in
/// task hand-over than they save.
const ELEMENTS_PER_TASK: usize = 32;

/// Fewest elements for which the residual is evaluated in parallel. Below, the hand-over to
/// the thread pool (a futex wake-up and a wait, tens of µs per call) costs more than the
/// second core saves: on the 8 × 6 single board (48 elements, ≈ 28 µs sequential) a 2-thread
/// residual made the time stepping 15–100 % slower, whether or not the loop ran inside the
/// pool.
const PARALLEL_RESIDUAL_ELEMENTS: usize = 192;

/// One applied load: its generalized force at factor 1 (constant part, full vector; empty if
/// none), its configuration-dependent edge-moment points, its voltage, and its time function.
#[derive(Debug, Clone, Default)]
pub struct LoadEntry {
    force: Vec<f64>,
    moments: Vec<MomentPoint>,
    voltage: Option<(usize, f64)>,
    time: TimeFunction,
}

/// A probe: a panel point whose displacement is reported.
#[derive(Debug, Clone)]
pub struct Probe {
    /// Name.
    pub name: String,
    /// Element containing the point.
    pub element: usize,
    /// Shape-function values at the point.
    pub values: [f64; SHAPE_COUNT],
    /// Reference position in space \[m\].
    pub reference_m: [f64; 3],
}

/// The immutable model.
#[derive(Debug, Clone)]
pub struct Model {
    mesh: Mesh,
    /// Full index → free index (or FIXED).
    free_of_full: Vec<usize>,
    /// Free index → full index.
    full_of_free: Vec<usize>,
    pattern: SymbolicSparseColMat<usize>,
    /// Per element: (row a, col b) of the 48 × 48 matrix → position in the values (or FIXED).
    element_maps: Vec<Vec<usize>>,
    /// Per hinge spring: the 96 × 96 map.
    spring_maps: Vec<Vec<usize>>,
    /// The full coordinates each hinge spring couples.
    spring_coordinates: Vec<Vec<usize>>,
    mass: SparseMatrix,
    /// The node blocks of M for the products M x (None only if M were not of the form m ⊗ I₃
    /// on whole free nodes, which the assembly and the supports guarantee).
    node_mass: Option<NodeMass>,
    /// Where each node's coordinates sit in the free vector.
    slots: NodeSlots,
    /// Rayleigh coefficients, if damped.
    rayleigh: Option<quell_dynamics::RayleighCoefficients>,
    /// αM + βK₀: the damping matrix of the iteration matrix and of the linearised model.
    damping: Option<SparseMatrix>,
    loads: Vec<LoadEntry>,
    constraints: Vec<ConstraintRow>,
    constraint_jacobian: SparseMatrix,
    springs: Vec<HingeSpring>,
    probes: Vec<Probe>,
    total_mass_kg: f64,
    channel_count: usize,
}

impl Model {
    /// Builds the model: meshes the panels, integrates overlays, applies supports, assembles the
    /// mass matrix and the load vectors.
    ///
    /// # Example
    /// A steel strip 300 × 50 × 2 mm clamped at x = 0, four elements along it, with ν = 0 so
    /// that it bends as an Euler–Bernoulli beam: its mass is ρLbh, and a 0.1 N tip force
    /// deflects it by PL³/(3EI) (the cubic shape functions hold the exact cubic deflection; the
    /// geometric nonlinearity at δ/L ≈ 4e-4 is below 1e-6).
    /// ```
    /// use quell_dynamics::{StaticConfig, solve_static};
    /// use quell_fem::Model;
    /// use quell_fem::laminate::{Elasticity, Material};
    /// use quell_fem::spec::{Edge, LoadSpec, ModelSpec, PanelSpec, ProbeSpec, SupportKind, SupportSpec};
    ///
    /// let (e, rho, l, b, h) = (210e9, 7850.0, 0.3, 0.05, 0.002);
    /// let spec = ModelSpec {
    ///     materials: vec![Material {
    ///         name: "steel".into(),
    ///         elasticity: Elasticity::Isotropic { youngs_modulus_pa: e, poisson_ratio: 0.0 },
    ///         density_kg_m3: rho,
    ///     }],
    ///     panels: vec![PanelSpec {
    ///         name: "strip".into(),
    ///         length_m: l,
    ///         width_m: b,
    ///         thickness_m: h,
    ///         material: 0,
    ///         elements: [4, 1],
    ///         origin_m: [0.0; 3],
    ///         x_axis: [1.0, 0.0, 0.0],
    ///         y_axis: [0.0, 1.0, 0.0],
    ///     }],
    ///     supports: vec![SupportSpec { panel: 0, edge: Edge::XMin, kind: SupportKind::Clamped }],
    ///     probes: vec![ProbeSpec { name: "tip".into(), panel: 0, at_m: [l, b / 2.0] }],
    ///     loads: vec![LoadSpec::EdgeForce { panel: 0, edge: Edge::XMax, force_n: [0.0, 0.0, 0.1] }],
    ///     ..Default::default()
    /// };
    /// let model = Model::build(&spec)?;
    /// assert!((model.total_mass_kg() / (rho * l * b * h) - 1.0).abs() < 1e-12);
    ///
    /// let config = StaticConfig { load_steps: 1, ..Default::default() };
    /// let statics = solve_static(&model, &model.reference_coordinates(), &config)?;
    /// let tip = model.probe_displacement(&statics.q, 0)[2];
    /// let beam = 0.1 * l.powi(3) / (3.0 * e * b * h.powi(3) / 12.0);
    /// assert!((tip / beam - 1.0).abs() < 1e-4, "{tip} m vs {beam} m");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn build(spec: &ModelSpec) -> Result<Self, FemError> {
        let mesh = mesh::build(spec)?;
        let full_dof = mesh.node_count * NODE_DOF;
        let mut fixed = vec![false; full_dof];
        for s in &spec.supports {
            let pm = panel(&mesh, s.panel, "support")?;
            match s.kind {
                SupportKind::Clamped => {
                    for n in pm.edge_nodes(s.edge) {
                        fixed[NODE_DOF * n..NODE_DOF * (n + 1)].fill(true);
                    }
                }
            }
        }
        let mut free_of_full = vec![FIXED; full_dof];
        let mut full_of_free = Vec::new();
        for (k, &f) in fixed.iter().enumerate() {
            if !f {
                free_of_full[k] = full_of_free.len();
                full_of_free.push(k);
            }
        }
        let (constraints, springs) = joints::build(&mesh, &spec.joints)?;
        let mut groups: Vec<Vec<usize>> = mesh
            .elements
            .iter()
            .map(|el| {
                (0..ELEMENT_DOF)
                    .map(|k| NODE_DOF * el.nodes[k / NODE_DOF] + k % NODE_DOF)
                    .collect()
            })
            .collect();
        let spring_coordinates: Vec<Vec<usize>> = springs.iter().map(|s| s.coupling(&mesh)).collect();
        groups.extend(spring_coordinates.iter().cloned());
        let (pattern, mut maps) = pattern::build(&free_of_full, full_of_free.len(), &groups);
        let spring_maps = maps.split_off(mesh.elements.len());
        let n = full_of_free.len();
        let slots = NodeSlots::new(&free_of_full, mesh.node_count);
        let mut model = Self {
            mesh,
            free_of_full,
            full_of_free,
            mass: SparseColMat::new(pattern.clone(), vec![0.0; pattern.row_idx().len()]),
            node_mass: None,
            slots,
            pattern,
            element_maps: maps,
            spring_maps,
            spring_coordinates,
            rayleigh: spec.damping,
            damping: None,
            loads: Vec::new(),
            constraint_jacobian: SparseColMat::try_new_from_triplets(0, n, &[]).expect("empty matrix"),
            constraints,
            springs,
            probes: Vec::new(),
            total_mass_kg: 0.0,
            channel_count: 0,
        };
        model.channel_count = model
            .mesh
            .sections
            .iter()
            .filter_map(|s| s.voltage_channel)
            .map(|c| c + 1)
            .max()
            .unwrap_or(0);
        model.constraint_jacobian = model.assemble_constraint_jacobian();
        model.assemble_mass(spec)?;
        model.add_loads(spec)?;
        model.add_probes(spec)?;
        if let Some(r) = spec.damping {
            let k0 = model.weighted_tangent(&model.reference_coordinates(), 0.0, MatrixWeights::STIFFNESS);
            model.damping = Some(r.matrix(&model.mass, &k0));
        }
        Ok(model)
    }

    fn assemble_constraint_jacobian(&self) -> SparseMatrix {
        let mut triplets = Vec::new();
        for (row, c) in self.constraints.iter().enumerate() {
            for &(k, v) in &c.terms {
                let col = self.free_of_full[k];
                if col != FIXED {
                    triplets.push(faer::sparse::Triplet::new(row, col, v));
                }
            }
        }
        SparseColMat::try_new_from_triplets(self.constraints.len(), self.free_dof(), &triplets)
            .expect("constraint triplets are in range")
    }

    fn assemble_mass(&mut self, spec: &ModelSpec) -> Result<(), FemError> {
        let mut values = vec![0.0; self.pattern.row_idx().len()];
        let mut total = 0.0;
        for (e, el) in self.mesh.elements.iter().enumerate() {
            let m = element::scalar_mass(&el.points, &self.mesh.sections);
            total += el
                .points
                .iter()
                .map(|p| p.weight_m2 * self.mesh.sections[p.section].areal_density_kg_m2)
                .sum::<f64>();
            let map = &self.element_maps[e];
            for i in 0..SHAPE_COUNT {
                for j in 0..SHAPE_COUNT {
                    for c in 0..3 {
                        let pos = map[(3 * i + c) * ELEMENT_DOF + 3 * j + c];
                        if pos != FIXED {
                            values[pos] += m[i][j];
                        }
                    }
                }
            }
        }
        for (k, pmass) in spec.point_masses.iter().enumerate() {
            let what = format!("point_masses[{k}]");
            check_finite(&what, &[pmass.mass_kg])?;
            let pm = panel(&self.mesh, pmass.at.panel, &what)?;
            check_inside(pm, &what, pmass.at.at_m)?;
            let (e, xi, eta) = pm.locate(pmass.at.at_m[0], pmass.at.at_m[1]);
            let [a, b] = self.mesh.elements[e].size_m;
            let n = shape::values(xi, eta, a, b);
            let map = &self.element_maps[e];
            for i in 0..SHAPE_COUNT {
                for j in 0..SHAPE_COUNT {
                    for c in 0..3 {
                        let pos = map[(3 * i + c) * ELEMENT_DOF + 3 * j + c];
                        if pos != FIXED {
                            values[pos] += pmass.mass_kg * n[i] * n[j];
                        }
                    }
                }
            }
            total += pmass.mass_kg;
        }
        self.total_mass_kg = total;
        self.mass = SparseColMat::new(self.pattern.clone(), values);
        self.node_mass = NodeMass::from_matrix(&self.mass);
        Ok(())
    }

    fn add_loads(&mut self, spec: &ModelSpec) -> Result<(), FemError> {
        for (k, load) in spec.loads.iter().enumerate() {
            let what = format!("loads[{k}]");
            let mut entry = LoadEntry {
                time: spec.load_time.get(k).cloned().unwrap_or_default(),
                ..Default::default()
            };
            let mut f = vec![0.0; self.full_dof()];
            match *load {
                LoadSpec::PointForce {
                    panel: p,
                    at_m,
                    force_n,
                } => {
                    check_finite(&what, &force_n)?;
                    let pm = panel(&self.mesh, p, &what)?;
                    check_inside(pm, &what, at_m)?;
                    loads::add_point_force(&self.mesh, p, at_m, force_n, &mut f);
                    entry.force = f;
                }
                LoadSpec::EdgeForce {
                    panel: p,
                    edge,
                    force_n,
                } => {
                    check_finite(&what, &force_n)?;
                    panel(&self.mesh, p, &what)?;
                    loads::add_edge_force(&self.mesh, p, edge, force_n, &mut f);
                    entry.force = f;
                }
                LoadSpec::EdgeMoment {
                    panel: p,
                    edge,
                    moment_n_m,
                } => {
                    check_finite(&what, &[moment_n_m])?;
                    panel(&self.mesh, p, &what)?;
                    entry.moments = loads::edge_moment_points(&self.mesh, p, edge, moment_n_m);
                }
                LoadSpec::Gravity { acceleration_m_s2: g } => {
                    check_finite(&what, &g)?;
                    self.add_gravity(g, spec, &mut f);
                    entry.force = f;
                }
                LoadSpec::Voltage { channel, volts } => {
                    check_finite(&what, &[volts])?;
                    if channel >= self.channel_count {
                        return Err(FemError::BadReference {
                            what,
                            kind: "voltage channel",
                            index: channel,
                            count: self.channel_count,
                        });
                    }
                    entry.voltage = Some((channel, volts));
                }
            }
            self.loads.push(entry);
        }
        Ok(())
    }

    /// f = M q_g with q_g = g on every position coordinate and 0 on the slopes (exact: the
    /// Hermite basis represents a constant field), plus m·g at each point mass.
    fn add_gravity(&self, g: [f64; 3], spec: &ModelSpec, f: &mut [f64]) {
        for pmass in &spec.point_masses {
            let force = g.map(|v| v * pmass.mass_kg);
            loads::add_point_force(&self.mesh, pmass.at.panel, pmass.at.at_m, force, f);
        }
        for el in &self.mesh.elements {
            let m = element::scalar_mass(&el.points, &self.mesh.sections);
            for i in 0..SHAPE_COUNT {
                let row = NODE_DOF * el.nodes[i / 4] + 3 * (i % 4);
                for j in (0..SHAPE_COUNT).filter(|j| j % 4 == 0) {
                    for c in 0..3 {
                        f[row + c] += m[i][j] * g[c];
                    }
                }
            }
        }
    }

    fn add_probes(&mut self, spec: &ModelSpec) -> Result<(), FemError> {
        for (k, p) in spec.probes.iter().enumerate() {
            let what = format!("probes[{k}] \"{}\"", p.name);
            let pm = panel(&self.mesh, p.panel, &what)?;
            check_inside(pm, &what, p.at_m)?;
            let (e, xi, eta) = pm.locate(p.at_m[0], p.at_m[1]);
            let [a, b] = self.mesh.elements[e].size_m;
            self.probes.push(Probe {
                name: p.name.clone(),
                element: e,
                values: shape::values(xi, eta, a, b),
                reference_m: pm.reference_point(p.at_m[0], p.at_m[1]),
            });
        }
        Ok(())
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    /// Number of free coordinates.
    pub fn free_dof(&self) -> usize {
        self.full_of_free.len()
    }
    /// Number of coordinates including fixed ones (12 per node).
    pub fn full_dof(&self) -> usize {
        self.mesh.node_count * NODE_DOF
    }
    /// Free index of a full coordinate, `None` if fixed.
    pub fn free_index(&self, full: usize) -> Option<usize> {
        Some(self.free_of_full[full]).filter(|&k| k != FIXED)
    }
    /// The full index of each free coordinate.
    pub fn full_indices(&self) -> &[usize] {
        &self.full_of_free
    }
    /// Total mass \[kg\].
    pub fn total_mass_kg(&self) -> f64 {
        self.total_mass_kg
    }
    /// The probes.
    pub fn probes(&self) -> &[Probe] {
        &self.probes
    }
    /// The fixed sparsity pattern of every global matrix.
    pub fn pattern(&self) -> &SymbolicSparseColMat<usize> {
        &self.pattern
    }

    /// The reference configuration, free coordinates.
    pub fn reference_coordinates(&self) -> Vec<f64> {
        self.full_of_free
            .iter()
            .map(|&k| self.mesh.reference[k])
            .collect()
    }

    /// All coordinates from the free ones (fixed ones at their reference values).
    pub fn full_coordinates(&self, q: &[f64]) -> Vec<f64> {
        assert_eq!(
            q.len(),
            self.free_dof(),
            "free coordinate vector has the wrong length"
        );
        let mut full = self.mesh.reference.clone();
        for (i, &k) in self.full_of_free.iter().enumerate() {
            full[k] = q[i];
        }
        full
    }

    fn element_coordinates(&self, e: usize, full: &[f64]) -> [f64; ELEMENT_DOF] {
        let nodes = self.mesh.elements[e].nodes;
        std::array::from_fn(|k| full[NODE_DOF * nodes[k / NODE_DOF] + k % NODE_DOF])
    }

    fn scatter_vector(&self, e: usize, f_e: &[f64; ELEMENT_DOF], out_free: &mut [f64]) {
        let nodes = self.mesh.elements[e].nodes;
        for (k, v) in f_e.iter().enumerate() {
            let i = self.free_of_full[NODE_DOF * nodes[k / NODE_DOF] + k % NODE_DOF];
            if i != FIXED {
                out_free[i] += v;
            }
        }
    }

    /// Number of electrical input channels (piezo patches) \[1\].
    pub fn channel_count(&self) -> usize {
        self.channel_count
    }

    /// Zero volts on every channel.
    pub fn zero_volts(&self) -> Vec<f64> {
        vec![0.0; self.channel_count]
    }

    /// y += α M x for free vectors x, y [kg · units of x].
    pub fn mass_mul_add(&self, x: &[f64], alpha: f64, y: &mut [f64]) {
        match &self.node_mass {
            Some(m) => m.mul_add(x, alpha, y),
            None => quell_dynamics::sparse::mul_add(&self.mass, x, alpha, y),
        }
    }

    /// Kinetic energy ½ vᵀ M v at the free velocities `v` \[J\].
    pub fn kinetic_energy(&self, v: &[f64]) -> f64 {
        let mut mv = vec![0.0; v.len()];
        self.mass_mul_add(v, 1.0, &mut mv);
        0.5 * v.iter().zip(&mv).map(|(a, b)| a * b).sum::<f64>()
    }

    /// Strain energy U(q) with no voltage applied \[J\].
    pub fn strain_energy(&self, q: &[f64]) -> f64 {
        self.element_strain_energies(q, &self.zero_volts()).iter().sum()
    }

    /// Electromechanical energy of each element at the channel voltages `volts` \[J\]:
    /// ∫ (½ eᵀGe + (s₀ + V s_V)ᵀe) dA.
    pub fn element_strain_energies(&self, q: &[f64], volts: &[f64]) -> Vec<f64> {
        assert_eq!(volts.len(), self.channel_count, "one voltage per channel");
        assert_eq!(
            q.len(),
            self.free_dof(),
            "free coordinate vector has the wrong length"
        );
        (0..self.mesh.elements.len())
            .map(|e| {
                let q_e = self.slots.gather(&self.mesh, e, q, |k| self.mesh.reference[k]);
                batch::strain_energy(&self.mesh.elements[e].rule, &self.mesh.sections, &q_e, volts)
            })
            .collect()
    }

    /// Elastic (internal) force ∂U/∂q into `out` \[N\]; returns U \[J\].
    ///
    /// Elements are evaluated in parallel and scattered in element order, so the result is
    /// bitwise the same for any number of threads.
    pub fn internal_force(&self, q: &[f64], out: &mut [f64]) -> f64 {
        self.internal_force_at(q, &self.zero_volts(), out)
    }

    /// Internal force ∂U/∂q at the channel voltages `volts` \[V\] into `out` \[N\]; returns U \[J\].
    pub fn internal_force_at(&self, q: &[f64], volts: &[f64], out: &mut [f64]) -> f64 {
        self.element_forces(q, None, volts, out)
    }

    /// Internal force at the channel voltages `volts` plus the Rayleigh damping force
    /// α M v + β K_mat(q) v into `out` \[N\]; returns U \[J\]. The stiffness part is Kelvin–Voigt
    /// strain-rate damping with the current material stiffness, so rigid motions (large
    /// rotations) are not damped; at small amplitude it equals β K₀ v. The elastic and the
    /// Kelvin–Voigt parts share one pass over the elements.
    pub fn internal_and_damping_force(&self, q: &[f64], v: &[f64], volts: &[f64], out: &mut [f64]) -> f64 {
        let Some(r) = self.rayleigh else {
            return self.internal_force_at(q, volts, out);
        };
        let energy = if r.beta_s != 0.0 {
            self.element_forces(q, Some((v, r.beta_s)), volts, out)
        } else {
            self.internal_force_at(q, volts, out)
        };
        if r.alpha_per_s != 0.0 {
            self.mass_mul_add(v, r.alpha_per_s, out);
        }
        energy
    }

    /// Σ_e of the batched element forces (with the Kelvin–Voigt term when `rate` = (v, β) is
    /// given, v free) into `out`; returns U [J]. Elements are scattered in element order
    /// whether they were evaluated in parallel or not, so the result is bitwise the same for
    /// any number of threads.
    fn element_forces(&self, q: &[f64], rate: Option<(&[f64], f64)>, volts: &[f64], out: &mut [f64]) -> f64 {
        assert_eq!(volts.len(), self.channel_count, "one voltage per channel");
        assert_eq!(
            q.len(),
            self.free_dof(),
            "free coordinate vector has the wrong length"
        );
        let reference = |k: usize| self.mesh.reference[k];
        let force = |e: usize| {
            let q_e = self.slots.gather(&self.mesh, e, q, reference);
            let v_e = rate.map(|(v, beta)| (self.slots.gather(&self.mesh, e, v, |_| 0.0), beta));
            let mut f_e = [0.0; ELEMENT_DOF];
            let rule = &self.mesh.elements[e].rule;
            let rate_e = v_e.as_ref().map(|(v, beta)| (v, *beta));
            let u = batch::internal_force(rule, &self.mesh.sections, &q_e, rate_e, volts, &mut f_e);
            (u, f_e)
        };
        out.fill(0.0);
        let mut energy = 0.0;
        let count = self.mesh.elements.len();
        if count < PARALLEL_RESIDUAL_ELEMENTS {
            for e in 0..count {
                let (u, f_e) = force(e);
                energy += u;
                self.slots.scatter(&self.mesh, e, &f_e, out);
            }
        } else {
            let per_element: Vec<(f64, [f64; ELEMENT_DOF])> = (0..count)
                .into_par_iter()
                .with_min_len(ELEMENTS_PER_TASK)
                .map(force)
                .collect();
            for (e, (u, f_e)) in per_element.iter().enumerate() {
                energy += u;
                self.slots.scatter(&self.mesh, e, f_e, out);
            }
        }
        energy
    }

    /// Strain energy ½ φ_eᵀ K_e(q) φ_e of each element for the shape φ (free coordinates) \[J\]:
    /// the modal strain energy when φ is a mass-normalised mode and q the equilibrium.
    pub fn element_quadratic_energies(&self, q: &[f64], phi: &[f64]) -> Vec<f64> {
        let full = self.full_coordinates(q);
        let mut shape = vec![0.0; self.full_dof()];
        for (i, &k) in self.full_of_free.iter().enumerate() {
            shape[k] = phi[i];
        }
        let volts = self.zero_volts();
        (0..self.mesh.elements.len())
            .into_par_iter()
            .map_init(
                || {
                    (
                        Box::<TangentScratch>::default(),
                        Box::new([0.0; ELEMENT_DOF * ELEMENT_DOF]),
                    )
                },
                |(scratch, k_e), e| {
                    let q_e = self.element_coordinates(e, &full);
                    let phi_e = self.element_coordinates(e, &shape);
                    let mut f_e = [0.0; ELEMENT_DOF];
                    let points = &self.mesh.elements[e].points;
                    element::tangent(points, &self.mesh.sections, &q_e, &volts, &mut f_e, k_e, scratch);
                    let mut energy = 0.0;
                    for a in 0..ELEMENT_DOF {
                        let row = &k_e[a * ELEMENT_DOF..(a + 1) * ELEMENT_DOF];
                        energy += phi_e[a] * row.iter().zip(&phi_e).map(|(k, p)| k * p).sum::<f64>();
                    }
                    0.5 * energy
                },
            )
            .collect()
    }

    /// Generalized force per volt of channel `c` at configuration q [N/V]: b = −∂f_int/∂V,
    /// exact for the nonlinear strains (the energy is linear in V, so the difference of the
    /// internal forces at V = 1 and V = 0 is exact up to round-off).
    pub fn channel_force_per_volt(&self, q: &[f64], c: usize) -> Vec<f64> {
        let mut unit = self.zero_volts();
        unit[c] = 1.0;
        let (mut f1, mut f0) = (vec![0.0; self.free_dof()], vec![0.0; self.free_dof()]);
        self.internal_force_at(q, &unit, &mut f1);
        self.internal_force_at(q, &self.zero_volts(), &mut f0);
        f0.iter().zip(&f1).map(|(a, b)| a - b).collect()
    }

    /// Charge collected by channel `c` at configuration q with its electrodes shorted \[C\]:
    /// Q = −∂W/∂V = −∫ s_Vᵀ e(q) dA. By construction ∂Q/∂q equals
    /// [`Model::channel_force_per_volt`] (electromechanical reciprocity).
    pub fn channel_charge(&self, q: &[f64], c: usize) -> f64 {
        let mut unit = self.zero_volts();
        unit[c] = 1.0;
        let zero = self.zero_volts();
        let sections = &self.mesh.sections;
        // Only elements with points on the channel's sections differ between the two voltages.
        let driven = |section: usize| sections[section].voltage_channel == Some(c);
        self.mesh
            .elements
            .iter()
            .enumerate()
            .filter(|(_, el)| el.rule.has_section(driven))
            .map(|(e, el)| {
                let q_e = self.slots.gather(&self.mesh, e, q, |k| self.mesh.reference[k]);
                batch::strain_energy(&el.rule, sections, &q_e, &zero)
                    - batch::strain_energy(&el.rule, sections, &q_e, &unit)
            })
            .sum()
    }

    /// Number of applied loads.
    pub fn load_count(&self) -> usize {
        self.loads.len()
    }

    /// Every load at the same factor `s` (statics).
    pub fn static_load_factors(&self, s: f64) -> Vec<f64> {
        vec![s; self.loads.len()]
    }

    /// Each load's time function at `t_s`, times `gain` (0 switches all loads off).
    pub fn load_factors_at(&self, t_s: f64, gain: f64) -> Vec<f64> {
        self.loads.iter().map(|l| gain * l.time.at(t_s)).collect()
    }

    /// Channel voltages from the voltage loads at the given load factors, plus `extra` \[V\].
    pub fn load_volts(&self, factors: &[f64], extra: Option<&[f64]>) -> Vec<f64> {
        let mut volts = extra.map_or_else(|| self.zero_volts(), <[f64]>::to_vec);
        for (l, w) in self.loads.iter().zip(factors) {
            if let Some((c, v)) = l.voltage {
                volts[c] += w * v;
            }
        }
        volts
    }

    /// Applied force at load factor `s` on every load into `out` (overwrites) \[N\].
    pub fn applied_force(&self, q: &[f64], s: f64, out: &mut [f64]) {
        self.applied_force_with(q, &self.static_load_factors(s), out)
    }

    /// Applied force Σ_l w_l f_l(q) into `out` (overwrites) \[N\]. Voltage loads act through the
    /// internal force instead (see [`Model::load_volts`]).
    pub fn applied_force_with(&self, q: &[f64], factors: &[f64], out: &mut [f64]) {
        assert_eq!(factors.len(), self.loads.len(), "one factor per load");
        out.fill(0.0);
        let mut full = None;
        for (l, &w) in self.loads.iter().zip(factors) {
            if w == 0.0 {
                continue;
            }
            if !l.force.is_empty() {
                for (i, &k) in self.full_of_free.iter().enumerate() {
                    out[i] += w * l.force[k];
                }
            }
            if !l.moments.is_empty() {
                let full = full.get_or_insert_with(|| self.full_coordinates(q));
                for p in &l.moments {
                    let q_e = self.element_coordinates(p.element, full);
                    let mut f_e = [0.0; ELEMENT_DOF];
                    loads::add_moment_force(p, &q_e, w, &mut f_e);
                    self.scatter_vector(p.element, &f_e, out);
                }
            }
        }
    }

    /// `w.stiffness · (∂f_int/∂q − s ∂f_app/∂q) + w.mass · M` on the model's pattern, no voltage.
    pub fn weighted_tangent(&self, q: &[f64], load_factor: f64, w: MatrixWeights) -> SparseMatrix {
        let factors = self.static_load_factors(load_factor);
        self.iteration_matrix_with(q, &[], &self.load_volts(&factors, None), &factors, w)
    }

    /// As [`Model::weighted_tangent`] with the channel voltages `volts` \[V\] instead of those of
    /// the voltage loads.
    pub fn weighted_tangent_at(
        &self,
        q: &[f64],
        volts: &[f64],
        load_factor: f64,
        w: MatrixWeights,
    ) -> SparseMatrix {
        let factors = self.static_load_factors(load_factor);
        self.iteration_matrix_with(q, &[], volts, &factors, w)
    }

    /// `w.stiffness·(∂f/∂q) + w.damping·(∂f/∂v) + w.mass·M` with f = f_int(q, volts) + C v +
    /// hinge springs/dampers − Σ w_l f_l(q): the matrix an implicit integrator iterates with.
    /// `v` may be empty (statics: no hinge damping velocity needed for the matrix).
    pub fn iteration_matrix_with(
        &self,
        q: &[f64],
        v: &[f64],
        volts: &[f64],
        factors: &[f64],
        w: MatrixWeights,
    ) -> SparseMatrix {
        assert_eq!(volts.len(), self.channel_count, "one voltage per channel");
        let _ = v;
        let full = self.full_coordinates(q);
        let mut values = vec![0.0; self.pattern.row_idx().len()];
        if w.stiffness != 0.0 {
            let element_matrices: Vec<Box<ElementMatrix>> = (0..self.mesh.elements.len())
                .into_par_iter()
                .with_min_len(4)
                .map_init(Box::<TangentScratch>::default, |scratch, e| {
                    let q_e = self.element_coordinates(e, &full);
                    let mut f_e = [0.0; ELEMENT_DOF];
                    let mut k_e: Box<ElementMatrix> = Box::new([0.0; ELEMENT_DOF * ELEMENT_DOF]);
                    let points = &self.mesh.elements[e].points;
                    element::tangent(
                        points,
                        &self.mesh.sections,
                        &q_e,
                        volts,
                        &mut f_e,
                        &mut k_e,
                        scratch,
                    );
                    for (l, &lw) in self.loads.iter().zip(factors) {
                        for p in l.moments.iter().filter(|p| p.element == e) {
                            loads::add_moment_jacobian(p, &q_e, -lw, &mut k_e[..]);
                        }
                    }
                    k_e
                })
                .collect();
            for (map, k_e) in self.element_maps.iter().zip(&element_matrices) {
                for (pos, k) in map.iter().zip(k_e.iter()) {
                    if *pos != FIXED {
                        values[*pos] += w.stiffness * k;
                    }
                }
            }
        }
        for (spring, map) in self.springs.iter().zip(&self.spring_maps) {
            let st = spring.state(&full);
            for (pos, m) in map.iter().zip(spring.matrix(&st, w.stiffness, w.damping)) {
                if *pos != FIXED {
                    values[*pos] += m;
                }
            }
        }
        if let Some(c) = &self.damping
            && w.damping != 0.0
        {
            for (val, cv) in values.iter_mut().zip(c.val()) {
                *val += w.damping * cv;
            }
        }
        if w.mass != 0.0 {
            for (val, m) in values.iter_mut().zip(self.mass.val()) {
                *val += w.mass * m;
            }
        }
        SparseColMat::new(self.pattern.clone(), values)
    }

    /// Forces of the hinge springs and dampers (k θ + d θ̇) ∂θ/∂q, added to `out` \[N\].
    pub fn add_hinge_forces(&self, q: &[f64], v: &[f64], out: &mut [f64]) {
        if self.springs.is_empty() {
            return;
        }
        let full = self.full_coordinates(q);
        let mut v_full = vec![0.0; self.full_dof()];
        for (i, &k) in self.full_of_free.iter().enumerate() {
            v_full[k] = v.get(i).copied().unwrap_or(0.0);
        }
        for (spring, coords) in self.springs.iter().zip(&self.spring_coordinates) {
            let st = spring.state(&full);
            let v_local: [f64; 96] = std::array::from_fn(|a| v_full[coords[a]]);
            for (a, f) in spring.force(&st, &v_local).iter().enumerate() {
                let i = self.free_of_full[coords[a]];
                if i != FIXED {
                    out[i] += f;
                }
            }
        }
    }

    /// The Rayleigh coefficients, if the model has damping.
    pub fn rayleigh(&self) -> Option<quell_dynamics::RayleighCoefficients> {
        self.rayleigh
    }

    /// The linearised Rayleigh damping matrix C = αM + βK₀, if the model has damping.
    pub fn damping_matrix(&self) -> Option<&SparseMatrix> {
        self.damping.as_ref()
    }

    /// The hinge springs.
    pub fn hinge_springs(&self) -> &[HingeSpring] {
        &self.springs
    }

    /// Relative rotation θ − θ₀ of each hinge spring at q \[rad\].
    pub fn hinge_angles(&self, q: &[f64]) -> Vec<f64> {
        let full = self.full_coordinates(q);
        self.springs.iter().map(|s| s.state(&full).theta).collect()
    }

    /// Displacement of a probe from the reference \[m\].
    pub fn probe_displacement(&self, q: &[f64], probe: usize) -> [f64; 3] {
        let p = &self.probes[probe];
        let q_e = self
            .slots
            .gather(&self.mesh, p.element, q, |k| self.mesh.reference[k]);
        probe_offset(p, &q_e)
    }

    /// Displacement of a probe from the reference given all coordinates \[m\].
    pub fn probe_displacement_full(&self, full: &[f64], probe: usize) -> [f64; 3] {
        let p = &self.probes[probe];
        probe_offset(p, &self.element_coordinates(p.element, full))
    }
}

/// r(probe) − r₀(probe) from the coordinates of the probe's element [m].
fn probe_offset(p: &Probe, q_e: &[f64; ELEMENT_DOF]) -> [f64; 3] {
    let mut r = [0.0; 3];
    for i in 0..SHAPE_COUNT {
        for c in 0..3 {
            r[c] += p.values[i] * q_e[3 * i + c];
        }
    }
    std::array::from_fn(|c| r[c] - p.reference_m[c])
}

fn panel<'a>(mesh: &'a Mesh, index: usize, what: &str) -> Result<&'a mesh::PanelMesh, FemError> {
    mesh.panels.get(index).ok_or_else(|| FemError::BadReference {
        what: what.to_string(),
        kind: "panel",
        index,
        count: mesh.panels.len(),
    })
}

fn check_finite(what: &str, values: &[f64]) -> Result<(), FemError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(FemError::NotFinite {
            what: what.to_string(),
        })
    }
}

fn check_inside(pm: &mesh::PanelMesh, what: &str, at: [f64; 2]) -> Result<(), FemError> {
    check_finite(what, &at)?;
    if pm.contains(at[0], at[1]) {
        Ok(())
    } else {
        Err(FemError::OutsidePanel {
            what: what.to_string(),
            panel: pm.spec.name.clone(),
            x: at[0],
            y: at[1],
            length: pm.spec.length_m,
            width: pm.spec.width_m,
        })
    }
}
