"""The scene model: meshes, luminaires and calculation surfaces, and their computation."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _dask
from ..colour.exposure import scene_melanopic
from ..errors import InputError, LuxkitWarning
from ..illuminance import Luminaire, Occluder, illuminance
from ..light.near_field import NearFieldLog
from ..radiosity import Reflector, solve
from ..surfaces import (Grid, MeshSurface, SurfaceStats, csv_bytes, grids_overlap,
                        mesh_output_bytes, same_plane, surface_stats)
from .chunks import CHUNK_POINTS, DirectJob, chunk_lux, surface_chunks, warm_workers
from .compliance import scene_compliance
from .diagnostics import dark_warnings, kept_inside_notes, power_density_notes
from .gather import gather, surface_luminance
from .limits import ResourceEstimate, ResourceLimits
from .observers import observer_glare
from .orientation import FACING_DEG
from .parts import (LuminaireEntry, SceneSurface, ScheduleRow, area_sources,
                    installed_power_w, power_density, schedule_row, tilt_files)
from .results import SceneResult

if TYPE_CHECKING:
    from .observers import ObserverUGR


@dataclass(eq=False)
class Scene:
    """Meshes, luminaires and calculation surfaces, as loaded from a scene file."""

    meshes: dict = field(default_factory=dict)
    occluders: list = field(default_factory=list)
    luminaires: list[Luminaire] = field(default_factory=list)
    #: The ``[[luminaire]]`` tables, each with its placed luminaires.
    entries: list[LuminaireEntry] = field(default_factory=list)
    surfaces: list[SceneSurface] = field(default_factory=list)
    maintenance_factor: float = 1.0
    source: str = "<scene>"
    #: The scene file's ``title`` ("" when it has none): the heading of its report.
    title: str = ""
    #: Every file the scene reads (the scene file itself, meshes, luminaire files):
    #: outputs must not overwrite them.
    files: list = field(default_factory=list)
    #: The limits the scene was loaded with; :meth:`compute` checks them again.
    limits: ResourceLimits = field(default_factory=ResourceLimits)
    #: Diffuse reflectance per face (0..1) of each mesh that has a ``reflectance``, by
    #: mesh name; a mesh not listed absorbs all light that reaches it.
    reflectance: dict = field(default_factory=dict)
    #: The ``[[observer]]`` tables (:class:`Observer`); :meth:`observer_glare` rates them.
    observers: list = field(default_factory=list)
    #: The ``[[room]]`` tables: :class:`~luxkit.scene.layout.RoomMesh` by name (each
    #: room's mesh is also in :attr:`meshes` under its name).
    rooms: dict = field(default_factory=dict)
    #: Solid objects, (name, object with ``contains(points)``): the boxes, cylinders and
    #: closed meshes whose inside is no part of any calculation surface.
    solids: list = field(default_factory=list)
    #: The scene's own ``requirement`` (:class:`~luxkit.scene.requirements.Requirement`).
    requirement: Any = None
    #: The ``[maintenance]`` factors (CIE 97) the maintenance factor is the product of.
    maintenance: Any = None
    #: What the parse hooks of domain packages read, by hook name (e.g. ``"emergency"``:
    #: :class:`luxkit.emergency.EmergencyPlan`); see :class:`~luxkit.scene.ParseHook`.
    extensions: dict = field(default_factory=dict)

    def observer_glare(self, result: "SceneResult | None" = None, *,
                       shadows: bool = True) -> list["ObserverUGR"]:
        """UGR at every ``[[observer]]``: :func:`observer_glare` of this scene."""
        return observer_glare(self, result, shadows=shadows)
    #: The surfaces whose area the power density is of (the scene's
    #: ``power_density_area``, names); None: :meth:`reference_surfaces` chooses.
    power_density_area: tuple | None = None
    #: The luminaires whose power the power density counts (the scene's
    #: ``power_density_luminaires``: entry or copy names); None: all of them.
    power_density_luminaires: tuple | None = None

    def reference_surfaces(self) -> list[SceneSurface]:
        """The reference area of the power density, as surfaces whose areas add up.

        The surfaces :attr:`power_density_area` names; else the largest planar
        surface facing up (area-weighted mean normal within :data:`FACING_DEG` of
        +z: the floor or the work plane) and, when it is a grid, every other such
        grid in its plane that overlaps none of those taken (an L-shaped work
        plane given as two grids is one area). Empty if there is none.
        """
        names = self.power_density_area
        if names is not None:
            names = (names,) if isinstance(names, str) else tuple(names)
            for name in names:
                if not any(s.name == name for s in self.surfaces):
                    raise InputError(f"{self.source}: power_density_area names no surface: "
                                     f"{name!r}")
            return [s for s in self.surfaces if s.name in names]
        up = [s for s in self.surfaces if s.mode == "planar" and _faces_up(s.surface)]
        if not up:
            return []
        first = max(up, key=lambda s: s.surface.area_m2)
        if not isinstance(first.surface, Grid):
            return [first]
        taken, grids = [first], [first.surface]
        for s in up:
            g = s.surface
            if isinstance(g, Grid) and s is not first and same_plane(grids[0], g) and \
                    not any(grids_overlap(t, g) for t in grids):
                taken.append(s)
                grids.append(g)
        return taken

    def reference_luminaires(self) -> list[Luminaire]:
        """The luminaires the power density counts: those :attr:`power_density_luminaires`
        names (a ``[[luminaire]]`` name takes all its copies, ``NAME[k]`` one copy),
        else all of :attr:`luminaires`."""
        names = self.power_density_luminaires
        if names is None:
            return list(self.luminaires)
        names = (names,) if isinstance(names, str) else tuple(names)
        entry_of = {id(lum): e.name for e in self.entries for lum in e.luminaires}
        return [lum for lum in self.luminaires
                if lum.name in names or entry_of.get(id(lum)) in names]

    def reference_power_density(self, result: "SceneResult") -> dict | None:
        """The scene's power density, once: the power of :meth:`reference_luminaires`
        over the area of :meth:`reference_surfaces` (W/m^2), and per 100 lx of their
        area-weighted Eavg.

        A dict: ``surface`` (the names joined by " + "), ``surfaces``, ``area_m2``,
        ``luminaires`` (the names of those counted), ``luminaires_counted``,
        ``luminaires_placed``, ``power_w``, ``w_m2``, ``w_m2_per_100lx`` (the last
        three None when a file gives no watts); None without a reference area.
        """
        refs = self.reference_surfaces()
        if not refs:
            return None
        pairs = [(s, st) for s, st in zip(result.surfaces, result.stats)
                 if any(s is r for r in refs)]
        area = sum(s.area_m2 for s, _ in pairs)          # objects standing on it included
        lit = sum(st.area_m2 for _, st in pairs)         # the points counted
        e_avg = sum(st.e_avg_lx * st.area_m2 for _, st in pairs) / lit if lit > 0 else 0.0
        lums = self.reference_luminaires()
        power = installed_power_w(lums)
        density, per_100lx = power_density(power, area, e_avg)
        names = [s.name for s in refs]
        return {"surface": " + ".join(names), "surfaces": names, "area_m2": area,
                "luminaires": [lum.name for lum in lums], "luminaires_counted": len(lums),
                "luminaires_placed": len(self.luminaires), "power_w": power, "w_m2": density,
                "w_m2_per_100lx": per_100lx}

    @property
    def reflects(self) -> bool:
        """True when a mesh has a reflectance (interreflections are then computed by default)."""
        return bool(self.reflectance)

    @property
    def input_files(self) -> list:
        """:attr:`files` and the luminaires' TILT files: every file the scene read."""
        return [*self.files, *tilt_files(lum.dist for lum in self.luminaires)]

    @property
    def n_points(self) -> int:
        """The calculation points of all the scene's surfaces."""
        return sum(_surface_points(s.surface) for s in self.surfaces)

    def estimate(self) -> ResourceEstimate:
        """Points, faces, luminaires, pairs and output sizes, without computing anything."""
        faces = sum(len(s.surface.mesh.faces) for s in self.surfaces
                    if isinstance(s.surface, MeshSurface))
        n_vertices = n_faces = 0
        values = 3 if self.reflects else 1        # total, direct, indirect
        csv = len("x,y,z,nx,ny,nz,lux,direct_lux,indirect_lux,surface\n")
        for s in self.surfaces:
            nv, nf = _surface_mesh_size(s.surface)
            n_vertices += nv
            n_faces += nf
            csv += csv_bytes(_surface_points(s.surface), s.name, values=values)
        points = self.n_points
        return ResourceEstimate(points, faces, len(self.luminaires),
                                points * len(self.luminaires), csv,
                                mesh_output_bytes(n_vertices, n_faces, fields=values + 1
                                                  if self.reflects else 1))

    def check_resources(self, *, limits: ResourceLimits | None = None, csv: bool = False,
                        mesh: bool = False) -> ResourceEstimate:
        """The :meth:`estimate`, or an InputError when it is above ``limits``.

        ``csv`` / ``mesh``: the outputs that will be written (their sizes are checked).
        """
        lim = self.limits if limits is None else limits
        est = self.estimate()
        where = f"{self.source}: "
        lim.check("points", est.points, "calculation points", where)
        lim.check("luminaires", est.luminaires, "luminaires", where)
        lim.check("pairs", est.pairs, f"point-luminaire pairs ({est.points:,} points x "
                                      f"{est.luminaires:,} luminaires)", where)
        if csv:
            lim.check("output_bytes", est.csv_bytes, "estimated bytes of the CSV output", where)
        if mesh:
            lim.check("output_bytes", est.mesh_bytes, "estimated bytes of the mesh output",
                      where)
        return est

    def schedule(self) -> list[ScheduleRow]:
        """The luminaire schedule: one :class:`ScheduleRow` per ``[[luminaire]]`` table.

        Luminaires added to :attr:`luminaires` outside any entry get a row each.
        """
        rows = [schedule_row(e.name, e.file, e.luminaires) for e in self.entries
                if e.luminaires]
        listed = {id(lum) for e in self.entries for lum in e.luminaires}
        for lum in self.luminaires:
            if id(lum) not in listed:
                rows.append(schedule_row(lum.name, str(lum.dist.meta.source), (lum,)))
        return rows

    @property
    def total_power_w(self) -> float | None:
        """Sum of the placed luminaires' input watts; None if any is unknown."""
        return installed_power_w(self.luminaires)

    def reflectors(self) -> list:
        """The meshes that block light as :class:`~luxkit.radiosity.Reflector` objects.

        Each shadow-casting mesh with its :attr:`reflectance` (0 when it has none:
        it still blocks light); an occluder outside :attr:`meshes` is named
        ``occluder K``. A mesh that reflects but casts no shadows is an InputError.
        """
        named = {id(m): name for name, m in self.meshes.items()}
        blocking = {id(m) for m in self.occluders}
        for name in self.reflectance:
            if name not in self.meshes or id(self.meshes[name]) not in blocking:
                raise InputError(f"{self.source}: mesh {name!r} has a reflectance but casts "
                                 "no shadows; a reflecting mesh must block light")
        return [Reflector(m, self.reflectance.get(named.get(id(m)), 0.0),
                          name=named.get(id(m), f"occluder {k}"))
                for k, m in enumerate(self.occluders, 1)]

    def solve_interreflections(self, *, progress=None, limits: ResourceLimits | None = None,
                               patch_size_m: float | None = None, tolerance: float = 1e-3):
        """The :func:`luxkit.radiosity.solve` of :meth:`reflectors` lit by :attr:`luminaires`.

        ``progress(stage, done, total)`` gets the solver's stages. The reflectors'
        faces count against the ``faces`` limit (each becomes at least one patch).
        """
        refl = self.reflectors()
        if not refl:
            raise InputError(f"{self.source}: interreflections need meshes that block and "
                             "reflect light; the scene has none")
        lim = self.limits if limits is None else limits
        lim.check("faces", sum(len(r.mesh.faces) for r in refl),
                  "mesh faces the interreflection solver cuts into patches", f"{self.source}: ")
        try:
            return solve(refl, self.luminaires, patch_size_m=patch_size_m, tolerance=tolerance,
                         progress=progress)
        except InputError as exc:  # the scene's meshes and luminaires: say which file
            raise InputError(f"{self.source}: {exc}") from None

    def compute(self, *, interreflections: bool | None = None, shadows: bool = True,
                progress=None, limits: ResourceLimits | None = None,
                patch_size_m: float | None = None, tolerance: float = 1e-3,
                client=None, chunk_points: int = CHUNK_POINTS) -> SceneResult:
        """Illuminance on every surface (lux): direct light, and interreflections if asked.

        Parameters
        ----------
        interreflections : bool or None
            True: total light, direct + the diffuse interreflections between the
            meshes (:meth:`solve_interreflections`, then a final gather at every
            point); False: direct light only; None (default): True when any mesh
            has a ``reflectance`` (:attr:`reflects`).
        shadows : bool
            Let the ``casts_shadows`` meshes block light. Interreflections need
            them: ``shadows=False`` with interreflections is an InputError.
        progress : callable(stage, done, total), optional
            ``stage`` ``"illuminance"`` (point-luminaire pairs of the direct
            light over the whole scene), the solver's ``"direct"``, ``"links"``
            and ``"exchange"`` (:func:`luxkit.radiosity.solve`), and
            ``"gather"`` (calculation points, over the whole scene).
        limits : ResourceLimits, optional
            Checked first (default: those the scene was loaded with).
        patch_size_m, tolerance : float
            Passed to :func:`luxkit.radiosity.solve`.
        client : dask.distributed.Client, optional
            Compute the direct light on this cluster (the extra ``luxkit[dask]``):
            each surface's points are cut into chunks of ``chunk_points``, the
            luminaires and the shadow-casting meshes are sent to every worker
            once, and each chunk is one task of the same kernel. The per-point
            results are bit for bit those of the serial run (each point sums
            its luminaires in the same order whatever the chunk), and so are the
            statistics. The interreflections, when computed, stay in this
            process. Before the chunks, every worker loads the kernels (from
            its disk cache, else it compiles them); ``result.worker_kernel_s``
            gives the seconds each took, progress stage ``"kernels"``.
        chunk_points : int
            Points per task with a ``client`` (default :data:`CHUNK_POINTS`).

        Returns
        -------
        SceneResult
            ``lux`` / ``stats`` the total light; ``direct_*`` and ``indirect_*``
            the parts; ``solution`` the solver state (None for direct light only).
        """
        if interreflections is not None and not isinstance(interreflections, bool):
            raise InputError(f"interreflections must be True, False or None, found "
                             f"{interreflections!r}")
        self.check_resources(limits=limits)
        on = self.reflects if interreflections is None else interreflections
        if on and not shadows:
            raise InputError(f"{self.source}: interreflections need the meshes to block light; "
                             "without shadows compute the direct light only "
                             "(interreflections=False, --direct-only)")
        kernel_s = None
        log = NearFieldLog()
        with warnings.catch_warnings():  # an implausible opening: said once, by _warn
            warnings.simplefilter("ignore", LuxkitWarning)
            if client is None:
                direct = self._direct_lux(shadows, progress, log)
            else:
                kernel_s = warm_workers(client, progress)
                direct = self._direct_lux_dask(shadows, progress, client, chunk_points, log)
        areas = area_sources(self.entries, self.luminaires, log)
        if not on:
            stats = self._stats(direct)
            return self._finished(SceneResult(
                list(self.surfaces), direct, stats, direct_lux=direct, direct_stats=stats,
                warnings=self._warn(direct, shadows, areas=areas), worker_kernel_s=kernel_s,
                area_sources=areas), shadows, client)
        sol = self.solve_interreflections(progress=progress, limits=limits,
                                          patch_size_m=patch_size_m, tolerance=tolerance)
        indirect = gather(sol, self.surfaces, progress=progress)
        total = [d + i for d, i in zip(direct, indirect)]
        lum = [surface_luminance(s, e, self.reflectance) for s, e in zip(self.surfaces, total)]
        return self._finished(SceneResult(
            list(self.surfaces), total, self._stats(total), direct_lux=direct,
            direct_stats=self._stats(direct), indirect_lux=indirect,
            indirect_stats=self._stats(indirect), luminance_cd_m2=lum, solution=sol,
            warnings=sol.warnings + self._warn(direct, shadows, total, areas),
            worker_kernel_s=kernel_s, area_sources=areas), shadows, client)

    @property
    def has_requirements(self) -> bool:
        """Whether the scene or any of its surfaces has a ``requirement`` to check."""
        return self.requirement is not None or any(s.requirement is not None
                                                   for s in self.surfaces)

    def compliance(self, result: "SceneResult", glare=None, *, shadows: bool = True) -> list:
        """Each requirement against its computed value
        (:func:`~luxkit.scene.compliance.scene_compliance`): a list of
        :class:`~luxkit.scene.compliance.ComplianceCheck`. ``glare``: the
        :meth:`observer_glare` of ``result`` (computed here when a UGR limit needs it)."""
        if not self.has_requirements:
            return []
        needs_ugr = any(r is not None and r.ugr_l is not None
                        for r in [self.requirement, *(s.requirement for s in self.surfaces)])
        problem = ""
        if glare is None:
            try:
                glare = self.observer_glare(result, shadows=shadows) if needs_ugr else []
            except InputError as exc:   # e.g. no background luminance without interreflections
                glare, problem = [], str(exc)
        return scene_compliance(self, result, glare, problem)

    def _finished(self, result: SceneResult, shadows: bool, client) -> SceneResult:
        """``result`` with :attr:`SceneResult.melanopic` (melanopic EDI when the luminaires
        have spectra: :func:`luxkit.colour.exposure.scene_melanopic`) and its
        :attr:`~SceneResult.compliance` filled in."""
        result.melanopic = scene_melanopic(self, result, shadows=shadows, client=client)
        result.compliance = self.compliance(result, shadows=shadows)
        return result

    def _warn(self, direct, shadows: bool, total=None, areas=()) -> list[str]:
        """:func:`dark_warnings` of the direct light (and the total),
        :func:`power_density_notes` and the implausible luminous openings, each issued
        as a LuxkitWarning."""
        notes = dark_warnings(self, direct, shadows=shadows, total_lux=total)
        notes += power_density_notes(self) + kept_inside_notes(self)
        notes += [f"luminaire {row['luminaire']!r}: {row['note']}" for row in areas
                  if row["note"] and row["points"]]
        for note in notes:
            warnings.warn(note, LuxkitWarning, stacklevel=3)
        return notes

    def _direct_lux(self, shadows: bool, progress, log: NearFieldLog | None = None
                    ) -> list[np.ndarray]:
        """Direct lux per surface, with shadows from the occluders if ``shadows``; the area
        sources' records go to ``log``, each point named by its surface."""
        occ = Occluder(self.occluders) if (shadows and self.occluders) else None
        total = self.n_points * len(self.luminaires)
        base = 0
        lux = []
        for s in self.surfaces:
            pts = s.surface.points
            cb = None
            if progress is not None:
                def cb(done, _total, _base=base):
                    progress("illuminance", _base + done, total)
            part = NearFieldLog()
            lux.append(illuminance(pts, None if s.mode == "cylindrical" else s.surface.normals,
                                   self.luminaires, occ, mode=s.mode, axis=s.axis,
                                   progress=cb, near_field=part))
            if log is not None:
                log.extend(part, where=s.name)
            base += len(pts) * len(self.luminaires)
        return lux

    def _direct_lux_dask(self, shadows: bool, progress, client, chunk_points: int,
                         log: NearFieldLog | None = None) -> list[np.ndarray]:
        """:meth:`_direct_lux` with each chunk of ``chunk_points`` points a task on ``client``;
        the chunks are cut as the tasks run, so one surface's points are held at a time."""
        step = int(chunk_points)
        if step < 1:
            raise InputError(f"chunk_points must be at least 1, found {chunk_points!r}")
        job = DirectJob(self.luminaires, self.occluders if shadows else [])
        n_lum = len(self.luminaires)
        total = self.n_points * n_lum
        done_pairs = 0

        def done(_k: int, got) -> None:
            nonlocal done_pairs
            done_pairs += len(got[0]) * n_lum
            if progress is not None:
                progress("illuminance", done_pairs, total)

        parts = iter(_dask.ordered_map(client, chunk_lux, job, surface_chunks(self.surfaces, step),
                                       done=done))
        out = []
        for s in self.surfaces:
            chunks = [next(parts) for _ in range(0, _surface_points(s.surface), step)]
            out.append(np.concatenate([lux for lux, _ in chunks]))
            for _, part in chunks:
                if log is not None:
                    log.extend(part, where=s.name)
        return out

    def _stats(self, lux) -> list[SurfaceStats]:
        """Per surface, the statistics of its counted points (:meth:`SceneSurface.counted`:
        without the points inside objects unless kept); the area is theirs."""
        out = []
        for s, e in zip(self.surfaces, lux):
            keep = s.counted()
            if keep is None:
                out.append(surface_stats(e, s.surface.weights, name=s.name,
                                         area_m2=s.surface.area_m2))
                continue
            w = np.asarray(s.surface.weights, dtype=float)[keep]
            out.append(surface_stats(np.asarray(e)[keep], w, name=s.name,
                                     area_m2=float(w.sum())))
        return out


def _faces_up(surface) -> bool:
    """True when a surface's area-weighted mean normal is within FACING_DEG of +z."""
    nrm = np.broadcast_to(np.asarray(surface.normals, dtype=float),
                          (len(surface.weights), 3))
    mean = np.asarray(surface.weights, dtype=float) @ nrm
    length = float(np.linalg.norm(mean))
    return length > 0 and mean[2] / length >= math.cos(math.radians(FACING_DEG))


def _surface_points(surface) -> int:
    """Calculation points of a surface, without building them."""
    if isinstance(surface, Grid):
        return surface.shape[0] * surface.shape[1]
    m = surface.mesh
    return len(m.faces) if surface.at == "faces" else len(m.vertices)


def _surface_mesh_size(surface) -> tuple[int, int]:
    """(vertices, faces) of a surface's output mesh."""
    if isinstance(surface, Grid):
        nu, nv = surface.shape
        return (nu + 1) * (nv + 1), 2 * nu * nv
    return len(surface.mesh.vertices), len(surface.mesh.faces)
