"""Photometry of an intensity distribution: flux, ratios, beam angles, classifications, luminance.

Everything here integrates or searches **the interpolation model** of
:class:`~luxkit.distribution.Distribution` (bilinear in the file's own angles on
the expanded whole-sphere grid, zero where the file has no data), so results
do not depend on how the file happens to be sampled beyond what the model
itself says. One private engine (:mod:`luxkit.photometry._engine`: zone
weights, antiderivatives, cumulative and sector flux) serves every module:

========================  ==============================================================
:mod:`.flux`              luminous flux (exact or the IES zonal method), zonal lumens,
                          output ratios (CIE 121:1996), input watts, efficacy
:mod:`.beam`              beam and field angles, IES (maximum) and CIE S 017 (centre beam)
:mod:`.codes`             CIE flux code (CIE 52:1982), BUG rating (IES TM-15-11
                          Addendum A), IES cutoff class
:mod:`.spacing`           spacing criterion (ANSI/IES LS-6-20)
:mod:`.luminance`         projected luminous area and luminance tables
:mod:`.roadway`           IES lateral type (I-V, VS) and throw (ANSI/IES RP-8)
:mod:`.scaling`           a lumen override (:func:`rescale`) and the LM-63 TILT factor
                          (:func:`tilted`)
:mod:`.report`            :func:`summary` of everything, :func:`describe` for ``luxkit info``
========================  ==============================================================

Types A/B: the up/down split is exact (V = 0 for type A, H = +-90 for type B);
finer zones come from a quadrature of the model in the luminaire frame,
rescaled so each hemisphere adds up to its exact flux; on a smooth 1-degree
type B grid the zone fluxes agree with the closed forms within 1e-4 relative.

References
----------
IES LM-63-2002; ANSI/IES RP-8-18; CIE 121:1996; IES TM-15-11 Addendum A (2011); CIE 52:1982;
CIE 190:2010; CIE S 017:2020 (ILV 17-27-077); ANSI/IES LS-6-20.
"""

from ._engine import FLUX_CODE_EDGES_DEG, ZONE_EDGES_DEG, ZONE_RANGES_DEG
from .beam import BEAM_DEFINITIONS, BeamAngles, beam_angles
from .codes import (BUG_LIMITS_LM, CUTOFF_LIMITS_CD_PER_KLM, QUADRILATERAL_TOLERANCE, BugRating,
                    CIEFluxCode, bug_rating, cie_flux_code, cutoff_class, is_quadrilateral)
from .flux import (FLUX_METHODS, OutputRatios, efficacy_lm_per_w, input_watts,
                   luminous_flux, operating_lamp_flux_lm, output_ratios, zonal_lumens)
from .luminance import LuminanceTable, luminance_table, projected_area_m2
from .roadway import (LATERAL_LIMITS_MH, THROW_LIMITS_MH, HalfMaxTrace, IESClassification,
                      half_maximum_trace, ies_classification)
from .report import CATALOGUE_SUMMARY_KEYS, SUMMARY_KEYS, Summary, describe, summary
from .scaling import rescale, tilted
from .spacing import SpacingCriterion, spacing_criterion

__all__ = [
    "FLUX_METHODS",
    "BEAM_DEFINITIONS",
    "ZONE_EDGES_DEG",
    "ZONE_RANGES_DEG",
    "FLUX_CODE_EDGES_DEG",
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
    "Summary",
    "summary",
    "SUMMARY_KEYS",
    "CATALOGUE_SUMMARY_KEYS",
    "describe",
    "CIEFluxCode",
    "cie_flux_code",
    "BUG_LIMITS_LM",
    "BugRating",
    "bug_rating",
    "QUADRILATERAL_TOLERANCE",
    "is_quadrilateral",
    "CUTOFF_LIMITS_CD_PER_KLM",
    "cutoff_class",
    "SpacingCriterion",
    "spacing_criterion",
    "LuminanceTable",
    "luminance_table",
    "projected_area_m2",
    "LATERAL_LIMITS_MH",
    "THROW_LIMITS_MH",
    "HalfMaxTrace",
    "half_maximum_trace",
    "IESClassification",
    "ies_classification",
]
