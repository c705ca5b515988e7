"""What every matplotlib picture of :mod:`luxkit.viz` shares: intensity units, titles,
figure sizes, tick values and labels."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..distribution import Distribution
from ..errors import InputError
from ..photometry import luminous_flux, operating_lamp_flux_lm


#: Units the intensity pictures can be labelled in.
INTENSITY_UNITS = ("cd", "cd/klm")


DEFAULT_DPI = 150


def intensity_unit_factor(dist: Distribution, unit: str = "cd") -> float:
    """The factor that turns candela into ``unit`` (``"cd"`` or ``"cd/klm"``).

    For relative photometry cd/klm is cd x 1000 / lamp flux (both under the
    same operating factors, so a ballast factor does not change it); for absolute
    photometry (no lamp flux) it is cd x 1000 / luminaire flux.

    Parameters
    ----------
    dist : luxkit.Distribution
    unit : {"cd", "cd/klm"}

    Returns
    -------
    float
        Multiply candela by this to get ``unit``.

    Examples
    --------
    >>> from luxkit import Distribution, LampSet, Metadata
    >>> m = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 2000.0)])
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]], meta=m)
    >>> intensity_unit_factor(d, "cd/klm")
    0.5
    """
    if unit == "cd":
        return 1.0
    if unit == "cd/klm":
        # the lamps under the same operating factors as the candela (ballast factor)
        flux = operating_lamp_flux_lm(dist)
        if flux is None or not flux > 0:
            flux = luminous_flux(dist)
        if not (np.isfinite(flux) and flux > 0):
            raise InputError("cannot express intensity in cd/klm: the distribution emits no "
                             "flux")
        return 1000.0 / float(flux)
    raise InputError(f"unit must be one of {', '.join(INTENSITY_UNITS)}; found {unit!r}")


def default_title(dist: Distribution, what: str) -> str:
    meta = getattr(dist, "meta", None)
    name = ""
    if meta is not None:
        name = meta.luminaire or ""
        if not name and meta.source and meta.source != "<string>":
            name = Path(meta.source).name
    if len(name) > 60:
        name = name[:57] + "..."
    return f"{name}\n{what}" if name else what


def suptitle(fig, text: str, *, fontsize: float) -> None:
    """``text`` (the caller's or a file's words) as the figure title, drawn as it is:
    not parsed as mathtext (``$5 and $10`` stays so, ``$\\x$`` does not raise)."""
    fig.suptitle(text, fontsize=fontsize, parse_math=False, usetex=False)


def check_size(size_px, dpi) -> tuple[int, int, float]:
    try:
        w, h = (int(round(float(v))) for v in size_px)
        dpi = float(dpi)
    except (TypeError, ValueError):
        raise InputError(f"size_px must be (width, height) in pixels, found {size_px!r}") \
            from None
    if w < 100 or h < 100 or w > 10000 or h > 10000:
        raise InputError(f"picture size must be between 100 and 10000 pixels a side, found "
                         f"{w} x {h}")
    if not (20.0 <= dpi <= 1200.0):
        raise InputError(f"dpi must be between 20 and 1200, found {dpi:g}")
    return w, h, dpi


def new_figure(size_px, dpi, into=None):
    """A new constrained-layout figure, or ``into`` (a Figure or SubFigure to draw in)."""
    if into is not None:
        return into
    from matplotlib.figure import Figure

    w, h, dpi = check_size(size_px, dpi)
    fig = Figure(figsize=(w / dpi, h / dpi), dpi=dpi, layout="constrained")
    return fig


def nice_ticks(vmax: float, nbins: int = 5) -> np.ndarray:
    from matplotlib.ticker import MaxNLocator

    if not (np.isfinite(vmax) and vmax > 0):
        vmax = 1.0
    ticks = np.asarray(MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]).tick_values(0.0, vmax),
                       dtype=float)
    ticks = ticks[ticks >= 0]
    while ticks[-1] < vmax * (1 - 1e-9):
        ticks = np.append(ticks, ticks[-1] + (ticks[1] - ticks[0]))
    return ticks


def tick_label(v: float) -> str:
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-2:
        return f"{v:.3g}"
    return f"{v:,.10g}".replace(",", "\u2009")


def round_sig(v: float, digits: int) -> float:
    if not (np.isfinite(v) and v != 0):
        return float(v)
    return float(round(v, digits - 1 - int(np.floor(np.log10(abs(v))))))
