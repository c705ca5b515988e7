"""Files luxkit writes open in independent readers (optional: skipped when not installed).

- EULUMDAT: ``eulumdat-py`` (import name ``pyldt``) reads every LDT luxkit writes from
  the corpus; its expanded cd/klm matrix equals luxkit's model at its C and gamma angles.
- IES: Radiance's ``ies2rad`` + ``rtrace`` (from ``pyradiance``), with the settings of
  standards.md (ies2rad -dm -i 0.02 -f EMPTY.tab -c 1 1 1; rtrace -h -I+ -ab 0 -dt 0 -dc 1
  -ds 0; E = 179 (0.265 R + 0.670 G + 0.065 B)): the illuminance from the luxkit-written
  file matches the original within 0.5 %, and for EULUMDAT sources (which Radiance cannot
  read) it matches I(C, gamma) / d^2 of luxkit's model.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import luxkit
from luxkit.convert import write

from conftest import CORPUS, corpus_entries, corpus_params, read_quietly as read, try_read

ALLOW = dict(lossy="allow")


# -- eulumdat-py ---------------------------------------------------------------------------

@pytest.mark.parametrize("path", corpus_params())
def test_pyldt_reads_luxkit_ldt(path, tmp_path):
    pyldt = pytest.importorskip("pyldt")
    src = try_read(path)
    write(src, tmp_path / "out.ldt", **ALLOW)
    ldt = pyldt.LdtReader.read(tmp_path / "out.ldt")
    ours = read(tmp_path / "out.ldt")
    h = ldt.header
    assert h.isym == ours.meta.isym and h.mc == len(h.c_angles) and h.ng == len(h.g_angles)
    full = np.array(ldt.intensities, dtype=float)
    assert full.shape == (h.mc, h.ng)
    c, g = np.meshgrid(h.c_angles, h.g_angles, indexing="ij")
    # luxkit's model in cd/klm at pyldt's angles; compare away from the poles, where
    # luxkit returns the mean over the planes and pyldt each plane's own value
    model = ours.intensity(c, g) / ours.candela_factor  # cd -> the stored cd/klm
    inner = (g > 0) & (g < 180)
    top = float(np.max(full)) or 1.0
    np.testing.assert_allclose(full[inner], model[inner], rtol=1e-9, atol=1e-12 * top)
    # header fields
    assert h.lamp_flux[0] == pytest.approx(ours.candela_factor * 1000.0
                                           / (ours.meta.conversion_factor or 1.0), rel=1e-12)
    assert h.lorl == pytest.approx(ours.meta.lorl_pct)
    assert h.company == (ours.meta.company or "")


# -- Radiance ------------------------------------------------------------------------------

def radiance():
    pyradiance = pytest.importorskip("pyradiance")
    root = Path(pyradiance.__file__).parent
    ies2rad, oconv, rtrace = (root / "bin" / n for n in ("ies2rad", "oconv", "rtrace"))
    if not all(p.exists() for p in (ies2rad, oconv, rtrace)):
        pytest.skip("pyradiance has no ies2rad/oconv/rtrace binaries")
    return root, ies2rad, oconv, rtrace


def points(radius_m=5.0):
    """Sensor points on a sphere around the luminaire, normals facing it, at C-gamma
    directions that are not grid nodes of typical files (so interpolation is exercised
    less than the seam handling, symmetry and scaling)."""
    c = np.arange(7.0, 360.0, 30.0)
    g = np.array([12.0, 33.0, 57.0, 78.0, 101.0, 124.0, 147.0, 168.0])
    cc, gg = np.meshgrid(c, g, indexing="ij")
    cc, gg = cc.ravel(), gg.ravel()
    d = luxkit.geometry.direction_from_c_gamma(cc, gg)
    return cc, gg, radius_m * d, -d


def illuminance(ies_file: Path, pts: np.ndarray, normals: np.ndarray, work: Path) -> np.ndarray:
    root, ies2rad, oconv, rtrace = radiance()
    work.mkdir(parents=True, exist_ok=True)
    shutil.copy(ies_file, work / "lum.ies")
    (work / "EMPTY.tab").write_text("")
    env = dict(os.environ, RAYPATH=f".{os.pathsep}{root / 'lib'}")
    run = dict(cwd=work, env=env, check=True, capture_output=True)
    subprocess.run([str(ies2rad), "-dm", "-i", "0.02", "-f", "EMPTY.tab", "-c", "1", "1", "1",
                    "-o", "lum", "lum.ies"], **run)
    with open(work / "lum.oct", "wb") as fh:
        subprocess.run([str(oconv), "lum.rad"], cwd=work, env=env, check=True, stdout=fh,
                       stderr=subprocess.PIPE)
    rays = "\n".join(" ".join(f"{x:.9g}" for x in (*p, *n)) for p, n in zip(pts, normals))
    out = subprocess.run([str(rtrace), "-h", "-I+", "-ab", "0", "-dt", "0", "-dc", "1", "-ds",
                          "0", "lum.oct"], input=rays.encode(), **run).stdout.decode()
    rgb = np.array([[float(x) for x in line.split()[:3]] for line in out.strip().splitlines()])
    return 179.0 * (rgb @ np.array([0.265, 0.670, 0.065]))


def type_c_ies():
    out = []
    for p in corpus_params(fmt="ies"):
        row = next((r for r in corpus_entries() if CORPUS / r["file"] == p.values[0]), None)
        if row is not None and row["photometric_type"].startswith("1"):
            out.append(p)
    return out or corpus_params(fmt="ies")


def assert_close(e_ref, e, rel=5e-3):
    top = float(np.max(e_ref))
    assert top > 0
    assert np.max(np.abs(e - e_ref)) <= rel * top
    lit = e_ref > 0.05 * top
    np.testing.assert_allclose(e[lit], e_ref[lit], rtol=rel)


@pytest.mark.parametrize("path", type_c_ies())
def test_radiance_illuminance_from_luxkit_ies(path, tmp_path):
    radiance()
    src = try_read(path)
    _, _, pts, normals = points()
    e_orig = illuminance(path, pts, normals, tmp_path / "orig")
    write(src, tmp_path / "same.ies", **ALLOW)
    write(src, tmp_path / "via.ldt", **ALLOW)
    write(read(tmp_path / "via.ldt"), tmp_path / "via.ies", **ALLOW)
    if float(np.max(e_orig)) == 0:
        pytest.skip("Radiance computes no light from the original")
    assert_close(e_orig, illuminance(tmp_path / "same.ies", pts, normals, tmp_path / "a"))
    assert_close(e_orig, illuminance(tmp_path / "via.ies", pts, normals, tmp_path / "b"))


@pytest.mark.parametrize("path", corpus_params(fmt="ldt"))
def test_radiance_illuminance_from_ldt_converted_to_ies(path, tmp_path):
    radiance()
    src = try_read(path)
    write(src, tmp_path / "lum.ies", **ALLOW)
    cc, gg, pts, normals = points()
    e = illuminance(tmp_path / "lum.ies", pts, normals, tmp_path / "r")
    ref = src.intensity(cc, gg) / 5.0 ** 2  # normal incidence at 5 m
    # where the file has data (Radiance extends a 0..90 file above the horizon)
    inside = (gg >= src.v_stored_deg[0]) & (gg <= src.v_stored_deg[-1])
    assert_close(ref[inside], e[inside])
