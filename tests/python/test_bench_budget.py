"""Goal 3's instruction budget (bench/budget.py) charges each FMU what it runs, libm included:
its reading of callgrind's file is checked on a file written here by hand, whose every count is
known, and on a real run against callgrind's own total."""
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "bench"))
import budget as bench  # noqa: E402

# The harness (self 10) calls libc's `main` path (inclusive: everything, 10 + 100 + 20) and
# EkfFdi.so's doStep (inclusive 100 + 30 of libm), then memmove in libc (self 20). EkfFdi (self
# 100) calls sincos in libm twice (self 30 in all). Callgrind writes a call's inclusive cost on
# the line after `calls=`; `cob=` names the callee's object and holds for that call only.
HAND = """version: 1
creator: hand
events: Ir
ob=/x/harness
fl=a.rs
fn=harness::main
5 10
cob=/lib/libc.so.6
cfn=__libc_start_main
calls=1 0
5 160
cob=/tmp/fmu/binaries/linux64/EkfFdi.so
cfn=fmi2DoStep
calls=4 0
6 130
cob=/lib/libc.so.6
cfn=memmove
calls=2 0
7 20
ob=/tmp/fmu/binaries/linux64/EkfFdi.so
fl=lib.rs
fn=fmi2DoStep
1 100
cob=/lib/libm.so.6
cfn=__sincos_fma
calls=3 0
2 10
cob=/lib/libm.so.6
cfn=__sincos_fma
calls=2 0
3 20
ob=/lib/libm.so.6
fl=s_sin.c
fn=__sincos_fma
1 30
ob=/lib/libc.so.6
fl=memmove.S
fn=memmove
1 20
"""


def test_each_fmu_is_charged_its_libm_calls_and_the_rest_of_the_runtime_is_the_harness(tmp_path):
    path = tmp_path / "callgrind.out"
    path.write_text(HAND)
    objects, total = bench.per_object(path)
    assert total == 10 + 100 + 30 + 20
    assert dict(objects) == {"harness": 10 + 20, "EkfFdi.so": 100 + 30}


@pytest.mark.skipif(shutil.which("valgrind") is None, reason="valgrind (make valgrind)")
def test_a_real_run_adds_up_to_callgrinds_own_total(tmp_path):
    # The per-object counts of the FDI example's stepping add up to the total callgrind prints
    # for the collected part (its "Collected" line): nothing is lost or counted twice.
    out, csv = tmp_path / "callgrind.out", tmp_path / "o.csv"
    cmd = bench.callgrind(out, ROOT / "systems" / "fdi_ekf.ssd", "--stop-time", "0.2", "--observe", "plant.theta_1", "--output", csv)
    result = subprocess.run(cmd, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    collected = int(next(l for l in result.stderr.splitlines() if "Collected" in l).split(":")[-1].replace(",", ""))
    objects, total = bench.per_object(out)
    assert total == collected == sum(objects.values())
    assert {"harness", "EkfFdi.so", "HydraulicJoint.so", "RigidTwoLink.so"} <= set(objects)
