"""
UGR table
=========

The CIE 190 UGR table of the sample office luminaire (19 rooms x 10 reflectance columns,
viewed crosswise and endwise, :func:`luxkit.glare.ugr_table`) as ``luxkit ugr`` prints it,
and the standard 4H x 8H room drawn against the room size. A UGR value for another flux
adds 8 log10(flux ratio): checked below by recomputing for twice the flux.
"""

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import luxkit
from luxkit import glare

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"
dist = luxkit.read(DATA / "ies_samples/office.ldt")
table = glare.ugr_table(dist)
values = np.asarray(table.table, dtype=float)
ugr_4h8h = {view: round(float(v), 1) for view, v in table.ugr_4h8h_70_50_20.items()}
print(f"UGR 4H x 8H (0.7/0.5/0.2): {ugr_4h8h}")
for (x, y), row in list(zip(table.rooms, values))[:6]:
    print(f"{x:>3}H x {y:>2}H  " + " ".join(f"{v:5.1f}" for v in row))

double = glare.ugr_table(luxkit.rescale(dist, luminaire_flux_lm=2 * table.flux_lm))
shift = double.ugr_4h8h_70_50_20["crosswise"] - table.ugr_4h8h_70_50_20["crosswise"]
print(f"twice the flux: +{shift:.4f} (8 log10 2 = {8 * math.log10(2):.4f})")
assert abs(shift - 8 * math.log10(2)) < 1e-6

fig, ax = plt.subplots(figsize=(7, 4))
for x in sorted({r[0] for r in table.rooms}):
    rows = [k for k, r in enumerate(table.rooms) if r[0] == x]
    ax.plot([table.rooms[k][1] for k in rows], values[rows, 0], "o-", label=f"X = {x}H")
ax.set_xlabel("room length Y (multiples of H)")
ax.set_ylabel("UGR, crosswise, 0.7 / 0.5 / 0.2")
ax.legend(loc="lower right")  # the curves rise to the right: keep the box off them
ax.grid(alpha=0.3)
