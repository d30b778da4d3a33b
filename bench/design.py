"""Time to the global optimum of the fault-tolerant design (EQ 2, the report's 3-link case) by
`harness design` (seeded multi-start Nelder-Mead on the exactly feasible parametrisation) beside
scipy's SLSQP from the same number of starts (tests/python/design_reference.py), in one run. Both
costs are printed: they must agree.

Usage: python bench/design.py [--starts 300]"""
import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
import design_reference  # noqa: E402

HARNESS = ROOT / "target" / "release" / "harness"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--starts", type=int, default=300)
    args = parser.parse_args()
    print(f"\nfault-tolerant design, 3 links, {args.starts} starts: wall time [s] and best cost")
    print(f"{'case':<10}{'harness design':>16}{'cost':>16}{'scipy SLSQP':>16}{'cost':>16}")
    for w_d in (0, 1):
        clock = time.perf_counter()
        out = subprocess.run([HARNESS, "design", "--json", "--hole-weight", str(w_d), "--starts", str(args.starts)], capture_output=True,
                             text=True, check=True)
        ours_time = time.perf_counter() - clock
        ours = json.loads(out.stdout)["minima"][0]["evaluation"]["cost"]
        clock = time.perf_counter()
        theirs, _ = design_reference.solve(w_d, starts=args.starts)
        theirs_time = time.perf_counter() - clock
        print(f"{'w_d = ' + str(w_d):<10}{ours_time:>16.3f}{ours:>16.9f}{theirs_time:>16.3f}{theirs:>16.9f}")
        assert abs(ours - theirs) < 1e-6, (ours, theirs)


if __name__ == "__main__":
    main()
