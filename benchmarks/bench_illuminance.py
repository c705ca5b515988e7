"""Benchmark luxkit's direct illuminance (and Radiance rtrace on the same work, if present).

Prints point-luminaire pairs per second for

1. 1M floor points x 10 luminaires, no occluders;
2. the sample office scene (data/scenes/office.toml) with shadows, its work plane
   made dense (1 cm grid) so the run is long enough to time;
3. peak memory (RSS) for 10M points x 100 luminaires, in a child process.

When ``pyradiance`` is importable, cases 1 and 2 are also run through Radiance
(ies2rad -dm -i 0.02 -f EMPTY.tab -c 1 1 1; rtrace -h -I+ -ab 0 -dt 0 -dc 1 -ds 0)
on the same points and the ratio is printed. rtrace is timed on a subset of
the points (``--rtrace-points``) and its rate extrapolated; case 1 runs it as two
processes at once, each on half the points (rtrace is single-threaded, luxkit uses
both cores), and alternates luxkit and rtrace ``--rounds`` times, printing the
best of each and the load average: on a shared machine both see the same load.

``--baseline DIR`` also times case 1 with the luxkit of another checkout (e.g. one
made with ``git archive REV | tar -x -C DIR``) in subprocesses, alternating with
this one, and prints both rates and their ratio.

Run from the repository root: ``python benchmarks/bench_illuminance.py [--skip-big]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
if "--rate-child" not in sys.argv:  # a child of --baseline times the luxkit on its PYTHONPATH
    sys.path.insert(0, str(REPO))

import luxkit  # noqa: E402
from luxkit.illuminance import Luminaire, Occluder, illuminance  # noqa: E402
from luxkit.scene import load_scene  # noqa: E402

SAMPLES = REPO / "data" / "ies_samples"
SCENES = REPO / "data" / "scenes"


def sample_tree(tmp: Path) -> tuple[Path, Path]:
    """(luminaire dir, scenes dir); the samples are generated in ``tmp`` if not built."""
    if all((SCENES / "luminaires" / f"{n}.ies").is_file() for n in ("downlight", "office")):
        return SCENES / "luminaires", SCENES
    sys.path.insert(0, str(SAMPLES))
    import make_samples  # noqa: E402
    from luxkit.formats.ies_writer import format_ies

    scenes = tmp / "scenes"
    shutil.copytree(SCENES, scenes, dirs_exist_ok=True)
    ies = scenes / "luminaires"
    ies.mkdir(parents=True, exist_ok=True)
    for name in ("downlight", "office"):
        (ies / f"{name}.ies").write_text(format_ies(make_samples.SAMPLES[name]()))
    return ies, scenes


# ---------------------------------------------------------------------------
# Radiance
# ---------------------------------------------------------------------------

def radiance_bin():
    try:
        import pyradiance
    except ImportError:
        return None
    pkg = Path(pyradiance.__file__).resolve().parent
    return pkg / "bin", pkg / "lib"


def _env(rad):
    env = dict(os.environ)
    env["PATH"] = f"{rad[0]}{os.pathsep}{env.get('PATH', '')}"
    env["RAYPATH"] = f".{os.pathsep}{rad[1]}"
    return env


def _xform(rot, pos) -> str:
    sb = -rot[2, 0]
    b = math.degrees(math.asin(max(-1.0, min(1.0, sb))))
    if abs(sb) < 1 - 1e-9:
        a = math.degrees(math.atan2(rot[2, 1], rot[2, 2]))
        c = math.degrees(math.atan2(rot[1, 0], rot[0, 0]))
    else:
        a, c = 0.0, math.degrees(math.atan2(-rot[0, 1], rot[1, 1]))
    return f"-rx {a:.12g} -ry {b:.12g} -rz {c:.12g} -t {pos[0]:.12g} {pos[1]:.12g} {pos[2]:.12g}"


def rtrace_scene(rad, work: Path, luminaires, ies_files, meshes=()) -> Path:
    """Build scene.oct in ``work``: luminaires (ies2rad) and black occluding meshes."""
    work.mkdir(parents=True, exist_ok=True)
    env = _env(rad)
    (work / "EMPTY.tab").write_text("")
    lines = []
    names = {}
    for lum, ies in zip(luminaires, ies_files):
        key = (ies, lum.scale)       # the maintenance factor / flux override: ies2rad -m
        if key not in names:
            stem = f"l{len(names)}"
            shutil.copy(ies, work / f"{stem}.ies")
            subprocess.run([str(rad[0] / "ies2rad"), "-dm", "-i", "0.02", "-f", "EMPTY.tab",
                            "-c", "1", "1", "1", "-m", f"{lum.scale:.12g}", "-o", stem,
                            f"{stem}.ies"], cwd=work, env=env, check=True, capture_output=True)
            names[key] = stem
        lines.append(f"!xform {_xform(lum.rotation, lum.position)} {names[key]}.rad")
    if meshes:
        lines.append("void plastic black 0 0 5 0 0 0 0 0")
        k = 0
        for m in meshes:
            for tri in m.triangles:
                pts = " ".join(f"{x:.9g}" for x in tri.ravel())
                lines.append(f"black polygon t{k} 0 0 9 {pts}")
                k += 1
    (work / "scene.rad").write_text("\n".join(lines) + "\n")
    with open(work / "scene.oct", "wb") as fh:
        subprocess.run([str(rad[0] / "oconv"), "scene.rad"], cwd=work, env=env, check=True,
                       stdout=fh)
    return work / "scene.oct"


def rtrace(rad, work: Path, points, normals) -> tuple[np.ndarray, float]:
    """Illuminance (lux) from rtrace and the wall time of the rtrace run (s)."""
    rays = "\n".join(f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g} {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}"
                     for p, n in zip(points, normals)) + "\n"
    t = time.perf_counter()
    res = subprocess.run([str(rad[0] / "rtrace"), "-h", "-I+", "-ab", "0", "-dt", "0", "-dc",
                          "1", "-ds", "0", "scene.oct"], cwd=work, env=_env(rad), input=rays,
                         capture_output=True, text=True, check=True)
    dt = time.perf_counter() - t
    rgb = np.array(res.stdout.split(), dtype=float).reshape(-1, 3)
    return 179.0 * (0.265 * rgb[:, 0] + 0.670 * rgb[:, 1] + 0.065 * rgb[:, 2]), dt


# ---------------------------------------------------------------------------
# cases
# ---------------------------------------------------------------------------

def best_time(fn, repeat=3):
    best = math.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def unoccluded_setup(ies_dir: Path, n_points: int):
    """(luminaires, their IES files, points): 10 luminaires over a 20 m x 8 m floor."""
    rng = np.random.default_rng(1)
    files = [ies_dir / "downlight.ies", ies_dir / "office.ies"]
    dists = [luxkit.read(f) for f in files]
    lums, lum_files = [], []
    for k in range(10):
        i, j = k % 5, k // 5
        # point sources: the per-pair kernel and rtrace's ies2rad -i sources (the luminous
        # openings as area sources are measured by bench_area.py)
        lums.append(Luminaire(dists[k % 2], position=(2.0 + 4.0 * i, 2.0 + 4.0 * j, 3.0),
                              spin_deg=17.0 * k, point_source=True))
        lum_files.append(files[k % 2])
    pts = np.c_[rng.uniform(0, 20, n_points), rng.uniform(0, 8, n_points), np.zeros(n_points)]
    return lums, lum_files, pts


def unoccluded_rate(ies_dir: Path, n_points: int) -> tuple[float, np.ndarray]:
    """Best-of-3 pairs/s of case 1 in this process (kernel loaded first), and the lux."""
    lums, _, pts = unoccluded_setup(ies_dir, n_points)
    up = np.array([0.0, 0.0, 1.0])
    illuminance(pts[:1000], up, lums)                     # compile / load the kernel
    dt, e = best_time(lambda: illuminance(pts, up, lums))
    return n_points * len(lums) / dt, e


def _load() -> str:
    return ", ".join(f"{x:.2f}" for x in os.getloadavg())


def rtrace_two(rad, work: Path, points, normals) -> tuple[np.ndarray, float]:
    """:func:`rtrace` as two processes at once, each on half the points: (lux, wall s)."""
    half = len(points) // 2
    parts = [(points[:half], normals[:half]), (points[half:], normals[half:])]
    rays = ["\n".join(f"{p[0]:.9g} {p[1]:.9g} {p[2]:.9g} {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}"
                       for p, n in zip(pp, nn)) + "\n" for pp, nn in parts]
    cmd = [str(rad[0] / "rtrace"), "-h", "-I+", "-ab", "0", "-dt", "0", "-dc", "1", "-ds", "0",
           "scene.oct"]
    t = time.perf_counter()
    procs = [subprocess.Popen(cmd, cwd=work, env=_env(rad), stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True) for _ in parts]
    outs = [p.communicate(r)[0] for p, r in zip(procs, rays)]  # pipes drain in turn
    dt = time.perf_counter() - t
    rgb = np.array(" ".join(outs).split(), dtype=float).reshape(-1, 3)
    return 179.0 * (0.265 * rgb[:, 0] + 0.670 * rgb[:, 1] + 0.065 * rgb[:, 2]), dt


def case_unoccluded(ies_dir: Path, n_points: int, n_rt: int, rad, tmp: Path,
                    rounds: int) -> None:
    lums, lum_files, pts = unoccluded_setup(ies_dir, n_points)
    if rad is not None:
        rtrace_scene(rad, tmp / "u", lums, lum_files)
        up_rt = np.tile([0.0, 0.0, 1.0], (n_rt, 1))
    rates, rates_rt = [], []
    for _ in range(rounds):  # alternately, so that both see the same machine load
        rate, e = unoccluded_rate(ies_dir, n_points)
        rates.append(rate)
        if rad is not None:
            e_rt, t_rt = rtrace_two(rad, tmp / "u", pts[:n_rt], up_rt)
            rates_rt.append(n_rt * len(lums) / t_rt)
    rate = max(rates)
    print(f"1. unoccluded: {n_points:,} points x {len(lums)} luminaires: "
          f"{rate / 1e6:.1f} M pairs/s (best of {rounds} rounds of best-of-3; target >= 40 M "
          f"pairs/s); load average {_load()}")
    if rad is None:
        print("   rtrace: pyradiance not installed, skipped")
        return
    rate_rt = max(rates_rt)
    big = e_rt > 0.01 * e_rt.max()
    dev = np.abs(e[:n_rt][big] - e_rt[big]) / e_rt[big]
    print(f"   rtrace, 2 processes: {n_rt:,} points, {rate_rt / 1e6:.2f} M pairs/s (best of "
          f"{rounds}, alternating with luxkit); luxkit / rtrace = {rate / rate_rt:.0f}x "
          f"(target >= 40x); max deviation {dev.max():.3%} where E > 1 % of max")


def before_after(baseline: Path, ies_dir: Path, n_points: int, rounds: int) -> None:
    """Case 1 with the luxkit of ``baseline`` and of this checkout, alternating."""
    runs: dict[str, list[float]] = {"before": [], "after": []}
    for _ in range(rounds):
        for name, checkout in (("before", baseline), ("after", REPO)):
            out = subprocess.run([sys.executable, __file__, "--rate-child", str(ies_dir),
                                  str(n_points)], check=True, capture_output=True, text=True,
                                 env={**os.environ, "PYTHONPATH": str(checkout)},
                                 cwd=checkout).stdout
            runs[name].append(float(out.split()[-1]))
    before, after = max(runs["before"]), max(runs["after"])
    print(f"case 1 before ({baseline}): {before / 1e6:.1f} M pairs/s; after ({REPO}): "
          f"{after / 1e6:.1f} M pairs/s; ratio {after / before:.2f} (best of {rounds}, "
          f"alternating); load average {_load()}")


def case_scene(ies_dir: Path, scenes: Path, n_rt: int, rad, tmp: Path) -> None:
    from luxkit.surfaces import Grid

    sc = load_scene(scenes / "office.toml")
    wp = next(s for s in sc.surfaces if s.name == "work plane")
    wp.surface = Grid(wp.surface.origin, wp.surface.u, wp.surface.v, spacing_m=0.01,
                      border_m=wp.surface.border_m)
    occ = Occluder(sc.occluders)
    # point sources, as rtrace's ies2rad -i ones (area sources: bench_area.py)
    sc.luminaires = [dataclasses.replace(lum, point_source=True) for lum in sc.luminaires]
    pts = np.vstack([s.surface.points for s in sc.surfaces if s.mode == "planar"])
    nrm = np.vstack([np.asarray(s.surface.normals) for s in sc.surfaces if s.mode == "planar"])
    illuminance(pts[:1000], nrm[:1000], sc.luminaires, occ)
    dt, e = best_time(lambda: illuminance(pts, nrm, sc.luminaires, occ), repeat=2)
    rate = len(pts) * len(sc.luminaires) / dt
    print(f"2. sample scene with shadows ({occ.backend}, {len(occ.mesh.faces)} faces): "
          f"{len(pts):,} points x {len(sc.luminaires)} luminaires in {dt:.3f} s = "
          f"{rate / 1e6:.2f} M pairs/s")
    if rad is None:
        print("   rtrace: pyradiance not installed, skipped")
        return
    files = []
    for lum in sc.luminaires:
        files.append(Path(lum.dist.meta.source))
    rtrace_scene(rad, tmp / "s", sc.luminaires, files, sc.occluders)
    idx = np.random.default_rng(2).choice(len(pts), size=min(n_rt, len(pts)), replace=False)
    e_rt, t_rt = rtrace(rad, tmp / "s", pts[idx], nrm[idx])
    rate_rt = len(idx) * len(sc.luminaires) / t_rt
    big = e_rt > 0.01 * e_rt.max()
    dev = np.abs(e[idx][big] - e_rt[big]) / e_rt[big]
    dark = (e_rt < 1e-6 * e_rt.max())
    print(f"   rtrace: {len(idx):,} points in {t_rt:.2f} s = {rate_rt / 1e6:.2f} M pairs/s; "
          f"luxkit / rtrace = {rate / rate_rt:.1f}x (target >= 3x); median deviation "
          f"{np.median(dev):.3%}, {np.mean(dev < 0.01):.1%} of lit points within 1 %; "
          f"points dark in rtrace: {dark.sum()}, of them dark in luxkit: "
          f"{np.sum(e[idx][dark] == 0)}")


def case_big_child(ies_dir: Path, n_points: int, n_lum: int) -> None:
    dist = luxkit.read(ies_dir / "office.ies")
    rng = np.random.default_rng(3)
    pts = np.c_[rng.uniform(0, 50, n_points), rng.uniform(0, 50, n_points), np.zeros(n_points)]
    lums = [Luminaire(dist, position=(2.5 + 5 * (k % 10), 2.5 + 5 * (k // 10), 4.0),
                      spin_deg=7.0 * k, point_source=True) for k in range(n_lum)]
    t = time.perf_counter()
    illuminance(pts, [0, 0, 1], lums)
    dt = time.perf_counter() - t
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"3. {n_points:,} points x {n_lum} luminaires in {dt:.1f} s = "
          f"{n_points * n_lum / dt / 1e6:.1f} M pairs/s; peak RSS {peak_mb:.0f} MB "
          f"(target < 2048 MB)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--rtrace-points", type=int, default=100_000)
    ap.add_argument("--skip-big", action="store_true", help="skip the 10M x 100 memory case")
    ap.add_argument("--rounds", type=int, default=5,
                    help="alternating rounds of luxkit and rtrace (and --baseline) in case 1")
    ap.add_argument("--baseline", type=Path, help="another luxkit checkout to time case 1 with")
    ap.add_argument("--big-child", nargs=3, metavar=("IES_DIR", "POINTS", "LUMINAIRES"),
                    help=argparse.SUPPRESS)
    ap.add_argument("--rate-child", nargs=2, metavar=("IES_DIR", "POINTS"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.rate_child:
        print(unoccluded_rate(Path(args.rate_child[0]), int(args.rate_child[1]))[0])
        return
    if args.big_child:
        case_big_child(Path(args.big_child[0]), int(args.big_child[1]), int(args.big_child[2]))
        return
    import numba

    print(f"luxkit illuminance benchmark: {os.cpu_count()} CPUs, numba "
          f"{numba.__version__} ({numba.config.NUMBA_NUM_THREADS} threads)")
    rad = radiance_bin()
    with tempfile.TemporaryDirectory() as tmp_name:
        tmp = Path(tmp_name)
        ies_dir, scenes = sample_tree(tmp)
        if args.baseline:
            before_after(args.baseline, ies_dir, args.points, args.rounds)
        case_unoccluded(ies_dir, args.points, args.rtrace_points, rad, tmp, args.rounds)
        case_scene(ies_dir, scenes, args.rtrace_points, rad, tmp)
        if not args.skip_big:
            subprocess.run([sys.executable, __file__, "--big-child", str(ies_dir),
                            "10000000", "100"], check=True)


if __name__ == "__main__":
    main()
