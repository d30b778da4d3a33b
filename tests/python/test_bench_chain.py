"""The master-overhead benchmark's own pieces (bench/chain.py, issue 23 goal 1) are right before
their figures are believed:

- the bare C loop (bench/bare.c), whose time is taken as the time inside the FMUs, is the same
  Jacobi master as the harness: on a chain of AllTypes C FMUs both give the last FMU's output
  bit for bit (each link delays by a step, Float64 output = input + t), and it is the value
  worked out by hand here;
- fmpy's container FMU, built as the bench builds it, steps the chain: its output is the
  first input plus N times the time (value reference 0 is the container's time; with u at 0,
  reading y gave back u's mapping, and the Gain chain's check passed on that)."""
import sys

import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "bench"))
import chain as bench  # noqa: E402

N = 4


def chained_output(n, steps, h, u0, delay):
    """The last AllTypes output of a chain whose link i adds t and takes `delay` steps: after
    step k (time k h), FMU i outputs (its input, FMU i-1's output `delay` steps ago) + k h."""
    outputs = [[u0 + k * h for k in range(steps + 1)]]
    for _ in range(1, n):
        before = outputs[-1]
        outputs.append([before[max(k - delay, 0)] + k * h for k in range(steps + 1)])
    return outputs[-1][steps]


@pytest.fixture(scope="module", params=[2, 3])
def chain(request, tmp_path_factory):
    work = tmp_path_factory.mktemp(f"chain{request.param}")
    return bench.alltypes(request.param, work), work


def last_row_value(path):
    return float(path.read_text().splitlines()[-1].split(",")[1])


def test_the_bare_loop_is_the_harness_bit_for_bit(chain, monkeypatch):
    c, work = chain
    monkeypatch.setattr(bench, "STOP", 1.0)
    monkeypatch.setattr(bench, "STEPS", 1000)
    ssp = bench.chain_ssd(c, N, work)
    bench.harness(c, N, ssp, work)
    harness_last = last_row_value(work / f"h{N}.csv")
    _, out = bench.bare_run(c, N, work)
    # In floating point, the same sums in the same order as the hand computation (a Jacobi
    # link delays by one step).
    expected = chained_output(N, 1000, 1e-3, bench.U0, 1)
    assert out == harness_last == pytest.approx(expected, abs=1e-12), (out, harness_last, expected)


def test_the_container_steps_the_chain(chain, monkeypatch):
    c, work = chain
    monkeypatch.setattr(bench, "STOP", 1.0)
    monkeypatch.setattr(bench, "STEPS", 1000)
    _, last = bench.container_run(c, N, work)
    # The container passes its connections on in order after each step, and AllTypes's output
    # follows its input at once (direct feedthrough): no link delays, U0 + N t.
    assert last == pytest.approx(chained_output(N, 1000, 1e-3, bench.U0, 0), abs=1e-9)
    assert last == pytest.approx(bench.U0 + N * 1.0, abs=1e-9)
