"""Time one CIE 190 UGR table and one IES CU table; print the agreement with the references.

Timings are best-of-N wall times per call on a freshly read file (``luxkit.read``
outside the timer; the per-grid integration caches of the Distribution are built
by the first call, so "cold" is that first call and "warm" the best of the rest).
Targets: under 20 ms each.

Agreement: for each eulumdat-ugr reference file (tests/data/ugr), the max and
mean absolute difference of the table against Relux and DIALux (cells Relux
prints as "<10.0" left out), and against the published CIE 190 table of the
numerical example at SHR 1.

Run: ``python benchmarks/bench_glare.py``
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import luxkit  # noqa: E402
from luxkit.glare import ugr_table  # noqa: E402
from luxkit.utilisation import cu_table, direct_ratios  # noqa: E402

DATA = ROOT / "tests" / "data" / "ugr"


def _reference(name: str) -> np.ndarray:
    rows = [[math.nan if v.startswith("<") else float(v) for v in line.split(",")]
            for line in (DATA / name).read_text().splitlines()]
    return np.array(rows)


def _time(fn, path, repeat: int = 20) -> tuple[float, float]:
    """(cold, warm) seconds of ``fn(dist)`` on a freshly read file."""
    dist = luxkit.read(path)
    t0 = time.perf_counter()
    fn(dist)
    cold = time.perf_counter() - t0
    warm = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(dist)
        warm = min(warm, time.perf_counter() - t0)
    return cold, warm


def main() -> None:
    sample = DATA / "sample_01.ldt"
    ugr_table(luxkit.read(DATA / "sample_11.ldt"))   # module-level caches (room layout, F_T)
    for what, fn in (("UGR table (19 x 10, SHR 0.25)", ugr_table),
                     ("CU table (11 x 18)", cu_table),
                     ("EULUMDAT direct ratios (10)", direct_ratios)):
        cold, warm = _time(fn, sample)
        print(f"{what:32s} cold {cold * 1e3:7.2f} ms   warm {warm * 1e3:7.2f} ms")
    print()
    print(f"{'file':10s} {'Relux max':>9s} {'mean':>6s} {'DIALux max':>10s} {'mean':>6s}")
    worst = {"Relux": 0.0, "Dialux": 0.0}
    for i in range(1, 12):
        got = ugr_table(luxkit.read(DATA / f"sample_{i:02d}.ldt")).table
        cells = []
        for ref in ("Relux", "Dialux"):
            diff = np.abs(got - _reference(f"ugr_table_{i:02d}_{ref}.csv"))
            worst[ref] = max(worst[ref], float(np.nanmax(diff)))
            cells += [f"{np.nanmax(diff):9.2f}", f"{np.nanmean(diff):6.3f}"]
        print(f"sample_{i:02d}  {cells[0]} {cells[1]} {cells[2]:>10s} {cells[3]}")
    cie = ugr_table(luxkit.read(DATA / "sample_11.ldt"), shr=1.0).table
    diff = np.abs(cie - _reference("ugr_table_11_cie190.csv"))
    print(f"\nCIE 190 numerical example (SHR 1): max {diff.max():.2f}, mean {diff.mean():.3f}")
    print(f"worst cell: Relux {worst['Relux']:.2f}, DIALux {worst['Dialux']:.2f}")


if __name__ == "__main__":
    main()
