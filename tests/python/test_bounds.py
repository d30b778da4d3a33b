"""Every count that allocates or loops has a bound, stated in its message with the option that
raises it, checked before anything runs: a campaign's runs, a plan's samples per segment, a
cross-check's row shifts."""
import json

from conftest import ROOT, harness

PROBLEM = {"arm": {"m": [25, 15], "l": [1, 0.8], "g": 9.81}, "path": {"waypoints": [[0, 0], [0.4, 0.4]]},
           "limits": {"torque": [300, 100], "velocity": None}, "grid": {"segments": 100}}


def test_a_campaign_of_more_runs_than_the_bound_is_refused_before_any_run(tmp_path):
    # 1000 times x 1001 seeds: 1 001 000 runs, one more thousand than --max-runs' default.
    spec = {"system": str(ROOT / "systems" / "fdi_ekf.ssd"), "times": [round(0.001 * (i + 1), 3) for i in range(1000)],
            "seeds": list(range(1, 1002)), "seed_variables": ["sensors.seed"],
            "faults": [{"instance": "sensors", "variable": "fault_tach_2", "item": "zero"}],
            "metrics": [{"name": "isolated", "of": "fdi.isolated", "reduce": "final"}]}
    path = tmp_path / "big.json"
    path.write_text(json.dumps(spec))
    result = harness("campaign", path, "--output", tmp_path / "t.csv")
    assert result.returncode != 0
    assert "asks for 1001000 runs, more than --max-runs 1000000 (raise it" in result.stderr, result.stderr
    assert not list(tmp_path.glob("t.csv*"))
    result = harness("campaign", path, "--max-runs", "2000000", "--list")
    assert result.returncode == 0 and result.stdout.count("\n") == 1001000 + 1


def test_a_plan_asking_more_samples_per_segment_than_the_bound_is_refused(tmp_path):
    for key in ("replay", "subsamples"):
        path = tmp_path / f"{key}.json"
        path.write_text(json.dumps({**PROBLEM, key: 10_000_000}))
        result = harness("plan", "--problem", path, "--summary")
        assert result.returncode != 0
        assert f"{key} = 10000000 must be from 1 to 1024 points per segment (--max-samples raises it)" in result.stderr, result.stderr
    result = harness("plan", "--problem", path, "--summary", "--max-samples", "20000000")
    assert "must be from 1 to" not in result.stderr


def test_a_crosscheck_shift_of_more_rows_than_the_run_has_is_refused(tmp_path):
    result = harness("crosscheck", ROOT / "systems" / "example1_pd.ssd", "--tools", "harness", "--max-shift", "4294967295",
                     "--report", tmp_path / "r")
    assert result.returncode != 0
    assert "--max-shift 4294967295 is not below the run's 20001 rows" in result.stderr, result.stderr
