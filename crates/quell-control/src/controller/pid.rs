//! Discrete PID controller in Simulink's parallel form
//! C(s) = P + I/s + D·N/(1 + N/s) = P + I/s + D·N·s/(s + N),
//! with Simulink's discretisations of the integrator and of the derivative filter (forward
//! Euler, backward Euler, trapezoidal), an ideal-derivative option (backward difference
//! D·(1 − z⁻¹)/T), output saturation with back-calculation or clamping anti-windup, and an
//! optional output rate limit, and an optional second-order low-pass roll-off R(z) on the
//! error ([`Rolloff`]; the controller is then C(z)·R(z)).
//!
//! With α(z) = T(b₀z + b₁)/(z − 1) the chosen approximation of 1/s ((b₀, b₁) = (0, 1) forward
//! Euler, (1, 0) backward Euler, (½, ½) trapezoidal), the discrete controller is
//! C(z) = P + I·α_I(z) + D·N/(1 + N·α_F(z)), exactly as Simulink's discrete PID block. The
//! back-calculation signal K_b(u_k − v_k) (v the unconstrained output) is integrated by forward
//! Euler for every method, which avoids an algebraic loop.

use super::biquad::Biquad;
use super::output::{OutputLimits, OutputStage, Saturation};
use super::{Controller, Rolloff, check_finite, check_positive};
use crate::error::{ControlError, Result};
use crate::lti::{Domain, TransferFunction};
use serde::{Deserialize, Serialize};

/// Discrete approximation of the integrator 1/s (Simulink's names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegrationMethod {
    /// T/(z − 1) (Simulink's default).
    #[default]
    ForwardEuler,
    /// T·z/(z − 1).
    BackwardEuler,
    /// (T/2)(z + 1)/(z − 1), Tustin.
    Trapezoidal,
}

impl IntegrationMethod {
    /// (b₀, b₁) of α(z) = T(b₀z + b₁)/(z − 1).
    fn weights(self) -> (f64, f64) {
        match self {
            Self::ForwardEuler => (0.0, 1.0),
            Self::BackwardEuler => (1.0, 0.0),
            Self::Trapezoidal => (0.5, 0.5),
        }
    }
}

/// Derivative term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Derivative {
    /// D·N/(1 + N·α(z)) with filter coefficient N [rad/s] (Simulink default N = 100).
    Filtered {
        /// Filter coefficient N [rad/s], > 0; with forward Euler N·T < 2 for a stable filter.
        n_rad_s: f64,
        /// Approximation of 1/s inside the filter.
        method: IntegrationMethod,
    },
    /// N → ∞: the backward difference D·(e_k − e_{k−1})/T.
    Ideal,
}

/// Integrator anti-windup when the output saturates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AntiWindup {
    /// None: the integrator keeps integrating the error.
    None,
    /// Back-calculation: the integrator input gets K_b·(u − v) added, u the applied and v the
    /// unconstrained output (inactive without an integral term). `gain_per_s: None` uses Åström & Hägglund's tracking time
    /// T_t = √(T_i·T_d), i.e. K_b = 1/T_t = √(|I/D|), or K_b = |I/P| (T_t = T_i) without a
    /// derivative, or K_b = 1 s⁻¹ (Simulink's default) when neither rule applies.
    BackCalculation {
        /// Back-calculation gain K_b [1/s]; 0 ≤ K_b·T < 2.
        gain_per_s: Option<f64>,
    },
    /// Clamping (conditional integration): the sample's integration is skipped while the
    /// output is limited and I·e pushes it further into the limit.
    Clamping,
}

/// The three gains of the parallel-form PID P + I/s + D·N·s/(s + N), the one type for PID
/// gains from the scenario to the report. The units are those of the loop's signals per unit
/// of the error: in the paper's loop (laser displacement in mm in, DAQ command in V out)
/// K_p [V/mm], K_i [V/(mm·s)], K_d [V·s/mm]; for a dimensionless loop P \[1\], I [1/s], D \[s\].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PidGains {
    /// Proportional gain K_p (paper's loop: [V/mm]).
    pub kp: f64,
    /// Integral gain K_i (paper's loop: [V/(mm·s)]).
    pub ki: f64,
    /// Derivative gain K_d (paper's loop: [V·s/mm]).
    pub kd: f64,
}

impl PidGains {
    /// The gains (K_p, K_i, K_d).
    pub const fn new(kp: f64, ki: f64, kd: f64) -> Self {
        Self { kp, ki, kd }
    }

    /// [K_p, K_i, K_d], the order of every gain triple (the GA's genes, the summary's arrays).
    pub const fn to_array(self) -> [f64; 3] {
        [self.kp, self.ki, self.kd]
    }

    /// The gains from [K_p, K_i, K_d].
    pub const fn from_array([kp, ki, kd]: [f64; 3]) -> Self {
        Self { kp, ki, kd }
    }

    /// Serializes the gains as the array [K_p, K_i, K_d] (for `#[serde(serialize_with)]`
    /// where a format keeps the triple form).
    pub fn serialize_array<S: serde::Serializer>(
        gains: &Self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        gains.to_array().serialize(serializer)
    }
}

/// Plain configuration of a [`Pid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidConfig {
    /// K_p, K_i, K_d.
    pub gains: PidGains,
    /// Derivative filter or ideal derivative.
    pub derivative: Derivative,
    /// Approximation of the integrator.
    pub integrator: IntegrationMethod,
    /// Sample time T \[s\].
    pub sample_time_s: f64,
    /// Output saturation.
    pub limits: OutputLimits,
    /// Largest output rate |du/dt| [unit/s]; `None` for no limit.
    pub rate_limit_per_s: Option<f64>,
    /// Anti-windup scheme (active only with finite limits or a rate limit).
    pub anti_windup: AntiWindup,
    /// Low-pass roll-off on the error ahead of the PID; `None` (the default): the plain PID.
    pub rolloff: Option<Rolloff>,
}

impl PidConfig {
    /// Gains with Simulink's defaults: N = 100 rad/s, forward Euler for integrator and filter,
    /// no limits, back-calculation anti-windup with the default gain rule.
    pub fn new(gains: PidGains, sample_time_s: f64) -> Self {
        Self {
            gains,
            derivative: Derivative::Filtered {
                n_rad_s: 100.0,
                method: IntegrationMethod::ForwardEuler,
            },
            integrator: IntegrationMethod::ForwardEuler,
            sample_time_s,
            limits: OutputLimits::UNLIMITED,
            rate_limit_per_s: None,
            anti_windup: AntiWindup::BackCalculation { gain_per_s: None },
            rolloff: None,
        }
    }

    /// The gains with filter coefficient N [rad/s] and trapezoidal (Tustin) integrator and
    /// filter at sample time T \[s\], no limits (the tuner's and the rig's PID).
    pub fn trapezoidal(gains: PidGains, n_rad_s: f64, sample_time_s: f64) -> Self {
        Self {
            integrator: IntegrationMethod::Trapezoidal,
            derivative: Derivative::Filtered {
                n_rad_s,
                method: IntegrationMethod::Trapezoidal,
            },
            ..Self::new(gains, sample_time_s)
        }
    }

    /// This configuration with other gains.
    pub fn with_gains(&self, gains: PidGains) -> Self {
        Self { gains, ..*self }
    }

    /// The continuous controller P + I/s + D·N·s/(s + N) (or P + I/s + D·s if ideal), times
    /// R(s) with a roll-off.
    pub fn continuous_tf(&self) -> Result<TransferFunction> {
        let pid = self.continuous_pid_tf()?;
        match &self.rolloff {
            Some(r) => pid.series(&r.continuous_tf()?),
            None => Ok(pid),
        }
    }

    fn continuous_pid_tf(&self) -> Result<TransferFunction> {
        let c = Domain::Continuous;
        let mut tf = TransferFunction::gain(self.gains.kp, c)?;
        if self.gains.ki != 0.0 {
            tf = tf.parallel(&TransferFunction::new(vec![self.gains.ki], vec![1.0, 0.0], c)?)?;
        }
        if self.gains.kd != 0.0 {
            let d = match self.derivative {
                Derivative::Filtered { n_rad_s, .. } => {
                    TransferFunction::new(vec![self.gains.kd * n_rad_s, 0.0], vec![1.0, n_rad_s], c)?
                }
                Derivative::Ideal => TransferFunction::new(vec![self.gains.kd, 0.0], vec![1.0], c)?,
            };
            tf = tf.parallel(&d)?;
        }
        Ok(tf)
    }

    /// The discrete controller C(z) = P + I·α_I(z) + D·N/(1 + N·α_F(z)) that the recursion
    /// implements while no limit is active, times R(z) with a roll-off.
    pub fn discrete_tf(&self) -> Result<TransferFunction> {
        let pid = self.discrete_pid_tf()?;
        match &self.rolloff {
            Some(r) => pid.series(&r.discrete_tf(self.sample_time_s)?),
            None => Ok(pid),
        }
    }

    fn discrete_pid_tf(&self) -> Result<TransferFunction> {
        let t = self.sample_time_s;
        let z = Domain::discrete(t)?;
        let mut tf = TransferFunction::gain(self.gains.kp, z)?;
        if self.gains.ki != 0.0 {
            let (b0, b1) = self.integrator.weights();
            tf = tf.parallel(&TransferFunction::new(
                vec![self.gains.ki * t * b0, self.gains.ki * t * b1],
                vec![1.0, -1.0],
                z,
            )?)?;
        }
        if self.gains.kd != 0.0 {
            let d = match self.derivative {
                Derivative::Filtered { n_rad_s: n, method } => {
                    let (b0, b1) = method.weights();
                    TransferFunction::new(
                        vec![self.gains.kd * n, -self.gains.kd * n],
                        vec![1.0 + n * t * b0, n * t * b1 - 1.0],
                        z,
                    )?
                }
                Derivative::Ideal => {
                    TransferFunction::new(vec![self.gains.kd / t, -self.gains.kd / t], vec![1.0, 0.0], z)?
                }
            };
            tf = tf.parallel(&d)?;
        }
        Ok(tf)
    }

    /// The back-calculation gain K_b [1/s] this configuration uses (0 without back-calculation
    /// or without an integral term).
    pub fn back_calculation_gain_per_s(&self) -> f64 {
        match self.anti_windup {
            _ if self.gains.ki == 0.0 => 0.0,
            AntiWindup::BackCalculation { gain_per_s: Some(kb) } => kb,
            AntiWindup::BackCalculation { gain_per_s: None } => {
                let (p, i, d) = (self.gains.kp.abs(), self.gains.ki.abs(), self.gains.kd.abs());
                if i > 0.0 && d > 0.0 {
                    (i / d).sqrt()
                } else if i > 0.0 && p > 0.0 {
                    i / p
                } else {
                    1.0
                }
            }
            _ => 0.0,
        }
    }

    fn validate(&self) -> Result<()> {
        check_finite("proportional gain P", self.gains.kp)?;
        check_finite("integral gain I [1/s]", self.gains.ki)?;
        check_finite("derivative gain D [s]", self.gains.kd)?;
        check_positive("sample time [s]", self.sample_time_s)?;
        if let Derivative::Filtered { n_rad_s, method } = self.derivative {
            check_positive("derivative filter coefficient N [rad/s]", n_rad_s)?;
            if method == IntegrationMethod::ForwardEuler && n_rad_s * self.sample_time_s >= 2.0 {
                return Err(ControlError::InvalidParameter {
                    name: "derivative filter coefficient N [rad/s]",
                    value: n_rad_s,
                    reason: "forward Euler needs N·T < 2 for a stable filter",
                });
            }
        }
        if let Some(r) = &self.rolloff {
            r.validate(self.sample_time_s)?;
        }
        let kb = self.back_calculation_gain_per_s();
        if !(kb.is_finite() && kb >= 0.0 && kb * self.sample_time_s < 2.0) {
            return Err(ControlError::InvalidParameter {
                name: "back-calculation gain K_b [1/s]",
                value: kb,
                reason: "needs 0 ≤ K_b·T < 2",
            });
        }
        Ok(())
    }
}

/// Discrete PID controller (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    config: PidConfig,
    /// Integrator weights T·I·b₀ (current sample) and T·I·b₁ (next sample).
    int_now: f64,
    int_next: f64,
    /// d_k = d_gain·(e_k − e_{k−1}) + d_pole·d_{k−1}.
    d_gain: f64,
    d_pole: f64,
    kb_t: f64,
    integrator: f64,
    e_prev: f64,
    d_prev: f64,
    rolloff: Option<Biquad>,
    stage: OutputStage,
}

impl Pid {
    /// A controller in its reset state.
    pub fn new(config: &PidConfig) -> Result<Self> {
        config.validate()?;
        let t = config.sample_time_s;
        let (b0, b1) = config.integrator.weights();
        let (d_gain, d_pole) = match config.derivative {
            Derivative::Filtered { n_rad_s: n, method } => {
                let (f0, f1) = method.weights();
                let lead = 1.0 + n * t * f0;
                (config.gains.kd * n / lead, (1.0 - n * t * f1) / lead)
            }
            Derivative::Ideal => (config.gains.kd / t, 0.0),
        };
        Ok(Self {
            config: *config,
            int_now: t * config.gains.ki * b0,
            int_next: t * config.gains.ki * b1,
            d_gain,
            d_pole,
            kb_t: config.back_calculation_gain_per_s() * t,
            integrator: 0.0,
            e_prev: 0.0,
            d_prev: 0.0,
            rolloff: config.rolloff.map(|r| r.biquad(t)),
            stage: OutputStage::new(config.limits, config.rate_limit_per_s, t)?,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PidConfig {
        &self.config
    }

    /// Current integrator state (the integral term's contribution to the next output before
    /// this sample's increment).
    pub fn integrator_state(&self) -> f64 {
        self.integrator
    }
}

impl Controller for Pid {
    fn sample_time_s(&self) -> f64 {
        self.config.sample_time_s
    }

    fn reset(&mut self) {
        self.integrator = 0.0;
        self.e_prev = 0.0;
        self.d_prev = 0.0;
        if let Some(r) = &mut self.rolloff {
            r.reset();
        }
        self.stage.reset();
    }

    fn update(&mut self, setpoint: f64, measurement: f64) -> f64 {
        let raw = setpoint - measurement;
        let e = match &mut self.rolloff {
            Some(r) => r.step(raw),
            None => raw,
        };
        let d = self.d_gain * (e - self.e_prev) + self.d_pole * self.d_prev;
        let pd = self.config.gains.kp * e + d;
        let mut unconstrained = pd + self.integrator + self.int_now * e;
        let (mut u, mut state) = self.stage.limit(unconstrained);
        let mut next = self.integrator + (self.int_now + self.int_next) * e;
        match self.config.anti_windup {
            AntiWindup::None => {}
            AntiWindup::BackCalculation { .. } => next += self.kb_t * (u - unconstrained),
            AntiWindup::Clamping => {
                let push = self.config.gains.ki * e;
                let excess = unconstrained - u;
                if state.is_saturated() && push * excess > 0.0 {
                    unconstrained = pd + self.integrator;
                    (u, state) = self.stage.limit(unconstrained);
                    next = self.integrator;
                }
            }
        }
        self.stage.commit(u, state);
        self.integrator = next;
        self.e_prev = e;
        self.d_prev = d;
        u
    }

    fn saturation(&self) -> Saturation {
        self.stage.state()
    }

    fn last_output(&self) -> f64 {
        self.stage.last()
    }
}
