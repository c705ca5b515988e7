"""Melanopic light in a scene: EDI per point and at each observer's eye (CIE S 026).

Illuminance is linear in each luminaire's light, and a luminaire's melanopic
irradiance is its photopic illuminance times its melanopic ELR, so the
melanopic equivalent daylight (D65) illuminance at a point is::

    E_mel,D65 = sum over luminaires k of  E_v,k  DER_mel,k        (lx)

with E_v,k the photopic illuminance luminaire k gives there (direct and, when
the scene computes them, interreflected) and DER_mel,k its melanopic DER
(:func:`luxkit.colour.melanopic_der`). **Reflectances are treated as spectrally
neutral**: light reflected by a mesh keeps its luminaire's spectrum, so the
interreflected part has that luminaire's DER too (real surfaces tint the light;
a scene has one reflectance per face, not a spectral one).

A luminaire's spectrum is its ``[[luminaire]]`` table's ``spectrum`` (a CIE
illuminant, a blackbody ``"3000K"`` or an SPD file: it wins over the file's),
else its file's (TM-33 spectral data, a GLDF spectrum; :mod:`luxkit.colour.sources`).
Luminaires of one spectrum form a group; one group's E_v is the scene's (times
its DER), several groups are computed one by one (each a scene of the group's
luminaires, the same meshes and settings), whose sum is the photopic total.

At an ``[[observer]]`` the illuminance is the vertical illuminance at the eye
on the plane facing the line of sight (the horizontal ``view``), the quantity
CIE S 026 and DIN/TS 5031-100 rate melanopic light by, from the direct light
(with the meshes' shadows) and the interreflections.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InputError, LuxkitError, LuxkitWarning
from ..illuminance import Occluder, illuminance
from ..surfaces import SurfaceStats, surface_stats
from .melanopic import melanopic_der
from .sources import FoundSpectrum, file_spectrum

__all__ = ["NEUTRAL_REFLECTANCE_NOTE", "SpectrumGroup", "ObserverEDI", "SceneMelanopic",
           "melanopic_edi_sum", "spectrum_groups", "scene_melanopic"]

#: The report's note on how reflected light is treated.
NEUTRAL_REFLECTANCE_NOTE = ("reflectances are treated as spectrally neutral: reflected light "
                            "keeps its luminaire's spectrum and melanopic DER")


@dataclass(frozen=True, eq=False)
class SpectrumGroup:
    """The luminaires of one spectrum and its melanopic DER."""

    spectrum: FoundSpectrum
    der: float
    luminaires: tuple

    def as_dict(self) -> dict:
        """The group as a JSON-ready dict: spectrum, source, melanopic DER, luminaires."""
        return {"spectrum": self.spectrum.spectrum.description,
                "source": self.spectrum.source, "melanopic_der": self.der,
                "luminaires": [lum.name for lum in self.luminaires]}


@dataclass(frozen=True, eq=False)
class ObserverEDI:
    """Vertical illuminance at an observer's eye, facing its view, and its melanopic EDI."""

    name: str
    position_m: np.ndarray
    view: np.ndarray
    illuminance_lx: float
    melanopic_edi_lx: float

    def as_dict(self) -> dict:
        """The observer's melanopic figures as a JSON-ready dict (lx, positions in m)."""
        ratio = (self.melanopic_edi_lx / self.illuminance_lx if self.illuminance_lx > 0
                 else None)
        return {"name": self.name, "position": [float(x) for x in self.position_m],
                "view": [float(x) for x in self.view],
                "vertical_illuminance_lx": self.illuminance_lx,
                "melanopic_edi_lx": self.melanopic_edi_lx, "melanopic_der": ratio}


@dataclass(eq=False)
class SceneMelanopic:
    """Melanopic EDI on every surface (per point, lx) and at every observer.

    ``edi_lx`` and ``stats`` (the ``e_*_lx`` of EDI) follow the scene's surfaces;
    ``groups`` the luminaires by spectrum; ``notes`` say how it was computed.
    """

    edi_lx: list[np.ndarray]
    stats: list[SurfaceStats]
    groups: list[SpectrumGroup]
    observers: list[ObserverEDI]
    notes: list[str] = field(default_factory=list)
    #: The photopic E avg of each surface (lx), for the effective DER.
    photopic_avg_lx: list[float] = field(default_factory=list)

    def der_per_surface(self) -> list[float | None]:
        """Per surface: EDI avg / photopic E avg, the effective DER of its light mix
        (None on an unlit surface)."""
        return [s.e_avg_lx / e if e > 0 else None
                for s, e in zip(self.stats, self.photopic_avg_lx)]

    def as_dict(self) -> dict:
        """The JSON object (``luxkit illuminance --json`` key ``melanopic``): ``surfaces``
        (EDI statistics, the ``e_*_lx`` keys are EDI, with ``melanopic_der`` = EDI avg /
        E avg), ``luminaires`` (per spectrum: ``spectrum``, ``source``,
        ``melanopic_der``, ``luminaires``), ``observers`` (``vertical_illuminance_lx``,
        ``melanopic_edi_lx``, ``melanopic_der``), ``notes``."""
        return {"surfaces": [{**s.as_dict(), "melanopic_der": r} for s, r in
                             zip(self.stats, self.der_per_surface())],
                "luminaires": [g.as_dict() for g in self.groups],
                "observers": [o.as_dict() for o in self.observers],
                "notes": list(self.notes)}


def melanopic_edi_sum(contributions_lx, der) -> np.ndarray:
    """E_mel,D65 = sum_k E_v,k DER_k.

    Parameters
    ----------
    contributions_lx : (k, n) float
        Photopic illuminance of each of k luminaires (or groups) at n points.
    der : (k,) float
        Their melanopic DERs.

    Returns
    -------
    (n,) float

    Examples
    --------
    >>> melanopic_edi_sum([[100.0, 50.0], [20.0, 40.0]], [0.5, 1.0]).tolist()
    [70.0, 65.0]
    """
    e = np.asarray(contributions_lx, dtype=float)
    d = np.asarray(der, dtype=float)
    if e.ndim != 2 or d.shape != (e.shape[0],):
        raise InputError(f"expected (k, n) contributions and k DERs, found {e.shape} and "
                         f"{d.shape}")
    return d @ e


def _luminaire_spectra(scene) -> tuple[dict[int, FoundSpectrum], list[str], list[str]]:
    """id(luminaire) -> its spectrum, the names of those without one, and warnings."""
    found: dict[int, FoundSpectrum] = {}
    missing: list[str] = []
    notes: list[str] = []
    by_dist: dict[int, FoundSpectrum | None] = {}
    for entry in scene.entries:
        for lum in entry.luminaires:
            spectrum = entry.spectrum
            if spectrum is None:
                if id(lum.dist) not in by_dist:
                    by_dist[id(lum.dist)], told = file_spectrum(lum.dist)
                    notes += [f"[[luminaire]] {entry.name!r}: {w}" for w in told]
                spectrum = by_dist[id(lum.dist)]
            if spectrum is None:
                missing.append(lum.name)
            else:
                found[id(lum)] = spectrum
    return found, missing, notes


def _groups(scene, found: dict[int, FoundSpectrum]) -> list[SpectrumGroup]:
    """The luminaires that have a spectrum, grouped by it (its description and DER: two
    tables naming "D65" are one group)."""
    ders: dict[int, float] = {}
    groups: dict[tuple, list] = {}
    first: dict[tuple, FoundSpectrum] = {}
    for lum in scene.luminaires:
        s = found.get(id(lum))
        if s is None:
            continue
        if id(s.spectrum) not in ders:
            ders[id(s.spectrum)] = melanopic_der(s.spectrum)
        key = (s.spectrum.description, ders[id(s.spectrum)])
        groups.setdefault(key, []).append(lum)
        first.setdefault(key, s)
    return [SpectrumGroup(first[k], k[1], tuple(lums)) for k, lums in groups.items()]


def spectrum_groups(scene) -> tuple[list[SpectrumGroup], list[str], list[str]]:
    """The scene's luminaires grouped by spectrum (with DERs), the names of luminaires
    without a spectrum, and warnings met on the way."""
    found, missing, notes = _luminaire_spectra(scene)
    return _groups(scene, found), missing, notes


def _eye_lux(scene, observers, luminaires, solution, shadows: bool) -> np.ndarray:
    """Vertical illuminance at each eye facing its view: direct (+ interreflected)."""
    if not observers:
        return np.zeros(0)
    eyes = np.array([o.position_m for o in observers], dtype=float)
    views = np.array([o.view for o in observers], dtype=float)
    occ = Occluder(scene.occluders) if shadows and scene.occluders else None
    e = illuminance(eyes, views, list(luminaires), occ)
    if solution is not None:
        e = e + solution.indirect_illuminance(eyes, views)
    return np.asarray(e, dtype=float)


def _group_light(scene, result, group: SpectrumGroup, *, alone: bool, shadows: bool,
                 client) -> tuple[list[np.ndarray], np.ndarray]:
    """The group's photopic lux per surface and at the eyes: the scene's own when the
    group is all of it, else a scene of the group's luminaires, computed alike."""
    if alone:
        lux, solution = result.lux, result.solution
    else:
        part = replace(scene, luminaires=list(group.luminaires), entries=[],
                       power_density_luminaires=())
        with warnings.catch_warnings():  # the full scene's warnings were given already
            warnings.simplefilter("ignore", LuxkitWarning)
            sub = part.compute(interreflections=result.interreflections, shadows=shadows,
                               client=client)
        lux, solution = sub.lux, sub.solution
    return lux, _eye_lux(scene, scene.observers, group.luminaires, solution, shadows)


def _warn(result, note: str) -> None:
    warnings.warn(note, LuxkitWarning, stacklevel=4)
    result.warnings.append(note)


def scene_melanopic(scene, result, *, shadows: bool = True, client=None
                    ) -> SceneMelanopic | None:
    """Melanopic EDI of a computed scene (see the module docstring).

    Parameters
    ----------
    scene : luxkit.Scene
    result : luxkit.scene.SceneResult
        ``scene.compute(...)``'s result; the groups are computed with its settings.
    shadows : bool
        As given to ``compute``.
    client : dask client, optional
        As given to ``compute``.

    Returns
    -------
    SceneMelanopic or None
        None when no luminaire has a spectrum, or when some have none (their
        EDI is unknown) or a DER cannot be computed: then a warning says so (a
        LuxkitWarning, and in ``result.warnings``).
    """
    found, missing, notes = _luminaire_spectra(scene)
    if found and missing:
        listed = ", ".join(missing[:4]) + (", ..." if len(missing) > 4 else "")
        _warn(result, f"no melanopic EDI: {len(missing)} luminaires have no spectrum "
                      f"({listed}); give them spectrum = ... on their [[luminaire]] table")
    if not found or missing:
        return None
    try:
        groups = _groups(scene, found)
    except LuxkitError as exc:  # e.g. the S 026 table missing: the photopic result stands
        _warn(result, f"no melanopic EDI: {exc}")
        return None
    parts = [_group_light(scene, result, g, alone=len(groups) == 1, shadows=shadows,
                          client=client) for g in groups]
    ders = [g.der for g in groups]
    edi = [melanopic_edi_sum([p[0][k] for p in parts], ders)
           for k in range(len(scene.surfaces))]
    eye_photopic = np.sum([p[1] for p in parts], axis=0)
    eye_edi = (melanopic_edi_sum([p[1] for p in parts], ders) if scene.observers
               else np.zeros(0))
    stats = [surface_stats(e, s.surface.weights, name=s.name, area_m2=s.surface.area_m2)
             for s, e in zip(scene.surfaces, edi)]
    observers = [ObserverEDI(o.name, o.position_m, o.view, float(eye_photopic[k]),
                             float(eye_edi[k])) for k, o in enumerate(scene.observers)]
    how = (f"{len(groups)} spectra: each group of luminaires computed on its own"
           if len(groups) > 1 else "one spectrum: EDI = its DER x the photopic illuminance")
    notes = [how] + ([NEUTRAL_REFLECTANCE_NOTE] if result.interreflections else []) + notes
    return SceneMelanopic(edi, stats, groups, observers, notes,
                          [st.e_avg_lx for st in result.stats])
