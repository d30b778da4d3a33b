"""`harness design` (the `design` crate): the fault-tolerant design of a redundant planar arm,
EQ 1-2 and Table 1 of SAND97-0522, against independent computations: numpy's SVD for sigma,
sampling of the locked arm's workspace for the holes, scipy's SLSQP from many starts for the
global optimum (design_reference.py)."""
import json

import numpy as np
import pytest

import design_reference as ref
from conftest import fmu_path, harness

TABLE_1 = {1: ([34.9, 72.2, -84.2], [0.89, 0.60, 0.91]), 2: ([37.5, 58.9, -78.2], [0.60, 0.75, 1.06])}


def design(*args):
    out = harness("design", "--json", *args)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def evaluate(theta_deg, lengths, w_d=1):
    return design("--hole-weight", w_d, "--evaluate", ",".join(map(str, list(theta_deg) + list(lengths))))


@pytest.mark.parametrize("case", [1, 2])
def test_sigma_and_holes_of_table_1_against_numpy_and_sampling(case):
    theta_deg, lengths = TABLE_1[case]
    got = evaluate(theta_deg, lengths)["evaluation"]
    theta, lengths = np.radians(theta_deg), np.array(lengths)
    for i, c in enumerate([[0], [1], [2]]):
        assert got["sigma"][i] == pytest.approx(ref.sigma(theta, lengths, c), abs=1e-12)
        assert got["holes"][i] == pytest.approx(ref.hole(theta, lengths, c), abs=1e-12)
        # The hole by construction: every reachable point of the locked arm, by sampling its
        # free joints; the hole's radius is the nearest one's distance from the fixed point.
        rng = np.random.default_rng(i)
        free = [j for j in range(3) if j not in c]
        samples = np.tile(theta, (200_000, 1))
        samples[:, free] = rng.uniform(-np.pi, np.pi, (200_000, len(free)))
        phi = np.cumsum(samples, axis=1)
        tips = np.stack([(lengths * np.cos(phi)).sum(axis=1), (lengths * np.sin(phi)).sum(axis=1)], axis=1)
        fixed = ref.points(theta, lengths)[free[0]]
        inner = np.linalg.norm(tips - fixed, axis=1).min()
        # 200 000 samples of a two-joint annulus: the nearest lands within 2e-3 of the rim.
        assert np.sqrt(got["holes"][i]) == pytest.approx(inner, abs=2e-3), (case, c)


def test_the_printed_rows_miss_the_constraints_and_cost_more_than_the_optimum():
    for w_d in (0, 1):
        best = design("--hole-weight", w_d, "--starts", 100)["minima"][0]
        assert best["evaluation"]["position_residual"] < 1e-9 and abs(best["evaluation"]["length_residual"]) < 1e-9
        for case, (theta_deg, lengths) in TABLE_1.items():
            out = evaluate(theta_deg, lengths, w_d)
            # ERRATA: both rows land about 0.03 from the target; row 2's lengths add to 2.41.
            assert 0.025 < out["evaluation"]["position_residual"] < 0.04
            near_design, near = out["nearest_feasible"]
            assert near["position_residual"] < 1e-9
            assert best["evaluation"]["cost"] <= near["cost"] + 1e-12, (w_d, case)


@pytest.mark.parametrize("w_d,cost", [(0, -0.923776207), (1, -0.377953791)])
def test_the_global_optimum_is_scipys(w_d, cost):
    ours = design("--hole-weight", w_d, "--starts", 100, "--seed", 3)["minima"][0]["evaluation"]["cost"]
    theirs, _ = ref.solve(w_d, starts=40, seed=1)
    assert ours == pytest.approx(theirs, abs=1e-6)
    assert ours == pytest.approx(cost, abs=1e-8)  # README's snapshot, held by scipy above


def test_the_design_runs_as_a_system(tmp_path):
    """design -> system in one command: the .ssv binds RigidArm3's lengths and nominal angles, and
    the arm then starts with its end effector on the target."""
    out = harness("design", "--starts", 20, "--ssv", tmp_path / "design.ssv", "--plot", tmp_path / "design.png")
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "design.png").read_bytes()[:4] == b"\x89PNG"
    (tmp_path / "RigidArm3.fmu").write_bytes(open(fmu_path("fmi2", "RigidArm3"), "rb").read())
    (tmp_path / "arm.ssd").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="arm">'
        '<ssd:System name="arm"><ssd:Elements><ssd:Component name="arm" source="RigidArm3.fmu"><ssd:ParameterBindings>'
        '<ssd:ParameterBinding source="design.ssv"/></ssd:ParameterBindings></ssd:Component></ssd:Elements></ssd:System>'
        '</ssd:SystemStructureDescription>\n')
    run = harness("run", tmp_path / "arm.ssd", "--stop-time", 0.01, "--observe", "arm.tip_x,arm.tip_y", "--output", tmp_path / "o.csv")
    assert run.returncode == 0, run.stderr
    x, y = (float(v) for v in (tmp_path / "o.csv").read_text().splitlines()[1].split(",")[1:])
    assert (x, y) == pytest.approx((2 * np.cos(np.pi / 4), 2 * np.sin(np.pi / 4)), abs=1e-9)


@pytest.mark.parametrize("args,message", [
    (["--target", "2.5,45"], "out of reach"),
    (["--links", "2"], "at least 3"),
    (["--weights", "nan,1,1"], "weights"),
    (["--min-length=-1"], "minimum link length"),
    (["--evaluate", "30,60,-80,0.9,0,1.5"], "lengths must be positive"),
    # Counted before any is enumerated: C(30, 15) lock sets would be gigabytes.
    (["--links", "30", "--locked", "15"], "15 locked joints of 30: more than 1000 lock sets"),
    (["--links", "51"], "at most 50"),
])
def test_bad_input_is_a_clear_message_and_a_non_zero_exit(args, message):
    out = harness("design", *args)
    assert out.returncode != 0 and message in out.stderr, out.stderr
