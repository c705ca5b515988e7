"""Beam (50 %) and field (10 %) angles per plane through the beam axis.

Two definitions (:data:`BEAM_DEFINITIONS`): the IES one (50 % / 10 % of the
**maximum** intensity in the plane, IES RP-16 "beam angle" / "field angle") and
the CIE one (50 % / 10 % of the **centre-beam** intensity on the photometric
axis, CIE S 017:2020 ILV 17-27-077). Crossings are interpolated linearly
between the samples of the intensity model of
:class:`~luxkit.distribution.Distribution`; the search runs once per call,
vectorised over the planes in numpy for ordinary files (so ``luxkit info``
never imports numba), as a numba-compiled loop for very large grids or once
numba is loaded (:data:`NUMPY_MAX_SAMPLES`); both give the same bits.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from .. import _jit
from .._checks import check_angles
from ..jsonable import floats_or_none
from ..distribution import Distribution, require_distribution
from ..errors import InputError
from ._engine import grid_cache

__all__ = ["BEAM_DEFINITIONS", "FULL_CIRCLE_DEG", "BeamAngles", "beam_angles", "PlaneProfiles", "plane_profiles",
           "beam_from_profiles"]


@dataclass(frozen=True)
class BeamAngles:
    """Beam and field angles (full angles, degrees) per plane through the beam axis.

    Attributes
    ----------
    planes : tuple of str
        Plane names, e.g. ``"C0-C180"`` (type C and B) or ``"H=0"``/``"V=0"``
        (type A, whose axis is +x).
    beam_deg, field_deg : (n,) float
        Full angles between the crossings of 50 % and 10 % of the reference
        intensity (NaN where the plane has no light).
    definition : str
        ``"IES"`` (reference = maximum in the plane; the search starts at that
        maximum) or ``"CIE"`` (reference = centre-beam intensity on the axis).
    """

    planes: tuple[str, ...]
    beam_deg: np.ndarray
    field_deg: np.ndarray
    definition: str

    def as_dict(self) -> dict[str, dict[str, float | None]]:
        """``{plane: {"beam_deg": ..., "field_deg": ...}}`` with None for NaN."""
        return {p: {"beam_deg": x, "field_deg": y}
                for p, x, y in zip(self.planes, floats_or_none(self.beam_deg),
                                   floats_or_none(self.field_deg))}



#: Definitions of :func:`beam_angles`: reference intensity ("max" or "centre").
BEAM_DEFINITIONS = {"IES": "max", "CIE": "centre"}


class PlaneProfiles(NamedTuple):
    """The model along the planes through the beam axis, for the beam search.

    ``profiles[k]`` runs over ``theta_deg`` (negative: the opposite half plane);
    the search starts at ``centre_index``, the sample on the axis, whose model
    value is ``centre_cd``.
    """

    names: tuple[str, ...]
    theta_deg: np.ndarray
    profiles: np.ndarray
    centre_index: int
    centre_cd: float


def plane_profiles(dist: Distribution, planes_deg: npt.ArrayLike | None = None) -> PlaneProfiles:
    """The profiles :func:`beam_angles` searches (default planes or ``planes_deg``, type C)."""
    if dist.photometric_type == "C":
        planes = None if planes_deg is None else np.mod(check_angles(planes_deg, "planes_deg"),
                                                         180.0)
        return _profiles_c(dist, planes)
    return _profiles_ab(dist)


def _profiles_c(dist: Distribution, planes: np.ndarray | None) -> PlaneProfiles:
    """Type C: each plane C is the profile of C+180 (gamma reversed, as -gamma) then of C.

    The plane set and the theta axis are cached per instance, the C search by
    :meth:`Distribution.plane_rows`; the candela are gathered on every call.
    """
    key = ("beam-planes", None if planes is None else planes.tobytes())
    cache = grid_cache(dist)
    setup = cache.get(key)
    if setup is None:
        setup = cache[key] = _plane_setup(dist, planes)
    names, theta, right, left = setup
    nv = len(dist.v_deg)
    prof = np.empty((len(names), 2 * nv))
    prof[:, nv:] = dist.plane_rows(right)
    prof[:, :nv] = dist.plane_rows(left)[:, ::-1]
    # the model's single value on the axis (intensity(0, 0): the pole value)
    return PlaneProfiles(names, theta, prof, nv, dist.pole_values_cd[0])


def _profiles_ab(dist: Distribution) -> PlaneProfiles:
    """Types A and B: the two principal planes through the axis (B: -z, A: +x)."""
    nodes = np.concatenate([dist.v_deg, dist.h_deg, 180.0 - dist.v_deg, -180.0 - dist.v_deg])
    # a node on each side of every native angle keeps the model's steps (where the
    # data stop) sharp; between them the profile is sampled every 0.25 deg
    grid = np.concatenate([nodes - 1e-7, nodes + 1e-7, np.arange(-180.0, 180.25, 0.25)])
    theta = np.unique(np.round(grid[(grid >= -180.0) & (grid <= 180.0)], 9))
    r = np.radians(theta)
    s, c, z = np.sin(r), np.cos(r), np.zeros_like(r)
    if dist.photometric_type == "B":
        dirs = np.stack([np.stack([s, z, -c], -1), np.stack([z, s, -c], -1)])
        names: tuple[str, ...] = ("C0-C180", "C90-C270")
    else:
        dirs = np.stack([np.stack([c, z, s], -1), np.stack([c, s, z], -1)])
        names = ("H=0", "V=0")
    prof = dist.intensity_at(dirs)
    centre = float(dist.intensity_native(0.0, 0.0))
    start = int(np.searchsorted(theta, 0.0))
    return PlaneProfiles(names, theta, prof, start, centre)


def _plane_setup(dist: Distribution, planes: np.ndarray | None
                 ) -> tuple[tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]:
    """Type C plane set (default or given, folded into [0, 180)), theta axis, C angles."""
    if planes is None:
        planes = np.unique(np.round(np.mod(dist.h_stored_deg, 180.0), 9))
        if dist.symmetry == "rotational":
            planes = np.array([0.0])
        else:
            planes = np.unique(np.concatenate([planes, [0.0, 90.0]]))
    v = dist.v_deg
    theta = np.concatenate([-v[::-1], v])
    theta.setflags(write=False)
    names = _plane_names(tuple(planes.tolist()))
    opposite = planes + 180.0
    for a in (planes, opposite):  # read-only: plane_rows finds its indices by identity
        a.setflags(write=False)
    return names, theta, planes, opposite


@lru_cache(maxsize=32)
def _plane_names(planes: tuple[float, ...]) -> tuple[str, ...]:
    return tuple(f"C{p:g}-C{p + 180:g}" for p in planes)


def beam_angles(dist: Distribution, *, definition: str = "IES",
                planes_deg: npt.ArrayLike | None = None) -> BeamAngles:
    """Beam (50 %) and field (10 %) angles per plane, as full angles in degrees.

    Parameters
    ----------
    dist : Distribution
    definition : {"IES", "CIE"}
        IES: 50 %/10 % of the **maximum** intensity in the plane, searched
        outwards from that maximum (a batwing whose centre stays above 50 %
        gets the full width; a mostly-upward luminaire gets the width of its
        upward beam, the maximum being there). CIE (S 017, ILV 17-27-077): 50 %/10 % of the
        **centre-beam** intensity (on the photometric axis), searched outwards
        from the axis.
    planes_deg : array_like, optional
        Type C only: the C angles of the planes (each plane is C .. C+180).
        Default: every stored plane folded into [0, 180) (plus 0 and 90 for
        symmetric files). Types B and A always give the two principal planes
        through their axis (type B: C0-C180 and C90-C270; type A: the vertical
        plane ``"H=0"`` and the horizontal plane ``"V=0"`` through +x).

    Returns
    -------
    BeamAngles
        The crossing angle is the model's (linear between samples).

    Examples
    --------
    >>> import numpy as np
    >>> from luxkit.distribution import Distribution
    >>> g = np.arange(0.0, 91.0, 1.0)
    >>> d = Distribution.from_arrays([0.0], g, [np.cos(np.radians(g))])
    >>> round(float(beam_angles(d).beam_deg[0]), 3)
    120.0
    """
    require_distribution(dist)
    try:
        BEAM_DEFINITIONS[definition]
    except (KeyError, TypeError):
        raise InputError(f"definition must be one of {', '.join(map(repr, BEAM_DEFINITIONS))}; "
                         f"found {definition!r}") from None
    if planes_deg is not None and dist.photometric_type != "C":
        raise InputError("planes_deg applies to type C distributions only")
    return beam_from_profiles(plane_profiles(dist, planes_deg), (definition,))[0]


def beam_from_profiles(profiles: PlaneProfiles, definitions: tuple[str, ...]) -> list[BeamAngles]:
    """Beam angles for several definitions from one set of plane profiles.

    One pass (:func:`_beam_pass`) per call: for every definition
    and plane it finds the reference and the start of the search, walks
    outwards to the first samples below 50 % and 10 % and interpolates the
    crossings linearly between the samples. Where a side has no sample below
    the threshold, its end of the angle range stands in; NaN never counts as
    below.
    """
    names, theta, prof, centre_idx, centre = profiles
    modes = np.array([0 if BEAM_DEFINITIONS[d] == "max" else 1 for d in definitions],
                     dtype=np.intp)
    prof = np.ascontiguousarray(prof, dtype=np.float64)
    full = np.empty((len(definitions), 2, prof.shape[0]))
    # IES: the search starts at each plane's first maximum (a NaN counts as one)
    first_max = (prof.argmax(axis=1) if modes.min() == 0
                 else np.zeros(prof.shape[0], dtype=np.intp))
    prof, theta, shift = _around_the_circle(prof, np.asarray(theta, dtype=np.float64))
    _beam_pass(prof.size)(prof, np.ascontiguousarray(theta, dtype=np.float64), modes,
                          (first_max + shift).astype(np.intp, copy=False),
                          int(centre_idx) + shift, float(centre), full)
    np.minimum(full, FULL_CIRCLE_DEG, out=full)  # NaN stays NaN
    return [BeamAngles(tuple(names), full[i, 0], full[i, 1], d)
            for i, d in enumerate(definitions)]


#: The largest beam or field angle: the whole plane (a lobe that never falls to 50 % / 10 %).
FULL_CIRCLE_DEG = 360.0


def _around_the_circle(prof: np.ndarray, theta: np.ndarray
                       ) -> tuple[np.ndarray, np.ndarray, int]:
    """Profiles that close on themselves, continued once around the circle each way.

    A plane through the axis is a full circle: where the profile runs from
    theta -180 to +180 (type C through gamma 180, the zenith; types A/B), its
    two ends are one direction, and a beam about that direction (an up-light's,
    whose maximum is at the zenith) lies across the ends. Appending the profile
    shifted by -360 and +360 deg (the shared end sample once) lets the walk go
    on through the end instead of stopping there with half the width; the
    sample indices move by the returned ``shift``. Open profiles (a file that
    stops at gamma 90) are returned as they are (``shift`` 0).
    """
    m = prof.shape[1]
    if m < 2 or not (abs(theta[0] + 180.0) < 1e-9 and abs(theta[-1] - 180.0) < 1e-9):
        return prof, theta, 0
    ext_prof = np.ascontiguousarray(np.concatenate([prof[:, :-1], prof, prof[:, 1:]], axis=1))
    ext_theta = np.concatenate([theta[:-1] - 360.0, theta, theta[1:] + 360.0])
    return ext_prof, ext_theta, m - 1


def _beam_walk(prof, theta, modes, first_max, centre_idx, centre, out) -> None:
    """The crossings of every definition and plane, vectorised over the planes.

    For each plane the walk starts at sample ``s`` (the plane's first maximum
    or the axis) and takes, on each side, the first sample below the
    threshold (NaN is never below). The 10 % walk may start where the 50 %
    one stopped, as every sample before that is at or above the 50 %
    threshold, so both are the first sample below their threshold from
    ``s``: found by one search per side in the sorted flat indices of the
    samples below. The crossing is interpolated linearly towards the previous
    sample, ``t`` clipped to [0, 1] (NaN kept); a side with no sample below
    takes its end of the angle range; a threshold that is not positive gives NaN.
    """
    n, m = prof.shape
    n_def = len(modes)
    # one row per (definition, fraction, plane), all searched together
    start = np.empty((n_def, n), dtype=np.intp)
    ref = np.empty((n_def, n))
    for d, mode in enumerate(modes.tolist()):
        if mode == 0:
            start[d] = first_max
            ref[d] = prof[np.arange(n), first_max]
        else:
            start[d] = centre_idx
            ref[d] = centre
    thr = (np.array([0.5, 0.1])[None, :, None] * ref[:, None, :]).reshape(-1)
    start = np.repeat(start[:, None, :], 2, axis=1).reshape(-1)
    plane = np.tile(np.arange(n), 2 * n_def)
    below = np.flatnonzero(prof[None, :, :] < thr.reshape(2 * n_def, n, 1))
    if below.size == 0:
        below = np.array([-1])  # a sentinel no row owns
    row_start = np.arange(len(thr)) * m
    # towards +theta: the first sample below after s
    at = np.searchsorted(below, row_start + start + 1)
    k = below[np.minimum(at, below.size - 1)] - row_start
    has = (at < below.size) & (k < m)
    k = np.where(has, k, m - 1)
    hi = np.where(has, _crossing(theta, prof, plane, np.maximum(k - 1, 0), k, thr), theta[m - 1])
    # towards -theta: the last sample below before s
    at = np.searchsorted(below, row_start + start) - 1
    k = below[np.maximum(at, 0)] - row_start
    has = (at >= 0) & (k >= 0)
    k = np.where(has, k, 0)
    lo = np.where(has, _crossing(theta, prof, plane, np.minimum(k + 1, m - 1), k, thr), theta[0])
    out[...] = np.where(thr > 0, hi - lo, np.nan).reshape(n_def, 2, n)


def _crossing(theta, prof, planes, inside, outside, thr):
    """Where the model falls through ``thr`` between the samples ``inside`` (at or
    above) and ``outside`` (below), per plane: theta_in + t (theta_out - theta_in)."""
    p_in = prof[planes, inside]
    den = p_in - prof[planes, outside]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(den > 0, (p_in - thr) / np.where(den > 0, den, 1.0), 0.0)
    t = np.where(np.isnan(t), t, np.where(t > 0.0, np.minimum(t, 1.0), 0.0))
    return theta[inside] + t * (theta[outside] - theta[inside])


def _beam_widths(prof, theta, modes, first_max, centre_idx, centre, out):  # pragma: no cover (numba)
    n, m = prof.shape
    for d in range(len(modes)):
        for i in range(n):
            if modes[d] == 0:
                s = first_max[i]
                ref = prof[i, s]
            else:
                s = centre_idx
                ref = centre
            up0 = s + 1  # where the walks start
            dn0 = s - 1
            for f in range(2):
                frac = 0.5 if f == 0 else 0.1
                thr = frac * ref
                # towards +theta: the first sample below, then the crossing
                has = False
                k = m - 1
                for kk in range(up0, m):
                    if prof[i, kk] < thr:
                        k = kk
                        has = True
                        break
                # every sample before it is >= the 50 % threshold >= the 10 % one
                # (ref >= 0): the 10 % walk goes on from there
                if ref >= 0.0:
                    up0 = k if has else m
                k0 = k - 1 if k >= 1 else 0
                p0 = prof[i, k0]
                p1 = prof[i, k]
                den = p0 - p1
                t = (p0 - thr) / den if den > 0 else 0.0
                if not np.isnan(t):  # np.clip(t, 0, 1): NaN stays, -0.0 becomes 0.0
                    t = min(t, 1.0) if t > 0.0 else 0.0
                hi = theta[k0] + t * (theta[k] - theta[k0]) if has else theta[m - 1]
                # towards -theta
                has = False
                k = 0
                for kk in range(dn0, -1, -1):
                    if prof[i, kk] < thr:
                        k = kk
                        has = True
                        break
                if ref >= 0.0:
                    dn0 = k if has else -1
                k1 = k + 1 if k + 1 < m else m - 1
                p1 = prof[i, k1]
                p0 = prof[i, k]
                den = p1 - p0
                t = (p1 - thr) / den if den > 0 else 0.0
                if not np.isnan(t):
                    t = min(t, 1.0) if t > 0.0 else 0.0
                lo = theta[k1] - t * (theta[k1] - theta[k]) if has else theta[0]
                out[d, f, i] = hi - lo if thr > 0 else np.nan


#: Profiles of at most this many samples are walked in numpy (:func:`_beam_walk`) unless
#: numba is already loaded: importing numba and loading the cached kernel takes about
#: 0.5 s, the numpy walk over a 1-degree full-sphere file (180 planes x 362 angles) about
#: 0.3 ms, so ``luxkit info`` never waits for numba. Larger grids, and processes that
#: have numba loaded anyway (a scene, a catalogue's thousands of files), take the
#: compiled loop (about 5x faster per call; the same operations, the same result bits).
NUMPY_MAX_SAMPLES = 300_000


def _beam_pass(n_samples: int):
    """The beam walk for profiles of ``n_samples`` (see :data:`NUMPY_MAX_SAMPLES`)."""
    if n_samples <= NUMPY_MAX_SAMPLES and not _jit.numba_loaded():
        return _beam_walk
    return _beam_kernel()


@lru_cache(maxsize=1)
def _beam_kernel():
    """:func:`_beam_widths` compiled by numba (once; cached on disk)."""
    return _jit.njit(_beam_widths)

