"""Colour pictures: the IES TM-30 colour vector graphic and the spectrum.

Like :mod:`luxkit.viz`, this module imports matplotlib inside its functions
only; each function returns a :class:`matplotlib.figure.Figure` (or draws into
a given Figure or SubFigure, as the datasheet does), with ``fig.luxkit_info``
naming its axes.

The colour vector graphic (ANSI/IES TM-30-20, Annex: the graphic) draws, per
hue bin j = 1..16, the reference's mean chromaticity on the unit circle at its
mean hue angle and the test source's at reference + (test - reference) /
abs(reference) (:attr:`luxkit.colour.ColourMetrics.cvg_test`): a red polygon
outside the circle is more saturated than the reference, inside it less.
"""

from __future__ import annotations

import numpy as np

from .colour.metrics import TM30_BINS, ColourMetrics
from .errors import InputError
from .spectrum import Spectrum

__all__ = ["colour_vector_graphic", "spectrum_plot"]

#: An arrow colour per TM-30 hue bin, bin 1 (red) first, round the hue circle.
BIN_COLOURS = ("#e62828", "#e74b4b", "#fb812e", "#ffb529", "#cbca46", "#7eb94c", "#41c06d",
               "#009c7c", "#16bcb0", "#00a4bf", "#0085c3", "#3b62aa", "#4568ae", "#6a4e85",
               "#9d69a1", "#a74f81")


def _figure(size_in: tuple[float, float], into=None):
    if into is not None:
        return into
    from matplotlib.figure import Figure

    return Figure(figsize=size_in, dpi=150, layout="constrained")


def colour_vector_graphic(metrics: ColourMetrics, *, into=None, title: str | None = None):
    """The TM-30 colour vector graphic of a spectrum's metrics.

    Parameters
    ----------
    metrics : ColourMetrics
        With TM-30 values (a spectrum that has a CCT).
    into : matplotlib Figure or SubFigure, optional
    title : str, optional
        Default: "Rf <rf>  Rg <rg>".

    Returns
    -------
    matplotlib.figure.Figure (or ``into``)
        ``luxkit_info``: ``kind`` "cvg", ``axes``, ``test`` ((16, 2) points drawn).

    Raises
    ------
    InputError
        The metrics have no TM-30 values.
    """
    if metrics.cvg_test is None or metrics.cvg_reference is None:
        raise InputError(f"no TM-30 values for {metrics.spectrum}: no colour vector graphic")
    fig = _figure((4.0, 4.0), into)
    ax = fig.add_subplot()
    ref, test = np.asarray(metrics.cvg_reference), np.asarray(metrics.cvg_test)
    angles = np.linspace(0.0, 2.0 * np.pi, 361)
    for radius, style in ((1.0, "-"), (0.8, ":"), (1.2, ":")):
        ax.plot(radius * np.cos(angles), radius * np.sin(angles), style, color="#555555",
                lw=1.0 if radius == 1.0 else 0.6)
    for j in range(TM30_BINS):
        edge = 2.0 * np.pi * j / TM30_BINS
        ax.plot([0.2 * np.cos(edge), 1.45 * np.cos(edge)], [0.2 * np.sin(edge),
                1.45 * np.sin(edge)], "--", color="#bbbbbb", lw=0.5)
        mid = 2.0 * np.pi * (j + 0.5) / TM30_BINS
        ax.text(1.36 * np.cos(mid), 1.36 * np.sin(mid), str(j + 1), ha="center", va="center",
                fontsize=7, color="#888888")
        d = test[j] - ref[j]
        ax.annotate("", xy=tuple(test[j]), xytext=tuple(ref[j]),
                    arrowprops={"arrowstyle": "-|>", "color": BIN_COLOURS[j], "lw": 1.2,
                                "shrinkA": 0, "shrinkB": 0} if np.hypot(*d) > 1e-3 else None)
    loop = np.vstack([test, test[:1]])
    ax.plot(loop[:, 0], loop[:, 1], "-", color="#d62728", lw=1.8, label="test")
    ax.plot(np.append(ref[:, 0], ref[0, 0]), np.append(ref[:, 1], ref[0, 1]), "-",
            color="#222222", lw=0.8, label="reference")
    ax.set_xlim(-1.5, 1.5)
    ax.set_ylim(-1.5, 1.5)
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title(title if title is not None else
                 f"Rf {metrics.rf:.0f}   Rg {metrics.rg:.0f}", fontsize=10)
    fig.luxkit_info = {"kind": "cvg", "axes": ax, "test": test}
    return fig


def spectrum_plot(spectrum: Spectrum, *, into=None, title: str | None = None):
    """The relative spectral power of a spectrum, 380-780 nm, scaled to a peak of 1.

    Returns
    -------
    matplotlib.figure.Figure (or ``into``)
        ``luxkit_info``: ``kind`` "spectrum", ``axes``.
    """
    wl = np.arange(380.0, 781.0, 1.0)
    power = spectrum.sampled(wl)
    peak = float(power.max())
    if not peak > 0:
        raise InputError(f"the spectrum {spectrum.description} has no power at 380-780 nm")
    fig = _figure((5.0, 2.5), into)
    ax = fig.add_subplot()
    ax.fill_between(wl, power / peak, color="#f2c14e", alpha=0.5, lw=0)
    ax.plot(wl, power / peak, color="#8a6d1f", lw=1.0)
    ax.set_xlim(380.0, 780.0)
    ax.set_ylim(0.0, 1.05)
    ax.set_xlabel("wavelength (nm)", fontsize=8)
    ax.set_ylabel("relative power", fontsize=8)
    ax.tick_params(labelsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    fig.luxkit_info = {"kind": "spectrum", "axes": ax}
    return fig
