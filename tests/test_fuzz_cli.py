"""Fuzzing writers and the command line (issue 10): only luxkit errors, no traceback, no hang,
bounded memory."""

from __future__ import annotations

import json
import random
import resource
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import luxkit
from luxkit.formats._tokens import decode

from conftest import CORPUS, REPO, SAMPLES
from fuzzing import ies_mutations, ldt_mutation

RSS_LIMIT_MB = 2048


def _sources() -> list[tuple[str, str]]:
    """(suffix, text) of the bundled samples and small corpus files."""
    files = sorted(SAMPLES.glob("*.ies")) + sorted(SAMPLES.glob("*.ldt"))
    if CORPUS.is_dir():
        files += [p for p in sorted(CORPUS.glob("*/*")) if p.suffix.lower() in (".ies", ".ldt")
                  and p.stat().st_size < 30_000]
    return [(p.suffix.lower(), decode(p.read_bytes())[0]) for p in files]


def _mutants(rng: random.Random, count: int) -> list[tuple[str, str]]:
    sources = _sources()
    out = []
    while len(out) < count:
        suffix, text = rng.choice(sources)
        if suffix == ".ies":
            out.append((suffix, next(ies_mutations(text, rng, 1))))
        else:
            mutated = ldt_mutation(rng, text)
            out.append((suffix, ldt_mutation(rng, mutated) if rng.random() < 0.3 else mutated))
    return out


def test_fuzzed_files_through_the_writers_raise_only_luxkit_errors(tmp_path):
    """Every mutant that reads (strict or lenient) is written to IES and EULUMDAT."""
    rng = random.Random(7)
    written = refused = 0
    for k, (suffix, text) in enumerate(_mutants(rng, 300)):
        for strict in (True, False):
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    dist = luxkit.parse(text, format=suffix[1:], source=f"fuzz{suffix}",
                                        strict=strict)
            except luxkit.LuxkitError:
                continue
            for target in ("ies", "ldt"):
                path = tmp_path / f"m{k}_{int(strict)}.{target}"
                try:
                    report = luxkit.write(dist, path, lossy="allow")
                except luxkit.LuxkitError as exc:
                    assert str(exc)
                    assert not path.exists()  # a refused file leaves nothing
                    refused += 1
                    continue
                back = luxkit.read(path, strict=False)
                assert np.isfinite(back.grid).all()
                assert report.flux_written_lm is not None and np.isfinite(report.flux_written_lm)
                written += 1
    assert written > 200, (written, refused)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left


def _limits() -> None:  # runs in the child before exec
    resource.setrlimit(resource.RLIMIT_AS, (8 << 30, 8 << 30))
    resource.setrlimit(resource.RLIMIT_CPU, (600, 600))


def _hostile_cases() -> dict[str, str]:
    """Small files that once crashed or hung the CLI (issue 10, defects 6 and 7)."""
    text = (SAMPLES / "downlight.ies").read_text(encoding="latin-1")
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("TILT="))
    head, rest = lines[:at], lines[at:]

    def ies(line10=None, line11=None, keywords=(), data=None):
        body = list(rest)
        if line10 is not None:
            body[1] = line10
        if line11 is not None:
            body[2] = line11
        if data is not None:
            body[5:] = data
        return "\n".join(head + list(keywords) + body) + "\n"

    n_values = len(" ".join(rest[5:]).split())
    return {
        "ballast_1e308.ies": ies(line11="1e308 1 19"),
        "multiplier_1e300.ies": ies(line10="1 2000 1e300 37 1 1 2 -0.15 -0.15 0"),
        "zero_flux.ies": ies(data=[" ".join(["0"] * n_values)]),
        "more_300k.ies": ies(keywords=["[OTHER] x"] + ["[MORE] y"] * 300_000),
        "bad_tokens_6k.ies": ies(data=[" ".join(rest[5:]) + " x" * 6_000]),
    }


def test_cli_over_fuzzed_files_under_resource_limits(tmp_path):
    cases, out = tmp_path / "cases", tmp_path / "out"
    cases.mkdir()
    out.mkdir()
    rng = random.Random(11)
    for k, (suffix, text) in enumerate(_mutants(rng, 120)):
        (cases / f"case{k:03d}{suffix}").write_text(text, encoding="latin-1", errors="replace")
    hostile = _hostile_cases()
    for name, text in hostile.items():
        (cases / name).write_text(text, encoding="latin-1")
    proc = subprocess.run([sys.executable, str(REPO / "tests" / "cli_fuzz_driver.py"),
                           str(cases), str(out)], cwd=REPO, capture_output=True, text=True,
                          timeout=900, preexec_fn=_limits,
                          env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin",
                               "HOME": str(tmp_path)})
    assert proc.returncode == 0, proc.stderr[-2000:]
    summary = json.loads(proc.stdout.strip().splitlines()[-1])
    assert summary["problems"] == []
    assert summary["runs"] == 4 * (120 + len(hostile))
    assert summary["slowest_s"] < 10.0
    assert summary["max_rss_mb"] < RSS_LIMIT_MB
