"""A lumen override and the installed tilt: :func:`rescale` and :func:`tilted`.

``dist.intensity_cd`` = stored value x ``candela_factor`` x ``operating_factor``
x ``scale`` (IES LM-63-2002: candela multiplier, ballast factor and, for
LM-63-1986/1991, the ballast-lamp factor; EULUMDAT: lamp flux / 1000 x the
conversion factor). Both functions here only set ``scale``, through
:meth:`Distribution.scaled` (which keeps LOR for relative photometry by scaling
the rated lamp flux too) and :meth:`Distribution.tilted`.
"""

from __future__ import annotations

from .._checks import check_number
from ..distribution import Distribution, require_distribution
from ..errors import InputError
from .flux import luminous_flux

__all__ = ["rescale", "tilted"]


def rescale(dist: Distribution, *, luminaire_flux_lm: float | None = None,
            lamp_flux_lm: float | None = None, keep_lor: bool = True) -> Distribution:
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
    require_distribution(dist)
    if (luminaire_flux_lm is None) == (lamp_flux_lm is None):
        raise InputError("give exactly one of luminaire_flux_lm and lamp_flux_lm")
    if luminaire_flux_lm is not None:
        target = check_number(luminaire_flux_lm, "luminaire_flux_lm", low=0.0, low_open=True)
        now = luminous_flux(dist)
        if not now > 0:
            raise InputError("cannot rescale a distribution that emits no light")
        return dist.scaled(target / now, with_lamps=keep_lor)
    target = check_number(lamp_flux_lm, "lamp_flux_lm", low=0.0, low_open=True)
    rated = dist.lamp_flux_lm
    if rated is None or not rated > 0:
        raise InputError("lamp_flux_lm needs relative photometry (a rated lamp flux); this "
                         "distribution is absolute: use luminaire_flux_lm")
    return dist.scaled(target / rated)



def tilted(dist: Distribution, tilt_deg: float) -> Distribution:
    """The distribution with the LM-63 TILT factor at an installed tilt: ``dist.tilted(tilt_deg)``.

    See :meth:`Distribution.tilted`.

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
    return require_distribution(dist).tilted(tilt_deg)
