"""
Luminous flux against closed forms
==================================

For I(γ) = I0 cosⁿγ below the horizontal the flux is 2π I0 / (n + 1). luxkit integrates
its interpolation model exactly, so the error left is the model's (linear between the
stored angles), not the integration's: it falls with the angle step. The figure shows the
relative error for n = 1 .. 10 on 1°, 2.5° and 5° grids.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import luxkit
from luxkit.distribution import Distribution

orders = np.arange(1, 11)
fig, ax = plt.subplots(figsize=(7, 4))
worst = {}
for step_deg in (1.0, 2.5, 5.0):
    gamma = np.arange(0.0, 90.0 + step_deg / 2, step_deg)
    errors = []
    for n in orders:
        cd = np.cos(np.radians(gamma)) ** n
        dist = Distribution.from_arrays([0.0], gamma, [cd])
        errors.append(luxkit.luminous_flux(dist) / (2 * math.pi / (n + 1)) - 1)
    worst[step_deg] = max(abs(e) for e in errors)
    ax.semilogy(orders, np.abs(errors), "o-", label=f"{step_deg:g}° grid")
    print(f"{step_deg:g} deg grid: largest relative error {worst[step_deg]:.2e}")
ax.set_xlabel("n in I0 cos^n(gamma)")
ax.set_ylabel("|flux / closed form - 1|")
ax.grid(alpha=0.3, which="both")
ax.legend()
assert worst[1.0] < 3e-4  # the README's claim for 1-degree grids
