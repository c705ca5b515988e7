"""Time an emergency spacing table and a scene check (luxkit.emergency).

1. A spacing table of 6 mounting heights (2.5, 3, 3.5, 4, 5, 6 m) x 3 cases (along a 2 m
   route, to an end wall, on an open area) for one file: luxkit's sample downlight in
   emergency mode (its flux times an emergency ballast lumen factor of 0.05), EN
   1838:2013, resolution 0.01 m (:func:`luxkit.emergency.spacing_table`): best-of-N warm
   wall time, and the cold one (first call of the process: the engine's kernels loaded
   from their disk cache). Target: under 1 s.
2. The sample scene ``data/scenes/emergency.toml`` (an L-shaped corridor, a lobby, an
   extinguisher; 8 emergency luminaires) loaded and checked by EN 1838:2013 and 2024.

Run: ``nice -n 10 python3 benchmarks/bench_emergency.py``
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import luxkit  # noqa: E402
from luxkit.emergency import check, load_emergency, spacing_table  # noqa: E402

HEIGHTS_M = (2.5, 3.0, 3.5, 4.0, 5.0, 6.0)


def main() -> None:
    dist = luxkit.read(ROOT / "data" / "scenes" / "luminaires" / "downlight.ies")
    flux = 0.05 * float(luxkit.luminous_flux(dist))
    t0 = time.perf_counter()
    table = spacing_table(dist, HEIGHTS_M, 2.0, flux_lm=flux)
    cold = time.perf_counter() - t0
    warm = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        spacing_table(dist, HEIGHTS_M, 2.0, flux_lm=flux)
        warm = min(warm, time.perf_counter() - t0)
    print(f"spacing table {len(HEIGHTS_M)} heights x 3 cases ({flux:.0f} lm, EN 1838:2013, "
          f"{table.engine_calls} engine calls): cold {cold:.2f} s, warm {warm:.2f} s "
          "(target < 1 s)")
    for r in table.rows:
        print(f"  h {r.height_m:g} m {r.case:9s}: {r.spacing_m} m; {r.next_spacing_m} m fails "
              f"on {r.next_failure}")
    t0 = time.perf_counter()
    res = check(load_emergency(ROOT / "data" / "scenes" / "emergency.toml"))
    print(f"sample scene: {time.perf_counter() - t0:.2f} s; "
          + "; ".join(a.summary() for a in res.assessments))


if __name__ == "__main__":
    main()
