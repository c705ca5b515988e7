"""A scene in false colour by illuminance (meshes, or its calculation grids)."""

from __future__ import annotations

import os
import warnings
from pathlib import Path
from typing import Callable, NamedTuple

import numpy as np

from ..errors import InputError, LuxkitWarning
from ..illuminance import Occluder, illuminance
from ..scene import Scene, SceneSurface, gather, lit_from_behind, load_scene
from ..surfaces import MeshSurface
from ._common import nice_ticks, round_sig, tick_label
from ._three_d import (attach_info, fit_camera, new_plotter, pyvista_module, scalar_bar_args,
                       space_bar_titles)


def _load_scene(scene):
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, os.PathLike)):
        return load_scene(scene)
    raise InputError(f"scene must be a luxkit Scene or the path of a scene file, found "
                     f"{type(scene).__name__}")


def _scene_faces(scene, max_edge_m):
    """(name, MeshSurface) per scene mesh, subdivided for a smooth false colour."""
    meshes = list(scene.meshes.items())
    if max_edge_m is None:
        lo = np.min([m.bounds[0] for _, m in meshes], axis=0)
        hi = np.max([m.bounds[1] for _, m in meshes], axis=0)
        diag = float(np.linalg.norm(hi - lo))
        max_edge_m = float(np.clip(diag / 60.0, 0.02, 1.0))
    return [(name, MeshSurface(mesh, at="faces", max_edge_m=max_edge_m, name=name))
            for name, mesh in meshes]


#: The name of the lux values on a render's surfaces (and of its colour bar).
_LUX_LABEL = "Illuminance (lx)"


class _Lit(NamedTuple):
    """What a render draws: per piece its name, its pyvista surface with the lux as
    cell data (:data:`_LUX_LABEL`), its outline (lines), and the total and direct
    lux (per face or grid point, in the calculation surface's order)."""

    names: list
    surfaces: list
    outlines: list
    lux: list
    direct_lux: list
    words: str      # what the colours are, for the title
    culling: str    # "back" (meshes: faces seen from behind are not drawn) or "none"
    calc: dict      # name -> the calculation surface (MeshSurface or Grid)


def _mesh_poly(mesh):
    pv = pyvista_module()
    faces = np.column_stack([np.full(len(mesh.faces), 3), mesh.faces]).ravel()
    return pv.PolyData(np.asarray(mesh.vertices, dtype=float), faces)


def _lit_meshes(sc, max_edge_m, shadows, interreflections, progress) -> _Lit:
    """The scene's meshes, subdivided, with the light on each face (on its own side)."""
    pieces = _scene_faces(sc, max_edge_m)
    occ = Occluder(sc.occluders) if (shadows and sc.occluders) else None
    direct = _direct_render_lux(sc, pieces, occ, progress)
    lux = _with_interreflections(sc, pieces, direct, interreflections, shadows, progress)
    _warn_back_lit(pieces, lux, sc.luminaires)
    words = ("total illuminance (direct + interreflected)" if lux is not direct else
             f"direct illuminance{' with shadows' if occ is not None else ''}")
    outlines = [_feature_edges(_mesh_poly(sc.meshes[name])) for name, _ in pieces]
    polys = [_mesh_poly(s.mesh) for _, s in pieces]
    for poly, e in zip(polys, lux):
        poly.cell_data[_LUX_LABEL] = e
    return _Lit([n for n, _ in pieces], polys, outlines, lux, direct, words, "back",
                {n: s for n, s in pieces})


def _feature_edges(poly):
    """The outline of a mesh: its boundary and the edges where it folds by 30 degrees or more."""
    return poly.extract_feature_edges(boundary_edges=True, feature_edges=True,
                                      manifold_edges=False, non_manifold_edges=True,
                                      feature_angle=30.0)


def _grid_surface(grid, lux):
    """A Grid's cells as a pyvista StructuredGrid with ``lux`` (one per point) per cell."""
    pv = pyvista_module()
    nu, nv = grid.shape
    a = np.arange(nu + 1) / nu
    b = np.arange(nv + 1) / nv
    corners = (grid.area_origin + a[:, None, None] * grid.area_u
               + b[None, :, None] * grid.area_v)          # (nu + 1, nv + 1, 3)
    surface = pv.StructuredGrid(*(corners[..., k][:, :, None] for k in range(3)))
    surface.cell_data[_LUX_LABEL] = np.asarray(lux, dtype=float).reshape(
        nu, nv).ravel(order="F")
    return surface


def _lit_grids(sc, shadows, interreflections, progress) -> _Lit:
    """The scene's calculation grids (a scene without meshes), with their illuminance.

    :meth:`luxkit.scene.Scene.compute` gives the light of each grid's mode
    (planar, cylindrical, semicylindrical) at its points, one per cell.
    """
    if not sc.surfaces:
        raise InputError(f"{sc.source}: the scene has no meshes and no calculation "
                         "surfaces ([[surface]] grids) to render")
    result = sc.compute(shadows=shadows, interreflections=interreflections,
                        progress=progress)
    surfaces = [_grid_surface(s.surface, e) for s, e in zip(sc.surfaces, result.lux)]
    modes = sorted({s.mode for s in sc.surfaces})
    words = f"{' / '.join(modes)} illuminance on the calculation grids"
    return _Lit([s.name for s in sc.surfaces], surfaces,
                [g.extract_feature_edges(boundary_edges=True, feature_edges=False,
                                         manifold_edges=False, non_manifold_edges=False)
                 for g in surfaces],
                list(result.lux), list(result.direct_lux), words, "none",
                {s.name: s.surface for s in sc.surfaces})


def _warn_back_lit(pieces, lux, luminaires) -> None:
    """A LuxkitWarning per mesh drawn dark because it is lit only from behind."""
    for s in lit_from_behind([SceneSurface(name, m) for name, m in pieces], lux, luminaires):
        warnings.warn(f"mesh {s.name!r} is drawn black and, seen from the lit side, not at "
                      "all: no light reaches the side its normals face, but the luminaires "
                      "light its back (its faces are wound the other way); reverse its faces "
                      "in the mesh file (e.g. trimesh's mesh.invert())", LuxkitWarning,
                      stacklevel=3)


def _direct_render_lux(sc, pieces, occ, progress) -> list[np.ndarray]:
    """Direct lux at the render's faces, ``progress("illuminance", pairs, total)``."""
    total = sum(len(s.points) for _, s in pieces) * len(sc.luminaires)
    out, base = [], 0
    for _, s in pieces:
        cb = None
        if progress is not None:
            def cb(done, _total, _base=base):
                progress("illuminance", _base + done, total)
        out.append(illuminance(s.points, s.normals, sc.luminaires, occ, progress=cb))
        base += len(s.points) * len(sc.luminaires)
    return out


def _with_interreflections(sc, pieces, direct, interreflections, shadows, progress=None):
    """Total lux on the render's faces (``direct`` itself when interreflections are off)."""

    on = sc.reflects if interreflections is None else bool(interreflections)
    if not on:
        return direct
    if not shadows:
        raise InputError(f"{sc.source}: interreflections need the meshes to block light; "
                         "render without shadows shows the direct light only "
                         "(interreflections=False, --direct-only)")
    sol = sc.solve_interreflections(progress=progress)
    indirect = gather(sol, [SceneSurface(name, s) for name, s in pieces], progress=progress)
    return [d + i for d, i in zip(direct, indirect)]


def scene_render(scene, *, size_px=(1400, 1000), off_screen: bool | None = True,
                 cmap: str = "inferno", clim_lx=None, max_edge_m: float | None = None,
                 shadows: bool = True, title: str | None = None,
                 view=(0.45, -1.0, 0.95), interreflections: bool | None = None,
                 progress: Callable[[str, int, int], None] | None = None):
    """A scene's meshes (or, without meshes, its grids) in false colour by illuminance.

    Each mesh is subdivided (faces no longer than ``max_edge_m``) and every
    face is coloured by the illuminance at its centre on its own side (the
    side its normal faces), with shadows from the scene's shadow-casting
    meshes: the total light, direct + interreflected, when the scene's meshes
    reflect (:meth:`luxkit.scene.Scene.compute`), else the direct light. Faces
    turned away from the camera are not drawn, so a room whose surfaces face
    inwards opens like a doll's house towards the viewer. A scene without
    meshes shows its calculation grids (``[[surface]]`` grids), each cell in
    the colour of the illuminance at its point, in the grid's mode (planar,
    cylindrical, semicylindrical), from both sides. Each luminaire is a
    sphere with an arrow along its photometric axis; the colour bar is in lx.

    Parameters
    ----------
    scene : luxkit.scene.Scene or path
        A loaded scene, or a scene file (TOML) for :func:`luxkit.scene.load_scene`.
    size_px : (int, int)
        Window size in pixels.
    off_screen : bool
        Render off screen (default); False opens a window on :meth:`show`.
    cmap : str
        A matplotlib colour map name.
    clim_lx : (float, float), optional
        Colour range in lx (default 0 to a round number above the maximum).
    max_edge_m : float, optional
        Longest face edge after subdivision (default: the scene's diagonal / 60).
    shadows : bool
        Let the scene's shadow-casting meshes block light (interreflections need it).
    title : str, optional
    view : (3,) float
        Direction from the scene towards the camera (default: from the -y side,
        a little from +x, above).
    interreflections : bool or None
        As in :meth:`luxkit.scene.Scene.compute`: None (default) adds them
        when a mesh has a reflectance.
    progress : callable(stage, done, total), optional
        As in :meth:`luxkit.scene.Scene.compute` (a fine render is long):
        ``"illuminance"`` counts point-luminaire pairs over all meshes (or
        grids), then the solver's stages and ``"gather"`` with
        interreflections.

    Returns
    -------
    pyvista.Plotter
        ``plotter.luxkit_info["lux"]`` holds the face (grid: cell)
        illuminances per mesh (grid) name (total), ``["direct_lux"]`` their
        direct part, ``["drawn"]`` ``"meshes"`` or ``"grids"``.

    Examples
    --------
    >>> p = scene_render("data/scenes/office.toml")  # doctest: +SKIP
    >>> save(p, "office.png")                        # doctest: +SKIP
    """
    sc = _load_scene(scene)
    if not sc.luminaires:
        raise InputError(f"{sc.source}: the scene has no luminaires")
    clim = _check_clim(clim_lx)
    lit = (_lit_meshes(sc, max_edge_m, shadows, interreflections, progress) if sc.meshes
           else _lit_grids(sc, shadows, interreflections, progress))
    return _render_lit(sc, lit, size_px=size_px, off_screen=off_screen, cmap=cmap, clim=clim,
                       title=title, view=view)


def result_render(scene, result, *, size_px=(1400, 1000), off_screen: bool | None = True,
                  cmap: str = "inferno", clim_lx=None, title: str | None = None,
                  view=(0.45, -1.0, 0.95), max_edge_m: float | None = None):
    """A computed scene in false colour, from its result: the picture of :func:`scene_render`
    without solving the interreflections again.

    With interreflections (``result.solution``), the solver's patches are drawn in the
    colour of their total illuminance, direct + interreflected, interpolated between
    neighbouring patches' averages (not across folds of 30 degrees or more; the
    interreflected part carries the solver's few per cent of noise per patch); without
    them the meshes are subdivided (``max_edge_m``, as in :func:`scene_render`) and
    coloured by the direct light at each face, with shadows when the result was
    computed with them (computed here, direct light only); a scene without meshes
    shows its calculation grids with ``result.lux``. Luminaires, colour bar and
    camera as in :func:`scene_render`.

    Parameters
    ----------
    scene : luxkit.scene.Scene
    result : luxkit.scene.SceneResult
        ``scene.compute()``.
    size_px, off_screen, cmap, clim_lx, title, view, max_edge_m :
        As for :func:`scene_render`.

    Returns
    -------
    pyvista.Plotter
        ``luxkit_info`` as for :func:`scene_render`.
    """
    sc = _load_scene(scene)
    if not sc.luminaires:
        raise InputError(f"{sc.source}: the scene has no luminaires")
    clim = _check_clim(clim_lx)
    if result.solution is not None:
        lit = _lit_patches(sc, result.solution)
    elif sc.meshes:
        lit = _lit_meshes(sc, max_edge_m, bool(sc.occluders), False, None)
    else:
        lit = _lit_result_grids(result)
    return _render_lit(sc, lit, size_px=size_px, off_screen=off_screen, cmap=cmap, clim=clim,
                       title=title, view=view)


def _lit_patches(sc, sol) -> _Lit:
    """The solver's patches per mesh, each in the colour of its total illuminance."""
    pv = pyvista_module()
    names, polys, outlines, lux, direct = [], [], [], [], []
    for j, name in enumerate(sol.surface_names):
        mine = np.flatnonzero(sol.surface_index == j)
        if not mine.size:
            continue
        tri = np.asarray(sol.triangles[mine], dtype=float).reshape(-1, 3)
        faces = np.column_stack([np.full(len(mine), 3),
                                 np.arange(3 * len(mine)).reshape(-1, 3)]).ravel()
        poly = pv.PolyData(tri, faces)
        total = sol.direct_lx[mine] + sol.indirect_lx[mine]
        poly.cell_data[_LUX_LABEL] = total
        # colours interpolated between the patches' values, not across folds (a wall
        # meets the floor at a corner) - the solver's noise is not drawn as speckles
        poly = poly.clean().compute_normals(cell_normals=False, split_vertices=True,
                                            feature_angle=30.0).cell_data_to_point_data()
        names.append(name)
        polys.append(poly)
        lux.append(total)
        direct.append(np.asarray(sol.direct_lx[mine], dtype=float))
        mesh = sc.meshes.get(name)
        outlines.append(_feature_edges(poly if mesh is None else _mesh_poly(mesh)))
    return _Lit(names, polys, outlines, lux, direct,
                "total illuminance (direct + interreflected, per solver patch)", "back", {})


def _lit_result_grids(result) -> _Lit:
    """The calculation grids of a result, each cell in the colour of its point's lux."""
    pairs = [(s, e) for s, e in zip(result.surfaces, result.lux)
             if not isinstance(s.surface, MeshSurface)]
    if not pairs:
        raise InputError("the result has no meshes and no calculation grids to render")
    surfaces = [_grid_surface(s.surface, e) for s, e in pairs]
    lux = [e for _, e in pairs]  # direct light only (a result with a solution has meshes)
    modes = sorted({s.mode for s, _ in pairs})
    return _Lit([s.name for s, _ in pairs], surfaces,
                [g.extract_feature_edges(boundary_edges=True, feature_edges=False,
                                         manifold_edges=False, non_manifold_edges=False)
                 for g in surfaces], lux, lux,
                f"{' / '.join(modes)} illuminance on the calculation grids", "none",
                {s.name: s.surface for s, _ in pairs})


def _render_lit(sc, lit: _Lit, *, size_px, off_screen, cmap: str, clim, title, view):
    """Draw ``lit`` with the scene's luminaires, texts and camera: the Plotter."""
    emax = max(float(np.max(e)) for e in lit.lux)
    if clim is None:
        clim = (0.0, float(nice_ticks(emax, nbins=8)[-1]) if emax > 0 else 1.0)
    plotter = new_plotter(size_px, off_screen)
    _draw_lit(plotter, lit, cmap, clim)
    space_bar_titles(plotter)
    points = [np.asarray(s.points, dtype=float) for s in lit.surfaces]
    points += _draw_luminaires(plotter, sc.luminaires, np.concatenate(points))
    text = title if title is not None else (
        f"{Path(sc.source).name}\n{lit.words}, max {tick_label(round_sig(emax, 3))} lx")
    top = _render_texts(plotter, text, len(sc.luminaires))
    fit_camera(plotter, np.concatenate(points), view=view, up=(0.0, 0.0, 1.0),
                window=(0.03, 0.15, 0.97, max(top, 0.5)))
    attach_info(plotter, {"kind": "render", "clim": clim, "cmap": cmap, "max_lx": emax,
                      "lux": dict(zip(lit.names, lit.lux)),
                      "direct_lux": dict(zip(lit.names, lit.direct_lux)),
                      "interreflections": lit.lux is not lit.direct_lux,
                      "drawn": "meshes" if lit.culling == "back" else "grids",
                      "surfaces": lit.calc})
    return plotter


def _check_clim(clim_lx) -> tuple[float, float] | None:
    """``clim_lx`` as (low, high) lx, or InputError; None stays None (automatic)."""
    if clim_lx is None:
        return None
    try:
        clim = tuple(float(x) for x in clim_lx)
    except (TypeError, ValueError):
        raise InputError(f"clim_lx must be two illuminances in lx, found {clim_lx!r}") \
            from None
    if len(clim) != 2 or not all(np.isfinite(clim)) or not clim[1] > clim[0] >= 0:
        raise InputError(f"clim_lx must be (low, high) in lx with 0 <= low < high, found "
                         f"{clim_lx!r}")
    return clim[0], clim[1]


def _draw_lit(plotter, lit: _Lit, cmap: str, clim) -> None:
    """The lit surfaces (lux in their cell data) in false colour, with their outlines."""
    label = _LUX_LABEL
    for k, (surface, outline) in enumerate(zip(lit.surfaces, lit.outlines)):
        plotter.add_mesh(surface, scalars=label, cmap=cmap, clim=clim, lighting=False,
                         culling=lit.culling, show_scalar_bar=k == 0,
                         scalar_bar_args=scalar_bar_args(label, n_labels=6, fmt="%.4g"))
        if outline.n_points:
            plotter.add_mesh(outline, color="#9a9a9a", line_width=1.0, lighting=False)


#: Colour of the luminaire glyphs of :func:`scene_render`.
_GLYPH = "#18a0d8"


def _draw_luminaires(plotter, luminaires, points) -> list[np.ndarray]:
    """A sphere and an arrow along the aim per luminaire; the points they cover.

    The glyphs scale with everything in the picture (surfaces and luminaires),
    so a luminaire far from a small mesh is still visible.
    """
    pv = pyvista_module()
    positions = np.array([lum.position for lum in luminaires], dtype=float)
    pts = np.concatenate([points, positions])
    diag = float(np.linalg.norm(pts.max(axis=0) - pts.min(axis=0)))
    covered = []
    for lum in luminaires:
        p = np.asarray(lum.position, dtype=float)
        d = np.asarray(lum.aim_direction, dtype=float)
        plotter.add_mesh(pv.Sphere(radius=0.012 * diag, center=p), color=_GLYPH,
                         lighting=False)
        plotter.add_mesh(pv.Arrow(start=p, direction=d, scale=0.1 * diag, tip_length=0.3,
                                  tip_radius=0.12, shaft_radius=0.04), color=_GLYPH,
                         lighting=False)
        covered.append(np.array([p, p + 0.1 * d * diag]))
    return covered


def _render_texts(plotter, text: str, n_luminaires: int) -> float:
    """The title and, under it, what the glyphs are; the top of the picture left free
    below them (a fraction of its height: the lines have fixed sizes in pixels)."""
    plotter.add_text(text, position="upper_left", font_size=12, color="black")
    # the legend, under the title (VTK's legend box clips its text)
    lines = text.count("\n") + 1
    height = plotter.window_size[1]
    plotter.add_text(f"blue sphere + arrow: luminaire and its aim ({n_luminaires})",
                     position=(6, height - 12 - 26 * lines - 16), font_size=10,
                     color=_GLYPH)
    text_px = 12 + 26 * lines + 16 + 8   # the legend line ends 12 + 26 lines + 16 px down
    return min(0.9, 1.0 - text_px / height)
