"""Interreflected light: luxkit.radiosity against Radiance rtrace, and a large mesh.

Run from the repository root::

    PYTHONPATH=$PWD python3 benchmarks/bench_radiosity.py            # all four parts
    PYTHONPATH=$PWD python3 benchmarks/bench_radiosity.py --only-scene
    PYTHONPATH=$PWD python3 benchmarks/bench_radiosity.py --large 1000000 --skip-radiance

1. The 5 x 5 x 3 m box room (rho 0.8, one sample downlight), 100 work-plane
   points, and 2. the sample office (ceiling 0.7, walls 0.5, floor 0.2, desk
   0.4) on its work plane and desk top: luxkit (solve + final gather + direct,
   at the default settings) against rtrace -aa 0 at a ladder of -ad values on
   the same points in the same run. The reference is rtrace at the highest
   -ad; every run is compared with it (Eavg difference, and the largest point
   difference where E > 10 % of the maximum), and the time ratio is printed for
   each rung. The rungs' errors include the reference's own noise.
3. The scene path: ``luxkit illuminance data/scenes/office.toml`` (total light, the
   reflectances of the scene file) and ``--direct-only``, each timed as a whole
   command in a fresh process (best of ``--repeat``; the numba cache warm), and
   Scene.compute's parts in one process (direct light, solve, final gather).
4. A large mesh: a 20 x 20 x 4 m hall whose surfaces are cut into about
   ``--large`` triangles (default 1,000,000), lit by a 4 x 4 array of
   downlights; prints patches, rays, iterations, times and the peak RSS
   (resource.getrusage) of the solve and of a final gather at 10,000 points.
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import luxkit  # noqa: E402
from luxkit import radiosity  # noqa: E402
from luxkit.illuminance import Luminaire, Occluder, illuminance  # noqa: E402

from _radiance_rooms import box_room, pyradiance, radiance_lux  # noqa: E402


def _ours(surfaces, luminaires, pts, nrm):
    t0 = time.perf_counter()
    sol = radiosity.solve(surfaces, luminaires)
    meshes = [m for m, _ in surfaces]
    e = illuminance(pts, nrm, luminaires, Occluder(meshes)) + sol.indirect_illuminance(pts, nrm)
    return e, time.perf_counter() - t0, sol


def _errors(e, ref):
    big = ref > 0.1 * ref.max()
    return e.mean() / ref.mean() - 1.0, float(np.max(np.abs(e[big] / ref[big] - 1.0)))


def compare(title, surfaces, luminaires, pts, nrm, *, ab, ladder, ref_ad):
    print(f"\n== {title}: {len(pts)} points, rtrace -ab {ab} -aa 0 -lr 100 ==")
    radiosity.solve(surfaces, luminaires, patch_size_m=10.0)  # compile / load the kernels
    e, t_ours, sol = _ours(surfaces, luminaires, pts, nrm)
    with tempfile.TemporaryDirectory() as tmp:
        ref, t_ref = radiance_lux(surfaces, luminaires, pts, nrm, Path(tmp) / "ref", ab=ab,
                                  ad=ref_ad, lw=1e-9)
        runs = []
        for ad in ladder:
            r, t = radiance_lux(surfaces, luminaires, pts, nrm, Path(tmp) / str(ad), ab=ab,
                                ad=ad, lw=1e-9)
            runs.append((ad, r, t))
    avg, worst = _errors(e, ref)
    print(f"reference rtrace -ad {ref_ad}: Eavg {ref.mean():.2f} lx, {t_ref:.1f} s")
    print(f"luxkit: Eavg {e.mean():.2f} lx ({avg:+.3%}), worst point {worst:.3%}, "
          f"{t_ours:.2f} s ({sol.n_patches} patches, {sol.rays_per_patch} rays/patch, "
          f"{sol.iterations} sweeps, residual {sol.residual:.1e}, solve {sol.seconds:.2f} s)")
    for ad, r, t in runs:
        a, w = _errors(r, ref)
        print(f"rtrace -ad {ad:5d}: Eavg {r.mean():.2f} lx ({a:+.3%}), worst point {w:.3%}, "
              f"{t:.1f} s, {t / t_ours:.0f}x luxkit's time")
    print(f"rtrace -ad {ref_ad} (the reference): {t_ref / t_ours:.0f}x luxkit's time")


def box(args):
    room = box_room((5.0, 5.0, 3.0))
    lum = Luminaire(luxkit.read(ROOT / "data/ies_samples/downlight.ies"),
                    position=(2.5, 2.5, 2.9))
    x, y = np.meshgrid(np.arange(0.25, 5, 0.5), np.arange(0.25, 5, 0.5))
    pts = np.c_[x.ravel(), y.ravel(), np.full(x.size, 0.8)]
    nrm = np.tile([0, 0, 1.0], (len(pts), 1))
    compare("box room 5 x 5 x 3 m, rho 0.8", [(room, 0.8)], [lum], pts, nrm, ab=40,
            ladder=args.ladder, ref_ad=args.ref_ad)


def office(args):
    scene = luxkit.load_scene(ROOT / "data/scenes/office.toml")
    surfaces = [(r.mesh, r.reflectance) for r in scene.reflectors()]   # the file's rho
    grids = [s.surface for s in scene.surfaces if s.name in ("work plane", "desk top")]
    pts = np.vstack([g.points for g in grids])
    nrm = np.vstack([g.normals for g in grids])
    compare("sample office, work plane + desk top", surfaces, scene.luminaires, pts, nrm,
            ab=16, ladder=args.ladder, ref_ad=args.ref_ad)


def scene_path(args):
    import subprocess

    office = ROOT / "data/scenes/office.toml"
    print(f"\n== scene path: luxkit illuminance {office.relative_to(ROOT)} ==")
    env = {**__import__("os").environ, "PYTHONPATH": str(ROOT)}
    for extra in ([], ["--direct-only"]):
        cmd = [sys.executable, "-m", "cli.main", "illuminance", str(office), "--json", *extra]
        subprocess.run(cmd, env=env, capture_output=True, check=True)   # warm the caches
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            out = subprocess.run(cmd, env=env, capture_output=True, check=True, text=True)
            times.append(time.perf_counter() - t0)
        import json

        doc = json.loads(out.stdout)
        wp = {r["name"]: r for r in doc["surfaces"]}["work plane"]
        parts = ""
        if "direct" in doc:
            d = {r["name"]: r for r in doc["direct"]["surfaces"]}["work plane"]
            parts = (f" = {d['e_avg_lx']:.1f} direct + {wp['e_avg_lx'] - d['e_avg_lx']:.1f} "
                     f"indirect; solver {doc['solver']['patches']} patches, "
                     f"{doc['solver']['iterations']} sweeps, {doc['solver']['seconds']:.2f} s")
        print(f"luxkit illuminance office.toml {' '.join(extra) or '(total light)':15s}: "
              f"{min(times):.2f} s whole command; work plane Eavg {wp['e_avg_lx']:.1f} lx"
              f"{parts}")
    scene = luxkit.load_scene(office)
    scene.compute()                                        # warm
    t0 = time.perf_counter()
    direct = scene.compute(interreflections=False)
    t_direct = time.perf_counter() - t0
    t0 = time.perf_counter()
    sol = scene.solve_interreflections()
    t_solve = time.perf_counter() - t0
    from luxkit.scene import gather

    t0 = time.perf_counter()
    gather(sol, scene.surfaces)
    t_gather = time.perf_counter() - t0
    pts = sum(len(e) for e in direct.lux)
    print(f"Scene.compute parts ({pts} points): direct {t_direct:.2f} s, solve {t_solve:.2f} s, "
          f"final gather {t_gather:.2f} s")


def hall(n_target: int, rho: float = 0.6):
    """A 20 x 20 x 4 m closed hall (inward normals) cut into about n_target triangles."""
    size = np.array([20.0, 20.0, 4.0])
    area = 2 * (size[0] * size[1] + size[0] * size[2] + size[1] * size[2])
    step = math.sqrt(2.0 * area / n_target)
    parts = []
    for axis in range(3):
        u, v = [a for a in range(3) if a != axis]
        nu, nv = max(1, round(size[u] / step)), max(1, round(size[v] / step))
        a, b = np.meshgrid(np.linspace(0, size[u], nu + 1), np.linspace(0, size[v], nv + 1),
                           indexing="ij")
        for side in (0.0, size[axis]):
            verts = np.zeros((a.size, 3))
            verts[:, u], verts[:, v], verts[:, axis] = a.ravel(), b.ravel(), side
            i, j = np.meshgrid(np.arange(nu), np.arange(nv), indexing="ij")
            v00 = (i * (nv + 1) + j).ravel()
            f = np.concatenate([np.c_[v00, v00 + nv + 1, v00 + nv + 2],
                                np.c_[v00, v00 + nv + 2, v00 + 1]])
            m = trimesh.Trimesh(verts, f, process=False)
            inward = np.zeros(3)
            inward[axis] = 1.0 if side == 0.0 else -1.0
            if m.face_normals[0] @ inward < 0:
                m = trimesh.Trimesh(verts, f[:, ::-1], process=False)
            parts.append(m)
    return trimesh.util.concatenate(parts), rho


def large(n_target: int):
    mesh, rho = hall(n_target)
    dist = luxkit.read(ROOT / "data/ies_samples/downlight.ies")
    lums = [Luminaire(dist, position=(2.5 + 5 * i, 2.5 + 5 * j, 3.9))
            for i in range(4) for j in range(4)]
    print(f"\n== large mesh: {len(mesh.faces)} triangles, rho {rho}, {len(lums)} downlights ==")
    radiosity.solve([(box_room((1.0, 1.0, 1.0)), 0.5)], lums[:1], patch_size_m=1.0)
    last = {}

    def progress(stage, done, total):
        if last.get(stage, -1) < 0 or done == total or done - last[stage] >= total / 10:
            last[stage] = done
            print(f"  {stage}: {done}/{total}", flush=True)

    t0 = time.perf_counter()
    sol = radiosity.solve([(mesh, rho)], lums, progress=progress)
    t_solve = time.perf_counter() - t0
    rss_solve = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"solve: {sol.n_patches} patches, {sol.rays_per_patch} rays/patch, {sol.iterations} "
          f"sweeps, residual {sol.residual:.1e}, {t_solve:.1f} s, peak RSS {rss_solve:.0f} MB")
    rng = np.random.default_rng(0)
    pts = np.c_[rng.uniform(1, 19, (10_000, 2)), np.full(10_000, 0.8)]
    t0 = time.perf_counter()
    e = sol.indirect_illuminance(pts, [0, 0, 1])
    t_gather = time.perf_counter() - t0
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    closed = sol.emitted_lm * rho / (mesh.area * (1 - rho))
    print(f"gather at 10000 points ({radiosity.GATHER_RAYS} rays each): {t_gather:.1f} s, "
          f"Eavg {e.mean():.1f} lx (the hall's mean over all surfaces: {closed:.1f} lx), "
          f"peak RSS {rss:.0f} MB")
    print(f"energy: absorbed {sol.absorbed_lm:.1f} lm of {sol.emitted_lm:.1f} lm emitted "
          f"({sol.absorbed_lm / sol.emitted_lm - 1:+.3%})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--large", type=int, default=1_000_000, help="triangles (0: skip)")
    ap.add_argument("--skip-radiance", action="store_true")
    ap.add_argument("--ladder", type=int, nargs="+", default=[128, 512])
    ap.add_argument("--ref-ad", type=int, default=2048)
    ap.add_argument("--repeat", type=int, default=3, help="runs of the scene-path command")
    ap.add_argument("--only-scene", action="store_true", help="only the scene path (part 3)")
    args = ap.parse_args()
    scene_path(args)
    if args.only_scene:
        return
    if not args.skip_radiance:
        if pyradiance is None:
            print("pyradiance not installed: skipping the rtrace comparisons")
        else:
            box(args)
            office(args)
    if args.large:
        large(args.large)


if __name__ == "__main__":
    main()
