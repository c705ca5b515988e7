"""Every photometric quantity of a distribution at once, and the report of ``luxkit info``.

:func:`summary` computes the zone fluxes once and derives the output ratios,
zonal lumens, CIE flux code and BUG rating from them, the beam angles of both
definitions from one set of plane profiles, then the cutoff class, spacing
criterion, luminance table and IES roadway classification. :func:`describe` adds what the file holds (its
metadata, angles and warnings): it is the JSON object of ``luxkit info --json``.
"""

from __future__ import annotations

from functools import cached_property
from typing import Any, Callable

from ..jsonable import finite_or_none
from ..distribution import Distribution, require_distribution
from ..errors import InputError
from ._engine import exact_down_up, zone_table
from .beam import beam_from_profiles, plane_profiles
from .codes import bug_from_table, cutoff_class, flux_code_from_table
from .flux import input_watts, ratios_from_flux, zonal_from_table
from .luminance import luminance_table
from .roadway import ies_classification
from .spacing import spacing_criterion

__all__ = ["SUMMARY_KEYS", "CATALOGUE_SUMMARY_KEYS", "Summary", "summary", "describe", "plausibility_warnings",
           "MAX_EFFICACY_LM_PER_W", "MAX_LUMINOUS_EFFICACY_LM_PER_W", "LOR_TOLERANCE"]

#: Luminaire efficacy above which ``luxkit info`` warns (lm/W). The luminous efficacy of
#: radiation of white light is about 250-370 lm/W depending on its spectrum (683 lm/W is
#: monochromatic 555 nm green), before any loss in the LEDs, drivers and optics; the best
#: white LED luminaires reach about 200-220 lm/W. Above 250 lm/W the watts or the flux are
#: almost surely wrong (a per-lamp wattage, a kilolumen file read as lumen ...).
MAX_EFFICACY_LM_PER_W = 250.0

#: The luminous efficacy of monochromatic 555 nm radiation, K_m = 683 / V(555.016 nm) lm/W
#: (the SI candela fixes 683 lm/W at 540 THz): no radiation gives more light per watt, so a
#: luminaire efficacy above it is impossible, not merely implausible.
MAX_LUMINOUS_EFFICACY_LM_PER_W = 683.002

#: Largest difference between the computed and the declared LOR before a warning (0.05 is
#: 5 percentage points: more than rounding, a file's own LOR and its intensities disagree).
LOR_TOLERANCE = 0.05


#: The keys of a :class:`Summary`, in order.
SUMMARY_KEYS = (
    "total_flux_lm", "lamp_flux_lm", "lor", "dlor", "ulor", "dff", "max_intensity_cd",
    "beam_angle_deg", "field_angle_deg", "beam_plane", "beam_angles", "beam_angles_cie",
    "cie_flux_code", "bug_rating", "bug_zone_lumens", "zonal_lumens", "efficacy_lm_per_w",
    "cutoff_class", "spacing_criterion", "luminance_cd_m2", "ies_type", "ies_throw",
)


class Summary(dict[str, Any]):
    """Every photometric quantity of a distribution, as JSON-ready values.

    A dict (so ``json.dumps`` takes it as it is) whose keys are also
    attributes (``s.lor`` is ``s["lor"]``); :meth:`as_dict` gives a plain dict.

    Keys
    ----
    total_flux_lm : float
        The exact integral of the model.
    lamp_flux_lm : float or None
        The rated lamp flux (None for absolute photometry).
    lor, dlor, ulor : float or None
        Fractions; None for absolute photometry.
    dff : float or None
        Downward flux fraction.
    max_intensity_cd : float
    beam_angle_deg, field_angle_deg : float or None
        IES definition, in ``beam_plane`` (C0-C180, or the vertical plane
        through the axis for type A).
    beam_plane : str
    beam_angles, beam_angles_cie : dict
        ``{plane: {"beam_deg": ..., "field_deg": ...}}`` for the IES and the
        CIE (centre-beam) definition, every plane.
    cie_flux_code : str
        ``"N1 N2 N3 N4 N5"``.
    bug_rating : str
        Such as ``"B1 U0 G1"``.
    bug_zone_lumens, zonal_lumens : dict
        Lumens per zone.
    efficacy_lm_per_w : float or None
        None without input watts.
    cutoff_class : str
    spacing_criterion : dict or None
        ``{"0-180": ..., "90-270": ..., "diagonal": ...}``; None without
        intensity at nadir.
    luminance_cd_m2 : dict or None
        C0/C90/C180/C270 x gamma 45..85; None without a luminous area.
    ies_type, ies_throw : str or None
        IES lateral type (``"I"`` .. ``"V"``, ``"VS"``, four-way ``"I-4W"``, ``"II-4W"``)
        and longitudinal throw
        (``"very short"`` .. ``"long"``), :func:`~luxkit.photometry.ies_classification`;
        None where it does not apply (types A/B, no light below the horizontal,
        maximum above it).
    """

    def as_dict(self) -> dict[str, Any]:
        """The values as a plain dict, keys in the order of :data:`SUMMARY_KEYS`."""
        return dict(self)

    def __getattr__(self, name: str) -> Any:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


#: The :func:`summary` keys a catalogue row takes, with those :func:`plausibility_warnings`
#: reads (:func:`luxkit.catalog.catalog`): no luminance table, spacing criterion or CIE beam.
CATALOGUE_SUMMARY_KEYS = (
    "total_flux_lm", "lamp_flux_lm", "lor", "dlor", "ulor", "dff", "max_intensity_cd",
    "beam_angle_deg", "field_angle_deg", "beam_plane", "beam_angles", "cie_flux_code",
    "bug_rating", "bug_zone_lumens", "zonal_lumens", "efficacy_lm_per_w", "cutoff_class",
)


def summary(dist: Distribution, *, keys: tuple[str, ...] = SUMMARY_KEYS) -> Summary:
    """Every photometric quantity of a distribution (see :class:`Summary`), or those of ``keys``.

    Each quantity is computed only when a key asks for it, from the shared parts
    (zone table, output ratios, beam profiles, roadway classification) computed
    once; a key's value is the same whichever others are asked for.

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> s = summary(Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g))]))
    >>> round(s["total_flux_lm"] / np.pi, 1), s.bug_rating, s.lor
    (1000.0, 'B1 U0 G1', None)
    >>> list(summary(Distribution.from_arrays([0.0], g, [np.cos(np.radians(g))]),
    ...              keys=("lor", "cutoff_class")))
    ['lor', 'cutoff_class']
    """
    require_distribution(dist)
    unknown = [k for k in keys if k not in _SUMMARY_VALUES]
    if unknown:
        raise InputError(f"summary keys must be among {', '.join(SUMMARY_KEYS)}; found "
                         f"{', '.join(map(repr, unknown))}")
    parts = _Parts(dist, cie_beams="beam_angles_cie" in keys)
    return Summary((k, _SUMMARY_VALUES[k](parts)) for k in keys)


class _Parts:
    """What several summary quantities share, each computed on first use."""

    def __init__(self, dist: Distribution, *, cie_beams: bool):
        self.dist = dist
        self._cie = cie_beams

    @cached_property
    def table(self):
        return zone_table(self.dist)

    @cached_property
    def ratios(self):
        return ratios_from_flux(self.dist, *exact_down_up(self.dist))

    @cached_property
    def beams(self):
        """IES (and, when asked, CIE) beam angles from one set of plane profiles."""
        return beam_from_profiles(plane_profiles(self.dist),
                                  ("IES", "CIE") if self._cie else ("IES",))

    @cached_property
    def road(self):
        return ies_classification(self.dist)

    @cached_property
    def bug(self):
        """The BUG rating; the roadway classification (which says whether the luminaire is
        quadrilateral, and so which BH glare limits apply) only where the answer matters."""
        if "road" not in self.__dict__:
            ratings = [bug_from_table(self.dist, self.table, quadrilateral=q)
                       for q in (False, True)]
            if ratings[0] == ratings[1]:
                return ratings[0]
        return bug_from_table(self.dist, self.table, classification=self.road)

    @cached_property
    def watts(self):
        return input_watts(self.dist)


_MAIN_PLANE = 0
_SUMMARY_VALUES: dict[str, Callable[[_Parts], Any]] = {
    "total_flux_lm": lambda p: p.ratios.flux_lm,
    "lamp_flux_lm": lambda p: p.ratios.lamp_flux_lm,
    "lor": lambda p: p.ratios.lor,
    "dlor": lambda p: p.ratios.dlor,
    "ulor": lambda p: p.ratios.ulor,
    "dff": lambda p: p.ratios.dff,
    "max_intensity_cd": lambda p: (float(p.dist.intensity_cd.max()) if p.dist.intensity_cd.size
                                   else 0.0),
    "beam_angle_deg": lambda p: finite_or_none(p.beams[0].beam_deg[_MAIN_PLANE]),
    "field_angle_deg": lambda p: finite_or_none(p.beams[0].field_deg[_MAIN_PLANE]),
    "beam_plane": lambda p: p.beams[0].planes[_MAIN_PLANE],
    "beam_angles": lambda p: p.beams[0].as_dict(),
    "beam_angles_cie": lambda p: p.beams[1].as_dict(),
    "cie_flux_code": lambda p: str(flux_code_from_table(p.table, p.ratios)),
    "bug_rating": lambda p: str(p.bug),
    "bug_zone_lumens": lambda p: dict(p.bug.zone_lumens),
    "zonal_lumens": lambda p: zonal_from_table(p.table),
    "efficacy_lm_per_w": lambda p: None if p.watts is None else p.ratios.flux_lm / p.watts,
    "cutoff_class": lambda p: cutoff_class(p.dist, flux_lm=p.ratios.flux_lm),
    "spacing_criterion": lambda p: _spacing_dict(p.dist),
    "luminance_cd_m2": lambda p: _luminance_dict(p.dist),
    "ies_type": lambda p: None if p.road is None else p.road.ies_type,
    "ies_throw": lambda p: None if p.road is None else p.road.throw,
}


def _spacing_dict(dist: Distribution) -> dict[str, float | None] | None:
    try:
        sc = spacing_criterion(dist)
    except InputError:
        return None
    return {"0-180": finite_or_none(sc.c0_c180), "90-270": finite_or_none(sc.c90_c270),
            "diagonal": finite_or_none(sc.diagonal)}


def _luminance_dict(dist: Distribution) -> dict[str, dict[str, float | None]] | None:
    try:
        return luminance_table(dist).as_dict()
    except InputError:
        return None


def describe(dist: Distribution, *, keys: tuple[str, ...] = SUMMARY_KEYS) -> dict[str, Any]:
    """What a distribution's file holds and what it implies: the ``luxkit info --json`` object.

    The file's facts (format, version, names, lamps, angle ranges, factors,
    luminous opening, TILT, declared LOR/DFF, keywords, warnings; for
    EULUMDAT its own fields under ``"ldt"``) followed by
    ``summary(dist, keys=keys).as_dict()``. ``input_watts`` is :func:`input_watts`, the
    power that the efficacy divides by. The plausibility warnings read
    :data:`CATALOGUE_SUMMARY_KEYS`; ``keys`` should hold them.

    >>> from luxkit.distribution import Distribution, LampSet, Metadata
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]],
    ...     meta=Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 500.0, watts=5.0)]))
    >>> info = describe(d)
    >>> info["input_watts"], round(info["efficacy_lm_per_w"], 4)
    (5.0, 25.1327)
    """
    require_distribution(dist)
    out = _file_facts(dist)
    if dist.meta.format == "ldt":
        out["ldt"] = _ldt_fields(dist)
    out.update(summary(dist, keys=keys).as_dict())
    out["warnings"] = out["warnings"] + plausibility_warnings(out)
    return out


def plausibility_warnings(info: dict[str, Any]) -> list[str]:
    """What in a :func:`describe` result cannot be right, each as one warning line.

    - computed LOR more than :data:`LOR_TOLERANCE` from the declared LOR, or above 100 %;
    - efficacy above :data:`MAX_LUMINOUS_EFFICACY_LM_PER_W` (no radiation reaches it) or
      above :data:`MAX_EFFICACY_LM_PER_W` (no white light reaches it);
    - a beam or field angle above 180 deg (the contour lies behind the luminaire; 360 deg:
      the intensity never falls to 50 % / 10 % of its maximum in that plane, and the IES
      definition, the angle between the two directions where it does, gives no angle);
    - total flux 0 lm (no light at all), or a beam angle of 0 deg (no plane holds half
      the peak beyond the axis: a spike, or zeros read with ``--lenient``).

    :func:`describe` appends them to its ``warnings``; ``luxkit info`` prints them.

    >>> notes = plausibility_warnings({"lor": 2.916, "declared_lor": 0.85, "total_flux_lm": 1.0})
    >>> [n.split(":")[0] for n in notes]
    ['computed LOR 291.6 % is above 100 %', 'computed LOR 291.6 % differs from the declared LOR 85.0 % by more than 5 points']
    """
    out = []
    lor, declared = info.get("lor"), info.get("declared_lor")
    if lor is not None and lor > 1.0 + 1e-6:
        out.append(f"computed LOR {100 * lor:.1f} % is above 100 %: a luminaire cannot emit "
                   "more than its lamps (the lamp flux or the intensities are off)")
    if lor is not None and declared is not None and abs(lor - declared) > LOR_TOLERANCE:
        out.append(f"computed LOR {100 * lor:.1f} % differs from the declared LOR "
                   f"{100 * declared:.1f} % by more than {100 * LOR_TOLERANCE:g} points: the "
                   "intensities and the declared ratio disagree")
    out += _efficacy_warnings(info.get("efficacy_lm_per_w"), info.get("input_watts"))
    out += _wide_angle_warnings(info.get("beam_angles") or {})
    flux = info.get("total_flux_lm")
    if flux is not None and not flux > 0:
        out.append("total flux 0 lm: every intensity is 0, the file holds no light")
    elif info.get("beam_angle_deg") == 0:
        out.append("beam angle 0 deg: the intensity falls below half its peak within the "
                   "first angle step (a single spike, or values lost in reading)")
    return out


def _efficacy_warnings(eff: float | None, watts: float | None) -> list[str]:
    """The efficacy against the physical bound and against white light (see above)."""
    if eff is None:
        return []
    power = f" ({watts:g} W)" if watts is not None else ""
    if eff > MAX_LUMINOUS_EFFICACY_LM_PER_W:
        return [f"efficacy {eff:.1f} lm/W is above {MAX_LUMINOUS_EFFICACY_LM_PER_W:.0f} lm/W, "
                "the luminous efficacy of monochromatic 555 nm light and the most any radiation "
                f"gives: impossible, the input watts{power} or the flux are wrong"]
    if eff > MAX_EFFICACY_LM_PER_W:
        return [f"efficacy {eff:.1f} lm/W is above {MAX_EFFICACY_LM_PER_W:g} lm/W, more "
                "than white light allows (its luminous efficacy of radiation is about "
                "250-370 lm/W before any loss; the best LED luminaires reach about "
                "220 lm/W): the input watts or the flux are wrong"]
    return []


def _wide_angle_warnings(planes: dict[str, dict[str, float | None]]) -> list[str]:
    """One line per angle (beam, field) that exceeds 180 deg in some plane (IES definition)."""
    out = []
    for key, name, pct in (("beam_deg", "beam", 50), ("field_deg", "field", 10)):
        wide: dict[str, float] = {}
        for p, v in planes.items():
            angle = v.get(key)
            if angle is not None and angle > 180.0 + 1e-9:
                wide[p] = angle
        if not wide:
            continue
        plane = max(wide, key=lambda p: wide[p])
        others = f" (and {len(wide) - 1} more planes)" if len(wide) > 1 else ""
        if wide[plane] >= 360.0 - 1e-9:
            why = (f"the intensity never falls to {pct} % of its maximum in that plane: an "
                   "omnidirectional lobe, for which the IES definition (the angle between the "
                   f"two directions at {pct} % of the maximum) gives no angle; 360 deg is the "
                   "whole plane")
        else:
            why = (f"the {pct} % contour lies behind the luminaire: a lobe wider than a "
                   "hemisphere, measured as the full angle through the maximum")
        out.append(f"{name} angle {wide[plane]:.1f} deg in {plane}{others} is above 180 deg: "
                   + why)
    return out


def _file_facts(dist: Distribution) -> dict[str, Any]:
    m = dist.meta
    ies = m.format == "ies"
    lamps = [{"count": lp.count, "flux_lm": lp.flux_lm, "watts": lp.watts, "type": lp.lamp_type,
              "color": lp.color, "cri": lp.cri} for lp in m.lamps]
    opening = None
    if m.opening is not None:
        opening = {"shape": m.opening.shape, "length_m": m.opening.length_m,
                   "width_m": m.opening.width_m, "height_m": m.opening.height_m}
    return {
        "file": m.source,
        "format": m.format,
        "version": m.version,
        "manufacturer": m.manufacturer,
        "luminaire": m.luminaire,
        "photometric_type": dist.photometric_type,
        "symmetry": dist.symmetry,
        "n_c": int(len(dist.h_stored_deg)),
        "n_gamma": int(len(dist.v_stored_deg)),
        "horizontal_angles_deg": [float(dist.h_stored_deg[0]), float(dist.h_stored_deg[-1])],
        "vertical_angles_deg": [float(dist.v_stored_deg[0]), float(dist.v_stored_deg[-1])],
        "max_intensity_cd": dist.max_intensity_cd,
        "lamp_flux_lm": dist.lamp_flux_lm,
        "absolute_photometry": dist.is_absolute,
        "lamps": lamps,
        "candela_multiplier": m.candela_multiplier if ies else None,
        "ballast_factor": m.ballast_factor if ies else None,
        "ballast_lamp_factor": m.ballast_lamp_factor if ies else None,
        "file_generation_type": m.file_generation_type,
        "input_watts": input_watts(dist),
        "luminous_opening": opening,
        "tilt": m.tilt_spec if ies else None,
        "declared_lor": (m.lorl_pct / 100.0) if m.lorl_pct is not None else None,
        "declared_dff": (m.dff_pct / 100.0) if m.dff_pct is not None else None,
        "keywords": dict(m.keywords),
        "warnings": [str(w) for w in dist.warnings],
    }


def _ldt_fields(dist: Distribution) -> dict[str, Any]:
    m = dist.meta
    return {
        "company": m.company, "ityp": m.ityp, "isym": m.isym,
        "measurement_report": m.measurement_report, "luminaire_name": m.luminaire_name,
        "luminaire_number": m.luminaire_number, "file_name": m.file_name,
        "date_user": m.date_user, "luminaire_dims_m": m.luminaire_dims_m,
        "luminous_heights_m": m.luminous_heights_m, "conversion_factor": m.conversion_factor,
        "measurement_tilt_deg": m.measurement_tilt_deg, "direct_ratios": m.direct_ratios,
    }
