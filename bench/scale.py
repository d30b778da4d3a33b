"""Loading at scale: a generated chain of N Gain components, listed in reverse order, read,
loaded (one FMU unpacked once), instantiated, ordered (Gauss-Seidel) and run for one step.

Usage: python bench/scale.py [--sizes 1000,10000]
"""
import argparse
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
HARNESS = ROOT / "target" / "release" / "harness"


def chain(n: int, directory: Path) -> Path:
    shutil.copy(ROOT / "dist" / "fmi2" / "Gain.fmu", directory / "Gain.fmu")
    lines = ['<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="c">',
             '<ssd:System name="c"><ssd:Elements>']
    lines += [f'<ssd:Component name="g{i}" source="Gain.fmu"/>' for i in range(n, 0, -1)]
    lines += ["</ssd:Elements><ssd:Connections>"]
    lines += [f'<ssd:Connection startElement="g{i}" startConnector="y" endElement="g{i + 1}" endConnector="u"/>' for i in range(1, n)]
    lines += ["</ssd:Connections></ssd:System></ssd:SystemStructureDescription>"]
    path = directory / f"chain{n}.ssd"
    path.write_text("\n".join(lines))
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", default="1000,10000")
    args = parser.parse_args()
    print("\nload, instantiate, order and run one step of a reversed chain of N Gain FMUs (wall time)")
    with tempfile.TemporaryDirectory() as tmp:
        for n in map(int, args.sizes.split(",")):
            ssd = chain(n, Path(tmp))
            clock = time.perf_counter()
            out = subprocess.run([HARNESS, "run", ssd, "--algorithm", "gauss-seidel", "--stop-time", "0.001", "--step-size", "0.001",
                                  "--observe", f"g{n}.y", "--output", Path(tmp) / "out.csv", "--quiet"], capture_output=True, text=True)
            wall = time.perf_counter() - clock
            status = "ok" if out.returncode == 0 else "FAILED: " + out.stderr.strip().splitlines()[-1][:200]
            print(f"N = {n:>6}: {wall:.3f} s  {status}")


if __name__ == "__main__":
    main()
