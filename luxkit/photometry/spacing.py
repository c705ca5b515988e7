"""Spacing criterion after ANSI/IES LS-6-20, from the lower hemisphere of the model.

For the C0-C180 and C90-C270 planes: two luminaires, ``I(theta) = I(0) / (2 cos^3
theta)``; for the diagonal: four luminaires on a square, ``I(theta, 45) = I(0) /
(4 cos^3 theta)``; SC = 2 tan(theta) in each case, with I(theta) the mean of the
opposite half planes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..distribution import Distribution, require_distribution
from ..errors import InputError
from ._engine import grid_cache

__all__ = ["SpacingCriterion", "spacing_criterion"]


@dataclass(frozen=True)
class SpacingCriterion:
    """Spacing criterion per plane (spacing / mounting height; None where undefined).

    ``c0_c180`` and ``c90_c270``: two luminaires, I(theta) = I(0) / (2 cos^3 theta)
    with I(theta) the mean of the two opposite half planes; ``diagonal``: four
    luminaires on a square, I(theta, 45) = I(0) / (4 cos^3 theta) with the mean
    of the four diagonal half planes; SC = 2 tan(theta) in each case
    (ANSI/IES LS-6-20).
    """

    c0_c180: float | None
    c90_c270: float | None
    diagonal: float | None


def _sc_root(theta_deg: np.ndarray, prof: np.ndarray, k: float, i0: float,
             cos3: np.ndarray | None = None) -> float | None:
    th = np.radians(theta_deg)
    if cos3 is None:
        cos3 = np.cos(th) ** 3
    g = k * prof * cos3 - i0
    below = g < 0
    j = int(below.argmax())
    if not below[j]:
        return None
    if j == 0:  # the planes' own nadir values are below the criterion: undefined
        return None
    a, b = float(th[j - 1]), float(th[j])
    fa, fb = float(prof[j - 1]), float(prof[j])
    slope = (fb - fa) / (b - a) if b > a else 0.0
    ga, gb = float(g[j - 1]), float(g[j])
    # Newton on the segment (I linear in theta there), from the secant root,
    # kept inside the bracket; g is smooth on it so this converges in a few steps
    x = a + (b - a) * ga / (ga - gb)
    lo, hi = a, b
    for _ in range(30):
        i = fa + slope * (x - a)
        c = math.cos(x)
        f = k * i * c ** 3 - i0
        if f >= 0:
            lo = x
        else:
            hi = x
        df = k * (slope * c ** 3 - 3.0 * i * c * c * math.sin(x))
        step = f / df if df != 0 else 0.0
        nx = x - step
        if not lo <= nx <= hi:
            nx = 0.5 * (lo + hi)
        if abs(nx - x) < 1e-15:
            x = nx
            break
        x = nx
    return 2.0 * math.tan(x)


_SC_PLANES_DEG = np.array([0.0, 180.0, 90.0, 270.0, 45.0, 135.0, 225.0, 315.0])
_SC_PLANES_DEG.setflags(write=False)


def spacing_criterion(dist: Distribution) -> SpacingCriterion:
    """Spacing criterion (ANSI/IES LS-6-20 method) from the lower hemisphere.

    Type C: the model is linear in gamma between its gamma nodes in every
    plane, so the root is solved (Newton inside the bracketing segment) on the
    model itself. Types A/B: the model sampled every 0.25 deg, linear between.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 0.5)
    >>> sc = spacing_criterion(Distribution.from_arrays([0.0], g, [np.ones_like(g)]))
    >>> round(sc.c0_c180, 3)   # isotropic: 2 tan(acos(0.5 ** (1/3)))
    1.533
    """
    require_distribution(dist)
    if dist.photometric_type == "C":
        # the model on the axis is its pole value (what intensity(0, 0) returns)
        i0 = dist.pole_values_cd[0]
    else:
        i0 = float(dist.intensity(0.0, 0.0))
    if not i0 > 0:
        raise InputError("the spacing criterion needs a non-zero intensity at nadir")
    theta, prof, cos3 = (_profiles_c if dist.photometric_type == "C" else _profiles_ab)(dist)
    out = [_sc_root(theta, prof[0:2].mean(axis=0), 2.0, i0, cos3),
           _sc_root(theta, prof[2:4].mean(axis=0), 2.0, i0, cos3),
           _sc_root(theta, prof[4:8].mean(axis=0), 4.0, i0, cos3)]
    return SpacingCriterion(*out)


def _profiles_c(dist: Distribution) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Type C: the eight planes at their gamma nodes up to 90, exactly the model.

    Every plane of the model is linear in gamma between the gamma nodes, so the
    nodes up to 90 (the data side of a repeated 90) describe it exactly.
    """
    cache = grid_cache(dist)
    setup = cache.get("spacing-criterion")
    if setup is None:
        v = dist.v_deg
        keep = np.nonzero((v <= 90.0) & np.concatenate([[True], np.diff(v) > 0]))[0]
        theta = v[keep]
        setup = cache["spacing-criterion"] = (keep, theta, np.cos(np.radians(theta)) ** 3)
    keep, theta, cos3 = setup
    # the eight planes first, then their gamma nodes (elementwise: the same values)
    return theta, dist.plane_rows(_SC_PLANES_DEG)[:, keep], cos3


def _profiles_ab(dist: Distribution) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Types A/B: the model every 0.25 deg in the eight planes."""
    theta = np.arange(0.0, 90.0 + 1e-9, 0.25)
    # at exactly 0 the model gives the polar mean in every plane; use each plane's own
    # limit there (1e-9 deg)
    at = theta.copy()
    at[0] = 1e-9
    return theta, dist.intensity(_SC_PLANES_DEG[:, None], at[None, :]), None
