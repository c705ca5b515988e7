"""Compiled kernels are cached in the user's cache folder, never in the package (issue 10.10)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import luxkit
from luxkit import _jit

PACKAGE = Path(luxkit.__file__).parent
REPO = PACKAGE.parent

_RUN = """
import luxkit
d = luxkit.Distribution.from_arrays([0.0], [0.0, 45.0, 90.0, 180.0], [[100.0, 80.0, 10.0, 0.0]])
lum = luxkit.Luminaire(d, position=(0.0, 0.0, 3.0))
print(float(luxkit.illuminance([[0.0, 0.0, 0.0]], [[0.0, 0.0, 1.0]], [lum])[0]))
print(luxkit.beam_angles(d).beam_deg[0])  # numba is loaded: the compiled beam walk
"""


@pytest.fixture(scope="module")
def fresh_caches(tmp_path_factory):
    """Both scripts, each in a fresh cache folder, run at once (compiling every kernel
    takes 20-60 s of one core: side by side the two tests take the time of the longer).
    Maps script name -> (its cache folder, the CompletedProcess-like result, start time)."""
    start = time.time() - 1.0
    runs = {}
    for name, script in (("illuminance", _RUN), ("radiosity", _RUN_RADIOSITY)):
        folder = tmp_path_factory.mktemp(name)
        env = dict(os.environ, LUXKIT_CACHE_DIR=str(folder / "cache"), PYTHONPATH=str(REPO))
        runs[name] = (folder / "cache", subprocess.Popen(
            [sys.executable, "-c", script], env=env, cwd=folder, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, text=True))
    done = {}
    for name, (cache, proc) in runs.items():
        out, err = proc.communicate(timeout=600)
        done[name] = (cache, subprocess.CompletedProcess(proc.args, proc.returncode, out, err),
                      start)
    return done


def _numba_files(folder: Path, since: float) -> list[Path]:
    return [p for p in folder.rglob("*") if p.suffix in (".nbi", ".nbc")
            and p.stat().st_mtime >= since]


def test_kernels_cache_in_the_user_cache_folder_not_the_package(fresh_caches):
    cache, out, start = fresh_caches["illuminance"]
    assert out.returncode == 0, out.stderr
    assert abs(float(out.stdout.split()[0]) - 100.0 / 9.0) < 1e-9
    written = _numba_files(cache, start)
    assert any(p.suffix == ".nbi" for p in written) and any(p.suffix == ".nbc" for p in written)
    assert {"illuminance", "beam"} <= {p.name.split(".")[0] for p in written}  # photometry/beam.py
    assert _numba_files(PACKAGE, start) == []
    assert (cache.stat().st_mode & 0o777) == 0o700


def test_unsafe_cache_folders_are_not_used(tmp_path, monkeypatch):
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    monkeypatch.setenv("LUXKIT_CACHE_DIR", str(shared))
    assert _jit.cache_dir() is None
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "real", target_is_directory=True)
    (tmp_path / "real").mkdir(mode=0o700)
    monkeypatch.setenv("LUXKIT_CACHE_DIR", str(link))
    assert _jit.cache_dir() is None
    monkeypatch.setenv("LUXKIT_CACHE_DIR", str(tmp_path / "file"))
    (tmp_path / "file").write_text("")
    assert _jit.cache_dir() is None


def test_default_cache_folder_follows_xdg(tmp_path, monkeypatch):
    monkeypatch.delenv("LUXKIT_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert _jit.cache_dir() == tmp_path / "luxkit" / "numba"


def test_without_a_safe_folder_kernels_still_compile(tmp_path, monkeypatch):
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    monkeypatch.setenv("LUXKIT_CACHE_DIR", str(shared))

    def twice(x):
        return 2.0 * x

    assert _jit.njit(twice)(2.5) == 5.0
    assert not any(shared.iterdir())


_RUN_RADIOSITY = """
import numpy as np, trimesh, luxkit
from luxkit.radiosity import solve
box = trimesh.creation.box(extents=(2, 2, 2))
room = trimesh.Trimesh(box.vertices, box.faces[:, ::-1])
iso = luxkit.Distribution.from_arrays([0.0], [0.0, 180.0], [[100.0, 100.0]])
sol = solve([(room, 0.5)], [luxkit.Luminaire(iso, position=(0.2, 0.1, 0.3))], patch_size_m=1.0)
print(float(sol.indirect_illuminance([[0, 0, -1.0]], [0, 0, 1])[0]) > 0)
"""


def test_radiosity_kernels_cache_in_the_user_cache_folder_not_the_package(fresh_caches):
    # numba's default (cache next to the source) left site-packages/luxkit/__pycache__
    # behind after `pip install .` ran the sample office, which then shadowed the editable
    # install as an empty namespace package
    cache, out, start = fresh_caches["radiosity"]
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[-1] == "True"
    written = _numba_files(cache, start)
    assert "_radiosity_kernels" in {p.name.split(".")[0] for p in written}
    assert _numba_files(PACKAGE, start) == []
