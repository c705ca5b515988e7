"""Cold start of ``luxkit info FILE`` and ``luxkit units 500 lx fc``: wall time and heavy imports.

Each command runs in a fresh interpreter (median of ``--runs``); the baseline is
``python -c pass`` and ``import numpy``. Then one run under ``-X importtime``
lists which heavy modules the command imported and the slowest top-level imports.
Target (issue 15): ``luxkit info`` on a small file under 0.5 s.

    PYTHONPATH=$PWD python3 benchmarks/bench_cold_start.py [--runs 7]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SMALL = REPO / "data" / "ies_samples" / "downlight.ies"
HEAVY = ("numba", "pyvista", "vtk", "matplotlib", "scipy", "colour", "trimesh", "pandas",
         "dask")
COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "import numpy": ["-c", "import numpy"],
    f"luxkit info {SMALL.name}": ["-m", "cli.main", "info", str(SMALL)],
    f"luxkit info {SMALL.name} --json": ["-m", "cli.main", "info", str(SMALL), "--json"],
    "luxkit units 500 lx fc": ["-m", "cli.main", "units", "500", "lx", "fc"],
}


def _env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = f"{REPO}{os.pathsep}{env.get('PYTHONPATH', '')}"
    return env


def _wall_s(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, *args], env=_env(), check=True, capture_output=True)
    return time.perf_counter() - t0


def _imports(args: list[str]) -> tuple[list[str], list[tuple[float, str]]]:
    err = subprocess.run([sys.executable, "-X", "importtime", *args], env=_env(), check=True,
                         capture_output=True, text=True).stderr
    heavy, top = set(), []
    for line in err.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line.split("|")
        module = name.strip()
        if module.split(".")[0] in HEAVY:
            heavy.add(module.split(".")[0])
        if not name.startswith("  ") and cumulative.strip().isdigit():
            top.append((int(cumulative) / 1e6, module))
    return sorted(heavy), sorted(top, reverse=True)[:5]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    runs = parser.parse_args().runs
    print(f"{'command':<34} {'median s':>9} {'min s':>7}  heavy modules imported")
    for label, args in COMMANDS.items():
        _wall_s(args)  # warm the file cache and any kernel cache
        times = [_wall_s(args) for _ in range(runs)]
        heavy, top = _imports(args)
        print(f"{label:<34} {statistics.median(times):9.3f} {min(times):7.3f}  "
              f"{', '.join(heavy) or '-'}")
        if label.startswith("luxkit"):
            print("    slowest imports: " + ", ".join(f"{m} {s:.2f} s" for s, m in top))


if __name__ == "__main__":
    main()
