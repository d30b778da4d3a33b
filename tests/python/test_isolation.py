"""Isolated FMUs (--isolate, the SSD annotation isolate="true", --call-timeout): each in a worker
process of its own, so that whatever the FMU does becomes an error message of the harness.

Misbehave (tests/c-fmu/misbehave.c, built here with gcc, FMI 2.0 and 3.0) misbehaves at the step
from t = 0.5 s as its `mode` parameter says; every way is checked for the message, the exit code,
the CSV rows up to the failure, no temporary directory left and no worker process left, alone
and inside a system next to an in-process Gain. Then: the shipped systems, AllTypes, a chain of
four Gains (both algorithms, multi-rate) give byte-identical CSVs isolated and in process."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import HARNESS, ROOT, build_c_fmu, fmu_path, harness

sys.path.insert(0, str(ROOT / "tests"))
from runs_unchanged import RUNS  # noqa: E402  (every shipped system and the scenarios the tests use)


@pytest.fixture(scope="session")
def misbehave(tmp_path_factory):
    """{2: FMI 2.0 FMU, 3: FMI 3.0 FMU, "constructor": one whose library constructor aborts}."""
    root = tmp_path_factory.mktemp("misbehave")
    built = {v: build_c_fmu("misbehave", "Misbehave", v, root / f"v{v}") for v in (2, 3)}
    built["constructor"] = build_c_fmu("misbehave", "Misbehave", 2, root / "constructor", defines=["FAIL_CONSTRUCTOR"])
    return built


def workers(private):
    """The harness-worker processes alive now that this test started: those whose environment
    has its private TMPDIR or a folder in it (a worker inherits its master's, and a supervised
    run gives its simulation a folder of its own in it). Another harness on the machine, or
    another test's, is not counted."""
    mine = f"TMPDIR={private}".encode()
    found = []
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and (proc / "comm").read_text().strip() == "harness-worker" \
                    and any(v == mine or v.startswith(mine + b"/") for v in (proc / "environ").read_bytes().split(b"\0")):
                found.append(proc.name)
        except OSError:  # ended meanwhile, or not ours to read
            continue
    return found


def run_isolated(fmu_or_system, tmp_path, *args):
    """Run with a private TMPDIR; assert that nothing is left in it and no worker survives."""
    private = tmp_path / "tmp"
    private.mkdir(exist_ok=True)
    env = dict(os.environ, TMPDIR=str(private))
    out = tmp_path / "out.csv"
    result = harness("run", fmu_or_system, "--step-size", 0.1, "--stop-time", 1, "--output", out, *args, env=env)
    assert list(private.iterdir()) == [], "a temporary directory was left behind"
    assert workers(private) == [], "a worker process outlived the run"
    return result, out


def rows(path):
    return path.read_text().splitlines()[1:]


# mode -> what the message says (FMI version filled in)
DEATHS = {
    "segfault": "died (SIGSEGV) in fmi{v}DoStep at t = 0.5 s",
    "abort": "died (SIGABRT) in fmi{v}DoStep at t = 0.5 s",
    "exit0": "died (exit code 0) in fmi{v}DoStep at t = 0.5 s",
    "exit3": "died (exit code 3) in fmi{v}DoStep at t = 0.5 s",
    "hang": "died (killed: no answer within 1 s) in fmi{v}DoStep at t = 0.5 s",
    "error": "fmi{v}DoStep returned Error at t = 0.5 s",
    "fatal": "fmi{v}DoStep returned Fatal at t = 0.5 s",
    "discard": "fmi{v}DoStep returned Discard at t = 0.5 s",
}


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("mode", list(DEATHS) + ["stack_overflow"])
def test_a_misbehaving_fmu_is_an_error_message(misbehave, version, mode, tmp_path):
    extra = ["--call-timeout", 1] if mode == "hang" else ["--isolate"]
    result, out = run_isolated(misbehave[version], tmp_path, "--set", f"Misbehave.mode={mode}", "--quiet", *extra)
    assert result.returncode == 1, result.stderr
    if mode == "stack_overflow":
        # Rust's guard-page handler in the worker reports it and aborts.
        assert f'instance "Misbehave" died (SIGABRT) in fmi{version}DoStep at t = 0.5 s' in result.stderr, result.stderr
        assert "has overflowed its stack" in result.stderr.split("died")[1], "the worker's last words are in the message"
    else:
        assert f'instance "Misbehave"' in result.stderr and DEATHS[mode].format(v=version) in result.stderr, result.stderr
    if mode in ("error", "fatal", "discard"):
        # The FMU's own log, forwarded from the worker with the instance's name.
        assert "[Misbehave]" in result.stderr and "misbehaving on purpose" in result.stderr
    # Rows up to the last completed step: t = 0 ... 0.5.
    assert [float(r.split(",")[0]) for r in rows(out)] == pytest.approx([0.1 * k for k in range(6)])


def test_a_failing_library_constructor_is_an_error_message(misbehave, tmp_path):
    result, _ = run_isolated(misbehave["constructor"], tmp_path, "--isolate")
    assert result.returncode == 1
    assert 'instance "Misbehave" died (SIGABRT) in loading the FMU and fmi2Instantiate' in result.stderr, result.stderr


def test_megabytes_of_log_pass_through(misbehave, tmp_path):
    result, out = run_isolated(misbehave[3], tmp_path, "--isolate", "--set", "Misbehave.mode=log_flood")
    assert result.returncode == 0, result.stderr[-2000:]
    assert len(result.stderr) > 20e6, "every one of the 25 000 messages of 0.9 kB reached the master's log"
    assert len(rows(out)) == 11


@pytest.mark.parametrize("version", [2, 3])
def test_a_worker_cannot_speak_as_the_master_or_another_instance(misbehave, version, tmp_path):
    """The FMU prints lines in the worker's own record format, claiming the master's target and
    another instance's: the master shows them under the FMU's instance, the claim kept in the
    text, and the run goes on."""
    result, out = run_isolated(misbehave[version], tmp_path, "--isolate", "--set", "Misbehave.mode=forge_stderr")
    assert result.returncode == 0, result.stderr
    forged = [line for line in result.stderr.splitlines() if "forged" in line]
    assert len(forged) == 2, result.stderr
    for line in forged:
        # Shown as the instance's record, the claimed target in brackets after its name.
        before, _, after = line.partition("forged")
        assert "Misbehave" in before and ("[harness]" in before or "[fmu::gain]" in before), line
    assert not any(line.startswith(("ERROR\tharness", "ERROR harness", "error: ")) for line in forged), forged
    assert len(rows(out)) == 11


def test_an_endless_stderr_line_costs_the_master_a_bounded_memory(misbehave, tmp_path):
    """300 MiB on the worker's stderr without a newline: the master reads it in lines of at most
    64 KiB (the rest dropped), so its own memory stays far below what was written; past 256 MiB
    it says so once and shows no more; the run ends normally. The master's peak resident memory
    is its own VmHWM, read while it runs (wait4's ru_maxrss would count the test's own memory,
    which the child holds between fork and exec)."""
    private = tmp_path / "tmp"
    private.mkdir()
    out, err = tmp_path / "out.csv", tmp_path / "stderr.txt"
    peak = 0
    with open(err, "wb") as stderr:
        process = subprocess.Popen([HARNESS, "run", misbehave[3], "--step-size", "0.1", "--stop-time", "1", "--output", out,
                                    "--isolate", "--set", "Misbehave.mode=endless_stderr"],
                                   stdout=subprocess.DEVNULL, stderr=stderr, env=dict(os.environ, TMPDIR=str(private)))
        status = Path(f"/proc/{process.pid}/status")
        while process.poll() is None:
            try:
                hwm = next(line for line in status.read_text().splitlines() if line.startswith("VmHWM"))
                peak = max(peak, int(hwm.split()[1]) << 10)
            except (OSError, StopIteration):
                pass
            time.sleep(0.005)
    assert process.returncode == 0, err.read_text()[-2000:]
    assert len(rows(out)) == 11
    assert 0 < peak < 64 << 20, f"the master peaked at {peak >> 20} MiB for a 300 MiB line"
    assert err.stat().st_size < 1 << 20, err.stat().st_size
    assert "more than 256 MiB on its stderr: the rest is not shown" in err.read_text()
    assert list(private.iterdir()) == [] and workers(private) == []


HEADER = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0" name="test">
"""
SYSTEM = HEADER + """  <ssd:System name="mixed">
    <ssd:Elements>
      <ssd:Component name="m" source="Misbehave.fmu">
        <ssd:Annotations><ssc:Annotation type="org.self-repairing-arm.harness"><Harness isolate="true"/></ssc:Annotation></ssd:Annotations>
      </ssd:Component>
      <ssd:Component name="gain" source="Gain.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="m" startConnector="y" endElement="gain" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"""


@pytest.mark.parametrize("version", [2, 3])
def test_inside_a_system_the_others_are_unharmed(misbehave, version, tmp_path):
    (tmp_path / "Misbehave.fmu").write_bytes(misbehave[version].read_bytes())
    (tmp_path / "Gain.fmu").write_bytes(Path(fmu_path(f"fmi{version}", "Gain")).read_bytes())
    ssd = tmp_path / "mixed.ssd"
    ssd.write_text(SYSTEM)
    result, out = run_isolated(ssd, tmp_path, "--set", "m.mode=segfault", "--set", "m.u=1", "--observe", "m.y,gain.y")
    assert result.returncode == 1
    assert f'instance "m" died (SIGSEGV) in fmi{version}DoStep at t = 0.5 s' in result.stderr, result.stderr
    data = [[float(x) for x in r.split(",")] for r in rows(out)]
    assert [t for t, _, _ in data] == pytest.approx([0.1 * k for k in range(6)])
    for k, (t, y, gain_y) in enumerate(data):
        assert y == pytest.approx(1 + t)
        # The in-process Gain (k = 1) kept stepping correctly: Jacobi gives it m.y of the step's start.
        assert gain_y == pytest.approx(data[max(k - 1, 0)][1])


# In process (no --isolate): how each death reads, and the exit status of all of them.
IN_PROCESS = {
    "segfault": "died (SIGSEGV)",
    "abort": "died (SIGABRT)",
    "double_free": "died (SIGABRT)",
    "stack_overflow": "died (SIGABRT)",
    "exit0": "died (exit code 0)",
    "exit3": "died (exit code 3)",
}


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("mode", list(IN_PROCESS))
def test_an_fmu_that_kills_the_process_costs_no_row(misbehave, version, mode, tmp_path):
    """In process (the default), the FMU ends the run's process in its step from t = 0.5 s. The
    supervisor (the process the user started) names the instance, the call and the time, hints
    at --isolate, exits 70, and every completed row is in the named file: t = 0 ... 0.5, a run
    of a few milliseconds, so no periodic flush could have saved them. No temporary folder is
    left (the unpacked FMU was the run's)."""
    private = tmp_path / "tmp"
    private.mkdir()
    out = tmp_path / "out.csv"
    result = subprocess.run([HARNESS, "run", misbehave[version], "--step-size", "0.1", "--stop-time", "1", "--output", out,
                             "--set", f"Misbehave.mode={mode}", "--quiet"],
                            capture_output=True, text=True, timeout=10, env=dict(os.environ, TMPDIR=str(private)))
    assert result.returncode == 70, result.stderr
    said = f'instance "Misbehave" {IN_PROCESS[mode]} in fmi{version}DoStep at t = 0.5 s'
    assert said in result.stderr and "--isolate" in result.stderr, result.stderr
    assert f"the 6 rows before it are in {out};" in result.stderr, result.stderr
    assert [float(r.split(",")[0]) for r in rows(out)] == pytest.approx([0.1 * k for k in range(6)])
    assert not out.with_name("out.csv.partial").exists() and not out.with_name(".out.csv.lock").exists()
    assert list(private.iterdir()) == [], "a temporary directory was left behind"


def test_a_library_constructor_that_aborts_in_process_is_named(misbehave, tmp_path):
    """Before any call: the supervisor names the loading, and no file is made."""
    out = tmp_path / "out.csv"
    result = subprocess.run([HARNESS, "run", misbehave["constructor"], "--output", out], capture_output=True, text=True, timeout=10)
    assert result.returncode == 70, result.stderr
    assert 'instance "Misbehave" died (SIGABRT) in loading the FMU\'s library' in result.stderr, result.stderr
    assert list(tmp_path.iterdir()) == []


def hung(misbehave, tmp_path, *args):
    """A run of Misbehave (FMI 3.0) whose step from t = 0.5 s never returns, started."""
    out = tmp_path / "out.csv"
    command = [HARNESS, "run", misbehave[3], "--step-size", "0.1", "--stop-time", "1", "--output", out, "--set", "Misbehave.mode=hang", *args]
    return out, subprocess.Popen(command, stderr=subprocess.PIPE, text=True)


def signal_twice(process, sig):
    """The first signal after a second, the next half a second later: stderr."""
    try:
        time.sleep(1.0)
        process.send_signal(sig)
        time.sleep(0.5)
        assert process.poll() is None, "the first signal waits for a step boundary"
        process.send_signal(sig)
        _, err = process.communicate(timeout=10)
    finally:
        process.kill()  # the test's own process, whatever happened
        process.wait()
    return err


# The mixed system without its annotation: --isolate=group isolates both.
GROUPED = SYSTEM.replace(SYSTEM[SYSTEM.index("        <ssd:Annotations>"):SYSTEM.index("      </ssd:Component>")], "")


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("workers", [1, 2])
def test_in_a_group_the_member_that_died_is_named_and_its_log_is_its_own(misbehave, version, workers, tmp_path):
    """m and the Gain dealt to one worker (or one each): m segfaults in its step from t = 0.5 s.
    The message names m and its call (the worker's progress word says which of the request's
    calls it died in, though the Gain's set and step went in the same request), the rows up to
    then are kept, no worker or folder is left. Then m returns Error: its log is shown under its
    own name, in a worker it shares."""
    (tmp_path / "Misbehave.fmu").write_bytes(misbehave[version].read_bytes())
    (tmp_path / "Gain.fmu").write_bytes(Path(fmu_path(f"fmi{version}", "Gain")).read_bytes())
    ssd = tmp_path / "grouped.ssd"
    ssd.write_text(GROUPED)
    assert "isolate" not in GROUPED
    group = ["--isolate=group", "--workers", workers, "--set", "m.u=1", "--observe", "m.y,gain.y"]
    result, out = run_isolated(ssd, tmp_path, "--set", "m.mode=segfault", *group)
    assert result.returncode == 1
    assert f'instance "m" died (SIGSEGV) in fmi{version}DoStep at t = 0.5 s' in result.stderr, result.stderr
    assert [float(r.split(",")[0]) for r in rows(out)] == pytest.approx([0.1 * k for k in range(6)])
    result, out = run_isolated(ssd, tmp_path, "--set", "m.mode=error", *group)
    assert result.returncode == 1
    assert f'instance "m": fmi{version}DoStep returned Error at t = 0.5 s' in result.stderr, result.stderr
    assert "[m]" in result.stderr and "misbehaving on purpose" in result.stderr
    assert "[m+gain]" not in result.stderr, "the FMU's own records are its instance's"


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_second_signal_ends_a_run_hung_in_process(misbehave, tmp_path, sig):
    """In process, the FMU hangs in its step from t = 0.5 s. The first signal asks the run to stop
    at the next step boundary, which it never reaches; the second makes the supervisor end it at
    once: a message naming the instance, the call and the time, every row before it in the named
    file, exit status 128 + signal (before, neither signal stopped it)."""
    out, process = hung(misbehave, tmp_path)
    err = signal_twice(process, sig)
    assert process.returncode == 128 + sig, (process.returncode, err)
    assert 'a second signal while instance "Misbehave" was in fmi3DoStep at t = 0.5 s: the run was ended at once' in err, err
    assert f"the 6 rows before it are in {out}" in err, err
    assert [float(r.split(",")[0]) for r in rows(out)] == pytest.approx([0.1 * k for k in range(6)])


@pytest.mark.parametrize("sig", [signal.SIGTERM])
def test_a_second_signal_ends_a_run_hung_in_one_process(misbehave, tmp_path, sig):
    """The same with --no-supervisor: the process ends itself at once, naming the rows' file."""
    out, process = hung(misbehave, tmp_path, "--no-supervisor")
    err = signal_twice(process, sig)
    assert process.returncode == 128 + sig, (process.returncode, err)
    assert "a second signal while an FMU call has not returned: the run ends at once" in err, err
    assert f"{out}.partial" in err, err


@pytest.mark.parametrize("fork", [True, False])
def test_a_campaign_run_whose_worker_dies_fails_alone(misbehave, tmp_path, fork):
    """A campaign over the mixed system (m isolated) whose faults make m segfault or return
    Error from a time on: the segfault runs' rows say the worker died; every other row (the
    healthy run, the Error runs after a segfault on the same thread) is as in a campaign without
    the segfault faults, where no worker dies. Before, every run after the death on its thread
    was recorded as "died" without running."""
    (tmp_path / "Misbehave.fmu").write_bytes(misbehave[3].read_bytes())
    (tmp_path / "Gain.fmu").write_bytes(Path(fmu_path("fmi3", "Gain")).read_bytes())
    ssd = tmp_path / "mixed.ssd"
    ssd.write_text(SYSTEM)
    private = tmp_path / "tmp"
    private.mkdir()

    def campaign(name, items):
        spec = {"system": str(ssd), "times": [0.3, 0.6], "healthy": True,
                "faults": [{"instance": "m", "variable": "fault", "item": item} for item in items],
                "metrics": [{"name": "y", "of": "m.y", "reduce": "final"}, {"name": "gain", "of": "gain.y", "reduce": "max"}]}
        path = tmp_path / f"{name}.json"
        path.write_text(json.dumps(spec))
        out = tmp_path / f"{name}.csv"
        result = harness("campaign", path, "--output", out, "--threads", 1, *([] if fork else ["--no-fork"]),
                         env=dict(os.environ, TMPDIR=str(private)))
        assert result.returncode == 0, result.stderr
        return [line.split(",", 1)[1] for line in out.read_text().splitlines()[1:]]

    both = campaign("both", ["segfault", "error"])
    alone = campaign("alone", ["error"])
    # Runs: healthy, segfault at 0.3 and 0.6, error at 0.3 and 0.6 (alone: healthy, the errors).
    assert len(both) == 5 and len(alone) == 3
    assert [both[0], both[3], both[4]] == alone, "\n".join(both + alone)
    for row in both[1:3]:
        assert "died (SIGSEGV)" in row, row
    assert "misbehaving on purpose" in alone[1] and "died" not in alone[1]
    assert list(private.iterdir()) == [] and workers(private) == []


def runs():
    """(name, arguments) of every run compared isolated and in process."""
    cases = []
    for system, scenario in RUNS:
        args = [ROOT / "systems" / f"{system}.ssd", "--algorithm", "gauss-seidel"]
        if scenario:
            args += ["--scenario", ROOT / "systems" / f"{scenario}.json"]
        cases.append((system + (f"+{scenario}" if scenario else ""), args))
    cases.append(("example1_ofsmc jacobi", [ROOT / "systems" / "example1_ofsmc.ssd", "--algorithm", "jacobi"]))
    return cases


# In process; a worker each; the FMUs dealt to one worker, and to three.
ISOLATIONS = ([], ["--isolate"], ["--isolate=group", "--workers", 1], ["--isolate=group", "--workers", 3])


@pytest.mark.parametrize("name,args", runs(), ids=[n for n, _ in runs()])
def test_isolated_and_in_process_runs_are_byte_identical(name, args, tmp_path):
    outputs = []
    for isolate in ISOLATIONS:
        out = tmp_path / f"out{len(outputs)}.csv"
        result = harness("run", *args, "--output", out, "--quiet", *isolate)
        assert result.returncode == 0, result.stderr
        outputs.append(out.read_bytes())
    for isolate, output in zip(ISOLATIONS[1:], outputs[1:]):
        assert output == outputs[0], f"{name}: the run with {isolate} differs"


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_four_isolated_gains_multi_rate_and_every_type(algorithm, tmp_path, tmp_path_factory):
    gain = fmu_path("fmi2", "Gain")
    ssd = tmp_path / "chain.ssd"
    components = "".join(f'<ssd:Component name="g{i}" source="{gain}"/>' for i in range(1, 5))
    connections = "".join(f'<ssd:Connection startElement="g{i}" startConnector="y" endElement="g{i + 1}" endConnector="u"/>' for i in range(1, 4))
    ssd.write_text(HEADER + f'<ssd:System name="chain"><ssd:Elements>{components}</ssd:Elements>'
                   f'<ssd:Connections>{connections}</ssd:Connections></ssd:System></ssd:SystemStructureDescription>')
    alltypes = build_c_fmu("alltypes", "AllTypes", 3, tmp_path_factory.mktemp("alltypes"))
    cases = [([ssd, "--allow-outside-sources", "--algorithm", algorithm, "--rate", "g3=2", "--set", "g1.u=2", "--step-size", 0.01]),
             ([alltypes, "--step-size", 0.1, "--set", "AllTypes.terminate_at=0.5", "--set", "AllTypes.String_input=isolated"])]
    for args in cases:
        outputs = []
        for isolate in ISOLATIONS:
            out = tmp_path / "out.csv"
            result = harness("run", *args, "--output", out, "--quiet", *isolate)
            assert result.returncode == 0, result.stderr
            outputs.append(out.read_bytes())
        assert all(output == outputs[0] for output in outputs), args[0]


def start_hanging(fmu, tmp_path):
    """A run whose worker hangs at t = 0.5 s: the process, its output and its private TMPDIR."""
    private = tmp_path / "tmp"
    private.mkdir()
    out = tmp_path / "out.csv"
    env = dict(os.environ, TMPDIR=str(private))
    process = subprocess.Popen([os.environ.get("HARNESS", str(ROOT / "target" / "release" / "harness")), "run", str(fmu), "--isolate",
                                "--set", "Misbehave.mode=hang", "--step-size", "0.1", "--output", str(out), "--quiet"],
                               stderr=subprocess.PIPE, text=True, env=env)
    for _ in range(500):
        if workers(private) and out.with_name("out.csv.partial").exists():
            break
        time.sleep(0.01)
    time.sleep(0.2)  # into the hanging step
    return process, out, private


def test_a_worker_killed_from_outside_is_reported(misbehave, tmp_path):
    process, out, private = start_hanging(misbehave[2], tmp_path)
    (worker,) = workers(private)
    os.kill(int(worker), signal.SIGKILL)
    _, stderr = process.communicate(timeout=20)
    assert process.returncode == 1
    assert 'instance "Misbehave" died (SIGKILL) in fmi2DoStep at t = 0.5 s' in stderr, stderr
    assert len(rows(out)) == 6 and list(private.iterdir()) == [] and workers(private) == []


def test_ctrl_c_ends_a_hang(misbehave, tmp_path):
    process, out, private = start_hanging(misbehave[3], tmp_path)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=20)
    assert process.returncode != 0
    assert "killed: the run was stopped by signal 2" in stderr, stderr
    assert len(rows(out)) == 6 and list(private.iterdir()) == [] and workers(private) == []
