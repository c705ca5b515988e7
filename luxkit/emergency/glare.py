"""Disability glare of emergency luminaires: the largest intensity in a zone of directions
against EN 1838 Table 1 for the mounting height.

EN 1838:2013 4.2.3: on level escape routes the intensity must not exceed Table 1's
value (by the mounting height above the floor) in the zone 60-90 deg from the downward
vertical, at every azimuth; on other routes (stairs, ramps) at every angle. Open areas
(4.3.3) and high-risk areas (4.4.3) refer to the same table (the high-risk column for
the latter); luxkit applies the 60-90 deg zone to them [the zone for areas: not checked].

The zone is in the world frame (a tilted luminaire's zone is not its own 60-90 deg
gamma band). :func:`zone_max_intensity` samples world directions every
:data:`ZONE_STEP_DEG` in polar angle and azimuth, plus, for the file's own angles, the
directions of its grid (turned by the pose), and reads the model there
(:meth:`Distribution.intensity_at`). The model is bilinear on the file's grid, so for an
untilted type C luminaire the grid nodes carry the maximum and the result is exact.
The intensity is the initial one (no maintenance factor: the glare of a new luminaire is
the largest, ISO 30061 designs glare on the worst case).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..illuminance import Luminaire
from .rules import MIN_MOUNTING_HEIGHT_M, glare_limit_cd

__all__ = ["GlareCheck", "zone_max_intensity", "glare_check", "ZONE_STEP_DEG", "LEVEL_ZONE_DEG",
           "ALL_ANGLES_DEG"]

#: Sampling step of the zone's directions (deg), besides the file's own angles.
ZONE_STEP_DEG = 1.0
#: EN 1838:2013 4.2.3: the zone of a level route (deg from the downward vertical).
LEVEL_ZONE_DEG = (60.0, 90.0)
#: Every direction (stairs and ramps).
ALL_ANGLES_DEG = (0.0, 180.0)


@dataclass(frozen=True)
class GlareCheck:
    """One luminaire against Table 1: its mounting height above the floor of the target
    it serves (the nearest in plan), the zone, the largest intensity there and the
    direction of it (polar angle from the downward vertical, azimuth from +x), the limit."""

    luminaire: str
    target: str
    target_kind: str
    mounting_height_m: float
    zone_deg: tuple[float, float]
    max_cd: float
    at_polar_deg: float
    at_azimuth_deg: float
    limit_cd: float
    column: str
    clause: str

    @property
    def passed(self) -> bool:
        return self.max_cd <= self.limit_cd

    @property
    def low_mounting(self) -> bool:
        """Mounted below :data:`MIN_MOUNTING_HEIGHT_M` (EN 1838:2013 4.1.1)."""
        return self.mounting_height_m < MIN_MOUNTING_HEIGHT_M

    def as_dict(self) -> dict:
        return {"luminaire": self.luminaire, "target": self.target,
                "target_kind": self.target_kind, "mounting_height_m": self.mounting_height_m,
                "zone_deg": list(self.zone_deg), "max_cd": self.max_cd,
                "at_polar_deg": self.at_polar_deg, "at_azimuth_deg": self.at_azimuth_deg,
                "limit_cd": self.limit_cd, "column": self.column, "clause": self.clause,
                "passed": self.passed}


def _polar_angles(lo: float, hi: float, own) -> np.ndarray:
    n = max(1, int(math.ceil((hi - lo) / ZONE_STEP_DEG - 1e-9)))
    grid = np.linspace(lo, hi, n + 1)
    extra = [g for g in own if lo <= g <= hi]
    return np.unique(np.concatenate([grid, extra]))


def zone_max_intensity(lum: Luminaire, zone_deg: tuple[float, float] = LEVEL_ZONE_DEG, *,
                       scale: float | None = None) -> tuple[float, float, float]:
    """(largest intensity in cd, its polar angle, its azimuth) over the world directions
    ``zone_deg`` (polar angles from the downward vertical) at every azimuth; where several
    directions carry it, the one of the smallest polar angle, then azimuth.

    ``scale`` multiplies the file's candela (default the luminaire's initial scale: its
    :attr:`~luxkit.Luminaire.scale` without the maintenance factor).

    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 300.0, 0.0]])
    >>> cd, polar, azimuth = zone_max_intensity(Luminaire(d, position=(0, 0, 3)))
    >>> round(cd, 9), polar, azimuth
    (300.0, 90.0, 0.0)
    """
    lo, hi = (float(a) for a in zone_deg)
    own_polar: Any = ()
    own_az: Any = ()
    dist = lum.dist
    untilted = lum.tilt_deg < 1e-9
    if untilted and dist.photometric_type == "C":
        own_polar = dist.v_deg
        own_az = (np.asarray(dist.h_deg) - lum.spin_deg) % 360.0
    polar = _polar_angles(lo, hi, own_polar)
    az = np.unique(np.concatenate([np.arange(0.0, 360.0, ZONE_STEP_DEG), own_az]))
    pp, aa = np.meshgrid(np.radians(polar), np.radians(az), indexing="ij")
    world = np.stack([np.sin(pp) * np.cos(aa), np.sin(pp) * np.sin(aa), -np.cos(pp)], axis=-1)
    k = lum.scale / lum.maintenance_factor if scale is None else scale
    cd = dist.intensity_at(world @ lum.rotation) * k
    top = float(cd.max())
    # the first direction (smallest polar angle, then azimuth) within rounding of the top
    first = int(np.flatnonzero(cd.ravel() >= top * (1 - 1e-12))[0])
    i = np.unravel_index(first, cd.shape)
    return top, float(polar[i[0]]), float(az[i[1]])


def glare_check(lum: Luminaire, *, floor_z_m: float, target: str, target_kind: str,
                level: bool = True, table=None, clause: str = "", scale: float | None = None
                ) -> GlareCheck:
    """``lum`` against EN 1838 Table 1 for its height above ``floor_z_m`` (m): the
    high-risk column for a high-risk area, the 60-90 deg zone unless ``level`` is False."""
    height = float(np.asarray(lum.position)[2]) - floor_z_m
    zone = LEVEL_ZONE_DEG if level else ALL_ANGLES_DEG
    cd, polar, az = zone_max_intensity(lum, zone, scale=scale)
    risk = target_kind == "high_risk"
    kwargs = {} if table is None else {"table": table}
    return GlareCheck(lum.name, target, target_kind, height, zone, cd, polar, az,
                      glare_limit_cd(height, high_risk=risk, **kwargs),
                      "high-risk task area" if risk else "escape route / open area", clause)
