"""Time per MB of the text paths at growing input sizes: is each linear?

Cases (inputs are generated in memory, sizes double up to ``--max-mb``):

- ``more``: an IES header whose one keyword continues on n ``[MORE]`` lines, read;
- ``lenient``: n non-numbers among the IES numbers (all on one line, the worst
  case for positions), read in lenient mode (n positioned warnings);
- ``ies-keyword``: one keyword value of n characters written as LM-63-2002 (wrapped
  on ``[MORE]`` lines) and as LM-63-2019 (one line), each read back;
- ``ies-data`` / ``ldt-data``: a large valid candela block, read and written.

For each case the script prints the time per size (the best of up to three
runs within about a second), the time per MB, and the ratio of the time per MB
at the largest size to that at the smallest (close to 1 means linear; a
quadratic path doubles it with every doubling of the size; cache effects and a
shared machine move it by some tens of percent).
Timings are printed, never asserted.

    python benchmarks/bench_linear.py [--max-mb 16] [--steps 5] [--cases more,lenient]

The default run (largest input 16 MB, five sizes per case) takes about a
minute; ``--max-mb 64 --steps 6`` reaches the 64 MB input cap (about three minutes).
"""

from __future__ import annotations

import argparse
import gc
import time
import warnings

import numpy as np

from luxkit import Distribution
from luxkit.formats import decode
from luxkit.formats.eulumdat import parse_ldt
from luxkit.formats.eulumdat_writer import format_ldt
from luxkit.formats.ies import parse_ies
from luxkit.formats.ies_writer import format_ies

MB = 1e6
_DATA_TAIL = "TILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 70.7 0\n"


def more_lines_file(size_bytes: int) -> bytes:
    """An IES file whose [TEST] keyword continues on ``[MORE]`` lines of 10 bytes."""
    n = max(size_bytes // 10, 1)
    return ("IESNA:LM-63-2002\n[TEST] start\n" + "[MORE] abc\n" * n + _DATA_TAIL).encode()


def bad_tokens_file(size_bytes: int) -> bytes:
    """An IES file with non-numbers (11 bytes each, one line) before the candela values."""
    n = max(size_bytes // 11, 1)
    bad = " ".join(f"x{i:09d}" for i in range(n))
    return ("IESNA:LM-63-2002\n[TEST] bad tokens\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n"
            "0 45 90\n0\n" + bad + "\n100 70.7 0\n").encode()


def long_keyword(size_bytes: int) -> Distribution:
    """A distribution whose [TEST] keyword is ``size_bytes`` characters of words."""
    d = Distribution.from_arrays([0.0], [0.0, 45.0, 90.0], [[100.0, 70.7, 0.0]])
    value = "lamp " * (size_bytes // 5)
    d.meta.keywords["TEST"] = value
    d.meta.keyword_lines.append(("TEST", value))
    return d


def ies_data_file(size_bytes: int) -> bytes:
    """A valid type C IES file of about ``size_bytes``: 181 vertical angles, many planes."""
    n_v = 181
    row = " ".join(f"{1000.0 * np.cos(np.radians(g / 2)) + 0.5:.1f}" for g in range(n_v))
    n_h = max(size_bytes // (len(row) + 1), 2)
    h = " ".join(repr(float(x)) for x in np.linspace(0.0, 360.0, n_h))
    v = " ".join(str(g) for g in np.linspace(0.0, 180.0, n_v))
    head = (f"IESNA:LM-63-2002\n[TEST] large\nTILT=NONE\n1 -1 1 {n_v} {n_h} 1 2 0 0 0\n1 1 0\n"
            f"{v}\n{h}\n")
    return (head + "\n".join([row] * n_h) + "\n").encode()


def ldt_data_file(size_bytes: int) -> bytes:
    """A valid EULUMDAT file (Isym 0) of about ``size_bytes``: 181 gammas, many C planes."""
    ng = 181
    plane = "\n".join(f"{300.0 * np.cos(np.radians(g / 2)) + 0.5:.1f}" for g in range(ng))
    mc = max(size_bytes // (len(plane) + 1), 2)
    head = ["ACME", "1", "0", str(mc), repr(360.0 / mc),
            str(ng), "1", "", "large", "", "", "", "100", "0", "30", "80", "0", "0", "0",
            "0", "0", "100", "85", "1", "0", "1", "1", "LED", "2000", "3000K", "80", "20"]
    angles = [repr(float(c)) for c in np.arange(mc) * (360.0 / mc)]
    angles += [str(float(g)) for g in range(ng)]
    text = "\n".join(head + ["0.5"] * 10 + angles) + "\n" + "\n".join([plane] * mc) + "\n"
    return text.encode()


def _read_ies(data: bytes, *, strict: bool = True):
    text, _ = decode(data)
    return parse_ies(text, strict=strict)


def _keyword_round_trip(d: Distribution, version: str) -> int:
    text = format_ies(d, version=version)
    parse_ies(text)
    return len(text)


# name -> (make input of n bytes, run on it -> bytes processed, what is measured)
CASES = {
    "more": (more_lines_file, lambda data: (_read_ies(data), len(data))[1],
             "read an IES header with [MORE] lines"),
    "lenient": (bad_tokens_file, lambda data: (_read_ies(data, strict=False), len(data))[1],
                "read non-numbers in lenient mode"),
    "ies-keyword-2002": (long_keyword, lambda d: _keyword_round_trip(d, "2002"),
                         "write a long keyword as LM-63-2002 ([MORE] lines) and read it back"),
    "ies-keyword-2019": (long_keyword, lambda d: _keyword_round_trip(d, "2019"),
                         "write a long keyword as LM-63-2019 (one line) and read it back"),
    "ies-data-read": (ies_data_file, lambda data: (_read_ies(data), len(data))[1],
                      "read a large IES candela block"),
    "ies-data-write": (lambda n: _read_ies(ies_data_file(n)),
                       lambda d: len(format_ies(d)), "write a large IES candela block"),
    "ldt-data-read": (ldt_data_file,
                      lambda data: (parse_ldt(decode(data)[0]), len(data))[1],
                      "read a large EULUMDAT intensity block"),
    "ldt-data-write": (lambda n: parse_ldt(decode(ldt_data_file(n))[0]),
                       lambda d: len(format_ldt(d)), "write a large EULUMDAT intensity block"),
}


def _best_time(run, data, *, runs: int = 3, budget_s: float = 1.0) -> tuple[float, int]:
    """(shortest time of up to ``runs`` runs, bytes processed); stops repeating once the
    runs took ``budget_s`` (the machine may be shared: the minimum is the least disturbed)."""
    best, spent = float("inf"), 0.0
    for _ in range(runs):
        gc.collect()
        start = time.perf_counter()
        processed = run(data)
        elapsed = time.perf_counter() - start
        best, spent = min(best, elapsed), spent + elapsed
        if spent >= budget_s:
            break
    return best, processed


def bench(name: str, sizes_mb: list[float]) -> None:
    make, run, what = CASES[name]
    print(f"\n{name}: {what}")
    print(f"  {'size MB':>9} {'time s':>9} {'s per MB':>9}")
    run(make(int(sizes_mb[0] * MB)))  # warm-up: lazy imports and caches are not timed
    per_mb = []
    for size in sizes_mb:
        data = make(int(size * MB))
        elapsed, processed = _best_time(run, data)
        per_mb.append(elapsed / (processed / MB))
        print(f"  {processed / MB:9.2f} {elapsed:9.3f} {per_mb[-1]:9.4f}")
        del data
    print(f"  ratio of s/MB, largest to smallest size: {per_mb[-1] / per_mb[0]:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--max-mb", type=float, default=16.0, help="largest input size in MB")
    ap.add_argument("--steps", type=int, default=5, help="number of sizes (each 2x the last)")
    ap.add_argument("--cases", default=",".join(CASES), help="comma-separated case names")
    args = ap.parse_args()
    sizes = [args.max_mb / 2 ** k for k in reversed(range(args.steps))]
    warnings.simplefilter("ignore")  # the writers' notes about wrapped keywords
    total = time.perf_counter()
    for name in args.cases.split(","):
        bench(name.strip(), sizes)
    print(f"\ntotal {time.perf_counter() - total:.1f} s (largest input {args.max_mb:g} MB)")


if __name__ == "__main__":
    main()
