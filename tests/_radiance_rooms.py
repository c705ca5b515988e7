"""Radiance (pyradiance's binaries) as the reference for interreflected light.

Shared by tests/test_radiosity.py and benchmarks/bench_radiosity.py. Meshes
become Radiance polygons of grey ``plastic`` (diffuse reflectance rho, no
specular part); luminaires go through ``ies2rad -dm -i 0.02 -f EMPTY.tab -c 1
1 1`` (standards brief: a small illum sphere, no lamp-table depreciation) with
``-m`` carrying the luminaire's scale (maintenance x flux override); ``rtrace
-I+`` gives irradiance and illuminance = 179 (0.265 R + 0.670 G + 0.065 B).
With ``-aa 0`` (no irradiance cache) every sensor point gets its own
``-ad`` hemisphere samples at each of ``-ab`` bounces; ``-lw`` is set low
enough that deep bounces are not cut.
"""

from __future__ import annotations

import os
import subprocess
import time
from pathlib import Path

import numpy as np

try:
    import pyradiance
except ImportError:  # pragma: no cover - optional
    pyradiance = None

PKG = Path(pyradiance.__file__).resolve().parent if pyradiance else None


def _env():
    env = dict(os.environ)
    env["PATH"] = f"{PKG / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["RAYPATH"] = f".{os.pathsep}{PKG / 'lib'}"
    return env


def _run(args, cwd, stdin=None, text=True):
    res = subprocess.run([str(PKG / "bin" / args[0]), *args[1:]], cwd=cwd, env=_env(),
                         input=stdin, capture_output=True, text=text, timeout=3600)
    if res.returncode != 0:
        err = res.stderr if text else res.stderr.decode()
        raise RuntimeError(f"{' '.join(args)} failed: {err.strip()}")
    return res.stdout


def _polygons(mesh, rho, k: int) -> list[str]:
    rho = np.broadcast_to(np.asarray(rho, dtype=float), (len(mesh.faces),))
    lines = []
    for value in np.unique(rho):
        lines.append(f"void plastic m{k}_{value:.6g} 0 0 5 {value:.6g} {value:.6g} {value:.6g} 0 0")
    for f, tri in enumerate(mesh.triangles):
        coords = " ".join(f"{x:.9g}" for x in tri.ravel())
        lines.append(f"m{k}_{rho[f]:.6g} polygon p{k}_{f} 0 0 9 {coords}")
    return lines


def radiance_lux(surfaces, luminaires, points, normals, workdir: Path, *, ab: int = 8,
                 ad: int = 2048, lw: float = 1e-6, lr: int = 100, ies_paths=None):
    """Total illuminance (lux) at points from rtrace, and the rtrace time (s).

    ``surfaces``: (mesh, reflectance) pairs; ``luminaires``: luxkit Luminaires
    aimed straight down without spin (the only pose this helper writes), each
    read from the IES file ``ies_paths[k]`` (default ``lum.dist.meta.source``).
    ``ab=0`` gives the direct part only.
    """
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "EMPTY.tab").write_text("")
    scene = []
    for k, lum in enumerate(luminaires):
        if not np.allclose(lum.rotation, np.eye(3), atol=1e-12):
            raise ValueError("radiance_lux writes untilted, unspun luminaires only")
        src = Path(ies_paths[k] if ies_paths else lum.dist.meta.source)
        name = f"lum{k}"
        (workdir / f"{name}.ies").write_bytes(src.read_bytes())
        _run(["ies2rad", "-dm", "-i", "0.02", "-f", "EMPTY.tab", "-c", "1", "1", "1",
              "-m", f"{lum.scale:.12g}", "-o", name, f"{name}.ies"], workdir)
        scene.append(f"!xform -n {name} -t {' '.join(f'{x:.12g}' for x in lum.position)} "
                     f"{name}.rad")
    for k, (mesh, rho) in enumerate(surfaces):
        scene += _polygons(mesh, rho, k)
    (workdir / "scene.rad").write_text("\n".join(scene) + "\n")
    (workdir / "scene.oct").write_bytes(_run(["oconv", "scene.rad"], workdir, text=False))
    rays = "\n".join(" ".join(f"{x:.9g}" for x in (*p, *n)) for p, n in zip(points, normals))
    t0 = time.perf_counter()
    out = _run(["rtrace", "-h", "-I+", "-ab", str(ab), "-ad", str(ad), "-as", "0", "-aa", "0",
                "-lw", f"{lw:g}", "-lr", str(lr), "-dt", "0", "-dc", "1", "-ds", "0", "scene.oct"], workdir,
               stdin=rays + "\n")
    seconds = time.perf_counter() - t0
    rgb = np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])
    return 179.0 * (0.265 * rgb[:, 0] + 0.670 * rgb[:, 1] + 0.065 * rgb[:, 2]), seconds


def box_room(size=(5.0, 5.0, 3.0)):
    """A closed box room (inward normals) of the given size with a corner at the origin."""
    import trimesh

    box = trimesh.creation.box(bounds=[(0.0, 0.0, 0.0), size])
    return trimesh.Trimesh(box.vertices, box.faces[:, ::-1], process=False)
