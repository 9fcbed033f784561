//! The exported C controller against Quell's own `Pid` on a recorded input: the uncontrolled
//! free decay of the synthetic rig (its laser record in mm, with the probe's noise), plus a
//! step that drives the output into its saturation and rate limit. The C source is compiled
//! by the machine's `cc`; every output must equal `Pid::update`'s to 1e-12.

use std::path::PathBuf;
use std::process::Command;

use quell_control::controller::{
    AntiWindup, Controller, Derivative, IntegrationMethod, OutputLimits, Pid, PidConfig, PidGains,
};
use quell_live::export::controller::DiscretePid;
use quell_rig::protocol::{TestKind, run_test};

mod common;

fn recorded_input() -> Vec<f64> {
    let test = TestKind::Free {
        excite_cycles: 4,
        record_s: 1.5,
    };
    let mut y = run_test(&mut common::rig(), &test, None).unwrap().measurement_mm;
    y.extend((0..300).map(|k| if k < 150 { 40.0 } else { -40.0 }));
    y
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quell-export-c-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const DRIVER: &str = r#"#include <stdio.h>
#include "quell_pid.h"
int main(void) {
    quell_pid_state s;
    double y;
    quell_pid_reset(&s);
    while (scanf("%lf", &y) == 1) printf("%.17g\n", quell_pid_step(&s, 0.0, y));
    return 0;
}
"#;

fn check(config: PidConfig, name: &str) {
    let dir = scratch(name);
    let (header, source) = DiscretePid::new(&config).unwrap().to_c("quell_pid").unwrap();
    std::fs::write(dir.join("quell_pid.h"), header).unwrap();
    std::fs::write(dir.join("quell_pid.c"), source).unwrap();
    std::fs::write(dir.join("driver.c"), DRIVER).unwrap();
    let input = recorded_input();
    let text: String = input.iter().map(|v| format!("{v:e}\n")).collect();
    std::fs::write(dir.join("input.txt"), text).unwrap();
    let status = Command::new("cc")
        .current_dir(&dir)
        .args([
            "-std=c99",
            "-O2",
            "-Wall",
            "-Werror",
            "-o",
            "driver",
            "driver.c",
            "quell_pid.c",
            "-lm",
        ])
        .status()
        .unwrap();
    assert!(status.success(), "cc failed");
    let output = Command::new("sh")
        .current_dir(&dir)
        .args(["-c", "./driver < input.txt"])
        .output()
        .unwrap();
    assert!(output.status.success());
    let c_out: Vec<f64> = String::from_utf8(output.stdout)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    let mut pid = Pid::new(&config).unwrap();
    let rust_out: Vec<f64> = input.iter().map(|&y| pid.update(0.0, y)).collect();
    assert_eq!(c_out.len(), rust_out.len());
    let worst = c_out
        .iter()
        .zip(&rust_out)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst <= 1e-12, "{name}: largest difference {worst:e}");
    let limited = rust_out.iter().filter(|u| u.abs() >= 2.999).count();
    assert!(
        limited > 10 || config.limits.is_unlimited(),
        "{name}: the limits were exercised"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_studys_pid_form_with_saturation_and_slew() {
    let mut config = PidConfig::trapezoidal(PidGains::new(1.5, 20.0, 0.04), 150.0, 1e-3);
    config.limits = OutputLimits::symmetric(3.0).unwrap();
    config.anti_windup = AntiWindup::BackCalculation { gain_per_s: None };
    config.rate_limit_per_s = Some(400.0);
    check(config, "trapezoidal");
}

#[test]
fn forward_euler_ideal_derivative_and_clamping() {
    let mut config = PidConfig::new(PidGains::new(0.8, 35.0, 0.01), 1e-3);
    config.integrator = IntegrationMethod::ForwardEuler;
    config.derivative = Derivative::Ideal;
    config.limits = OutputLimits::new(-3.0, 3.0).unwrap();
    config.anti_windup = AntiWindup::Clamping;
    check(config, "clamping");
}

#[test]
fn unlimited_backward_euler() {
    let mut config = PidConfig::new(PidGains::new(0.5, 2.0, 0.02), 1e-3);
    config.integrator = IntegrationMethod::BackwardEuler;
    config.derivative = Derivative::Filtered {
        n_rad_s: 80.0,
        method: IntegrationMethod::BackwardEuler,
    };
    config.anti_windup = AntiWindup::None;
    check(config, "unlimited");
}
