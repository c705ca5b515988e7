"""BUG zone lumens by five integrations in gamma against Lithonia's declared ratings.

For every file of the Lithonia folder (``compare_declared_classes.py``) that
declares a BUG rating, the candela table is integrated over each half (street
C 270..90, house C 90..270) with luxkit's horizontal weights (exact for a model
linear in C), and in gamma by:

``exact``
    luxkit: the integral of the model linear in gamma between the samples.
``trapezoid``
    the trapezoidal rule on I(gamma) sin(gamma) at the file's own angles.
``cells``
    zonal constants of sample-centred cells (each sample stands for the band
    half-way to its neighbours, 2 pi (cos lo - cos hi)), cells cut at the zone
    edges.
``mid10``
    the classic zonal lumen summary: 10 deg zones, the candela at each zone's
    centre (5, 15, ... 175 deg, linear between samples) times the zone's
    zonal constant.
``mid5``
    the same with 5 deg zones.

It prints, per method, how many declared BUG ratings (and G ratings) each
reproduces (the lateral type as luxkit classifies it decides the BH limits)
and the 80-90 deg zone lumens of the files given with ``--show``.

    PYTHONPATH=$PWD python3 benchmarks/compare_zone_integration.py [--show NAME ...]
"""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from compare_declared_classes import DEFAULT_FOLDER, manifest_rows  # noqa: E402

EDGES = {"L": (0.0, 30.0), "M": (30.0, 60.0), "H": (60.0, 80.0), "VH": (80.0, 90.0)}
METHODS = ("exact", "trapezoid", "cells", "mid10", "mid5")


def halves(dist):
    """Per half (street, house): the candela integrated over C, (n_gamma,) in cd rad."""
    from luxkit.photometry._engine import h_weights

    w = h_weights(dist, [(-90.0, 90.0), (90.0, 270.0)])  # (n_h, 2), radians
    return [w[:, k] @ dist.intensity_cd for k in range(2)]


def band(g_deg, f, lo, hi, method):
    """Lumens of one half in lo..hi deg from its C-integrated profile f(gamma)."""
    g = np.radians(g_deg)
    a, b = np.radians(lo), np.radians(hi)
    if method == "exact":
        fine = np.union1d(np.linspace(a, b, 2001), g[(g > a) & (g < b)])
        return float(np.trapezoid(np.interp(fine, g, f) * np.sin(fine), fine))
    if method == "trapezoid":
        inside = (g >= a - 1e-12) & (g <= b + 1e-12)
        return float(np.trapezoid(f[inside] * np.sin(g[inside]), g[inside]))
    if method == "cells":
        mid = np.concatenate([[g[0]], (g[1:] + g[:-1]) / 2, [g[-1]]])
        c_lo, c_hi = np.clip(mid[:-1], a, b), np.clip(mid[1:], a, b)
        return float(np.sum(f * (np.cos(c_lo) - np.cos(c_hi))))
    step = np.radians(10.0 if method == "mid10" else 5.0)
    z = np.arange(a, b - 1e-12, step)
    return float(np.sum(np.interp(z + step / 2, g, f) * (np.cos(z) - np.cos(z + step))))


def zones(dist, method):
    g = dist.v_deg
    front, back = halves(dist)
    out = {}
    for side, f in (("F", front), ("B", back)):
        for name, (lo, hi) in EDGES.items():
            out[side + name] = band(g, f, lo, hi, method)
    both = front + back
    out["UL"] = band(g, both, 90.0, 100.0, method) if g[-1] > 90 else 0.0
    out["UH"] = band(g, both, 100.0, 180.0, method) if g[-1] > 100 else 0.0
    return out


def main(argv=None) -> int:
    import luxkit
    from luxkit.photometry import codes, ies_classification

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--folder", type=Path, default=DEFAULT_FOLDER)
    parser.add_argument("--show", nargs="*", default=[])
    args = parser.parse_args(argv)
    ok = {m: [0, 0] for m in METHODS}
    total = 0
    shown = []
    for row in manifest_rows(args.folder):
        if not row["declared_bug"]:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            dist = luxkit.read(args.folder / row["path"])
        road = ies_classification(dist)
        quad = road is not None and road.ies_type in codes.QUADRILATERAL_TYPES
        total += 1
        name = row["path"].rsplit("/", 1)[-1]
        vh = {}
        for m in METHODS:
            z = zones(dist, m)
            r = codes._bug_from_zones(z, quad)
            ok[m][0] += str(r) == row["declared_bug"]
            ok[m][1] += str(r).split()[2] == row["declared_bug"].split()[2]
            vh[m] = (z["FVH"], z["BVH"], str(r))
        if name in args.show:
            shown.append((name, row["declared_bug"], vh))
    print(f"{total} files declaring a BUG rating in {args.folder}")
    for m in METHODS:
        print(f"  {m:9s}: BUG {ok[m][0]} / {total}, G {ok[m][1]} / {total}")
    for name, declared, vh in shown:
        print(f"{name} (declared {declared}):")
        for m, (fvh, bvh, r) in vh.items():
            print(f"  {m:9s}: FVH {fvh:7.1f}  BVH {bvh:7.1f} lm -> {r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
