"""
Isolux plan
===========

The illuminance on the road below the street light mounted 8 m high, with lines of equal
illuminance (:func:`luxkit.viz.isolux_diagram`). Below a point source the illuminance is
the inverse-square law E = I(0, 0) / h²; luxkit's value for the luminaire taken as a point
(``point_source=True``) is checked against it. The file gives a luminous opening, so a plain
:class:`luxkit.Luminaire` is an area source at points nearer than its far-field distance, and
its value there is a little lower than the point's.
"""

from pathlib import Path

import matplotlib.pyplot as plt

import luxkit
from luxkit import viz

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"
dist = luxkit.read(DATA / "ies_samples/streetlight.ies")
height_m = 8.0
fig = viz.isolux_diagram(dist, height_m=height_m,
                         into=plt.figure(figsize=(8, 7), layout="constrained"))

lum = luxkit.Luminaire(dist, position=(0.0, 0.0, height_m), point_source=True)
e_nadir_lx = float(luxkit.illuminance([[0.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]], [lum])[0])
closed_lx = float(dist.intensity(0.0, 0.0)) / height_m ** 2
print(f"E below the luminaire: {e_nadir_lx:.2f} lx; I(0, 0) / h^2 = {closed_lx:.2f} lx")
assert abs(e_nadir_lx - closed_lx) < 1e-9 * closed_lx
