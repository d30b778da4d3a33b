"""Every count that allocates or loops has a bound, stated in its message with the option that
raises it, checked before anything runs: a campaign's runs, a plan's samples per segment, a
cross-check's row shifts, and the bytes an FMU archive may unpack to."""
import json
import resource
import shutil
import struct
import subprocess
import zipfile

from conftest import HARNESS, ROOT, fmu_path, harness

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


def lying_zip_bomb(path, declared=1024, actual=64 << 20):
    """Gain.fmu plus resources/bomb.bin: `actual` zero bytes, deflated (about 64 kB), whose local
    and central headers both declare `declared` bytes, so that only the bytes counted while
    unpacking show what it is."""
    shutil.copy(fmu_path("fmi2", "Gain"), path)
    with zipfile.ZipFile(path, "a", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr("resources/bomb.bin", bytes(actual))
    with zipfile.ZipFile(path) as z:
        local = z.getinfo("resources/bomb.bin").header_offset
    data = bytearray(path.read_bytes())
    struct.pack_into("<I", data, local + 22, declared)
    central = data.find(b"PK\x01\x02")
    while central >= 0:
        name_length = struct.unpack_from("<H", data, central + 28)[0]
        if data[central + 46:central + 46 + name_length] == b"resources/bomb.bin":
            struct.pack_into("<I", data, central + 24, declared)
        central = data.find(b"PK\x01\x02", central + 4)
    path.write_bytes(bytes(data))


def test_a_zip_bomb_that_lies_about_its_size_is_stopped_at_the_cap_while_streaming(tmp_path):
    """The archive declares 1 kB but inflates to 64 MiB: refused once the bytes written pass
    --max-unpacked-size (16 MB here). The harness runs with a file-size limit of 20 MB
    (RLIMIT_FSIZE), so had it written past the cap it would have failed with "File too large"
    instead: the disk it wrote stayed under the cap. Nothing is left in its TMPDIR."""
    bomb = tmp_path / "Gain.fmu"
    lying_zip_bomb(bomb)
    private = tmp_path / "tmp"
    private.mkdir()
    limit = 20_000_000
    result = subprocess.run([HARNESS, "run", bomb, "--stop-time", "0.1", "--output", tmp_path / "o.csv",
                             "--max-unpacked-size", "16000000"], capture_output=True, text=True,
                            env={"TMPDIR": str(private), "PATH": "/usr/bin:/bin"},
                            preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit)))
    assert result.returncode == 1, result.stderr
    assert 'unpacks to more than the limit of 16000000 bytes (at "resources/bomb.bin"; see --max-unpacked-size)' in result.stderr, \
        result.stderr
    assert "too large" not in result.stderr.lower()
    assert list(private.iterdir()) == []
    assert not (tmp_path / "o.csv").exists()
    # Under a cap it fits, the same archive runs (its FMU is a good Gain).
    result = harness("run", bomb, "--stop-time", "0.1", "--output", tmp_path / "o.csv", "--max-unpacked-size", "100000000")
    assert result.returncode == 0, result.stderr
