//! Discrete-time SISO controllers behind one trait, [`Controller`], plus the shared output
//! stage (saturation and rate limit). Every controller is `Clone + Send`, built from a plain
//! config struct, and allocation-free in [`Controller::update`], so many candidates can be
//! simulated in parallel.

mod biquad;
mod filter_law;
mod output;
mod pid;
mod ppf;
mod rolloff;
mod velocity;

pub use filter_law::{FilterConfig, FilterLaw};
pub use output::{OutputLimits, OutputStage, Saturation};
pub use pid::{AntiWindup, Derivative, IntegrationMethod, Pid, PidConfig, PidGains};
pub use ppf::{Ppf, PpfConfig};
pub use rolloff::Rolloff;
pub use velocity::{VelocityFeedback, VelocityFeedbackConfig};

/// A discrete-time single-input single-output controller running at a fixed sample time T.
///
/// At every sample k the caller passes the setpoint r_k and the measurement y_k and applies the
/// returned u_k over [kT, (k+1)T) (zero-order hold, no computational delay). The
/// implementations in this crate are also `Clone` (copy a tuned controller per simulation). Each
/// implementation documents its control law in terms of r and y; PID acts on the error
/// e = r − y, the vibration regulators (PPF, velocity feedback) on the deviation y − r.
pub trait Controller: Send {
    /// Sample time T \[s\].
    fn sample_time_s(&self) -> f64;
    /// Returns every internal state (integrators, filters, last output) to zero.
    fn reset(&mut self);
    /// One sample: consumes r_k and y_k, returns the applied (limited) output u_k.
    fn update(&mut self, setpoint: f64, measurement: f64) -> f64;
    /// Whether the output returned by the last [`update`](Controller::update) was limited.
    fn saturation(&self) -> Saturation;
    /// The output returned by the last update (0 after a reset).
    fn last_output(&self) -> f64;
}

pub(crate) fn check_positive(name: &'static str, value: f64) -> crate::error::Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(crate::error::ControlError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// `Ok` if the frequency `w_rad_s` is finite, > 0 and below the Nyquist frequency π/T of the
/// sample time `t_s` \[s\].
pub(crate) fn check_below_nyquist(name: &'static str, w_rad_s: f64, t_s: f64) -> crate::error::Result<()> {
    check_positive(name, w_rad_s)?;
    if w_rad_s * t_s >= std::f64::consts::PI {
        return Err(crate::error::ControlError::InvalidParameter {
            name,
            value: w_rad_s,
            reason: "must be below the Nyquist frequency π/T",
        });
    }
    Ok(())
}

pub(crate) fn check_finite(name: &'static str, value: f64) -> crate::error::Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(crate::error::ControlError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}
