"""Read the whole corpus repeatedly and print files per second.

When the ``eulumdat`` package (Rust eulumdat-rs bindings) is importable, the
same files are read with it in the same run and the ratio is printed. Files
that a reader refuses are counted as read (it did the work) and listed.

    python benchmarks/bench_read.py [--seconds 3] [--corpus PATH]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import luxkit

DEFAULT_CORPUS = Path(__file__).resolve().parents[2] / "shared" / "photometry" / "corpus"


def files_in(corpus: Path) -> list[Path]:
    return sorted(p for p in corpus.glob("**/*") if p.suffix.lower() in (".ies", ".ldt"))


def rate(read_one, paths, seconds: float) -> tuple[float, int, list[str]]:
    """Files per second of ``read_one`` over ``paths`` (whole passes, >= ``seconds``)."""
    failures: list[str] = []
    for p in paths:  # warm-up and failure list
        try:
            read_one(p)
        except Exception as exc:  # noqa: BLE001 - a peer may raise anything
            failures.append(f"{p.name}: {type(exc).__name__}")
    n = 0
    start = time.perf_counter()
    while True:
        for p in paths:
            try:
                read_one(p)
            except Exception:  # noqa: BLE001
                pass
        n += len(paths)
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return n / elapsed, n, failures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    args = ap.parse_args()
    paths = files_in(args.corpus) if args.corpus.is_dir() else []
    if not paths:
        print(f"no corpus: no .ies/.ldt files under {args.corpus}; nothing to measure "
              "(give --corpus PATH)")
        return
    size = sum(p.stat().st_size for p in paths)
    print(f"corpus: {len(paths)} files, {size / 1e6:.2f} MB")

    def lux(p):
        return luxkit.read(p).intensity_cd  # parse + expansion to the whole sphere

    ours, n, fails = rate(lux, paths, args.seconds)
    print(f"luxkit  : {ours:9.1f} files/s ({n} reads; {len(fails)} refused: {', '.join(fails)})")
    for name, peer, subset in peers(paths):
        if not subset:
            print(f"{name:9s}: no files of its format in the corpus")
            continue
        ours_sub, _, _ = rate(lux, subset, args.seconds)
        theirs, n, fails = rate(peer, subset, args.seconds)
        print(f"{name:9s}: {theirs:9.1f} files/s on its {len(subset)} files ({n} reads; "
              f"{len(fails)} refused); luxkit on the same files {ours_sub:.1f} files/s; "
              f"ratio luxkit/{name} = {ours_sub / theirs:.2f}")


def peers(paths):
    """(name, read function, files it reads) for each importable peer reader."""
    found = []
    ies = [p for p in paths if p.suffix.lower() == ".ies"]
    ldt = [p for p in paths if p.suffix.lower() == ".ldt"]
    try:
        import eulumdat  # type: ignore  (Rust eulumdat-rs bindings)

        def rs(p):
            if p.suffix.lower() == ".ies":
                return eulumdat.Eulumdat.from_ies_file(str(p))
            return eulumdat.Eulumdat.from_file(str(p))

        found.append(("eulumdat", rs, paths))
    except ImportError:
        print("eulumdat (eulumdat-rs bindings) not importable: no Rust peer ratio "
              "(its sdist needs crates.io to build)")
    try:
        import pyldt  # type: ignore  (eulumdat-py)

        found.append(("pyldt", lambda p: pyldt.LdtReader.read(p), ldt))
    except ImportError:
        print("pyldt (eulumdat-py) not importable")
    try:
        import photompy  # type: ignore

        found.append(("photompy", lambda p: photompy.IESFile.read(p), ies))
    except ImportError:
        print("photompy not importable")
    return found


if __name__ == "__main__":
    main()
