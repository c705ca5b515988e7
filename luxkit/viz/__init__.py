"""Pictures: polar and cartesian intensity curves, the photometric solid, isolux
diagrams and false-colour illuminance renders.

This is the only luxkit package that uses matplotlib and pyvista, Both are
imported inside the functions, so ``import luxkit`` needs neither a display nor
a working OpenGL.

Every picture function returns the object that draws it, so a notebook can show
it and a script can save it with :func:`save`:

- :func:`polar_curve`, :func:`cartesian_curve`, :func:`isolux_diagram` return a
  :class:`matplotlib.figure.Figure` (PNG, SVG or PDF);
- :func:`photometric_solid` and :func:`scene_render` return a
  :class:`pyvista.Plotter` (PNG), off screen unless asked otherwise.

Conventions (as on lighting datasheets)
---------------------------------------
Polar curves are drawn in type C angles whatever the file's photometric type
(:meth:`luxkit.Distribution.intensity` converts): nadir (gamma = 0) at the
bottom, gamma = 180 at the top; a plane pair ``c`` is drawn with the C = c half
plane on the right and the C = c + 180 half plane on the left, so the default
pairs are C0 (right) / C180 (left) and C90 (right) / C270 (left). The rings are
labelled in cd, or in cd/klm (cd x 1000 / lamp flux for relative photometry,
cd x 1000 / luminaire flux for absolute photometry).

The isolux diagram shows the direct illuminance of an untilted luminaire on the
horizontal plane ``height_m`` below it (a negative ``height_m``: the plane
``|height_m|`` above it, facing down, for uplights)::

    E(x, y) = I(C, gamma) cos^3(gamma) / h^2 = I(C, gamma) |h| / D^3,
    D = sqrt(x^2 + y^2 + h^2)

with x along C0 and y along C90 (the luminaire frame of :mod:`luxkit.geometry`
seen from above).

Off-screen 3-D rendering uses VTK's EGL (or OSMesa) fallback when there is no X
display; nothing else is needed on a machine with Mesa's EGL libraries.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_attributes
from ..distribution import Distribution
from ..errors import InputError

if TYPE_CHECKING:  # the names below load with their module, on first use
    from ._common import INTENSITY_UNITS, intensity_unit_factor, new_figure
    from .curves import cartesian_curve, polar_curve
    from .isolux import IsoluxGrid, isolux_diagram, isolux_grid
    from .output import check_output_path, save, show
    from .render import result_render, scene_render
    from .solid import (SOLID_THREE_VIEWS, SOLID_VIEW, photometric_solid, silhouette_area,
                        solid_view)

#: The module each public name lives in. A picture loads only its own module, so a
#: polar curve imports neither pyvista nor the scene code (issue 29).
_LAZY = {
    "INTENSITY_UNITS": "_common", "intensity_unit_factor": "_common", "new_figure": "_common",
    "polar_curve": "curves", "cartesian_curve": "curves",
    "IsoluxGrid": "isolux", "isolux_grid": "isolux", "isolux_diagram": "isolux",
    "check_output_path": "output", "save": "output", "show": "output",
    "scene_render": "render", "result_render": "render",
    "photometric_solid": "solid", "SOLID_VIEW": "solid", "SOLID_THREE_VIEWS": "solid",
    "silhouette_area": "solid", "solid_view": "solid",
}

__all__ = [
    "PLOT_KINDS",
    "INTENSITY_UNITS",
    "IsoluxGrid",
    "intensity_unit_factor",
    "polar_curve",
    "cartesian_curve",
    "isolux_grid",
    "isolux_diagram",
    "photometric_solid",
    "SOLID_VIEW",
    "SOLID_THREE_VIEWS",
    "silhouette_area",
    "solid_view",
    "scene_render",
    "result_render",
    "plot",
    "new_figure",
    "save",
    "show",
    "check_output_path",
]


__getattr__, __dir__ = lazy_attributes(__name__, _LAZY)


#: The kinds :func:`plot` draws, mapped to their functions' names (loaded on use).
PLOT_KINDS: dict[str, str] = {
    "polar": "polar_curve",
    "cartesian": "cartesian_curve",
    "solid": "photometric_solid",
    "isolux": "isolux_diagram",
}


def plot(dist: Distribution, kind: str = "polar", **options):
    """Draw one picture of ``dist``: ``kind`` is one of :data:`PLOT_KINDS`.

    The options go to the picture's function (e.g. ``height_m`` for isolux).

    >>> from luxkit import Distribution
    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]])
    >>> plot(d, "cartesian").luxkit_info["kind"]
    'cartesian'
    """
    try:
        func = __getattr__(PLOT_KINDS[kind])
    except (KeyError, TypeError):
        raise InputError(f"kind must be one of {', '.join(PLOT_KINDS)}; found {kind!r}") \
            from None
    return func(dist, **options)
