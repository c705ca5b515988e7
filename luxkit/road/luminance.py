"""Road luminance at points seen by an observer: EN 13201-3:2015 clause 7.1.

For a point Q on the road, a luminaire at P (mounting height ``H = P_z - Q_z``
above the point) and an observer at O (EN 13201-3:2015 clauses 7.1.1 and 7.1.2)::

    L(Q) = MF * sum_k I_k(C, gamma) r(beta, tan gamma) / H_k^2

with ``I_k`` the intensity towards Q (luxkit's model of the file,
:meth:`luxkit.Distribution.intensity_at`, in the pose of
:class:`luxkit.illuminance.Luminaire`), ``tan gamma = |(Q - P)_xy| / H``, and
``beta`` the angle in plan between the direction of observation (O -> Q) and the
direction from Q to the luminaire's foot (Q -> P): 0 for a luminaire straight
ahead beyond the point (IES: "180 minus the angle between the line from the
observer to the point and the line from the luminaire to the point"). r holds
the cos^3 gamma of the inverse-square-cosine law (:mod:`luxkit.road.rtable`).

Which luminaires count is the caller's choice (:mod:`luxkit.road.calculation`:
those within :data:`~luxkit.road.calculation.LUMINANCE_REACH_MH` mounting heights of
the field, as EN 13201-3 asks as a minimum).

The I-table interpolation is luxkit's (bilinear in C and gamma on the file's
grid, :mod:`luxkit.distribution`), not the quadratic interpolation EN 13201-3:2015
clause 5.3.3 describes. Measured on the sample street (data/roads/street.toml: a
steep lobe, 11 deg wide in gamma, on a 5 deg x 2.5 deg grid), a three-point
Lagrange interpolation of the I-table instead changes Lavg by 1.2 %, Uo by 1.7 %
and single points by up to 8 %; files on finer grids differ less.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .layout import LuminaireSet
from .rtable import RTable

__all__ = ["Pairs", "light_pairs", "luminance", "Luminance"]


@dataclass(frozen=True)
class Pairs:
    """Every (point, luminaire) pair of a calculation.

    Attributes
    ----------
    v : (n, K, 3) float
        Point minus photometric centre (m), luminaires of all sets side by side.
    intensity_cd : (n, K) float
        The intensity towards the point, initial (no maintenance factor).
    mf : (K,) float
        The maintenance factor of each luminaire.
    height_m : (n, K) float
        Height of the luminaire above the point (``-v_z``).
    """

    v: np.ndarray
    intensity_cd: np.ndarray
    mf: np.ndarray

    @property
    def height_m(self) -> np.ndarray:
        """The height of each luminaire above each point (m)."""
        return -self.v[..., 2]


def light_pairs(points, sets: list[LuminaireSet]) -> Pairs:
    """The geometry and intensity of every (point, luminaire) pair.

    One intensity lookup per set (its luminaires share a distribution and a
    rotation): the local direction is ``(Q - P) R`` (rows), as in
    :meth:`luxkit.illuminance.Luminaire.intensity_towards`.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    vs, cds, mfs = [], [], []
    for s in sets:
        if not len(s.positions_m):
            continue
        v = pts[:, None, :] - s.positions_m[None, :, :]
        lum = s.prototype
        cd = lum.dist.intensity_at(v @ lum.rotation) * lum.scale
        vs.append(v)
        cds.append(np.nan_to_num(cd))
        mfs.append(np.full(len(s.positions_m), s.maintenance_factor))
    if not vs:
        return Pairs(np.zeros((len(pts), 0, 3)), np.zeros((len(pts), 0)), np.zeros(0))
    return Pairs(np.concatenate(vs, axis=1), np.concatenate(cds, axis=1), np.concatenate(mfs))


@dataclass(frozen=True)
class Luminance:
    """Luminance at points, and how the r-table was used.

    ``cd_m2`` (n,) maintained (or initial) luminance; ``blank`` / ``beyond``: pairs
    that used a blank r-table cell / lay beyond tan gamma 12 (r = 0); ``blank_share``
    the part of the summed luminance that the blank-cell pairs give.
    """

    cd_m2: np.ndarray
    blank: int
    beyond: int
    blank_share: float = 0.0


def _beta_deg(v: np.ndarray, points: np.ndarray, observer_m) -> np.ndarray:
    """Plan angle between O -> Q and Q -> P (deg), (n, K); 0 where P is straight above Q."""
    obs = np.asarray(observer_m, dtype=float).reshape(-1, 3)
    look = points[:, :2] - obs[:, :2]            # O -> Q, (n, 2) (or one observer per point)
    to_lum = -v[..., :2]                         # Q -> P, (n, K, 2)
    dot = look[:, None, 0] * to_lum[..., 0] + look[:, None, 1] * to_lum[..., 1]
    cross = look[:, None, 0] * to_lum[..., 1] - look[:, None, 1] * to_lum[..., 0]
    return np.degrees(np.arctan2(np.abs(cross), dot))


def luminance(points, observer_m, pairs: Pairs, surface: RTable, *,
              maintained: bool = True) -> Luminance:
    """Luminance (cd/m^2) at road points seen from ``observer_m`` (EN 13201-3 clause 7.1).

    Parameters
    ----------
    points : (n, 3) float
        Points on the road (z = 0 for a flat road).
    observer_m : (3,) or (n, 3) float
        The eye (one, or one per point as RP-8 places them).
    pairs : Pairs
        :func:`light_pairs` of ``points``.
    surface : RTable
    maintained : bool
        Apply each luminaire's maintenance factor (default); False gives initial values.

    Examples
    --------
    One luminaire of 1000 cd in every direction 10 m above the point below it, on
    R3 (r(0, 0) = 0.0294): L = 1000 x 0.0294 / 10^2 = 0.294 cd/m^2:

    >>> from luxkit import Distribution
    >>> from luxkit.illuminance import Luminaire
    >>> from luxkit.road.layout import LuminaireSet
    >>> from luxkit.road.rtable import r_table
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[1000.0, 1000.0]])
    >>> s = LuminaireSet(0, Luminaire(d, (0, 0, 0)), np.array([[0.0, 0, 10]]), 1.0, 0.0, 1.0)
    >>> q = np.array([[0.0, 0.0, 0.0]])
    >>> round(float(luminance(q, (-60, 0, 1.5), light_pairs(q, [s]), r_table("R3")).cd_m2[0]), 12)
    0.294
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 3)
    h = pairs.height_m
    above = h > 0
    hs = np.where(above, h, 1.0)
    tan_g = np.hypot(pairs.v[..., 0], pairs.v[..., 1]) / hs
    beta = _beta_deg(pairs.v, pts, observer_m)
    look = surface.r(np.where(above, beta, 0.0), np.where(above, tan_g, 0.0))
    weight = pairs.mf if maintained else 1.0
    contrib = np.where(above, pairs.intensity_cd * look.r / hs ** 2, 0.0) * weight
    total = float(contrib.sum())
    share = float(contrib[look.used_blank].sum()) / total if total > 0 else 0.0
    return Luminance(contrib.sum(axis=1), look.blank, look.beyond_count, share)
