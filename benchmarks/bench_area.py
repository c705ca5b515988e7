"""The cost of area sources: the sample office with and without them.

Run from the repository root::

    PYTHONPATH=$PWD python3 benchmarks/bench_area.py [--repeat 5] [--threads N]

Times :meth:`luxkit.scene.Scene.compute` of data/scenes/office.toml (six 0.15 m
disc downlights and the 1.2 m x 0.2 m desk light) twice: as loaded (every
luminaire with an opening is an area source where the rule asks for one) and
with ``point_source = true`` for all, both the direct light alone and the total
light (direct + interreflections, the scene's default). Each is the best of
``--repeat`` runs (wall clock and this process's CPU time) after one warm-up run.
Also prints the point-luminaire pairs each luminaire spent on the area model
(the near points x their sub-sources) and the desk-top average of both runs.

The machine is shared: wall times of short runs carry the thread pool's wake-up
under load (numba's parallel kernel), so ``--threads 1`` (NUMBA_NUM_THREADS)
gives the steadier ratio.

Measured (2026-12-22, --repeat 3 --threads 1, shared 2-core machine, load 4): the
office's default run (direct + interreflections) 3.43 s CPU with area sources against
2.80 s as points (1.23x); the direct light alone 0.111 s against 0.021 s (5.2x: the
desk light's 20 m switch distance puts every point of the room in its near field, and
planning the sub-sources is Python).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _best(fn, repeat: int):
    fn()
    wall, cpu, out = [], [], None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(wall), min(cpu), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--threads", type=int, default=None,
                    help="NUMBA_NUM_THREADS for this run (default: numba's own)")
    args = ap.parse_args()
    if args.threads:
        os.environ["NUMBA_NUM_THREADS"] = str(args.threads)
    sys.path.insert(0, str(ROOT))
    from luxkit.light import NearFieldLog
    from luxkit.scene import load_scene

    area = load_scene(ROOT / "data/scenes/office.toml")
    point = load_scene(ROOT / "data/scenes/office.toml")
    point.luminaires[:] = [dataclasses.replace(lum, point_source=True)
                           for lum in point.luminaires]
    print(f"sample office: {area.n_points} points, {len(area.luminaires)} luminaires")
    rows = {}
    for total in (False, True):
        for name, scene in (("point", point), ("area", area)):
            wall, cpu, res = _best(lambda s=scene: s.compute(interreflections=total),
                                   args.repeat if not total else max(1, args.repeat // 2))
            desk = {s.name: s.e_avg_lx for s in res.stats}["desk top"]
            rows[(total, name)] = (wall, cpu)
            print(f"{'total ' if total else 'direct'} {name:5s}: {wall:7.3f} s wall, "
                  f"{cpu:7.3f} s CPU; desk top Eavg {desk:.2f} lx")
        (pw, pc), (aw, ac) = rows[(total, "point")], rows[(total, "area")]
        print(f"   area / point: {aw / pw:.2f}x wall, {ac / pc:.2f}x CPU")
    log = NearFieldLog()
    from luxkit.illuminance import Occluder, illuminance

    occ = Occluder(area.occluders)
    for s in area.surfaces:
        illuminance(s.surface.points, None if s.mode == "cylindrical" else s.surface.normals,
                    area.luminaires, occ, mode=s.mode, axis=s.axis, near_field=log)
    print("area sources (all surfaces): luminaire, near points, most sub-sources at a "
          "point, largest correction")
    for rec in log.as_list():
        pct = "" if rec.correction_pct is None else f" ({rec.correction_pct:+.1f} %)"
        print(f"  {rec.name:14s} {rec.points:6d} {rec.sub_sources:5d} "
              f"{rec.correction_lx:+9.2f} lx{pct}")


if __name__ == "__main__":
    main()
