"""Cold start: ``luxkit info`` and ``luxkit units`` leave the heavy modules unimported.

Timing is in benchmarks/bench_cold_start.py; here only which modules a command loads
(``sys.modules`` after the command, in a fresh interpreter).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import luxkit
from luxkit.photometry import beam

REPO = Path(__file__).resolve().parents[1]
SAMPLES = REPO / "data" / "ies_samples"
CORPUS = Path("/work/shared/photometry/corpus")
HEAVY = ("numba", "pyvista", "vtk", "matplotlib", "scipy", "colour", "pandas", "dask")

_DRIVER = """
import json, sys
from cli.main import app
try:
    app(sys.argv[1:])
except SystemExit:
    pass
print(json.dumps(sorted({m.split('.')[0] for m in sys.modules})), file=sys.stderr)
"""


def _loaded(*args: str) -> set[str]:
    env = {**os.environ, "PYTHONPATH": f"{REPO}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    res = subprocess.run([sys.executable, "-c", _DRIVER, *args], env=env, capture_output=True,
                         text=True, timeout=120, cwd=REPO)
    return set(json.loads(res.stderr.strip().splitlines()[-1]))


@pytest.mark.parametrize("args", [
    ("info", str(SAMPLES / "downlight.ies")),
    ("info", str(SAMPLES / "office.ldt"), "--json"),
    ("units", "500", "lx", "fc"),
], ids=lambda a: " ".join(Path(x).name for x in a))
def test_the_command_imports_no_heavy_module(args):
    loaded = _loaded(*args)
    assert "luxkit" in loaded and "typer" in loaded  # the command ran
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def _files():
    files = sorted(SAMPLES.glob("*.ies")) + sorted(SAMPLES.glob("*.ldt"))
    if CORPUS.is_dir():
        files += sorted(CORPUS.rglob("*.ies")) + sorted(CORPUS.rglob("*.ldt"))
    return files


def test_the_uncompiled_beam_pass_gives_the_compiled_bits(monkeypatch):
    dists = []
    for f in _files():
        try:
            dists.append(luxkit.read(f))
        except luxkit.LuxkitError:
            continue
    assert len(dists) >= 8
    pure = [beam.beam_from_profiles(beam.plane_profiles(d), ("IES", "CIE")) for d in dists]
    assert beam._beam_pass(beam.PURE_MAX_SAMPLES) is beam._beam_widths
    monkeypatch.setattr(beam, "PURE_MAX_SAMPLES", -1)  # every profile through numba
    compiled = [beam.beam_from_profiles(beam.plane_profiles(d), ("IES", "CIE")) for d in dists]
    for p, c in zip(pure, compiled):
        for a, b in zip(p, c):
            assert np.array_equal(a.beam_deg, b.beam_deg, equal_nan=True)
            assert np.array_equal(a.field_deg, b.field_deg, equal_nan=True)
