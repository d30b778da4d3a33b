"""The self-repairing arm end to end (systems/self_repair.ssd, faults in systems/self_repair.json;
`make demo`): the event timeline `harness run` prints, asserted with bounded delays; the healthy
run against the arrival times the deadlines are built from; the same faults with the FDI's
replacement, the redundancy management or the replanning off each fail the task by at least ten
times its 5 mm tolerance. The timeline and the outcome table README and the docs show are
these runs' (docs_blocks.check_block)."""
import re

import pytest

from conftest import ROOT, harness, read_csv
from docs_blocks import check_block

SSD = ROOT / "systems" / "self_repair.ssd"
FAULTS = ROOT / "systems" / "self_repair.json"
TOLERANCE = 5e-3
# xtask/src/systems.rs: SELF_REPAIR_HEALTHY_ARRIVALS, DEADLINE_MARGIN.
HEALTHY = [1.555, 3.274, 4.891, 6.275]
MARGIN = 2.0
TASK = ",".join([f"task.reached_{k}_time" for k in (1, 2, 3, 4)] + [f"task.miss_{k}" for k in (1, 2, 3, 4)] + ["task.status", "fdi.isolated"])


def run(tmp_path, name, *sets, scenario=True):
    args = ["run", SSD, "--output", tmp_path / f"{name}.csv", "--observe", TASK, "--quiet"]
    if scenario:
        args += ["--scenario", FAULTS]
    for s in sets:
        args += ["--set", s]
    result = harness(*args)
    assert result.returncode == 0, result.stderr
    events = [(float(t), var, old, new) for t, var, old, new in
              re.findall(TIMELINE, result.stdout, re.M)]
    return read_csv(tmp_path / f"{name}.csv"), events, result.stdout


# A line of the event timeline `harness run` prints: time, variable, old -> new.
TIMELINE = r"^\s*([\d.]+) s\s+(\S+)\s+(\S+) -> (\S+)$"


def first(events, variable, to=None, after=0.0):
    times = [t for t, v, _, new in events if v == variable and (to is None or new == to) and t >= after]
    assert times, f"no event {variable} -> {to} after {after} s"
    return times[0]


@pytest.fixture(scope="module")
def headline(tmp_path_factory):
    return run(tmp_path_factory.mktemp("headline"), "headline")


def test_the_timeline_detects_reconfigures_and_replans_in_bounded_delays(headline):
    _, events, stdout = headline
    # Tachometer 2 dies at 0.8 s: isolated by the FDI bank (the first flag) within 50 ms.
    assert first(events, "sensors.fault_tach_2", "zero") == pytest.approx(0.8, abs=1e-9)
    assert 0 < first(events, "fdi.isolated", "tach_2") - 0.8 < 0.05
    assert [new for _, v, _, new in events if v == "fdi.isolated"] == ["tach_2"], "one isolation, latched"
    # Actuator A of joint 1 loses its supply at 2.2 s: its monitor says so within 5 ms, the
    # planner re-times in the next step; B stays healthy, the joint does not lock.
    supply = first(events, "joint1.diagnosis_A", "supply_lost")
    assert 0 < supply - 2.2 < 0.005
    assert 0 < first(events, "reference.replans", "1") - supply <= 0.002
    assert not any(v in ("joint1.diagnosis_B", "joint1.locked") for _, v, _, _ in events)
    # Both of joint 3's actuators fail at 3.8 s: locked within 5 ms, replanned in the next step.
    locked = first(events, "joint3.locked", "true")
    assert 0 < locked - 3.8 < 0.005
    assert 0 < first(events, "reference.replans", "2") - locked <= 0.002
    # Nothing else decided: no other sensor, actuator or joint.
    deciders = {v for _, v, _, _ in events if "diagnosis" in v or v.endswith("locked") or v == "fdi.isolated"}
    assert deciders == {"fdi.isolated", "joint1.diagnosis_A", "joint3.diagnosis_A", "joint3.diagnosis_B", "joint3.locked"}
    assert first(events, "task.status", "done") < 9.0
    assert "summary: " in stdout and "task.status = done" in stdout


def test_every_goal_is_reached_within_its_deadline_later_than_planned(headline):
    results, _, _ = headline
    end = {k: v[-1] for k, v in results.items()}
    reached = [end[f"task.reached_{k}_time"] for k in (1, 2, 3, 4)]
    for k, (t, healthy) in enumerate(zip(reached, HEALTHY)):
        assert healthy < t <= healthy + MARGIN, f"goal {k + 1}: {t} s (healthy {healthy})"
        assert end[f"task.miss_{k + 1}"] <= TOLERANCE
    # The lock costs most: goal 3 about 0.8 s late, goal 4 about 1.5 s.
    assert reached[2] - HEALTHY[2] > 0.5 and reached[3] - HEALTHY[3] > 1.0


def test_the_healthy_run_arrives_when_the_deadlines_assume_and_isolates_nothing(tmp_path):
    results, events, _ = run(tmp_path, "healthy", scenario=False)
    end = {k: v[-1] for k, v in results.items()}
    for k, healthy in enumerate(HEALTHY):
        assert end[f"task.reached_{k + 1}_time"] == pytest.approx(healthy, abs=1e-3)
    assert end["fdi.isolated"] == 0 and not any(v == "fdi.isolated" for _, v, _, _ in events)
    assert not any(v.endswith("replans") for _, v, _, _ in events)


SWITCHES = {"fdi.replace=false": "no FDI replacement", "joint1.redundancy=false": "no redundancy management",
            "reference.replan=false": "no replanning"}


@pytest.fixture(scope="module")
def repairs_off(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("repairs_off")
    return {switch: {k: v[-1] for k, v in run(tmp, switch.split(".")[0], switch)[0].items()} for switch in SWITCHES}


@pytest.mark.parametrize("switch", list(SWITCHES))
def test_without_each_repair_the_task_fails_by_ten_tolerances(repairs_off, switch):
    end = repairs_off[switch]
    assert end["task.status"] == 2, "failed"
    worst = max(end[f"task.miss_{k}"] for k in (1, 2, 3, 4))
    assert worst >= 10 * TOLERANCE, f"{switch}: worst miss {worst} m"


def outcome_row(label, end):
    """A run's goals as the docs' table shows them: when each was reached, or by how much it was
    missed (Task's miss_k: the tightest tolerance the tip held it to over a dwell)."""
    cells = []
    for k in (1, 2, 3, 4):
        t = end[f"task.reached_{k}_time"]
        cells.append(f"{t:.3f} s" if t >= 0 else f"missed by {end[f'task.miss_{k}']:.3f} m")
    status = {1: "done", 2: "failed"}.get(int(end["task.status"]), "running")
    return f"| {label} | " + " | ".join(cells) + f" | {status} |"


def test_the_docs_show_this_timeline_and_these_outcomes(headline, repairs_off, tmp_path):
    _, _, stdout = headline
    lines = [line.rstrip() for line in stdout.splitlines() if re.match(TIMELINE, line)]
    check_block("self-repair-timeline", "```\n" + "\n".join(lines) + "\n```")
    healthy = {k: v[-1] for k, v in run(tmp_path, "healthy", scenario=False)[0].items()}
    rows = ["| run | goal 1 | goal 2 | goal 3 | goal 4 | task |", "|---|---|---|---|---|---|",
            outcome_row("healthy, no fault", healthy),
            outcome_row("the faults, every repair on", {k: v[-1] for k, v in headline[0].items()})]
    rows += [outcome_row(f"the faults, {label}", repairs_off[switch]) for switch, label in SWITCHES.items()]
    check_block("self-repair-outcome", "\n".join(rows))


def test_the_ofsmc_variant_repairs_itself_too(tmp_path):
    # systems/self_repair_ofsmc.ssd: Ofsmc3 instead of CT-PD, the same bank (its failure-mode
    # models assume CT-PD; the OFSMC tracks as well, so they still fit).
    args = ["run", ROOT / "systems" / "self_repair_ofsmc.ssd", "--scenario", FAULTS, "--observe", TASK,
            "--output", tmp_path / "o.csv", "--quiet"]
    result = harness(*args)
    assert result.returncode == 0, result.stderr
    end = {k: v[-1] for k, v in read_csv(tmp_path / "o.csv").items()}
    assert end["task.status"] == 1 and end["fdi.isolated"] == 4
    assert end["task.reached_4_time"] <= HEALTHY[3] + MARGIN


def test_under_jacobi_the_system_needs_half_a_millisecond(tmp_path):
    # Jacobi (what libcosim, ecos and fmpy's SSP runner do) feeds every input from the last step.
    # At the shipped 1 ms that lag in the hydraulic pressure loops makes joint 3's monitor decide
    # both its valves are stuck at 0.3 s, with no fault injected at all: the joint locks, the FDI
    # then isolates tach 3, and the task fails. At 0.5 ms the run is the Gauss-Seidel one's within
    # a few ms of arrival.
    outcome = {}
    for h, scenario in (("1e-3", False), ("1e-3", True), ("5e-4", True)):
        args = ["run", SSD, "--algorithm", "jacobi", "--step-size", h, "--observe", TASK,
                "--output", tmp_path / f"j{h}{scenario}.csv", "--quiet"] + (["--scenario", FAULTS] if scenario else [])
        result = harness(*args)
        assert result.returncode == 0, result.stderr
        end = {k: v[-1] for k, v in read_csv(tmp_path / f"j{h}{scenario}.csv").items()}
        outcome[h, scenario] = end, result.stdout
    healthy, stdout = outcome["1e-3", False]
    decisions = [line.rstrip() for line in stdout.splitlines()
                 if re.match(TIMELINE, line) and re.search(r"diagnosis|locked|isolated", line)]
    assert decisions and all(" 0.30" in line for line in decisions), decisions
    assert healthy["task.status"] == 2
    check_block("self-repair-jacobi-1ms", "```\n" + "\n".join(decisions) + "\n```")
    assert outcome["1e-3", True][0]["task.status"] == 2 and outcome["1e-3", True][0]["fdi.isolated"] != 4
    assert outcome["5e-4", True][0]["task.status"] == 1 and outcome["5e-4", True][0]["fdi.isolated"] == 4
    assert outcome["5e-4", True][0]["task.reached_4_time"] == pytest.approx(7.743, abs=0.05)
