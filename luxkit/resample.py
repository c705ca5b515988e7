"""Resampling a distribution into another photometric type, and the exact model flux.

EULUMDAT holds type C (C, gamma) data only, so an IES type B or type A file
has to be resampled before it can be written as ``.ldt``.
:func:`resample_to_c` evaluates luxkit's intensity model (bilinear in the
file's own angles, see :mod:`luxkit.distribution`) at every node of a regular
C-gamma grid, C 0..360 and gamma 0..180. That is exact at every node: the
value written there *is* the model's intensity in that direction (and it is
the stored value itself wherever a grid node coincides with a stored node,
e.g. the C0 and C90 planes of a type B file on matching angles). Between the
nodes the two interpolants differ, so the flux of the resampled model is
checked against the source's and the grid is refined (down to 1 deg x 0.5 deg)
until they agree within ``flux_tol`` unless the grid is given.

The flux checks use :func:`luxkit.photometry.luminous_flux`, the exact
integral of the bilinear model.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from .distribution import Distribution
from .geometry import direction_from_angles
from .photometry import luminous_flux
from .errors import InputError

__all__ = ["resample_to_c", "Resampled", "DEFAULT_GRIDS", "closed_gamma", "ClosedGamma",
           "EDGE_STEPS_DEG"]

#: (C step, gamma step) in degrees tried in turn when no grid is given.
DEFAULT_GRIDS: tuple[tuple[float, float], ...] = ((5.0, 2.5), (2.5, 1.25), (1.0, 0.5))


@dataclass(frozen=True)
class Resampled:
    """The result of :func:`resample_to_c`.

    Attributes
    ----------
    dist : Distribution
        Type C, symmetry ``"none"``, C 0..360 (the 360 plane repeats C0),
        gamma 0..180, in the source's stored units and factors.
    c_step_deg, gamma_step_deg : float
        The grid.
    flux_source_lm, flux_resampled_lm : float
        Exact flux of the source model and of the resampled model.
    """

    dist: Distribution
    c_step_deg: float
    gamma_step_deg: float
    flux_source_lm: float
    flux_resampled_lm: float

    @property
    def flux_change(self) -> float:
        """Relative flux change, resampled / source - 1 (0 if the source emits nothing)."""
        if self.flux_source_lm == 0:
            return 0.0
        return self.flux_resampled_lm / self.flux_source_lm - 1.0

    @property
    def grid_text(self) -> str:
        """The grid resampled onto, in words (degrees)."""
        return f"C every {self.c_step_deg:g} deg, gamma every {self.gamma_step_deg:g} deg"


def _steps(step: float, span: float, what: str) -> np.ndarray:
    if not np.isfinite(step) or step <= 0:
        raise InputError(f"{what} must be a number > 0 deg, found {step!r}")
    n = span / step
    if abs(n - round(n)) > 1e-9:
        raise InputError(f"{what} must divide {span:g} deg, found {step:g}")
    return np.linspace(0.0, span, int(round(n)) + 1)


def _dark_above_horizon(base: Distribution, c: np.ndarray, g: np.ndarray) -> bool:
    """True when the model is zero everywhere above gamma 90 (checked on the grid and
    on the source's own nodes mapped to type C)."""
    up = np.concatenate([[90.0 + 1e-9], g[g > 90.0]])
    cc, gg = np.meshgrid(c, up, indexing="ij")
    vals = np.asarray(base.intensity(cc, gg), dtype=float)
    if np.nanmax(np.abs(vals)) > 0:
        return False
    if base.photometric_type == "C":
        return bool(np.all(base.grid[:, base.v_deg > 90.0] == 0))
    hh, vv = np.meshgrid(base.h_deg, base.v_deg, indexing="ij")
    dirs = direction_from_angles(base.photometric_type, hh, vv)
    above = dirs[..., 2] > 1e-9
    return bool(np.all(base.grid[above] == 0))


def resample_to_c(dist: Distribution, *, c_step_deg: float | None = None,
                  gamma_step_deg: float | None = None, flux_tol: float = 2e-4) -> Resampled:
    """Resample any distribution onto a regular type C grid.

    Parameters
    ----------
    dist : Distribution
        Type A, B or C.
    c_step_deg, gamma_step_deg : float, optional
        The grid (C 0..360, gamma 0..180). When both are omitted the grids of
        :data:`DEFAULT_GRIDS` are tried in turn and the first whose flux agrees
        with the source's within ``flux_tol`` is kept (else the finest).
    flux_tol : float
        Relative flux agreement that ends the refinement.

    Returns
    -------
    Resampled

    Examples
    --------
    A type B source of 5 cd over the lower hemisphere (H and V -90..90) stays
    5 cd below the horizon and dark above it:

    >>> d = Distribution.from_arrays([-90.0, 90.0], [-90.0, 90.0], [[5.0, 5.0], [5.0, 5.0]],
    ...                              photometric_type="B")
    >>> r = resample_to_c(d)
    >>> r.grid_text, float(r.dist.intensity(33.0, 60.0)), float(r.dist.intensity(33.0, 120.0))
    ('C every 5 deg, gamma every 2.5 deg', 5.0, 0.0)
    """
    if c_step_deg is None and gamma_step_deg is None:
        grids = DEFAULT_GRIDS
    else:
        grids = ((float(c_step_deg if c_step_deg is not None else 5.0),
                  float(gamma_step_deg if gamma_step_deg is not None else 2.5)),)
    # evaluate the model in stored units (factors 1); the factors are carried over
    base = dist.in_stored_units()
    flux_src = luminous_flux(dist)
    best: Resampled | None = None
    for c_step, g_step in grids:
        c = _steps(c_step, 360.0, "the C step")
        g = _steps(g_step, 180.0, "the gamma step")
        g_eval = g
        if _dark_above_horizon(base, c, g):
            # the source emits nothing above gamma 90 (e.g. type B with H -90..90):
            # store 0..90 and take the lower-hemisphere limit at 90, so the model keeps
            # its step to zero there instead of a ramp over one gamma cell
            g = g[g <= 90.0]
            g_eval = g.copy()
            g_eval[-1] = 90.0 - 1e-9
        cc, gg = np.meshgrid(c, g_eval, indexing="ij")
        values = np.asarray(base.intensity(cc, gg), dtype=float)
        values = np.where(np.isfinite(values), values, 0.0)
        values[-1] = values[0]  # C360 is C0
        meta = replace(dist.meta)
        out = Distribution("C", "none", c, g, values, candela_factor=dist.candela_factor,
                           operating_factor=dist.operating_factor, scale=dist.scale, meta=meta,
                           warnings=dist.warnings)
        best = Resampled(out, c_step, g_step, flux_src, luminous_flux(out))
        if abs(best.flux_change) <= flux_tol:
            break
    assert best is not None  # DEFAULT_GRIDS or the one grid asked for: never empty
    return best


# ---------------------------------------------------------------------------
# symmetry: detection and the stored planes of a target symmetry
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Planes:
    """Stored planes for a target symmetry (what a writer writes).

    Attributes
    ----------
    symmetry : str
    h_deg : (n_h,) float
        Stored horizontal angles (type C: C0.., Isym-3 style -90..90 for
        ``"bilateral-c90"``; types A/B: H).
    v_deg : (n_v,) float
        The source's stored vertical angles.
    values : (n_h, n_v) float
        In the source's stored units (no factors).
    deviation : float
        Largest difference between the data and their symmetrised form,
        relative to the maximum value (0 when the data have the symmetry).
    """

    symmetry: str
    h_deg: np.ndarray
    v_deg: np.ndarray
    values: np.ndarray
    deviation: float = 0.0


def _c_rows(dist: Distribution) -> tuple[np.ndarray, np.ndarray]:
    """Expanded C angles in [0, 360] and their rows at the stored gamma angles."""
    off = 2 if dist.v_stored_deg[0] > 1e-9 else 0
    rows = dist.grid[:, off:off + len(dist.v_stored_deg)]
    return dist.h_deg, rows


_MIRRORS: dict[str, tuple[Callable[[float], float], ...]] = {
    "rotational": (),
    "quadrant": (lambda c: 360.0 - c, lambda c: 180.0 - c, lambda c: 180.0 + c),
    "bilateral-c0": (lambda c: 360.0 - c,),
    "bilateral-c90": (lambda c: 180.0 - c,),
    "none": (),
}


def _key(c) -> float:
    return round(float(np.mod(c, 360.0)), 6) % 360.0


def _orbit_table(dist: Distribution):
    h, rows = _c_rows(dist)
    table: dict[float, np.ndarray] = {}
    for c, row in zip(h, rows):
        table.setdefault(_key(c), row)
    return table


def symmetry_deviation(dist: Distribution, symmetry: str) -> float | None:
    """How far a type C distribution is from ``symmetry``: the largest difference
    between a plane and its mirror images, relative to the maximum value.

    None when the angle set itself is not closed under the mirrors (the data
    cannot be compressed without interpolating).
    """
    table = _orbit_table(dist)
    top = max((float(np.max(np.abs(r))) for r in table.values()), default=0.0) or 1.0
    if symmetry == "rotational":
        rows = np.stack(list(table.values()))
        return float(np.max(np.abs(rows - rows[0]))) / top
    worst = 0.0
    for c, row in table.items():
        for mirror in _MIRRORS[symmetry]:
            other = table.get(_key(mirror(c)))
            if other is None:
                return None
            worst = max(worst, float(np.max(np.abs(row - other))))
    return worst / top


def detect_symmetry(dist: Distribution, *, tol: float = 1e-6) -> str:
    """The highest symmetry the data have within ``tol`` (relative to the maximum).

    Type C: ``rotational`` > ``quadrant`` > ``bilateral-c0`` > ``bilateral-c90``
    > ``none``; types A/B: ``lateral`` > ``none``.
    """
    if dist.photometric_type != "C":
        if dist.symmetry == "lateral":
            return "lateral"
        h = dist.h_stored_deg
        vals = dist.values_stored
        top = float(np.max(np.abs(vals))) or 1.0
        mirror = {round(float(x), 6): i for i, x in enumerate(h)}
        for i, x in enumerate(h):
            j = mirror.get(round(float(-x), 6))
            if j is None or np.max(np.abs(vals[i] - vals[j])) > tol * top:
                return "none"
        return "lateral" if np.any(np.abs(h) < 1e-9) else "none"
    for s in ("rotational", "quadrant", "bilateral-c0", "bilateral-c90"):
        dev = symmetry_deviation(dist, s)
        if dev is not None and dev <= tol:
            return s
    return "none"


def planes(dist: Distribution, symmetry: str, *, close_360: bool, tol: float = 1e-6) -> Planes:
    """The planes to store for ``symmetry`` (type C), taken from luxkit's model.

    Each stored value is the model's value at that angle (the file's own number
    wherever the angle is stored, so nothing is interpolated); when the data do
    not have the asked symmetry within ``tol`` the planes of one orbit are
    averaged and ``deviation`` says by how much they differed.

    Parameters
    ----------
    close_360 : bool
        For ``"none"``: end the set at 360 with a copy of C0 (IES) or stop
        before 360 (EULUMDAT).
    """
    v = dist.v_stored_deg
    if dist.photometric_type != "C":
        if symmetry == dist.symmetry or symmetry == "none" and dist.symmetry == "none":
            return Planes(dist.symmetry, dist.h_stored_deg, v, dist.values_stored)
        if symmetry == "lateral":
            h = dist.h_stored_deg
            vals = dist.values_stored
            keep = h >= -1e-9
            mirror = {round(float(x), 6): i for i, x in enumerate(h)}
            out, dev = [], 0.0
            top = float(np.max(np.abs(vals))) or 1.0
            for i in np.flatnonzero(keep):
                j = mirror.get(round(float(-h[i]), 6))
                if j is None:
                    raise InputError(f"cannot store type {dist.photometric_type} data as "
                                     f"laterally symmetric: no plane at H={-h[i]:g}")
                d = float(np.max(np.abs(vals[i] - vals[j]))) / top
                dev = max(dev, d)
                out.append(vals[i] if d <= tol else 0.5 * (vals[i] + vals[j]))
            return Planes("lateral", np.abs(h[keep]), v, np.array(out), dev if dev > tol else 0)
        # lateral -> none: mirror
        h = dist.h_stored_deg
        vals = dist.values_stored
        m = h > 1e-9
        return Planes("none", np.concatenate([-h[m][::-1], h]), v,
                      np.concatenate([vals[m][::-1], vals]))
    table = _orbit_table(dist)
    keys = np.array(sorted(table))
    if symmetry == "rotational":
        targets = np.array([0.0])
    elif symmetry == "quadrant":
        targets = keys[keys <= 90.0 + 1e-9]
    elif symmetry == "bilateral-c0":
        targets = keys[keys <= 180.0 + 1e-9]
    elif symmetry == "bilateral-c90":
        targets = np.concatenate([keys[keys >= 270.0 - 1e-9] - 360.0, keys[keys <= 90.0 + 1e-9]])
    elif symmetry == "none":
        targets = keys
    else:
        raise InputError(f"symmetry must be one of rotational, quadrant, bilateral-c0, "
                         f"bilateral-c90, none; found {symmetry!r}")
    if symmetry != "none":
        for need in {"quadrant": (0.0, 90.0), "bilateral-c0": (0.0, 180.0),
                     "bilateral-c90": (-90.0, 90.0)}.get(symmetry, ()):
            if not np.any(np.abs(targets - need) < 1e-6):
                raise InputError(f"cannot store the data as {symmetry}: no plane at "
                                 f"C{need % 360:g}")
    deviation = symmetry_deviation(dist, symmetry) if symmetry != "none" else 0.0
    if deviation is None:
        raise InputError(f"cannot store the data as {symmetry}: the C angles are not "
                         "symmetric (the mirror planes are missing)")
    rows = []
    for c in targets:
        row = table[_key(c)]
        if deviation > tol:
            if symmetry == "rotational":
                # span-weighted mean over C
                h, rs = _c_rows(dist)
                w = np.zeros(len(h))
                w[:-1] += np.diff(h) / 2
                w[1:] += np.diff(h) / 2
                row = (w / w.sum()) @ rs
            else:
                orbit = {_key(c)} | {_key(f(c)) for f in _MIRRORS[symmetry]}
                row = np.mean([table[k] for k in orbit], axis=0)
        rows.append(row)
    h_out = targets.astype(float)
    values = np.array(rows, dtype=float).reshape(len(h_out), len(v))
    if symmetry == "none" and close_360:
        h_out = np.concatenate([h_out, [360.0]])
        values = np.concatenate([values, values[:1]], axis=0)
    return Planes(symmetry, h_out, v, values, deviation if deviation > tol else 0.0)


# ---------------------------------------------------------------------------
# closing a gamma list with zeros
# ---------------------------------------------------------------------------

#: Widths (degrees) tried, widest first, for the sliver between a data edge and the zero
#: that :func:`closed_gamma` adds beside it.
EDGE_STEPS_DEG = tuple(10.0 ** -k for k in range(3, 13))


@dataclass(frozen=True)
class ClosedGamma:
    """The result of :func:`closed_gamma`.

    Attributes
    ----------
    gamma_deg : (n,) float
        The stored gamma list with the added angles.
    values : (n_h, n) float
        The values with zeros at the added angles.
    added_deg : tuple of float
        The added angles, increasing (empty when nothing was added).
    flux_change_bound : float
        Upper bound of the relative flux change of the model (0 if nothing added).
    """

    gamma_deg: np.ndarray
    values: np.ndarray
    added_deg: tuple[float, ...]
    flux_change_bound: float


def _edge_flux_bound(peak: float, a_deg: float, b_deg: float) -> float:
    """Upper bound of the flux (in stored units x sr) of a linear ramp between 0 and at
    most ``peak`` over gamma a..b on every C plane: 2 pi x peak x (b - a) / 2 x max sin."""
    sin_max = 1.0 if a_deg <= 90.0 <= b_deg else max(np.sin(np.radians([a_deg, b_deg])))
    return float(np.pi * peak * np.radians(b_deg - a_deg) * sin_max)


def _edge_angle(edge: float, target: float, peak: float, budget: float) -> float | None:
    """The zero beside a data edge: the widest step of EDGE_STEPS_DEG towards ``target``
    whose ramp stays within ``budget`` (None when the edge values are all 0)."""
    if peak <= 0.0:
        return None
    side = 1.0 if target > edge else -1.0
    gap = abs(target - edge)
    for step in EDGE_STEPS_DEG:
        if step >= gap / 2:
            continue
        a, b = sorted((edge, edge + side * step))
        if _edge_flux_bound(peak, a, b) <= budget:
            break
    else:
        step = min(EDGE_STEPS_DEG[-1], gap / 2)
    angle = float(f"{edge + side * step:.15g}")  # clean decimals where the edge is clean
    return angle if angle != edge and (angle - target) * side < 0 else edge + side * step


def closed_gamma(dist: Distribution, gamma_deg, values, *, start_deg: float | None = None,
                 end_deg: float | None = None, tol: float = 1e-9) -> ClosedGamma:
    """A type C gamma list extended with zeros to ``start_deg`` and/or ``end_deg``.

    luxkit's model is 0 outside the stored gamma range and steps there (see
    :mod:`luxkit.distribution`). A format that needs the list to start at 0
    (EULUMDAT) or to reach 90 (IES) gets a zero at the target angle and, when
    the data are not 0 at their edge, a zero just beside the edge. The model
    then changes only in that sliver, where it ramps instead of stepping; the
    sliver is the widest of :data:`EDGE_STEPS_DEG` that keeps the flux change
    within ``tol`` (bounded by pi x edge peak x sliver width, in radians), else
    the narrowest (1e-12 deg; ``flux_change_bound`` then says by how much).

    Parameters
    ----------
    dist : Distribution
        The distribution the values come from (for its flux).
    gamma_deg : (n,) float
        Stored gamma angles, increasing.
    values : (n_h, n) float
        Stored values (the source's units, as :func:`planes` gives them).
    start_deg, end_deg : float, optional
        Where the list must start / end; nothing is added on a side that already
        reaches it.
    tol : float
        Largest relative flux change allowed.

    Returns
    -------
    ClosedGamma

    Examples
    --------
    An isotropic 100 cd upper hemisphere, gamma 90..180, to start at 0:

    >>> d = Distribution.from_arrays([0.0], [90.0, 180.0], [[100.0, 100.0]])
    >>> z = closed_gamma(d, d.v_stored_deg, d.values_stored, start_deg=0.0)
    >>> z.gamma_deg.tolist(), z.values.tolist()
    ([0.0, 89.99999999, 90.0, 180.0], [[0.0, 0.0, 100.0, 100.0]])
    >>> z.flux_change_bound < 0.5e-9
    True
    """
    g = np.asarray(gamma_deg, dtype=float)
    vals = np.asarray(values, dtype=float).reshape(-1, len(g))
    base = dist.candela_factor * dist.operating_factor
    flux = luminous_flux(dist.with_scale(1.0)) / base  # in the stored units x sr
    sides: list[tuple[int, float]] = []
    if start_deg is not None and g[0] > start_deg + 1e-9:
        sides.append((0, start_deg))
    if end_deg is not None and g[-1] < end_deg - 1e-9:
        sides.append((-1, end_deg))
    if not sides:
        return ClosedGamma(g, vals, (), 0.0)
    # half of tol: headroom for the rounding of the written numbers and of the flux sums
    budget = 0.5 * tol * flux / len(sides) if flux > 0 else 0.0
    added, bound = [], 0.0
    for index, target in sides:
        edge = float(g[index])
        peak = float(np.max(vals[:, index])) if vals.size else 0.0
        beside = _edge_angle(edge, target, peak, budget)
        added += [target] + ([beside] if beside is not None else [])
        if beside is not None:
            bound += _edge_flux_bound(peak, *sorted((edge, beside)))
    added = sorted(added)
    order = np.argsort(np.concatenate([g, added]), kind="stable")
    g_out = np.concatenate([g, added])[order]
    v_out = np.concatenate([vals, np.zeros((len(vals), len(added)))], axis=1)[:, order]
    change = bound / flux if flux > 0 else (0.0 if bound == 0 else float("inf"))
    return ClosedGamma(g_out, v_out, tuple(added), change)

