"""luxkit: goniometric luminaire toolkit and photometric converter.

Public API (see README.md for a tour):

- ``read(path)``, ``parse(text)`` -> :class:`Distribution` (IES LM-63, EULUMDAT)
- :class:`Distribution` -- intensity I(direction) in candela plus metadata
- :func:`load_scene` -> :class:`Scene`; ``scene.compute()`` gives direct,
  interreflected and total lux per point (diffuse interreflections through
  :mod:`luxkit.radiosity`: ``radiosity.solve(...)`` -> :class:`RadiositySolution`
  for :class:`Reflector` meshes; see docs/radiosity.md)
- ``report(dist, path)`` -- a photometric datasheet (PDF or HTML)
- ``catalog(paths)`` -- a pandas table of every file's figures (extra ``luxkit[catalog]``)
- errors: :class:`LuxkitError`, :class:`ParseError`, :class:`UnitError`,
  :class:`InputError`
"""

from ._version import __version__
from .errors import InputError, LuxkitError, LuxkitWarning, ParseError, ParseWarning, UnitError
from .distribution import Distribution, LampSet, LuminousOpening, Metadata, Tilt
from .formats import detect_format, parse, read
from .convert import ConversionReport, convert, convert_many, write
from .photometry import (BEAM_DEFINITIONS, BUG_LIMITS_LM, FLUX_METHODS, BeamAngles, BugRating,
                         CIEFluxCode, LuminanceTable, OutputRatios, SpacingCriterion, Summary,
                         beam_angles, bug_rating, cie_flux_code, cutoff_class, describe,
                         efficacy_lm_per_w, luminance_table, luminous_flux, output_ratios,
                         projected_area_m2, rescale, spacing_criterion, summary, tilted,
                         zonal_lumens)
from . import classification, units  # noqa: F401  (luxkit.classification stays an attribute)
from .units import list_units, parse_quantity
from .spectrum import Spectrum
from .illuminance import Luminaire, Occluder, illuminance
from .surfaces import Grid, MeshSurface, SurfaceStats, surface_stats
from .scene import Scene, load_scene
from . import radiosity
from .radiosity import RadiositySolution, Reflector
from .report import report
from .catalog import catalog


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
    "catalog",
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
