"""The study's closed loop rebuilt in python-control (an independent LTI toolbox) from Quell's
exported pieces: the rig's reduced model (``reduced(about="bias")``) discretised by
python-control's own ZOH, the tuned PID of ``run_study`` as a continuous transfer function
Kp + Ki/s + Kd·N·s/(s + N) discretised by python-control's Tustin (the study's trapezoidal
integrator and filter), the DAQ's one-sample delay z⁻¹, the amplifier gain and polarity.

The rig's nonlinear parts (laser noise and 16-bit quantisation, the DAQ output's quantisation)
act on the recorded trajectory as known signals, so they enter the python-control loop as
exogenous inputs taken from the record: the measurement error (feedback − 1000·true
displacement) [mm] and the drive error (actuator volts − polarity·gain·delayed command) [V],
with the exciter's volts. Driven by them, the python-control loop must reproduce the study's
own record of the tuned PID's free test: the true displacement and the controller's command
within 1e-6 of their largest magnitude (the issue's criterion). The free test's bumpless
engagement (the PID tracks the excitation with its output gated off) enters as a third known
signal, computed by python-control from the PID alone."""

from __future__ import annotations

import numpy as np
import pytest

import quell

import control  # python-control: installed by ./test (requirements-test.txt)


@pytest.fixture(scope="module")
def study():
    board = quell.Scenario.embedded("single-board")
    result = quell.run_study(board, confirm=False, progress=False)
    rig_model = result.summary["rig_model"]
    plant = board.reduced(modes=len(rig_model["frequencies_hz"]), about="bias")
    return result, plant


def test_the_bias_model_is_the_studys_rig_model(study):
    result, plant = study
    want = result.summary["rig_model"]
    np.testing.assert_allclose(plant.frequencies_hz, want["frequencies_hz"], rtol=1e-12)
    np.testing.assert_allclose(plant.damping_ratios, want["damping_ratios"], rtol=1e-12)


def test_python_control_loop_equals_the_studys_record(study):
    result, plant = study
    summary = result.summary
    rig, rig_model = summary["rig"], summary["rig_model"]
    pid = summary["controllers"]["tuned_pid"]
    record = result.run("tuned_pid", "free")
    assert rig["feedback"]["kind"] == "laser"
    assert rig["daq"]["delay_samples"] == 1
    polarity = rig["actuator_polarity"]
    assert len(set(polarity)) == 1, "the drive error is recorded for the first actuator only"
    t_s = 1.0 / rig["daq"]["sample_rate_hz"]
    gain = rig["amplifier"]["gain_v_per_v"]

    inputs = [*rig_model["actuators"], rig_model["exciter"]]
    cols = [plant.input_names.index(n) for n in inputs]
    row = plant.output_names.index(rig_model["laser_probe"])
    continuous = control.ss(plant.a, plant.b[:, cols], plant.c[[row], :], 0.0)
    p = control.sample_system(continuous, t_s, method="zoh")
    p = control.ss(p.A, p.B, p.C, p.D, t_s, inputs=[f"u{i}" for i in range(len(inputs))],
                   outputs=["x_m"], name="plant")

    kp, ki, kd, n = pid["kp"], pid["ki"], pid["kd"], pid["filter_n_rad_s"]
    s = control.tf("s")
    c = control.sample_system(kp + ki / s + kd * n * s / (s + n), t_s, method="tustin")
    rolloff = pid.get("rolloff")
    if rolloff is not None:
        # The roll-off R(s) = ω_r²/(s² + 2ζ_r ω_r s + ω_r²) on the error ahead of the PID,
        # discretised by Tustin prewarped at ω_r (quell_control::controller::Rolloff).
        w_r, z_r = 2.0 * np.pi * rolloff["frequency_hz"], rolloff["damping_ratio"]
        r = control.tf([w_r**2], [1.0, 2.0 * z_r * w_r, w_r**2])
        c = c * control.sample_system(r, t_s, method="tustin", prewarp_frequency=w_r)
    c = control.tf(c, inputs="e_mm", outputs="command_v", name="pid")
    delay = control.tf([1.0], [1.0, 0.0], t_s, inputs="applied_v", outputs="delayed_v",
                       name="daq")
    n_act = len(rig_model["actuators"])
    # Feedback e = 0 − (1000·x + measurement error) [mm]; actuator j gets polarity·gain·delayed
    # command + drive error [V]; the exciter patch gets the recorded exciter volts.
    sum_ = control.summing_junction
    blocks = [
        control.ss(p.A, p.B, 1e3 * p.C, p.D, t_s, inputs=p.input_labels, outputs="x_mm"),
        sum_(inputs=["x_mm", "measurement_error_mm"], output="y_mm", dt=t_s),
        sum_(inputs=["-y_mm"], output="e_mm", dt=t_s),
        c,
        sum_(inputs=["command_v", "gate_v"], output="applied_v", dt=t_s),
        delay,
        control.ss([], [], [], [[polarity[0] * gain]], t_s, inputs="delayed_v",
                   outputs="drive_v"),
        *[sum_(inputs=["drive_v", "drive_error_v"], output=f"u{j}", dt=t_s)
          for j in range(n_act)],
        sum_(inputs=["exciter_v"], output=f"u{n_act}", dt=t_s),
    ]
    # Signals connect by name.
    loop = control.interconnect(blocks, inplist=["measurement_error_mm", "drive_error_v",
                                                 "exciter_v", "gate_v"],
                                outlist=["x_mm", "applied_v"])

    x_m = record["displacement_m"]
    command = record["command_v"]
    measurement_error = record["measurement_mm"] - 1e3 * x_m
    delayed = np.concatenate([[0.0], command[:-1]])
    drive_error = record["control_v"] - polarity[0] * gain * delayed
    # The drive error is the DAQ output's quantisation (and any clamp, which this run has not).
    assert np.max(np.abs(drive_error)) < gain * 20.0 / 2**16
    # The free test engages the controller bumplessly at the release: it follows the
    # excitation's feedback with its output gated off. The gate enters as the exogenous
    # correction −(the PID's output) before the release, computed by python-control from the
    # PID alone on the excitation's feedback (nothing is fed back then).
    time = np.arange(len(x_m)) * t_s
    release = record["release_index"]
    tracked = control.forced_response(c, T=time[:release], U=-record["measurement_mm"][:release])
    gate = np.zeros(len(x_m))
    gate[:release] = -tracked.outputs
    response = control.forced_response(
        loop, T=time, U=np.vstack([measurement_error, drive_error, record["exciter_v"], gate]))
    got_x_m = response.outputs[0] * 1e-3
    got_command = response.outputs[1]
    x_error = np.max(np.abs(got_x_m - x_m)) / np.max(np.abs(x_m))
    command_error = np.max(np.abs(got_command - command)) / np.max(np.abs(command))
    print(f"python-control vs the study: displacement {x_error:.2e}, command {command_error:.2e}")
    assert x_error <= 1e-6
    assert command_error <= 1e-6
