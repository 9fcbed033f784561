//! Cost of the building blocks the GA tuner calls many times: one PID update, a 3 s sampled
//! closed loop of H_D at 1 kHz, and the phase-margin tuner on H_D.

use criterion::{Criterion, criterion_group, criterion_main};
use quell_control::controller::{Controller, Pid, PidConfig, PidGains};
use quell_control::lti::TransferFunction;
use quell_control::sim::{SampledPlant, simulate_loop};
use quell_control::tune::{PidTuneConfig, tune_pid};
use std::hint::black_box;

fn h_d() -> TransferFunction {
    TransferFunction::continuous(vec![13.528], vec![1.0, 0.241, 13.528]).expect("valid plant")
}

fn benches(c: &mut Criterion) {
    let config = PidConfig::new(PidGains::new(0.424, 0.724, 0.512), 1e-3);
    let mut pid = Pid::new(&config).expect("valid PID");
    c.bench_function("pid_update", |b| {
        b.iter(|| black_box(pid.update(black_box(1.0), black_box(0.3))))
    });

    let plant = h_d().to_ss().expect("proper");
    let setpoint = vec![1.0; 3000];
    c.bench_function("closed_loop_3s_at_1khz", |b| {
        b.iter(|| {
            let mut p = SampledPlant::new(&plant, 1e-3).expect("plant");
            let mut pid = Pid::new(&config).expect("valid PID");
            black_box(simulate_loop(&mut p, &mut pid, &setpoint).expect("finite"))
        })
    });

    c.bench_function("tune_pid_h_d", |b| {
        b.iter(|| black_box(tune_pid(&h_d(), &PidTuneConfig::default()).expect("feasible")))
    });
}

criterion_group!(group, benches);
criterion_main!(group);
