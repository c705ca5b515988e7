"""The parts of a scene: its calculation surfaces, its luminaire entries, the luminaire
schedule and the installed power."""

from __future__ import annotations

from typing import Any

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..illuminance import Luminaire
from ..light.area import area_model
from ..light.near_field import AreaSourceRecord, NearFieldLog, far_distance_m
from ..photometry import input_watts, luminous_flux
from ..surfaces import Grid, MeshSurface


@dataclass(eq=False)
class SceneSurface:
    """A named calculation surface of a scene and how to evaluate it."""

    name: str
    surface: Grid | MeshSurface
    mode: str = "planar"
    axis: tuple = (0.0, 0.0, 1.0)
    #: The ``[[mesh]]`` a mesh surface is made of ("" for a grid).
    mesh: str = ""
    #: The ``[[room]]`` it is over or part of ("" otherwise), and which part:
    #: ``"plane"`` (a work plane ``over`` the room), ``"ceiling"``, ``"walls"``, ``"floor"``.
    room: str = ""
    part: str = ""
    #: For a part of a room: the faces of the room's mesh it was cut from (its
    #: reflectances are those faces').
    mesh_faces: np.ndarray | None = None
    #: Per point: inside a solid object (box, cylinder, closed mesh); None: none is.
    inside: np.ndarray | None = None
    #: Per point: not part of the surface (a grid over a room that is no rectangle:
    #: the cells outside the floor outline or in its border band); None: all are.
    outside: np.ndarray | None = None
    #: Keep the points inside objects in the statistics (``keep_inside = true``).
    keep_inside: bool = False
    #: What the surface must reach (:class:`~luxkit.scene.requirements.Requirement`).
    requirement: Any = None

    def counted(self) -> np.ndarray | None:
        """Per point: True when it enters the statistics; None when every point does."""
        drop = None
        if self.outside is not None:
            drop = np.asarray(self.outside, dtype=bool)
        if self.inside is not None and not self.keep_inside:
            inside = np.asarray(self.inside, dtype=bool)
            drop = inside if drop is None else drop | inside
        return None if drop is None or not drop.any() else ~drop

    @property
    def points_inside(self) -> int:
        """Points inside solid objects (not on the surface's outside cells)."""
        if self.inside is None:
            return 0
        inside = np.asarray(self.inside, dtype=bool)
        if self.outside is not None:
            inside = inside & ~np.asarray(self.outside, dtype=bool)
        return int(np.count_nonzero(inside))

    @property
    def area_m2(self) -> float:
        """The surface's area (m^2): without its outside cells, with the points inside
        objects (the reference area of the power density)."""
        if self.outside is None:
            return float(self.surface.area_m2)
        w = np.asarray(self.surface.weights, dtype=float)
        return float(w[~np.asarray(self.outside, dtype=bool)].sum())


def _luminaire_flux_lm(lum: Luminaire) -> float:
    """Initial luminaire flux (lm): the override if given, else the file's integrated flux."""
    if lum.flux_lm is not None:
        return float(lum.flux_lm)
    return float(luminous_flux(lum.dist))


@dataclass(frozen=True, eq=False)
class LuminaireEntry:
    """One ``[[luminaire]]`` table of a scene: a file placed once or as an array.

    ``file`` is the path as the scene file writes it; ``luminaires`` are the
    placed copies (items of :attr:`Scene.luminaires`); ``spectrum`` the table's
    ``spectrum`` (a :class:`luxkit.colour.FoundSpectrum`, None: the file's).
    """

    name: str
    file: str
    luminaires: tuple
    spectrum: Any = None
    #: The colour rendering index Ra: the table's ``ra``, else the file's lamp data when it
    #: gives a number; None unknown.
    ra: float | None = None

    @property
    def count(self) -> int:
        """The number of luminaires the entry placed."""
        return len(self.luminaires)


@dataclass(frozen=True)
class ScheduleRow:
    """One line of the luminaire schedule (file, count, flux, watts, mounting height, aim).

    Attributes
    ----------
    name : str
        The entry's name (as written in the scene file).
    file : str
        The entry's luminaire file (as written in the scene file).
    count : int
        Luminaires placed by the entry.
    positions : tuple of (x, y, z)
        Each placed luminaire's photometric centre (m); ``positions[0]`` is the
        entry's ``position``.
    mounting_height_m : float
        z of the photometric centre (m; the highest if the copies differ).
    aim_direction : (x, y, z)
        Unit world direction of the photometric axis (of the first copy).
    tilt_deg, spin_deg : float
        Tilt of the luminaire's vertical axis from the world vertical, and the
        spin about the photometric axis (degrees).
    flux_lm : float
        Initial luminaire flux of one luminaire (lm): the ``flux_lm`` override
        if given, else :func:`luxkit.photometry.luminous_flux` of the file
        (its ballast factor etc. applied), before the maintenance and TILT
        factors.
    input_watts : float or None
        Input power of one luminaire (W, :func:`luxkit.photometry.input_watts`), None if unknown.
    power_w : float or None
        ``count * input_watts``.
    maintenance_factor : float
        The factor applied to this entry's luminaires.
    ballast_factor : float
        The file's ballast factor (x its ballast-lamp factor) included in ``flux_lm``
        and in the intensities, as LM-63 applies it (1 when the file has none).
    """

    name: str
    file: str
    count: int
    positions: tuple
    mounting_height_m: float
    aim_direction: tuple
    tilt_deg: float
    spin_deg: float
    flux_lm: float
    input_watts: float | None
    power_w: float | None
    maintenance_factor: float
    ballast_factor: float = 1.0

    def as_dict(self) -> dict:
        """The row as a JSON-ready dict (m, lm, W)."""
        return {"name": self.name, "file": self.file, "count": self.count,
                "position": list(self.positions[0]),
                "positions": [list(p) for p in self.positions],
                "mounting_height_m": self.mounting_height_m,
                "aim_direction": list(self.aim_direction), "tilt_deg": self.tilt_deg,
                "spin_deg": self.spin_deg, "flux_lm": self.flux_lm,
                "input_watts": self.input_watts, "power_w": self.power_w,
                "maintenance_factor": self.maintenance_factor,
                "ballast_factor": self.ballast_factor}


def schedule_row(name: str, file: str, lums) -> ScheduleRow:
    """The schedule row of one ``[[luminaire]]`` entry from its placed luminaires ``lums`` (all of one file)."""
    first = lums[0]
    watts = input_watts(first.dist)
    positions = tuple(tuple(float(x) for x in lum.position) for lum in lums)
    return ScheduleRow(
        name=name, file=file, count=len(lums), positions=positions,
        mounting_height_m=max(p[2] for p in positions),
        aim_direction=tuple(float(x) for x in first.aim_direction),
        tilt_deg=float(first.tilt_deg), spin_deg=float(first.spin_deg),
        flux_lm=_luminaire_flux_lm(first), input_watts=watts,
        power_w=None if watts is None else watts * len(lums),
        maintenance_factor=float(first.maintenance_factor),
        ballast_factor=float(first.dist.operating_factor))


def power_density(total_power_w: float | None, area_m2: float, e_avg_lx: float
                  ) -> tuple[float | None, float | None]:
    """Power density (W/m^2) and power density per 100 lx of average illuminance.

    ``(P / A, (P / A) / (E_avg / 100))``; None where the power is unknown or
    E_avg is not positive.

    >>> power_density(152.0, 15.0, 400.0)
    (10.133333333333333, 2.533333333333333)
    """
    if total_power_w is None or not area_m2 > 0:
        return None, None
    d = float(total_power_w) / float(area_m2)
    return d, (d / (float(e_avg_lx) / 100.0) if e_avg_lx > 0 else None)


def tilt_files(dists) -> list[Path]:
    """The TILT files (LM-63 ``TILT=<file>``) the distributions were read with, each once."""
    found: dict[str, Path] = {}
    for d in dists:
        tilt = d.meta.tilt
        if tilt is not None and tilt.source != "INCLUDE":
            found.setdefault(tilt.source, Path(tilt.source))
    return list(found.values())


def installed_power_w(luminaires) -> float | None:
    """Sum of the luminaires' input watts; None if any is unknown."""
    total = 0.0
    for lum in luminaires:
        w = input_watts(lum.dist)
        if w is None:
            return None
        total += w
    return total


def _opening_text(lum: Luminaire) -> str:
    """``"rectangular 1.2 x 0.2 m"``, ``"circular 0.15 m"``: the opening as the file gives it."""
    op = lum.dist.meta.opening
    if op is None:
        return "none"
    dims = [x for x in (op.length_m, op.width_m, op.height_m) if x > 0]
    if op.shape in ("circular", "sphere") or (len(dims) > 1 and len(set(dims)) == 1
                                               and op.shape != "box"):
        return f"{op.shape} {dims[0]:g} m"
    return f"{op.shape} {' x '.join(f'{x:g}' for x in dims)} m"


def area_sources(entries, luminaires, log: NearFieldLog) -> list[dict]:
    """One row per ``[[luminaire]]`` table whose file has a luminous opening.

    ``model`` is ``"area"`` (the opening emits where a point is nearer than
    ``far_distance_m``) or ``"point"`` (``point_source = true``); ``points`` counts
    the calculation points, over all copies and surfaces, that got the area model;
    ``max_correction_lx`` / ``max_correction_pct`` is the largest change it made
    to one point's direct illuminance (``where``: the surface, ``at``: the point),
    the percentage of the point-source value there; ``capped_points`` the points
    nearer than the rule resolves; ``note`` an implausible opening (used as given).
    """
    index = {id(lum): k for k, lum in enumerate(luminaires)}
    listed = {id(lum) for e in entries for lum in e.luminaires}
    groups = [(e.name, list(e.luminaires)) for e in entries if e.luminaires]
    groups += [(lum.name, [lum]) for lum in luminaires if id(lum) not in listed]
    rows = []
    for name, lums in groups:
        first = lums[0]
        model = area_model(first.dist)
        if model is None:
            continue
        merged = AreaSourceRecord(-1, name)
        for lum in lums:
            rec = log.records.get(index.get(id(lum), -1))
            if rec is not None:
                merged.merge(rec)
        row = {"luminaire": name, "copies": len(lums), "opening": _opening_text(first),
               "size_m": model.size_m,
               "model": "point" if all(lum.point_source for lum in lums) else "area",
               "far_distance_m": far_distance_m(model)}
        row.update({k: v for k, v in merged.as_dict().items()
                    if k not in ("luminaire", "name")})
        row["note"] = model.note
        rows.append(row)
    return rows
