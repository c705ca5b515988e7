"""Round trips over the corpus: time per conversion, worst flux and intensity change.

Run: ``python benchmarks/convert_roundtrip.py``. Prints one line per route
(IES->IES, LDT->LDT, IES->LDT->IES, LDT->IES->LDT) with the number of files, the
mean time per written file, and the worst relative flux change and worst intensity
change at the files' nodes (relative to the maximum), split into type C files and
type A/B files (resampled to C-gamma on the routes through EULUMDAT).
"""

from __future__ import annotations

import csv
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

import luxkit
from luxkit.convert import write
from luxkit.photometry import luminous_flux

CORPUS = Path(__file__).resolve().parents[1].parent / "shared" / "photometry" / "corpus"


def read(p):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return luxkit.read(p)


def node_change(a, b):
    """Largest intensity change at b's stored nodes, as a fraction of a's maximum.

    NaN when the photometric type changed (resampled: the nodes are not common)."""
    if a.photometric_type != b.photometric_type:
        return float("nan")
    h, v = np.meshgrid(b.h_stored_deg, b.v_stored_deg, indexing="ij")
    top = float(np.max(a.stored_cd)) or 1.0
    return float(np.max(np.abs(a.intensity_native(h, v) - b.intensity_native(h, v)))) / top


def main() -> None:
    rows = list(csv.DictReader((CORPUS / "MANIFEST.tsv").open(), delimiter="\t"))
    routes = {"ies->ies": [".ies"], "ldt->ldt": [".ldt"], "ies->ldt->ies": [".ldt", ".ies"],
              "ldt->ies->ldt": [".ies", ".ldt"]}
    tmp = Path(tempfile.mkdtemp())
    for name, steps in routes.items():
        fmt = name.split("->")[0]
        stats = {"type C": [], "type A/B": []}
        times = []
        for row in rows:
            if row["format"] != fmt:
                continue
            try:
                src = read(CORPUS / row["file"])
            except luxkit.ParseError:
                continue
            cur = src
            for k, ext in enumerate(steps):
                out = tmp / f"f{k}{ext}"
                t0 = time.perf_counter()
                write(cur, out, lossy="allow", force=True)
                times.append(time.perf_counter() - t0)
                cur = read(out)
            kind = "type C" if src.photometric_type == "C" else "type A/B"
            fa, fb = luminous_flux(src), luminous_flux(cur)
            stats[kind].append((abs(fb / fa - 1) if fa else 0.0, node_change(src, cur)))
        for kind, vals in stats.items():
            if not vals:
                continue
            flux = max(v[0] for v in vals)
            node = np.nanmax([v[1] for v in vals]) if any(np.isfinite(v[1]) for v in vals) \
                else float("nan")
            node_text = (f"{node:.2e}" if np.isfinite(node)
                         else "n/a (resampled to C-gamma: no common nodes)")
            print(f"{name:15s} {kind:9s} files={len(vals):3d}  worst flux change={flux:.2e}  "
                  f"worst node change={node_text}")
        print(f"{name:15s} mean time per written file: {1000 * np.mean(times):.1f} ms")


if __name__ == "__main__":
    main()
