"""The VTK output of write_surfaces reads back: its faces, and the values at them."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from luxkit.surfaces import Grid, MeshSurface, write_surfaces

pyvista = pytest.importorskip("pyvista")


def test_the_vtk_file_holds_the_faces(tmp_path):
    g = Grid((0, 0, 0), (2.0, 0, 0), (0, 1.0, 0), spacing_m=0.5)       # 8 cells, 16 faces
    box = MeshSurface(trimesh.creation.box(extents=(1, 1, 1)), at="vertices",
                      max_edge_m=math.inf)                               # 8 vertices, 12 faces
    lux = [np.arange(8.0), np.arange(8.0) * 10]
    path = write_surfaces(tmp_path / "a.vtk", [g, box], lux)
    text = path.read_text().splitlines()
    at = text.index("POLYGONS 28 112")
    assert text[at + 1].split()[0] == "3" and text[at + 28].split()[0] == "3"
    mesh = pyvista.read(path)
    assert (mesh.n_points, mesh.n_cells) == (23, 28)
    faces = mesh.faces.reshape(-1, 4)
    assert np.all(faces[:, 0] == 3)
    np.testing.assert_array_equal(faces[16:, 1:] - 15, box.mesh.faces)
    np.testing.assert_array_equal(mesh.cell_data["illuminance_lx"][:16], np.repeat(lux[0], 2))
    np.testing.assert_array_equal(mesh.cell_data["surface"], [0] * 16 + [1] * 12)


def _peak_bytes(tmp_path, n_grids: int) -> int:
    import tracemalloc

    grids = [Grid((0, 0, 0), (50.0, 0, 0), (0, 50.0, 0), spacing_m=0.5) for _ in range(n_grids)]
    lux = [np.random.default_rng(k).random(len(g.points)) for k, g in enumerate(grids)]
    tracemalloc.start()
    try:
        write_surfaces(tmp_path / f"g{n_grids}.vtk", grids, lux, extra={"direct_lx": lux})
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_the_mesh_writer_holds_one_surface_at_a_time(tmp_path):
    """Peak memory of write_surfaces does not grow with the number of surfaces (it
    grew linearly when every surface's arrays were concatenated first: three surfaces
    then took about three times one surface's peak)."""
    one, three = _peak_bytes(tmp_path, 1), _peak_bytes(tmp_path, 3)
    assert three < 1.5 * one
