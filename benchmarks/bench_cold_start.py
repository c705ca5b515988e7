"""Cold start of luxkit's commands: wall time of each in a fresh interpreter, heavy imports.

Each command runs in a fresh interpreter (median of ``--runs``, after one warm-up run
that fills the file cache and the numba disk cache); the baseline is ``python -c pass``
and ``import numpy``. Then one run under ``-X importtime`` lists which heavy modules the
command imported and its slowest top-level imports. Covered (issue 29, targets on a quiet
2-core machine):

- ``luxkit info`` (< 0.5 s) and ``luxkit units`` (issue 15);
- ``luxkit plot`` of a polar curve to PNG (< 0.8 s);
- ``luxkit report`` to one PDF datasheet (< 2 s) and one HTML datasheet;
- a batch of 16 PDF sheets (``luxkit report FOLDER -o OUT``): the time per sheet after
  the first, (T(16 sheets) - T(1 sheet)) / 15 (< 1 s), from ``--batch-runs`` runs of each;
- ``luxkit ugr`` and ``luxkit cu``;
- ``luxkit render`` of the sample office, data/scenes/office.toml (< 10 s), median of
  ``--render-runs`` (fewer than ``--runs``: it is the long one).

With ``--baseline DIR`` (another checkout, e.g. ``git worktree add --detach /tmp/base
main``) every run alternates between this checkout and DIR, so both see the same load;
the load average is printed before and after.

    python3 benchmarks/bench_cold_start.py [--runs 7] [--baseline /tmp/base] [--only plot,pdf]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SAMPLES = REPO / "data" / "ies_samples"
SMALL = SAMPLES / "downlight.ies"
SHEET = SAMPLES / "office.ldt"
SCENE = REPO / "data" / "scenes" / "office.toml"
HEAVY = ("numba", "pyvista", "vtk", "matplotlib", "scipy", "colour", "trimesh", "pandas",
         "dask")
BATCH_SHEETS = 16


def _commands(out: Path) -> dict[str, tuple[list[str], float | None, str]]:
    """label -> (interpreter arguments, target s or None, group)."""
    luxkit = ["-m", "cli.main"]
    return {
        "python -c pass": (["-c", "pass"], None, "base"),
        "import numpy": (["-c", "import numpy"], None, "base"),
        f"luxkit info {SMALL.name}": ([*luxkit, "info", str(SMALL)], 0.5, "info"),
        f"luxkit info {SMALL.name} --json": ([*luxkit, "info", str(SMALL), "--json"], 0.5,
                                              "info"),
        "luxkit units 500 lx fc": ([*luxkit, "units", "500", "lx", "fc"], None, "info"),
        f"luxkit plot {SHEET.name} (polar PNG)": (
            [*luxkit, "plot", str(SHEET), "-o", str(out / "polar.png")], 0.8, "plot"),
        f"luxkit report {SHEET.name} (PDF)": (
            [*luxkit, "report", str(SHEET), "-o", str(out / "sheet.pdf")], 2.0, "pdf"),
        f"luxkit report {SHEET.name} (HTML)": (
            [*luxkit, "report", str(SHEET), "-o", str(out / "sheet.html")], None, "html"),
        f"luxkit ugr {SHEET.name}": ([*luxkit, "ugr", str(SHEET)], None, "ugr"),
        f"luxkit cu {SHEET.name}": ([*luxkit, "cu", str(SHEET)], None, "cu"),
    }


def _env(root: Path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = f"{root}{os.pathsep}{env.get('PYTHONPATH', '')}"
    return env


def _wall_s(root: Path, args: list[str]) -> float:
    """Seconds of one run of ``args`` with ``root``'s luxkit (run from ``root``)."""
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, *args], env=_env(root), cwd=root,
                         capture_output=True, text=True)
    elapsed = time.perf_counter() - t0
    if res.returncode not in (0,):
        raise SystemExit(f"{root}: {' '.join(args)} failed ({res.returncode}):\n"
                         f"{res.stderr[-2000:]}")
    return elapsed


def _imports(root: Path, args: list[str]) -> tuple[list[str], list[tuple[float, str]]]:
    err = subprocess.run([sys.executable, "-X", "importtime", *args], env=_env(root),
                         cwd=root, check=True, capture_output=True, text=True).stderr
    heavy, top = set(), []
    for line in err.splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line.split("|")
        module = name.strip()
        if module.split(".")[0] in HEAVY:
            heavy.add(module.split(".")[0])
        if not name.startswith("  ") and cumulative.strip().isdigit():
            top.append((int(cumulative) / 1e6, module))
    return sorted(heavy), sorted(top, reverse=True)[:5]


def _alternate(roots: list[Path], args: list[str], runs: int, *,
               warm: bool = True) -> list[list[float]]:
    """Wall times per root, the roots taking turns run by run."""
    if warm:
        for root in roots:
            _wall_s(root, args)
    times: list[list[float]] = [[] for _ in roots]
    for _ in range(runs):
        for k, root in enumerate(roots):
            times[k].append(_wall_s(root, args))
    return times


def _load() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def _batch_folder(tmp: Path, n: int) -> tuple[Path, Path]:
    """A folder of ``n`` sample files (the repository's samples, repeated) and one of 1."""
    many, one = tmp / f"batch{n}", tmp / "batch1"
    many.mkdir()
    one.mkdir()
    samples = sorted(p for p in SAMPLES.iterdir() if p.suffix in (".ies", ".ldt"))
    for k in range(n):
        src = samples[k % len(samples)]
        shutil.copyfile(src, many / f"{k:02d}_{src.name}")
    shutil.copyfile(SHEET, one / SHEET.name)
    return many, one


def _row(label: str, times: list[list[float]], target: float | None, note: str = "") -> None:
    meds = [statistics.median(t) for t in times]
    line = f"{label:<40} {meds[0]:9.3f} {min(times[0]):7.3f}"
    if len(meds) > 1:
        line += f" {meds[1]:10.3f} {meds[1] / meds[0]:8.2f}x"
    if target is not None:
        line += f"  target < {target:g} s: {'met' if meds[0] < target else 'NOT met'}"
    print(line + (f"  {note}" if note else ""), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--render-runs", type=int, default=3)
    parser.add_argument("--batch-runs", type=int, default=3)
    parser.add_argument("--baseline", type=Path, default=None,
                        help="another checkout, run alternately with this one")
    parser.add_argument("--only", default=None,
                        help="comma-separated groups: base,info,plot,pdf,html,ugr,cu,batch,"
                             "render")
    parser.add_argument("--no-imports", action="store_true",
                        help="skip the -X importtime listing")
    opts = parser.parse_args()
    groups = None if opts.only is None else set(opts.only.split(","))
    roots = [REPO] + ([opts.baseline.resolve()] if opts.baseline else [])
    print(f"load average at start: {_load()}; {opts.runs} runs a command "
          f"({opts.render_runs} for render, {opts.batch_runs} for the batch)")
    head = f"{'command':<40} {'median s':>9} {'min s':>7}"
    if opts.baseline:
        head += f" {'baseline s':>10} {'speed-up':>9}"
    print(head)
    with tempfile.TemporaryDirectory(prefix="luxkit-cold-") as tmp_name:
        tmp = Path(tmp_name)
        for label, (args, target, group) in _commands(tmp).items():
            if groups is not None and group not in groups:
                continue
            times = _alternate(roots, args, opts.runs)
            _row(label, times, target)
            if label.startswith("luxkit") and not opts.no_imports:
                heavy, top = _imports(REPO, args)
                print(f"    heavy: {', '.join(heavy) or '-'}; slowest imports: "
                      + ", ".join(f"{m} {s:.2f} s" for s, m in top))
        if groups is None or "batch" in groups:
            many, one = _batch_folder(tmp, BATCH_SHEETS)
            report = ["-m", "cli.main", "report", "-q"]
            t_many = _alternate(roots, [*report, str(many), "-o", str(tmp / "out16")],
                                opts.batch_runs, warm=False)
            t_one = _alternate(roots, [*report, str(one), "-o", str(tmp / "out1")],
                               opts.batch_runs, warm=False)
            _row(f"batch of {BATCH_SHEETS} PDF sheets (total)", t_many, None)
            per = [[(a - b) / (BATCH_SHEETS - 1) for a, b in zip(m, o)]
                   for m, o in zip(t_many, t_one)]
            _row("  per sheet after the first", per, 1.0,
                 f"(T16 - T1) / {BATCH_SHEETS - 1}, T1 = batch of one sheet")
        if groups is None or "render" in groups:
            args = ["-m", "cli.main", "render", str(SCENE), "-q", "-o", str(tmp / "office.png")]
            _row(f"luxkit render {SCENE.name}", _alternate(roots, args, opts.render_runs), 10.0,
                 f"median of {opts.render_runs}")
    print(f"load average at end: {_load()}")


if __name__ == "__main__":
    main()
