"""The self-repairing loop on Example 3's flexible robot (systems/self_repair_flexible.ssd) through
flexible_sweep.py: do detection and replacement survive link flexibility, and where do they stop?
The bounds are the sweep's findings (README's table) with margin."""
import pytest

import flexible_sweep


@pytest.fixture(scope="module")
def results():
    return flexible_sweep.sweep([1.0, 0.3, 0.1])


def test_on_the_table_6_links_both_faults_are_found_and_the_task_kept(results):
    sensor, at, error, supply = results[(1.0, True)]
    assert sensor == "tach_2" and 1.0 < at < 1.02, (sensor, at)
    assert supply, "joint 1's monitor saw the supply loss"
    assert error < 2e-3
    assert results[(1.0, False)][0] == "none" and results[(1.0, False)][2] < 1e-4


def test_at_three_tenths_the_stiffness_isolation_holds_but_the_replacement_fails(results):
    # The rigid-body filter's estimate of the dead tachometer is too poor a signal for the
    # OFSMC on softer links: the right sensor is isolated, the arm ends 0.24 rad off.
    sensor, at, error, _ = results[(0.3, True)]
    assert sensor == "tach_2" and 1.0 < at < 1.02
    assert error > 0.1
    assert results[(0.3, False)][0] == "none" and results[(0.3, False)][2] < 1e-3, "healthy: no false isolation"


def test_at_a_tenth_the_healthy_run_is_taken_for_a_tachometer_fault(results):
    sensor, _, error, _ = results[(0.1, False)]
    assert sensor != "none" and error > 0.1
