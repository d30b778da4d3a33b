"""Campaigns beyond one machine (issue 24): `harness campaign --shard I/N` and `campaign merge`,
the table as Parquet, and a real one-node Slurm cluster running the shards as a job array.

The campaign: systems/fdi_ekf.ssd, six faults (sensor and actuator) at 1 s and 2 s, two seeds, a
healthy run per seed: 26 runs. Checked: the shards merged give the single run's table byte for
byte, as CSV and as Parquet, whatever order the shards come in; pandas and polars read the
Parquet table with the CSV's values, and its metadata carries each column's unit and the
provenance; merge refuses a missing shard, a shard of another campaign, a run cut short; and
the Slurm array of 4 tasks (slurm-wlm and munge from Debian, the daemons started here as root
and stopped at the end, even when the test fails) merges to the local table byte for byte."""
import json
import os
import shutil
import signal
import socket
import subprocess
import time

import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest

from conftest import HARNESS, ROOT, harness

FAULTS = [("sensors", "fault_tach_1", "zero"), ("sensors", "fault_tach_2", "zero"), ("sensors", "fault_encoder_2", "stuck"),
          ("joint1", "fault_A", "supply_loss"), ("joint2", "fault_B", "leakage"), ("sensors", "fault_tach_2", "bias_jump")]
METRICS = [("isolated", "fdi.isolated", "final"), ("isolated_at", "fdi.isolated", "first_change"),
           ("theta_2_max", "plant.theta_2", "max"), ("torque_1", "joint1.torque", "max_abs")]
RUNS = 2 * (1 + len(FAULTS) * 2)


def write_spec(directory, **changes):
    body = {"system": str(ROOT / "systems" / "fdi_ekf.ssd"), "times": [1.0, 2.0], "seeds": [1, 2], "seed_variables": ["sensors.seed"],
            "healthy": True, "faults": [{"instance": i, "variable": v, "item": x} for i, v, x in FAULTS],
            "metrics": [{"name": n, "of": o, "reduce": r} for n, o, r in METRICS]}
    body.update(changes)
    path = directory / "campaign.json"
    path.write_text(json.dumps(body))
    return path


def ok(result):
    assert result.returncode == 0, result.stderr
    return result


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The campaign run in one go, as CSV and as Parquet, and its shards run one by one."""
    tmp = tmp_path_factory.mktemp("shards")
    spec = write_spec(tmp)
    ok(harness("campaign", spec, "--threads", 2, "--output", tmp / "local.csv"))
    ok(harness("campaign", spec, "--output", tmp / "local.parquet"))
    for i in range(4):
        ok(harness("campaign", spec, "--shard", f"{i}/4", "--output", tmp / f"shard{i}.csv"))
    return tmp, spec


def test_shards_merge_into_the_single_runs_table_byte_for_byte(local):
    tmp, _ = local
    sizes = [len((tmp / f"shard{i}.csv").read_text().splitlines()) - 1 for i in range(4)]
    assert sizes == [6, 7, 6, 7] and sum(sizes) == RUNS, sizes
    # Shuffled on purpose: merge sorts by run, not by argument order.
    shards = [tmp / f"shard{i}.csv" for i in (2, 0, 3, 1)]
    ok(harness("campaign", "merge", *shards, "--output", tmp / "merged.csv"))
    ok(harness("campaign", "merge", *shards, "--output", tmp / "merged.parquet"))
    assert (tmp / "merged.csv").read_bytes() == (tmp / "local.csv").read_bytes()
    assert (tmp / "merged.parquet").read_bytes() == (tmp / "local.parquet").read_bytes()
    merged = json.loads((tmp / "merged.csv.provenance.json").read_text())
    assert merged["runs"] == RUNS and len(merged["mergedFrom"]) == 4 and "shard" not in merged


def test_pandas_and_polars_read_the_parquet_table_with_units(local):
    tmp, spec = local
    text = pd.read_csv(tmp / "local.csv")
    frame = pd.read_parquet(tmp / "local.parquet")
    assert list(frame.columns) == ["run", "fault", "time", "seed", "fault_time", *[n for n, _, _ in METRICS], "error"]
    assert frame["run"].tolist() == list(range(RUNS)) and str(frame["run"].dtype) == "int64"
    for name, _, _ in METRICS:
        # Bit for bit: the CSV's shortest round-trip digits parse to the same doubles.
        assert frame[name].tolist() == text[name].tolist(), name
    assert frame["fault"].tolist() == text["fault"].tolist()
    assert frame["error"].isna().all() and frame["time"].isna().sum() == 2, "healthy runs have no trigger, no run failed"
    # The numbers say something: a dead tachometer is isolated as tach_1/tach_2 (items 2/4).
    assert set(frame.loc[frame["fault"] == "sensors.fault_tach_2=zero", "isolated"]) == {4.0}
    assert (frame.loc[frame["fault"] == "none", "isolated"] == 0).all()
    polars = pl.read_parquet(tmp / "local.parquet")
    assert polars.schema["run"] == pl.Int64 and polars.schema["torque_1"] == pl.Float64 and polars.schema["fault"] == pl.String
    assert polars["torque_1"].to_list() == text["torque_1"].tolist()
    metadata = pq.read_metadata(tmp / "local.parquet").metadata
    columns = {c["name"]: c for c in json.loads(metadata[b"harness.schema"])}
    assert (columns["torque_1"]["unit"], columns["isolated_at"]["unit"], columns["fault_time"]["unit"]) == ("N.m", "s", "s")
    assert columns["theta_2_max"]["unit"] == "rad" and "the maximum of plant.theta_2" in columns["theta_2_max"]["description"]
    assert "4 = tach_2" in columns["isolated"]["description"]
    assert set(pl.read_parquet_metadata(tmp / "local.parquet")) == {"harness.schema", "harness.provenance"}
    provenance = json.loads(metadata[b"harness.provenance"])
    assert provenance["spec"] == json.loads(spec.read_text()) and provenance["runs"] == RUNS
    assert "threads" not in provenance and "wallSeconds" not in provenance, "how it ran stays out: shards and a single run agree"


def test_traces_in_long_and_wide_layouts_agree_with_the_table(local, tmp_path):
    tmp, spec = local
    for layout in ("long", "wide"):
        ok(harness("campaign", spec, "--threads", 2, "--traces", tmp_path / f"{layout}.parquet", "--trace-layout", layout,
                   "--output", tmp_path / f"{layout}.csv"))
        # The traces change nothing in the table.
        assert (tmp_path / f"{layout}.csv").read_bytes() == (tmp / "local.csv").read_bytes()
    table = pd.read_csv(tmp / "local.csv")
    wide = pd.read_parquet(tmp_path / "wide.parquet").sort_values(["run", "time"], kind="stable")
    variables = ["fdi.isolated", "plant.theta_2", "joint1.torque"]
    assert list(wide.columns) == ["run", "time", *variables]
    assert sorted(wide["run"].unique()) == list(range(RUNS)) and (wide.groupby("run").size() == 4001).all()
    # Each run's metrics, reduced again from its trace: the same numbers.
    by_run = wide.groupby("run")
    assert (by_run["joint1.torque"].apply(lambda s: s.abs().max()).to_numpy() == table["torque_1"].to_numpy()).all()
    assert (by_run["plant.theta_2"].max().to_numpy() == table["theta_2_max"].to_numpy()).all()
    assert (by_run["fdi.isolated"].last().to_numpy() == table["isolated"].to_numpy()).all()
    long = pl.read_parquet(tmp_path / "long.parquet")
    assert long.columns == ["run", "time", "variable", "value"] and long.height == 3 * len(wide)
    pivot = long.pivot(on="variable", index=["run", "time"], values="value").sort(["run", "time"])
    assert pivot["joint1.torque"].to_list() == wide["joint1.torque"].tolist()
    units = {c["name"]: c["unit"] for c in json.loads(pq.read_metadata(tmp_path / "wide.parquet").metadata[b"harness.schema"])}
    assert (units["time"], units["joint1.torque"], units["plant.theta_2"]) == ("s", "N.m", "rad")


def test_merge_refuses_what_is_not_one_whole_campaign(local, tmp_path):
    tmp, _ = local
    shards = [tmp / f"shard{i}.csv" for i in range(4)]
    missing = harness("campaign", "merge", *shards[:3], "--output", tmp_path / "m.csv")
    assert missing.returncode != 0 and "shards 3/4 are missing" in missing.stderr, missing.stderr
    twice = harness("campaign", "merge", *shards, shards[1], "--output", tmp_path / "m.csv")
    assert twice.returncode != 0 and "are both shard 1/4" in twice.stderr, twice.stderr
    other = write_spec(tmp_path, times=[1.5])
    ok(harness("campaign", other, "--shard", "0/4", "--output", tmp_path / "other0.csv"))
    mixed = harness("campaign", "merge", tmp_path / "other0.csv", *shards[1:], "--output", tmp_path / "m.csv")
    assert mixed.returncode != 0 and "from another campaign" in mixed.stderr, mixed.stderr
    cut = tmp_path / "cut.csv"
    shutil.copy(shards[0].with_name("shard0.csv.provenance.json"), tmp_path / "cut.csv.provenance.json")
    cut.write_text(shards[0].read_text().rstrip("\n"))
    torn = harness("campaign", "merge", cut, *shards[1:], "--output", tmp_path / "m.csv")
    assert torn.returncode != 0 and "cut short" in torn.stderr, torn.stderr
    assert not (tmp_path / "m.csv").exists(), "nothing written when the merge is refused"
    bad = harness("campaign", other, "--shard", "4/4")
    assert bad.returncode != 0 and "0 <= I < N" in bad.stderr
    parquet_shard = harness("campaign", other, "--shard", "0/2", "--output", tmp_path / "s.parquet")
    assert parquet_shard.returncode != 0 and "merge them into a .parquet table" in parquet_shard.stderr


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop(pidfile, name):
    """Stop the daemon whose pid is in `pidfile`: TERM, then KILL after 10 s."""
    try:
        pid = int(pidfile.read_text().split()[0])
    except (OSError, ValueError, IndexError):
        return
    try:
        os.kill(pid, signal.SIGTERM)
        for _ in range(100):
            os.kill(pid, 0)
            time.sleep(0.1)
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        return
    print(f"{name} (pid {pid}) needed SIGKILL")


@pytest.fixture
def cluster(tmp_path):
    """A one-node Slurm cluster of this machine: munged (its own key and socket), slurmctld and
    slurmd on free ports, `ProctrackType=proctrack/linuxproc`, `TaskPlugin=task/none`; stopped
    when the test ends, however it ends."""
    if os.geteuid() != 0:
        pytest.skip("starting slurmctld and slurmd needs root (CI runs as root)")
    for tool in ("mungekey", "munged", "slurmctld", "slurmd", "sbatch", "sinfo"):
        assert shutil.which(tool), f"{tool} is missing: `make slurm` installs Debian's slurm-wlm and munge"
    directory = tmp_path / "slurm"
    for sub in ("state", "spool"):
        (directory / sub).mkdir(parents=True)
    os.chmod(tmp_path, 0o755)
    host = subprocess.run(["hostname", "-s"], capture_output=True, text=True, check=True).stdout.strip()
    munge_socket = directory / "munge.socket"
    conf = directory / "slurm.conf"
    conf.write_text("\n".join([
        # Addresses given, so that the test does not depend on the host name resolving.
        "ClusterName=harness", f"SlurmctldHost={host}(127.0.0.1)", "SlurmUser=root", "SlurmdUser=root",
        "AuthType=auth/munge", f"AuthInfo=socket={munge_socket}",
        "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
        f"StateSaveLocation={directory / 'state'}", f"SlurmdSpoolDir={directory / 'spool'}",
        f"SlurmctldPidFile={directory / 'slurmctld.pid'}", f"SlurmdPidFile={directory / 'slurmd.pid'}",
        f"SlurmctldPort={free_port()}", f"SlurmdPort={free_port()}",
        "SchedulerType=sched/backfill", "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core",
        "ReturnToService=2", "MpiDefault=none", "JobCompType=jobcomp/none", "AccountingStorageType=accounting_storage/none",
        f"SlurmctldLogFile={directory / 'slurmctld.log'}", f"SlurmdLogFile={directory / 'slurmd.log'}",
        f"NodeName={host} NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN",
        "PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP", ""]))
    env = {**os.environ, "SLURM_CONF": str(conf), "HARNESS": HARNESS}
    daemons = []
    try:
        subprocess.run(["mungekey", "--create", "--keyfile", directory / "munge.key"], check=True, capture_output=True)
        subprocess.run(["munged", "--force", f"--socket={munge_socket}", f"--key-file={directory / 'munge.key'}",
                        f"--log-file={directory / 'munged.log'}", f"--pid-file={directory / 'munged.pid'}",
                        f"--seed-file={directory / 'munged.seed'}"], check=True, capture_output=True)
        daemons.append((directory / "munged.pid", "munged"))
        for daemon in ("slurmctld", "slurmd"):
            subprocess.run([daemon, "-f", conf], check=True, capture_output=True, env=env)
            daemons.append((directory / f"{daemon}.pid", daemon))
        for _ in range(300):
            state = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=env).stdout.strip()
            if state == "idle":
                break
            time.sleep(0.1)
        else:
            logs = "\n".join((directory / f"{d}.log").read_text()[-2000:] for d in ("slurmctld", "slurmd") if (directory / f"{d}.log").exists())
            pytest.fail(f"the node did not come up idle (sinfo: {state!r}):\n{logs}")
        yield env, directory
    finally:
        for pidfile, name in reversed(daemons):
            stop(pidfile, name)


def test_a_slurm_job_array_runs_the_shards_and_merges_to_the_local_table(local, cluster, tmp_path):
    tmp, spec = local
    env, directory = cluster
    out = tmp_path / "array"
    script = ROOT / "harness" / "slurm" / "campaign-array.sbatch"
    result = subprocess.run(["sbatch", "--wait", "--array=0-3", f"--chdir={tmp_path}", "--export=ALL", script, spec, out],
                            capture_output=True, text=True, env=env, timeout=600)
    logs = "\n".join(p.read_text()[-1500:] for p in sorted(tmp_path.glob("harness-campaign-*.log")))
    assert result.returncode == 0, f"{result.stdout}{result.stderr}\n{logs}"
    assert sorted(p.name for p in out.glob("shard-*.csv")) == [f"shard-{i}.csv" for i in range(4)], logs
    for i in range(4):
        assert json.loads((out / f"shard-{i}.csv.provenance.json").read_text())["shard"] == f"{i}/4"
    ok(harness("campaign", "merge", *sorted(out.glob("shard-*.csv")), "--output", tmp_path / "array.parquet"))
    ok(harness("campaign", "merge", *sorted(out.glob("shard-*.csv")), "--output", tmp_path / "array.csv"))
    assert (tmp_path / "array.parquet").read_bytes() == (tmp / "local.parquet").read_bytes()
    assert (tmp_path / "array.csv").read_bytes() == (tmp / "local.csv").read_bytes()
