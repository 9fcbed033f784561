//! The discrete PID of `quell_control` as code for a lab's real-time target: its difference
//! equation at the DAQ rate with the coefficients Quell computes (integrator and derivative
//! filter discretisation, anti-windup, output saturation, rate limit), as a dependency-free
//! C99 source and header with a one-call step function, and as JSON.
//!
//! The recursion (per sample, e = r − y):
//! d = d_gain·(e − e₋₁) + d_pole·d₋₁; pd = kp·e + d; v = pd + i + int_now·e;
//! u = rate_limit(clamp(v, u_min, u_max)); i ← i + (int_now + int_next)·e, plus kb_t·(u − v)
//! with back-calculation, or unchanged (and u recomputed from v = pd + i) with clamping while
//! the output is limited and ki·e pushes it further. This is `quell_control`'s `Pid::update`
//! line by line, so the C step reproduces it to rounding (compile without contracting
//! multiply-adds: `-std=c99` or `-ffp-contract=off`).

use quell_control::controller::{AntiWindup, Derivative, IntegrationMethod, Pid, PidConfig};
use serde::Serialize;

use crate::LiveError;

/// The coefficients of the recursion (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DiscretePid {
    /// Sample time T \[s\].
    pub sample_time_s: f64,
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain [1/s] (for the clamping test ki·e).
    pub ki: f64,
    /// T·ki·b₀ (this sample's share of the integral).
    pub int_now: f64,
    /// T·ki·b₁ (the next sample's share).
    pub int_next: f64,
    /// Derivative gain per error difference.
    pub d_gain: f64,
    /// Derivative filter pole.
    pub d_pole: f64,
    /// Back-calculation gain times T (0: none).
    pub kb_t: f64,
    /// `none`, `back-calculation` or `clamping`.
    pub anti_windup: &'static str,
    /// Lowest output (−∞: none).
    pub u_min: f64,
    /// Highest output (+∞: none).
    pub u_max: f64,
    /// Largest output change per sample (+∞: none).
    pub max_step: f64,
}

fn weights(method: IntegrationMethod) -> (f64, f64) {
    match method {
        IntegrationMethod::ForwardEuler => (0.0, 1.0),
        IntegrationMethod::BackwardEuler => (1.0, 0.0),
        IntegrationMethod::Trapezoidal => (0.5, 0.5),
    }
}

impl DiscretePid {
    /// The coefficients of `config` (validated by building the controller).
    pub fn new(config: &PidConfig) -> Result<Self, LiveError> {
        Pid::new(config).map_err(|e| LiveError::Export(format!("controller: {e}")))?;
        let t = config.sample_time_s;
        let (b0, b1) = weights(config.integrator);
        let (d_gain, d_pole) = match config.derivative {
            Derivative::Filtered { n_rad_s: n, method } => {
                let (f0, f1) = weights(method);
                let lead = 1.0 + n * t * f0;
                (config.gains.kd * n / lead, (1.0 - n * t * f1) / lead)
            }
            Derivative::Ideal => (config.gains.kd / t, 0.0),
        };
        let anti_windup = match config.anti_windup {
            AntiWindup::None => "none",
            AntiWindup::BackCalculation { .. } => "back-calculation",
            AntiWindup::Clamping => "clamping",
        };
        Ok(Self {
            sample_time_s: t,
            kp: config.gains.kp,
            ki: config.gains.ki,
            int_now: t * config.gains.ki * b0,
            int_next: t * config.gains.ki * b1,
            d_gain,
            d_pole,
            kb_t: config.back_calculation_gain_per_s() * t,
            anti_windup,
            u_min: config.limits.min,
            u_max: config.limits.max,
            max_step: config.rate_limit_per_s.map_or(f64::INFINITY, |r| r * t),
        })
    }

    /// The JSON form (infinite limits as `null`).
    pub fn to_json(&self) -> String {
        let finite = |v: f64| v.is_finite().then_some(v);
        serde_json::to_string_pretty(&serde_json::json!({
            "format": "quell discrete PID, version 1",
            "recursion": "e = r - y; d = d_gain*(e - e_prev) + d_pole*d_prev; pd = kp*e + d; \
                          v = pd + i + int_now*e; u = rate_limit(clamp(v, u_min, u_max), max_step); \
                          i += (int_now + int_next)*e, plus kb_t*(u - v) (back-calculation)",
            "sample_time_s": self.sample_time_s,
            "kp": self.kp,
            "ki": self.ki,
            "int_now": self.int_now,
            "int_next": self.int_next,
            "d_gain": self.d_gain,
            "d_pole": self.d_pole,
            "kb_t": self.kb_t,
            "anti_windup": self.anti_windup,
            "u_min": finite(self.u_min),
            "u_max": finite(self.u_max),
            "max_step": finite(self.max_step),
        }))
        .expect("plain numbers serialise")
    }

    /// The C99 header and source for `prefix` (a C identifier, e.g. `quell_pid`): the header
    /// `<prefix>.h` declares the state struct, `<prefix>_reset` and `<prefix>_step`.
    pub fn to_c(&self, prefix: &str) -> Result<(String, String), LiveError> {
        let ok = prefix
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && prefix.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            return Err(LiveError::Export(format!("\"{prefix}\" is not a C identifier")));
        }
        let guard = prefix.to_ascii_uppercase();
        let header = format!(
            "/* {prefix}.h: a discrete PID exported by Quell (`quell export controller`).\n \
             * Call {prefix}_reset once, then {prefix}_step once per sample (T = {t:e} s) with\n \
             * the setpoint and the measurement; it returns the output. C99, no dependencies\n \
             * beyond <math.h>; compile without contracting multiply-adds (-std=c99). */\n\
             #ifndef {guard}_H\n#define {guard}_H\n\n\
             typedef struct {{\n    double integrator;\n    double e_prev;\n    double d_prev;\n    double last;\n}} {prefix}_state;\n\n\
             void {prefix}_reset({prefix}_state *s);\n\
             double {prefix}_step({prefix}_state *s, double setpoint, double measurement);\n\n\
             #endif\n",
            t = self.sample_time_s
        );
        let c = c_literal;
        let windup = match self.anti_windup {
            "back-calculation" => "    next += KB_T * (u - v);\n".to_owned(),
            "clamping" => "    if (limited && KI * e * (v - u) > 0.0) {\n        \
                           v = pd + s->integrator;\n        u = limit(s->last, v, &limited);\n        \
                           next = s->integrator;\n    }\n"
                .to_owned(),
            _ => String::new(),
        };
        let source = format!(
            "/* {prefix}.c: generated by Quell; see {prefix}.h. */\n#include <math.h>\n#include \"{prefix}.h\"\n\n\
             static const double KP = {kp};\nstatic const double KI = {ki};\n\
             static const double INT_NOW = {int_now};\nstatic const double INT_NEXT = {int_next};\n\
             static const double D_GAIN = {d_gain};\nstatic const double D_POLE = {d_pole};\n\
             static const double KB_T = {kb_t};\nstatic const double U_MIN = {u_min};\n\
             static const double U_MAX = {u_max};\nstatic const double MAX_STEP = {max_step};\n\n\
             void {prefix}_reset({prefix}_state *s) {{\n    s->integrator = 0.0;\n    s->e_prev = 0.0;\n    \
             s->d_prev = 0.0;\n    s->last = 0.0;\n}}\n\n\
             /* Saturation, then the rate limit around the last output; *limited is set if either acted. */\n\
             static double limit(double last, double v, int *limited) {{\n    \
             double out = v > U_MAX ? U_MAX : (v < U_MIN ? U_MIN : v);\n    double lo = last - MAX_STEP;\n    \
             double hi = last + MAX_STEP;\n    *limited = out != v;\n    if (out > hi || out < lo) {{\n        \
             out = out < lo ? lo : hi;\n        *limited = 1;\n    }}\n    return out;\n}}\n\n\
             double {prefix}_step({prefix}_state *s, double setpoint, double measurement) {{\n    \
             double e = setpoint - measurement;\n    double d = D_GAIN * (e - s->e_prev) + D_POLE * s->d_prev;\n    \
             double pd = KP * e + d;\n    double v = pd + s->integrator + INT_NOW * e;\n    int limited;\n    \
             double u = limit(s->last, v, &limited);\n    double next = s->integrator + (INT_NOW + INT_NEXT) * e;\n\
             {windup}    (void)KI;\n    (void)KB_T;\n    s->last = u;\n    s->integrator = next;\n    s->e_prev = e;\n    \
             s->d_prev = d;\n    return u;\n}}\n",
            kp = c(self.kp),
            ki = c(self.ki),
            int_now = c(self.int_now),
            int_next = c(self.int_next),
            d_gain = c(self.d_gain),
            d_pole = c(self.d_pole),
            kb_t = c(self.kb_t),
            u_min = c(self.u_min),
            u_max = c(self.u_max),
            max_step = c(self.max_step),
        );
        Ok((header, source))
    }
}

/// A C double literal that reads back to the same bits (`INFINITY` for ±∞).
pub fn c_literal(v: f64) -> String {
    if v == f64::INFINITY {
        "INFINITY".into()
    } else if v == f64::NEG_INFINITY {
        "(-INFINITY)".into()
    } else {
        format!("{v:e}")
    }
}
