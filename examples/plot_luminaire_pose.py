"""
The luminaire frame and its pose
================================

Left: the luminaire frame seen from above, with the positive direction of C (C0 on +x,
C90 on +y, counterclockwise). Right: a downlight aimed straight down and spun by
``spin_deg`` = 0 and +90: the spin turns C0 from +x to -y, clockwise seen from above. The
directions are computed by :func:`luxkit.geometry.aim_rotation`, the function every
placed luminaire uses, and the worked example of :doc:`/concepts/frame` is checked.
"""

import matplotlib.pyplot as plt
import numpy as np

from luxkit.geometry import aim_rotation, direction_from_c_gamma

down = np.array([0.0, 0.0, -1.0])
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 4.3))
for ax in (left, right):
    ax.set_aspect("equal")
    ax.set_xlim(-1.6, 1.6)
    ax.set_ylim(-1.6, 1.6)
    ax.axhline(0, color="0.85", lw=0.8)
    ax.axvline(0, color="0.85", lw=0.8)
    ax.set_xlabel("world x (m)")
    ax.set_ylabel("world y (m)")

for c_deg, colour in ((0, "C0"), (90, "C1"), (180, "C2"), (270, "C3")):
    d = direction_from_c_gamma(c_deg, 90.0)
    left.annotate("", xy=d[:2], xytext=(0, 0), arrowprops=dict(arrowstyle="->", color=colour))
    left.text(*(1.18 * d[:2]), f"C{c_deg}", ha="center", va="center", color=colour)
arc = np.radians(np.linspace(10, 80, 30))
left.plot(0.5 * np.cos(arc), 0.5 * np.sin(arc), "k-", lw=0.8)
left.annotate("", xy=(0.5 * np.cos(arc[-1]), 0.5 * np.sin(arc[-1])),
              xytext=(0.5 * np.cos(arc[-2]), 0.5 * np.sin(arc[-2])),
              arrowprops=dict(arrowstyle="->"))
left.set_title("luminaire frame from above: C counterclockwise")

for spin_deg, style in ((0.0, "-"), (90.0, "--")):
    rot = aim_rotation(down, spin_deg)
    c0 = rot @ direction_from_c_gamma(0.0, 90.0)
    c90 = rot @ direction_from_c_gamma(90.0, 90.0)
    for d, name, colour in ((c0, "C0", "C0"), (c90, "C90", "C1")):
        right.annotate("", xy=d[:2], xytext=(0, 0),
                       arrowprops=dict(arrowstyle="->", color=colour, linestyle=style))
        side = np.array([-d[1], d[0]]) * (0.22 if spin_deg == 0 else -0.22)
        right.text(*(1.1 * d[:2] + side), f"{name} (spin {spin_deg:g})", ha="center",
                   va="center", color=colour, fontsize=8)
    print(f"spin_deg = {spin_deg:+.0f}: C0 -> {(np.round(c0, 6) + 0.0).tolist()}, "
          f"C90 -> {(np.round(c90, 6) + 0.0).tolist()}")
right.set_title("aimed down: spin 0 solid, +90 dashed")
fig.tight_layout()

rot = aim_rotation(down, 90.0)
assert np.allclose(rot @ [1.0, 0.0, 0.0], [0.0, -1.0, 0.0])   # +90 takes C0 to -y
assert np.allclose(aim_rotation(down, -90.0) @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
# the worked example: the floor point (0, -1, 0) under a spun downlight at 3 m sees C = 0
local = rot.T @ (np.array([0.0, -1.0, 0.0]) - [0.0, 0.0, 3.0])
c_deg = np.degrees(np.arctan2(local[1], local[0]))  # in (-180, 180]
gamma_deg = np.degrees(np.arccos(-local[2] / np.linalg.norm(local)))
print(f"(0, -1, 0) seen at C = {round(c_deg, 6) + 0.0:.2f} deg, gamma = {gamma_deg:.2f} deg")
assert abs(c_deg) < 1e-9 and abs(gamma_deg - 18.43) < 0.01
