"""
Photometric solid
=================

The street light's intensity distribution as a surface: the distance from the centre in
each direction is the intensity that way. The picture is drawn by pyvista off screen
(:func:`luxkit.viz.photometric_solid`) and shown here through matplotlib. The sample street
light is full cutoff, so nothing is emitted above the horizontal: the solid lies below its
equator and its upward flux is zero.
"""

import tempfile
from pathlib import Path

import matplotlib.image as mpimg
import matplotlib.pyplot as plt

import luxkit
from luxkit import viz

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"
dist = luxkit.read(DATA / "ies_samples/streetlight.ies")
with tempfile.TemporaryDirectory() as tmp:
    png = viz.save(viz.photometric_solid(dist), Path(tmp) / "solid.png")
    image = mpimg.imread(png)

fig, ax = plt.subplots(figsize=(7, 5))
ax.imshow(image)
ax.set_axis_off()

ratios = luxkit.output_ratios(dist)
peak = dist.intensity(75.0, 62.0)
print(f"flux {ratios.flux_lm:.0f} lm, up {ratios.up_lm:.1f} lm, LOR {ratios.lor:.3f}")
print(f"I(C=75, gamma=62) = {float(peak):.0f} cd")
assert ratios.up_lm == 0.0  # full cutoff: no light above the horizontal
