//! The test protocol of the paper's section 3.4, run on a [`Rig`](crate::rig::Rig): the free-vibration test
//! (excite at the first frequency for whole cycles, release, record the decay), the sine
//! disturbance test and the band-limited noise disturbance test, each with a controller or
//! none; the recorded time series ([`TestRecord`]) and the metrics computed from them
//! ([`metrics`]). Control runs from t = 0 in the sine and noise tests and from the release in
//! the free test (the initial vibration is then the same for every controller; the controller
//! tracks the signal with its output gated off before the release, see [`TestKind::Free`]).

pub mod metrics;
mod record;
mod test;
pub(crate) use test::exciter_drive;

pub use metrics::{
    Comparison, FirstModePeak, MetricsConfig, ResidualMetric, SETTLING_DEFINITION, SettlingMetric, Spectra,
    TestMetrics, compare, evaluate, settling_at_release, spectra,
};
pub use record::TestRecord;
pub use test::{Released, TestKind, excite_free, run_test};
