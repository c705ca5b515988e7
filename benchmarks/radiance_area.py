"""Radiance references for luxkit's area sources (issue 26): openings that emit.

Run from the repository root (pyradiance installed, the corpus present)::

    PYTHONPATH=$PWD nice -n 10 python3 benchmarks/radiance_area.py [--write]

For each file below, Radiance emits from the file's own luminous opening:
``ies2rad -dm -f EMPTY.tab -c 1 1 1`` **without** ``-i`` (its polygons or ring carry
``brightdata`` with ``flatcorr`` / ``boxcorr``: luminance = I / projected area, uniform
over the opening; the empty lamp table keeps ies2rad from applying lamp depreciation).
Radiance partitions a source into at most 64 pieces (MAXSPART in source.h), too few
0.2 m under a 1.2 m opening, and a partition of a non-rectangular polygon sampled at its
centre (``-dj 0``) can miss the polygon. So each emitting polygon is cut into
rectangles of at most ``piece`` metres and each ring (a disc) into area-true
trapezoids about ``piece`` wide, all with the same modifier (the same luminance:
Radiance's model is unchanged, only sampled finer), and ``-ds 0`` samples each piece
once, at its centre: the midpoint rule over pieces of 5 mm. ies2rad puts a flat
opening 0.25 mm below (and above) z = 0; the receivers move down as much, so that their
distance from the emitting plane is luxkit's (at 0.1 m under a grazing view that
alone is 0.5 %). Then ``rtrace -h -I+ -ab 0 -dj 0 -dt 0 -dc 1 -dr 0 -ds 0``: every
source tested (``-dc 1``, no threshold ``-dt 0``), no relays, deterministic.
Illuminance = 179 (0.265 R + 0.670 G + 0.065 B).

Radiance's own error is measured three ways and printed: the same points with
pieces twice as large (the change bounds the fine run's discretisation error), with
jittered samples (``-dj 1``: a random point of each 10 mm piece per ray; the spread of
one ray and the mean of ``--repeat`` rays), and the Lambertian closed forms (a 0.3 m
disc on its axis, E = pi L sin^2(alpha); a 0.6 x 0.2 m rectangle at points below,
beside and off its corner by Lambert's contour integral, which Howell's catalogue
tabulates as configuration factors).

Receivers: horizontal points (normal +z) 0.2, 0.3, 0.5, 0.8, 1.2, 2, 3 and 5 m below
the photometric centre, under it and offset along x and y (0.1 .. 2 m), and vertical
points beside it (facing back towards it) 0.2 .. 5 m away at 0.2 .. 2 m below its plane.
``--write`` stores the numbers in tests/data/area_radiance.json, which
tests/test_area_sources.py compares luxkit with (luxkit itself is not run here).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CORPUS = Path(os.environ.get("LUXKIT_CORPUS", "/work/shared/photometry/corpus"))
OUT = ROOT / "tests" / "data" / "area_radiance.json"

#: (name, file, kind): three real files (rectangular, circular, linear with luminous
#: sides) and luxkit's sample linear luminaire.
FILES = [
    ("rectangular", CORPUS / "luxcore/ASA_15M_R2.ies", "Acuity ASA, 0.378 m square"),
    ("circular", CORPUS / "photon-v2/1.ies", "ERCO Panarc, 0.262 m disc"),
    ("linear", CORPUS / "radiance/examp1.ies", "Ledalite, 1.23 x 0.26 x 0.09 m box"),
    ("sample", ROOT / "data/ies_samples/office.ies", "luxkit sample, 1.2 x 0.2 m"),
]

FINE = {"piece": 0.005, "ds": 0.0, "dj": 0.0}
COARSE = {"piece": 0.01, "ds": 0.0, "dj": 0.0}
JITTER = {"piece": 0.01, "ds": 0.0, "dj": 1.0}


def _pyradiance() -> Path:
    import pyradiance

    return Path(pyradiance.__file__).resolve().parent


def _run(args, cwd: Path, stdin: str | None = None) -> str:
    pkg = _pyradiance()
    env = dict(os.environ)
    env["PATH"] = f"{pkg / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["RAYPATH"] = f".{os.pathsep}{pkg / 'lib'}"
    res = subprocess.run([str(pkg / "bin" / args[0]), *args[1:]], cwd=cwd, env=env,
                         input=stdin, capture_output=True, text=True, timeout=7200)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(args)}: {res.stderr.strip()}")
    return res.stdout


def _octree(work: Path) -> None:
    """work/scene.oct from work/scene.rad (oconv)."""
    octree = subprocess.run([str(_pyradiance() / "bin" / "oconv"), "scene.rad"], cwd=work,
                            capture_output=True, timeout=600,
                            env={**os.environ, "RAYPATH": f".{os.pathsep}"
                                 f"{_pyradiance() / 'lib'}"})
    if octree.returncode != 0:
        raise RuntimeError(octree.stderr.decode())
    (work / "scene.oct").write_bytes(octree.stdout)


def _primitives(text: str):
    """The primitives of a Radiance file: (modifier, type, name, [strings], [ints], [reals])."""
    tokens = []
    for line in text.splitlines():
        line = line.split("#", 1)[0] if not line.lstrip().startswith("!") else ""
        tokens += line.split()
    out, k = [], 0
    while k < len(tokens):
        mod, typ, name = tokens[k:k + 3]
        k += 3
        args = []
        for _ in range(3):
            n = int(tokens[k])
            args.append(tokens[k + 1:k + 1 + n])
            k += 1 + n
        out.append((mod, typ, name, *args))
    return out


def _flat_offset_m(prims) -> float:
    """ies2rad puts a flat opening's downward surface a little below z = 0 (-0.00025 m;
    the upward one as far above): that z, so the receivers keep their distance from the
    emitting plane (0 for a box, whose faces lie where luxkit's do)."""
    z = []
    for _mod, typ, _name, _s, _i, r in prims:
        if typ == "polygon":
            z += [float(x) for x in r[2::3]]
        elif typ == "ring":
            z.append(float(r[2]))
    return min(z) if z and max(z) - min(z) < 0.001 else 0.0


def _write(prims) -> str:
    lines = []
    for mod, typ, name, s, i, r in prims:
        lines.append(f"{mod} {typ} {name}\n{len(s)} {' '.join(s)}\n{len(i)} {' '.join(i)}\n"
                     f"{len(r)} {' '.join(r)}")
    return "\n".join(lines) + "\n"


def _split(prims, piece: float, rings: bool = True):
    """Polygons (rectangles) cut into pieces of at most ``piece`` m; discs (rings of
    inner radius 0) into area-true trapezoids unless ``rings`` is False. Annuli stay
    whole (Radiance aims at a source's centre, which an annulus does not contain)."""
    out = []
    for mod, typ, name, s, i, r in prims:
        if typ == "polygon" and len(r) == 12:
            v = np.array([float(x) for x in r]).reshape(4, 3)
            a, b = v[1] - v[0], v[3] - v[0]
            na = max(1, math.ceil(np.linalg.norm(a) / piece))
            nb = max(1, math.ceil(np.linalg.norm(b) / piece))
            for p in range(na):
                for q in range(nb):
                    c = [v[0] + a * (p + dp) / na + b * (q + dq) / nb
                         for dp, dq in ((0, 0), (1, 0), (1, 1), (0, 1))]
                    out.append((mod, "polygon", f"{name}.{p}.{q}", [], [],
                                [f"{x:.9g}" for x in np.ravel(c)]))
        elif typ == "ring" and float(r[6]) == 0.0 and rings:
            out += _disc_pieces(mod, name, [float(x) for x in r], piece)
        else:
            out.append((mod, typ, name, s, i, r))
    return out


def _disc_pieces(mod: str, name: str, ring: list, piece: float):
    """A ring source (a disc) as trapezoids of about ``piece`` m in concentric bands,
    each with its corners pushed out by sqrt(delta / sin(delta)) so that it has the
    true area of its sector (the luminance multiplier of ies2rad is 1 / true area)."""
    c, n, radius = np.array(ring[:3]), np.array(ring[3:6]), ring[7]
    n = n / np.linalg.norm(n)
    u = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)   # (u, v, n) right-handed: counterclockwise in (u, v) faces n
    bands = max(1, math.ceil(radius / piece))
    out = []
    for k in range(bands):
        a, b = radius * k / bands, radius * (k + 1) / bands
        m = max(8, math.ceil(2 * math.pi * b / piece))
        delta = 2 * math.pi / m
        f = math.sqrt(delta / math.sin(delta))
        for j in range(m):
            t0, t1 = j * delta, (j + 1) * delta
            corners = [(b, t0), (b, t1)] + ([(a, t1), (a, t0)] if a > 0 else [(0.0, 0.0)])
            pts = [c + f * rr * (math.cos(t) * u + math.sin(t) * v) for rr, t in corners]
            out.append((mod, "polygon", f"{name}.{k}.{j}", [], [],
                        [f"{x:.9g}" for x in np.ravel(pts)]))
    return out


def radiance_lux(ies_text: str, points, normals, settings: dict, repeat: int = 1):
    """Illuminance (lux) at points from ``ies_text`` at the origin, untilted, as Radiance
    emits it from the opening; with ``repeat`` > 1 the mean and spread of that many
    rays per point (jittered settings)."""
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        (work / "EMPTY.tab").write_text("")
        (work / "lum.ies").write_text(ies_text)
        _run(["ies2rad", "-dm", "-f", "EMPTY.tab", "-c", "1", "1", "1", "-o", "lum", "lum.ies"],
             work)
        prims = _primitives((work / "lum.rad").read_text())
        (work / "scene.rad").write_text(_write(_split(prims, settings["piece"])))
        points = np.array(points, dtype=float) + [0.0, 0.0, _flat_offset_m(prims)]
        _octree(work)
        rays = "\n".join(" ".join(f"{x:.9g}" for x in (*p, *n))
                         for p, n in zip(points, normals) for _ in range(repeat))
        out = _run(["rtrace", "-h", "-I+", "-ab", "0", "-dj", f"{settings['dj']:g}", "-dt", "0",
                    "-dc", "1", "-dr", "0", "-ds", f"{settings['ds']:g}", "scene.oct"], work,
                   stdin=rays + "\n")
    rgb = np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])
    lux = (179.0 * (0.265 * rgb[:, 0] + 0.670 * rgb[:, 1] + 0.065 * rgb[:, 2])).reshape(-1, repeat)
    return lux.mean(axis=1), lux.std(axis=1, ddof=1) if repeat > 1 else np.zeros(len(lux))


def receivers():
    """(points, normals, labels): horizontal points below and vertical points beside."""
    pts, nrm, lab = [], [], []
    for depth in (0.2, 0.3, 0.5, 0.8, 1.2, 2.0, 3.0, 5.0):
        pts.append((0.0, 0.0, -depth))
        for off in (0.1, 0.3, 0.6, 1.0, 2.0):
            pts += [(off, 0.0, -depth), (0.0, off, -depth)]
    nrm += [(0.0, 0.0, 1.0)] * len(pts)
    lab += ["below"] * len(pts)
    for dist in (0.2, 0.3, 0.5, 1.0, 2.0, 5.0):
        for depth in (0.2, 0.5, 1.0, 2.0):
            for axis in (0, 1):
                p = [0.0, 0.0, -depth]
                p[axis] = dist
                n = [0.0, 0.0, 0.0]
                n[axis] = -1.0
                pts.append(tuple(p))
                nrm.append(tuple(n))
                lab.append("beside")
    return np.array(pts), np.array(nrm), lab


def lambertian_ies(shape: str, l: float, w: float, luminance: float = 1000.0) -> str:
    """An LM-63-2002 file: a Lambertian downward emitter of the given opening (metres)."""
    g = np.arange(0.0, 90.01, 2.5)
    area = l * w if shape == "rectangle" else math.pi * l * w / 4.0
    cd = luminance * area * np.cos(np.radians(g))
    cd[-1] = 0.0
    width, length = (w, l) if shape == "rectangle" else (-w, -l)
    return "\n".join([
        "IESNA:LM-63-2002", "[TEST] Lambertian test emitter", "TILT=NONE",
        f"1 -1 1 {len(g)} 1 1 2 {width:g} {length:g} 0", "1 1 1",
        " ".join(f"{x:g}" for x in g), "0", " ".join(f"{x:.9g}" for x in cd), ""])


def _contour_lux(points, normals, vertices, luminance):
    """Lambert's contour integral: E at points of a Lambertian polygon (its front side)."""
    r = vertices[None] - points[:, None]
    r1 = np.roll(r, -1, axis=1)
    cross = np.cross(r, r1)
    norm = np.linalg.norm(cross, axis=2)
    cos = np.einsum("pkd,pkd->pk", r, r1) / (np.linalg.norm(r, axis=2) * np.linalg.norm(r1, axis=2))
    gamma = np.arccos(np.clip(cos, -1.0, 1.0))
    g = np.einsum("pd,pkd->pk", normals, cross) / np.where(norm > 0, norm, 1.0)
    return np.abs(0.5 * luminance * (gamma * g).sum(axis=1))


def closed_form_check() -> dict:
    """Radiance's own error against the Lambertian closed forms (fine settings)."""
    h = np.array([0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0])
    pts = np.c_[np.zeros_like(h), np.zeros_like(h), -h]
    up = np.tile([0.0, 0.0, 1.0], (len(h), 1))
    disc, _ = radiance_lux(lambertian_ies("disc", 0.3, 0.3), pts, up, FINE)
    exact_disc = math.pi * 1000.0 * 0.15 ** 2 / (0.15 ** 2 + h ** 2)
    p2 = np.array([(x, y, -z) for z in (0.1, 0.3, 1.0, 3.0) for x, y in
                   ((0, 0), (0.3, 0), (0.6, 0.2), (1.0, 0.5))])
    up2 = np.tile([0.0, 0.0, 1.0], (len(p2), 1))
    rect, _ = radiance_lux(lambertian_ies("rectangle", 0.6, 0.2), p2, up2, FINE)
    verts = np.array([[-0.3, -0.1, 0], [0.3, -0.1, 0], [0.3, 0.1, 0], [-0.3, 0.1, 0.0]])
    exact_rect = _contour_lux(p2, up2, verts, 1000.0)
    return {"disc_on_axis_rel": (disc / exact_disc - 1.0).tolist(),
            "rectangle_rel": (rect / exact_rect - 1.0).tolist()}


def _mesh_polygons(mesh, rho, k: int) -> list[str]:
    """A mesh as Radiance polygons of grey plastic (diffuse reflectance rho, no specular)."""
    rho = np.broadcast_to(np.asarray(rho, dtype=float), (len(mesh.faces),))
    lines = [f"void plastic m{k}_{v:.6g} 0 0 5 {v:.6g} {v:.6g} {v:.6g} 0 0" for v in np.unique(rho)]
    for f, tri in enumerate(mesh.triangles):
        lines.append(f"m{k}_{rho[f]:.6g} polygon p{k}_{f} 0 0 9 "
                     + " ".join(f"{x:.9g}" for x in tri.ravel()))
    return lines


def _sphere_grid(lum, spacing: float) -> np.ndarray:
    """Offsets (n, 3) of the cell centres of a flat rectangular opening cut into cells of
    at most ``spacing`` m (one cell, the centre, for any other opening)."""
    op = lum.dist.meta.opening
    if op is None or op.shape != "rectangular" or op.height_m > 0:
        return np.zeros((1, 3))
    nx, ny = (max(1, math.ceil(d / spacing)) for d in (op.length_m, op.width_m))
    xs = (np.arange(nx) + 0.5) / nx * op.length_m - op.length_m / 2
    ys = (np.arange(ny) + 0.5) / ny * op.width_m - op.width_m / 2
    return np.array([(x, y, 0.0) for x in xs for y in ys])


def office_lux(piece: float, ab: int, ad: int, points, normals, rings: bool = True,
               blocking: bool = True, lw: float = 1e-9, point: bool = False,
               grid: float | None = None) -> np.ndarray:
    """rtrace lux at points of the sample office: its meshes (the file's reflectances)
    and its luminaires emitting from their openings (ies2rad without -i, -m the
    luminaire's scale, polygons cut to ``piece``, discs too unless ``rings`` is False);
    ``ab`` 0 gives the direct light, ``lw`` is rtrace's -lw (1e-9; 1e-7 gave the same
    desk top within 0.1 %). ``point``: the luminaires as the point-source reference
    writes them (``ies2rad -i 0.02``); ``grid``: a flat rectangular opening as a grid of
    5 mm spheres (``-i 0.005``, each with its share of the flux) at most ``grid`` m
    apart, which emit as the opening does where the spacing is small beside the
    distance and, unlike Radiance's emitting polygons, hide nothing from the
    interreflected light (polygons are black to ambient rays, as ``light`` and as
    ``illum``: ``blocking`` False only turns ``light`` into ``illum``)."""
    import luxkit

    scene = luxkit.load_scene(ROOT / "data/scenes/office.toml")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        (work / "EMPTY.tab").write_text("")
        lines = []
        for k, lum in enumerate(scene.luminaires):
            if not np.allclose(lum.rotation, np.eye(3), atol=1e-12):
                raise ValueError("office_lux writes untilted, unspun luminaires only")
            (work / f"l{k}.ies").write_bytes(Path(lum.dist.meta.source).read_bytes())
            at = _sphere_grid(lum, grid) if grid else None
            sphere = ["-i", "0.005" if at is not None else "0.02"] if point or grid else []
            scale = lum.scale / (1 if at is None else len(at))
            _run(["ies2rad", "-dm", *sphere, "-f", "EMPTY.tab", "-c", "1", "1", "1",
                  "-m", f"{scale:.12g}", "-o", f"l{k}", f"l{k}.ies"], work)
            prims = _primitives((work / f"l{k}.rad").read_text())
            if at is not None:
                prims = [q for q in prims if q[1] != "sphere"] + [
                    (mod, typ, f"{name}.{j}", s_, i_,
                     [f"{float(r_[0]) + o[0]:.9g}", f"{float(r_[1]) + o[1]:.9g}",
                      f"{float(r_[2]) + o[2]:.9g}", r_[3]])
                    for mod, typ, name, s_, i_, r_ in prims if typ == "sphere"
                    for j, o in enumerate(at)]
            moved = []
            for mod, typ, name, s_, i_, r_ in _split(prims, piece, rings):
                if typ in ("polygon", "ring", "sphere"):
                    v = [float(x) for x in r_]
                    step = {"polygon": 3, "ring": 8, "sphere": 4}[typ]
                    for j in range(0, len(v), step):
                        v[j:j + 3] = list(np.add(v[j:j + 3], lum.position))
                    r_ = [f"{x:.9g}" for x in v]
                if typ == "light" and not blocking:
                    typ = "illum"
                moved.append((mod, typ, name, s_, i_, r_))
            lines.append(_write(moved))
        for k, refl in enumerate(scene.reflectors()):
            lines += _mesh_polygons(refl.mesh, refl.reflectance, k)
        (work / "scene.rad").write_text("\n".join(lines) + "\n")
        _octree(work)
        rays = "\n".join(" ".join(f"{x:.9g}" for x in (*p, *n)) for p, n in zip(points, normals))
        out = _run(["rtrace", "-h", "-I+", "-ab", str(ab), "-ad", str(ad), "-as", "0", "-aa", "0",
                    "-lw", f"{lw:g}", "-lr", "100", "-dj", "0", "-dt", "0", "-dc", "1", "-dr", "0",
                    "-ds", "0", "scene.oct"], work, stdin=rays + "\n")
    rgb = np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])
    return 179.0 * (0.265 * rgb[:, 0] + 0.670 * rgb[:, 1] + 0.065 * rgb[:, 2])


#: The spacing (m) of the 5 mm illum spheres that stand for the desk light's opening in
#: the office's interreflection run (office_lux ``grid``): Radiance's emitting polygons
#: are black to ambient rays, so they hide the bright ceiling above the desk light from
#: the desk (measured at 8 desk points, -ab 1 -ad 2048: 29.45 lx with the polygons,
#: 34.32 lx with the spheres, 35.24 lx with one -i 0.02 sphere); luxkit's luminaires, like
#: the -i spheres of the point-source reference, hide nothing. The grid's direct light on
#: the desk is the 10 mm opening's within 0.003 %.
GRID_M = 0.05

#: The openings' pieces (m) of the office's run with Radiance's emitting polygons
#: (``blocking``): every ambient hit tests every piece (-dc 1), so 5 mm pieces would take
#: hours; 0.2 against 0.1 m changed the desk top's first bounce by 0.14 %.
INDIRECT_PIECE_M = 0.2


def office(ab: int, ad: int, blocking: bool = False) -> dict:
    """The sample office's desk top, total light with area sources: rtrace's direct
    light from the openings in 10 mm pieces plus its interreflected light (total -
    direct of one run with the desk light as a GRID_M grid of small illum spheres, -ab
    ``ab`` -ad ``ad``: the same deterministic direct sampling in both, so the difference
    is the interreflected light alone); ``indirect_avg_lx_blocking`` (``blocking``) is
    that light with the openings as Radiance's emitting polygons, which hide the room
    from it like a housing would (luxkit leaves housings out)."""
    import luxkit

    scene = luxkit.load_scene(ROOT / "data/scenes/office.toml")
    desk = [s.surface for s in scene.surfaces if s.name == "desk top"][0]
    pts, nrm = desk.points, np.broadcast_to(desk.normals, desk.points.shape)
    t0 = time.perf_counter()
    direct = office_lux(0.01, 0, 0, pts, nrm)
    coarse_direct = office_lux(INDIRECT_PIECE_M, 0, 0, pts, nrm, grid=GRID_M)
    total = office_lux(INDIRECT_PIECE_M, ab, ad, pts, nrm, grid=GRID_M)
    blocked = (office_lux(INDIRECT_PIECE_M, ab, ad, pts, nrm, rings=False) if blocking
               else None)
    blocked_direct = (office_lux(INDIRECT_PIECE_M, 0, 0, pts, nrm, rings=False) if blocking
                      else None)
    seconds = time.perf_counter() - t0
    indirect = total - coarse_direct
    w = np.asarray(desk.weights, dtype=float)
    avg = lambda e: float(np.average(e, weights=w))  # noqa: E731
    how = (f"benchmarks/radiance_area.py --office-only --office {ab},{ad} --write: direct = "
           "rtrace -ab 0 with the openings (ies2rad without -i) in 10 mm pieces; indirect = "
           f"(rtrace -ab {ab} -ad {ad} -aa 0 -as 0 -lw 1e-9 -lr 100) - (-ab 0) with the desk "
           f"light as a {GRID_M:g} m grid of ies2rad -i 0.005 spheres; -dj 0 -dt 0 -dc 1 -dr 0 "
           "-ds 0; desk-top points, area-weighted mean")
    return {"how": how, "points": len(pts), "ab": ab, "ad": ad, "direct_avg_lx": avg(direct),
            "direct_avg_lx_grid": avg(coarse_direct), "indirect_avg_lx": avg(indirect),
            "total_avg_lx": avg(direct + indirect),
            "grid_m": GRID_M, "indirect_avg_lx_blocking":
            None if blocked is None else avg(blocked - blocked_direct),
            "seconds": seconds}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"store the numbers in {OUT}")
    ap.add_argument("--repeat", type=int, default=16, help="rays per point of the jittered run")
    ap.add_argument("--office", default="10,1024", metavar="AB,AD",
                    help="rtrace -ab, -ad of the office's interreflections ('' skips it)")
    ap.add_argument("--office-only", action="store_true",
                    help="only the office (--write then keeps the stored files' numbers)")
    args = ap.parse_args()
    pts, nrm, lab = receivers()
    t0 = time.perf_counter()
    if args.office_only:
        doc = json.loads(OUT.read_text())
        doc["office"] = off = office(*(int(x) for x in args.office.split(",")))
        print(json.dumps(off), flush=True)
        if args.write:
            OUT.write_text(json.dumps(doc, indent=1) + "\n")
        return
    doc = {"settings": {"fine": FINE, "coarse": COARSE, "jitter": JITTER,
                        "ies2rad": "ies2rad -dm -f EMPTY.tab -c 1 1 1 (no -i)",
                        "rtrace": "rtrace -h -I+ -ab 0 -dj DJ -dt 0 -dc 1 -dr 0 -ds DS"},
           "points": pts.tolist(), "normals": nrm.tolist(), "labels": lab, "files": {}}
    check = closed_form_check()
    doc["radiance_closed_forms"] = check
    print("Radiance (fine) against the closed forms: disc on axis "
          f"{max(map(abs, check['disc_on_axis_rel'])):.2%} at most, rectangle "
          f"{max(map(abs, check['rectangle_rel'])):.2%} at most")
    for key, path, what in FILES:
        text = path.read_text(encoding="latin-1")
        fine, _ = radiance_lux(text, pts, nrm, FINE)
        coarse, _ = radiance_lux(text, pts, nrm, COARSE)
        jit, spread = radiance_lux(text, pts, nrm, JITTER, repeat=args.repeat)
        big = fine > 0.01 * fine.max()
        d_coarse = float(np.max(np.abs(coarse[big] / fine[big] - 1.0)))
        d_jit = float(np.max(np.abs(jit[big] / fine[big] - 1.0)))
        noise = float(np.max(spread[big] / fine[big]))
        rel = str(path.relative_to(CORPUS)) if path.is_relative_to(CORPUS) else \
            str(path.relative_to(ROOT))
        doc["files"][key] = {"file": rel, "what": what, "lux": fine.tolist(),
                             "coarse_max_rel": d_coarse, "jitter_mean_max_rel": d_jit,
                             "jitter_ray_spread_max_rel": noise}
        print(f"{key:12s} {rel:32s} Emax {fine.max():9.1f} lx; coarse vs fine {d_coarse:.3%}, "
              f"jittered mean of {args.repeat} vs fine {d_jit:.3%} (one jittered ray's spread "
              f"up to {noise:.1%}) where E > 1 % of the max")
    if args.office:
        ab, ad = (int(x) for x in args.office.split(","))
        doc["office"] = off = office(ab, ad)
        print(f"office desk top (area sources): direct {off['direct_avg_lx']:.2f} lx "
              f"(the sphere grid's {off['direct_avg_lx_grid']:.2f}), interreflected "
              f"{off['indirect_avg_lx']:.2f} lx (-ab {ab} -ad {ad}), total "
              f"{off['total_avg_lx']:.2f} lx ({off['seconds']:.0f} s)")
    print(f"({time.perf_counter() - t0:.0f} s)")
    if args.write:
        OUT.write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
