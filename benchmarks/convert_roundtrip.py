"""Round trips over the corpus between all four formats: worst flux and node change.

Run: ``python benchmarks/convert_roundtrip.py [--corpus PATH]``. For every corpus
file that is not MALFORMED (ANOMALOUS files are read leniently when the strict
reader refuses them, as MANIFEST.tsv describes) and every route
``source -> target -> source`` with target in IES, EULUMDAT, TM-33 and GLDF (the
source's own format included), prints one line per route and kind (type C files,
type A/B files) with the number of files that round-trip without an error, the
worst relative flux change (of the file after the round trip and of the target
file), the worst intensity change at the final file's nodes (relative to the
maximum), and the mean time per written file. Type A/B data are resampled to
C-gamma on the way through EULUMDAT (and GLDF, which embeds an LDT for those):
their node change is n/a there and their flux change is the resampling's.
Without the corpus it says so and exits with status 0.
"""

from __future__ import annotations

import argparse
import csv
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

import luxkit
from luxkit.convert import FORMATS, write
from luxkit.photometry import luminous_flux

CORPUS = Path(__file__).resolve().parents[2] / "shared" / "photometry" / "corpus"


def read(p, *, strict=True):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return luxkit.read(p, strict=strict)


def read_source(path: Path, notes: str):
    """The corpus file as the manifest says to read it (None: MALFORMED, skipped)."""
    notes = notes.lstrip('"')
    if notes.startswith("MALFORMED"):
        return None
    try:
        return read(path)
    except luxkit.ParseError:
        if notes.startswith("ANOMALOUS"):
            return read(path, strict=False)
        raise


def node_change(a, b):
    """Largest intensity change at b's stored nodes, as a fraction of a's maximum.

    NaN when the photometric type changed (resampled: the nodes are not common)."""
    if a.photometric_type != b.photometric_type:
        return float("nan")
    h, v = np.meshgrid(b.h_stored_deg, b.v_stored_deg, indexing="ij")
    top = float(np.max(a.stored_cd)) or 1.0
    return float(np.max(np.abs(a.intensity_native(h, v) - b.intensity_native(h, v)))) / top


def flux_change(a, b) -> float:
    """flux(b) / flux(a) - 1 (b's flux when a emits nothing)."""
    fa, fb = luminous_flux(a), luminous_flux(b)
    return fb / fa - 1 if fa else fb


def one_route(src, fmt: str, target: str, tmp: Path, times: list) -> tuple[float, float, float]:
    """(final flux change, target-file flux change, final node change) of src -> target -> fmt."""
    cur, changes = src, []
    for k, step in enumerate((target, fmt)):
        out = tmp / f"f{k}{FORMATS[step]}"
        t0 = time.perf_counter()
        write(cur, out, format=step, lossy="allow", force=True)
        times.append(time.perf_counter() - t0)
        cur = read(out)
        changes.append(flux_change(src, cur))
    return changes[1], changes[0], node_change(src, cur)


def _worst(values) -> str:
    finite = [v for v in values if np.isfinite(v)]
    return f"{max(finite):.2e}" if finite else "n/a (resampled: no common nodes)"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--corpus", type=Path, default=CORPUS,
                    help="folder with MANIFEST.tsv (default: %(default)s)")
    args = ap.parse_args()
    manifest = args.corpus / "MANIFEST.tsv"
    if not manifest.is_file():
        print(f"no corpus at {args.corpus} (no MANIFEST.tsv): nothing to measure; "
              "give --corpus PATH")
        return
    with manifest.open(newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh, delimiter="\t"))
    sources = []
    for row in rows:
        try:
            dist = read_source(args.corpus / row["file"], row.get("notes", ""))
        except luxkit.LuxkitError as exc:
            print(f"{row['file']}: refused: {str(exc).splitlines()[0]}")
            continue
        if dist is not None:
            sources.append((row["file"], row["format"], dist))
    print(f"corpus: {args.corpus}, {len(sources)} files read (MALFORMED skipped)")
    tmp = Path(tempfile.mkdtemp())
    for fmt in sorted({f for _, f, _ in sources}):
        for target in FORMATS:
            route = f"{fmt}->{target}->{fmt}"
            stats = {"type C": [], "type A/B": []}
            failed, times, resampled = [], [], []
            for name, f, src in sources:
                if f != fmt:
                    continue
                kind = "type C" if src.photometric_type == "C" else "type A/B"
                try:
                    stats[kind].append(one_route(src, fmt, target, tmp, times))
                except luxkit.LuxkitError as exc:
                    failed.append(f"{name}: {str(exc).splitlines()[0]}")
                    continue
                if not np.isfinite(stats[kind][-1][2]):
                    resampled.append(f"{name} {stats[kind][-1][0]:+.2e}")
            for kind, vals in stats.items():
                if not vals:
                    continue
                print(f"{route:15s} {kind:9s} ok={len(vals):3d}  "
                      f"worst |flux change|={max(abs(v[0]) for v in vals):.2e} "
                      f"(target file {max(abs(v[1]) for v in vals):.2e})  "
                      f"worst node change={_worst(v[2] for v in vals)}")
            if resampled:
                print(f"{route:15s} resampled, flux change per file: {'; '.join(resampled)}")
            for f in failed:
                print(f"{route:15s} FAILED {f}")
            if times:
                print(f"{route:15s} mean time per written file: {1000 * np.mean(times):.1f} ms")


if __name__ == "__main__":
    main()
