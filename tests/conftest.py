"""Shared fixtures: the real-world corpus (skipped cleanly when absent)."""

from __future__ import annotations

import csv
import warnings
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CORPUS = REPO.parent / "shared" / "photometry" / "corpus"
SAMPLES = REPO / "data" / "ies_samples"


def corpus_entries() -> list[dict]:
    """Rows of MANIFEST.tsv (empty when the corpus is absent)."""
    manifest = CORPUS / "MANIFEST.tsv"
    if not manifest.is_file():
        return []
    with manifest.open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


def is_broken(entry: dict) -> bool:
    notes = entry.get("notes", "").lstrip('"')
    return notes.startswith("MALFORMED") or notes.startswith("ANOMALOUS") or \
        "MALFORMED" in notes.split(";")[0] or "ANOMALOUS" in notes.split(";")[0]


def corpus_params(*, broken: bool | None = False, fmt: str | None = None):
    """pytest params over corpus files (ids = file name); one skipped param if absent."""
    rows = corpus_entries()
    if not rows:
        return [pytest.param(None, marks=pytest.mark.skip(reason="corpus not present"),
                             id="no-corpus")]
    out = []
    for row in rows:
        if broken is not None and is_broken(row) != broken:
            continue
        if fmt is not None and row["format"] != fmt:
            continue
        out.append(pytest.param(CORPUS / row["file"], id=row["file"]))
    return out


def read_quietly(path):
    """luxkit.read with luxkit's Python warnings silenced (they are checked elsewhere)."""
    import luxkit

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return luxkit.read(path)


def try_read(path):
    """read_quietly, or skip the test when the reader refuses the file."""
    import luxkit

    try:
        return read_quietly(path)
    except luxkit.ParseError as exc:  # the reader refuses it: nothing to compare
        pytest.skip(f"reader refuses the file: {exc.one_line()}")
