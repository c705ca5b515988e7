"""Road layouts: the cross-section, the pole rows, the luminaire pose, and the road file (TOML).

Coordinates
-----------
World metres, right-handed, z up: **x along the road** in the direction of travel
(the observers look towards +x), **y across it**, y = 0 at the right-hand edge of
the cross-section (seen in the direction of travel), increasing to the left. The
cross-section is a list of strips from that edge leftwards: driving lanes
(``lane``), ``footway``, ``cycle`` lanes, ``median`` and ``verge``. The
carriageway is the block of lanes; its edges (kerbs) are the outer edges of the
first and last lane.

Pole rows
---------
``spacing`` is the distance between consecutive luminaires of one row, and
the length of the calculation field (EN 13201-3:2015 clause 7.1.3). The
arrangements (EN 13201-3 / CIE 140 names):

- ``single``: one row at the ``side`` kerb (``right``: y = the carriageway's right
  edge, the luminaires face +y; ``left``: the left edge, facing -y);
- ``opposite``: one row at each kerb, at the same x, facing each other;
- ``staggered``: as opposite, the left row shifted by spacing / 2;
- ``twin-central``: a ``median`` between the lanes; two luminaires per pole, one at
  each edge of the median, each facing its own carriageway.

``overhang`` is the horizontal distance of the luminaire (its photometric centre)
from the kerb it serves, positive over the carriageway, negative behind the kerb;
``height`` the mounting height of the photometric centre above the road; ``offset``
the x of the row's first luminaire (the field of the first row starts there).

The pose
--------
EN 13201-3:2015 clause 6.3: the orientation about the vertical axis, then the
tilt. ``street_side_c_deg`` is the C angle of the file that points across the road to the
street side (IES roadway files: 0, as the IES street side 270-0-90 is centred on
0; CIE / EULUMDAT road files: 90, C0 along the road). Without it the file's
symmetry decides (:func:`street_side`): a file symmetric about the C0-C180 plane
has that plane across the road (0 or 180, whichever half emits more light
downwards), one symmetric about C90-C270 has 90 or 270; a rotationally
symmetric file 0; any other file the quarter (0, 90, 180, 270) that emits most
downwards, with a warning that the choice is a guess.

``tilt_deg`` is the tilt in application (upcast): **positive tilt raises the
luminaire's street-side end**, so that its photometric axis (gamma = 0) turns
from straight down towards the street side (across the road, away from the
kerb) by the tilt, about a horizontal axis along the road. That is the sense of
EN 13201-3 / CIE 140 and of RP-8's luminaire tilt. For a file measured tilted
(EULUMDAT's tilt during measurement, ``meta.measurement_tilt_deg``) the
rotation applied is ``tilt_deg - measurement_tilt_deg``.

On luxkit's pose (:func:`luxkit.geometry.aim_rotation`, photometric axis and
spin): a luminaire facing the world horizontal direction ``s`` has its axis
along ``d = sin(t) s - cos(t) z`` (t the tilt) and ``spin_deg = c_s - phi_s``,
with ``phi_s`` the azimuth of s and c_s the street-side C angle: the rotation
then takes the file's street-side direction (cos c_s, sin c_s, 0) onto s,
tilted (:func:`pose`).

Road files
----------
A road is its own TOML file, in the style of the scene files (:mod:`luxkit.scene`:
keys in metres and degrees, ``[[tables]]``, luminaire files relative to the
road file and inside its folder unless ``allow_paths``), not a ``[[road]]`` table
in a scene: a road's calculation fields, observers and luminaire rows are
generated from the cross-section, so it shares no table with a mesh scene
besides the luminaire file and the maintenance factor::

    title = "Residential street"          # optional
    maintenance_factor = 0.8              # optional, default 1
    surface = "R3"                        # CIE 144 table (R1-R4, C1, C2, W3, W4), or
    # surface = { table = "R3", q0 = 0.08 }    # scaled to Q0 = 0.08, or
    # surface = { file = "asphalt.rtable" }    # a user r-table (luxkit.road.rtable)
    class = "M4"                          # optional: EN 13201-2 class of the carriageway
    rp8_class = "collector/medium"        # optional: ANSI/IES RP-8 criteria as well
    observer_age = 23                     # optional, years (the TI age factor)

    [[strip]]                             # from the right-hand edge leftwards
    kind = "footway"                      # lane, footway, cycle, median, verge
    width = 2.0
    class = "P4"                          # optional (footway, cycle, verge, median):
                                          # P, HS, SC or EV class of the strip
    [[strip]]
    kind = "lane"
    width = 3.5
    name = "lane 1"                       # optional

    [[pole_row]]
    file = "streetlight.ies"
    arrangement = "single"                # single, opposite, staggered, twin-central
    side = "right"                        # single only: right or left kerb
    spacing = 30.0
    height = 8.0
    overhang = 0.5
    tilt_deg = 5.0                        # optional, default 0
    street_side_c_deg = 0                 # optional (default: from the symmetry)
    offset = 0.0                          # optional
    flux_lm = 9000                        # optional luminaire flux override
    maintenance_factor = 0.85             # optional: replaces the road's

Every problem is an :class:`~luxkit.InputError` naming the file, the line of the
table and the key, e.g. ``road.toml:12: [[pole_row]] #1: expected 'spacing' > 0,
found -3``.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]

from .._input import confined_path
from ..distribution import Distribution, require_distribution
from ..errors import InputError
from ..formats import read
from ..illuminance import Luminaire
from ._files import read_text
from .classes import EN13201_CLASSES, family, rp8_keys
from .rtable import RTable, r_table, read_r_table

__all__ = ["Strip", "PoleRow", "Road", "LuminaireSet", "STRIP_KINDS", "ARRANGEMENTS", "SIDES",
           "pose", "street_side", "luminaire_sets", "load_road", "parse_road",
           "MAX_STRIPS", "MAX_ROWS", "MAX_ROAD_M", "MAX_LUMINAIRES"]

#: The kinds of strip a cross-section is made of.
STRIP_KINDS = ("lane", "footway", "cycle", "median", "verge")
#: Pole-row arrangements.
ARRANGEMENTS = ("single", "opposite", "staggered", "twin-central")
#: Kerbs of a single row.
SIDES = ("right", "left")

#: Most strips a cross-section may have.
MAX_STRIPS = 64
#: Most pole rows a road may have.
MAX_ROWS = 16
#: Largest width, spacing, height or offset (m) a road file may give.
MAX_ROAD_M = 1000.0
#: Most luminaires one calculation places (raise for very long TI reaches).
MAX_LUMINAIRES = 20000


@dataclass(frozen=True)
class Strip:
    """One strip of the cross-section (width in m); ``lighting_class`` an EN 13201-2 class."""

    kind: str
    width_m: float
    name: str = ""
    lighting_class: str | None = None


@dataclass(frozen=True, eq=False)
class PoleRow:
    """A row of identical luminaires (see the module docstring for every field)."""

    dist: Distribution
    spacing_m: float
    height_m: float
    arrangement: str = "single"
    side: str = "right"
    overhang_m: float = 0.0
    tilt_deg: float = 0.0
    street_side_c_deg: float | None = None
    offset_m: float = 0.0
    flux_lm: float | None = None
    maintenance_factor: float | None = None
    name: str = ""
    file: str = ""

    def __post_init__(self):
        require_distribution(self.dist)
        if self.arrangement not in ARRANGEMENTS:
            raise InputError(f"arrangement must be one of {', '.join(ARRANGEMENTS)}; found "
                             f"{self.arrangement!r}")
        if self.side not in SIDES:
            raise InputError(f"side must be one of {', '.join(SIDES)}; found {self.side!r}")
        for what, value in (("spacing_m", self.spacing_m), ("height_m", self.height_m)):
            if not (isinstance(value, (int, float)) and 0 < value <= MAX_ROAD_M):
                raise InputError(f"{what} must be > 0 and <= {MAX_ROAD_M:g}, found {value!r}")


@dataclass(frozen=True, eq=False)
class Road:
    """A road: cross-section, pole rows, surface and what it is checked against.

    ``lighting_class`` is the EN 13201-2 class of the carriageway (M or C);
    ``rp8_class`` an ANSI/IES RP-8 criteria key (``luxkit.road.classes``). Strips may
    carry C, P, HS, SC or EV classes.
    """

    strips: tuple[Strip, ...]
    rows: tuple[PoleRow, ...]
    surface: RTable = field(default_factory=lambda: r_table("R3"))
    maintenance_factor: float = 1.0
    lighting_class: str | None = None
    rp8_class: str | None = None
    observer_age: float = 23.0
    title: str = ""
    source: str = ""

    def __post_init__(self):
        object.__setattr__(self, "strips", tuple(self.strips))
        object.__setattr__(self, "rows", tuple(self.rows))
        if not any(s.kind == "lane" for s in self.strips):
            raise InputError("a road needs at least one strip of kind 'lane'")
        if not self.rows:
            raise InputError("a road needs at least one pole row")
        for s in self.strips:
            if s.kind not in STRIP_KINDS:
                raise InputError(f"strip kind must be one of {', '.join(STRIP_KINDS)}; found "
                                 f"{s.kind!r}")
        for row in self.rows:
            if row.arrangement == "twin-central" and self.median_edges_m() is None:
                raise InputError("a twin-central row needs a 'median' strip between lanes")
        _check_class(self.lighting_class, ("M", "C"), "the carriageway's class")
        for k, s in enumerate(self.strips):
            _check_class(s.lighting_class, ("C", "P", "HS", "SC", "EV"),
                         f"the class of {self.lane_name(k)}")
        if self.rp8_class is not None and self.rp8_class.lower() not in rp8_keys():
            raise InputError(f"unknown RP-8 class {self.rp8_class!r} (valid: "
                             f"{', '.join(rp8_keys())})")

    # -- the cross-section ------------------------------------------------------
    def edges_m(self) -> np.ndarray:
        """(n + 1,) the y of every strip boundary, from 0."""
        return np.concatenate([[0.0], np.cumsum([s.width_m for s in self.strips])])

    def lane_indices(self) -> list[int]:
        """The indices of the strips that are lanes."""
        return [k for k, s in enumerate(self.strips) if s.kind == "lane"]

    def lane_name(self, k: int) -> str:
        """The name of strip ``k`` (its own, else ``lane n`` / ``footway n`` by kind)."""
        s = self.strips[k]
        if s.name:
            return s.name
        same = [j for j, t in enumerate(self.strips) if t.kind == s.kind]
        return f"{s.kind} {same.index(k) + 1}"

    def carriageway_m(self) -> tuple[float, float]:
        """(y_right, y_left): the outer edges of the outermost lanes."""
        e = self.edges_m()
        lanes = self.lane_indices()
        return float(e[lanes[0]]), float(e[lanes[-1] + 1])

    def median_edges_m(self) -> tuple[float, float] | None:
        """(y_right, y_left) of the first median that has lanes on both sides, or None."""
        e = self.edges_m()
        lanes = self.lane_indices()
        for k, s in enumerate(self.strips):
            if s.kind == "median" and lanes[0] < k < lanes[-1]:
                return float(e[k]), float(e[k + 1])
        return None

    def field_start_m(self) -> float:
        """x where the calculation field starts: the first luminaire of the first row."""
        return float(self.rows[0].offset_m)

    def field_spacing_m(self) -> float:
        """The length of the calculation field: the first row's spacing."""
        return float(self.rows[0].spacing_m)

    def reference_height_m(self) -> float:
        """The first row's mounting height (the TI observer start, EN 13201-3)."""
        return float(self.rows[0].height_m)

    def mf(self, row: PoleRow) -> float:
        """The maintenance factor of a pole row (its own, else the road's)."""
        return self.maintenance_factor if row.maintenance_factor is None else row.maintenance_factor

    def with_row(self, k: int = 0, **changes) -> "Road":
        """The road with pole row ``k`` changed (``spacing_m=``, ``height_m=``, ...)."""
        rows = list(self.rows)
        rows[k] = replace(rows[k], **changes)
        return replace(self, rows=tuple(rows))


def _check_class(name: str | None, families: tuple[str, ...], what: str) -> None:
    """An InputError unless ``name`` is None or an EN 13201-2 class of ``families``."""
    if name is None:
        return
    valid = [n for n in EN13201_CLASSES if family(n) in families]
    if name.upper() not in valid:
        raise InputError(f"{what} must be one of {', '.join(valid)}; found {name!r}")


# ---------------------------------------------------------------------------
# the pose
# ---------------------------------------------------------------------------

def pose(facing_y: float, tilt_deg: float, street_side_c_deg: float) -> tuple[np.ndarray, float]:
    """The photometric-axis direction and spin (luxkit's pose) of a road luminaire.

    Parameters
    ----------
    facing_y : {+1, -1}
        The luminaire faces +y (a right-hand kerb) or -y.
    tilt_deg : float
        Tilt in application, positive raising the street-side end (module docstring).
    street_side_c_deg : float
        The file's C angle that points to the street side.

    Returns
    -------
    direction : (3,) float
    spin_deg : float

    Examples
    --------
    An IES roadway luminaire (street side C0) on a right-hand kerb: C0 must point
    to +y, so the spin is 0 - 90 = -90 deg:

    >>> d, spin = pose(+1, 0.0, 0.0)
    >>> d.round(12).tolist(), spin
    ([0.0, 0.0, -1.0], -90.0)
    """
    s = np.array([0.0, math.copysign(1.0, facing_y), 0.0])
    t = math.radians(tilt_deg)
    direction = math.sin(t) * s - math.cos(t) * np.array([0.0, 0.0, 1.0])
    phi = math.degrees(math.atan2(s[1], s[0]))
    return direction + 0.0, float(street_side_c_deg - phi)


def _downward_flux(dist: Distribution, c_centre_deg: float) -> float:
    """Flux (relative units) below the horizontal within +-90 deg of C = ``c_centre_deg``."""
    c = c_centre_deg + np.arange(-87.5, 90.0, 5.0)
    g = np.arange(1.25, 90.0, 2.5)
    cd = dist.intensity(c[:, None], g[None, :])
    return float((cd * np.sin(np.radians(g))[None, :]).sum())


@functools.lru_cache(maxsize=64)
def street_side(dist: Distribution) -> tuple[float, str | None]:
    """The C angle (deg) of the file's street side from its symmetry, and a warning or None.

    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([90.0, 180.0, 270.0], [0.0, 60.0, 90.0],
    ...                              [[100, 300, 0], [100, 50, 0], [100, 60, 0]])
    >>> street_side(d)
    (90.0, None)
    """
    sym = dist.symmetry if dist.photometric_type == "C" else "none"
    if sym == "rotational":
        return 0.0, None
    if sym in ("bilateral-c0", "bilateral-c90"):
        a = 0.0 if sym == "bilateral-c0" else 90.0
        pick = a if _downward_flux(dist, a) >= _downward_flux(dist, a + 180.0) else a + 180.0
        return pick, None
    flux = {c: _downward_flux(dist, c) for c in (0.0, 90.0, 180.0, 270.0)}
    pick = max(flux, key=lambda c: flux[c])
    return pick, (f"the street side of {Path(dist.meta.source).name} is taken as C{pick:g} "
                  f"(the quarter that emits most downwards; its symmetry '{sym}' does not say): "
                  "give street_side_c_deg to be sure")


@dataclass(frozen=True, eq=False)
class LuminaireSet:
    """The luminaires of one side of a pole row: one distribution, pose and scale.

    ``prototype`` is the :class:`~luxkit.illuminance.Luminaire` at the origin
    (its ``rotation`` and ``scale``: flux override x LM-63 tilt factor, without the
    maintenance factor); ``positions_m`` (k, 3) the photometric centres;
    ``maintenance_factor`` the factor of the maintained values.
    """

    row: int
    prototype: Luminaire
    positions_m: np.ndarray
    maintenance_factor: float
    street_side_c_deg: float
    facing_y: float


def _row_sides(road: Road, row: PoleRow) -> list[tuple[float, float, float]]:
    """(y, facing, x shift) of each side of a row's luminaires."""
    right, left = road.carriageway_m()
    if row.arrangement == "twin-central":
        median = road.median_edges_m()
        assert median is not None  # Road checks that a twin-central row has one
        m0, m1 = median
        return [(m0 - row.overhang_m, -1.0, 0.0), (m1 + row.overhang_m, +1.0, 0.0)]
    at_right = (right + row.overhang_m, +1.0, 0.0)
    at_left = (left - row.overhang_m, -1.0, 0.0)
    if row.arrangement == "single":
        return [at_right if row.side == "right" else at_left]
    shift = row.spacing_m / 2.0 if row.arrangement == "staggered" else 0.0
    return [at_right, (at_left[0], at_left[1], shift)]


def luminaire_sets(road: Road, x_min_m: float, x_max_m: float, *,
                   warnings: list[str] | None = None) -> list[LuminaireSet]:
    """Every luminaire of the road with x in [x_min_m, x_max_m], one set per row side.

    ``warnings`` collects the street-side guesses (:func:`street_side`).
    """
    sets = []
    total = 0
    for k, row in enumerate(road.rows):
        c_s, note = ((row.street_side_c_deg, None) if row.street_side_c_deg is not None
                     else street_side(row.dist))
        if note and warnings is not None and note not in warnings:
            warnings.append(note)
        measured = row.dist.meta.measurement_tilt_deg or 0.0
        for y, facing, shift in _row_sides(road, row):
            start = row.offset_m + shift
            j0 = math.ceil((x_min_m - start) / row.spacing_m - 1e-9)
            j1 = math.floor((x_max_m - start) / row.spacing_m + 1e-9)
            n = max(0, j1 - j0 + 1)
            total += n
            if total > MAX_LUMINAIRES:
                raise InputError(f"the calculation would place more than MAX_LUMINAIRES = "
                                 f"{MAX_LUMINAIRES} luminaires (spacing {row.spacing_m:g} m): "
                                 "raise luxkit.road.layout.MAX_LUMINAIRES to allow more")
            x = start + row.spacing_m * np.arange(j0, j0 + n)
            pos = np.column_stack([x, np.full(n, y), np.full(n, row.height_m)])
            direction, spin = pose(facing, row.tilt_deg - measured, c_s)
            proto = Luminaire(row.dist, position=(0.0, 0.0, 0.0), direction=direction,
                              spin_deg=spin, flux_lm=row.flux_lm, name=row.name)
            sets.append(LuminaireSet(k, proto, pos, road.mf(row), c_s, facing))
    return sets


# ---------------------------------------------------------------------------
# the road file
# ---------------------------------------------------------------------------

_TOP_KEYS = {"title", "maintenance_factor", "surface", "class", "rp8_class", "observer_age",
             "strip", "pole_row"}
_STRIP_KEYS = {"kind", "width", "name", "class"}
_ROW_KEYS = {"file", "arrangement", "side", "spacing", "height", "overhang", "tilt_deg",
             "street_side_c_deg", "offset", "flux_lm", "maintenance_factor", "name"}
_SURFACE_KEYS = {"table", "file", "q0"}


class _Ctx:
    """Where a road file's problems are: the file and the line of each table and key."""

    def __init__(self, source: str, text: str):
        self.source = source
        self.lines = text.splitlines()

    def line_of(self, pattern: str, nth: int = 1, start: int = 1) -> int | None:
        """The line (1-based) of the ``nth`` match of ``pattern`` from line ``start`` on;
        from a table's header line, the search stops at the next table."""
        seen = 0
        for lineno, line in enumerate(self.lines[start - 1:], start):
            if start > 1 and lineno > start and line.lstrip().startswith("["):
                return None
            if re.match(pattern, line):
                seen += 1
                if seen == nth:
                    return lineno
        return None

    def error(self, where: str, message: str, line: int | None = None) -> InputError:
        at = f"{self.source}:{line}" if line else self.source
        return InputError(f"{at}: {where}: {message}" if where else f"{at}: {message}")


class _Table:
    """One table of the road file and its position, for its error messages."""

    def __init__(self, ctx: _Ctx, name: str, k: int, data, allowed: set[str]):
        self.ctx = ctx
        self.where = f"[[{name}]] #{k}" if k else ""
        self.line = (ctx.line_of(rf"\s*\[\[\s*{name}\s*\]\]", k) if k else None)
        if not isinstance(data, dict):
            raise self.error(f"expected a table, found {data!r}")
        unknown = sorted(set(data) - allowed)
        if unknown:
            raise self.error(f"unknown key {unknown[0]!r} (valid: {', '.join(sorted(allowed))})",
                             unknown[0])
        self.data = data

    def error(self, message: str, key: str | None = None) -> InputError:
        line = self.line
        if key is not None:
            found = self.ctx.line_of(rf"\s*{re.escape(key)}\s*=", 1, self.line or 1)
            line = found or line
        return self.ctx.error(self.where, message, line)

    def number(self, key: str, default=None, *, positive=False, low=None, high=MAX_ROAD_M):
        value = self.data.get(key, default)
        if value is None:
            if default is None and key in self.data:
                raise self.error(f"expected {key!r} as a number, found {value!r}", key)
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(float(value)):
            raise self.error(f"expected {key!r} as a number, found {value!r}", key)
        x = float(value)
        if positive and not x > 0:
            raise self.error(f"expected {key!r} > 0, found {value!r}", key)
        if low is not None and x < low:
            raise self.error(f"expected {key!r} >= {low:g}, found {value!r}", key)
        if high is not None and abs(x) > high:
            limit = " (luxkit.road.layout.MAX_ROAD_M)" if high == MAX_ROAD_M else ""
            raise self.error(f"expected {key!r} within +-{high:g}{limit}, found {value!r}", key)
        return x

    def required(self, key: str, **kw) -> float:
        if key not in self.data:
            raise self.error(f"missing {key!r}")
        return self.number(key, **kw)

    def text(self, key: str, default: str | None = None, choices=None) -> str | None:
        if key not in self.data:
            return default
        value = self.data[key]
        if not isinstance(value, str) or not value:
            raise self.error(f"expected {key!r} as a non-empty string, found {value!r}", key)
        if choices is not None and value not in choices:
            raise self.error(f"expected {key!r} as one of {', '.join(choices)}, found "
                             f"{value!r}", key)
        return value


def _surface(top: _Table, base: Path, allow_paths) -> RTable:
    value = top.data.get("surface", "R3")
    try:
        if isinstance(value, str):
            return r_table(value)
        if not isinstance(value, dict):
            raise top.error(f"expected 'surface' as a table name or {{table|file, q0}}, found "
                            f"{value!r}", "surface")
        unknown = sorted(set(value) - _SURFACE_KEYS)
        if unknown or ("table" in value) == ("file" in value):
            raise top.error("expected 'surface' as { table = NAME } or { file = PATH }, with an "
                            f"optional q0; found {value!r}", "surface")
        if "table" in value:
            table = r_table(str(value["table"]))
        else:
            path = confined_path(str(value["file"]), base, allow_paths, what="the r-table file",
                                 named_in="the road file")
            table = read_r_table(path)
        if "q0" in value:
            q0 = value["q0"]
            if isinstance(q0, bool) or not isinstance(q0, (int, float)):
                raise top.error(f"expected surface q0 as a number, found {q0!r}", "surface")
            table = table.with_q0(float(q0))
        return table
    except InputError as exc:
        if str(exc).startswith(top.ctx.source):
            raise
        raise top.error(str(exc), "surface") from None


def _strip(t: _Table) -> Strip:
    if "kind" not in t.data or "width" not in t.data:
        raise t.error("missing 'kind' or 'width'")
    kind = t.text("kind", choices=STRIP_KINDS)
    width = t.number("width", positive=True)
    cls = t.text("class")
    if cls is not None and kind == "lane":
        raise t.error("a lane takes the road's class (top-level 'class'), not its own", "class")
    try:
        _check_class(cls, ("C", "P", "HS", "SC", "EV"), "a strip's class")
    except InputError as exc:
        raise t.error(str(exc), "class") from None
    return Strip(str(kind), float(width), t.text("name", "") or "", cls)


def _pole_row(t: _Table, base: Path, allow_paths, reader, dists: dict) -> PoleRow:
    name = t.text("file")
    if name is None:
        raise t.error("missing 'file'")
    path = confined_path(name, base, allow_paths, what="the luminaire file",
                         named_in="the road file")
    if path not in dists:
        if reader is None and not path.exists():
            raise t.error(f"luminaire file {name!r} not found", "file")
        try:
            dists[path] = (reader or read)(path)
        except InputError as exc:
            raise t.error(str(exc), "file") from None
    mf = t.number("maintenance_factor")
    if mf is not None and not 0 < mf <= 1:
        raise t.error(f"expected 'maintenance_factor' > 0 and <= 1, found {mf:g}",
                      "maintenance_factor")
    c_s = t.number("street_side_c_deg", high=360.0)
    try:
        return PoleRow(dists[path], t.required("spacing", positive=True),
                       t.required("height", positive=True),
                       arrangement=str(t.text("arrangement", "single", ARRANGEMENTS)),
                       side=str(t.text("side", "right", SIDES)),
                       overhang_m=t.number("overhang", 0.0), tilt_deg=t.number(
                           "tilt_deg", 0.0, high=45.0), street_side_c_deg=c_s,
                       offset_m=t.number("offset", 0.0),
                       flux_lm=t.number("flux_lm", positive=True, high=1e9),
                       maintenance_factor=mf, name=t.text("name", "") or Path(name).stem,
                       file=str(path))
    except InputError as exc:
        if str(exc).startswith(t.ctx.source):
            raise
        raise t.error(str(exc)) from None


def parse_road(text: str, *, source: str = "<road>", base_dir: str | Path = ".", reader=None,
               allow_paths=None) -> Road:
    """Parse the text of a road file (see the module docstring)."""
    ctx = _Ctx(source, text)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{source}: invalid TOML: {exc}") from None
    except RecursionError:
        raise InputError(f"{source}: invalid road file: nested too deep") from None
    top = _Table(ctx, "", 0, doc, _TOP_KEYS)
    base = Path(base_dir)
    strips_raw = doc.get("strip", [])
    rows_raw = doc.get("pole_row", [])
    for key, items, limit, const in (("strip", strips_raw, MAX_STRIPS, "MAX_STRIPS"),
                                     ("pole_row", rows_raw, MAX_ROWS, "MAX_ROWS")):
        if not isinstance(items, list) or not items:
            raise ctx.error("", f"expected [[{key}]] tables, found {key} = {items!r}")
        if len(items) > limit:
            raise ctx.error("", f"{len(items)} [[{key}]] tables, above the limit of {limit} "
                                f"(raise luxkit.road.layout.{const} to allow more)")
    strips = tuple(_strip(_Table(ctx, "strip", k, s, _STRIP_KEYS))
                   for k, s in enumerate(strips_raw, 1))
    dists: dict = {}
    rows = tuple(_pole_row(_Table(ctx, "pole_row", k, r, _ROW_KEYS), base, allow_paths,
                           reader, dists) for k, r in enumerate(rows_raw, 1))
    mf = top.number("maintenance_factor", 1.0)
    if not 0 < mf <= 1:
        raise top.error(f"expected 'maintenance_factor' > 0 and <= 1, found {mf:g}",
                        "maintenance_factor")
    age = top.number("observer_age", 23.0, low=1.0, high=120.0)
    try:
        _check_class(top.text("class"), ("M", "C"), "the carriageway's class")
    except InputError as exc:
        raise top.error(str(exc), "class") from None
    rp8 = top.text("rp8_class")
    if rp8 is not None and rp8.lower() not in rp8_keys():
        raise top.error(f"unknown RP-8 class {rp8!r} (valid: {', '.join(rp8_keys())})",
                        "rp8_class")
    try:
        return Road(strips, rows, _surface(top, base, allow_paths), maintenance_factor=mf,
                    lighting_class=top.text("class"), rp8_class=top.text("rp8_class"),
                    observer_age=age, title=top.text("title", "") or "", source=source)
    except InputError as exc:
        if str(exc).startswith(source):
            raise
        raise ctx.error("", str(exc)) from None


def load_road(path: str | Path, *, reader=None, allow_paths=None) -> Road:
    """Load a road file (TOML, bounded read; luminaire and r-table files inside its folder
    unless ``allow_paths`` allows more, as for scene files)."""
    p = Path(path)
    return parse_road(read_text(p, "road file"), source=p.name, base_dir=p.parent,
                      reader=reader, allow_paths=allow_paths)
