"""Seconds per datasheet (``luxkit.report``) for the bundled samples, PDF and HTML.

    python benchmarks/bench_report.py [FILE ...]

Prints, per file: PDF seconds and pages, HTML seconds and size. The first sheet also
pays for numba's compilation (illuminance and beam kernels) unless they are cached.
"""

from __future__ import annotations

import sys
import tempfile
import time
import warnings
from pathlib import Path

import luxkit

SAMPLES = Path(__file__).resolve().parents[1] / "data" / "ies_samples"


def main(files) -> None:
    out = Path(tempfile.mkdtemp())
    print(f"{'file':32s} {'pdf s':>7s} {'pages':>5s} {'html s':>7s} {'html kB':>8s}")
    for f in files:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            dist = luxkit.read(f)
        t0 = time.perf_counter()
        pdf = luxkit.report(dist, out / "s.pdf")
        t1 = time.perf_counter()
        page = luxkit.report(dist, out / "s.html")
        t2 = time.perf_counter()
        raw = pdf.read_bytes()
        pages = raw.count(b"/Type /Page") - raw.count(b"/Type /Pages")
        print(f"{Path(f).name:32s} {t1 - t0:7.2f} {pages:5d} {t2 - t1:7.2f} "
              f"{page.stat().st_size / 1024:8.0f}")


if __name__ == "__main__":
    main(sys.argv[1:] or sorted(SAMPLES.glob("*.ies")) + sorted(SAMPLES.glob("*.ldt")))
