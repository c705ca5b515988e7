"""
Polar curves
============

The polar curve of the sample downlight, in candela per 1000 lumen, C0-C180 and C90-C270.
The downlight is analytic (I = I0 cos³γ), so what luxkit computes from its file can be
checked against closed forms: the flux is π I0 / 2 and the IES beam and field angles (50 %
and 10 % of the peak) are 2 acos(0.5^(1/3)) = 74.93° and 2 acos(0.1^(1/3)) = 124.71°.
"""

import math
from pathlib import Path

import matplotlib.pyplot as plt

import luxkit
from luxkit import viz

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"  # the checkout's data/
dist = luxkit.read(DATA / "ies_samples/downlight.ies")
# drawn into a pyplot figure so that the gallery picks it up
fig = viz.polar_curve(dist, unit="cd/klm",
                      into=plt.figure(figsize=(7, 8), layout="constrained"))

i0_cd = float(dist.intensity(0.0, 0.0))
flux_lm = luxkit.luminous_flux(dist)
beam = luxkit.beam_angles(dist)
print(f"I0 = {i0_cd:.1f} cd, flux = {flux_lm:.1f} lm (closed form pi I0 / 2 = "
      f"{math.pi * i0_cd / 2:.1f} lm)")
print(f"beam {beam.beam_deg[0]:.2f} deg, field {beam.field_deg[0]:.2f} deg")
# the file stores the intensities to 2 decimals on a 2.5-degree grid: 0.1 % and 0.05 deg
assert abs(flux_lm / (math.pi * i0_cd / 2) - 1) < 1e-3
assert abs(beam.beam_deg[0] - 2 * math.degrees(math.acos(0.5 ** (1 / 3)))) < 0.05
assert abs(beam.field_deg[0] - 2 * math.degrees(math.acos(0.1 ** (1 / 3)))) < 0.05
