"""Seconds of the project report (``luxkit illuminance SCENE --report``) beyond the calculation.

    python benchmarks/bench_project_report.py [--html]

1. the sample office (data/scenes/office.toml): the calculation, then the report as
   PDF (and HTML with ``--html``), each timed on its own;
2. a 40 m x 20 m x 3 m open-plan office written here (in a temporary folder): 120
   linear direct/indirect luminaires (the office sample, 12 x 10 at 3.33 m x 2 m),
   80 desks and 12 tall cabinets as boxes, reflectances ceiling 0.8, walls 0.5,
   floor 0.2, desks 0.4, cabinets 0.5; a work plane over the room (the 0.5 m border
   band left out, points inside the cabinets too), the floor, three observers, the
   EN 12464-1 office requirement (ref. 34.2).

Targets (issue 24): the office report under 5 s, the open-plan one under 30 s, on a
2-core machine. The first run also pays numba's compilation unless it is cached, and
the first report pays for importing matplotlib and pyvista (both counted here, as the
command line pays them).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import time
import warnings
from pathlib import Path

from luxkit.report import ProjectReport, project_report
from luxkit.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "data" / "scenes"
L, W, H = 40.0, 20.0, 3.0


def open_plan(folder: Path) -> Path:
    """Write the open-plan office's scene file into ``folder`` (rooms and boxes from
    dimensions; the luminaire file copied beside it)."""
    (folder / "luminaires").mkdir(exist_ok=True)
    shutil.copy(SCENES / "luminaires" / "office.ies", folder / "luminaires" / "office.ies")
    text = f"""title = "open-plan office, 40 m x 20 m"
maintenance_factor = 0.8
requirement = {{ task = "34.2" }}

[[room]]
name = "office"
size = [{L}, {W}, {H}]
reflectance = {{ ceiling = 0.8, walls = 0.5, floor = 0.2 }}

[[box]]
name = "desks"            # 10 x 8 desks, tops at 0.75 m
position = [2.2, 2.6, 0.0]
size = [1.6, 0.8, 0.75]
reflectance = 0.4
array = {{ count = [10, 8], spacing = [3.78, 2.0] }}

[[box]]
name = "cabinets"         # 12 tall cabinets along the long walls
position = [3.0, 0.2, 0.0]
size = [2.0, 0.5, 1.8]
reflectance = 0.5
array = {{ count = [6, 2], spacing = [6.4, 19.1] }}

[[luminaire]]
name = "linear"
file = "luminaires/office.ies"
position = [{L / 24:.4f}, 1.0, 2.7]
direction = [0.0, 0.0, -1.0]
array = {{ count = [12, 10], spacing = [{L / 12:.4f}, 2.0] }}

[[surface]]
name = "work plane"
over = "office"
height = 0.8

[[surface]]
name = "floor"
room = "office"
part = "floor"

[[observer]]
name = "desk row 1"
position = [5.0, 3.0]
view = [1, 0, 0]

[[observer]]
name = "centre"
position = [20.0, 10.0]
view = [0, 1, 0]

[[observer]]
name = "far end"
position = [35.0, 17.0]
view = [-1, 0, 0]
"""
    path = folder / "open_plan.toml"
    path.write_text(text)
    return path


def _timed(label: str, f):
    t0 = time.perf_counter()
    out = f()
    print(f"{label:44s} {time.perf_counter() - t0:7.2f} s")
    return out


def bench(scene_file: Path, out: Path, formats) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sc = load_scene(scene_file)
        result = _timed(f"{scene_file.name}: calculation", sc.compute)
        for fmt in formats:
            target = out / f"{scene_file.stem}.{fmt}"
            _timed(f"{scene_file.name}: report ({fmt.upper()})",
                   lambda: project_report(ProjectReport.build(sc, result), target))
            print(f"{'':44s} {target.stat().st_size / 1024:7.0f} kB")


def main(argv) -> None:
    formats = ("pdf", "html") if "--html" in argv else ("pdf",)
    out = Path(tempfile.mkdtemp())
    bench(SCENES / "office.toml", out, formats)
    bench(open_plan(out), out, formats)


if __name__ == "__main__":
    main(sys.argv[1:])
