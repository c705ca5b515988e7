"""Luminous flux, zonal lumens, light output ratios, input watts and efficacy.

Total flux (CIE 121:1996; the IES zonal-lumen method of the IES Lighting Handbook)
    ``method="exact"`` integrates the interpolation model of
    :class:`~luxkit.distribution.Distribution` exactly (see
    :mod:`luxkit.photometry._engine`): right for non-equidistant angles,
    partial ranges and every symmetry. ``method="zonal"`` is the IES 10-degree
    zonal-lumen method (zone midpoint intensity times zone solid angle).

Output ratios (CIE 121:1996; CIE S 017 ILV 17-29-053 for DLOR; IES LM-63-2002 for the lamp data)
    Relative photometry (a rated lamp flux ``dist.lamp_flux_lm``) gives LOR =
    flux / (lamp flux x ``operating_factor``): the ballast factor scales the
    lamps and the luminaire alike, so LOR (and cd per 1000 lamp lumens) is the
    same with or without it. Absolute photometry (``dist.is_absolute``) has no
    LOR (None).

Efficacy (IES LM-79-19; EN 13032-4)
    The integrated (operating) flux over the input watts (:func:`input_watts`:
    IES LM-63-2002 line 11, EULUMDAT field 26f), the luminaire's as operated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..distribution import Distribution, require_distribution
from ..errors import InputError
from ._engine import (EDGE_INDEX, TWO_PI, ZONE_EDGES_DEG, ZONE_RANGES_DEG, exact_down_up,
                      exact_total, h_weights, zone_table)

__all__ = [
    "FLUX_METHODS",
    "luminous_flux",
    "zonal_lumens",
    "OutputRatios",
    "output_ratios",
    "operating_lamp_flux_lm",
    "input_watts",
    "efficacy_lm_per_w",
    "ratios_from_flux",
    "zonal_from_table",
]


def _flux_exact(dist: Distribution) -> float:
    return exact_total(dist)


def _zone_mean_intensity(dist: Distribution, gamma_deg: np.ndarray) -> np.ndarray:
    """Spacing-weighted mean over the horizontal angle of I at given gammas (type C frame)."""
    if dist.photometric_type == "C":
        wh = h_weights(dist, [(0.0, 360.0)])[:, 0]
        # each expanded plane with its span (the model's own weights)
        prof = dist.intensity_grid(dist.h_deg, gamma_deg)
        return (wh @ prof) / TWO_PI
    c = np.arange(0.0, 360.0, 5.0)
    return dist.intensity(c[:, None], gamma_deg[None, :]).mean(axis=0)


_ZONE_EDGES_RAD = np.radians(np.asarray(ZONE_EDGES_DEG))
#: Solid angle (sr) and midpoint (degrees) of each 10-degree zone; read-only, so the
#: model's evaluation finds its interpolation indices for them by identity.
_ZONE_OMEGA_SR = TWO_PI * (np.cos(_ZONE_EDGES_RAD[:-1]) - np.cos(_ZONE_EDGES_RAD[1:]))
_ZONE_MID_DEG = np.asarray(ZONE_EDGES_DEG[:-1]) + 5.0
_ZONE_MID_DEG.setflags(write=False)


def _flux_zonal(dist: Distribution) -> float:
    return float(_zone_mean_intensity(dist, _ZONE_MID_DEG) @ _ZONE_OMEGA_SR)


#: Methods of :func:`luminous_flux`.
FLUX_METHODS = {
    "exact": _flux_exact,
    "zonal": _flux_zonal,
}



def luminous_flux(dist: Distribution, *, method: str = "exact") -> float:
    """Total luminous flux in lumens.

    Parameters
    ----------
    dist : Distribution
    method : {"exact", "zonal"}
        ``"exact"`` (default): the exact integral of the interpolation model over
        the sphere (CIE 121:1996). ``"zonal"``: the IES 10-degree zonal-lumen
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
    require_distribution(dist)
    try:
        fn = FLUX_METHODS[method]
    except (KeyError, TypeError):
        raise InputError(f"method must be one of {', '.join(map(repr, FLUX_METHODS))}; "
                         f"found {method!r}") from None
    return fn(dist)


def zonal_lumens(dist: Distribution) -> dict[str, float]:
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
    require_distribution(dist)
    return zonal_from_table(zone_table(dist))


# (label, first zone, end zone) of every zonal_lumens entry, in ALL_EDGES_DEG indices
_ZONAL_KEYS = tuple(
    (f"{lo:g}-{hi:g}", EDGE_INDEX[round(float(lo), 6)], EDGE_INDEX[round(float(hi), 6)])
    for lo, hi in (list(zip(ZONE_EDGES_DEG[:-1], ZONE_EDGES_DEG[1:])) + list(ZONE_RANGES_DEG)))


def zonal_from_table(table) -> dict[str, float]:
    """The zonal lumens by zone label (lm) from a zone table's per-zone flux (rows: C, columns: gamma zones)."""
    per = table.sum(axis=0).tolist()
    return {label: float(sum(per[i:j])) for label, i, j in _ZONAL_KEYS}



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


def output_ratios(dist: Distribution) -> OutputRatios:
    """LOR, DLOR, ULOR and DFF (CIE 121:1996; DLOR after CIE S 017 ILV 17-29-053), exact for every photometric type.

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
    require_distribution(dist)
    down, up = exact_down_up(dist)
    return ratios_from_flux(dist, down, up)


def operating_lamp_flux_lm(dist: Distribution) -> float | None:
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


def ratios_from_flux(dist: Distribution, down: float, up: float) -> OutputRatios:
    """The output ratios from the downward and upward flux (lm) of ``dist``."""
    total = down + up
    lamp = operating_lamp_flux_lm(dist)
    rated = dist.lamp_flux_lm
    dff = down / total if total > 0 else None
    if lamp is None or not lamp > 0 or rated is None:
        return OutputRatios(None, None, None, dff, total, down, up, None)
    with np.errstate(over="ignore", invalid="ignore"):
        lor = total / lamp
    if not (np.isfinite(lamp) and np.isfinite(lor)):
        raise InputError(f"expected a lamp flux that gives a finite light output ratio, found "
                         f"{total:g} lm over {lamp:g} lm (rated lamp flux x ballast factor)")
    return OutputRatios(lor, down / lamp, up / lamp, dff, total, down, up,
                        float(rated))



def input_watts(dist: Distribution) -> float | None:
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


def efficacy_lm_per_w(dist: Distribution, *, flux_lm: float | None = None) -> float | None:
    """Luminaire efficacy in lm/W: integrated flux over input watts (IES LM-79-19).

    The watts are the IES line-11 input watts, or EULUMDAT lamp set 1's
    wattage including ballast. None when the file gives no power.

    The flux is the luminaire's as operated: for relative photometry the
    integral equals rated lamp lumens x LOR x ballast factor (the ballast factor
    that the IES LM-63 line-11 watts go with);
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
    require_distribution(dist)
    w = input_watts(dist)
    if w is None:
        return None
    f = luminous_flux(dist) if flux_lm is None else float(flux_lm)
    return f / w

