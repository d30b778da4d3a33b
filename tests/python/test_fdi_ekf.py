"""Fault detection and isolation with the EKF bank in the loop (systems/fdi_ekf.ssd): both
joints 0 -> 23 degrees in 3 s, Gauss-Seidel at 1 ms; the EkfFdi samples at 500 Hz on its own
clock. The default scheme is the report's (a closed-loop EKF per failure mode, a nominal linear
Kalman filter for detection); `reduced_filters` is the scheme before, kept for comparison.

Measured (sensor seed 1), the report's headline: the joint 2 tachometer reads zero from 1.5 s;
detected and isolated 30 ms later and replaced: the joint 2 error after the fault peaks at
9.3e-3 rad, against 0.678 rad without the replacement (and 0.666 rad with no FDI at all). The
sweep over noise, fault kinds and sizes, fault times and seeds is test_fdi_sweep.py.

The remaining numbers here are snapshots (tests/README.md says why each is kept)."""
import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT, fmu_path
from systems import run_system

SENSORS = ["encoder_1", "tach_1", "encoder_2", "tach_2"]
OBSERVE = ",".join(["reference.y_r_2", "plant.theta_2", "fdi.isolated", "fdi.isolation_time", "fdi.detection_time"]
                   + [f"fdi.flag_{s}" for s in SENSORS] + [f"fdi.metric_{s}" for s in SENSORS])


def run(tmp_path, system="fdi_ekf", scenario=None, *sets, name="out", observe=OBSERVE):
    extra = ["--scenario", ROOT / "systems" / f"{scenario}.json"] if scenario else []
    return run_system(tmp_path, system, observe, sets, extra, name=name)


def flag_times(sim):
    t = sim["time"]
    raised = np.zeros_like(t, dtype=bool)
    for s in SENSORS:
        raised |= sim[f"fdi.flag_{s}"] != 0
    return t[raised]


def test_the_start_up_transient_flags_falsely_unless_armed(tmp_path):
    """The report: "false flags occur before the Kalman filter has converged". The filters start
    0.02 rad and 0.2 rad/s off the first readings (initial_error_*): without arming they raise
    false flags within the first tens of ms, and none after; with arming (0.3 s) none at all."""
    unarmed = run(tmp_path, "fdi_ekf", None, "fdi.arming_time=0", name="unarmed")
    flags = flag_times(unarmed)
    assert len(flags) > 0 and flags.max() < 0.1, flags
    # Without arming the latched isolation takes a healthy sensor out: why arming is there.
    assert unarmed["fdi.isolated"][-1] != 0
    armed = run(tmp_path, "fdi_ekf", None, name="armed")
    assert len(flag_times(armed)) == 0
    assert armed["fdi.isolated"][-1] == 0 and armed["fdi.isolation_time"][-1] == -1
    # With no initial error there is no transient to suppress.
    exact = run(tmp_path, "fdi_ekf", None, "fdi.arming_time=0", "fdi.initial_error_angle=0", "fdi.initial_error_rate=0", name="exact")
    assert len(flag_times(exact)) == 0


def test_healthy_margins(tmp_path):
    sim = run(tmp_path)
    assert np.abs(sim["plant.theta_2"] - sim["reference.y_r_2"]).max() < 1e-3
    # Healthy metrics against the thresholds (2e-3 rad, 2e-2 rad/s) after arming.
    armed = sim["time"] >= 0.3
    assert sim["fdi.metric_encoder_2"][armed].max() < 2e-3 / 5
    assert sim["fdi.metric_tach_2"][armed].max() < 2e-2 / 5


def joint_2_error_after(sim):
    return np.abs(sim["plant.theta_2"] - sim["reference.y_r_2"])[sim["time"] >= 1.5].max()


def test_the_reports_headline_a_dead_tachometer_detected_at_once_and_replaced(tmp_path):
    without_fdi = run(tmp_path, "fdi_hydraulic", "tach2_dead", name="without", observe="reference.y_r_2,plant.theta_2")
    detected_only = run(tmp_path, "fdi_ekf", "tach2_dead", "fdi.replace=false", name="detected")
    replaced = run(tmp_path, "fdi_ekf", "tach2_dead", name="replaced")
    assert replaced["fdi.isolated"][-1] == 4, "tachometer 2"
    assert replaced["fdi.detection_time"][-1] - 1.5 == pytest.approx(0.030, abs=0.002)
    assert replaced["fdi.isolation_time"][-1] == replaced["fdi.detection_time"][-1]
    # Side by side: the same detection without and with the replacement, and no FDI at all.
    assert detected_only["fdi.isolated"][-1] == 4
    errors = [joint_2_error_after(s) for s in (without_fdi, detected_only, replaced)]
    assert errors == pytest.approx([0.666, 0.678, 9.3e-3], rel=0.05)
    assert errors[2] < errors[1] / 50


@pytest.mark.parametrize("scenario,sensor", [("encoder1_stuck", 1), ("tach1_bias", 2)])
def test_other_failure_modes_are_isolated(tmp_path, scenario, sensor):
    sim = run(tmp_path, "fdi_ekf", scenario, name=scenario)
    assert sim["fdi.isolated"][-1] == sensor
    assert 0 < sim["fdi.isolation_time"][-1] - 1.5 < 0.1


def test_the_reduced_filter_scheme_needs_an_exact_start(tmp_path):
    # The filter without an encoder cannot observe that joint's angle: an initial error stays,
    # and it alarms as soon as it is armed. Started exactly, it isolates tach 2 in 6 ms.
    off = run(tmp_path, "fdi_ekf", "tach2_dead", "fdi.scheme=reduced_filters", name="reduced-off")
    assert off["fdi.isolation_time"][-1] == pytest.approx(0.3, abs=0.01)
    exact = run(tmp_path, "fdi_ekf", "tach2_dead", "fdi.scheme=reduced_filters", "fdi.initial_error_angle=0",
                "fdi.initial_error_rate=0", name="reduced-exact")
    assert exact["fdi.isolated"][-1] == 4
    assert exact["fdi.isolation_time"][-1] - 1.5 == pytest.approx(0.006, abs=0.003)


def test_the_fdi_fmu_alone_in_fmpy_on_recorded_inputs_isolates_the_same(tmp_path):
    inputs = ["sensors.encoder_1", "sensors.tach_1", "sensors.encoder_2", "sensors.tach_2", "ctpd.tau_1", "ctpd.tau_2"]
    references = [f"reference.y_r_{j}{d}" for j in (1, 2) for d in ("", "_dot", "_ddot")]
    rec = run(tmp_path, "fdi_ekf", "tach2_dead", name="recorded", observe=",".join(inputs + references + ["fdi.isolated", "fdi.isolation_time"]))
    names = ["encoder_1", "tach_1", "encoder_2", "tach_2", "tau_1", "tau_2"] + [r.split(".")[1] for r in references]
    signal = np.zeros(len(rec["time"]), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    signal["time"] = rec["time"]
    for n, i in zip(names, inputs + references):
        signal[n] = rec[i]
    result = simulate_fmu(fmu_path("fmi2", "EkfFdi"), stop_time=4.0, step_size=1e-3, output_interval=1e-3, input=signal,
                          output=["isolated", "isolation_time"])
    assert result["isolated"][-1] == 4
    # fmpy interpolates the recorded inputs linearly between rows; the harness holds them; and
    # here the replacement does not feed back into the recorded sensors: the decision comes
    # within a few samples of the closed loop's.
    assert abs(result["isolation_time"][-1] - rec["fdi.isolation_time"][-1]) <= 0.010 + 1e-9
