"""Every shipped experiment, run by the harness, recorded for comparison across a refactor.

    python tests/runs_unchanged.py record DIR [--harness PATH]   run every systems/*.ssd (and its scenarios) into DIR
    python tests/runs_unchanged.py compare OLD NEW               byte-compare; report columns that differ only in type

A refactor must leave every CSV byte-identical. Where a column's type changed on purpose (a Float64
flag that became a Boolean, an Int32 code that became an Enumeration) its header may differ but its
numeric values must not: `compare` reads such files as numbers and says which columns changed.
Exit code 0 when every run is byte-identical or differs only in the way just described.
"""
import argparse
import csv
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# (system, scenario or None): every system as shipped, and the fault scenarios the tests use.
RUNS = [(p.stem, None) for p in sorted((ROOT / "systems").glob("*.ssd"))] + [
    ("fdi_ekf", "tach2_dead"),
    ("fdi_ekf", "encoder1_stuck"),
    ("fdi_ekf", "tach1_bias"),
    ("fdi_hydraulic", "joint2_supply_loss"),
    ("fdi_hydraulic", "tach2_dead"),
]


def record(directory, harness):
    directory.mkdir(parents=True, exist_ok=True)
    for system, scenario in RUNS:
        name = system + (f"+{scenario}" if scenario else "")
        cmd = [harness, "run", ROOT / "systems" / f"{system}.ssd", "--algorithm", "gauss-seidel",
               "--output", directory / f"{name}.csv", "--quiet"]
        if scenario:
            cmd += ["--scenario", ROOT / "systems" / f"{scenario}.json"]
        result = subprocess.run(list(map(str, cmd)), capture_output=True, text=True)
        print(f"{name}: exit {result.returncode}", result.stderr.strip().splitlines()[-1:] if result.returncode else "")


def rows(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def compare(old, new):
    failures = 0
    for a in sorted(old.glob("*.csv")):
        b = new / a.name
        if not b.exists():
            print(f"{a.name}: missing in {new}")
            failures += 1
            continue
        if a.read_bytes() == b.read_bytes():
            print(f"{a.name}: byte-identical")
            continue
        ra, rb = rows(a), rows(b)
        if ra[0] != rb[0] or len(ra) != len(rb):
            print(f"{a.name}: header or row count differs")
            failures += 1
            continue
        changed = sorted({ra[0][j] for x, y in zip(ra[1:], rb[1:]) for j, (u, v) in enumerate(zip(x, y)) if u != v})
        numeric = all(float(u) == float(v) for x, y in zip(ra[1:], rb[1:]) for u, v in zip(x, y))
        print(f"{a.name}: columns written differently: {', '.join(changed)}; values {'equal' if numeric else 'DIFFER'}")
        failures += not numeric
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("record")
    r.add_argument("directory", type=pathlib.Path)
    r.add_argument("--harness", default=str(ROOT / "target" / "release" / "harness"))
    c = sub.add_parser("compare")
    c.add_argument("old", type=pathlib.Path)
    c.add_argument("new", type=pathlib.Path)
    args = parser.parse_args()
    if args.command == "record":
        record(args.directory, args.harness)
    else:
        sys.exit(1 if compare(args.old, args.new) else 0)


if __name__ == "__main__":
    main()
