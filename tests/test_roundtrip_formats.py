"""Every corpus file converts to each other format and back (issue 14).

For each corpus file that is not MALFORMED (an ANOMALOUS one is read leniently
when the strict reader refuses it, as MANIFEST.tsv describes) and each target
format other than its own (IES, EULUMDAT, TM-33, GLDF): write, read back
strictly, write in the source's format, read back strictly. The flux of both files
equals the source's within 1e-6, and so does every intensity at the final file's
nodes (relative to the maximum), wherever nothing is resampled. Type A/B data
going to EULUMDAT are resampled to C-gamma (see :mod:`luxkit.resample`): there the
flux agrees within the resampler's 2e-4 (measured on the corpus: type A 7.7e-6,
type B 1.8e-4, the two-angle mdl-sdk type B file 1e-9; see
benchmarks/convert_roundtrip.py). Also: every corpus file and every sample file
written as IES reads back strictly (the IES writer never writes what luxkit
refuses). Skipped without the corpus.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import luxkit
from luxkit.convert import FORMATS
from luxkit.photometry import luminous_flux
from conftest import CORPUS, SAMPLES, corpus_entries

FLUX_TOL = 1e-6
RESAMPLED_FLUX_TOL = 2e-4  # resample_to_c's flux_tol


def _notes(path) -> str:
    rel = path.relative_to(CORPUS).as_posix()
    return next(r.get("notes", "") for r in corpus_entries() if r["file"] == rel).lstrip('"')


def read_source(path):
    """The corpus file read as the manifest says: strictly, or for an ANOMALOUS file
    leniently with an explicit warning when the strict reader refuses it."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return luxkit.read(path)
        except luxkit.ParseError:
            if not _notes(path).startswith("ANOMALOUS"):
                raise
            dist = luxkit.read(path, strict=False)
    assert dist.warnings, "an ANOMALOUS file read leniently must say what was repaired"
    return dist


def write_and_read(dist, path, fmt):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        luxkit.write(dist, path, format=fmt, lossy="allow")
        return luxkit.read(path)  # strict


def node_change(a, b) -> float:
    """Largest intensity change at b's stored nodes, relative to a's maximum."""
    h, v = np.meshgrid(b.h_stored_deg, b.v_stored_deg, indexing="ij")
    top = float(np.max(a.stored_cd)) or 1.0
    return float(np.max(np.abs(a.intensity_native(h, v) - b.intensity_native(h, v)))) / top


def _flux_change(src, out) -> float:
    fs, fo = luminous_flux(src), luminous_flux(out)
    return abs(fo / fs - 1) if fs else abs(fo)


def _routes():
    """(corpus file, its format, target) for every file that is not MALFORMED and every
    other format; ids = file name and target. One skipped param without the corpus."""
    rows = [r for r in corpus_entries() if not r.get("notes", "").lstrip('"')
            .startswith("MALFORMED")]
    if not rows:
        return [pytest.param(None, None, None, id="no-corpus",
                             marks=pytest.mark.skip(reason="corpus not present"))]
    return [pytest.param(CORPUS / r["file"], r["format"], target, id=f"{r['file']}->{target}")
            for r in rows for target in FORMATS if target != r["format"]]


@pytest.mark.parametrize("path, fmt, target", _routes())
def test_corpus_file_round_trips_through_each_format(path, fmt, target, tmp_path):
    src = read_source(path)
    mid = write_and_read(src, tmp_path / f"mid{FORMATS[target]}", target)
    back = write_and_read(mid, tmp_path / f"back{FORMATS[fmt]}", fmt)
    resampled = src.photometric_type != "C" and target == "ldt"
    tol = RESAMPLED_FLUX_TOL if resampled else FLUX_TOL
    assert _flux_change(src, mid) <= tol
    assert _flux_change(src, back) <= tol
    if not resampled:
        assert back.photometric_type == src.photometric_type
        assert node_change(src, back) <= FLUX_TOL


def _ies_sources():
    """Every sample file and every corpus file that is not MALFORMED."""
    samples = sorted(SAMPLES.glob("*.ies")) + sorted(SAMPLES.glob("*.ldt"))
    return [pytest.param(p, id=f"samples/{p.name}") for p in samples] + \
        [pytest.param(CORPUS / r["file"], id=r["file"]) for r in corpus_entries()
         if not r.get("notes", "").lstrip('"').startswith("MALFORMED")]


@pytest.mark.parametrize("path", _ies_sources())
def test_every_file_written_as_ies_reads_back_strictly(path, tmp_path):
    src = read_source(path) if path.is_relative_to(CORPUS) else luxkit.read(path)
    out = write_and_read(src, tmp_path / "out.ies", "ies")
    assert _flux_change(src, out) <= FLUX_TOL
    if src.photometric_type == out.photometric_type:
        assert node_change(src, out) <= FLUX_TOL


@pytest.mark.parametrize("script", ["convert_roundtrip.py", "bench_read.py"])
def test_benchmark_without_corpus_says_so_and_exits_0(script, tmp_path):
    """issue 17 item 12: a clear line and status 0, not a traceback."""
    import os
    import subprocess
    import sys

    repo = SAMPLES.parents[1]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(repo), os.environ.get(
        "PYTHONPATH", "")]))
    res = subprocess.run([sys.executable, str(repo / "benchmarks" / script), "--corpus",
                          str(tmp_path / "absent")], capture_output=True, text=True, env=env,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert "no corpus" in res.stdout and str(tmp_path / "absent") in res.stdout
    assert "Traceback" not in res.stderr
