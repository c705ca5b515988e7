"""Utilisation: the IES zonal-cavity CU table and the EULUMDAT direct ratios.

IES coefficient of utilisation (:func:`cu_table`)
-------------------------------------------------
The zonal-cavity method of ANSI/IES LS-6-20 (and the IES Lighting Handbook),
from the luminaire's exact 10-degree zonal lumens. With Phi_d and Phi_u the
downward and upward flux as fractions of the lamp flux (DLOR, ULOR; for
absolute photometry fractions of the luminaire flux, DFF and 1 - DFF)::

    K_n  = exp(-A_n RCR^B_n)              zonal multiplier of the 10-degree zone n = 1..9
    DR   = sum_n K_n Phi_n / Phi_down     direct ratio (K_1 = 1)
    f    = view factor ceiling cavity -> floor cavity (opposed squares, side/gap = 10/RCR)
    C1   = (1 - rw)(1 - f^2) RCR / (2.5 rw (1 - f^2) + RCR f (1 - rw))
    C2   = (1 - rcc)(1 + f) / (1 + rcc f)
    C3   = (1 - rfc)(1 + f) / (1 + rfc f)
    C0   = C1 + C2 + C3
    CU   = 2.5 rw C1 C3 (1 - DR) Phi_d / (RCR (1 - rw)(1 - rfc) C0)
         + rcc C2 C3 Phi_u / ((1 - rcc)(1 - rfc) C0)
         + (1 - rfc C3 (C1 + C2) / ((1 - rfc) C0)) DR Phi_d / (1 - rfc)

and at RCR = 0 the limit ``CU = (Phi_d + rcc Phi_u) / (1 - rcc rfc)``. The
multiplier constants :data:`ZONAL_MULTIPLIER_A` / :data:`ZONAL_MULTIPLIER_B`
are LS-6's. The form factor is computed
exactly (:func:`parallel_rectangles_view_factor`); it agrees with the
tabulated 0.827, 0.689, ... 0.202 for RCR 1..10 within 0.0025 (0.0024 at RCR 9,
where the table reads 0.231 against 0.2286). The table has the
usual catalogue layout: RCR 0..10 down, and across the effective ceiling
cavity reflectances 80/70/50/30/10/0 % with wall reflectances 70/50/30/10 %
(80 and 70), 50/30/10 % (50, 30 and 10) and 0 % (0), floor cavity 20 %
(:data:`CU_COLUMNS`). Reflectances must be below 1 (the formula divides by
1 - rho).

These are the conventions of the published tables: the column layout, the 20 %
floor cavity, CU per rated lamp lumen (per emitted lumen for absolute
photometry) and whole percent (``luxkit cu`` prints whole percent; the JSON
keeps one decimal) are those of IES LM-57 reports and of Photometric Toolbox.
The LM-57 programs seen (I. Ashdown's published LM-57 C code, an open
re-implementation of Photometric Toolbox's calculation) replace the exact form
factor by the fit ``f = 0.026 + 0.503 exp(-0.270 RCR) + 0.470 exp(-0.119 RCR)``;
that moves no cell by more than 0.03 points on the files checked, so the exact
one is kept. Checks against other tables: for the Interlight "OVNI" highbay of
``tests/data/cu`` the two Photometric Toolbox cells eulumdat-rs publishes
(119 at RCR 0 80/70, 64 at RCR 5 80/50) come out 118.7 and 64.2; for a RAB LED
luminaire file, an independent open notebook's whole table (not redistributable:
no licence) agrees in 194 of 198 whole-percent cells and differs by 1 in four,
each of which lies within 0.02 of a half-percent rounding edge (largest
unrounded difference 0.52 points).

EULUMDAT direct ratios (:func:`direct_ratios`)
----------------------------------------------
EULUMDAT line 27 stores, for the room indices k = 0.60 ... 5.00
(:data:`ROOM_INDICES`, k = L W / (h (L + W)) = 5 / RCR), the share of the
luminaires' downward flux that falls directly on the working plane. luxkit
computes it from the distribution for a square room of side 2 k h with the
luminaires spread evenly over the ceiling plane (the dense-array limit of the
regular grids CIE 52 assumes): a luminaire ray at (C, gamma) lands h tan(gamma)
away, and the fraction of ceiling positions from which that ray stays inside
the room is ``(1 - |dx|/a)+ (1 - |dy|/a)+``, so

    DR(k) = integral I w dOmega / integral_down I dOmega

by a midpoint rule of 0.5 degrees in gamma and 2 degrees in C. This is the
physical quantity, not CIE 52's published coefficient tables (which luxkit
does not have under a usable licence). For a Lambertian distribution it is
exactly the ceiling-to-floor view factor (tests/test_utilisation.py). On the
real files of the corpus it differs from the values the files store by 0.03
to 0.05 for four of them and by 0.07 to 0.15 for three others, and stored
values are not consistent among vendors (one file stores ratios below 0.29
for a luminaire whose downward flux mostly reaches the plane, two store 1.0
everywhere).
:class:`DirectRatios` carries the file's stored values alongside.

References
----------
ANSI/IES LS-6-20; IES Lighting Handbook (zonal-cavity method); CIE 52-1982.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .distribution import Distribution
from .errors import InputError
from .photometry import output_ratios, zonal_lumens

__all__ = [
    "parallel_rectangles_view_factor",
    "ZONAL_MULTIPLIER_A",
    "ZONAL_MULTIPLIER_B",
    "CU_RCR",
    "CU_COLUMNS",
    "CU_FLOOR_CAVITY",
    "CUTable",
    "cu_table",
    "coefficient_of_utilisation",
    "ROOM_INDICES",
    "DirectRatios",
    "direct_ratios",
]


def parallel_rectangles_view_factor(a, b, c):
    """View factor between two equal, directly opposed parallel rectangles a x b, gap c.

    The classical closed form (e.g. Howell's catalogue, configuration C-11),
    broadcast; 1 at c = 0.

    Examples
    --------
    >>> round(float(parallel_rectangles_view_factor(1.0, 1.0, 1.0)), 4)
    0.1998
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    c = np.asarray(c, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        x, y = a / c, b / c
        x2, y2 = x * x, y * y
        f = 2.0 / (np.pi * x * y) * (
            0.5 * np.log((1 + x2) * (1 + y2) / (1 + x2 + y2))
            + x * np.sqrt(1 + y2) * np.arctan(x / np.sqrt(1 + y2))
            + y * np.sqrt(1 + x2) * np.arctan(y / np.sqrt(1 + x2))
            - x * np.arctan(x) - y * np.arctan(y))
    f = np.where(c == 0, 1.0, f)
    return float(f) if f.ndim == 0 else f


# ---------------------------------------------------------------------------
# IES zonal-cavity CU
# ---------------------------------------------------------------------------

#: LS-6 zonal-multiplier constants A_n for the zones 0-10 ... 80-90 (K = exp(-A RCR^B)).
ZONAL_MULTIPLIER_A = (0.0, 0.041, 0.070, 0.100, 0.136, 0.190, 0.315, 0.640, 2.100)
#: LS-6 zonal-multiplier exponents B_n.
ZONAL_MULTIPLIER_B = (0.0, 0.98, 1.05, 1.12, 1.16, 1.25, 1.25, 1.25, 0.80)

#: Room cavity ratios of the table rows.
CU_RCR = tuple(range(11))
#: (effective ceiling cavity, wall) reflectances of the table columns, catalogue layout.
CU_COLUMNS = ((0.8, 0.7), (0.8, 0.5), (0.8, 0.3), (0.8, 0.1),
              (0.7, 0.7), (0.7, 0.5), (0.7, 0.3), (0.7, 0.1),
              (0.5, 0.5), (0.5, 0.3), (0.5, 0.1),
              (0.3, 0.5), (0.3, 0.3), (0.3, 0.1),
              (0.1, 0.5), (0.1, 0.3), (0.1, 0.1),
              (0.0, 0.0))
#: Effective floor cavity reflectance of the standard table.
CU_FLOOR_CAVITY = 0.2


def _zone_fractions(dist: Distribution):
    """(per-zone downward fractions (9,), Phi_d, Phi_u, basis)."""
    z = zonal_lumens(dist)
    zones = np.array([z[f"{a}-{a + 10}"] for a in range(0, 90, 10)])
    ratios = output_ratios(dist)
    if ratios.flux_lm <= 0:
        raise InputError(f"{dist.meta.source}: the distribution emits no light; no CU")
    if ratios.dlor is not None and ratios.lamp_flux_lm is not None:
        ref, basis = ratios.lamp_flux_lm * dist.operating_factor, "lamp"
    else:
        ref, basis = ratios.flux_lm, "luminaire"
    down = zones.sum()
    return zones / ref, down / ref, z["90-180"] / ref, basis


def _direct_ratio(zone_fractions: np.ndarray, rcr) -> np.ndarray:
    """DR(RCR), broadcast over rcr, from the 9 downward zone fractions."""
    rcr = np.asarray(rcr, dtype=float)
    a = np.array(ZONAL_MULTIPLIER_A)
    b = np.array(ZONAL_MULTIPLIER_B)
    k = np.exp(-a * rcr[..., None] ** b)
    down = zone_fractions.sum()
    if down <= 0:
        return np.zeros(rcr.shape)
    return (k * zone_fractions).sum(axis=-1) / down


def coefficient_of_utilisation(phi_down, phi_up, direct_ratio, rcr, *, ceiling, walls,
                               floor=CU_FLOOR_CAVITY):
    """The zonal-cavity CU formula (module docstring), broadcast.

    Parameters
    ----------
    phi_down, phi_up : float
        Downward and upward flux fractions (of the lamp flux for a CU per lamp lumen).
    direct_ratio : array_like
        DR at each ``rcr``.
    rcr : array_like
        Room cavity ratio >= 0 (RCR = 0 uses the closed-form limit).
    ceiling, walls, floor : array_like
        Effective ceiling cavity, wall and effective floor cavity reflectances in [0, 1).

    Examples
    --------
    RCR 0: ``(Phi_d + rcc Phi_u) / (1 - rcc rfc)``

    >>> round(float(coefficient_of_utilisation(0.6, 0.2, 1.0, 0, ceiling=0.8, walls=0.5)), 6)
    0.904762
    """
    rcr = np.asarray(rcr, dtype=float)
    dr = np.asarray(direct_ratio, dtype=float)
    rcc = np.asarray(ceiling, dtype=float)
    rw = np.asarray(walls, dtype=float)
    rfc = np.asarray(floor, dtype=float)
    for name, r in (("ceiling", rcc), ("walls", rw), ("floor", rfc)):
        if np.any(~np.isfinite(r)) or np.any(r < 0) or np.any(r >= 1):
            raise InputError(f"{name} reflectance must be in [0, 1), found {r.tolist()}")
    if np.any(rcr < 0):
        raise InputError(f"room cavity ratio must be >= 0, found {rcr.tolist()}")
    zero = rcr == 0
    r = np.where(zero, 1.0, rcr)
    f = parallel_rectangles_view_factor(10.0 / r, 10.0 / r, 1.0)
    c1 = (1 - rw) * (1 - f * f) * r / (2.5 * rw * (1 - f * f) + r * f * (1 - rw))
    c2 = (1 - rcc) * (1 + f) / (1 + rcc * f)
    c3 = (1 - rfc) * (1 + f) / (1 + rfc * f)
    c0 = c1 + c2 + c3
    cu = (2.5 * rw * c1 * c3 * (1 - dr) * phi_down / (r * (1 - rw) * (1 - rfc) * c0)
          + rcc * c2 * c3 * phi_up / ((1 - rcc) * (1 - rfc) * c0)
          + (1 - rfc * c3 * (c1 + c2) / ((1 - rfc) * c0)) * dr * phi_down / (1 - rfc))
    limit = (phi_down + rcc * phi_up) / (1 - rcc * rfc)
    out = np.where(zero, limit, cu)
    return float(out) if out.ndim == 0 else out


@dataclass(frozen=True)
class CUTable:
    """An IES zonal-cavity CU table.

    Attributes
    ----------
    table : (11, 18) float
        CU as a fraction, rows RCR 0..10, columns :data:`CU_COLUMNS`.
    direct_ratio : (11,) float
        DR per row.
    phi_down, phi_up : float
        Downward and upward flux fractions used.
    basis : str
        ``"lamp"`` (CU per lamp lumen) or ``"luminaire"`` (absolute photometry).
    """

    table: np.ndarray
    direct_ratio: np.ndarray
    phi_down: float
    phi_up: float
    basis: str

    rcr = CU_RCR
    columns = CU_COLUMNS
    floor_cavity = CU_FLOOR_CAVITY

    def as_dict(self) -> dict:
        """``table``: 11 rows of 18 CU in percent, with ``rcr``, ``ceiling``, ``walls``."""
        return {
            "table": [[round(100.0 * x, 1) for x in row] for row in self.table.tolist()],
            "rcr": list(CU_RCR),
            "ceiling": [c for c, _ in CU_COLUMNS],
            "walls": [w for _, w in CU_COLUMNS],
            "floor_cavity": CU_FLOOR_CAVITY,
            "basis": self.basis,
            "direct_ratio": [round(x, 4) for x in self.direct_ratio.tolist()],
        }


def cu_table(dist: Distribution) -> CUTable:
    """The IES zonal-cavity CU table of a luminaire (module docstring).

    Examples
    --------
    A downlight with all its flux in the 0-10 degree zone and DLOR 0.8 keeps
    DR = 1 at every RCR; at RCR 0, ceiling 80 %: CU = 0.8 / (1 - 0.8 x 0.2):

    >>> import numpy as np
    >>> from luxkit.distribution import Distribution, LampSet, Metadata
    >>> g = np.array([0.0, 5.0, 10.0, 180.0])
    >>> meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 1000.0)])
    >>> d = Distribution.from_arrays([0.0], g, [[1.0, 1.0, 0.0, 0.0]], meta=meta)
    >>> d = d.with_scale(800.0 / __import__("luxkit").luminous_flux(d))
    >>> t = cu_table(d)
    >>> round(float(t.table[0, 0]), 4), round(float(t.direct_ratio[10]), 4)
    (0.9524, 1.0)
    """
    zones, phi_d, phi_u, basis = _zone_fractions(dist)
    rcr = np.array(CU_RCR, dtype=float)
    dr = _direct_ratio(zones, rcr)
    rcc = np.array([c for c, _ in CU_COLUMNS])
    rw = np.array([w for _, w in CU_COLUMNS])
    table = coefficient_of_utilisation(phi_d, phi_u, dr[:, None], rcr[:, None],
                                       ceiling=rcc[None, :], walls=rw[None, :])
    return CUTable(np.asarray(table), dr, float(phi_d), float(phi_u), basis)


# ---------------------------------------------------------------------------
# EULUMDAT direct ratios
# ---------------------------------------------------------------------------

#: The ten EULUMDAT room indices k of line 27.
ROOM_INDICES = (0.60, 0.80, 1.00, 1.25, 1.50, 2.00, 2.50, 3.00, 4.00, 5.00)

_DR_DGAMMA_DEG = 0.5
_DR_DC_DEG = 2.0


@dataclass(frozen=True)
class DirectRatios:
    """EULUMDAT direct ratios at :data:`ROOM_INDICES`.

    Attributes
    ----------
    room_index : (10,) float
    computed : (10,) float
        From the distribution (module docstring); 0 when nothing goes down.
    stored : (10,) float or None
        The file's line 27 values (None when the format has none).
    """

    room_index: np.ndarray
    computed: np.ndarray
    stored: np.ndarray | None

    def as_dict(self) -> dict:
        """The direct ratios as a JSON-ready dict, computed and stored, by room index."""
        return {"room_index": list(ROOM_INDICES),
                "computed": [round(x, 4) for x in self.computed.tolist()],
                "stored": None if self.stored is None else self.stored.tolist()}


def _downward_quadrature(dist: Distribution):
    """(tan gamma, cos C, sin C, I dOmega) on the midpoint grid of the lower hemisphere."""
    g = np.arange(_DR_DGAMMA_DEG / 2, 90.0, _DR_DGAMMA_DEG)
    c = np.arange(_DR_DC_DEG / 2, 360.0, _DR_DC_DEG)
    intensity = dist.intensity(c[:, None], g[None, :])
    d_omega = (np.sin(np.radians(g)) * math.radians(_DR_DGAMMA_DEG)
               * math.radians(_DR_DC_DEG))[None, :]
    cr = np.radians(c)[:, None]
    return np.tan(np.radians(g))[None, :], np.cos(cr), np.sin(cr), intensity * d_omega


def direct_ratios(dist: Distribution) -> DirectRatios:
    """Direct ratios for the EULUMDAT room indices, with the stored ones.

    Examples
    --------
    A narrow downlight puts (almost) everything on the working plane:

    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.array([0.0, 2.0, 3.0, 180.0])
    >>> d = Distribution.from_arrays([0.0], g, [[1.0, 1.0, 0.0, 0.0]])
    >>> bool(np.all(direct_ratios(d).computed > 0.95))
    True
    """
    tan_g, cos_c, sin_c, flux = _downward_quadrature(dist)
    down = flux.sum()
    declared = dist.meta.direct_ratios
    stored = None if declared is None else np.array(declared, dtype=float)
    if not down > 0:   # nothing goes down: 0, as EULUMDAT files of uplights store
        return DirectRatios(np.array(ROOM_INDICES), np.zeros(len(ROOM_INDICES)), stored)
    out = []
    for k in ROOM_INDICES:
        side = 2.0 * k   # square room of side 2 k h, h = 1
        wx = np.clip(1.0 - np.abs(tan_g * cos_c) / side, 0.0, None)
        wy = np.clip(1.0 - np.abs(tan_g * sin_c) / side, 0.0, None)
        out.append(float((flux * wx * wy).sum() / down))
    return DirectRatios(np.array(ROOM_INDICES), np.array(out), stored)
