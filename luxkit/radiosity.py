"""Diffuse interreflections on triangle meshes (radiosity), with a final gather.

:func:`solve` takes reflecting surfaces (trimesh meshes, each with a diffuse
photopic reflectance rho, one value or one per face) and placed luminaires and
returns a :class:`RadiositySolution`: the patches, their direct and
interreflected illuminance and their exitance (radiosity) B = rho E in lm/m^2,
and :meth:`RadiositySolution.indirect_illuminance` at any points. The method
(docs/radiosity.md gives the reasoning and the measurements):

1. **Patches.** The meshes are split by longest-edge bisection to a target
   size, refined where they are partly hidden inside another surface (a wall
   behind an object against it) and where the direct illuminance varies
   steeply (:mod:`luxkit._patches`). A patch receives and reflects on the side
   its face normal points to; light arriving from behind is absorbed.
2. **Direct light** on each patch: each luminaire's intensity integrated over
   the patch's solid angle (exact Omega; :func:`luxkit.illuminance` at the
   three degree-2 quadrature points, or at sub-triangles of at most
   :data:`FLUX_STERADIANS` next to the luminaire, with shadows), scaled per
   luminaire to the flux of it that reaches the patches: in a closed room the
   patches receive exactly the emitted flux.
3. **Exchange: stochastic shooting with stored ray links.** From every
   reflecting patch K rays leave from uniformly random points of the patch in
   stratified cosine-weighted directions (deterministic hash-based random
   numbers); embree finds the first patch each hits. Each ray is one K-th of
   the patch's form-factor row, so the links are a sparse, unbiased estimate
   of the form factors in O(N K) memory, with exact flux bookkeeping: a shot
   moves a patch's unshot flux along its rays, all of it. Jacobi sweeps shoot
   every patch's unshot flux at once until the unshot flux is below
   ``tolerance`` times the emitted flux (else a warning says the residual).
   So absorbed + escaped + unshot = the flux on the patches, exactly.
4. **Final gather.** The indirect illuminance at a point is
   sum_j F(x -> j) B_j over the patches it sees, with the exact
   point-to-triangle form factor (Lambert's contour integral over the triangle clipped
   to the point's horizon) and one embree visibility ray per pair; a patch up
   close (F > :data:`NEAR_FORM_FACTOR`) is taken over its pieces, each with
   its own visibility and direct light. Each point averages the (slightly
   noisy) patch radiosities of the whole scene instead of taking the nearest
   patch's value. When points x patches exceed :data:`GATHER_PAIRS_MAX` the
   gather casts stratified cosine rays instead (:data:`GATHER_RAYS` per point),
   whose cost does not grow with N, but keeps the hot patches (bright ceiling
   spots) and those up close by form factors.

References
----------
M. F. Cohen, S. E. Chen, J. R. Wallace, D. P. Greenberg, "A progressive
refinement approach to fast radiosity image generation", SIGGRAPH 1988;
P. Bekaert, "Hierarchical and stochastic algorithms for radiosity", 1999
(stochastic Jacobi radiosity); J. H. Lambert (1760) / D. R. Baum, H. E.
Rushmeier, J. M. Winget, "Improving radiosity solutions through the use of
analytically determined form-factors", SIGGRAPH 1989 (point-to-polygon form
factor).
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field
from typing import Callable, NamedTuple

import numpy as np

from . import _patches
from ._radiosity_kernels import kernels
from .errors import InputError, LuxkitWarning
from .geometry import as_points, unit_rows
from .illuminance import SHADOW_OFFSET_M, Occluder, illuminance, luminaire_list
from .photometry import luminous_flux

__all__ = ["Reflector", "RadiositySolution", "solve", "GATHER_PAIRS_MAX", "GATHER_RAYS"]

#: Target patch count when no patch size is given (the reflecting area is cut
#: into about this many patches before refinement).
DEFAULT_PATCHES = 1500

#: Total link rays aimed for; rays per patch = this / patches, a square between 64 and 1024.
LINK_RAY_BUDGET = 1 << 19

#: Above this many (point, patch) pairs the final gather casts rays instead.
GATHER_PAIRS_MAX = 30_000_000

#: Rays per point of the ray-cast final gather (a square: stratified 32 x 32).
GATHER_RAYS = 1024

#: A (point, patch) pair of the final gather with a larger form factor is gathered over
#: the patch's 2**NEAR_SPLITS pieces (see ``_NearPairs``).
NEAR_FORM_FACTOR = 0.02
NEAR_SPLITS = 4

#: The ray gather takes the patches brighter than this many times the mean exitance by
#: form factors (a ceiling above an up-light would be a few rays' noisy hits), the
#: brightest first, for at most HOT_PAIRS (point, patch) pairs.
HOT_EXITANCE = 2.0
HOT_PAIRS = 1_000_000

#: Largest solid angle (sr) a patch may subtend from a luminaire for its direct flux to
#: be the quadrature points' mean (about 3.6 degrees across); nearer patches are
#: integrated over sub-triangles of at most this solid angle.
FLUX_STERADIANS = 0.004

_RAY_CHUNK = 1 << 20


@dataclass(frozen=True, eq=False)
class Reflector:
    """A mesh that reflects light diffusely.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Faces receive and reflect light on the side of their normal (the
        winding); light reaching a face from behind is absorbed.
    reflectance : float or (n_faces,) float
        Diffuse photopic reflectance 0..1, one for the mesh or one per face
        (several materials in one mesh). 0: the mesh absorbs everything (it
        still blocks light).
    name : str

    Examples
    --------
    >>> import trimesh
    >>> r = Reflector(trimesh.creation.box(), 0.5, name="box")
    >>> float(r.reflectance.mean())
    0.5
    """

    mesh: object
    reflectance: object = 0.0
    name: str = ""

    def __post_init__(self):
        import trimesh

        if not isinstance(self.mesh, trimesh.Trimesh):
            raise InputError(f"reflector {self.name!r}: mesh must be a trimesh.Trimesh, found "
                             f"{type(self.mesh).__name__}")
        n = len(self.mesh.faces)
        try:
            rho = np.asarray(self.reflectance, dtype=float)
        except (TypeError, ValueError):
            raise InputError(f"reflector {self.name!r}: reflectance must be a number 0..1 or "
                             f"one per face, found {self.reflectance!r}") from None
        if rho.ndim > 1 or (rho.ndim == 1 and len(rho) != n):
            raise InputError(f"reflector {self.name!r}: reflectance must be one number or one "
                             f"per face ({n}), found shape {rho.shape}")
        bad = ~((rho >= 0) & (rho <= 1))
        if np.any(bad):
            value = rho if rho.ndim == 0 else rho[np.nonzero(bad)[0][0]]
            where = "" if rho.ndim == 0 else f" (face {int(np.nonzero(bad)[0][0])})"
            raise InputError(f"reflector {self.name!r}: reflectance must be in 0..1, found "
                             f"{float(value)!r}{where}")
        object.__setattr__(self, "reflectance", np.broadcast_to(rho, (n,)).copy())


@dataclass(eq=False)
class RadiositySolution:
    """The converged state of :func:`solve`.

    Attributes
    ----------
    triangles : (n, 3, 3) float
        Patch vertices (m).
    normals, centroids : (n, 3) float
    areas_m2, reflectance : (n,) float
    surface_index, face_index : (n,) int
        The input surface and mesh face of each patch.
    direct_lx, indirect_lx : (n,) float
        Patch-average direct and interreflected illuminance (lux). The direct
        part is each luminaire's flux onto the patch over its area, and the
        patches share exactly the flux of each luminaire that reaches them. The
        interreflected part is the stochastic estimate of the exchange (a few
        per cent of noise per patch at the default ray count); use
        :meth:`indirect_illuminance` for values at points.
    exitance_lm_m2 : (n,) float
        Radiosity B = rho (E_direct + E_indirect), lm/m^2.
    iterations : int
        Jacobi sweeps of the exchange.
    residual : float
        Unshot flux left, as a fraction of the emitted flux.
    rays_per_patch : int
    emitted_lm, direct_lm, absorbed_lm, escaped_lm : float
        Luminaire flux; flux landing directly on the patches (the emitted flux
        in a closed room); flux absorbed by the patches (front and back); flux
        leaving the scene after at least one reflection. absorbed + escaped +
        the unshot rest = direct_lm, to rounding.
    seconds : float
        Wall time of :func:`solve`.
    surface_names : tuple of str
    warnings : list of str
        What makes the numbers doubtful (each also issued as a
        :class:`~luxkit.LuxkitWarning`): an exchange stopped at
        ``max_iterations`` with more than ``tolerance`` of the flux unshot.
    """

    triangles: np.ndarray
    normals: np.ndarray
    centroids: np.ndarray
    areas_m2: np.ndarray
    reflectance: np.ndarray
    surface_index: np.ndarray
    face_index: np.ndarray
    direct_lx: np.ndarray
    indirect_lx: np.ndarray
    iterations: int
    residual: float
    rays_per_patch: int
    emitted_lm: float
    direct_lm: float
    absorbed_lm: float
    escaped_lm: float
    seconds: float
    surface_names: tuple
    _occluder: Occluder
    _luminaires: list = field(default_factory=list)
    _gather_lx: np.ndarray | None = None
    warnings: list[str] = field(default_factory=list)

    @property
    def exitance_lm_m2(self) -> np.ndarray:
        """Each patch's luminous exitance M = rho (E_direct + E_indirect) in lm/m^2, (n_patches,)."""
        return self.reflectance * (self.direct_lx + self.indirect_lx)

    @property
    def _gather_exitance(self) -> np.ndarray:
        """The exitance the final gather takes: with the less noisy patch indirect light
        of :func:`_two_way` where the solve made one."""
        e = self.indirect_lx if self._gather_lx is None else self._gather_lx
        return self.reflectance * (self.direct_lx + e)

    @property
    def luminance_cd_m2(self) -> np.ndarray:
        """Patch luminance L = rho E / pi (cd/m^2) of the diffuse reflection."""
        return self.exitance_lm_m2 / math.pi

    @property
    def n_patches(self) -> int:
        """The number of patches the surfaces were cut into."""
        return len(self.areas_m2)

    def surface_luminance_cd_m2(self) -> np.ndarray:
        """Area-weighted mean luminance (cd/m^2) of each input surface, (n_surfaces,)."""
        k = len(self.surface_names)
        w = np.bincount(self.surface_index, self.areas_m2, minlength=k)
        s = np.bincount(self.surface_index, self.areas_m2 * self.luminance_cd_m2, minlength=k)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(w > 0, s / np.where(w > 0, w, 1.0), 0.0)

    def indirect_illuminance(self, points, normals, *, rays: int | None = None,
                             progress: Callable[[int, int], None] | None = None
                             ) -> np.ndarray:
        """Interreflected illuminance (lux) at points, by a final gather with visibility.

        Parameters
        ----------
        points : (m, 3) float
        normals : (m, 3) or (3,) float
            Normals of the receiving surfaces (need not be unit). Points are
            virtual receivers: they neither block nor reflect light.
        rays : int, optional
            None (default): exact point-to-patch form factors with one
            visibility ray per (point, patch) pair when points x patches is at
            most :data:`GATHER_PAIRS_MAX`, else :data:`GATHER_RAYS` rays per
            point. A number: that many stratified cosine-weighted rays per
            point (rounded up to a square), each taking the radiosity of the
            patch it hits.
        progress : callable(done, total), optional
            Called with the points done.

        Returns
        -------
        (m,) float
            Lux; exactly 0 where no patch with exitance is in view.
        """
        pts = as_points(points, "points")
        nrm = np.asarray(normals, dtype=float)
        nrm = (np.broadcast_to(nrm, pts.shape) if nrm.shape == (3,)
               else as_points(nrm, "normals", coordinates=False))
        if len(nrm) != len(pts):
            raise InputError(f"normals must have one row per point: {len(pts)} points, "
                             f"{len(nrm)} normals")
        nrm = unit_rows(np.ascontiguousarray(nrm), "normals")
        out = np.zeros(len(pts))
        bright = np.nonzero(self.exitance_lm_m2 > 0)[0]
        if len(pts) == 0 or len(bright) == 0:
            return out
        if rays is None and len(pts) * len(bright) > GATHER_PAIRS_MAX:
            rays = GATHER_RAYS
        if rays is None:
            _gather_exact(self, bright, pts, nrm, out, progress)
        else:
            side = max(1, math.ceil(math.sqrt(int(rays))))
            _gather_rays(self, bright, pts, nrm, side, out, progress)
        return out


# ---------------------------------------------------------------------------
# input checks
# ---------------------------------------------------------------------------

def _reflectors(surfaces) -> list[Reflector]:
    if isinstance(surfaces, Reflector):
        surfaces = [surfaces]
    out = []
    for k, s in enumerate(surfaces):
        if isinstance(s, Reflector):
            out.append(s)
        elif isinstance(s, tuple) and len(s) == 2:
            out.append(Reflector(s[0], s[1], name=f"surface {k}"))
        else:
            raise InputError(f"surfaces must be Reflector objects or (mesh, reflectance) pairs; "
                             f"item {k} is {type(s).__name__}")
    if not out:
        raise InputError("radiosity needs at least one surface")
    return out


def _positive(value, what: str, *, integer: bool = False) -> float:
    ok = not isinstance(value, bool) and isinstance(value, (int, float, np.integer,
                                                            np.floating))
    ok = ok and math.isfinite(float(value)) and float(value) > 0
    if ok and integer:
        ok = float(value) == int(value)
    if not ok:
        kind = "an integer" if integer else "a number"
        raise InputError(f"{what} must be {kind} > 0, found {value!r}")
    return float(value)


def _emitted_lm(luminaires) -> float:
    return float(sum(luminous_flux(lum.dist) * lum.scale for lum in luminaires))


# ---------------------------------------------------------------------------
# the solver
# ---------------------------------------------------------------------------

def solve(surfaces, luminaires, *, patch_size_m: float | None = None, tolerance: float = 1e-3,
          max_iterations: int = 500, rays_per_patch: int | None = None,
          progress: Callable[[str, int, int], None] | None = None) -> RadiositySolution:
    """Solve the diffuse interreflections of ``surfaces`` lit by ``luminaires``.

    Parameters
    ----------
    surfaces : sequence of Reflector or (trimesh.Trimesh, reflectance) pairs
        Every surface blocks light; those with reflectance > 0 reflect it.
    luminaires : Luminaire or sequence of Luminaire
    patch_size_m : float, optional
        Longest patch edge before refinement (m). Default: the size that cuts
        the reflecting area into about :data:`DEFAULT_PATCHES` patches. Faces
        smaller than this stay whole (one patch per face at least).
    tolerance : float
        Stop when the unshot flux is below this fraction of the emitted flux.
    max_iterations : int
        Upper bound on Jacobi sweeps.
    rays_per_patch : int, optional
        Link rays per reflecting patch (rounded up to a square). Default:
        :data:`LINK_RAY_BUDGET` / patches, between 64 and 1024.
    progress : callable(stage, done, total), optional
        Called as work proceeds; ``stage`` is ``"direct"`` (point-luminaire
        pairs), ``"links"`` (rays) or ``"exchange"`` (iterations, with the
        expected total).

    Returns
    -------
    RadiositySolution

    Examples
    --------
    A closed cube of reflectance 0.5 around an isotropic source: the mean
    interreflected illuminance is Phi rho / (A (1 - rho)) = Phi / A, and in a
    closed scene the patches absorb all the emitted flux (less the unshot rest):

    >>> import trimesh
    >>> from luxkit import Distribution, Luminaire
    >>> box = trimesh.creation.box(extents=(2, 2, 2))
    >>> room = trimesh.Trimesh(box.vertices, box.faces[:, ::-1])    # normals inwards
    >>> iso = Distribution.from_arrays([0.0], [0.0, 180.0], [[100.0, 100.0]])
    >>> sol = solve([(room, 0.5)], [Luminaire(iso, position=(0.2, 0.1, 0.3))],
    ...             patch_size_m=0.25)
    >>> mean = np.average(sol.indirect_lx, weights=sol.areas_m2)
    >>> round(float(mean) / (sol.emitted_lm / 24.0), 2)
    1.0
    >>> bool(sol.residual < 1e-3), round(sol.absorbed_lm / sol.emitted_lm, 2)
    (True, 1.0)

    At the centre of the floor (the gather from every patch in view):

    >>> round(float(sol.indirect_illuminance([[0, 0, -1.0]], [0, 0, 1])[0]), 1)
    57.0
    """
    t0 = time.perf_counter()
    refl = _reflectors(surfaces)
    luminaires = luminaire_list(luminaires)
    tol = _positive(tolerance, "tolerance")
    max_it = int(_positive(max_iterations, "max_iterations", integer=True))
    _refuse_inside_out(refl, luminaires)
    patches = _patches.soup([r.mesh for r in refl], [r.reflectance for r in refl])
    if len(patches) == 0:
        raise InputError("the surfaces have no faces with area")
    if patch_size_m is None:
        lit = patches.reflectance > 0
        area = float(patches.areas_m2[lit].sum()) if lit.any() else float(
            patches.areas_m2.sum())
        size = math.sqrt(4.0 * area / DEFAULT_PATCHES)
    else:
        size = _positive(patch_size_m, "patch_size_m")
    patches = _patches.split_to_size(patches, size)
    blockers = Occluder([r.mesh for r in refl])
    patches = _refine_hidden(patches, blockers)
    patches, _, flux_lm = _direct_refined(patches, luminaires, blockers, progress)
    occ = Occluder(_soup_mesh(patches.triangles))
    if occ.backend != "embree":
        raise InputError("luxkit.radiosity needs embree ray casting: pip install embreex")
    areas = patches.areas_m2
    normals = patches.normals
    emitted_each = np.array([_emitted_lm([lum]) for lum in luminaires])
    emitted = float(emitted_each.sum())
    direct = _conserved(flux_lm, emitted_each * _reaching(luminaires, occ, normals)) / areas
    direct_lm = float(np.sum(areas * direct))
    src = np.nonzero(patches.reflectance > 0)[0]
    if rays_per_patch is None:
        side = int(np.clip(math.isqrt(LINK_RAY_BUDGET // max(1, len(src))), 8, 32))
    else:
        side = math.ceil(math.sqrt(_positive(rays_per_patch, "rays_per_patch", integer=True)))
    ex = _Exchange(np.zeros(len(patches)), 0, 0.0, 0.0, 0.0, 0.0)
    first_unshot = patches.reflectance * areas * direct
    notes = []
    if len(src) and first_unshot.sum() > 0:
        hits = _links(patches, normals, src, side, occ, progress)
        _refuse_lossless(hits, patches, refl)
        ex = _exchange(hits, src, patches.reflectance, areas, first_unshot, emitted * tol,
                       max_it, progress)
        if ex.unshot_lm > emitted * tol:
            notes.append(_unconverged_note(ex, emitted, tol, max_it, patches, refl))
    for note in notes:
        warnings.warn(note, LuxkitWarning, stacklevel=2)
    indirect = ex.indirect_lx
    gathered = indirect
    if len(src) and first_unshot.sum() > 0:
        gathered = _two_way(hits, src, patches.reflectance * (direct + indirect), indirect)
    absorbed = float(np.sum(areas * (1.0 - patches.reflectance) * (direct + indirect))
                     + ex.back_lm)
    return RadiositySolution(
        triangles=patches.triangles, normals=normals, centroids=patches.centroids,
        areas_m2=areas, reflectance=patches.reflectance, surface_index=patches.surface_index,
        face_index=patches.face_index, direct_lx=direct, indirect_lx=indirect,
        iterations=ex.iterations, residual=ex.unshot_lm / emitted if emitted > 0 else 0.0,
        rays_per_patch=side * side, emitted_lm=emitted, direct_lm=direct_lm,
        absorbed_lm=absorbed, escaped_lm=ex.escaped_lm, seconds=time.perf_counter() - t0,
        surface_names=tuple(r.name for r in refl), _occluder=occ, _luminaires=luminaires,
        _gather_lx=gathered,
        warnings=notes)


#: A reflector whose winding number at a luminaire exceeds this wraps around the
#: luminaire with its faces turned away (1: a closed mesh wound inside out).
INSIDE_OUT_WINDING = 0.5


def _refuse_inside_out(refl, luminaires) -> None:
    """InputError for a reflecting mesh wound inside out around a luminaire.

    A room's faces must face into it. Where a reflector's winding number at a
    luminaire is above :data:`INSIDE_OUT_WINDING` (+1: a closed mesh whose normals
    point out of it, around the light), the light reaches only the backs of its
    faces, which absorb it: the solve would report no interreflected light at all.
    """
    if not luminaires:
        return
    pos = np.ascontiguousarray([lum.position for lum in luminaires], dtype=float)
    winding = kernels()[4]
    for r in refl:
        if not np.any(r.reflectance > 0):
            continue
        w = np.zeros(len(pos))
        winding(np.ascontiguousarray(r.mesh.triangles, dtype=float), pos, w)
        k = int(np.argmax(w))
        if w[k] > INSIDE_OUT_WINDING:
            name = luminaires[k].name or f"luminaire {k + 1}"
            at = ", ".join(f"{x:g}" for x in pos[k])
            raise InputError(
                f"mesh {r.name!r} is wound inside out around {name!r} at ({at}): its "
                f"faces turn away from the light (winding number {w[k]:+.2f}; a room's faces "
                "must face into it), so the light would reach only their backs and be "
                "absorbed; reverse the mesh's faces (e.g. trimesh's mesh.invert()), or move "
                "the luminaire out of the closed object")


def _two_way(hits, src, exitance: np.ndarray, shot_lx: np.ndarray) -> np.ndarray:
    """Patch indirect lux for the final gather: the shot estimate and a gathered one,
    weighted by their ray counts.

    The shooting sweeps give each patch the flux of the rays that land on it, so a
    small patch (a corner piece) hears from few rays and is noisy; its own K link
    rays, each taking the exitance of the patch it hits, estimate the same mean
    irradiance whatever its size (one more bounce over the converged exitance).
    The two are averaged with weights (rays received, K). The flux bookkeeping
    (``indirect_lx``, ``absorbed_lm``) keeps the shot estimate, which is exact.
    """
    k = hits.shape[1]
    gathered = np.zeros(len(src))
    received = np.zeros(len(exitance))
    per = max(1, _RAY_CHUNK // k)
    for start in range(0, len(src), per):
        h = hits[start:start + per]
        ok = h >= 0
        gathered[start:start + per] = np.where(ok, exitance[np.maximum(h, 0)], 0.0).mean(axis=1)
        received += np.bincount(h[ok], minlength=len(exitance))
    received = received[src]
    out = shot_lx.copy()
    out[src] = (received * shot_lx[src] + k * gathered) / (received + k)
    return out


def _refuse_lossless(hits, p: _patches.Patches, refl) -> None:
    """InputError when no light is ever lost: every link ray lands on the front of a
    face of reflectance 1 (none escapes, none meets a back face), so the exchange
    would never converge (the interreflected light of such a scene is infinite)."""
    if np.any(hits < 0) or np.any(p.reflectance[hits] < 1.0):
        return
    names = ", ".join(repr(refl[k].name) for k in np.unique(p.surface_index[hits]))
    raise InputError(f"reflectance 1 on every face the light reaches ({names}) and no light "
                     "leaves the scene: the light is never absorbed, so the interreflected "
                     "illuminance has no finite value; give reflectances below 1 (real "
                     "surfaces reflect at most about 0.95)")


def _unconverged_note(ex: "_Exchange", emitted: float, tol: float, max_it: int,
                      p: _patches.Patches, refl) -> str:
    """The warning for an exchange that stopped at the sweep limit."""
    more = ""
    if 0.0 < ex.decay < 1.0:
        sweeps = math.log(emitted * tol / ex.unshot_lm) / math.log(ex.decay)
        more = f"; at the last sweeps' decay (x{ex.decay:.6g} per sweep) about {sweeps:.3g} " \
               "more sweeps would reach the tolerance"
    k = int(np.argmax(p.reflectance))
    return (f"interreflections not converged: the exchange stopped at max_iterations = "
            f"{max_it} sweeps with {100 * ex.unshot_lm / emitted:.6g} % of the emitted flux "
            f"still unshot (tolerance {100 * tol:g} %), so the interreflected light is too low{more} (the "
            f"highest reflectance is {float(p.reflectance[k]):.6g}, on "
            f"{refl[p.surface_index[k]].name!r})")


#: Levels of refinement (each halves the edge) of patches partly hidden inside another
#: surface (a wall behind an object against it): down to an eighth of the patch size.
HIDDEN_LEVELS = 3

#: Probe rays per test point of the hidden-part test (a square).
HIDDEN_PROBES = 4


def _refine_hidden(p: _patches.Patches, blockers: Occluder) -> _patches.Patches:
    """Refine the patches that are partly hidden: some test points (near the corners
    and at the quadrature points) see other surfaces' fronts, some only backs (a
    wall where an object stands against it).

    The hidden part gets no light and sends none, so a patch across the object's
    edge spreads the light of its open part over its whole area: the open part is
    too dark, and its flux leaks into the object. Such patches are bisected twice,
    :data:`HIDDEN_LEVELS` times at most (only the pieces still across the edge).
    """
    if blockers.backend != "embree":
        return p
    front_normals = np.asarray(blockers.mesh.face_normals, dtype=float)
    todo = np.arange(len(p))
    for _ in range(HIDDEN_LEVELS):
        hidden = _hidden_points(p.take(todo), blockers, front_normals)
        mixed = todo[(p.reflectance[todo] > 0) & hidden.any(axis=1) & ~hidden.all(axis=1)]
        if len(mixed) == 0:
            break
        n_keep = len(p) - len(mixed)
        p = _patches.split_patches(p, mixed, 2)
        todo = np.arange(n_keep, len(p))
    return p


# barycentric weights of the hidden-part test's points: near the corners and the
# degree-2 rule's points
_PROBE_AT = np.array([[0.9, 0.05, 0.05], [0.05, 0.9, 0.05], [0.05, 0.05, 0.9],
                      [2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3]])


def _hidden_points(p: _patches.Patches, occ: Occluder, front_normals) -> np.ndarray:
    """(n, 6) bool: the test point's :data:`HIDDEN_PROBES` cosine rays meet the back of
    some surface and the front of none (it lies inside a closed object)."""
    side = math.isqrt(HIDDEN_PROBES)
    k, m = side * side, len(_PROBE_AT)
    q = np.einsum("qk,nkd->nqd", _PROBE_AT, p.triangles).reshape(-1, 3)
    nrm = np.ascontiguousarray(np.repeat(p.normals, m, axis=0))
    hidden = np.zeros(len(q), dtype=bool)
    per = max(1, _RAY_CHUNK // k)
    for start in range(0, len(q), per):
        pts = np.ascontiguousarray(q[start:start + per])
        origin = np.empty((len(pts) * k, 3), dtype=np.float32)
        direction = np.empty((len(pts) * k, 3), dtype=np.float32)
        kernels()[3](pts, nrm[start:start + per], side, SHADOW_OFFSET_M, occ.centre, start,
                     origin, direction)
        prim = occ.first_hits(origin, direction)
        facing = np.einsum("ij,ij->i", direction, front_normals[np.maximum(prim, 0)])
        front = ((prim >= 0) & (facing < 0)).reshape(len(pts), k)
        back = ((prim >= 0) & (facing > 0)).reshape(len(pts), k)
        hidden[start:start + per] = back.any(axis=1) & ~front.any(axis=1)
    return hidden.reshape(len(p), m)


def _soup_mesh(triangles: np.ndarray):
    import trimesh

    n = len(triangles)
    return trimesh.Trimesh(triangles.reshape(-1, 3), np.arange(3 * n).reshape(-1, 3),
                           process=False)


def _direct_at_quadrature(p: _patches.Patches, luminaires, occ, progress, done_total):
    """Direct light on every patch: lux at its three quadrature points (n, 3) and each
    luminaire's flux onto it (n_luminaires, n) lm, float32 (:func:`_flux_onto`)."""
    q = p.quadrature_points()
    flat = q.reshape(-1, 3)
    nrm = np.repeat(p.normals, 3, axis=0)
    lux = np.zeros((len(p), 3))
    flux = np.zeros((len(luminaires), len(p)), dtype=np.float32)
    base, total = done_total[0], done_total[0] + len(flat) * len(luminaires)
    for k, lum in enumerate(luminaires):
        cb = None
        if progress is not None:
            def cb(done, _total, _at=base + k * len(flat)):
                progress("direct", _at + done, total)
        e = illuminance(flat, nrm, [lum], occ, progress=cb).reshape(-1, 3)
        lux += e
        flux[k] = _flux_onto(p, q, e, lum, occ)
    done_total[0] = total
    return lux, flux


def _solid_angles(tri: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Solid angle (sr) of each triangle (n, 3, 3) seen from ``at``, positive where
    the triangle's front (its winding's normal) faces the point (Van Oosterom and
    Strackee 1983)."""
    a, b, c = tri[:, 0] - at, tri[:, 1] - at, tri[:, 2] - at
    la, lb, lc = (np.linalg.norm(v, axis=1) for v in (a, b, c))
    det = np.einsum("nd,nd->n", a, np.cross(b, c))
    den = (la * lb * lc + np.einsum("nd,nd->n", a, b) * lc
           + np.einsum("nd,nd->n", a, c) * lb + np.einsum("nd,nd->n", b, c) * la)
    return -2.0 * np.arctan2(det, den)


def _flux_onto(p: _patches.Patches, q: np.ndarray, lux: np.ndarray, lum, occ) -> np.ndarray:
    """One luminaire's flux (lm) onto each patch, from its lux at the quadrature points.

    Phi = integral of I * visibility over the patch's solid angle Omega seen from
    the luminaire. Omega is exact; I * visibility = E d^3 / h (d: distance, h:
    the luminaire's height over the patch's plane) is averaged over the three
    quadrature points, weighted by dOmega / dA = h / d^3, where Omega <=
    :data:`FLUX_STERADIANS`, else taken at the centroids of bisected
    sub-triangles of at most that solid angle (a patch
    near the luminaire, such as the ceiling above a pendant, is large in
    direction space however small it is). So the flux on the patches of a closed
    room is the emitted flux, exactly for a uniform intensity and to the
    distribution's resolution otherwise, where area x mean E misses or overshoots
    the peak of E ~ h / d^3 near the luminaire.

    An area source (a luminaire with a luminous opening, :mod:`luxkit.light`): ``lux``
    is already its light (:func:`luxkit.illuminance` emits from the opening); near
    patches take Phi = integral of E dA over the same sub-triangles (area x E at
    each centroid: the light of an opening is not E d^3 / h from its centre), and a
    patch whose plane does not face the photometric centre but that the opening
    lights (a wall at the end of a linear luminaire) takes its area x mean E.
    """
    at = np.asarray(lum.position, dtype=float)
    omega = _solid_angles(p.triangles, at)
    h = -np.einsum("nd,nd->n", p.triangles[:, 0] - at, p.normals)
    lit = (h > 1e-12) & (omega > 0)
    out = np.zeros(len(p))
    far = lit & (omega <= FLUX_STERADIANS)
    # the points' mean of I * visibility weighted by dOmega / dA = h / d^3: the ratio of
    # the patch's mean lux to the mean lux a uniform 1 cd would give it
    unit = h[far, None] / np.linalg.norm(q[far] - at, axis=2) ** 3
    out[far] = omega[far] * lux[far].sum(axis=1) / unit.sum(axis=1)
    near = np.nonzero(lit & (omega > FLUX_STERADIANS))[0]
    area = lum.area is not None
    if len(near):
        tri, owner, sub = _split_to_solid_angle(p.triangles[near], near, at)
        centre = tri.mean(axis=1)
        e = illuminance(centre, p.normals[owner], [lum], occ)
        if area:
            part = e * 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0],
                                                     tri[:, 2] - tri[:, 0]), axis=1)
        else:
            part = sub * e * np.linalg.norm(centre - at, axis=1) ** 3 / h[owner]
        out += np.bincount(owner, part, minlength=len(p))
    if area:
        behind = ~lit & (lux.sum(axis=1) > 0)
        out[behind] = p.areas_m2[behind] * lux[behind].mean(axis=1)
    return out


def _split_to_solid_angle(tri: np.ndarray, owner: np.ndarray, at: np.ndarray):
    """Bisect triangles until each subtends at most :data:`FLUX_STERADIANS` from ``at``:
    (sub-triangles, the patch each belongs to, their solid angles)."""
    done_t, done_o, done_w = [], [], []
    for _ in range(64):
        w = _solid_angles(tri, at)
        ok = w <= FLUX_STERADIANS
        done_t.append(tri[ok])
        done_o.append(owner[ok])
        done_w.append(w[ok])
        if ok.all():
            break
        tri = _patches.bisect(tri[~ok])
        owner = np.repeat(owner[~ok], 2)
    return np.concatenate(done_t), np.concatenate(done_o), np.concatenate(done_w)


def _conserved(flux_lm: np.ndarray, reaching_lm: np.ndarray) -> np.ndarray:
    """Patch flux (n,) lm: each luminaire's row of ``flux_lm`` (n_luminaires, n) scaled
    to sum to the flux of it that reaches the patches, ``reaching_lm``."""
    total = flux_lm.sum(axis=1, dtype=float)
    scale = np.divide(reaching_lm, total, out=np.ones(len(total)), where=total > 0)
    return scale @ flux_lm.astype(float)


#: Directions per luminaire of the ray count of the flux that reaches the patches (an
#: equal-area spiral over the sphere: 7.7e-4 sr, 1.6 degrees apart).
REACH_RAYS = 1 << 14


def _reaching(luminaires, occ: Occluder, normals: np.ndarray) -> np.ndarray:
    """Share of each luminaire's flux that reaches the front of a patch, (n_luminaires,).

    The intensity-weighted share of :data:`REACH_RAYS` equal-area directions whose
    ray from the luminaire first meets a patch from its front: 1 exactly in a room
    closed around the luminaire, and within the directions' resolution at the
    edges of openings otherwise.
    """
    k = np.arange(REACH_RAYS) + 0.5
    z = 1.0 - 2.0 * k / REACH_RAYS
    phi = math.pi * (3.0 - math.sqrt(5.0)) * k
    r = np.sqrt(1.0 - z * z)
    dirs = np.c_[r * np.cos(phi), r * np.sin(phi), z]
    out = np.zeros(len(luminaires))
    for j, lum in enumerate(luminaires):
        at = np.asarray(lum.position, dtype=float)
        weight = lum.intensity_towards(at + dirs)
        if not weight.sum() > 0:
            continue
        prim = occ.first_hits(np.broadcast_to(at - occ.centre, dirs.shape).astype(np.float32),
                              dirs.astype(np.float32))
        front = (prim >= 0) & (np.einsum("ij,ij->i", dirs, normals[np.maximum(prim, 0)]) < 0)
        out[j] = weight[front].sum() / weight.sum()
    return out


def _direct_refined(p: _patches.Patches, luminaires, occ, progress):
    """Direct light on the patches (:func:`_direct_at_quadrature`), refining steep ones."""
    counter = [0]
    direct_q, flux = _direct_at_quadrature(p, luminaires, occ, progress, counter)
    lit = p.reflectance > 0
    areas = p.areas_m2
    mean_lx = float(np.sum(areas[lit] * direct_q[lit].mean(axis=1)) / areas[lit].sum()) \
        if lit.any() else 0.0
    for _ in range(_patches.REFINE_LEVELS):
        idx = _patches.steep(direct_q, p.reflectance, areas, mean_lx)
        if len(idx) == 0:
            break
        keep = np.ones(len(p), dtype=bool)
        keep[idx] = False
        new = _patches.split_patches(p.take(idx), np.arange(len(idx)), 2)
        new_q, new_flux = _direct_at_quadrature(new, luminaires, occ, progress, counter)
        p = _patches.Patches.concatenate([p.take(np.nonzero(keep)[0]), new])
        direct_q = np.concatenate([direct_q[keep], new_q])
        flux = np.concatenate([flux[:, keep], new_flux], axis=1)
        areas = p.areas_m2
    return p, direct_q, flux


def _links(p: _patches.Patches, normals, src, side: int, occ: Occluder, progress):
    """First patch hit by each link ray, (len(src), side**2) int32.

    -1: the ray leaves the scene; -2: it hits a patch from behind (absorbed).
    """
    k = side * side
    hits = np.empty((len(src), k), dtype=np.int32)
    per = max(1, _RAY_CHUNK // k)
    ray_kernel = kernels()[0]
    tri = np.ascontiguousarray(p.triangles)
    for start in range(0, len(src), per):
        s = src[start:start + per]
        origin = np.empty((len(s) * k, 3), dtype=np.float32)
        direction = np.empty((len(s) * k, 3), dtype=np.float32)
        ray_kernel(tri, normals, s.astype(np.int64), side, SHADOW_OFFSET_M, occ.centre,
                   origin, direction)
        prim = occ.first_hits(origin, direction)
        front = np.einsum("ij,ij->i", direction, normals[np.maximum(prim, 0)]) < 0
        code = np.where(prim < 0, -1, np.where(front, prim, -2))
        hits[start:start + len(s)] = code.reshape(len(s), k)
        if progress is not None:
            progress("links", (start + len(s)) * k, len(src) * k)
    return hits


class _Exchange(NamedTuple):
    """The result of the Jacobi sweeps of :func:`_exchange`."""

    indirect_lx: np.ndarray
    iterations: int
    unshot_lm: float
    escaped_lm: float
    back_lm: float
    #: unshot flux after the last sweep / before it (0 when fewer than two sweeps ran)
    decay: float


def _exchange(hits, src, rho, areas, unshot, stop_lm: float, max_it: int,
              progress) -> _Exchange:
    """Jacobi shooting sweeps until the unshot flux is below ``stop_lm`` or ``max_it``."""
    shoot = kernels()[1]
    indirect = np.zeros(len(areas))
    escaped = back = 0.0
    it = 0
    rho_max = float(rho.max())
    left = before = float(unshot.sum())
    while it < max_it and left > stop_lm:
        received = np.zeros(len(areas))
        out = shoot(hits, src.astype(np.int64), unshot, received)
        escaped += out[0]
        back += out[1]
        indirect += received / areas
        unshot = rho * received
        it += 1
        before, left = left, float(unshot.sum())
        if progress is not None:
            more = 0 if left <= stop_lm or rho_max >= 1 else math.ceil(
                math.log(stop_lm / left) / math.log(rho_max)) if left > 0 else 0
            progress("exchange", it, it + max(0, min(more, max_it - it)))
    decay = left / before if it > 0 and before > 0 else 0.0
    return _Exchange(indirect, it, left, escaped, back, decay)


# ---------------------------------------------------------------------------
# the final gather
# ---------------------------------------------------------------------------

def _gather_exact(sol: RadiositySolution, bright, pts, nrm, out, progress):
    """Form-factor gather over the patches ``bright``: one visibility ray per pair, and
    the patch's pieces for the pairs up close (:class:`_NearPairs`)."""
    near = _NearPairs(sol, bright, pts, nrm)
    _dense_gather(sol, bright, pts, nrm, out, progress)
    out += near.gather(pts, nrm)


def _dense_gather(sol: RadiositySolution, patches, pts, nrm, out, progress):
    """Add the form factor x exitance of every (point, patch) pair with a form factor up
    to :data:`NEAR_FORM_FACTOR` whose visibility ray is clear (``patches``: indices)."""
    if len(patches) == 0:
        return
    occ = sol._occluder
    kern = kernels()[2]
    tri = np.ascontiguousarray(sol.triangles[patches])
    pn = np.ascontiguousarray(sol.normals[patches])
    b = sol._gather_exitance[patches]
    per = max(1, (_RAY_CHUNK // 2) // len(patches))
    for start in range(0, len(pts), per):
        p = np.ascontiguousarray(pts[start:start + per])
        q = np.ascontiguousarray(nrm[start:start + per])
        ff = np.zeros((len(p), len(patches)))
        target = np.zeros((len(p), len(patches), 3))
        kern(p, q, tri, pn, ff, target)
        i, j = np.nonzero((ff > 0) & (ff <= NEAR_FORM_FACTOR))
        if len(i):
            seen = _visible(occ, p[i], q[i], target[i, j])
            out[start:start + per] += np.bincount(i[seen], ff[i[seen], j[seen]] * b[j[seen]],
                                                  minlength=len(p))
        if progress is not None:
            progress(start + len(p), len(pts))


def _visible(occ: Occluder, points, normals, targets) -> np.ndarray:
    """True where nothing blocks the segment from each point (moved off its surface)
    to its target."""
    origin = points + SHADOW_OFFSET_M * normals
    d = targets - origin
    dist = np.linalg.norm(d, axis=1)
    d /= dist[:, None]
    tmax = np.maximum(dist - 2 * SHADOW_OFFSET_M, 0.0)
    return ~occ.blocked_relative((origin - occ.centre).astype(np.float32),
                                 d.astype(np.float32), tmax.astype(np.float32))


def _pair_form_factors(sol: RadiositySolution, pts, nrm, i, j, tri=None, normals=None):
    """Form factors (and visibility targets) of the pairs (point i, patch j)."""
    tri = sol.triangles if tri is None else tri
    normals = sol.normals if normals is None else normals
    ff = np.zeros(len(i))
    target = np.zeros((len(i), 3))
    if len(i):
        kernels()[5](pts, nrm, np.ascontiguousarray(tri), np.ascontiguousarray(normals),
                     np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64), ff, target)
    return ff, target


def _near_reach(sol: RadiositySolution) -> np.ndarray:
    """(n,) m: beyond this distance of its centre a patch's form factor from any point is
    below :data:`NEAR_FORM_FACTOR` (F <= A / (pi d^2), d the distance to the patch)."""
    radius = np.max(np.linalg.norm(sol.triangles - sol.centroids[:, None], axis=2), axis=1)
    return np.sqrt(sol.areas_m2 / (math.pi * NEAR_FORM_FACTOR)) + radius


class _NearPairs:
    """The (point, patch) pairs with a form factor above :data:`NEAR_FORM_FACTOR`, and
    the pieces of their patches.

    A patch next to a point (in a corner, beside an object against a wall) fills
    much of its view, and one radiosity and one visibility ray for the whole patch
    are too coarse there: the direct light changes across it (the part behind an
    object is hidden, a shadow edge crosses it). Such a pair is gathered over the
    patch's 2**NEAR_SPLITS pieces (longest-edge bisection), each with its own
    visibility ray and its own radiosity rho (E_direct + E_indirect): the patch's
    direct light, spread over the pieces as the luminaires' light at their centres
    (so that their mean is the patch's), and the patch's interreflected light. The pairs are found among the patches whose centre is within
    sqrt(area / (pi NEAR_FORM_FACTOR)) plus their size of the point (F <= A /
    (pi d^2) bounds the rest); the pieces are made once.
    """

    def __init__(self, sol: RadiositySolution, bright: np.ndarray, pts, nrm):
        from scipy.spatial import cKDTree

        self.sol = sol
        tree = cKDTree(pts)
        reach = _near_reach(sol)[bright]
        gap = tree.query(sol.centroids[bright])[0]
        cand = np.nonzero(gap <= reach)[0]            # patches with a point within reach
        found = tree.query_ball_point(sol.centroids[bright[cand]], reach[cand])
        j = np.repeat(bright[cand], [len(f) for f in found])
        i = np.concatenate([np.asarray(f, dtype=np.int64) for f in found]) if len(found) \
            else np.zeros(0, dtype=np.int64)
        ff, _ = _pair_form_factors(sol, pts, nrm, i, j)
        keep = ff > NEAR_FORM_FACTOR
        self.i, self.j = i[keep], j[keep]
        self._keys = np.sort(self.i * len(sol.areas_m2) + self.j)
        self._pieces(np.unique(self.j))

    def has(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """True where (point i, patch j) is one of the pairs."""
        key = i * len(self.sol.areas_m2) + j
        at = np.minimum(np.searchsorted(self._keys, key), max(len(self._keys) - 1, 0))
        return self._keys[at] == key if len(self._keys) else np.zeros(len(key), dtype=bool)

    def _pieces(self, patch: np.ndarray) -> None:
        sol, k = self.sol, 1 << NEAR_SPLITS
        self.first = np.full(len(sol.areas_m2), -1)      # a patch's first piece, or -1
        self.first[patch] = k * np.arange(len(patch))
        tri = sol.triangles[patch]
        for _ in range(NEAR_SPLITS):
            tri = _patches.bisect(tri)
        self.tri = np.ascontiguousarray(tri)
        self.normals = np.ascontiguousarray(np.repeat(sol.normals[patch], k, axis=0))
        e = illuminance(tri.mean(axis=1), self.normals, sol._luminaires, sol._occluder) \
            if len(tri) and sol._luminaires else np.zeros(len(tri))
        # the pieces' direct light varies as at their centres, about the patch's own mean
        e = e.reshape(-1, k)
        mean = e.mean(axis=1, keepdims=True)
        shape = np.divide(e, mean, out=np.ones_like(e), where=mean > 0)
        direct = (sol.direct_lx[patch][:, None] * shape).ravel()
        indirect = sol.indirect_lx if sol._gather_lx is None else sol._gather_lx
        self.exitance = np.repeat(sol.reflectance[patch], k) * (direct
                                                                + np.repeat(indirect[patch], k))

    def gather(self, pts, nrm) -> np.ndarray:
        """Sum over the pairs of the pieces' F B with visibility, (len(pts),) lux."""
        out = np.zeros(len(pts))
        k = 1 << NEAR_SPLITS
        per = max(1, _RAY_CHUNK // k)
        for start in range(0, len(self.i), per):
            i, j = self.i[start:start + per], self.j[start:start + per]
            pi = np.repeat(i, k)
            tj = (self.first[j][:, None] + np.arange(k)).ravel()
            ff, target = _pair_form_factors(self.sol, pts, nrm, pi, tj, self.tri, self.normals)
            ok = np.nonzero(ff > 0)[0]
            seen = ok[_visible(self.sol._occluder, pts[pi[ok]], nrm[pi[ok]], target[ok])]
            out += np.bincount(pi[seen], ff[seen] * self.exitance[tj[seen]], minlength=len(pts))
        return out


def _hot_patches(sol: RadiositySolution, bright: np.ndarray, n_points: int) -> np.ndarray:
    """The patches the ray gather takes by form factors instead: those whose exitance is
    above :data:`HOT_EXITANCE` times the (area-weighted) mean, brightest first, at most
    :data:`HOT_PAIRS` / points of them."""
    b = sol._gather_exitance[bright]
    mean = np.average(b, weights=sol.areas_m2[bright])
    hot = bright[b > HOT_EXITANCE * mean]
    most = int(HOT_PAIRS // max(1, n_points))
    if len(hot) > most:
        hot = hot[np.argsort(-sol._gather_exitance[hot], kind="stable")[:most]]
    return np.sort(hot)


def _gather_rays(sol: RadiositySolution, bright, pts, nrm, side: int, out, progress):
    """Ray-cast gather: stratified cosine rays take the exitance of the patches they hit,
    except for the hot patches (:func:`_hot_patches`) and the pairs up close
    (:class:`_NearPairs`), which are gathered by form factors and counted once."""
    near = _NearPairs(sol, bright, pts, nrm)
    hot = _hot_patches(sol, bright, len(pts))
    _dense_gather(sol, hot, pts, nrm, out, None)
    out += near.gather(pts, nrm)
    occ = sol._occluder
    kern = kernels()[3]
    k = side * side
    b = sol._gather_exitance.copy()
    b[hot] = 0.0
    per = max(1, _RAY_CHUNK // k)
    for start in range(0, len(pts), per):
        p = np.ascontiguousarray(pts[start:start + per])
        q = np.ascontiguousarray(nrm[start:start + per])
        origin = np.empty((len(p) * k, 3), dtype=np.float32)
        direction = np.empty((len(p) * k, 3), dtype=np.float32)
        kern(p, q, side, SHADOW_OFFSET_M, occ.centre, start, origin, direction)
        prim = occ.first_hits(origin, direction)
        safe = np.maximum(prim, 0)
        ok = (prim >= 0) & (np.einsum("ij,ij->i", direction, sol.normals[safe]) < 0)
        val = np.where(ok, b[safe], 0.0)
        # a pair up close is in the near part: its rays count nothing here
        ray = np.nonzero(val > 0)[0]
        val[ray[near.has(start + ray // k, safe[ray])]] = 0.0
        out[start:start + per] += val.reshape(len(p), k).mean(axis=1)
        if progress is not None:
            progress(start + len(p), len(pts))
