"""Fault detection and isolation with the EKF bank in the loop (issue #6,
systems/fdi_ekf.ssd): both joints 0 -> 23 degrees, the joint 2 tachometer reads zero from
t = 1.5 s. Gauss-Seidel at 1 ms; the EkfFdi samples at 500 Hz on its own clock.

Measured (sensor seed 1):
| run | isolated | delay after 1.5 s | peak joint 2 error after 1.5 s |
| healthy | none | - | 4.7e-4 rad (whole run) |
| tach 2 dead, no FDI (fdi_hydraulic) | - | - | 0.666 rad |
| tach 2 dead, FDI replaces it | tach 2 | 6 ms | 1.8e-3 rad |
Encoder 1 stuck is isolated after 16 ms, a tach 1 bias jump of 0.1 rad/s after 10 ms.

These are snapshots (tests/README.md says why each is kept): the delays have no second
implementation yet. The checks that could not fail are gone: flags are held at 0 before the
arming time and the filters start on the first measurement, so "no false flag before the fault"
held by construction, and a 20-seed campaign with 1e-3 rad/s of noise against a 0.25 rad/s drop
varied nothing (every seed 6 ms). The FDI issue that follows makes the start-up transient real
and the campaign a sweep."""
import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT, fmu_path
from systems import run_system

SENSORS = ["encoder_1", "tach_1", "encoder_2", "tach_2"]
OBSERVE = ",".join(["reference.y_r_2", "plant.theta_2", "fdi.isolated", "fdi.isolation_time"]
                   + [f"fdi.flag_{s}" for s in SENSORS] + [f"fdi.metric_{s}" for s in SENSORS])


def run(tmp_path, system="fdi_ekf", scenario=None, *sets, name="out", observe=OBSERVE):
    extra = ["--scenario", ROOT / "systems" / f"{scenario}.json"] if scenario else []
    return run_system(tmp_path, system, observe, sets, extra, name=name)


def test_healthy_run_isolates_nothing(tmp_path):
    sim = run(tmp_path)
    assert sim["fdi.isolated"][-1] == 0 and sim["fdi.isolation_time"][-1] == -1
    assert np.abs(sim["plant.theta_2"] - sim["reference.y_r_2"]).max() < 1e-3
    # The margins: healthy metrics against the thresholds (2e-3 rad, 2e-2 rad/s).
    armed = sim["time"] >= 0.3
    assert sim["fdi.metric_encoder_2"][armed].max() < 2e-3 / 5
    assert sim["fdi.metric_tach_2"][armed].max() < 2e-2 / 2


def test_a_dead_tachometer_is_isolated_in_6_ms_and_replaced(tmp_path):
    without = run(tmp_path, "fdi_hydraulic", "tach2_dead", name="without", observe="reference.y_r_2,plant.theta_2")
    with_fdi = run(tmp_path, "fdi_ekf", "tach2_dead", name="with")
    after = with_fdi["time"] >= 1.5
    error_without = np.abs(without["plant.theta_2"] - without["reference.y_r_2"])[without["time"] >= 1.5].max()
    error_with = np.abs(with_fdi["plant.theta_2"] - with_fdi["reference.y_r_2"])[after].max()
    assert with_fdi["fdi.isolated"][-1] == 4, "tachometer 2"
    assert with_fdi["fdi.isolation_time"][-1] - 1.5 == pytest.approx(0.006, abs=1e-9)
    assert error_without == pytest.approx(0.666, rel=0.05)
    assert error_with == pytest.approx(1.8e-3, rel=0.1)
    assert error_with < error_without / 100


@pytest.mark.parametrize("scenario,sensor,delay", [("encoder1_stuck", 1, 0.016), ("tach1_bias", 2, 0.010)])
def test_other_failure_modes_are_isolated(tmp_path, scenario, sensor, delay):
    sim = run(tmp_path, "fdi_ekf", scenario, name=scenario)
    assert sim["fdi.isolated"][-1] == sensor
    assert sim["fdi.isolation_time"][-1] - 1.5 == pytest.approx(delay, abs=1e-9)


def test_the_fdi_fmu_alone_in_fmpy_on_recorded_inputs_isolates_the_same(tmp_path):
    inputs = ["sensors.encoder_1", "sensors.tach_1", "sensors.encoder_2", "sensors.tach_2", "joint1.torque", "joint2.torque"]
    rec = run(tmp_path, "fdi_ekf", "tach2_dead", name="recorded", observe=",".join(inputs + ["fdi.isolated", "fdi.isolation_time"]))
    names = ["encoder_1", "tach_1", "encoder_2", "tach_2", "tau_1", "tau_2"]
    signal = np.zeros(len(rec["time"]), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    signal["time"] = rec["time"]
    for n, i in zip(names, inputs):
        signal[n] = rec[i]
    result = simulate_fmu(fmu_path("fmi2", "EkfFdi"), stop_time=4.0, step_size=1e-3, output_interval=1e-3, input=signal,
                          output=["isolated", "isolation_time"])
    assert result["isolated"][-1] == 4
    # fmpy interpolates the recorded inputs linearly between rows; the harness holds them: the
    # decision comes at the same sample or within two samples.
    assert abs(result["isolation_time"][-1] - rec["fdi.isolation_time"][-1]) <= 0.004 + 1e-9
