//! Time-domain settings as plain data: structural [`Damping`], the [`Simulation`] (duration,
//! step, generalized-α spectral radius, initial condition) and the [`TimeFunction`] that scales
//! a load in time.

use std::f64::consts::TAU;

use quell_dynamics::{DynamicsError, IntegratorConfig, RayleighCoefficients};

/// Structural damping of the FE model.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Damping {
    /// No structural damping (the default).
    #[default]
    None,
    /// Rayleigh damping C = αM + βK set by a damping ratio at one frequency.
    RayleighRatio {
        /// Target damping ratio ζ in (0, 1).
        zeta: f64,
        /// Frequency where ζ is met \[Hz\], > 0.
        frequency_hz: f64,
        /// How ζ is split between the mass and stiffness terms.
        split: RayleighSplit,
    },
    /// Rayleigh damping C = αM + βK with explicit coefficients.
    RayleighCoefficients {
        /// Mass-proportional coefficient α \[1/s\], ≥ 0.
        alpha_per_s: f64,
        /// Stiffness-proportional coefficient β \[s\], ≥ 0.
        beta_s: f64,
    },
    /// Classical modal damping: mode i (1-based, of the model the study puts on the rig) gets
    /// `zeta_per_mode[i − 1]`, the modes beyond the list its last entry (`zeta = ζ` in a
    /// scenario file is the one-entry list). Applied by the study (`quell run`, `quell demo`)
    /// to its full and reduced models; each ratio in [0, 1), at least one.
    Modal {
        /// Damping ratio per mode from the first \[1\].
        zeta_per_mode: Vec<f64>,
    },
}

impl Damping {
    /// The damping ratio of mode `index` (0-based) of natural frequency `omega_rad_s` \[rad/s\]
    /// (> 0): α/(2ω) + βω/2 for Rayleigh damping, the list's entry (or its last) for modal
    /// damping, `None` without damping.
    pub fn mode_ratio(&self, index: usize, omega_rad_s: f64) -> Option<f64> {
        match self {
            Damping::Modal { zeta_per_mode } => zeta_per_mode.get(index).or(zeta_per_mode.last()).copied(),
            _ => self
                .rayleigh_coefficients()
                .map(|[alpha, beta]| alpha / (2.0 * omega_rad_s) + beta * omega_rad_s / 2.0),
        }
    }

    /// The Rayleigh coefficients [α \[1/s\], β \[s\]], or `None` without Rayleigh damping (see
    /// [`Damping::rayleigh`]).
    pub fn rayleigh_coefficients(&self) -> Option<[f64; 2]> {
        self.rayleigh().ok().flatten().map(|c| [c.alpha_per_s, c.beta_s])
    }

    /// The Rayleigh coefficients by `quell_dynamics`' own constructors, or `None` without
    /// Rayleigh damping. With ω = 2πf, the mass-and-stiffness split gives α = ζω, β = ζ/ω and
    /// the stiffness split α = 0, β = 2ζ/ω; either way ζ(ω) = α/(2ω) + βω/2 equals ζ at f. An
    /// error only for a frequency that is not positive and finite, which a validated scenario
    /// never has.
    pub fn rayleigh(&self) -> Result<Option<RayleighCoefficients>, DynamicsError> {
        Ok(match *self {
            Damping::None | Damping::Modal { .. } => None,
            Damping::RayleighRatio {
                zeta,
                frequency_hz,
                split,
            } => {
                let omega = TAU * frequency_hz;
                Some(match split {
                    RayleighSplit::MassAndStiffness => RayleighCoefficients::from_ratio_split(zeta, omega)?,
                    RayleighSplit::Stiffness => RayleighCoefficients::from_ratio_stiffness_only(zeta, omega)?,
                })
            }
            Damping::RayleighCoefficients { alpha_per_s, beta_s } => {
                Some(RayleighCoefficients::new(alpha_per_s, beta_s))
            }
        })
    }
}

/// How a target damping ratio is split between the Rayleigh terms.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum RayleighSplit {
    /// Half from each term: α = ζω, β = ζ/ω (the default).
    #[default]
    MassAndStiffness,
    /// All from the stiffness term: α = 0, β = 2ζ/ω.
    Stiffness,
}

/// Settings of a time simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Simulation {
    /// Simulated time \[s\], > 0.
    pub duration_s: f64,
    /// Output (sampling) time step \[s\], in (0, `duration_s`] (default: the integrator's step,
    /// 1 ms, the DAQ's sampling period).
    pub dt_s: f64,
    /// Spectral radius at infinite frequency of the generalized-α integrator, in [0, 1]
    /// (default: the integrator's, 0.9).
    pub rho_inf: f64,
    /// Integrator steps per output step, ≥ 1 (default: the integrator's, 1).
    pub substeps: usize,
    /// The state at t = 0.
    pub initial: InitialCondition,
}

impl Simulation {
    /// Default mode number of [`InitialCondition::Mode`].
    pub const DEFAULT_MODE: usize = 1;

    /// Defaults for every key but the duration: the step, ρ∞ and substeps of
    /// `quell_dynamics::IntegratorConfig::default`, starting at rest.
    pub fn with_duration(duration_s: f64) -> Self {
        let integrator = IntegratorConfig::default();
        Self {
            duration_s,
            dt_s: integrator.step_s,
            rho_inf: integrator.rho_inf,
            substeps: integrator.substeps,
            initial: InitialCondition::Rest,
        }
    }
}

/// The state a simulation starts from.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum InitialCondition {
    /// The undeformed reference configuration at rest (the default).
    #[default]
    Rest,
    /// At rest in the static equilibrium under the mechanical loads, which are removed at t = 0
    /// (a free decay).
    Release,
    /// The reference configuration with the velocity field of one vibration mode.
    Mode {
        /// Mode number, 1 = lowest, at most `analysis.modes` (default 1).
        mode: usize,
        /// Largest velocity of the scaled mode shape \[m/s\], > 0.
        velocity_m_s: f64,
    },
}

/// A dimensionless factor f(t) multiplying a load: the model's own description (constant,
/// step, sine, table), read from a load's `time` table.
pub use quell_fem::time_function::TimeFunction;
