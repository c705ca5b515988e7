"""luxkit's direct illuminance against Radiance (ies2rad + oconv + rtrace -I -ab 0).

Optional: skipped when pyradiance (which ships the Radiance binaries) or the
corpus is missing. Settings as in the standards brief: ``ies2rad -dm -i 0.02
-f EMPTY.tab -c 1 1 1`` and ``rtrace -h -I+ -ab 0 -dt 0 -dc 1 -ds 0``;
illuminance = 179 (0.265 R + 0.670 G + 0.065 B). Radiance reads type C IES
only, so only type C files are compared.
"""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import CORPUS

pyradiance = pytest.importorskip("pyradiance")

import luxkit  # noqa: E402
from luxkit.illuminance import Luminaire, illuminance  # noqa: E402

PKG = Path(pyradiance.__file__).resolve().parent
BIN = PKG / "bin"
LIB = PKG / "lib"

FILES = [
    "luxcore/ASA_15M_R2.ies",                   # bilateral street light, strongly asymmetric
    "radiance/examp1.ies",                      # quadrant, up and down light
    "guv-calcs/lumenizer_zone.ies",             # no symmetry, 37 C planes, gamma 0..90
    "photon-v2/L1768-65BR30FL_FL55.ies",        # bilateral, 73 gammas
    "photompy/B1 module.ies",                   # no symmetry, full sphere
]

# (position, aim keyword, spin): untilted, spun, aimed at a target, aimed at a wall
POSES = [
    ((0.0, 0.0, 3.0), {}, 0.0),
    ((0.5, -0.5, 2.5), {}, 30.0),
    ((-1.0, 0.0, 3.0), {"aim": (1.0, 1.0, 0.0)}, 15.0),
    ((0.0, 0.0, 2.0), {"direction": (1.0, 0.3, -0.6)}, -40.0),
]


def _env():
    env = dict(os.environ)
    env["PATH"] = f"{BIN}{os.pathsep}{env.get('PATH', '')}"
    env["RAYPATH"] = f".{os.pathsep}{LIB}"
    return env


def _run(args, cwd, stdin=None) -> str:
    res = subprocess.run([str(BIN / args[0]), *args[1:]], cwd=cwd, env=_env(), input=stdin,
                         capture_output=True, text=True, timeout=300)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed: {res.stderr.strip()}")
    return res.stdout


def _xform_args(rot: np.ndarray, pos) -> list[str]:
    """xform options for x -> R x + P, with R = Rz(c) Ry(b) Rx(a) (world axes, right hand)."""
    sb = -rot[2, 0]
    b = math.degrees(math.asin(max(-1.0, min(1.0, sb))))
    if abs(sb) < 1 - 1e-9:
        a = math.degrees(math.atan2(rot[2, 1], rot[2, 2]))
        c = math.degrees(math.atan2(rot[1, 0], rot[0, 0]))
    else:  # gimbal lock: put everything into the z rotation
        a = 0.0
        c = math.degrees(math.atan2(-rot[0, 1], rot[1, 1]))
    return ["-rx", f"{a:.12g}", "-ry", f"{b:.12g}", "-rz", f"{c:.12g}", "-t",
            *(f"{x:.12g}" for x in pos)]


def _check_xform_decomposition(rot, args):
    def r(axis, deg):
        from luxkit.geometry import rotation_about
        return rotation_about(axis, deg)

    a, b, c = float(args[1]), float(args[3]), float(args[5])
    back = r([0, 0, 1], c) @ r([0, 1, 0], b) @ r([1, 0, 0], a)
    np.testing.assert_allclose(back, rot, atol=1e-9)


def radiance_illuminance(ies: Path, lum: Luminaire, points, normals, workdir: Path,
                         box=None) -> np.ndarray:
    """Illuminance (lux) at points from Radiance for one IES file placed as ``lum``."""
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "EMPTY.tab").write_text("")
    (workdir / "lum.ies").write_bytes(ies.read_bytes())
    _run(["ies2rad", "-dm", "-i", "0.02", "-f", "EMPTY.tab", "-c", "1", "1", "1", "-o", "lum",
          "lum.ies"], workdir)
    xf = _xform_args(lum.rotation, lum.position)
    _check_xform_decomposition(lum.rotation, xf)
    scene = [f"!xform {' '.join(xf)} lum.rad"]
    if box is not None:
        (lo, hi) = box
        size = [h - l for l, h in zip(lo, hi)]
        scene += ["void plastic black 0 0 5 0 0 0 0 0",
                  f"!genbox black box {size[0]} {size[1]} {size[2]} | xform -t "
                  f"{lo[0]} {lo[1]} {lo[2]}"]
    (workdir / "scene.rad").write_text("\n".join(scene) + "\n")
    oct_bytes = subprocess.run([str(BIN / "oconv"), "scene.rad"], cwd=workdir, env=_env(),
                               capture_output=True, timeout=300)
    if oct_bytes.returncode != 0:
        raise RuntimeError(oct_bytes.stderr.decode())
    (workdir / "scene.oct").write_bytes(oct_bytes.stdout)
    rays = "\n".join(" ".join(f"{x:.9g}" for x in (*p, *n)) for p, n in zip(points, normals))
    out = _run(["rtrace", "-h", "-I+", "-ab", "0", "-dt", "0", "-dc", "1", "-ds", "0",
                "scene.oct"], workdir, stdin=rays + "\n")
    rgb = np.array([[float(x) for x in line.split()] for line in out.strip().splitlines()])
    return 179.0 * (0.265 * rgb[:, 0] + 0.670 * rgb[:, 1] + 0.065 * rgb[:, 2])


def _receivers():
    """Floor points (normal +z) and points on two walls (normals +-x, +-y)."""
    x, y = np.meshgrid(np.linspace(-5, 5, 21), np.linspace(-5, 5, 21))
    floor = np.c_[x.ravel(), y.ravel(), np.zeros(x.size)]
    yz = np.meshgrid(np.linspace(-5, 5, 11), np.linspace(0.2, 2.8, 6))
    wall_x = np.c_[np.full(yz[0].size, 5.5), yz[0].ravel(), yz[1].ravel()]
    wall_y = np.c_[yz[0].ravel(), np.full(yz[0].size, -5.5), yz[1].ravel()]
    pts = np.vstack([floor, wall_x, wall_y])
    nrm = np.vstack([np.tile([0, 0, 1.0], (len(floor), 1)), np.tile([-1.0, 0, 0], (len(wall_x), 1)),
                     np.tile([0, 1.0, 0], (len(wall_y), 1))])
    return pts, nrm


@pytest.fixture(scope="module")
def have_corpus():
    if not (CORPUS / "MANIFEST.tsv").is_file():
        pytest.skip("corpus not present")


@pytest.mark.parametrize("name", FILES, ids=[Path(f).name for f in FILES])
def test_against_rtrace(name, have_corpus, tmp_path):
    path = CORPUS / name
    if not path.is_file():
        pytest.skip(f"{name} not in the corpus")
    dist = luxkit.read(path)
    pts, nrm = _receivers()
    for k, (pos, aim, spin) in enumerate(POSES):
        # the reference is ies2rad -i 0.02, a point-like source: luxkit's point model
        # (the luminous opening as an area source is checked in test_area_sources.py)
        lum = Luminaire(dist, position=pos, spin_deg=spin, point_source=True, **aim)
        ours = illuminance(pts, nrm, [lum])
        rad = radiance_illuminance(path, lum, pts, nrm, tmp_path / f"pose{k}")
        big = rad > 0.01 * rad.max()
        assert big.sum() > 20
        # exactly on the photometric axis a file may hold different gamma = 0 values per
        # C plane; luxkit takes their span-weighted mean (distribution.py), Radiance the
        # plane its computed C falls into: there the two may differ by that spread
        local = (pts - lum.position) @ lum.rotation
        on_axis = np.hypot(local[:, 0], local[:, 1]) < 1e-9 * np.abs(local[:, 2])
        if on_axis.any():
            pole = dist.values_stored[:, 0] if local[on_axis, 2].mean() < 0 else \
                dist.values_stored[:, -1]
            spread = (pole.max() - pole.min()) / pole.max()
            r_axis = np.abs(ours[on_axis] - rad[on_axis]) / rad[on_axis]
            assert np.all(r_axis <= spread + 1e-3)
        big &= ~on_axis
        rel = np.abs(ours[big] - rad[big]) / rad[big]
        worst = int(np.argmax(rel))
        # measured: below 0.07 % for every file and pose (bilinear model on both sides)
        assert rel.max() < 0.002, (
            f"pose {k}: worst {rel.max():.2%} at {pts[big][worst]} (luxkit "
            f"{ours[big][worst]:.4g} lx, rtrace {rad[big][worst]:.4g} lx)")
        # and nothing where Radiance sees (almost) nothing
        dark = rad < 1e-4 * rad.max()
        assert np.all(ours[dark] <= 0.01 * rad.max())


def test_shadow_of_a_box_against_rtrace(have_corpus, tmp_path):
    path = CORPUS / FILES[1]
    if not path.is_file():
        pytest.skip(f"{FILES[1]} not in the corpus")
    import trimesh

    dist = luxkit.read(path)
    lum = Luminaire(dist, position=(0.0, 0.0, 3.0), point_source=True)  # ies2rad -i: a point
    lo, hi = (-0.5, -0.5, 1.0), (0.5, 0.5, 1.5)
    box = trimesh.creation.box(bounds=[lo, hi])
    x, y = np.meshgrid(np.linspace(-3, 3, 31), np.linspace(-3, 3, 31))
    pts = np.c_[x.ravel(), y.ravel(), np.zeros(x.size)]
    nrm = np.tile([0, 0, 1.0], (len(pts), 1))
    ours = illuminance(pts, nrm, [lum], [box])
    rad = radiance_illuminance(path, lum, pts, nrm, tmp_path / "box", box=(lo, hi))
    m = np.max(np.abs(pts[:, :2]), axis=1)
    umbra = m < 0.95                      # the box top projects to |x|, |y| < 1 m
    assert umbra.sum() > 50
    assert np.all(ours[umbra] == 0.0)
    assert np.all(rad[umbra] < 1e-6 * rad.max())
    lit = (m > 1.05) & (rad > 0.01 * rad.max())
    np.testing.assert_allclose(ours[lit], rad[lit], rtol=0.01)


def test_tilt_factor_of_a_vertical_lamp_against_rtrace(tmp_path):
    # LM-63 TILT, lamp-to-luminaire geometry 1: ies2rad's tilt.cal reads the tilt as the
    # angle of the luminaire axis from straight down, as luxkit does; 22.5 deg sits
    # between the table's angles, so the linear interpolation is checked too
    g = np.arange(0.0, 181.0, 10.0)
    cd = 1000.0 + 300.0 * np.cos(np.radians(g))
    text = "\n".join([
        "IESNA:LM-63-2002", "[TEST] tilt", "TILT=INCLUDE", "1", "3", "0 45 90", "1.0 0.8 0.6",
        f"1 -1 1 {len(g)} 1 1 2 0 0 0", "1 1 100", " ".join(f"{x:g}" for x in g), "0",
        " ".join(f"{x:g}" for x in cd)]) + "\n"
    path = tmp_path / "tilt.ies"
    path.write_text(text)
    dist = luxkit.read(path)
    t = math.tan(math.radians(22.5))
    for k, (direction, factor) in enumerate([((0.0, 0.0, -1.0), 1.0), ((1.0, 0.0, -1.0), 0.8),
                                             ((0.0, t, -1.0), 0.9)]):
        lum = Luminaire(dist, position=(0.0, 0.0, 3.0), direction=direction, spin_deg=10.0,
                        point_source=True)                       # ies2rad -i: a point
        assert lum.tilt_factor == pytest.approx(factor, rel=1e-12)
        pts, nrm = _receivers()
        ours = illuminance(pts, nrm, [lum])
        rad = radiance_illuminance(path, lum, pts, nrm, tmp_path / f"tilt{k}")
        big = rad > 0.01 * rad.max()
        assert big.sum() > 20
        np.testing.assert_allclose(ours[big], rad[big], rtol=2e-3)
