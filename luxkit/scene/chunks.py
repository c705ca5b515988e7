"""A scene's direct light cut into chunks of points, one dask task each."""

from __future__ import annotations

import threading
import time
from typing import NamedTuple

import numpy as np

from ..distribution import Distribution
from ..illuminance import Luminaire, Occluder, illuminance
from ..light.near_field import NearFieldLog


#: Points per task of :meth:`Scene.compute` on a dask client.
CHUNK_POINTS = 1 << 16


class DirectJob:
    """What every chunk of a scene's direct light shares, sent to each dask worker once:
    the luminaires and the meshes that cast shadows. The :class:`Occluder` is built on
    the worker on first use (embree's scene does not pickle), once per worker."""

    def __init__(self, luminaires, meshes):
        self.luminaires = list(luminaires)
        self.meshes = list(meshes)
        self._occluder: Occluder | None = None
        self._lock = threading.Lock()

    def __getstate__(self) -> dict:
        return {"luminaires": self.luminaires, "meshes": self.meshes}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["luminaires"], state["meshes"])  # type: ignore[misc]

    def occluder(self) -> Occluder | None:
        """The shadow-casting meshes as one Occluder (None without any), built once."""
        with self._lock:  # worker threads share the job; embree commits its scene once
            if self._occluder is None and self.meshes:
                occ = Occluder(self.meshes)
                occ.blocked(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), np.zeros(1))
                self._occluder = occ
        return self._occluder


class _Chunk(NamedTuple):
    """Points of one task; the normals as rows, as one row for all (a grid), or None."""

    points: np.ndarray
    normals: np.ndarray | None
    normal_row: np.ndarray | None
    mode: str
    axis: tuple


def _chunk(pts, nrm, start: int, stop: int, mode: str, axis) -> _Chunk:
    """Points start..stop of a surface; a broadcast normal (a grid's) travels as one row."""
    if nrm is not None and nrm.ndim == 2 and nrm.strides[0] == 0:
        return _Chunk(pts[start:stop], None, np.array(nrm[0]), mode, tuple(axis))
    return _Chunk(pts[start:stop], None if nrm is None else nrm[start:stop], None, mode,
                  tuple(axis))


def surface_chunks(surfaces, step: int):
    """The :class:`_Chunk` of every ``step`` points of each surface, in order."""
    for s in surfaces:
        pts = s.surface.points
        nrm = None if s.mode == "cylindrical" else s.surface.normals
        for start in range(0, len(pts), step):
            yield _chunk(pts, nrm, start, start + step, s.mode, s.axis)


def chunk_lux(job: DirectJob, chunk: _Chunk) -> tuple[np.ndarray, NearFieldLog]:
    """Direct lux at a chunk's points (a dask task): the serial path's call, on fewer
    points; and the records of the area sources there."""
    pts = np.array(chunk.points, dtype=float)  # writable, C order: the kernels' signature
    nrm = chunk.normals
    if chunk.normal_row is not None:
        nrm = np.broadcast_to(chunk.normal_row, pts.shape)  # as Grid.normals
    log = NearFieldLog()
    lux = illuminance(pts, nrm, job.luminaires, job.occluder(), mode=chunk.mode,
                      axis=chunk.axis, near_field=log)
    return lux, log


def _warm_kernels() -> float:
    """Load (from the disk cache) or compile the direct-light kernels in this process, with
    the argument types of :func:`chunk_lux`; the seconds it took."""
    import trimesh

    start = time.perf_counter()
    dist = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[1.0, 1.0, 1.0]])
    tri = trimesh.Trimesh([[5.0, 0, 0], [6.0, 0, 0], [5.0, 1.0, 0]], [[0, 1, 2]],
                          process=False)
    job = DirectJob([Luminaire(dist, position=(0.0, 0.0, 1.0))], [tri])
    one = np.zeros((1, 3))
    for nrm, row, mode in ((np.array([[0.0, 0.0, 1.0]]), None, "planar"),
                           (None, np.array([0.0, 0.0, 1.0]), "planar"),
                           (None, None, "cylindrical")):
        chunk_lux(job, _Chunk(one, nrm, row, mode, (0.0, 0.0, 1.0)))
    return time.perf_counter() - start


def warm_workers(client, progress) -> dict[str, float]:
    """:func:`_warm_kernels` here (a compile writes the disk cache a local cluster's
    workers share), then on every worker: the seconds each worker took, by address."""
    _warm_kernels()
    workers = sorted(client.scheduler_info()["workers"])
    futures = [client.submit(_warm_kernels, workers=[w], allow_other_workers=False,
                             pure=False) for w in workers]
    seconds = {}
    for k, (w, f) in enumerate(zip(workers, futures), 1):
        seconds[w] = float(f.result())
        if progress is not None:
            progress("kernels", k, len(workers))
    return seconds
