"""luxkit's BUG rating and IES lateral type against the manufacturer's declarations.

Lithonia's IES files declare both in their ``[DISTRIBUTION]`` keyword, e.g.
``TYPE VS, FULL CUTOFF, BUG RATING: B5 - U0 - G3``. This script reads a folder
of such files (by default ``../shared/photometry/lithonia`` next to the
checkout, as the tests find it; the files are third-party data of unknown
licence and are never copied into the repository), rates and types each one
with the luxkit on the path, and prints the agreement rates and every
disagreement with the zone lumens or reaches that decide it.

``manifest`` writes the folder's ``MANIFEST.tsv`` (path, source commit,
declared BUG, declared type, set), which ``tests/test_classification.py`` reads.
The set says what a file was used for: ``development`` (the 141 files the
rules were developed on, and a V / VS tolerance was chosen on) or ``held-out`` (fetched
afterwards to check them); files new to the manifest get ``--set``. The
agreement is printed per set and over all.

Run it with the checkout to measure first on the path::

    PYTHONPATH=$PWD python3 benchmarks/compare_declared_classes.py
    PYTHONPATH=/work/main python3 benchmarks/compare_declared_classes.py --folder DIR
    python3 benchmarks/compare_declared_classes.py manifest --commit SHA --set held-out
"""

from __future__ import annotations

import argparse
import csv
import re
import sys
import warnings
from pathlib import Path

#: the folder next to the checkout, as tests/conftest.py finds the corpus (--folder to change)
DEFAULT_FOLDER = Path(__file__).resolve().parents[2] / "shared" / "photometry" / "lithonia"

_BUG = re.compile(r"B\s*(\d)\s*-\s*U\s*(\d)\s*-\s*G\s*(\d)")
_TYPE = re.compile(r"\bTYPE\s+(VS|V|IV|III|II|I)\b")


def declared(text: str) -> tuple[str | None, str | None]:
    """(``"B5 U0 G3"``, ``"VS"``) from a ``[DISTRIBUTION]`` keyword's text (None if absent)."""
    bug = _BUG.search(text)
    kind = _TYPE.search(text)
    return ((f"B{bug[1]} U{bug[2]} G{bug[3]}" if bug else None), (kind[1] if kind else None))


def distribution_keyword(path: Path) -> str:
    """The ``[DISTRIBUTION]`` line of an IES file ('' if it has none)."""
    for line in path.read_text(encoding="latin-1").splitlines():
        if line.startswith("[DISTRIBUTION]"):
            return line[len("[DISTRIBUTION]"):].strip()
    return ""


def manifest_rows(folder: Path) -> list[dict[str, str]]:
    """MANIFEST.tsv's rows (path relative to ``folder``, commit, declared BUG and type)."""
    with (folder / "MANIFEST.tsv").open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh, delimiter="\t"))


def rate(path: Path) -> tuple[str, str | None, object, object]:
    """luxkit's BUG string, IES type, and the BugRating / IESClassification objects."""
    import luxkit
    from luxkit.photometry import ies_classification

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dist = luxkit.read(path)
    road = ies_classification(dist)
    bug = luxkit.bug_rating(dist)
    return str(bug), (road.ies_type if road is not None else None), bug, road


def compare(folder: Path) -> int:
    rows = manifest_rows(folder)
    counts: dict[str, list[int]] = {}  # set -> [bug ok, bug total, type ok, type total]
    lines = []
    for row in rows:
        got_bug, got_type, bug, road = rate(folder / row["path"])
        name = row["path"].split("/")[-1]
        tally = counts.setdefault(row.get("set") or "-", [0, 0, 0, 0])
        if row["declared_bug"]:
            tally[1] += 1
            if got_bug == row["declared_bug"]:
                tally[0] += 1
            else:
                zones = ", ".join(f"{z} {bug.zone_lumens[z]:.0f}"
                                  for z in ("FH", "FVH", "BH", "BVH"))
                lines.append(f"BUG  {name} ({row.get('set')}): declared {row['declared_bug']}, "
                             f"luxkit {got_bug} (type {got_type}; {zones} lm)")
        if row["declared_type"]:
            tally[3] += 1
            if got_type == row["declared_type"]:
                tally[2] += 1
            else:
                reach = ("" if road is None else f"; street {road.lateral_reach_mh:.2f}, "
                         f"house {road.house_reach_mh:.2f} MH")
                lines.append(f"type {name} ({row.get('set')}): declared {row['declared_type']}, "
                             f"luxkit {got_type}{reach}")
    print(f"{len(rows)} files in {folder}")
    counts["all"] = [sum(t[i] for t in counts.values()) for i in range(4)]
    for name, (bug_ok, bug_total, type_ok, type_total) in counts.items():
        print(f"{name}: BUG rating agrees on {bug_ok} of {bug_total} ({_pct(bug_ok, bug_total)}), "
              f"IES lateral type on {type_ok} of {type_total} ({_pct(type_ok, type_total)})")
    for line in lines:
        print("  " + line)
    return 0


def _pct(n: int, total: int) -> str:
    return f"{100.0 * n / total:.1f} %" if total else "-"


def write_manifest(folder: Path, commit: str, new_set: str) -> int:
    """MANIFEST.tsv of every IES file that declares a BUG rating or a type; a file already
    listed keeps its commit and set, a new one gets ``commit`` and ``new_set``."""
    out = folder / "MANIFEST.tsv"
    known = {r["path"]: r for r in manifest_rows(folder)} if out.is_file() else {}
    rows = []
    for path in sorted(folder.rglob("*.ies")):
        bug, kind = declared(distribution_keyword(path))
        rel = path.relative_to(folder).as_posix()
        if not (bug or kind):
            continue
        old = known.get(rel, {})
        rows.append({"path": rel, "commit": old.get("commit") or commit,
                     "declared_bug": bug or "", "declared_type": kind or "",
                     "set": old.get("set") or new_set})
    with out.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, ["path", "commit", "declared_bug", "declared_type", "set"],
                                delimiter="\t", lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {out} ({len(rows)} files)")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("command", nargs="?", default="compare", choices=("compare", "manifest"))
    parser.add_argument("--folder", type=Path, default=DEFAULT_FOLDER)
    parser.add_argument("--commit", default="", help="source commit recorded by 'manifest'")
    parser.add_argument("--set", default="held-out", dest="new_set",
                        help="set recorded by 'manifest' for files new to MANIFEST.tsv")
    args = parser.parse_args(argv)
    if not args.folder.is_dir():
        print(f"no folder {args.folder}", file=sys.stderr)
        return 1
    if args.command == "manifest":
        return write_manifest(args.folder, args.commit, args.new_set)
    return compare(args.folder)


if __name__ == "__main__":
    sys.exit(main())
