"""Classifications built on the photometric integrals (public names, kept for compatibility).

The code lives in :mod:`luxkit.photometry`: :mod:`luxkit.photometry.codes`
(CIE flux code, CIE 52:1982; BUG rating, IES TM-15-11 Addendum A; IES cutoff
class), :mod:`luxkit.photometry.spacing` (spacing criterion, ANSI/IES LS-6-20)
and :mod:`luxkit.photometry.luminance` (luminance tables). This module
re-exports their public names.
"""

from .photometry.codes import (BUG_LIMITS_LM, CUTOFF_LIMITS_CD_PER_KLM, BugRating, CIEFluxCode,
                               bug_rating, cie_flux_code, cutoff_class)
from .photometry.luminance import LuminanceTable, luminance_table, projected_area_m2
from .photometry.spacing import SpacingCriterion, spacing_criterion

__all__ = ["CIEFluxCode", "cie_flux_code", "BUG_LIMITS_LM", "BugRating", "bug_rating",
           "CUTOFF_LIMITS_CD_PER_KLM", "cutoff_class", "SpacingCriterion", "spacing_criterion",
           "LuminanceTable", "luminance_table", "projected_area_m2"]
