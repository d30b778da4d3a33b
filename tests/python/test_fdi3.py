"""The three-joint FDI bank (EkfFdi3) in the loop of systems/fdi3_rigid.ssd, through the campaign
of fdi3_table.py run small (4 seeds; README's table is 20 seeds, `make fdi3-table`): each of the
six sensors reads zero or sticks mid-motion; healthy runs. The bounds are the table's with margin."""
import pytest

import fdi3_table

SEEDS = 4


@pytest.fixture(scope="module")
def results():
    return fdi3_table.campaign(SEEDS)


def test_every_failed_sensor_is_isolated_and_no_healthy_run_isolates_one(results):
    for (sensor, fault), runs in results.items():
        *_, missed, false, wrong, _ = fdi3_table.summarise(sensor, runs)
        assert (missed, false, wrong) == (0, 0, 0), (sensor, fault)
    assert len(results[(None, None)]) == SEEDS and all(run[0] is None for run in results[(None, None)])


def test_delays_a_zero_reading_within_10_ms_a_stuck_one_within_200(results):
    # A zero reading is a jump: the first window sample past the threshold. A stuck encoder
    # drifts from the moving joint at its rate; a stuck tachometer from the joint's acceleration,
    # slowest (the table: 132-162 ms).
    for sensor in fdi3_table.SENSORS:
        _, _, _, zero, *_ = fdi3_table.summarise(sensor, results[(sensor, "zero")])
        _, _, _, stuck, *_ = fdi3_table.summarise(sensor, results[(sensor, "stuck")])
        assert zero <= 10 and stuck <= (30 if sensor.startswith("encoder") else 200), (sensor, zero, stuck)


def test_the_replacement_lets_the_arm_finish_at_its_goal(results):
    # Without the replacement a dead sensor leaves the arm far off (the two-joint arm: 0.67 rad).
    # Replaced, it ends within what the filters' angle drift allows: the healthy runs' 3e-5 rad
    # with a tachometer replaced, 2-3e-4 rad with an encoder replaced (its angle is then
    # integrated from the tachometer, and the 2-24 ms before the isolation are not undone).
    for (sensor, fault), runs in results.items():
        worst = max(run[3] for run in runs)
        bound = 1e-3 if sensor and sensor.startswith("encoder") else 1e-4
        assert worst < bound, (sensor, fault, worst)
