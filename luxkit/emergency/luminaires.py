"""Emergency luminaires: the light of a scene's luminaires in emergency mode.

A ``[[luminaire]]`` table gives emergency light in one of four ways (checked in this
order; none of them: the luminaire is normal lighting, off when the supply fails):

- ``emergency_file = "em.ldt"``: the emergency-mode photometry, placed in the same poses
  (a ``.gldf`` there gives its emergency emitters);
- ``emergency_factor = f``: the emergency ballast lumen factor (EBLF, 0 < f <= 1) on the
  normal file: the emergency flux is f times the normal flux (``flux_lm`` included);
- ``emergency = true``: the file itself is the emergency photometry (a dedicated
  emergency luminaire);
- a ``.gldf`` file whose variant has emergency emitters (``EmergencyOnly``, or
  ``Combined`` ones at their ``EmergencyBallastLumenFactor``; read by
  :func:`luxkit.formats.gldf.read_gldf` with ``emergency=True``) is picked up without a
  key (``emergency = false`` turns that off).

``rated_duration_h`` is the luminaire's rated duration (EN 60598-2-22 marking);
``end_of_duration_factor`` the ratio of its light at the end of that duration to the
light at its start (NFPA 101's declined levels; default 1, with a warning when NFPA 101
is checked). Each luminaire keeps its maintenance factor (ageing of the emergency
source as given).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..formats.gldf import read_gldf
from ..illuminance import Luminaire
from ..photometry import luminous_flux

__all__ = ["EmergencyLuminaire", "LUMINAIRE_KEYS", "emergency_luminaires", "placed_like"]

#: The keys a ``[[luminaire]]`` table may carry for emergency lighting.
LUMINAIRE_KEYS = frozenset({"emergency", "emergency_file", "emergency_factor",
                            "rated_duration_h", "end_of_duration_factor"})


@dataclass(frozen=True, eq=False)
class EmergencyLuminaire:
    """One placed luminaire in emergency mode.

    ``luminaire`` is the emergency light placed (its maintenance factor applied);
    ``entry`` the ``[[luminaire]]`` table's name; ``source`` says where the emergency
    photometry came from; ``rated_duration_h`` and ``end_factor`` as the table gives them
    (None: not given).
    """

    luminaire: Luminaire
    entry: str
    source: str
    rated_duration_h: float | None = None
    end_factor: float | None = None

    @property
    def name(self) -> str:
        return self.luminaire.name

    @property
    def initial_scale(self) -> float:
        """What multiplies the file's candela before ageing (flux override, EBLF, tilt):
        the luminaire's :attr:`~luxkit.Luminaire.scale` without its maintenance factor."""
        return self.luminaire.scale / self.luminaire.maintenance_factor

    def as_dict(self) -> dict:
        lum = self.luminaire
        return {"name": self.name, "entry": self.entry, "source": self.source,
                "position_m": np.asarray(lum.position).tolist(),
                "aim_direction": lum.aim_direction.tolist(),
                "flux_lm": float(luminous_flux(lum.dist)) * self.initial_scale,
                "maintenance_factor": lum.maintenance_factor,
                "rated_duration_h": self.rated_duration_h, "end_factor": self.end_factor}


def placed_like(lum: Luminaire, dist, *, flux_lm: float | None = None) -> Luminaire:
    """``dist`` placed in ``lum``'s pose, with its maintenance factor and name."""
    return Luminaire(dist, position=lum.position, aim=lum.aim, direction=lum.direction,
                     spin_deg=lum.spin_deg, flux_lm=flux_lm,
                     maintenance_factor=lum.maintenance_factor, name=lum.name)


def _factor(reader, where: str, table: dict, key: str) -> float | None:
    if key not in table:
        return None
    return reader.number(where, key, table[key], positive=True, high=1.0)


def _emergency_gldf(reader, where: str, name: str, key: str):
    """The emergency photometry of the ``.gldf`` a table names (None: it has none)."""
    path = reader.path(where, name, "the luminaire file")
    try:
        dist = read_gldf(path, emergency=True)
    except InputError as exc:
        if "no emergency emitter" in str(exc):
            return None
        raise reader.error(where, f"cannot read {name!r}: {str(exc).splitlines()[0]}") from None
    reader.note_file(path)
    return dist


def _mode(reader, where: str, table: dict, entry):
    """(distribution or None for "use the placed file", flux scale, source) of one table,
    or None when it gives no emergency light."""
    flag = table.get("emergency")
    if flag is not None and not isinstance(flag, bool):
        raise reader.error(where, f"expected 'emergency' as true or false, found {flag!r}")
    given = [k for k in ("emergency_file", "emergency_factor") if k in table]
    if len(given) == 2:
        raise reader.error(where, "give 'emergency_file' or 'emergency_factor', not both")
    if flag is False and (given or "rated_duration_h" in table):
        other = given[0] if given else "rated_duration_h"
        raise reader.error(where, f"'emergency = false' with {other!r}: say which it is")
    if "emergency_file" in table:
        name = reader.string(where, "emergency_file", table["emergency_file"])
        if Path(name).suffix.lower() == ".gldf":
            dist = _emergency_gldf(reader, where, name, "emergency_file")
            if dist is None:
                raise reader.error(where, f"emergency_file {name!r} has no emergency emitter")
            return dist, 1.0, f"emergency photometry of {name} (GLDF)"
        return reader.distribution(where, name, "emergency_file"), 1.0, f"emergency_file {name}"
    if "emergency_factor" in table:
        f = _factor(reader, where, table, "emergency_factor")
        return None, f, f"{entry.file} x emergency ballast lumen factor {f:g}"
    if flag:
        return None, 1.0, f"{entry.file} (an emergency luminaire's photometry)"
    if flag is None and reader.reads_files and Path(entry.file).suffix.lower() == ".gldf":
        dist = _emergency_gldf(reader, where, entry.file, "file")
        if dist is not None:
            return dist, 1.0, f"emergency emitters of {entry.file} (GLDF)"
    if "end_of_duration_factor" in table or "rated_duration_h" in table:
        raise reader.error(where, "a rated duration for a luminaire without emergency light: "
                                  "add emergency = true, emergency_file or emergency_factor")
    return None


def emergency_luminaires(reader, where: str, table: dict, entry) -> list[EmergencyLuminaire]:
    """The emergency luminaires of one ``[[luminaire]]`` table (its placed copies), or []."""
    mode = _mode(reader, where, table, entry)
    if mode is None:
        return []
    dist, scale, source = mode
    hours = None
    if "rated_duration_h" in table:
        hours = reader.number(where, "rated_duration_h", table["rated_duration_h"], positive=True)
    end = _factor(reader, where, table, "end_of_duration_factor")
    out = []
    for lum in entry.luminaires:
        if dist is None:  # the placed file itself, times the EBLF
            flux = None if scale == 1.0 else scale * (lum.flux_lm if lum.flux_lm is not None
                                                     else float(luminous_flux(lum.dist)))
            if flux is not None and not (flux > 0 and math.isfinite(flux)):
                raise reader.error(where, "the luminaire emits nothing to scale by "
                                          "emergency_factor")
            placed = lum if flux is None else placed_like(lum, lum.dist, flux_lm=flux)
        else:
            try:
                placed = placed_like(lum, dist)
            except InputError as exc:
                raise reader.error(where, str(exc)) from None
        out.append(EmergencyLuminaire(placed, entry.name, source, hours, end))
    return out
