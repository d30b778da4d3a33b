"""`harness campaign` on the self-repairing arm, reduced (3 faults x 3 triggers x 2 seeds and a
healthy run per seed; the triggers: 0.8 s, 2.2 s, and the first tick where theta_2 > 1.45 rad).
Checked: the same table byte for byte on 1 and on 2 threads and with or without forking from the
saved healthy prefix; a campaign row equals the same run made alone with a scenario (a timed, a
condition-triggered and a paired fault); the condition's fault time is where the healthy run's
own record first passes it; a killed campaign resumes to the same table; the provenance names
each FMU's token as fmpy reads it; the fault list the FMUs declare."""
import csv
import json
import os
import signal
import subprocess
import time

import pytest
from fmpy import read_model_description

from conftest import HARNESS, ROOT, harness

SSD = ROOT / "systems" / "self_repair.ssd"
FAULTS = [("sensors", "fault_tach_2", "zero"), ("joint1", "fault_A", "supply_loss"), ("joint3", "fault_A", "valve_stuck")]
METRICS = [("task_status", "task.status", "final"), ("miss_3", "task.miss_3", "final"), ("isolated", "fdi.isolated", "final"),
           ("isolated_at", "fdi.isolated", "first_change"), ("torque_1", "joint1.torque", "max_abs")]
CONDITION = "plant.theta_2 > 1.45"


def spec(tmp_path, faults=FAULTS, **changes):
    body = {"system": str(SSD), "times": [0.8, 2.2], "conditions": [CONDITION], "seeds": [1, 2],
            "seed_variables": ["sensors.seed"], "healthy": True, "metrics": [{"name": n, "of": o, "reduce": r} for n, o, r in METRICS]}
    if faults is not None:
        body["faults"] = [{"instance": i, "variable": v, "item": x} for i, v, x in faults]
    body.update(changes)
    path = tmp_path / "campaign.json"
    path.write_text(json.dumps(body))
    return path


def alone(tmp_path, events, seed, observe=",".join(o for _, o, _ in METRICS)):
    """The same run made by `harness run` with a scenario: its record."""
    scenario = tmp_path / "alone.json"
    scenario.write_text(json.dumps({"events": events}))
    out = tmp_path / "alone.csv"
    result = harness("run", SSD, "--scenario", scenario, "--set", f"sensors.seed={seed}", "--output", out, "--quiet",
                     "--observe", observe)
    assert result.returncode == 0, result.stderr
    return list(csv.DictReader(open(out)))


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("campaign")
    path = spec(tmp)
    out = {}
    for name, flags in {"fork1": ["--threads", 1], "fork2": ["--threads", 2], "full1": ["--no-fork"]}.items():
        result = harness("campaign", path, *flags, "--output", tmp / f"{name}.csv")
        assert result.returncode == 0, result.stderr
        out[name] = (tmp / f"{name}.csv").read_bytes()
    out["provenance"] = json.loads((tmp / "fork1.csv.provenance.json").read_text())
    return out


def rows_of(table):
    return list(csv.DictReader(table.decode().splitlines()))


def test_the_table_is_the_same_on_one_and_two_threads_forked_or_not(tables):
    assert tables["fork1"] == tables["fork2"]
    assert tables["fork1"] == tables["full1"], "a run forked from the saved prefix equals the run from the start, byte for byte"
    rows = rows_of(tables["fork1"])
    assert len(rows) == 2 * (1 + 3 * 3) and all(r["error"] == "" for r in rows)


def test_a_campaign_run_equals_the_same_run_alone(tables, tmp_path):
    rows = rows_of(tables["fork1"])
    # Row 2: tach 2 dead at 2.2 s (after a faulted run); row 10: seed 2's healthy run, after
    # seed 1's nine faulted runs on the same simulation.
    for row in (rows[2], rows[10]):
        events = []
        if row["fault"] != "none":
            (instance, rest), item = row["fault"].split(".", 1), row["fault"].split("=")[1]
            events = [{"time": float(row["time"]), "model": instance, "variable": rest.split("=")[0], "action": "override", "value": item}]
        record = alone(tmp_path, events, row["seed"])
        assert float(row["task_status"]) == float(record[-1]["task.status"])
        assert float(row["miss_3"]) == float(record[-1]["task.miss_3"]), row["fault"]
        assert float(row["torque_1"]) == max(abs(float(a["joint1.torque"])) for a in record)
    assert rows[10]["fault"] == "none" and float(rows[10]["isolated"]) == 0 and float(rows[10]["isolated_at"]) == -1
    assert float(rows[1]["isolated"]) == 4 and 0.8 < float(rows[1]["isolated_at"]) < 0.85, "tach 2 isolated after its death at 0.8 s"


def test_a_condition_triggered_fault_happens_where_the_healthy_run_first_meets_it(tables, tmp_path):
    rows = rows_of(tables["fork1"])
    row = rows[3]
    assert (row["fault"], row["time"]) == ("sensors.fault_tach_2=zero", CONDITION)
    # Independent: the healthy run's own record of theta_2 (the fault cannot act before it).
    healthy = alone(tmp_path, [], 1, observe="plant.theta_2")
    first = next(float(r["time"]) for r in healthy if float(r["plant.theta_2"]) > 1.45)
    assert float(row["fault_time"]) == first and 0.8 < first < 1.2
    assert float(row["isolated"]) == 4 and first < float(row["isolated_at"]) < first + 0.05
    # The same fault from a scenario file's "when": the same run.
    record = alone(tmp_path, [{"when": CONDITION, "model": "sensors", "variable": "fault_tach_2", "action": "override", "value": "zero"}], 1)
    assert float(row["miss_3"]) == float(record[-1]["task.miss_3"])
    assert float(row["torque_1"]) == max(abs(float(a["joint1.torque"])) for a in record)


def test_a_bad_condition_names_the_event_and_the_variable(tmp_path):
    scenario = tmp_path / "bad.json"
    scenario.write_text(json.dumps({"events": [{"when": "plant.theta_9 > 1", "model": "sensors", "variable": "fault_tach_2",
                                                "action": "override", "value": "zero"}]}))
    result = harness("run", SSD, "--scenario", scenario, "--quiet")
    assert result.returncode != 0
    assert "event 1 (when plant.theta_9 > 1)" in result.stderr and "theta_9" in result.stderr, result.stderr


@pytest.mark.parametrize("changes,message", [
    # Past the end, each "fault" run was a healthy run under the fault's name.
    ({"times": [0.8, 12.0]}, "fault time 12 s is not a tick of the run (0 to 9 s at 0.001 s)"),
    ({"times": [0.8005]}, "fault time 0.8005 s is not a tick of the run"),
    ({"seeds": [1, 2**40]}, "seed 1099511627776: sensors.seed: 1099511627776 is outside the Int32 range"),
    ({"seed_variables": ["sensors.nothing"]}, 'seed 1: sensors has no variable "nothing"'),
    ({"metrics": [{"name": "m", "of": "task.status", "reduce": "final"}] * 2}, 'two metrics are named "m"'),
])
def test_a_spec_every_run_would_trip_on_is_one_error_before_any_run_or_file(tmp_path, changes, message):
    path = spec(tmp_path, **changes)
    for args in (["--list"], ["--output", tmp_path / "table.csv"]):
        result = harness("campaign", path, *args)
        assert result.returncode != 0 and f"campaign {path}: {message}" in result.stderr, result.stderr
    assert not list(tmp_path.glob("table*")), "nothing written, no journal to resume from"


def test_a_pair_of_faults_runs_as_the_same_two_events_alone(tmp_path):
    # Tachometer 2 dead and joint 1's actuator A without supply, both at 2.2 s: the pair's row
    # equals a harness run of a scenario with those two events.
    path = spec(tmp_path, faults=FAULTS[:2], times=[2.2], conditions=[], seeds=[1], healthy=False, pairs=True)
    result = harness("campaign", path, "--output", tmp_path / "t.csv")
    assert result.returncode == 0, result.stderr
    rows = list(csv.DictReader(open(tmp_path / "t.csv")))
    assert [r["fault"] for r in rows] == ["sensors.fault_tach_2=zero", "joint1.fault_A=supply_loss",
                                          "sensors.fault_tach_2=zero+joint1.fault_A=supply_loss"]
    record = alone(tmp_path, [
        {"time": 2.2, "model": "sensors", "variable": "fault_tach_2", "action": "override", "value": "zero"},
        {"time": 2.2, "model": "joint1", "variable": "fault_A", "action": "override", "value": "supply_loss"}], 1)
    assert float(rows[2]["miss_3"]) == float(record[-1]["task.miss_3"])
    assert float(rows[2]["torque_1"]) == max(abs(float(a["joint1.torque"])) for a in record)
    assert float(rows[2]["isolated"]) == 4


def test_a_killed_campaign_resumes_to_the_same_table(tmp_path):
    path = spec(tmp_path, conditions=[], seeds=[1], healthy=False)
    whole = harness("campaign", path, "--output", tmp_path / "whole.csv")
    assert whole.returncode == 0, whole.stderr
    out, journal = tmp_path / "killed.csv", tmp_path / "killed.csv.partial"
    process = subprocess.Popen([HARNESS, "campaign", str(path), "--output", str(out)], stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    while time.time() < deadline and (not journal.exists() or journal.read_text().count("\n") < 3):
        time.sleep(0.02)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    done = journal.read_text().count("\n") - 1
    assert not out.exists() and 2 <= done < 6, f"killed after {done} of 6 runs"
    # The journal's rows are checked, not trusted: a line that is not as the campaign wrote it
    # (added, or a field changed under its checksum) is an error naming its line; a line cut by
    # the kill is dropped.
    kept = journal.read_text()
    complete = kept[:kept.rindex("\n") + 1]
    lines = complete.splitlines(keepends=True)
    changed = lines[1].split("\t", 1)[0] + "\t" + lines[1].split("\t", 1)[1].replace(",", ",9", 1)
    for tampered, line in [(complete + "60,GARBAGE ROW\n", len(lines) + 1), ("".join(lines[:1] + [changed] + lines[2:]), 2)]:
        journal.write_text(tampered)
        refused = harness("campaign", path, "--output", out)
        assert refused.returncode != 0 and f"killed.csv.partial:{line}: a journal line" in refused.stderr, refused.stderr
        assert journal.read_text() == tampered and not out.exists(), "a refused journal is left as it was"
    journal.write_text(kept)
    resumed = harness("campaign", path, "--output", out)
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming: {done} done" in resumed.stderr and f"{6 - done} runs in" in resumed.stderr, resumed.stderr
    assert out.read_bytes() == (tmp_path / "whole.csv").read_bytes() and not journal.exists()
    # A journal of another campaign is refused, not mixed in.
    journal.write_text("# another campaign\n0,x\n")
    refused = harness("campaign", path, "--output", out)
    assert refused.returncode != 0 and "from another campaign" in refused.stderr


def test_the_provenance_names_the_harness_the_spec_and_each_fmu(tables):
    origin = tables["provenance"]
    assert len(origin["commit"]) == 40 and origin["harness"] and origin["runs"] == 20 and origin["seeds"] == [1, 2]
    assert origin["spec"]["conditions"] == [CONDITION]
    for c in origin["components"]:
        # Independent of the harness's reader: fmpy's.
        assert c["instantiationToken"] == read_model_description(str(ROOT / "systems" / c["fmu"])).guid, c["instance"]
    assert len(origin["components"]) == 9


def test_without_a_list_the_faults_are_what_the_fmus_declare(tmp_path):
    # Six sensors x 4 sensor faults, three joints x 2 actuators x 4 actuator faults; asked for
    # no triggers, the campaign is the healthy runs and prints its plan.
    path = spec(tmp_path, faults=None, times=[], conditions=[], seeds=[1])
    result = harness("campaign", path, "--output", tmp_path / "t.csv")
    assert result.returncode == 0, result.stderr
    assert "1 runs: 48 faults x 0 triggers x 1 seeds" in result.stderr


def test_no_output_of_a_campaign_is_one_of_its_inputs_and_a_second_one_is_refused(tmp_path):
    # The spec, an FMU of the system (through --traces) and a shard (through merge) are refused
    # as outputs, each left as it was; a link at the journal's name is refused, not followed; a
    # second campaign writing the same table while the first holds it is refused.
    path = spec(tmp_path, faults=FAULTS[:1], times=[0.8], conditions=[], seeds=[1], healthy=False)
    before = path.read_bytes()
    result = harness("campaign", path, "--output", path)
    assert result.returncode != 0 and "is the same file as the run's input" in result.stderr, result.stderr
    assert path.read_bytes() == before
    fmu = ROOT / "systems" / "fmus" / "EkfFdi3.fmu"
    fmu_before = fmu.read_bytes()
    result = harness("campaign", path, "--traces", fmu, "--output", tmp_path / "t.csv")
    assert result.returncode != 0 and "is the same file as the run's input" in result.stderr, result.stderr
    assert fmu.read_bytes() == fmu_before
    shard = tmp_path / "shard.csv"
    result = harness("campaign", path, "--shard", "0/1", "--output", shard)
    assert result.returncode == 0, result.stderr
    shard_before = shard.read_bytes()
    result = harness("campaign", "merge", shard, "--output", shard)
    assert result.returncode != 0 and "is the same file as the run's input" in result.stderr, result.stderr
    assert shard.read_bytes() == shard_before
    precious = tmp_path / "precious.txt"
    precious.write_text("keep")
    (tmp_path / "j.csv.partial").symlink_to(precious)
    result = harness("campaign", path, "--output", tmp_path / "j.csv")
    assert result.returncode != 0 and "not a regular file" in result.stderr, result.stderr
    assert precious.read_text() == "keep"
    first = subprocess.Popen([HARNESS, "campaign", spec(tmp_path, seeds=[1, 2, 3]), "--output", tmp_path / "same.csv"],
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 30
        while not (tmp_path / ".same.csv.lock").exists() and time.time() < deadline:
            time.sleep(0.01)
        second = harness("campaign", path, "--output", tmp_path / "same.csv")
        assert second.returncode != 0 and "another process is writing it" in second.stderr, second.stderr
    finally:
        first.wait(timeout=300)
    assert first.returncode == 0


def test_a_metric_name_that_would_split_the_header_is_refused(tmp_path):
    for name in ("two\nlines", "a,b", 'quo"te', ""):
        path = spec(tmp_path, metrics=[{"name": name, "of": "task.status", "reduce": "final"}])
        result = harness("campaign", path, "--output", tmp_path / "t.csv")
        assert result.returncode != 0 and "control characters such as a line break" in result.stderr, (name, result.stderr)
        assert not (tmp_path / "t.csv").exists()
