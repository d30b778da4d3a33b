"""`harness campaign` on the self-repairing arm, reduced (3 faults x 2 times x 2 seeds and a
healthy run per seed): the same table byte for byte on 1 and on 2 threads; a run of the campaign
equals the same run made alone with a scenario (also one that follows faulted runs on the same
simulation: a reset leaves no override behind); the fault list the FMUs declare."""
import csv
import json

import pytest

from conftest import ROOT, harness

SSD = ROOT / "systems" / "self_repair.ssd"
FAULTS = [("sensors", "fault_tach_2", "zero"), ("joint1", "fault_A", "supply_loss"), ("joint3", "fault_A", "valve_stuck")]
METRICS = [("task_status", "task.status", "final"), ("miss_3", "task.miss_3", "final"), ("isolated", "fdi.isolated", "final"),
           ("isolated_at", "fdi.isolated", "first_change"), ("torque_1", "joint1.torque", "max_abs")]


def spec(tmp_path, faults=FAULTS):
    body = {"system": str(SSD), "times": [0.8, 2.2], "seeds": [1, 2], "seed_variables": ["sensors.seed"], "healthy": True,
            "metrics": [{"name": n, "of": o, "reduce": r} for n, o, r in METRICS]}
    if faults is not None:
        body["faults"] = [{"instance": i, "variable": v, "item": x} for i, v, x in faults]
    path = tmp_path / "campaign.json"
    path.write_text(json.dumps(body))
    return path


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("campaign")
    path = spec(tmp)
    out = {}
    for threads in (1, 2):
        result = harness("campaign", path, "--threads", threads, "--output", tmp / f"t{threads}.csv")
        assert result.returncode == 0, result.stderr
        out[threads] = (tmp / f"t{threads}.csv").read_bytes()
    return out


def test_the_table_is_the_same_on_one_and_on_two_threads(tables):
    assert tables[1] == tables[2]
    rows = list(csv.DictReader(tables[1].decode().splitlines()))
    assert len(rows) == 2 * (1 + 3 * 2) and all(r["error"] == "" for r in rows)


def test_a_campaign_run_equals_the_same_run_alone(tables, tmp_path):
    rows = list(csv.DictReader(tables[1].decode().splitlines()))
    # Row 2: tach 2 dead at 2.2 s (after a faulted run); row 7: seed 2's healthy run, after
    # seed 1's six faulted runs on the same simulation.
    for row in (rows[2], rows[7]):
        events = []
        if row["fault"] != "none":
            (instance, rest), item = row["fault"].split(".", 1), row["fault"].split("=")[1]
            events = [{"time": float(row["time"]), "model": instance, "variable": rest.split("=")[0], "action": "override", "value": item}]
        scenario = tmp_path / f"s{row['run']}.json"
        scenario.write_text(json.dumps({"events": events}))
        out = tmp_path / f"r{row['run']}.csv"
        result = harness("run", SSD, "--scenario", scenario, "--set", f"sensors.seed={row['seed']}", "--output", out, "--quiet",
                         "--observe", ",".join(o for _, o, _ in METRICS))
        assert result.returncode == 0, result.stderr
        alone = list(csv.DictReader(open(out)))
        assert float(row["task_status"]) == float(alone[-1]["task.status"])
        assert float(row["miss_3"]) == float(alone[-1]["task.miss_3"]), row["fault"]
        assert float(row["torque_1"]) == max(abs(float(a["joint1.torque"])) for a in alone)
    assert rows[7]["fault"] == "none" and float(rows[7]["isolated"]) == 0 and float(rows[7]["isolated_at"]) == -1
    assert float(rows[1]["isolated"]) == 4 and 0.8 < float(rows[1]["isolated_at"]) < 0.85, "tach 2 isolated after its death at 0.8 s"


def test_without_a_list_the_faults_are_what_the_fmus_declare(tmp_path):
    # Six sensors x 4 sensor faults, three joints x 2 actuators x 4 actuator faults; asked for
    # no times, the campaign is the healthy runs and prints its plan.
    path = spec(tmp_path, faults=None)
    body = json.loads(path.read_text())
    body["times"], body["seeds"] = [], [1]
    path.write_text(json.dumps(body))
    result = harness("campaign", path, "--output", tmp_path / "t.csv")
    assert result.returncode == 0, result.stderr
    assert "1 runs: 48 faults x 0 times x 1 seeds" in result.stderr


def test_a_pair_of_faults_runs_as_the_same_two_events_alone(tmp_path):
    # Tachometer 2 dead and joint 1's actuator A without supply, both at 2.2 s: the pair's row
    # equals a harness run of a scenario with those two events.
    path = spec(tmp_path, faults=FAULTS[:2])
    body = json.loads(path.read_text())
    body.update({"times": [2.2], "seeds": [1], "healthy": False, "pairs": True})
    path.write_text(json.dumps(body))
    result = harness("campaign", path, "--output", tmp_path / "t.csv")
    assert result.returncode == 0, result.stderr
    rows = list(csv.DictReader(open(tmp_path / "t.csv")))
    assert [r["fault"] for r in rows] == ["sensors.fault_tach_2=zero", "joint1.fault_A=supply_loss",
                                          "sensors.fault_tach_2=zero+joint1.fault_A=supply_loss"]
    scenario = tmp_path / "pair.json"
    scenario.write_text(json.dumps({"events": [
        {"time": 2.2, "model": "sensors", "variable": "fault_tach_2", "action": "override", "value": "zero"},
        {"time": 2.2, "model": "joint1", "variable": "fault_A", "action": "override", "value": "supply_loss"}]}))
    result = harness("run", SSD, "--scenario", scenario, "--output", tmp_path / "alone.csv", "--quiet",
                     "--observe", ",".join(o for _, o, _ in METRICS))
    assert result.returncode == 0, result.stderr
    alone = list(csv.DictReader(open(tmp_path / "alone.csv")))
    assert float(rows[2]["miss_3"]) == float(alone[-1]["task.miss_3"])
    assert float(rows[2]["torque_1"]) == max(abs(float(a["joint1.torque"])) for a in alone)
    assert float(rows[2]["isolated"]) == 4
