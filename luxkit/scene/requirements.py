"""Lighting requirements: numbers a scene must reach, or an EN 12464-1:2021 task row.

A :class:`Requirement` holds minima of the maintained values (Em, U0, Ez, the walls'
and ceiling's Em and U0, Ra) and the UGR limit UGR_L (a maximum). In a scene file it is
a ``requirement`` table, on a ``[[surface]]`` or at the top of the file::

    requirement = { task = "34.2" }                   # EN 12464-1:2021 ref. no. 34.2
    requirement = { Em = 500, U0 = 0.6, UGR_L = 19, Ra = 80 }
    requirement = { task = "34.2", Em = 750 }         # the row, Em raised by the designer

Keys: ``task`` (a ref. no. of :data:`EN12464_2021`), ``Em`` (lx), ``U0``, ``UGR_L``,
``Ra``, ``Ez`` (lx, cylindrical), ``Em_wall``, ``U0_wall``, ``Em_ceiling``,
``U0_ceiling``. A number given beside ``task`` replaces the row's.

EN 12464-1:2021's schedule of requirements (clause 7, tables 9 to 61; each row a
ref. no. "table.row") gives per task Em required and modified, Uo, Ra, RUGL, Ez,
Em,wall and Em,ceiling. :data:`EN12464_2021` ships the rows and columns that could be
checked against two independent public transcriptions of the 2021 tables (the
standard itself is not public): every value in it was read in both; a column that
one source alone gave is None (not shipped; give the number in the scene file).
The sources, by tag:

- ``T1``: the EN 12464-1:2021 rows of the norm codifier of the ``illuminance-3d``
  project (github.com/maytoni-dsb/illuminance-3d, ``js/norms-data.js``, generated from
  the standard's text, tables 9-61): ref. no., task, Em required, Uo;
- ``T2``: the EN 12464-1:2021 task table of the ProtectionPro room-lighting module
  (Em required, Uo, UGR limit, Ra, Ez, walls, ceiling; rows without ref. nos.);
- ``P1``: Performance in Lighting's EN 12464-1 page (performanceinlighting.com,
  "EN 12464-1 ... requirements for offices"): Filing, copying 300 / 500 lx, Uo 0,40,
  Ra 80, and the 2021 columns (required, modified, Uo, Ra, RUGL, Ez, wall, ceiling);
- ``P2``: the prEN 12464-1 discussion of hildiberg.is: writing, typing, reading, data
  processing, Em 500 lx, upper value 1 000 lx;
- ``P3``: TRILUX's lighting practice pages: traffic routes and corridors 100 lx;
- ``T3``: a public EN 12464-1:2021 requirement database (``LightingRequirement``,
  Python): writing, typing, reading, data processing 500 lx, Uo 0.6, UGR 19, Ra 80;
  technical drawing 750 lx, Uo 0.7.

Not shipped: the logistics and warehouse rows of Table 13 (T1 alone), Ez, Em,wall and
Em,ceiling of every row (T2 alone), UGR and Ra of every row but 34.2 and Ra of 34.1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from ..errors import InputError


@dataclass(frozen=True)
class TaskRow:
    """One row of EN 12464-1:2021's schedule of lighting requirements.

    ``em_lx`` is "Em required" (maintained, lx), ``em_modified_lx`` "Em modified"
    (the higher value context may call for); ``uo`` the minimum U0 = Emin / Em;
    ``ra`` the minimum colour rendering index; ``ugr_l`` RUGL, the UGR limit. None:
    not shipped (see the module docstring). ``floor_level``: the standard gives the
    illuminance at floor level. ``sources``: the tags of the module docstring.
    """

    ref: str
    table: str
    task: str
    em_lx: float
    uo: float
    em_modified_lx: float | None = None
    ra: float | None = None
    ugr_l: float | None = None
    floor_level: bool = False
    sources: str = "T1, T2"

    @property
    def citation(self) -> str:
        return f"EN 12464-1:2021 {self.table.split(' (')[0]}, ref. no. {self.ref}"


def _row(ref, table, task, em, uo, **kw) -> TaskRow:
    return TaskRow(ref, table, task, em, uo, **kw)


_T9 = "Table 9 (traffic zones inside buildings)"
_T10 = "Table 10 (rest, sanitation and first aid rooms)"
_T34 = "Table 34 (offices)"

#: EN 12464-1:2021 rows luxkit ships, by ref. no. (each value checked in two sources).
EN12464_2021: dict[str, TaskRow] = {r.ref: r for r in (
    _row("9.1", _T9, "Corridors and circulation areas", 100, 0.40, floor_level=True,
         sources="T1, T2, P3"),
    _row("9.2", _T9, "Stairs, escalators, travolators", 100, 0.40, floor_level=True),
    _row("10.1", _T10, "Canteens and break areas", 200, 0.40),
    _row("10.4", _T10, "Cloakrooms, washrooms, bathrooms, toilets", 200, 0.40),
    _row("11.1", "Table 11 (control rooms)", "Plant rooms, switch gear rooms", 200, 0.40),
    _row("12.1", "Table 12 (store rooms, cold stores)", "Store and stockrooms", 100, 0.40),
    _row("19.5.1", "Table 19 (electrical and electronic industry)",
         "Assembly work: rough, e.g. large transformers", 300, 0.60),
    _row("19.5.2", "Table 19 (electrical and electronic industry)",
         "Assembly work: medium, e.g. switchboards", 500, 0.60),
    _row("19.5.3", "Table 19 (electrical and electronic industry)",
         "Assembly work: fine, e.g. telephones, radios, IT equipment", 750, 0.70),
    _row("34.1", _T34, "Filing, copying, etc.", 300, 0.40, em_modified_lx=500, ra=80,
         sources="T1, T2, P1"),
    _row("34.2", _T34, "Writing, typing, reading, data processing", 500, 0.60,
         em_modified_lx=1000, ra=80, ugr_l=19, sources="T1, T2, T3, P2"),
    _row("34.3", _T34, "Technical drawing", 750, 0.70, sources="T1, T2, T3"),
    _row("34.4", _T34, "CAD work stations", 500, 0.60),
    _row("34.5.1", _T34, "Conference and meeting rooms", 500, 0.60),
    _row("34.6", _T34, "Reception desk", 300, 0.60),
    _row("34.7", _T34, "Archiving", 200, 0.40),
    _row("35.1", "Table 35 (retail premises)", "General sales area", 300, 0.40),
    _row("36.1", "Table 36 (places of public assembly, general areas)", "Entrance halls",
         100, 0.40),
    _row("42.3", "Table 42 (car parks, indoor)",
         "Traffic lanes, internal ramps and pedestrian paths", 75, 0.40, floor_level=True),
    _row("44.1", "Table 44 (educational buildings)", "Classroom - general activities", 500,
         0.60),
)}

#: The scene file's requirement keys and the :class:`Requirement` field each sets.
KEYS = {"Em": "em_lx", "U0": "u0", "UGR_L": "ugr_l", "Ra": "ra", "Ez": "ez_lx",
        "Em_wall": "em_wall_lx", "U0_wall": "u0_wall", "Em_ceiling": "em_ceiling_lx",
        "U0_ceiling": "u0_ceiling"}


@dataclass(frozen=True)
class Requirement:
    """What a surface (or the scene) must reach; None: not required.

    ``sources`` names, per field set, where its value came from (a :class:`TaskRow`'s
    citation or ``"scene file"``); ``task`` the row, when one was named.

    >>> r = requirement_of({"task": "34.2", "Em": 750})
    >>> r.em_lx, r.u0, r.ugr_l, r.sources["em_lx"], r.sources["u0"][:24]
    (750.0, 0.6, 19.0, 'scene file', 'EN 12464-1:2021 Table 34')
    """

    em_lx: float | None = None
    u0: float | None = None
    ugr_l: float | None = None
    ra: float | None = None
    ez_lx: float | None = None
    em_wall_lx: float | None = None
    u0_wall: float | None = None
    em_ceiling_lx: float | None = None
    u0_ceiling: float | None = None
    task: TaskRow | None = None
    sources: dict = field(default_factory=dict)

    def given(self) -> dict:
        """The fields set, by name (in :data:`KEYS` order)."""
        return {f.name: getattr(self, f.name) for f in fields(self)
                if f.name in KEYS.values() and getattr(self, f.name) is not None}


def requirement_of(table: dict, where: str = "requirement") -> Requirement:
    """A :class:`Requirement` from a scene file's ``requirement`` table (see the module
    docstring); an InputError names the key and what was expected."""
    if not isinstance(table, dict):
        raise InputError(f"{where}: expected a table {{ task = \"34.2\", Em = 500, ... }}, "
                         f"found {table!r}")
    unknown = sorted(set(table) - set(KEYS) - {"task"})
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r} (valid: task, "
                         f"{', '.join(KEYS)})")
    req = Requirement()
    if "task" in table:
        req = task_requirement(table["task"], where)
    values: dict[str, float] = {}
    sources = dict(req.sources)
    for key, name in KEYS.items():
        if key not in table:
            continue
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                or v < 0 or (name.startswith("u0") and v > 1):
            what = "a number from 0 to 1" if name.startswith("u0") else "a number >= 0"
            raise InputError(f"{where}: expected {key!r} as {what}, found {v!r}")
        values[name] = float(v)
        sources[name] = "scene file"
    return replace(req, sources=sources, **values)  # type: ignore[arg-type]


def task_requirement(ref, where: str = "requirement") -> Requirement:
    """The :class:`Requirement` of EN 12464-1:2021 row ``ref`` (its shipped columns)."""
    row = EN12464_2021.get(str(ref).strip()) if isinstance(ref, str) else None
    if row is None:
        raise InputError(f"{where}: 'task' {ref!r} is no EN 12464-1:2021 ref. no. luxkit "
                         f"ships (rows: {', '.join(EN12464_2021)})")
    values = {"em_lx": float(row.em_lx), "u0": float(row.uo)}
    if row.ugr_l is not None:
        values["ugr_l"] = float(row.ugr_l)
    if row.ra is not None:
        values["ra"] = float(row.ra)
    return Requirement(**values, task=row, sources={k: row.citation for k in values})
