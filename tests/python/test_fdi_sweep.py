"""The FDI sweep (fdi_sweep.py) run small by the tests: noise x fault x 5 seeds at one fault time,
both schemes; README's table is the full sweep, `make fdi-sweep` (20 seeds, two fault times).
The assertions are the sweep's findings that hold with margin, so that a change that breaks one
shows here."""
import pytest

import fdi_sweep

FAULTS = [f for f in fdi_sweep.FAULTS if f[0] in ("tach 2 dead", "tach 2 bias 0.2 rad/s", "encoder 1 bias 0.02 rad", "encoder 1 stuck")]


@pytest.fixture(scope="module")
def results():
    return {key: fdi_sweep.summarise(runs) for key, runs in fdi_sweep.sweep(5, times=[1.0], faults=FAULTS).items()}


def test_the_reports_scheme_at_nominal_noise_detects_every_fault_without_false_alarms(results):
    for fault, *_ in FAULTS:
        median, worst, missed, false, wrong = results[("report", "nominal", fault)]
        assert (missed, false) == (0, 0), fault
        assert worst < 100, f"{fault}: {worst} ms"
    # The headline fault, every seed isolated right.
    assert results[("report", "nominal", "tach 2 dead")][4] == 0


def test_the_reduced_filters_alarm_at_once_unless_started_exactly(results):
    for fault, *_ in FAULTS:
        assert results[("reduced filters", "nominal", fault)][3] == 5, fault
        median, _, missed, false, wrong = results[("reduced filters, exact start", "nominal", fault)]
        assert (missed, false, wrong) == (0, 0, 0), fault
        # Started exactly they are faster than the report's scheme.
        assert median < results[("report", "nominal", fault)][0], fault


def test_ten_times_the_noise_with_the_same_thresholds_costs_false_alarms_but_misses_nothing(results):
    for scheme in ("report", "reduced filters, exact start"):
        assert all(results[(scheme, "x10", fault)][2] == 0 for fault, *_ in FAULTS)


def test_the_table_has_a_row_per_case(results):
    text = fdi_sweep.table({key: [] for key in results}, 5)
    assert text.count("\n| ") == len(results) + 1
