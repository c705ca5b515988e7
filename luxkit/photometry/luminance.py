"""Projected luminous area and luminance tables: L = I / A_p.

The projected areas of the IES luminous-opening shapes (IES LM-63-2002, the
width / length / height signs of line 10) follow Radiance's ``boxprojection``
and ``cylprojection`` (ies2rad); the EULUMDAT luminous area with per-side
heights (EULUMDAT fields 13-19) adds each side face towards the directions it
faces. The default table (C0/C90/C180/C270 x gamma 45..85) is the luminance
table of the glare methods (CIE 117-1995, CIE 190:2010).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import geometry
from .._checks import check_angles
from ..jsonable import floats_or_none
from ..distribution import Distribution, require_distribution
from ..errors import InputError
from ._engine import grid_cache

__all__ = ["projected_area_m2", "LuminanceTable", "luminance_table"]


def _ellipse_width(a, b, u, w):
    """Projected width of an ellipse (semi-axes a along u, b along w) seen from (u, w)."""
    return 2.0 * np.sqrt((a * w) ** 2 + (b * u) ** 2)


def projected_area_m2(dist: Distribution, c_deg: npt.ArrayLike, gamma_deg: npt.ArrayLike
                      ) -> np.ndarray:
    """Projected luminous area in m^2 seen from (C, gamma), broadcast.

    IES shapes follow Radiance's box/cylinder projections (``boxprojection``,
    ``cylprojection`` of ies2rad):
    a box projects as ``l w |dz| + w h |dx| + l h |dy|``. EULUMDAT luminous
    areas with per-side heights add each side face (C0 face along +x, of
    width the dimension along y) only towards the directions it faces; a
    round luminous area (width 0) with side heights is a vertical cylinder
    wall, ``D h sin(gamma)`` for equal heights.

    Examples
    --------
    >>> from luxkit.distribution import Distribution, LuminousOpening, Metadata
    >>> meta = Metadata("ies", "LM-63-2002",
    ...                 opening=LuminousOpening("rectangular", 0.6, 0.3, 0.0))
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[1.0, 1.0]], meta=meta)
    >>> round(float(projected_area_m2(d, 0.0, 60.0)), 12)
    0.09
    """
    op = dist.meta.opening
    d = geometry.direction_from_c_gamma(c_deg, gamma_deg)
    dx, dy, dz = np.abs(d[..., 0]), np.abs(d[..., 1]), np.abs(d[..., 2])
    if op is None:
        return np.zeros(dx.shape)
    l, w, h = float(op.length_m), float(op.width_m), float(op.height_m)
    shape = op.shape
    heights = dist.meta.luminous_heights_m
    if dist.meta.format == "ldt" and heights is not None:
        round_ = shape in ("circular", "ellipse", "vertical cylinder",
                           "vertical ellipsoidal cylinder") or w == 0.0
        ww = w if w > 0 else l
        base = (np.pi / 4.0 * l * ww if round_ else l * ww) * dz
        sx, sy = d[..., 0], d[..., 1]
        h0, h90, h180, h270 = (float(x) for x in heights)
        if round_:
            # a (elliptic) cylinder wall: width 2 sqrt((a sy)^2 + (b sx)^2) / sin(g)
            # times sin(g); the side heights are blended by the direction's share
            # cos^2 C / sin^2 C of each side (exact for equal heights)
            rho2 = sx * sx + sy * sy
            safe = np.where(rho2 > 0, rho2, 1.0)
            h_eff = (h0 * np.maximum(sx, 0) ** 2 + h180 * np.maximum(-sx, 0) ** 2
                     + h90 * np.maximum(sy, 0) ** 2 + h270 * np.maximum(-sy, 0) ** 2) / safe
            sides = h_eff * _ellipse_width(l / 2.0, ww / 2.0, sx, sy)
        else:
            sides = (ww * (h0 * np.maximum(sx, 0) + h180 * np.maximum(-sx, 0))
                     + l * (h90 * np.maximum(sy, 0) + h270 * np.maximum(-sy, 0)))
        return base + sides
    a, b, c = l / 2.0, w / 2.0, h / 2.0
    if shape == "point":
        return np.zeros(dx.shape)
    if shape == "rectangular":
        return l * w * dz
    if shape == "box":
        return l * w * dz + w * h * dx + l * h * dy
    if shape in ("circular", "ellipse"):
        return np.pi * a * b * dz
    if shape in ("vertical cylinder", "vertical ellipsoidal cylinder"):
        return np.pi * a * b * dz + h * _ellipse_width(a, b, dx, dy)
    if shape in ("sphere", "ellipsoidal spheroid"):
        return np.pi * np.sqrt((b * c * dx) ** 2 + (a * c * dy) ** 2 + (a * b * dz) ** 2)
    if shape in ("horizontal cylinder along x", "horizontal ellipsoidal cylinder along x"):
        return np.pi * b * c * dx + l * _ellipse_width(b, c, dy, dz)
    if shape in ("horizontal cylinder along y", "horizontal ellipsoidal cylinder along y"):
        return np.pi * a * c * dy + w * _ellipse_width(a, c, dx, dz)
    if shape in ("vertical circle facing x", "vertical ellipse facing x"):
        return np.pi * b * c * dx
    raise InputError(f"unknown luminous opening shape {shape!r}")


@dataclass(frozen=True)
class LuminanceTable:
    """Luminance in cd/m^2 at gamma x C (NaN where the projected area is zero).

    Attributes
    ----------
    c_deg : (n_c,) float
    gamma_deg : (n_g,) float
    luminance_cd_m2 : (n_c, n_g) float
    """

    c_deg: np.ndarray
    gamma_deg: np.ndarray
    luminance_cd_m2: np.ndarray

    def as_dict(self) -> dict:
        """``{"C0": {"45": L, ...}, ...}`` with None for NaN."""
        g_keys = [f"{g:g}" for g in self.gamma_deg.tolist()]
        return {f"C{c:g}": dict(zip(g_keys, floats_or_none(row)))
                for c, row in zip(self.c_deg.tolist(), self.luminance_cd_m2)}


def _luminous_area(dist: Distribution, c, g):
    """``(area > 0, area or 1 where 0)`` of :func:`projected_area_m2` on C x gamma.

    Cached on the instance, keyed by the opening as it is now (the metadata
    can be replaced, the cache cannot go stale).
    """
    op = dist.meta.opening
    heights = dist.meta.luminous_heights_m
    key = ("luminous-area", c.tobytes(), g.tobytes(), dist.meta.format,
           None if op is None else (op.shape, float(op.length_m), float(op.width_m),
                                    float(op.height_m)),
           None if heights is None else tuple(float(x) for x in heights))
    cache = grid_cache(dist)
    got = cache.get(key)
    if got is None:
        area = projected_area_m2(dist, c[:, None], g[None, :])
        lit = area > 0
        safe = np.where(lit, area, 1.0)
        lit.setflags(write=False)
        safe.setflags(write=False)
        got = cache[key] = (lit, safe)
    return got


_TABLE_C_DEG = (0.0, 90.0, 180.0, 270.0)
_TABLE_GAMMA_DEG = (45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0)


def luminance_table(dist: Distribution, *, c_deg: npt.ArrayLike = _TABLE_C_DEG,
                    gamma_deg: npt.ArrayLike = _TABLE_GAMMA_DEG) -> LuminanceTable:
    """Luminance L = I / A_p in cd/m^2 from the luminous area (:func:`projected_area_m2`).

    Raises
    ------
    InputError
        When the file gives no luminous area (a point source).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution, LuminousOpening, Metadata
    >>> meta = Metadata("ies", "LM-63-2002",
    ...                 opening=LuminousOpening("rectangular", 0.5, 0.5, 0.0))
    >>> g = np.arange(0.0, 91.0, 5.0)
    >>> d = Distribution.from_arrays([0.0], g, [100 * np.cos(np.radians(g))], meta=meta)
    >>> t = luminance_table(d)   # Lambertian: the same luminance everywhere
    >>> np.allclose(t.luminance_cd_m2, 400.0)
    True
    """
    require_distribution(dist)
    c = check_angles(c_deg, "c_deg")
    g = check_angles(gamma_deg, "gamma_deg")
    lit, safe_area = _luminous_area(dist, c, g)
    if not lit.any():
        raise InputError("the luminance table needs a luminous area; this file gives none "
                         "(a point source)")
    if dist.photometric_type == "C":
        cd = dist.intensity_grid(c, g)  # = dist.intensity(c[:, None], g[None, :])
    else:
        cd = dist.intensity(c[:, None], g[None, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        lum = np.where(lit, cd / safe_area, np.nan)
    return LuminanceTable(c, g, lum)
