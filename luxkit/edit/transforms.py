"""Transforms of one distribution: lumens and watts, rotation, mirroring, symmetry, grids,
absolute and relative photometry, type B <-> type C.

Every function takes a :class:`~luxkit.Distribution` and returns a new one (the
input is never changed), so they chain. A change that is not exact (a value
interpolated, planes averaged, the efficacy changed) is a
:class:`~luxkit.errors.LuxkitWarning` saying by how much; an exact one is silent.

Conventions (:mod:`luxkit.geometry`): C counterclockwise seen from above, C0
along +x, nadir -z. Watts are the luminaire's input power as the file declares
it (:func:`luxkit.photometry.input_watts`: IES line 11, EULUMDAT lamp set 1).

Lumens and watts: :func:`set_lumens` and :func:`scale` multiply the watts by
the same factor as the candela by default (``watts="scale"``: the efficacy
stays, as for the same LED module driven harder or dimmed along its rated
efficacy); ``watts="keep"`` keeps the watts (a new LED binning at the same
drive current) and warns that the efficacy changed, with both values. A
rescale that silently keeps the watts is how 79 lm/W became 42.7 lm/W.
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np

from .._checks import check_number
from ..composite import absolute_form, model_rows, rotate_c
from ..distribution import Distribution, LampSet
from ..errors import InputError, LuxkitWarning
from ..geometry import direction_from_type_b
from ..photometry import (efficacy_lm_per_w, input_watts, luminous_flux, output_ratios,
                          rescale)
from ..resample import planes, resample_to_c, symmetry_deviation

__all__ = ["scale", "set_lumens", "set_lamp_lumens", "set_watts", "rotate", "mirror",
           "symmetrise", "regrid", "to_absolute", "to_relative", "to_type", "WATTS_POLICIES",
           "MIRROR_PLANES", "symmetry_deviation", "absolute_form"]

#: What :func:`set_lumens` and :func:`scale` do with the watts.
WATTS_POLICIES = ("scale", "keep")
#: :func:`mirror` planes: the vertical plane through C0-C180 (y -> -y) or C90-C270 (x -> -x).
MIRROR_PLANES = {"c0": "the C0-C180 plane", "c90": "the C90-C270 plane"}
#: Relative flux change below which a transform counts as exact (float rounding).
EXACT_TOL = 1e-9


def _note(message: str) -> None:
    warnings.warn(message, LuxkitWarning, stacklevel=3)


# ---------------------------------------------------------------------------
# lumens and watts
# ---------------------------------------------------------------------------

def _with_watts(dist: Distribution, watts: float | None) -> Distribution:
    """``dist`` declaring ``watts`` (IES line 11 / EULUMDAT lamp set 1 / TM-33 InputWattage)."""
    meta = replace(dist.meta)
    if meta.format != "ldt":
        meta.input_watts = watts
    if meta.lamps:
        lamps = list(meta.lamps)
        lamps[0] = replace(lamps[0], watts=watts)
        meta.lamps = lamps
    elif watts is not None:
        meta.lamps = [LampSet(1, None, watts)]
    return replace(dist, meta=meta)


def _after_scaling(before: Distribution, after: Distribution, ratio: float, watts: str
                   ) -> Distribution:
    if watts not in WATTS_POLICIES:
        raise InputError(f"watts must be one of {', '.join(WATTS_POLICIES)}, found {watts!r}")
    w = input_watts(before)
    if w is None:
        return after
    if watts == "scale":
        return _with_watts(after, w * ratio)
    old, new = efficacy_lm_per_w(before), efficacy_lm_per_w(after)
    if old is not None and new is not None and abs(new - old) > 1e-9 * old:
        _note(f"the watts are kept at {w:g} W: the efficacy changes from {old:.4g} to "
              f"{new:.4g} lm/W (watts='scale' keeps it)")
    return after


def scale(dist: Distribution, factor: float, *, watts: str = "scale") -> Distribution:
    """Every candela times ``factor``; for relative photometry the rated lamp flux too.

    The flux scales by ``factor`` exactly (the model is linear in the values).
    ``watts`` as for :func:`set_lumens`.

    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]])
    >>> float(scale(d, 3.0).intensity(0.0, 45.0))
    30.0
    """
    k = check_number(factor, "factor", low=0.0, low_open=True)
    return _after_scaling(dist, dist.scaled(k), k, watts)


def set_lumens(dist: Distribution, flux_lm: float, *, watts: str = "scale") -> Distribution:
    """The distribution scaled to a luminaire flux of ``flux_lm`` (the exact integral).

    Parameters
    ----------
    dist : Distribution
    flux_lm : float
        The new luminaire flux, lm (> 0).
    watts : {"scale", "keep"}
        ``"scale"`` (default): the watts take the same factor, the efficacy is
        unchanged; ``"keep"``: the watts stay and a warning gives the old and
        new efficacy.

    Examples
    --------
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]])
    >>> round(luminous_flux(set_lumens(d, 1000.0)), 9)
    1000.0
    """
    target = check_number(flux_lm, "flux_lm", low=0.0, low_open=True)
    now = luminous_flux(dist)
    if not now > 0:
        raise InputError("cannot set the lumens of a distribution that emits no light")
    return _after_scaling(dist, rescale(dist, luminaire_flux_lm=target), target / now, watts)


def set_lamp_lumens(dist: Distribution, flux_lm: float, *, watts: str = "scale"
                    ) -> Distribution:
    """Relative photometry with lamps of total rated flux ``flux_lm``: every candela and
    the rated lamp flux scale together (LOR unchanged); ``watts`` as for :func:`set_lumens`."""
    target = check_number(flux_lm, "flux_lm", low=0.0, low_open=True)
    rated = dist.lamp_flux_lm
    if rated is None or not rated > 0:
        raise InputError("setting the lamp lumens needs relative photometry (a rated lamp "
                         "flux); this distribution is absolute: set the lumens instead")
    return _after_scaling(dist, rescale(dist, lamp_flux_lm=target), target / rated, watts)


def set_watts(dist: Distribution, watts_w: float) -> Distribution:
    """The distribution declaring an input power of ``watts_w`` W (the candela unchanged).

    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]])
    >>> input_watts(set_watts(d, 12.5))
    12.5
    """
    w = check_number(watts_w, "watts_w", low=0.0, low_open=True)
    return _with_watts(dist, w)


# ---------------------------------------------------------------------------
# rotation, mirroring, symmetry
# ---------------------------------------------------------------------------

def _require_c(dist: Distribution, what: str) -> None:
    if dist.photometric_type != "C":
        raise InputError(f"{what} needs type C photometry, found type {dist.photometric_type} "
                         "(resample it first: to_type(dist, 'C'))")


def _keys(dist: Distribution) -> np.ndarray:
    return np.array(sorted({round(float(np.mod(c, 360.0)), 6) % 360.0 for c in dist.h_deg}))


def _key_set(angles) -> np.ndarray:
    return np.array(sorted({round(float(np.mod(c, 360.0)), 6) % 360.0 for c in angles}))


def _full_set(dist: Distribution, targets: np.ndarray, sources: np.ndarray | None = None,
              meta=None) -> Distribution:
    """Type C, symmetry none: planes ``targets`` (in [0, 360), sorted) + the 360 closure,
    each the model's plane at ``sources`` (default the same angles; stored planes are
    copied); warns when a plane had to be interpolated."""
    src = targets if sources is None else sources
    new = sorted(set(_key_set(src).tolist()) - set(_keys(dist).tolist()))
    if new:
        _note(f"{len(new)} C plane(s) not in the file ({', '.join(f'{c:g}' for c in new[:6])}"
              f"{', ...' if len(new) > 6 else ''}) taken from the model (linear in C)")
    rows = model_rows(dist, src)
    return Distribution("C", "none", np.concatenate([targets, [360.0]]), dist.v_stored_deg,
                        np.concatenate([rows, rows[:1]], axis=0),
                        candela_factor=dist.candela_factor,
                        operating_factor=dist.operating_factor, scale=dist.scale,
                        meta=replace(dist.meta) if meta is None else meta,
                        warnings=dist.warnings)


def _compressed(full: Distribution, symmetry: str, like: Distribution) -> Distribution:
    """``full`` stored with ``symmetry`` (planes copied), keeping ``like``'s 360 convention."""
    keep_360 = like.symmetry != "none" or like.h_stored_deg[-1] >= 360.0 - 1e-9
    p = planes(full, symmetry, close_360=keep_360)
    return replace(full, symmetry=p.symmetry, h_stored_deg=p.h_deg, values_stored=p.values)


def rotate(dist: Distribution, angle_deg: float) -> Distribution:
    """The C planes turned by ``angle_deg`` about the vertical axis (C0 moves to C angle).

    See :func:`luxkit.composite.rotate_c`: stored planes are copied, so four turns
    of 90 degrees on a 90-degree-closed grid are the identity bit for bit; a
    plane new to the grid (a turn that is not a multiple of the C step) comes
    from the model, with a warning.

    >>> d = Distribution.from_arrays([0.0, 90.0, 180.0], [0.0, 90.0],
    ...                              [[1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    >>> r = rotate(d, 90.0)
    >>> r.symmetry, float(r.intensity(90.0, 90.0)), float(r.intensity(180.0, 90.0))
    ('bilateral-c90', 1.0, 2.0)
    """
    _require_c(dist, "rotating the C planes")
    a = check_number(angle_deg, "angle_deg")
    keys = _keys(dist)
    shifted = {round(float(np.mod(c + a, 360.0)), 6) % 360.0 for c in keys}
    missing = sorted({round(float(np.mod(c - a, 360.0)), 6) % 360.0 for c in keys}
                     - set(keys.tolist()))
    if missing and dist.symmetry != "rotational" and shifted != set(keys.tolist()):
        _note(f"a turn of {a:g} deg is not a multiple of the C planes' spacing: "
              f"{len(missing)} plane(s) taken from the model (linear in C)")
    return rotate_c(dist, a)


def _mirror_c(c: np.ndarray, plane: str) -> np.ndarray:
    return -c if plane == "c0" else 180.0 - c


def mirror(dist: Distribution, plane: str) -> Distribution:
    """The distribution mirrored in a vertical plane: ``"c0"`` (through C0-C180:
    ``I'(C) = I(-C)``) or ``"c90"`` (through C90-C270: ``I'(C) = I(180 - C)``).

    Mirrors keep every type C symmetry; stored planes are copied, so mirroring
    twice is the identity bit for bit.

    >>> d = Distribution.from_arrays([0.0, 90.0, 180.0, 270.0, 360.0], [0.0, 90.0],
    ...                              [[1.0, 1.0], [2.0, 2.0], [3.0, 3.0], [4.0, 4.0], [1.0, 1.0]])
    >>> mirror(d, "c0").values_stored[:, 1].tolist()
    [1.0, 4.0, 3.0, 2.0, 1.0]
    """
    _require_c(dist, "mirroring")
    if plane not in MIRROR_PLANES:
        raise InputError(f"plane must be one of {', '.join(MIRROR_PLANES)}, found {plane!r}")
    if dist.symmetry == "rotational":
        return dist
    keys = _keys(dist)
    targets = _key_set(np.concatenate([keys, _mirror_c(keys, plane)]))
    out = _full_set(dist, targets, np.mod(_mirror_c(targets, plane), 360.0),
                    meta=_mirrored_meta(dist, plane))
    return _compressed(out, dist.symmetry, dist)


def _mirrored_meta(dist: Distribution, plane: str):
    meta = replace(dist.meta)
    h = meta.luminous_heights_m
    if h is not None:  # C0, C90, C180, C270
        meta.luminous_heights_m = (h[0], h[3], h[2], h[1]) if plane == "c0" else \
            (h[2], h[1], h[0], h[3])
    return meta


#: The mirror images (in C) that generate each type C symmetry.
_MIRRORS = {"quadrant": (lambda c: -c, lambda c: 180.0 - c, lambda c: 180.0 + c),
            "bilateral-c0": (lambda c: -c,), "bilateral-c90": (lambda c: 180.0 - c,),
            "rotational": (), "none": ()}


#: The symmetries each stored symmetry already has.
_IMPLIED = {"rotational": ("rotational", "quadrant", "bilateral-c0", "bilateral-c90"),
            "quadrant": ("quadrant", "bilateral-c0", "bilateral-c90"),
            "bilateral-c0": ("bilateral-c0",), "bilateral-c90": ("bilateral-c90",),
            "lateral": ("lateral",)}


def symmetrise(dist: Distribution, symmetry: str, *, tol: float = 1e-6) -> Distribution:
    """The distribution made ``symmetry`` by averaging each plane with its mirror images.

    A distribution that is not symmetric within ``tol`` gets a warning with the
    largest deviation (per cent of the maximum); the flux of the average equals
    the flux of the source (mirror images carry equal flux).

    Parameters
    ----------
    dist : Distribution
    symmetry : str
        Type C: ``rotational``, ``quadrant``, ``bilateral-c0``, ``bilateral-c90``;
        types A/B: ``lateral``.
    tol : float
        Largest difference (relative to the maximum) that counts as already
        symmetric: within it the planes are copied and nothing changes.

    Returns
    -------
    Distribution

    Examples
    --------
    >>> d = Distribution.from_arrays([0.0, 90.0, 180.0], [0.0, 90.0],
    ...                              [[1.0, 1.0], [2.0, 2.0], [1.0, 1.0]])
    >>> symmetrise(d, "quadrant").h_stored_deg.tolist()
    [0.0, 90.0]
    """
    if symmetry in _IMPLIED.get(dist.symmetry, ()):
        return dist  # already that symmetric by its angle set: nothing to average
    if dist.photometric_type != "C":
        p = planes(dist, symmetry, close_360=False)
    else:
        if symmetry not in _MIRRORS or symmetry == "none":
            raise InputError(f"symmetry must be one of rotational, quadrant, bilateral-c0, "
                             f"bilateral-c90 for type C, found {symmetry!r}")
        keys = _keys(dist)
        images = [keys] + [f(keys) for f in _MIRRORS[symmetry]]
        full = _full_set(dist, _key_set(np.concatenate(images))) if len(images) > 1 else dist
        p = planes(full, symmetry, close_360=False, tol=tol)
        dist = full
    if p.deviation > tol:
        _note(f"symmetrised to {symmetry} by averaging: the planes differed by up to "
              f"{100 * p.deviation:.3g} % of the maximum")
    return replace(dist, symmetry=p.symmetry, h_stored_deg=p.h_deg, v_stored_deg=p.v_deg,
                   values_stored=p.values)


# ---------------------------------------------------------------------------
# grids and photometric types
# ---------------------------------------------------------------------------

def _axis(lo: float, hi: float, step: float | None, stored: np.ndarray, what: str
          ) -> np.ndarray:
    if step is None:
        return stored
    s = check_number(step, what, low=0.0, low_open=True)
    span = hi - lo
    if span <= 0:
        return stored
    n = span / s
    if abs(n - round(n)) > 1e-9:
        raise InputError(f"{what} must divide the stored range {lo:g}..{hi:g} deg, found "
                         f"{s:g}")
    return np.linspace(lo, hi, int(round(n)) + 1)


def regrid(dist: Distribution, *, c_step_deg: float | None = None,
           gamma_step_deg: float | None = None) -> Distribution:
    """The distribution on new regular angle steps over its stored ranges (symmetry kept).

    Each new node takes the model's value there (in stored units): a grid that
    holds every stored angle (a refinement) keeps the model -- and so the flux --
    exactly, since the bilinear model is bilinear in every cell of a finer grid.
    A coarser grid changes the model; the flux change is then a warning. Types
    A/B: the steps apply to H and V.

    >>> g = np.arange(0.0, 91.0, 10.0)
    >>> d = Distribution.from_arrays([0.0], g, 100 * np.cos(np.radians(g))[None, :])
    >>> r = regrid(d, gamma_step_deg=5.0)
    >>> len(r.v_stored_deg), abs(luminous_flux(r) / luminous_flux(d) - 1) < 1e-12
    (19, True)
    """
    h, v = dist.h_stored_deg, dist.v_stored_deg
    if dist.symmetry == "rotational":
        h_new = h
    elif dist.photometric_type == "C" and dist.symmetry == "none":
        h_new = _axis(0.0, 360.0, c_step_deg, h, "c_step_deg")
    else:
        h_new = _axis(float(h[0]), float(h[-1]), c_step_deg, h, "c_step_deg")
    v_new = _axis(float(v[0]), float(v[-1]), gamma_step_deg, v, "gamma_step_deg")
    base = dist.in_stored_units()
    if dist.photometric_type == "C":
        rows = model_rows(dist, h_new)
        values = np.array([np.interp(v_new, v, row) for row in rows])
    else:
        values = np.asarray(base.intensity_grid(h_new, v_new), dtype=float)
    out = replace(dist, h_stored_deg=np.asarray(h_new, dtype=float),
                  v_stored_deg=np.asarray(v_new, dtype=float), values_stored=values)
    before, after = luminous_flux(dist), luminous_flux(out)
    if before > 0 and abs(after / before - 1.0) > EXACT_TOL:
        _note(f"regridded: the grid does not hold every stored angle, the flux changed by "
              f"{100 * (after / before - 1):+.4f} % ({before:.6g} -> {after:.6g} lm)")
    return out


def to_type(dist: Distribution, photometric_type: str, *, h_step_deg: float | None = None,
            v_step_deg: float | None = None, flux_tol: float = 2e-4) -> Distribution:
    """The distribution resampled to type ``"C"`` or ``"B"`` (the model at every node).

    Type C: :func:`luxkit.resample.resample_to_c` (C 0..360, gamma 0..180 or 0..90
    when nothing goes up). Type B: H -90..90 (-180..180 when light goes up) and V
    -90..90, steps 2.5, 1 then 0.5 degrees until the flux agrees within
    ``flux_tol``. The flux change is a warning when above 1e-9.

    >>> d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 100.0]])
    >>> b = to_type(d, "B")
    >>> b.photometric_type, float(b.intensity(0.0, 30.0))
    ('B', 100.0)
    """
    t = str(photometric_type).upper()
    if t not in ("B", "C"):
        raise InputError(f"photometric_type must be 'B' or 'C', found {photometric_type!r}")
    if dist.photometric_type == t:
        return dist
    if t == "C":
        r = resample_to_c(dist, c_step_deg=h_step_deg, gamma_step_deg=v_step_deg,
                          flux_tol=flux_tol)
        out, change, grid = r.dist, r.flux_change, r.grid_text
    else:
        out, change, grid = _to_type_b(dist, h_step_deg, v_step_deg, flux_tol)
    if abs(change) > EXACT_TOL:
        _note(f"resampled to type {t} ({grid}): the flux changed by {100 * change:+.4f} %")
    return out


def _to_type_b(dist: Distribution, h_step, v_step, flux_tol):
    base = dist.in_stored_units()
    up = _emits_up(dist)
    grids = ((h_step or 2.5, v_step or 2.5),) if (h_step or v_step) else \
        ((2.5, 2.5), (1.0, 1.0), (0.5, 0.5))
    source = luminous_flux(dist)
    best = None
    for hs, vs in grids:
        h = _axis(-180.0 if up else -90.0, 180.0 if up else 90.0, hs, np.array([0.0]), "h step")
        v = _axis(-90.0, 90.0, vs, np.array([0.0]), "v step")
        hh, vv = np.meshgrid(h, v, indexing="ij")
        vals = np.asarray(base.intensity_at(direction_from_type_b(hh, vv)), dtype=float)
        vals = np.where(np.isfinite(vals), vals, 0.0)
        out = Distribution("B", "none", h, v, vals, candela_factor=dist.candela_factor,
                           operating_factor=dist.operating_factor, scale=dist.scale,
                           meta=replace(dist.meta), warnings=dist.warnings)
        change = luminous_flux(out) / source - 1.0 if source > 0 else 0.0
        best = (out, change, f"H every {hs:g} deg, V every {vs:g} deg")
        if abs(change) <= flux_tol:
            break
    assert best is not None
    return best


def _emits_up(dist: Distribution) -> bool:
    """True when any flux goes above the horizon (exact upward flux > 0)."""
    return output_ratios(dist).up_lm > 0


# ---------------------------------------------------------------------------
# absolute and relative photometry
# ---------------------------------------------------------------------------

def to_absolute(dist: Distribution) -> Distribution:
    """Relative photometry (candela at a rated lamp flux) as absolute photometry.

    The candela stay the same; the rated lamp flux is dropped (IES lumens per
    lamp -1; EULUMDAT a negative lamp count, 26c = the luminaire flux, LORL
    100 %). Absolute input is returned unchanged.

    >>> from luxkit.distribution import Metadata
    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]],
    ...                              meta=Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 500.0)]))
    >>> a = to_absolute(d)
    >>> a.is_absolute, float(a.intensity(0.0, 45.0))
    (True, 10.0)
    """
    return dist if dist.is_absolute else absolute_form(dist)


def to_relative(dist: Distribution, lamp_flux_lm: float | None = None) -> Distribution:
    """Absolute photometry as relative photometry at a rated lamp flux.

    ``lamp_flux_lm`` (default: the luminaire's own flux, so LOR = 100 %) becomes
    the rated flux of lamp set 1; the candela stay the same. Relative input is
    returned unchanged unless ``lamp_flux_lm`` asks for another rating (then the
    candela stay and LOR changes).

    >>> d = Distribution.from_arrays([0.0], [0.0, 180.0], [[10.0, 10.0]])
    >>> r = to_relative(d)
    >>> round(r.lamp_flux_lm, 6), float(r.intensity(0.0, 45.0))
    (125.663706, 10.0)
    """
    flux = luminous_flux(dist.with_ballast(False))
    rated = flux if lamp_flux_lm is None else check_number(lamp_flux_lm, "lamp_flux_lm",
                                                           low=0.0, low_open=True)
    if not rated > 0:
        raise InputError("cannot make relative photometry of a distribution that emits no "
                         "light (give lamp_flux_lm)")
    if not dist.is_absolute and lamp_flux_lm is None:
        return dist
    meta = replace(dist.meta)
    lamps = list(meta.lamps) or [LampSet(1, None, input_watts(dist))]
    first = lamps[0]
    count = abs(first.count) or 1
    lamps[0] = replace(first, count=count, flux_lm=rated)
    meta.lamps = lamps
    if meta.format == "ldt":
        meta.luminaire_flux_lm = None
        meta.lorl_pct = 100.0 * flux / rated
        cfli = meta.conversion_factor or 1.0
        factor = rated / 1000.0 * cfli
        values = dist.values_stored * (dist.candela_factor / factor)
    else:
        meta.lumens_per_lamp = rated / count
        factor, values = dist.candela_factor, dist.values_stored
    return replace(dist, values_stored=values, candela_factor=factor, meta=meta)
