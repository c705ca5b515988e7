"""Direct light from luminous areas: openings as sub-sources, and where they are needed.

:mod:`~luxkit.light.area` turns a file's luminous opening (LM-63 shapes, EULUMDAT
luminous area and side heights) into facets and sub-sources that each emit the
file's distribution times their share; :mod:`~luxkit.light.near_field` holds the
subdivision rule (which points are near, how many cells) and the records of what
the area model changed. :func:`luxkit.illuminance` (the point-source kernel) calls
them for every luminaire that has an opening, unless ``point_source=True``.
"""

from .area import AreaModel, area_model, opening_facets
from .near_field import AreaSourceRecord, NearFieldLog, NearFieldPlan, far_distance_m, plan

__all__ = ["AreaModel", "area_model", "opening_facets", "AreaSourceRecord", "NearFieldLog",
           "NearFieldPlan", "far_distance_m", "plan"]
