//! Tuning of the rig's PID, as in the paper's sections 3.2 and 3.4: the initial PID from a
//! simulated free decay (identify ζ, f and H(s), then a phase-margin design on H(s)), and the
//! genetic algorithm of Fig. 16 that tunes K_p, K_i, K_d on the rig itself (sensor, DAQ,
//! delay, amplifier window) over the free-vibration test. The objective is ours
//! ([`PidObjective`]: the free decay, the sine and noise residuals, the closed-loop guard,
//! over one plant or a set of sampled plants); the GA is a small deterministic real-coded GA whose random draws all
//! happen on the calling thread, one ChaCha stream per generation, while the candidates are
//! evaluated in parallel with rayon on cloned rigs, so the result is bitwise the same for any
//! number of threads.

mod bounds;
mod continued;
mod ga;
mod guard;
mod initial;
mod objective;

pub use bounds::{GainBounds, SearchScale};
pub use ga::{GaConfig, GaResult, GenerationStats, tune_pid_ga};
pub use guard::{GuardScore, LoopGuard, LoopLimits};
pub use initial::{CrossoverCap, IdentifiedMode, InitialPid, InitialPidConfig, initial_pid};
pub use objective::{
    Aggregate, Objective, ObjectiveConfig, ObjectiveValue, ObjectiveWeights, PidObjective, TuningPlant,
    TuningTests,
};
