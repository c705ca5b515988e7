"""
Polar curves
============

The polar curve of the sample office luminaire in candela per 1000 lumen.
"""

from pathlib import Path

import luxkit
from luxkit import viz

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"  # the checkout's data/
dist = luxkit.read(DATA / "ies_samples/office.ies")
fig = viz.polar_curve(dist, unit="cd/klm")
print(round(luxkit.luminous_flux(dist), 1))
