"""The catalogue of a generated manufacturer library: files/s per core, and 2 workers vs serial.

For each size (300, 3,000 and 30,000 files by default) a tree of real-sized IES
and EULUMDAT files is written by benchmarks/manufacturer_tree.py (kept under
``--trees DIR`` and reused when it is there). Then, alternately for ``--rounds``
rounds, ``catalog(tree)`` in this process and ``catalog(tree, workers=2)`` (what
``luxkit catalog --workers 2`` runs: forked processes, or serial below
PARALLEL_MIN_FILES with a note). Printed per size: files/s of the serial run by
the wall clock and per second of this process's CPU time (files/s per core,
whatever else the machine runs), the workers' files/s and CPU time a file (in
the workers, and here: the batches' overhead), the ratio of the best times, the
note, the load average, and whether the tables are identical; then
the ``previous=`` (``--update``) pass on the unchanged tree.

    PYTHONPATH=$PWD nice -n 10 python3 benchmarks/bench_catalog.py [--sizes 300 3000 30000]
        [--trees /tmp/catalog_trees] [--rounds 2] [--workers 2]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from manufacturer_tree import write_tree  # noqa: E402


def _tree(root: Path, n_files: int) -> Path:
    """The generated tree of ``n_files`` under ``root`` (written once, then reused)."""
    folder = root / f"tree{n_files}"
    done = folder / ".complete"
    if not done.exists():
        t0 = time.perf_counter()
        write_tree(folder, n_files)
        done.write_text("")
        print(f"wrote {n_files} files in {time.perf_counter() - t0:.0f} s", flush=True)
    return folder


def _load() -> str:
    return "load %.1f %.1f %.1f" % os.getloadavg()


def _children_cpu_s() -> float:
    """CPU seconds of the finished child processes (a worker pool's, once it is closed)."""
    t = os.times()
    return t.children_user + t.children_system


def _timed(func):
    """(result, wall s, CPU s of this process, CPU s of its children) of ``func()``."""
    w0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu_s()
    out = func()
    return out, time.perf_counter() - w0, time.process_time() - c0, _children_cpu_s() - k0


def _bench(tree: Path, n: int, rounds: int, workers: int) -> None:
    import pandas.testing as pdt

    from luxkit.catalog import catalog

    serial_s, cpu_s, par_s, notes = [], [], [], []
    for _ in range(rounds):
        serial, wall, cpu, _ = _timed(lambda: catalog(tree))
        serial_s.append(wall)
        cpu_s.append(cpu)
        print(f"  {n:6d} files serial:    {wall:7.2f} s {n / wall:6.0f} files/s, "
              f"{n / cpu:6.0f} files/s per CPU-second  ({_load()})", flush=True)
        parallel, wall, own, kids = _timed(lambda: catalog(tree, workers=workers,
                                                          note=notes.append))
        par_s.append(wall)
        print(f"  {n:6d} files {workers} workers: {wall:7.2f} s {n / wall:6.0f} files/s; CPU a "
              f"file: {1e3 * kids / n:.2f} ms in the workers, {1e3 * own / n:.2f} ms here "
              f"(serial: {1e3 * cpu / n:.2f} ms)  ({_load()})", flush=True)
        pdt.assert_frame_equal(serial, parallel)
    errors = int(serial["error"].notna().sum())
    print(f"{n} files ({len(serial)} rows, {errors} error rows): serial {n / min(serial_s):.0f} "
          f"files/s, {n / min(cpu_s):.0f} files/s per core (CPU time); {workers} workers "
          f"{n / min(par_s):.0f} files/s: {min(serial_s) / min(par_s):.2f}x serial (best of "
          f"{rounds}; each round {', '.join(f'{s / p:.2f}' for s, p in zip(serial_s, par_s))})"
          f"; tables identical: yes; {_load()}")
    for note in sorted(set(notes)):
        print(f"  note: {note}")
    again, wall, _, _ = _timed(lambda: catalog(tree, previous=serial))
    pdt.assert_frame_equal(serial, again)
    print(f"  previous= (--update) on the unchanged tree: {wall:.2f} s (hashing only)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[300, 3000, 30000])
    parser.add_argument("--trees", type=Path, default=Path("/tmp/luxkit_catalog_trees"))
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    from luxkit import _jit
    from luxkit.catalog import PARALLEL_MIN_FILES, catalog
    from luxkit.convert import batch_inputs

    trees = {n: _tree(args.trees, n) for n in args.sizes}
    _jit.load_numba()
    some = [str(f) for f, _ in batch_inputs(trees[min(args.sizes)])[:100]]
    catalog(some)  # the kernels compiled or loaded outside the timing
    print(f"{os.cpu_count()} cores; PARALLEL_MIN_FILES = {PARALLEL_MIN_FILES}; {_load()}")
    for n in args.sizes:
        _bench(trees[n], n, args.rounds, args.workers)


if __name__ == "__main__":
    main()
