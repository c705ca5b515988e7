"""
UGR tables against Relux and DIALux
===================================

The 11 EULUMDAT files of the eulumdat-ugr project (``tests/data/ugr``) come with the
CIE 190 UGR tables that Relux and DIALux print for them (19 rooms x 10 reflectance
columns each; Relux prints ``<10.0`` below the scale, left out here). The figure puts every
cell of luxkit's tables against Relux's.
"""

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import luxkit
from luxkit.glare import ugr_table

DATA = Path(luxkit.__file__).resolve().parents[1] / "tests" / "data" / "ugr"


def reference(name):
    rows = [[math.nan if v.startswith("<") else float(v) for v in line.split(",")]
            for line in (DATA / name).read_text().splitlines()]
    return np.array(rows)


ours, relux, dialux = [], [], []
for k in range(1, 12):
    table = np.asarray(ugr_table(luxkit.read(DATA / f"sample_{k:02d}.ldt")).table, float)
    ours.append(table)
    relux.append(reference(f"ugr_table_{k:02d}_Relux.csv"))
    dialux.append(reference(f"ugr_table_{k:02d}_Dialux.csv"))
ours, relux, dialux = map(np.array, (ours, relux, dialux))
known = np.isfinite(relux)
d_relux = np.abs(ours - relux)[known]
d_dialux = np.abs(ours - dialux)
print(f"{known.sum()} cells against Relux: largest difference {d_relux.max():.2f}, "
      f"mean {d_relux.mean():.3f}")
print(f"{d_dialux.size} cells against DIALux: largest difference {d_dialux.max():.2f}, "
      f"mean {d_dialux.mean():.3f}")

fig, ax = plt.subplots(figsize=(5.5, 5.5))
ax.scatter(relux[known], ours[known], s=6, alpha=0.5)
lo, hi = np.nanmin(relux) - 1, np.nanmax(relux) + 1
ax.plot([lo, hi], [lo, hi], "k-", lw=0.8)
ax.set_xlabel("Relux UGR")
ax.set_ylabel("luxkit UGR")
ax.set_aspect("equal")
ax.grid(alpha=0.3)
assert d_relux.max() <= 1.0 and d_relux.mean() < 0.4
assert d_dialux.max() <= 1.1 and d_dialux.mean() < 0.4
