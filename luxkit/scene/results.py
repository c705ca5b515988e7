"""What :meth:`luxkit.scene.Scene.compute` returns: lux per point and the statistics."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..surfaces import SurfaceStats
from .parts import SceneSurface


@dataclass(eq=False)
class SceneResult:
    """Illuminance per surface (lux at each surface point) and the statistics.

    ``lux`` and ``stats`` are the total light: direct + interreflected when
    :meth:`Scene.compute` solved the interreflections (``solution`` is then the
    :class:`~luxkit.radiosity.RadiositySolution`), else the direct light alone
    (``indirect_lux`` and ``indirect_stats`` None). ``luminance_cd_m2`` is
    L = rho E / pi at each point of a mesh surface on a reflecting mesh (the
    side its normals face, planar mode), 0 elsewhere (grids are virtual).
    """

    surfaces: list[SceneSurface]
    lux: list[np.ndarray]
    stats: list[SurfaceStats]
    direct_lux: list[np.ndarray] | None = None
    direct_stats: list[SurfaceStats] | None = None
    indirect_lux: list[np.ndarray] | None = None
    indirect_stats: list[SurfaceStats] | None = None
    luminance_cd_m2: list[np.ndarray] | None = None
    solution: Any = None
    #: What looks wrong (:func:`dark_warnings`): a surface lit only from behind, a
    #: luminaire whose light the meshes block completely. Each was also a LuxkitWarning.
    warnings: list[str] = field(default_factory=list)
    #: With a dask client: the seconds each worker took to load (or compile) the kernels,
    #: by worker address (:meth:`Scene.compute`); None for a run in this process.
    worker_kernel_s: dict | None = None
    #: Melanopic EDI per point and at the observers when the luminaires have spectra
    #: (:class:`luxkit.colour.exposure.SceneMelanopic`); None without spectra.
    melanopic: Any = None
    #: The luminaires with a luminous opening, one row per ``[[luminaire]]`` table
    #: (:func:`luxkit.scene.parts.area_sources`): treated as an area source or not, at
    #: how many points, and the largest near-field correction of the direct light.
    area_sources: list = field(default_factory=list)
    #: Each requirement against its computed value (:meth:`Scene.compliance`): a list of
    #: :class:`~luxkit.scene.compliance.ComplianceCheck`; empty without requirements.
    compliance: list = field(default_factory=list)

    @property
    def interreflections(self) -> bool:
        """Whether the result includes interreflected light."""
        return self.solution is not None

    def mesh_summary(self) -> list[dict]:
        """Per mesh in the solver: ``name``, ``area_m2``, area-weighted mean
        ``reflectance``, ``e_avg_lx`` (total, over its patches) and
        ``luminance_cd_m2`` (mean L = rho E / pi, the background luminance of
        glare work). Empty without interreflections."""
        sol = self.solution
        if sol is None:
            return []
        k = len(sol.surface_names)
        area = np.bincount(sol.surface_index, sol.areas_m2, minlength=k)

        def mean(values):
            s = np.bincount(sol.surface_index, sol.areas_m2 * values, minlength=k)
            return np.where(area > 0, s / np.where(area > 0, area, 1.0), 0.0)

        rho, e = mean(sol.reflectance), mean(sol.direct_lx + sol.indirect_lx)
        lum = sol.surface_luminance_cd_m2()
        return [{"name": name, "area_m2": float(area[j]), "reflectance": float(rho[j]),
                 "e_avg_lx": float(e[j]), "luminance_cd_m2": float(lum[j])}
                for j, name in enumerate(sol.surface_names)]
