"""
A room in false colour
======================

The sample office (``data/scenes/office.toml``: a 6 m x 4 m room built from its dimensions,
a desk, a window wall, downlights and a linear luminaire) in false colour by total
illuminance, direct plus interreflected (:func:`luxkit.viz.scene_render`). The work plane's
mean illuminance is printed beside what Radiance's ``rtrace -ab 10`` gives for the same room
(471.7 lx, README and :doc:`/validation/index`).
"""

import tempfile
from pathlib import Path

import matplotlib.image as mpimg
import matplotlib.pyplot as plt

import luxkit
from luxkit import viz
from luxkit.scene import load_scene

DATA = Path(luxkit.__file__).resolve().parents[1] / "data"
scene = load_scene(DATA / "scenes/office.toml")
result = scene.compute()
for stats in result.stats:
    print(f"{stats.name}: Eavg {stats.e_avg_lx:.1f} lx, Emin {stats.e_min_lx:.1f} lx, "
          f"U0 {stats.u0:.2f}")

with tempfile.TemporaryDirectory() as tmp:
    png = viz.save(viz.scene_render(scene), Path(tmp) / "room.png")
    image = mpimg.imread(png)
fig, ax = plt.subplots(figsize=(7, 5))
ax.imshow(image)
ax.set_axis_off()

work_plane = next(s.e_avg_lx for s in result.stats if s.name == "work plane")
assert abs(work_plane / 471.7 - 1) < 0.01  # Radiance rtrace -ab 10: 471.7 lx
