"""luxkit: goniometric luminaire toolkit and photometric converter.

Public API (see README.md for a tour):

- ``read(path)``, ``parse(text)`` -> :class:`Distribution` (IES LM-63, EULUMDAT)
- :class:`Distribution` -- intensity I(direction) in candela plus metadata
- :func:`load_scene` -> :class:`Scene`; ``scene.compute()`` gives direct,
  interreflected and total lux per point (diffuse interreflections through
  :mod:`luxkit.radiosity`: ``radiosity.solve(...)`` -> :class:`RadiositySolution`
  for :class:`Reflector` meshes; see docs/radiosity.md)
- ``report(dist, path)`` -- a photometric datasheet (PDF or HTML)
- :mod:`luxkit.colour` -- CCT, Ra, TM-30, melanopic DER of a spectrum; a luminaire's colour
- ``light_profile(dist, convention=...)`` -> :class:`LightProfile`, ``write_light_profile``
  -- the distribution as a renderer's texture (:mod:`luxkit.texture`)
- ``viewer_html(dists)``, ``write_viewer(dists, path)`` -- an offline HTML page to look
  at files in the browser (:mod:`luxkit.viewer`)
- ``catalog(paths)`` -- a pandas table of every file's figures (extra ``luxkit[catalog]``)
- :mod:`luxkit.road` -- road lighting: EN 13201-2/-3 and RP-8 luminance, TI,
  uniformities, classes and spacing tables (``luxkit.road.calculate(load_road(path))``)
- :mod:`luxkit.emergency` -- emergency lighting: escape routes, open areas, high-risk
  areas and safety points per EN 1838:2013 / 2024 and NFPA 101, glare, spacing tables
  (``luxkit.emergency.check(load_emergency(path))``)
- :mod:`luxkit.edit` -- transforms (lumens, rotate, mirror, symmetrise, combine, ...) and
  lint rules for photometric files
- errors: :class:`LuxkitError`, :class:`ParseError`, :class:`UnitError`,
  :class:`InputError`
"""

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING

from ._version import __version__
from .errors import InputError, LuxkitError, LuxkitWarning, ParseError, ParseWarning, UnitError
from .distribution import Distribution, LampSet, LuminousOpening, Metadata, Tilt
from .formats import detect_format, parse, read
from .photometry import (BEAM_DEFINITIONS, BUG_LIMITS_LM, FLUX_METHODS, BeamAngles, BugRating,
                         CIEFluxCode, LuminanceTable, OutputRatios, SpacingCriterion, Summary,
                         beam_angles, bug_rating, cie_flux_code, cutoff_class, describe,
                         efficacy_lm_per_w, luminance_table, luminous_flux, output_ratios,
                         projected_area_m2, rescale, spacing_criterion, summary, tilted,
                         zonal_lumens)
from . import classification  # noqa: F401  (luxkit.classification stays an attribute)

if TYPE_CHECKING:  # what the lazy names below are, for type checkers and readers
    from . import colour, edit, emergency, radiosity, road, units
    from .catalog import catalog
    from .convert import ConversionReport, convert, convert_many, write
    from .illuminance import Luminaire, Occluder, illuminance
    from .radiosity import RadiositySolution, Reflector
    from .report import report
    from .scene import Scene, load_scene
    from .spectrum import Spectrum
    from .surfaces import Grid, MeshSurface, SurfaceStats, surface_stats
    from .texture import LightProfile, light_profile, write_light_profile
    from .units import list_units, parse_quantity
    from .viewer import viewer_html, write_viewer

#: Public names imported on first use, by module (``None``: the module itself). Reading a
#: file and its photometry (``luxkit info``) then loads no scene, report or catalogue code.
_LAZY = {
    "convert": ".convert", "convert_many": ".convert", "ConversionReport": ".convert",
    "write": ".convert",
    "units": None, "list_units": ".units", "parse_quantity": ".units",
    "Spectrum": ".spectrum", "colour": None,
    "Luminaire": ".illuminance", "Occluder": ".illuminance", "illuminance": ".illuminance",
    "Grid": ".surfaces", "MeshSurface": ".surfaces", "SurfaceStats": ".surfaces",
    "surface_stats": ".surfaces",
    "Scene": ".scene", "load_scene": ".scene",
    "radiosity": None, "RadiositySolution": ".radiosity", "Reflector": ".radiosity",
    "report": ".report",
    "light_profile": ".texture", "LightProfile": ".texture", "write_light_profile": ".texture",
    "viewer_html": ".viewer", "write_viewer": ".viewer",
    "catalog": ".catalog",
    "road": None,
    "emergency": None,
    "edit": None,
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module = _LAZY[name]
    value = importlib.import_module(f"{__name__}.{name}" if module is None else __name__ + module)
    if module is not None:
        value = getattr(value, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


class _Package(types.ModuleType):
    """The package's module type: a submodule named like the function it defines
    (``luxkit.report``, ``catalog``, ``convert``, ``illuminance``) leaves that function as
    the package attribute when it is imported, as an eager ``from .report import report``
    did; the import system would otherwise put the submodule there."""

    def __setattr__(self, name: str, value) -> None:
        if isinstance(value, types.ModuleType) and _LAZY.get(name) == "." + name:
            value = getattr(value, name)
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package

__all__ = [
    "read",
    "parse",
    "detect_format",
    "write",
    "convert",
    "convert_many",
    "ConversionReport",
    "luminous_flux",
    "zonal_lumens",
    "output_ratios",
    "OutputRatios",
    "beam_angles",
    "BeamAngles",
    "efficacy_lm_per_w",
    "rescale",
    "tilted",
    "summary",
    "Summary",
    "describe",
    "FLUX_METHODS",
    "BEAM_DEFINITIONS",
    "cie_flux_code",
    "CIEFluxCode",
    "bug_rating",
    "BugRating",
    "BUG_LIMITS_LM",
    "cutoff_class",
    "spacing_criterion",
    "SpacingCriterion",
    "luminance_table",
    "LuminanceTable",
    "projected_area_m2",
    "units",
    "list_units",
    "parse_quantity",
    "Spectrum",
    "colour",
    "Luminaire",
    "Occluder",
    "illuminance",
    "Grid",
    "MeshSurface",
    "SurfaceStats",
    "surface_stats",
    "Scene",
    "load_scene",
    "radiosity",
    "Reflector",
    "RadiositySolution",
    "report",
    "light_profile",
    "LightProfile",
    "write_light_profile",
    "viewer_html",
    "write_viewer",
    "catalog",
    "road",
    "emergency",
    "edit",
    "Distribution",
    "Metadata",
    "LampSet",
    "Tilt",
    "LuminousOpening",
    "LuxkitError",
    "ParseError",
    "UnitError",
    "InputError",
    "ParseWarning",
    "LuxkitWarning",
]
