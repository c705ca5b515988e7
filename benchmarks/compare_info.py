"""Capture and compare the public results of a luxkit checkout over the whole corpus.

``capture`` runs ``luxkit info --json`` (through the CLI app itself, in process)
on every file of the photometry corpus (``MANIFEST.tsv``) and of
``data/ies_samples``: strict, and ``--lenient`` when strict reading refuses the
file, and once more with ``--lumens 1000``. It adds a few public results that
``info`` does not print: intensities at fixed directions, beam angles in the
C0/C90 planes, the luminance table, projected areas, and planar illuminance on
a small grid under the luminaire. Everything goes into one JSON file.

``compare`` loads two captures and prints the number of values that differ by
more than a relative tolerance (1e-12 unless told), listing the first few.

Run the capture with the checkout to measure first on the path::

    PYTHONPATH=/path/to/checkout python3 benchmarks/compare_info.py capture before.json
    PYTHONPATH=$PWD python3 benchmarks/compare_info.py capture after.json
    python3 benchmarks/compare_info.py compare before.json after.json
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

#: the corpus next to the checkout, as tests/conftest.py finds it (--corpus to change)
DEFAULT_CORPUS = Path(__file__).resolve().parents[2] / "shared" / "photometry" / "corpus"


def corpus_files(corpus: Path, samples: Path) -> list[Path]:
    files = []
    manifest = corpus / "MANIFEST.tsv"
    if manifest.is_file():
        with manifest.open(newline="", encoding="utf-8") as fh:
            files += [corpus / row["file"] for row in csv.DictReader(fh, delimiter="\t")]
    files += sorted(p for p in samples.iterdir() if p.suffix.lower() in (".ies", ".ldt"))
    return files


def _cli_json(runner, app, args: list[str]) -> dict:
    res = runner.invoke(app, args)
    if res.exit_code != 0:
        return {"exit_code": res.exit_code, "stderr": (res.stderr or res.output).strip()}
    return json.loads(res.stdout)


def _extras(path: Path) -> dict:
    import numpy as np

    import luxkit

    try:
        dist = luxkit.read(path, strict=False)
    except luxkit.LuxkitError as exc:
        return {"error": str(exc).splitlines()[0]}
    c = np.array([0.0, 17.5, 45.0, 90.0, 133.0, 180.0, 270.0, 359.0])
    g = np.array([0.0, 0.3, 10.0, 33.3, 60.0, 89.9, 90.0, 120.0, 179.7, 180.0])
    cc, gg = np.meshgrid(c, g, indexing="ij")
    out: dict = {"intensity": dist.intensity(cc, gg).tolist()}
    try:
        out["beam_c0_c90"] = luxkit.beam_angles(dist, planes_deg=[0.0, 90.0]).as_dict()
    except luxkit.LuxkitError as exc:
        out["beam_error"] = str(exc).splitlines()[0]
    out["beam_cie"] = luxkit.beam_angles(dist, definition="CIE").as_dict()
    out["written"] = _written(dist)
    out["tilted_30_flux"] = luxkit.luminous_flux(luxkit.tilted(dist, 30.0))
    out["tilted_30_grid"] = luxkit.tilted(dist, 30.0).intensity(cc, gg).tolist()
    try:
        out["luminance"] = luxkit.luminance_table(dist).as_dict()
    except luxkit.LuxkitError as exc:
        out["luminance_error"] = str(exc).splitlines()[0]
    try:
        out["projected_area"] = np.asarray(luxkit.projected_area_m2(dist, cc, gg)).tolist()
    except luxkit.LuxkitError as exc:
        out["projected_area_error"] = str(exc).splitlines()[0]
    x, y = np.meshgrid(np.linspace(-3, 3, 7), np.linspace(-3, 3, 7))
    pts = np.column_stack([x.ravel(), y.ravel(), np.zeros(x.size)])
    lum = luxkit.Luminaire(dist, position=(0.3, -0.2, 3.0))
    normals = {"planar": [0.0, 0.0, 1.0], "cylindrical": None, "semicylindrical": [1.0, 0, 0]}
    for mode, normal in normals.items():
        try:
            out[f"lux_{mode}"] = np.asarray(
                luxkit.illuminance(pts, normal, [lum], mode=mode)).tolist()
            out[f"lux_{mode}_tilted_normal"] = np.asarray(luxkit.illuminance(
                pts, [0.3, -0.4, 0.8], [lum], mode=mode)).tolist() if normal else None
        except luxkit.LuxkitError as exc:
            out[f"lux_{mode}_error"] = str(exc).splitlines()[0]
    return out


class _Notes:
    """A writer report that keeps every loss and note."""

    def __init__(self):
        self.lines: list[str] = []

    def warn(self, message):
        self.lines.append("warn: " + message)

    def note(self, message):
        self.lines.append("note: " + message)


def _written(dist) -> dict:
    """The IES and EULUMDAT text the writers make of ``dist``, with their notes."""
    import re

    from luxkit.formats.eulumdat_writer import format_ldt
    from luxkit.formats.ies_writer import format_ies

    out = {}
    for name, fn in (("ies", format_ies), ("ldt", format_ldt)):
        notes = _Notes()
        try:
            text = fn(dist, report=notes)
        except Exception as exc:  # noqa: BLE001 - a refusal is a result too
            text = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
        # the date a writer stamps is not a result
        out[name] = {"text": re.sub(r"\d{4}-\d{2}-\d{2}", "<date>", text),
                     "notes": notes.lines}
    return out


def capture(out_path: Path, corpus: Path) -> None:
    from typer.testing import CliRunner

    from cli.main import app
    import luxkit

    samples = Path(luxkit.__file__).resolve().parents[1] / "data" / "ies_samples"
    runner = CliRunner()
    results: dict = {"luxkit": str(Path(luxkit.__file__).resolve().parent), "files": {}}
    for path in corpus_files(corpus, samples):
        key = f"{path.parent.name}/{path.name}"
        entry = {"info": _cli_json(runner, app, ["info", "--json", str(path)])}
        if "exit_code" in entry["info"]:
            entry["info_lenient"] = _cli_json(runner, app, ["info", "--json", "--lenient",
                                                            str(path)])
        entry["info_lumens"] = _cli_json(runner, app, ["info", "--json", "--lenient",
                                                       "--lumens", "1000", str(path)])
        entry["extras"] = _extras(path)
        results["files"][key] = entry
    # the sample files' names carry the checkout's folder: make them comparable
    text = json.dumps(results, indent=1, allow_nan=True)
    text = text.replace(json.dumps(str(samples.parent.parent))[1:-1], "<checkout>")
    out_path.write_text(text, encoding="utf-8")
    print(f"{len(results['files'])} files captured from {results['luxkit']} -> {out_path}")


def _walk(a, b, where: str, rtol: float, diffs: list, counts: dict) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                diffs.append((f"{where}/{k}", a.get(k, "<absent>"), b.get(k, "<absent>")))
                continue
            _walk(a[k], b[k], f"{where}/{k}", rtol, diffs, counts)
        return
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append((where, f"list of {len(a)}", f"list of {len(b)}"))
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _walk(x, y, f"{where}[{i}]", rtol, diffs, counts)
        return
    counts["values"] += 1
    num = (int, float)
    if isinstance(a, num) and isinstance(b, num) and not isinstance(a, bool) \
            and not isinstance(b, bool):
        if math.isnan(a) and math.isnan(b):
            return
        if a == b:
            return
        scale = max(abs(a), abs(b))
        if not (math.isfinite(a) and math.isfinite(b)) or abs(a - b) > rtol * scale:
            diffs.append((where, a, b))
        return
    if a != b:
        diffs.append((where, a, b))


def compare(before: Path, after: Path, rtol: float, show: int) -> int:
    a = json.loads(before.read_text(encoding="utf-8"))["files"]
    b = json.loads(after.read_text(encoding="utf-8"))["files"]
    diffs: list = []
    counts = {"values": 0}
    _walk(a, b, "", rtol, diffs, counts)
    for where, x, y in diffs[:show]:
        print(f"  {where}: {str(x)[:100]!s} -> {str(y)[:100]!s}")
    print(f"{len(a)} files, {counts['values']} values compared; "
          f"{len(diffs)} differ by more than {rtol:g} relative")
    return len(diffs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    cap = sub.add_parser("capture")
    cap.add_argument("out", type=Path)
    cap.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    cmp_ = sub.add_parser("compare")
    cmp_.add_argument("before", type=Path)
    cmp_.add_argument("after", type=Path)
    cmp_.add_argument("--rtol", type=float, default=1e-12)
    cmp_.add_argument("--show", type=int, default=20)
    args = ap.parse_args()
    if args.cmd == "capture":
        capture(args.out, args.corpus)
    else:
        sys.exit(1 if compare(args.before, args.after, args.rtol, args.show) else 0)


if __name__ == "__main__":
    main()
