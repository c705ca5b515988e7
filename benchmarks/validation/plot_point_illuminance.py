"""
Illuminance from a point source
===============================

A luminaire I(γ) = I0 cos³γ at height h lights a point of the floor at horizontal
distance r with E = I0 cos³γ · cosγ / d², d² = h² + r², cosγ = h / d (inverse-square and
cosine laws). luxkit's illuminance on a line of floor points is compared with it;
the error left is the file's: linear interpolation between its stored angles (2.5°
here) and candela values rounded to 2 decimals, which weigh most far out where the
intensity is small.
"""

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import luxkit

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"
dist = luxkit.read(DATA / "ies_samples/downlight.ies")
i0_cd = float(dist.intensity(0.0, 0.0))
h_m = 3.0
r_m = np.linspace(0.0, 6.0, 61)
points = np.column_stack([r_m, np.zeros_like(r_m), np.zeros_like(r_m)])
normals = np.tile([0.0, 0.0, 1.0], (len(r_m), 1))
lum = luxkit.Luminaire(dist, position=(0.0, 0.0, h_m))
e_lx = luxkit.illuminance(points, normals, [lum])
cos_g = h_m / np.hypot(h_m, r_m)
closed_lx = i0_cd * cos_g ** 4 / (h_m ** 2 + r_m ** 2)
rel = e_lx / closed_lx - 1
print(f"E(0) = {e_lx[0]:.2f} lx (closed form {closed_lx[0]:.2f})")
print(f"largest relative difference {np.abs(rel).max():.2e} at r = {r_m[np.argmax(np.abs(rel))]:.1f} m")

fig, (a, b) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
a.plot(r_m, closed_lx, "k-", label="closed form")
a.plot(r_m, e_lx, "o", ms=3, label="luxkit")
a.set_ylabel("E (lx)")
a.legend()
b.plot(r_m, rel * 100, "o-", ms=3)
b.set_xlabel("horizontal distance r (m)")
b.set_ylabel("difference (%)")
for ax in (a, b):
    ax.grid(alpha=0.3)
fig.tight_layout()
assert math.isclose(e_lx[0], closed_lx[0], rel_tol=1e-9)
assert np.abs(rel).max() < 1e-2  # the stored candela have 2 decimals
