"""Read the whole corpus repeatedly and print files per second.

The plain-loop figure is what a script gets from ``for p in paths:
luxkit.read(p)`` without importing numba itself: luxkit reads the first
number blocks with numpy and loads its compiled scanner (luxkit/formats/_scan.py)
by itself once the process has read ``AUTO_LOAD_BYTES`` (16 MB) of them. It is
printed twice: over the first ``--warmup-mb`` of file bytes of a fresh process
(the switch included: what a loop over a library of that size sees), and in the
steady state after them. The numpy figure (the scanner never loaded: a single
``luxkit info``) is printed too.

When the ``eulumdat`` package (Rust eulumdat-rs bindings), ``pyldt``
(eulumdat-py) or ``photompy`` is importable, the same files are read with it in
the same run and the ratio is printed. Files that a reader refuses are counted
as read (it did the work) and listed.

``--baseline DIR`` also measures another checkout of luxkit (e.g. ``git worktree
add /tmp/base HEAD~3``) in a subprocess, alternating with this one, and prints
both figures and their ratio: a before/after under the same machine load.

    python benchmarks/bench_read.py [--seconds 3] [--corpus PATH] [--baseline DIR] [--rounds 5]
                                    [--warmup-mb 40]
"""

from __future__ import annotations

import argparse
import importlib
import os
import subprocess
import sys
import time
from pathlib import Path

import luxkit

DEFAULT_CORPUS = Path(__file__).resolve().parents[2] / "shared" / "photometry" / "corpus"


def files_in(corpus: Path) -> list[Path]:
    return sorted(p for p in corpus.glob("**/*") if p.suffix.lower() in (".ies", ".ldt"))


def _read_all(read_one, paths, failures=None) -> None:
    for p in paths:
        try:
            read_one(p)
        except Exception as exc:  # noqa: BLE001 - a peer may raise anything
            if failures is not None:
                failures.append(f"{p.name}: {type(exc).__name__}")


def rate(read_one, paths, seconds: float, warmup_bytes: int = 0) -> tuple[float, int, list[str]]:
    """Files per second of ``read_one`` over ``paths`` (whole passes, >= ``seconds``), after
    a warm-up of one pass and at least ``warmup_bytes`` of files.

    Also sets ``rate.per_cpu_s``: files per second of this process's CPU time, the
    steadier figure on a loaded machine (wall time then includes waiting for a core),
    and ``rate.warmup_per_s``: files per second over the warm-up (wall).
    """
    failures: list[str] = []
    size = sum(p.stat().st_size for p in paths)
    start = time.perf_counter()
    _read_all(read_one, paths, failures)  # warm-up and failure list
    passes = 1
    while passes * size < warmup_bytes:
        _read_all(read_one, paths)
        passes += 1
    rate.warmup_per_s = passes * len(paths) / (time.perf_counter() - start)  # type: ignore
    n = 0
    start, cpu_start = time.perf_counter(), time.process_time()
    while True:
        _read_all(read_one, paths)
        n += len(paths)
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            rate.per_cpu_s = n / max(time.process_time() - cpu_start, 1e-9)  # type: ignore
            return n / elapsed, n, failures


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    ap.add_argument("--baseline", type=Path, help="another luxkit checkout to measure too")
    ap.add_argument("--rounds", type=int, default=5,
                    help="alternating subprocess runs of each checkout with --baseline (best "
                         "of them is printed: this VM's speed drifts by up to 1.5x)")
    ap.add_argument("--warmup-mb", type=float, default=40.0,
                    help="file megabytes a fresh process reads before the steady figure "
                         "(default 40: past luxkit's 16 MB switch to its compiled scanner)")
    ap.add_argument("--luxkit-only", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--numba", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    paths = files_in(args.corpus) if args.corpus.is_dir() else []
    if not paths:
        print(f"no corpus: no .ies/.ldt files under {args.corpus}; nothing to measure "
              "(give --corpus PATH)")
        return
    warmup = int(args.warmup_mb * 1e6)
    if args.luxkit_only:  # the baseline's subprocess: files/s of wall and of CPU time
        if args.numba:
            importlib.import_module("numba")
        wall = rate(read_and_expand, paths, args.seconds, warmup)[0]
        print(rate.warmup_per_s, wall, rate.per_cpu_s)  # type: ignore[attr-defined]
        return
    size = sum(p.stat().st_size for p in paths)
    print(f"corpus: {len(paths)} files, {size / 1e6:.2f} MB")
    if args.baseline:
        before_after(args.baseline, args.corpus, args.seconds, args.rounds, args.warmup_mb)

    lux = read_and_expand
    found = peers(paths)
    from luxkit.formats import _scan

    for mode in ("numpy", "plain"):
        if mode == "numpy":  # the scanner never loads: what one luxkit info reads with
            limit = _scan.AUTO_LOAD_BYTES
            _scan.AUTO_LOAD_BYTES = 1 << 62
            if "numba" in sys.modules:
                print("(numba was already imported: the numpy figures below are the scanner's)")
        else:
            _scan.AUTO_LOAD_BYTES = limit
        label = {"numpy": "numpy stream, the scanner kept off",
                 "plain": f"plain loop, steady state after {args.warmup_mb:g} MB"}[mode]
        ours, n, fails = rate(lux, paths, args.seconds, warmup if mode == "plain" else 0)
        print(f"luxkit ({label}): {ours:9.1f} files/s, "
              f"{rate.per_cpu_s:9.1f} files per CPU second "  # type: ignore
              f"({n} reads; {len(fails)} refused: {', '.join(fails)}; numba loaded: "
              f"{'numba' in sys.modules})")
        for name, peer, subset in found:
            if not subset:
                print(f"  {name:9s}: no files of its format in the corpus")
                continue
            ours_sub, _, _ = rate(lux, subset, args.seconds)
            theirs, n, fails = rate(peer, subset, args.seconds)
            print(f"  {name:9s}: {theirs:9.1f} files/s on its {len(subset)} files ({n} reads; "
                  f"{len(fails)} refused); luxkit on the same files {ours_sub:.1f} files/s; "
                  f"ratio luxkit/{name} = {ours_sub / theirs:.2f}")


def read_and_expand(p):
    return luxkit.read(p).intensity_cd  # parse + expansion to the whole sphere


def _rate_of(checkout: Path, corpus: Path, seconds: float, warmup_mb: float,
             numba: bool = False) -> tuple[float, float, float]:
    """Files/s (over the warm-up, then steady wall and CPU) of the luxkit in ``checkout``,
    measured by this script in a fresh subprocess (``numba``: with numba imported first)."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    out = subprocess.run([sys.executable, __file__, "--luxkit-only", "--corpus", str(corpus),
                          "--seconds", str(seconds), "--warmup-mb", str(warmup_mb)]
                         + (["--numba"] if numba else []),
                         env=env, check=True, capture_output=True, text=True,
                         cwd=checkout).stdout
    cold, wall, cpu = out.split()[-3:]
    return float(cold), float(wall), float(cpu)


def before_after(baseline: Path, corpus: Path, seconds: float, rounds: int = 5,
                 warmup_mb: float = 40.0) -> None:
    """The best of ``rounds`` alternating measurements of the baseline and of this checkout
    (this one as a plain loop, and with numba imported by the script)."""
    here = Path(luxkit.__file__).resolve().parents[1]
    runs: dict[str, list[tuple[float, float, float]]] = {"before": [], "after": [],
                                                         "after, numba imported": []}
    for _ in range(rounds):
        runs["before"].append(_rate_of(baseline, corpus, seconds, warmup_mb))
        runs["after"].append(_rate_of(here, corpus, seconds, warmup_mb))
        runs["after, numba imported"].append(_rate_of(here, corpus, seconds, warmup_mb,
                                                      numba=True))
    best = {k: tuple(max(r[i] for r in v) for i in range(3)) for k, v in runs.items()}
    print(f"plain loop: first {warmup_mb:g} MB of a fresh process (numba's import and luxkit's "
          "switch to its scanner included), then the steady state; best of "
          f"{rounds} alternating runs")
    for name, (cold, wall, cpu) in best.items():
        where = baseline if name == "before" else here
        print(f"{name:22s}: first {warmup_mb:g} MB {cold:8.1f} files/s; steady {wall:8.1f} "
              f"files/s, {cpu:8.1f} files per CPU second ({where})")
    for name in ("after", "after, numba imported"):
        b, a = best["before"], best[name]
        print(f"ratio {name}/before: first {warmup_mb:g} MB {a[0] / b[0]:.2f}; steady "
              f"{a[1] / b[1]:.2f} (wall), {a[2] / b[2]:.2f} (CPU)")
    print(f"load average after the runs: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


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
