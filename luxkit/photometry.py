"""Luminous flux, zonal lumens, output ratios, beam and field angles, scaling.

Everything here integrates or searches **the interpolation model** of
:class:`~luxkit.distribution.Distribution` (bilinear in the file's own angles on
the expanded whole-sphere grid, zero where the file has no data), so results
do not depend on how the file happens to be sampled beyond what the model
itself says.

Total flux (standards.md 4.1)
    For each expanded cell the model is bilinear, so the integral over the
    horizontal angle is ``(dh/2) (ring(left plane) + ring(right plane))`` and the
    ring integral of a piecewise-linear ``I(v)`` times ``sin(gamma)`` (type C)
    or ``cos(V)`` (types A/B, V is a latitude) has a closed form per cell. The
    whole integral is ``w_h @ I @ w_v`` with per-sample weights: exact for the
    model, right for non-equidistant angles, partial ranges (data ending at 90
    emit nothing above) and every symmetry. ``method="zonal"`` is the IES
    10-degree zonal-lumen method instead (zone midpoint intensity times zone
    solid angle).

Flux per gamma zone (zonal lumens, DLOR/ULOR, flux code, BUG)
    Type C: exact, with the same closed forms restricted to each zone (and to
    forward/back half spaces in C). Type A: the up/down split (V = 0) is exact.
    Type B: the up/down split (H = +-90) is exact. Finer zones for types A/B
    come from a Gauss-Legendre (gamma) x midpoint (C) quadrature of the model
    in the luminaire frame (0.5 deg in C, 10 nodes per 10 deg zone), rescaled so
    each hemisphere adds up to its exact flux; on a smooth 1-deg type B grid the
    zone fluxes agree with the closed forms within 1e-4 relative.

Scaling (standards.md 1.11, 2.4 and 7 items 4-5)
    ``dist.intensity_cd`` = stored value x ``candela_factor`` x
    ``operating_factor`` x ``scale``:

    - the candela multiplier (IES) or lamp flux / 1000 x CFLI (EULUMDAT) is
      ``candela_factor`` and always applies;
    - the ballast factor, and for LM-63-1986/1991 the ballast-lamp factor, are
      ``operating_factor``: applied by default, as Radiance's ies2rad does;
      ``dist.with_ballast(False)`` switches them off. The LM-63-2019
      file-generation type is never a factor;
    - :func:`rescale` (a lumen override to a luminaire or lamp flux) and
      :func:`tilted` (the TILT factor at an installed tilt) set ``scale``.

    Relative photometry (a rated lamp flux ``dist.lamp_flux_lm``) gives LOR =
    flux / (lamp flux x ``operating_factor``): the ballast factor scales the
    lamps and the luminaire alike, so LOR (and cd per 1000 lamp lumens) is the
    same with or without it. A lumen override and a tilt factor change the
    lamps' flux with the candela (LOR kept; ``rescale(..., keep_lor=False)``
    instead keeps the lamps). Absolute photometry (``dist.is_absolute``) has no
    LOR (None). Efficacy is the integrated (operating) flux over the input
    watts, which are the luminaire's as operated.

References
----------
IES LM-63-2002; IES TM-15-11 Addendum A; CIE 121:1996; CIE S 017 (ILV
17-27-077); ``/work/shared/docs/standards.md`` sections 1.11, 2.4, 4.1-4.3, 4.11.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from . import _jit
from .distribution import cell_search
from .errors import InputError

__all__ = [
    "FLUX_METHODS",
    "BEAM_DEFINITIONS",
    "ZONE_EDGES_DEG",
    "luminous_flux",
    "input_watts",
    "operating_lamp_flux_lm",
    "zonal_lumens",
    "OutputRatios",
    "output_ratios",
    "BeamAngles",
    "beam_angles",
    "efficacy_lm_per_w",
    "rescale",
    "tilted",
    "summary",
]

#: The 10-degree zone edges of the IES zonal-lumen summary, degrees from nadir.
ZONE_EDGES_DEG = tuple(float(x) for x in range(0, 181, 10))

#: The cumulative ranges reported besides the 10-degree zones.
ZONE_RANGES_DEG = ((0, 30), (0, 40), (0, 60), (0, 90), (90, 120), (90, 130), (90, 150),
                   (90, 180), (0, 180))

#: CIE flux-code cone edges: cumulative solid angles pi/2, pi, 3 pi/2, 2 pi.
FLUX_CODE_EDGES_DEG = (float(np.degrees(np.arccos(0.75))), 60.0,
                       float(np.degrees(np.arccos(0.25))), 90.0)

# every gamma edge any metric needs; one integration serves them all
_ALL_EDGES_DEG = tuple(sorted(set(ZONE_EDGES_DEG) | set(FLUX_CODE_EDGES_DEG)))

_TWO_PI = 2.0 * np.pi

# the gamma zones (sin measure) and C ranges a type C summary integrates: each
# set is computed with the others in one call
_V_SETS_C = ((_ALL_EDGES_DEG[:-1], _ALL_EDGES_DEG[1:]), ((0.0, 90.0), (90.0, 180.0)),
             ((0.0,), (180.0,)))
_H_SETS_C = (((-90.0, 90.0), (90.0, 270.0)), ((0.0, 360.0),))


# ---------------------------------------------------------------------------
# exact weights of piecewise-linear functions
# ---------------------------------------------------------------------------

def _antiderivatives(x: np.ndarray, measure: str):
    """(F0, F1) with F0' = m(x), F1' = x m(x) for the measure m."""
    if measure == "sin":
        return -np.cos(x), np.sin(x) - x * np.cos(x)
    if measure == "cos":
        return np.sin(x), np.cos(x) + x * np.sin(x)
    return x, 0.5 * x * x


_GL4_NODES, _GL4_WEIGHTS = np.polynomial.legendre.leggauss(4)
_GL4_T = _GL4_NODES[:, None]
_GL4_W = _GL4_WEIGHTS[:, None]

# pieces narrower than this (radians) use Gauss-Legendre instead of the closed form
_NARROW_RAD = 0.05


def _piece_weights(a, b, p, q, measure: str):
    """Weights (wa, wb) of the left/right samples of cells [a, b] for pieces [p, q] in them.

    Elementwise on equal-shaped arrays (radians); 0 where the piece is empty or
    the cell has no width. The closed form (standards.md 4.1) loses ~eps/h^2 to
    cancellation, so narrow pieces (< 0.05 rad) use 4-point Gauss-Legendre
    instead (exact for degree-7 polynomials; relative error < 1e-15 on such
    pieces); the closed form is skipped when every piece is narrow. The linear
    measure (horizontal angles) is written in cell-local form, exact always.
    """
    width = b - a
    ok = (width > 0) & (q > p)
    safe = np.where(width > 0, width, 1.0)
    if measure == "lin":
        wa = ((b - p) ** 2 - (b - q) ** 2) / (2.0 * safe)
        wb = ((q - a) ** 2 - (p - a) ** 2) / (2.0 * safe)
    else:
        narrow = ok & (q - p < _NARROW_RAD)
        if narrow.all():
            wa = wb = None
        else:
            f0p, f1p = _antiderivatives(p, measure)
            f0q, f1q = _antiderivatives(q, measure)
            i0 = f0q - f0p  # integral of m over [p, q]
            i1 = f1q - f1p  # integral of x m over [p, q]
            wa = (b * i0 - i1) / safe  # weight of the cell's left sample
            wb = (i1 - a * i0) / safe  # weight of its right sample
        if narrow.any():
            half = 0.5 * (q - p)
            mid = 0.5 * (q + p)
            xk = mid + half * _GL4_T  # (4, ...) nodes
            mk = _GL4_W * half * (np.sin(xk) if measure == "sin" else np.cos(xk))
            ta = mk * (b - xk) / safe
            tb = mk * (xk - a) / safe
            # summed node by node, as a running sum from 0
            ga = (((0.0 + ta[0]) + ta[1]) + ta[2]) + ta[3]
            gb = (((0.0 + tb[0]) + tb[1]) + tb[2]) + tb[3]
            if wa is None:
                wa, wb = ga, gb
            else:
                wa = np.where(narrow, ga, wa)
                wb = np.where(narrow, gb, wb)
    return np.where(ok, wa, 0.0), np.where(ok, wb, 0.0)


@lru_cache(maxsize=64)
def _cell_weights_cached(x_bytes: bytes, measure: str):
    """``(x, wa, wb)``: radians and the weights of every whole cell ``[x_i, x_i+1]``."""
    x = np.radians(np.frombuffer(x_bytes, dtype=float))
    a, b = x[:-1], x[1:]
    wa, wb = _piece_weights(a, b, a, b, measure)
    for arr in (x, wa, wb):
        arr.setflags(write=False)
    return x, wa, wb


@lru_cache(maxsize=64)
def _linear_weights_cached(x_bytes: bytes, los: tuple, his: tuple, measure: str) -> np.ndarray:
    n = len(x_bytes) // 8
    k = len(los)
    w = np.zeros((n, k))
    if n < 2:
        w.setflags(write=False)
        return w
    # every cell's whole-cell weights once per grid; a zone takes them for the
    # cells it covers and integrates only the cells its edges fall inside
    # (the same operations on the same numbers: the result is the same)
    x, wa_cell, wb_cell = _cell_weights_cached(x_bytes, measure)
    lo = np.radians(np.asarray(los, dtype=float))[None, :]
    hi = np.radians(np.asarray(his, dtype=float))[None, :]
    a = x[:-1, None]
    b = x[1:, None]
    p = np.minimum(np.maximum(lo, a), b)
    q = np.minimum(np.maximum(hi, a), b)
    full = (p == a) & (q == b)
    wa = np.where(full, wa_cell[:, None], 0.0)
    wb = np.where(full, wb_cell[:, None], 0.0)
    part = (q > p) & ~full
    if part.any():
        ci, zi = np.nonzero(part)
        pa, pb = _piece_weights(x[ci], x[ci + 1], p[ci, zi], q[ci, zi], measure)
        wa[ci, zi] = pa
        wb[ci, zi] = pb
    w[:-1] += wa
    w[1:] += wb
    w.setflags(write=False)
    return w


def _clear_weight_caches() -> None:
    """Empty the module-level weight caches (benchmarks: the first use of a grid)."""
    _linear_weights_cached.cache_clear()
    _cell_weights_cached.cache_clear()


def _linear_weights(x_deg: np.ndarray, los, his, measure: str) -> np.ndarray:
    """Weights (n, k): integral over [lo_k, hi_k] of the piecewise-linear interpolant.

    ``w[:, k] @ f`` is the exact integral of ``f_interp(x) m(x) dx`` (x in
    radians) over ``[lo_k, hi_k]`` (degrees) for samples ``f`` at ``x_deg``
    (non-decreasing; a repeated angle is a step).
    """
    x = np.ascontiguousarray(x_deg, dtype=float)
    return _linear_weights_cached(x.tobytes(), tuple(float(v) for v in np.atleast_1d(los)),
                                  tuple(float(v) for v in np.atleast_1d(his)), measure)


# ---------------------------------------------------------------------------
# per-grid cache on the Distribution instance
# ---------------------------------------------------------------------------

def _grid_cache(dist) -> dict:
    """A dict on ``dist`` for arrays that depend only on its expanded angles.

    It lives in the instance ``__dict__`` (as ``Distribution._expanded`` does),
    so it is dropped with the instance. Only factor-independent things go in
    (integration weights, interpolation indices, angle axes), never candela:
    ``with_scale``/``with_ballast`` build a new instance without this dict, and
    whatever they recompute comes from the module-level weight cache anyway.
    """
    cache = dist.__dict__.get("_photometry_grid_cache")
    if cache is None:
        cache = {}
        dist.__dict__["_photometry_grid_cache"] = cache
    return cache


def _v_weights(dist, los, his, measure: str) -> np.ndarray:
    """``_linear_weights`` over ``dist.v_deg``, cached on the instance.

    The zone sets every type C summary needs are integrated in one call (each
    zone's column is computed on its own, so the result is the same).
    """
    key = ("v", tuple(los), tuple(his), measure)
    cache = _grid_cache(dist)
    w = cache.get(key)
    if w is None:
        sets = [(tuple(los), tuple(his))]
        if measure == "sin" and sets[0] in _V_SETS_C:
            sets = _V_SETS_C
        allw = _linear_weights(dist.v_deg, [x for lo, _ in sets for x in lo],
                               [x for _, hi in sets for x in hi], measure)
        col = 0
        for lo, hi in sets:
            part = np.ascontiguousarray(allw[:, col:col + len(lo)])
            part.setflags(write=False)
            cache[("v", lo, hi, measure)] = part
            col += len(lo)
        w = cache[key]
    return w


def _h_weights(dist, ranges_deg) -> np.ndarray:
    """Horizontal weights (n_h, k) for ranges of the horizontal angle (wrapped, radians).

    Cached on the instance (read-only array); the range sets of a type C
    summary are integrated in one call.
    """
    key = ("h", tuple((float(lo), float(hi)) for lo, hi in ranges_deg))
    cache = _grid_cache(dist)
    w = cache.get(key)
    if w is None:
        sets = _H_SETS_C if key[1] in _H_SETS_C else (key[1],)
        for ranges, part in zip(sets, _h_weights_uncached(dist, sets)):
            part.setflags(write=False)
            cache[("h", ranges)] = part
        w = cache[key]
    return w


def _h_weights_uncached(dist, range_sets) -> list[np.ndarray]:
    h = dist.h_deg
    if len(h) == 1 or h[-1] == h[0]:
        # a single plane stands for every horizontal angle
        out = []
        for ranges_deg in range_sets:
            w = np.array([[(hi - lo) for lo, hi in ranges_deg]]) * np.pi / 180.0
            out.append(np.repeat(w / len(h), len(h), axis=0))
        return out
    lo_h, hi_h = float(h[0]), float(h[-1])
    period = hi_h - lo_h
    los, his, owners = [], [], []
    for ranges_deg in range_sets:
        owner = []
        for k, (lo, hi) in enumerate(ranges_deg):
            for shift in (-period, 0.0, period):
                a, b = max(lo + shift, lo_h), min(hi + shift, hi_h)
                if b > a:
                    los.append(a)
                    his.append(b)
                    owner.append(k)
        owners.append(owner)
    parts = _linear_weights(h, los, his, "lin") if los else None
    out, col = [], 0
    for ranges_deg, owner in zip(range_sets, owners):
        w = np.zeros((len(h), len(ranges_deg)))
        if owner:
            np.add.at(w.T, np.asarray(owner), parts[:, col:col + len(owner)].T)
        col += len(owner)
        out.append(w)
    return out


def _v_measure(dist) -> str:
    return "sin" if dist.photometric_type == "C" else "cos"


def _full_range(dist) -> tuple[float, float]:
    return (0.0, 360.0) if dist.photometric_type == "C" else (-180.0, 180.0)


def _exact_total(dist) -> float:
    v_lo, v_hi = (0.0, 180.0) if dist.photometric_type == "C" else (-90.0, 90.0)
    wv = _v_weights(dist, (v_lo,), (v_hi,), _v_measure(dist))[:, 0]
    wh = _h_weights(dist, [_full_range(dist)])[:, 0]
    return float(wh @ dist.intensity_cd @ wv)


def _exact_down_up(dist) -> tuple[float, float]:
    """Flux below and above the horizontal (gamma < 90, > 90), exact for every type."""
    cd = dist.intensity_cd
    t = dist.photometric_type
    if t == "C":
        wv = _v_weights(dist, (0.0, 90.0), (90.0, 180.0), "sin")
        wh = _h_weights(dist, [(0.0, 360.0)])[:, 0]
        down, up = wh @ cd @ wv
    elif t == "A":
        # d_z = sin V: below the horizontal is V < 0
        wv = _v_weights(dist, (-90.0, 0.0), (0.0, 90.0), "cos")
        wh = _h_weights(dist, [(-180.0, 180.0)])[:, 0]
        down, up = wh @ cd @ wv
    else:
        # type B: d_z = -cos V cos H: below the horizontal is |H| < 90
        wv = _v_weights(dist, (-90.0,), (90.0,), "cos")[:, 0]
        wh = _h_weights(dist, [(-90.0, 90.0), (90.0, 270.0)])
        down, up = wh.T @ cd @ wv
    return float(down), float(up)


# ---------------------------------------------------------------------------
# flux in C sectors x gamma zones
# ---------------------------------------------------------------------------

def _sector_zone_flux(dist, c_ranges_deg, edges_deg) -> np.ndarray:
    """Flux (n_sectors, n_zones) in lm: C sectors (wrapped, degrees) x gamma zones.

    Exact for type C; a quadrature in the luminaire frame for types A/B,
    rescaled to the exact flux of each hemisphere.
    """
    edges = np.asarray(edges_deg, dtype=float)
    if dist.photometric_type == "C":
        wv = _v_weights(dist, tuple(edges[:-1].tolist()), tuple(edges[1:].tolist()), "sin")
        wh = _h_weights(dist, c_ranges_deg)
        out = wh.T @ dist.intensity_cd @ wv
    else:
        out = _sector_zone_flux_quadrature(dist, c_ranges_deg, edges)
    # round-off residue (1e-40 lm in a dark zone) would read as light: drop it
    scale = np.abs(out).sum()
    out[np.abs(out) < 1e-14 * scale] = 0.0
    return out


_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(10)
_C_STEP_DEG = 0.5


def _sector_zone_flux_quadrature(dist, c_ranges_deg, edges) -> np.ndarray:
    # gamma: 10 Gauss-Legendre nodes per 10 degrees of each zone
    g_nodes, g_w, g_zone = [], [], []
    for k in range(len(edges) - 1):
        a, b = np.radians(edges[k]), np.radians(edges[k + 1])
        m = max(1, int(np.ceil((edges[k + 1] - edges[k]) / 10.0 - 1e-9)))
        sub = np.linspace(a, b, m + 1)
        for s0, s1 in zip(sub[:-1], sub[1:]):
            x = 0.5 * (s1 - s0) * _GL_NODES + 0.5 * (s1 + s0)
            g_nodes.append(x)
            g_w.append(0.5 * (s1 - s0) * _GL_WEIGHTS * np.sin(x))
            g_zone.append(np.full(len(x), k))
    g = np.concatenate(g_nodes)
    gw = np.concatenate(g_w)
    gz = np.concatenate(g_zone)
    out = np.zeros((len(c_ranges_deg), len(edges) - 1))
    for s, (lo, hi) in enumerate(c_ranges_deg):
        n = max(1, int(np.ceil((hi - lo) / _C_STEP_DEG - 1e-9)))
        c = lo + (np.arange(n) + 0.5) * (hi - lo) / n
        cw = np.radians(hi - lo) / n
        vals = dist.intensity(c[:, None], np.degrees(g)[None, :])
        per_node = cw * vals.sum(axis=0) * gw
        out[s] = np.bincount(gz, weights=per_node, minlength=len(edges) - 1)
    # make the hemispheres add up to their exact flux
    down, up = _exact_down_up(dist)
    mid = 0.5 * (edges[:-1] + edges[1:])
    for mask, exact in ((mid < 90.0, down), (mid > 90.0, up)):
        # only zones fully on one side take part (all edges given here include 90)
        got = out[:, mask].sum()
        if got > 0 and abs(edges[0]) < 1e-12 and abs(edges[-1] - 180.0) < 1e-12:
            out[:, mask] *= exact / got
    return out


def _zone_table(dist):
    """Flux per gamma zone (all metric edges) in the forward and back half spaces."""
    return _sector_zone_flux(dist, [(-90.0, 90.0), (90.0, 270.0)], _ALL_EDGES_DEG)


_EDGE_INDEX = {round(e, 6): i for i, e in enumerate(_ALL_EDGES_DEG)}


def _cumulative(edges, flux, lo, hi) -> float:
    """Sum of zone fluxes between two edges of ``_ALL_EDGES_DEG``.

    ``flux`` is an array or (faster, when summing many ranges of one row) the
    list ``flux.tolist()``; the sum runs left to right over the zones either way.
    """
    if edges is _ALL_EDGES_DEG:
        i, j = _EDGE_INDEX[round(lo, 6)], _EDGE_INDEX[round(hi, 6)]
    else:
        e = np.asarray(edges)
        i = int(np.argmin(np.abs(e - lo)))
        j = int(np.argmin(np.abs(e - hi)))
    if isinstance(flux, list):
        return float(sum(flux[i:j]))
    return float(sum(flux[i:j].tolist()))


# ---------------------------------------------------------------------------
# total flux
# ---------------------------------------------------------------------------

def _flux_exact(dist) -> float:
    return _exact_total(dist)


def _zone_mean_intensity(dist, gamma_deg: np.ndarray) -> np.ndarray:
    """Spacing-weighted mean over the horizontal angle of I at given gammas (type C frame)."""
    if dist.photometric_type == "C":
        wh = _h_weights(dist, [(0.0, 360.0)])[:, 0]
        # each expanded plane with its span (the model's own weights)
        prof = _model_on_grid_planes(dist, gamma_deg)
        return (wh @ prof) / _TWO_PI
    c = np.arange(0.0, 360.0, 5.0)
    return dist.intensity(c[:, None], gamma_deg[None, :]).mean(axis=0)


def _model_on_grid_planes(dist, gamma_deg: np.ndarray) -> np.ndarray:
    """Type C: ``dist.intensity_native(dist.h_deg[:, None], gamma_deg[None, :])``, faster.

    On its own grid planes the bilinear model reduces to the linear
    interpolation in gamma of one grid row (the model's plane weights are
    exactly 0 and 1 there), so only the gamma interpolation is evaluated, with
    the same operations in the same order; the C index per plane (the model's
    own search, 360 folded onto 0) and the gamma weights are cached per grid.
    Gammas outside [0, 180] or at a pole fall back to the model itself.
    """
    g = np.asarray(gamma_deg, dtype=float)
    if g.ndim != 1 or not np.all((g > 0.0) & (g < 180.0)):
        h = dist.h_deg
        return dist.intensity_native(h[:, None], g[None, :])
    key = ("grid-planes", g.tobytes())
    cache = _grid_cache(dist)
    idx = cache.get(key)
    if idx is None:
        idx = cache[key] = _grid_plane_indices(dist.h_deg, dist.v_deg, g)
    rows, j, u = idx
    cd = dist.intensity_cd
    if rows is None:  # the general bilinear formula is needed (see below)
        return dist.intensity_native(dist.h_deg[:, None], g[None, :])
    a = cd[:, j][rows]
    b = cd[:, j + 1][rows]
    return (1 - u) * a + u * b


def _model_c_product(dist, c_deg: np.ndarray, gamma_deg: np.ndarray) -> np.ndarray:
    """Type C: ``dist.intensity_native(c[:, None], gamma[None, :])`` (k, l), bitwise.

    The model is bilinear on a product grid, so the C and gamma searches are
    separable: they are done once per (grid, angles) and cached; each call only
    gathers the four corners and evaluates ``distribution._bilinear``'s formula
    (same operations, same order), then the model's NaN / pole rules.
    """
    c = np.ascontiguousarray(c_deg, dtype=float)
    g = np.ascontiguousarray(gamma_deg, dtype=float)
    key = ("product", c.tobytes(), g.tobytes())
    cache = _grid_cache(dist)
    idx = cache.get(key)
    if idx is None:
        idx = cache[key] = _product_indices(dist.h_deg, dist.v_deg, c, g)
    i, t, i1, j, u, outside, at_lo, at_hi = idx
    grid = dist.intensity_cd
    j1 = j + 1
    out = ((1 - t) * ((1 - u) * grid[i, j] + u * grid[i, j1])
           + t * ((1 - u) * grid[i1, j] + u * grid[i1, j1]))
    if outside is not None:
        out = np.where(outside, np.nan, out)
    if at_lo is not None:
        lo, hi = dist._pole_values
        out = np.where(at_lo, lo, np.where(at_hi, hi, out))
    return out


def _product_indices(h_grid, v_grid, c, g):
    """The searches of ``distribution._bilinear`` for C (k,) x gamma (l,), broadcastable."""
    nh = len(h_grid)
    i, t = cell_search(h_grid, np.mod(c, 360.0))
    j, u = cell_search(v_grid, g)
    i1 = np.minimum(i + 1, nh - 1)
    shape = (len(c), len(g))
    outside = (g < 0.0) | (g > 180.0)
    at_lo, at_hi = g == 0.0, g == 180.0
    poles = at_lo.any() or at_hi.any()
    return (i[:, None], t[:, None], i1[:, None], j[None, :], u[None, :],
            np.broadcast_to(outside, shape) if outside.any() else None,
            np.broadcast_to(at_lo, shape) if poles else None,
            np.broadcast_to(at_hi, shape) if poles else None)


def _grid_plane_indices(h: np.ndarray, v: np.ndarray, g: np.ndarray):
    """(rows, j, u) so that ``(1-u) cd[rows][:, j] + u cd[rows][:, j+1]`` is the model.

    Mirrors ``distribution._bilinear`` at the grid planes: the plane index and
    weight from the same search, and ``rows`` None unless every weight is
    exactly 0 or 1 (then ``(1-t) A + t B`` is exactly A or B for finite data).
    """
    nh = len(h)
    if nh == 1:
        rows = np.zeros(nh, dtype=np.intp)
    else:
        i, t = cell_search(h, np.mod(h, 360.0))
        i1 = np.minimum(i + 1, nh - 1)
        if not np.all((t == 0.0) | (t == 1.0)):
            rows = None
        else:
            rows = np.where(t == 1.0, i1, i)
    j, u = cell_search(v, g)
    return rows, j, u


def _flux_zonal(dist) -> float:
    edges = np.radians(np.asarray(ZONE_EDGES_DEG))
    omega = _TWO_PI * (np.cos(edges[:-1]) - np.cos(edges[1:]))
    mid = np.asarray(ZONE_EDGES_DEG[:-1]) + 5.0
    return float(_zone_mean_intensity(dist, mid) @ omega)


#: Methods of :func:`luminous_flux`.
FLUX_METHODS = {
    "exact": _flux_exact,
    "zonal": _flux_zonal,
}


def _angles(x, what: str) -> np.ndarray:
    """A 1-d array of finite angles, or an InputError naming the argument."""
    try:
        a = np.atleast_1d(np.asarray(x, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{what} must be numbers in degrees, found {x!r}") from None
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        raise InputError(f"{what} must be a list of finite angles in degrees, found {x!r}")
    return a


def _check_dist(dist):
    if not hasattr(dist, "intensity_cd") or not hasattr(dist, "photometric_type"):
        raise InputError(f"expected a luxkit Distribution, found {type(dist).__name__}")


def luminous_flux(dist, *, method: str = "exact") -> float:
    """Total luminous flux in lumens.

    Parameters
    ----------
    dist : Distribution
    method : {"exact", "zonal"}
        ``"exact"`` (default): the exact integral of the interpolation model over
        the sphere (standards.md 4.1). ``"zonal"``: the IES 10-degree zonal-lumen
        method, sum over zones of the horizontally averaged intensity at the zone
        midpoint times the zone solid angle ``2 pi (cos g1 - cos g2)``.

    Returns
    -------
    float
        Flux in lm, with every factor of the distribution applied.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> iso = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[1.0, 1.0, 1.0]])
    >>> round(luminous_flux(iso) / np.pi, 12)
    4.0
    """
    _check_dist(dist)
    try:
        fn = FLUX_METHODS[method]
    except (KeyError, TypeError):
        raise InputError(f"method must be one of {', '.join(map(repr, FLUX_METHODS))}; "
                         f"found {method!r}") from None
    return fn(dist)


def zonal_lumens(dist) -> dict[str, float]:
    """Flux in lumens per 10-degree gamma zone and over the usual cumulative ranges.

    Gamma is measured from nadir in the luminaire frame, whatever the file's
    photometric type. Exact for type C (see the module docstring for A/B).

    Returns
    -------
    dict
        ``"0-10"``, ``"10-20"``, ... ``"170-180"``, then ``"0-30"``, ``"0-40"``,
        ``"0-60"``, ``"0-90"``, ``"90-120"``, ``"90-130"``, ``"90-150"``,
        ``"90-180"``, ``"0-180"``; values in lm.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> iso = Distribution.from_arrays([0.0], [0.0, 180.0], [[1.0, 1.0]])
    >>> round(zonal_lumens(iso)["0-90"] / np.pi, 12)
    2.0
    """
    _check_dist(dist)
    return _zonal_from_table(_zone_table(dist))


# (label, first zone, end zone) of every zonal_lumens entry, in _ALL_EDGES_DEG indices
_ZONAL_KEYS = tuple(
    (f"{lo:g}-{hi:g}", _EDGE_INDEX[round(float(lo), 6)], _EDGE_INDEX[round(float(hi), 6)])
    for lo, hi in (list(zip(ZONE_EDGES_DEG[:-1], ZONE_EDGES_DEG[1:])) + list(ZONE_RANGES_DEG)))


def _zonal_from_table(table) -> dict[str, float]:
    per = table.sum(axis=0).tolist()
    return {label: float(sum(per[i:j])) for label, i, j in _ZONAL_KEYS}


# ---------------------------------------------------------------------------
# output ratios
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class OutputRatios:
    """Light output ratios (fractions, not percent) and the fluxes behind them.

    Attributes
    ----------
    lor, dlor, ulor : float or None
        Luminaire flux, downward flux (gamma < 90) and upward flux over the
        lamp flux under the same operating factors (rated lamp flux x ballast
        factor [x ballast-lamp factor]), so they do not change with
        ``with_ballast``; None for absolute photometry.
    dff : float or None
        Downward flux fraction, downward flux / luminaire flux (None if no flux).
    flux_lm, down_lm, up_lm : float
        Luminaire, downward and upward flux in lm.
    lamp_flux_lm : float or None
        The rated lamp flux (None for absolute photometry).
    """

    lor: float | None
    dlor: float | None
    ulor: float | None
    dff: float | None
    flux_lm: float
    down_lm: float
    up_lm: float
    lamp_flux_lm: float | None


def output_ratios(dist) -> OutputRatios:
    """LOR, DLOR, ULOR and DFF (standards.md 4.2), exact for every photometric type.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution, LampSet, Metadata
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 1000 * np.pi)])
    >>> d = Distribution.from_arrays([0.0], g, [500 * np.cos(np.radians(g))], meta=meta)
    >>> r = output_ratios(d)
    >>> round(r.lor, 4), round(r.dff, 4), r.ulor
    (0.5, 1.0, 0.0)
    """
    _check_dist(dist)
    down, up = _exact_down_up(dist)
    return _ratios(dist, down, up)


def operating_lamp_flux_lm(dist) -> float | None:
    """The lamps' flux in lm under the operating factors (rated flux x BF [x BLPF]), or None.

    The ballast factor (and the 1986/1991 ballast-lamp factor) scale the lamps'
    output and with it the luminaire's: output ratios and cd per 1000 lamp lumens
    compare the two under the same operating conditions, so they do not depend on
    whether ``dist.with_ballast`` applies the factors.
    """
    lamp = dist.lamp_flux_lm
    if lamp is None or not lamp > 0:
        return None
    return float(lamp) * float(dist.operating_factor)


def _ratios(dist, down: float, up: float) -> OutputRatios:
    total = down + up
    lamp = operating_lamp_flux_lm(dist)
    dff = down / total if total > 0 else None
    if lamp is None or not lamp > 0:
        return OutputRatios(None, None, None, dff, total, down, up, None)
    with np.errstate(over="ignore", invalid="ignore"):
        lor = total / lamp
    if not (np.isfinite(lamp) and np.isfinite(lor)):
        raise InputError(f"expected a lamp flux that gives a finite light output ratio, found "
                         f"{total:g} lm over {lamp:g} lm (rated lamp flux x ballast factor)")
    return OutputRatios(lor, down / lamp, up / lamp, dff, total, down, up,
                        float(dist.lamp_flux_lm))


# ---------------------------------------------------------------------------
# beam and field angles
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class BeamAngles:
    """Beam and field angles (full angles, degrees) per plane through the beam axis.

    Attributes
    ----------
    planes : tuple of str
        Plane names, e.g. ``"C0-C180"`` (type C and B) or ``"H=0"``/``"V=0"``
        (type A, whose axis is +x).
    beam_deg, field_deg : (n,) float
        Full angles between the crossings of 50 % and 10 % of the reference
        intensity (NaN where the plane has no light).
    definition : str
        ``"IES"`` (reference = maximum in the plane; the search starts at that
        maximum) or ``"CIE"`` (reference = centre-beam intensity on the axis).
    """

    planes: tuple[str, ...]
    beam_deg: np.ndarray
    field_deg: np.ndarray
    definition: str

    def as_dict(self) -> dict[str, dict[str, float | None]]:
        """``{plane: {"beam_deg": ..., "field_deg": ...}}`` with None for NaN."""
        return {p: {"beam_deg": x, "field_deg": y}
                for p, x, y in zip(self.planes, _floats_or_none(self.beam_deg),
                                   _floats_or_none(self.field_deg))}


def _floats_or_none(x) -> list:
    """``x`` as a list of Python floats, None where not finite."""
    a = np.asarray(x, dtype=float)
    out = a.tolist()
    if not np.isfinite(a).all():
        out = [v if v - v == 0.0 else None for v in out]
    return out


#: Definitions of :func:`beam_angles`: reference intensity ("max" or "centre").
BEAM_DEFINITIONS = {"IES": "max", "CIE": "centre"}


def _plane_profiles(dist, planes_deg=None):
    """(names, theta (m,), profiles (n, m), centre index, centre intensity).

    Type C: each plane C is the profile of C+180 (gamma reversed, as -gamma)
    followed by that of C; the plane set, the C interpolation indices and the
    theta axis are cached per grid, the candela are gathered on every call.
    """
    t = dist.photometric_type
    if t == "C":
        planes = None if planes_deg is None else np.mod(_angles(planes_deg, "planes_deg"),
                                                         180.0)
        key = ("planes", None if planes is None else planes.tobytes())
        cache = _grid_cache(dist)
        setup = cache.get(key)
        if setup is None:
            setup = cache[key] = _plane_setup(dist, planes)
        names, theta, right, left = setup
        cd = dist.intensity_cd
        nv = len(dist.v_deg)
        prof = np.empty((len(names), 2 * nv))
        prof[:, nv:] = _rows_from(cd, right)
        prof[:, :nv] = _rows_from(cd, left)[:, ::-1]
        # the model's single value on the axis (intensity(0, 0): the pole value)
        centre = float(dist._pole_values[0])
        return names, theta, prof, nv, centre
    # types A and B: the two principal planes through the axis (B: -z, A: +x)
    nodes = np.concatenate([dist.v_deg, dist.h_deg, 180.0 - dist.v_deg, -180.0 - dist.v_deg])
    # a node on each side of every native angle keeps the model's steps (where the
    # data stop) sharp; between them the profile is sampled every 0.25 deg
    grid = np.concatenate([nodes - 1e-7, nodes + 1e-7, np.arange(-180.0, 180.25, 0.25)])
    theta = np.unique(np.round(grid[(grid >= -180.0) & (grid <= 180.0)], 9))
    r = np.radians(theta)
    s, c, z = np.sin(r), np.cos(r), np.zeros_like(r)
    if t == "B":
        dirs = np.stack([np.stack([s, z, -c], -1), np.stack([z, s, -c], -1)])
        names = ("C0-C180", "C90-C270")
    else:
        dirs = np.stack([np.stack([c, z, s], -1), np.stack([c, s, z], -1)])
        names = ("H=0", "V=0")
    prof = dist.intensity_at(dirs)
    centre = float(dist.intensity_native(0.0, 0.0))
    start = int(np.searchsorted(theta, 0.0))
    return names, theta, prof, start, centre


def _plane_setup(dist, planes):
    """Type C plane set (default or given, folded into [0, 180)) and its indices."""
    if planes is None:
        planes = np.unique(np.round(np.mod(dist.h_stored_deg, 180.0), 9))
        if dist.symmetry == "rotational":
            planes = np.array([0.0])
        else:
            planes = np.unique(np.concatenate([planes, [0.0, 90.0]]))
    v = dist.v_deg
    h = dist.h_deg
    theta = np.concatenate([-v[::-1], v])
    theta.setflags(write=False)
    names = _plane_names(tuple(planes.tolist()))
    return names, theta, _rows_index(h, planes), _rows_index(h, planes + 180.0)


@lru_cache(maxsize=32)
def _plane_names(planes: tuple) -> tuple[str, ...]:
    return tuple(f"C{p:g}-C{p + 180:g}" for p in planes)


def _rows_index(h, c):
    """``(i, t)`` of :func:`_rows_at` for planes C (k,): None for a single plane, t None
    when every plane is a grid plane."""
    c = np.mod(np.asarray(c, dtype=float), 360.0)
    if len(h) < 2:
        return len(c), None
    i = np.clip(np.searchsorted(h, c, side="right") - 1, 0, len(h) - 2)
    dh = h[i + 1] - h[i]
    t = np.clip((c - h[i]) / np.where(dh > 0, dh, 1.0), 0.0, 1.0)
    if not t.any():  # every plane is a grid plane
        if len(i) > 1 and np.all(np.diff(i) == 1):  # consecutive rows: a view
            return slice(int(i[0]), int(i[-1]) + 1), None
        return i, None
    return i, t[:, None]


def _rows_from(cd, index):
    """The rows of :func:`_rows_at` from a cached :func:`_rows_index`."""
    i, t = index
    if isinstance(i, int):  # a single expanded plane: every C
        return np.repeat(cd[:1], i, axis=0)
    if t is None:
        return cd[i]
    return (1.0 - t) * cd[i] + t * cd[i + 1]


def _rows_at(dist, h, cd, c, v):
    """Type C model along planes C (k,) at the gamma nodes: (k, n_v), interpolated in C.

    Off the poles this is the model exactly; at gamma 0/180 it is each plane's
    own limit (the model's single pole value is the span-weighted mean).
    """
    return _rows_from(cd, _rows_index(h, c))


def beam_angles(dist, *, definition: str = "IES", planes_deg=None) -> BeamAngles:
    """Beam (50 %) and field (10 %) angles per plane, as full angles in degrees.

    Parameters
    ----------
    dist : Distribution
    definition : {"IES", "CIE"}
        IES: 50 %/10 % of the **maximum** intensity in the plane, searched
        outwards from that maximum (a batwing whose centre stays above 50 %
        gets the full width; a mostly-upward luminaire gets the width of its
        upward beam, the maximum being there). CIE (S 017, ILV 17-27-077): 50 %/10 % of the
        **centre-beam** intensity (on the photometric axis), searched outwards
        from the axis.
    planes_deg : array_like, optional
        Type C only: the C angles of the planes (each plane is C .. C+180).
        Default: every stored plane folded into [0, 180) (plus 0 and 90 for
        symmetric files). Types B and A always give the two principal planes
        through their axis (type B: C0-C180 and C90-C270; type A: the vertical
        plane ``"H=0"`` and the horizontal plane ``"V=0"`` through +x).

    Returns
    -------
    BeamAngles
        The crossing angle is the model's (linear between samples).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> d = Distribution.from_arrays([0.0], g, [np.cos(np.radians(g))])
    >>> round(float(beam_angles(d).beam_deg[0]), 3)
    120.0
    """
    _check_dist(dist)
    try:
        BEAM_DEFINITIONS[definition]
    except (KeyError, TypeError):
        raise InputError(f"definition must be one of {', '.join(map(repr, BEAM_DEFINITIONS))}; "
                         f"found {definition!r}") from None
    if planes_deg is not None and dist.photometric_type != "C":
        raise InputError("planes_deg applies to type C distributions only")
    profiles = _plane_profiles(dist, planes_deg)
    return _beam_from_profiles(profiles, (definition,))[0]


def _beam_from_profiles(profiles, definitions) -> list[BeamAngles]:
    """Beam angles for several definitions from one set of plane profiles.

    One compiled pass (:func:`_beam_widths`) per call: for every definition
    and plane it finds the reference and the start of the search, walks
    outwards to the first samples below 50 % and 10 % and interpolates the
    crossings linearly between the samples. Where a side has no sample below
    the threshold, its end of the angle range stands in; NaN never counts as
    below.
    """
    names, theta, prof, centre_idx, centre = profiles
    modes = np.array([0 if BEAM_DEFINITIONS[d] == "max" else 1 for d in definitions],
                     dtype=np.intp)
    prof = np.ascontiguousarray(prof, dtype=np.float64)
    full = np.empty((len(definitions), 2, prof.shape[0]))
    # IES: the search starts at each plane's first maximum (a NaN counts as one)
    first_max = (prof.argmax(axis=1) if modes.min() == 0
                 else np.zeros(prof.shape[0], dtype=np.intp))
    _beam_kernel()(prof, np.ascontiguousarray(theta, dtype=np.float64), modes,
                   first_max.astype(np.intp, copy=False), int(centre_idx), float(centre),
                   full)
    return [BeamAngles(tuple(names), full[i, 0], full[i, 1], d)
            for i, d in enumerate(definitions)]


def _beam_widths(prof, theta, modes, first_max, centre_idx, centre, out):  # pragma: no cover (numba)
    n, m = prof.shape
    for d in range(len(modes)):
        for i in range(n):
            if modes[d] == 0:
                s = first_max[i]
                ref = prof[i, s]
            else:
                s = centre_idx
                ref = centre
            up0 = s + 1  # where the walks start
            dn0 = s - 1
            for f in range(2):
                frac = 0.5 if f == 0 else 0.1
                thr = frac * ref
                # towards +theta: the first sample below, then the crossing
                has = False
                k = m - 1
                for kk in range(up0, m):
                    if prof[i, kk] < thr:
                        k = kk
                        has = True
                        break
                # every sample before it is >= the 50 % threshold >= the 10 % one
                # (ref >= 0): the 10 % walk goes on from there
                if ref >= 0.0:
                    up0 = k if has else m
                k0 = k - 1 if k >= 1 else 0
                p0 = prof[i, k0]
                p1 = prof[i, k]
                den = p0 - p1
                t = (p0 - thr) / den if den > 0 else 0.0
                if not np.isnan(t):  # np.clip(t, 0, 1): NaN stays, -0.0 becomes 0.0
                    t = min(t, 1.0) if t > 0.0 else 0.0
                hi = theta[k0] + t * (theta[k] - theta[k0]) if has else theta[m - 1]
                # towards -theta
                has = False
                k = 0
                for kk in range(dn0, -1, -1):
                    if prof[i, kk] < thr:
                        k = kk
                        has = True
                        break
                if ref >= 0.0:
                    dn0 = k if has else -1
                k1 = k + 1 if k + 1 < m else m - 1
                p1 = prof[i, k1]
                p0 = prof[i, k]
                den = p1 - p0
                t = (p1 - thr) / den if den > 0 else 0.0
                if not np.isnan(t):
                    t = min(t, 1.0) if t > 0.0 else 0.0
                lo = theta[k1] - t * (theta[k1] - theta[k]) if has else theta[0]
                out[d, f, i] = hi - lo if thr > 0 else np.nan


@lru_cache(maxsize=1)
def _beam_kernel():
    """:func:`_beam_widths` compiled by numba (once; cached on disk)."""
    return _jit.njit(_beam_widths)


# ---------------------------------------------------------------------------
# efficacy and scaling
# ---------------------------------------------------------------------------

def input_watts(dist) -> float | None:
    """Input power of the luminaire in W as its file declares it, None if unknown.

    IES: line 11's input watts (``meta.input_watts``); EULUMDAT: the first lamp
    set's wattage including ballast (line 26f, ``meta.lamps[0].watts``). A
    distribution built by hand without input watts falls back to its first lamp
    set. A missing, zero, negative or non-finite value is unknown.

    >>> from luxkit.distribution import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[1.0, 1.0, 1.0]])
    >>> d.meta.input_watts = 19.0
    >>> input_watts(d)
    19.0
    """
    meta = dist.meta
    w = None if meta.format == "ldt" else meta.input_watts
    if w is None and meta.lamps:
        w = meta.lamps[0].watts
    if w is None:
        return None
    w = float(w)
    return w if (w > 0 and np.isfinite(w)) else None


def efficacy_lm_per_w(dist, *, flux_lm: float | None = None) -> float | None:
    """Luminaire efficacy in lm/W: integrated flux over input watts (standards.md 4.11).

    The watts are the IES line-11 input watts, or EULUMDAT lamp set 1's
    wattage including ballast. None when the file gives no power.

    The flux is the luminaire's as operated: for relative photometry the
    integral equals rated lamp lumens x LOR x ballast factor (standards.md 4.11
    with the ballast factor that the line-11 watts go with);
    ``efficacy_lm_per_w(dist.with_ballast(False))`` leaves the ballast factor
    out. EULUMDAT uses the integrated flux, not the declared LORL.

    Examples
    --------
    >>> from luxkit.distribution import Distribution, Metadata
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]],
    ...                              meta=Metadata("ies", "LM-63-2002", input_watts=4.0))
    >>> round(efficacy_lm_per_w(d), 4)   # 40 pi lm / 4 W
    31.4159
    """
    _check_dist(dist)
    w = input_watts(dist)
    if w is None:
        return None
    f = luminous_flux(dist) if flux_lm is None else float(flux_lm)
    return f / w


def _positive(x, what: str) -> float:
    try:
        f = float(x)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number, found {x!r}") from None
    if not np.isfinite(f) or f <= 0:
        raise InputError(f"{what} must be a finite number > 0, found {x!r}")
    return f


def rescale(dist, *, luminaire_flux_lm: float | None = None,
            lamp_flux_lm: float | None = None, keep_lor: bool = True):
    """The distribution scaled to a given luminaire flux or lamp flux (a lumen override).

    Parameters
    ----------
    dist : Distribution
    luminaire_flux_lm : float, optional
        Scale every intensity so the integrated (operating) flux equals this
        (any photometry). For relative photometry the rated lamp flux scales
        with it, so LOR is unchanged (the same optics with brighter or dimmer
        lamps), unless ``keep_lor=False``.
    lamp_flux_lm : float, optional
        Relative photometry only: use lamps of this total rated flux instead.
        Intensities scale by ``lamp_flux_lm / dist.lamp_flux_lm`` and the rated
        flux of lamp set 1 becomes ``lamp_flux_lm``, so LOR is unchanged.
    keep_lor : bool
        With ``luminaire_flux_lm`` on relative photometry: False keeps the rated
        lamp flux, so LOR becomes the new flux over it (a correction of the
        luminaire's output with the same lamps).

    Returns
    -------
    Distribution
        A new distribution; the factor goes into ``scale`` (multiplying any
        earlier scale), the file's own factors are unchanged.

    Examples
    --------
    >>> from luxkit.distribution import Distribution
    >>> iso = Distribution.from_arrays([0.0], [0.0, 180.0], [[1.0, 1.0]])
    >>> round(luminous_flux(rescale(iso, luminaire_flux_lm=1000.0)), 9)
    1000.0
    """
    _check_dist(dist)
    if (luminaire_flux_lm is None) == (lamp_flux_lm is None):
        raise InputError("give exactly one of luminaire_flux_lm and lamp_flux_lm")
    if luminaire_flux_lm is not None:
        target = _positive(luminaire_flux_lm, "luminaire_flux_lm")
        now = luminous_flux(dist)
        if not now > 0:
            raise InputError("cannot rescale a distribution that emits no light")
        ratio = target / now
        if keep_lor and not dist.is_absolute:
            return _scaled_with_lamps(dist, ratio)
        return dist.with_scale(dist.scale * ratio)
    target = _positive(lamp_flux_lm, "lamp_flux_lm")
    rated = dist.lamp_flux_lm
    if rated is None or not rated > 0:
        raise InputError("lamp_flux_lm needs relative photometry (a rated lamp flux); this "
                         "distribution is absolute: use luminaire_flux_lm")
    return _scaled_with_lamps(dist, target / rated)


def _scaled_with_lamps(dist, ratio: float):
    """Candela and the rated flux of lamp set 1 both times ``ratio`` (LOR unchanged)."""
    dist.with_scale(dist.scale * ratio)  # validates the factor
    rated = dist.lamp_flux_lm
    if rated is None or not rated > 0 or not ratio > 0:
        return dist.with_scale(dist.scale * ratio)
    meta = replace(dist.meta)
    lamps = list(meta.lamps)
    lamps[0] = replace(lamps[0], flux_lm=rated * ratio)
    meta.lamps = lamps
    if meta.lumens_per_lamp is not None and meta.lumens_per_lamp > 0:
        meta.lumens_per_lamp = meta.lumens_per_lamp * ratio
    return dist._derived(scale=dist.scale * ratio, meta=meta)


def tilted(dist, tilt_deg: float):
    """The distribution with the LM-63 TILT factor at an installed tilt applied.

    The factor (``dist.meta.tilt.factor(tilt_deg)``, linear in the tilt table)
    multiplies ``scale``. It is the lamps' output at that burning position, so
    for relative photometry the rated lamp flux takes the same factor and LOR
    is unchanged. A distribution without tilt data is returned unchanged.
    Apply it once: the tilt angle is the luminaire's installed tilt as LM-63's
    lamp-to-luminaire geometry (``dist.meta.tilt.geometry``) defines it
    (standards.md 1.3); luxkit does not derive it from an aiming rotation.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution, Metadata, Tilt
    >>> meta = Metadata("ies", "LM-63-2002", tilt=Tilt(1, np.array([0.0, 90.0]),
    ...                                                np.array([1.0, 0.8])))
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[100.0, 100.0]], meta=meta)
    >>> round(float(tilted(d, 45.0).intensity(0.0, 30.0)), 9)
    90.0
    """
    _check_dist(dist)
    try:
        t = float(tilt_deg)
    except (TypeError, ValueError):
        raise InputError(f"tilt_deg must be a number, found {tilt_deg!r}") from None
    if not np.isfinite(t):
        raise InputError(f"tilt_deg must be finite, found {tilt_deg!r}")
    tilt = dist.meta.tilt
    if tilt is None:
        return dist
    return _scaled_with_lamps(dist, float(tilt.factor(t)))


# ---------------------------------------------------------------------------
# one summary for `luxkit info --json`
# ---------------------------------------------------------------------------

def _json_float(x) -> float | None:
    if x is None:
        return None
    x = float(x)
    return x if np.isfinite(x) else None


def summary(dist) -> dict:
    """Every photometric quantity of a distribution as JSON-able values.

    Keys: ``total_flux_lm`` (exact integral), ``lamp_flux_lm``, ``lor``,
    ``dlor``, ``ulor`` (fractions; None for absolute photometry), ``dff``,
    ``beam_angle_deg``, ``field_angle_deg`` (IES definition, C0-C180 plane, or
    the vertical plane through the axis for type A), ``beam_angles`` (IES,
    every plane), ``beam_angles_cie`` (CIE centre-beam definition, every
    plane), ``cie_flux_code`` (string "N1 N2 N3 N4 N5"), ``bug_rating`` (such as
    "B1 U0 G1"), ``bug_zone_lumens``, ``zonal_lumens``, ``efficacy_lm_per_w``,
    ``cutoff_class``, ``spacing_criterion`` (per plane), ``max_intensity_cd``,
    ``luminance_cd_m2`` (C0/C90/C180/C270 x gamma 45..85; None without a
    luminous area).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> s = summary(Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g))]))
    >>> round(s["total_flux_lm"] / np.pi, 1), s["bug_rating"], s["lor"]
    (1000.0, 'B1 U0 G1', None)
    """
    from . import classification as cls

    _check_dist(dist)
    table = _zone_table(dist)
    down, up = _exact_down_up(dist)
    ratios = _ratios(dist, down, up)
    ies, cie = _beam_from_profiles(_plane_profiles(dist), ("IES", "CIE"))
    main = 0
    bug = cls._bug_from_table(dist, table, quadrilateral=None)
    code = cls._flux_code_from_table(table, ratios)
    try:
        luminance = cls.luminance_table(dist).as_dict()
    except InputError:
        luminance = None
    try:
        sc = cls.spacing_criterion(dist)
        sc_dict = {"0-180": _json_float(sc.c0_c180), "90-270": _json_float(sc.c90_c270),
                   "diagonal": _json_float(sc.diagonal)}
    except InputError:
        sc_dict = None
    return {
        "total_flux_lm": ratios.flux_lm,
        "lamp_flux_lm": ratios.lamp_flux_lm,
        "lor": ratios.lor,
        "dlor": ratios.dlor,
        "ulor": ratios.ulor,
        "dff": ratios.dff,
        "max_intensity_cd": float(dist.intensity_cd.max()) if dist.intensity_cd.size else 0.0,
        "beam_angle_deg": _json_float(ies.beam_deg[main]),
        "field_angle_deg": _json_float(ies.field_deg[main]),
        "beam_plane": ies.planes[main],
        "beam_angles": ies.as_dict(),
        "beam_angles_cie": cie.as_dict(),
        "cie_flux_code": str(code),
        "bug_rating": str(bug),
        "bug_zone_lumens": dict(bug.zone_lumens),
        "zonal_lumens": _zonal_from_table(table),
        "efficacy_lm_per_w": (None if input_watts(dist) is None
                              else ratios.flux_lm / input_watts(dist)),
        "cutoff_class": cls.cutoff_class(dist, flux_lm=ratios.flux_lm),
        "spacing_criterion": sc_dict,
        "luminance_cd_m2": luminance,
    }
