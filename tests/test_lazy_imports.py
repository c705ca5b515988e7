"""Lazy loading: the ``luxkit`` command imports only the module of the command it runs, and
``import luxkit`` loads the scene, report and catalogue code only when they are used, with
the public API unchanged. Timing is in benchmarks/bench_cold_start.py."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import types
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SAMPLE = REPO / "data" / "ies_samples" / "downlight.ies"


def _run(code: str, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": f"{REPO}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    return subprocess.run([sys.executable, "-c", code, *args], env=env, capture_output=True,
                          text=True, timeout=120, cwd=REPO)


_MAIN = """
import json, sys
sys.argv = ["luxkit", *sys.argv[1:]]
from cli.main import main
try:
    main()
except SystemExit:
    pass
print(json.dumps(sorted(m for m in sys.modules if m.startswith(("cli", "luxkit")))),
      file=sys.stderr)
"""


def _modules_after(*args: str) -> set[str]:
    res = _run(_MAIN, *args)
    return set(json.loads(res.stderr.strip().splitlines()[-1])), res.stdout


@pytest.mark.parametrize("args", [("info", str(SAMPLE)), ("units", "500", "lx", "fc")],
                         ids=lambda a: a[0])
def test_a_command_loads_only_its_own_module(args):
    loaded, out = _modules_after(*args)
    assert out.strip()  # the command ran and printed its result
    assert f"cli.{args[0]}" in loaded
    others = {"cli.plot", "cli.illuminance", "cli.report", "cli.catalog", "cli.convert",
              "luxkit.scene", "luxkit.report", "luxkit.catalog", "luxkit.radiosity",
              "luxkit.surfaces"}
    assert not loaded & others, sorted(loaded & others)


def test_help_lists_every_command():
    loaded, out = _modules_after("--help")
    from cli.main import COMMAND_MODULES
    for name in COMMAND_MODULES:
        assert name in out
    assert set(COMMAND_MODULES.values()) <= loaded


def test_the_command_map_names_each_command_and_its_module():
    from cli._app import app as bare_app
    from cli.main import COMMAND_MODULES, app

    assert app is bare_app
    registered = {c.name: c.callback.__module__ for c in app.registered_commands}
    assert registered == COMMAND_MODULES


_API = """
import json, sys, types
import luxkit.report, luxkit.catalog, luxkit.convert, luxkit.illuminance
import luxkit
kinds = {n: type(getattr(luxkit, n)).__name__ for n in [*luxkit.__all__, "classification"]}
print(json.dumps({"kinds": kinds, "dir": sorted(set(luxkit.__all__) - set(dir(luxkit)))}))
"""


def test_the_public_api_is_unchanged_by_lazy_loading():
    res = _run(_API)
    assert res.returncode == 0, res.stderr
    found = json.loads(res.stdout)
    kinds = found["kinds"]
    # a submodule named like its function leaves the function on the package
    for name in ("report", "catalog", "convert", "illuminance", "read", "load_scene"):
        assert kinds[name] == "function", (name, kinds[name])
    for name in ("units", "radiosity", "classification"):
        assert kinds[name] == "module", (name, kinds[name])
    assert kinds["Scene"] == "type" and kinds["Spectrum"] == "type"
    assert found["dir"] == []


def test_import_luxkit_leaves_scene_and_report_unloaded():
    res = _run("import sys, luxkit; print(sorted(m for m in sys.modules "
               "if m.startswith('luxkit.')))")
    loaded = set(eval(res.stdout))  # a list literal printed by the child
    assert "luxkit.formats" in loaded and "luxkit.photometry" in loaded
    assert not loaded & {"luxkit.scene", "luxkit.report", "luxkit.catalog", "luxkit.units"}


def test_an_unknown_attribute_is_an_attribute_error():
    import luxkit

    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        luxkit.nonesuch  # noqa: B018
    assert isinstance(luxkit.units, types.ModuleType)


_PICTURE = """
import json, sys
import {module}
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] in
                        ("pyvista", "vtk", "vtkmodules", "numba", "luxkit"))))
"""


@pytest.mark.parametrize("module", ["luxkit.viz.curves", "luxkit.viz", "luxkit.report"])
def test_a_2d_picture_loads_no_3d_or_scene_code(module):
    """A polar curve (and a datasheet) needs matplotlib only: no pyvista/VTK, no scene
    package (issue 29: ``viz`` loads each picture kind's module on first use)."""
    res = _run(_PICTURE.format(module=module))
    assert res.returncode == 0, res.stderr
    loaded = set(json.loads(res.stdout))
    assert not {m for m in loaded if m.split(".")[0] in ("pyvista", "vtk", "vtkmodules")}
    assert not loaded & {"luxkit.scene", "luxkit.viz.render", "luxkit.viz.solid"}, \
        sorted(loaded & {"luxkit.scene", "luxkit.viz.render", "luxkit.viz.solid"})


def test_the_viz_api_is_unchanged_by_lazy_loading():
    import luxkit.viz as viz

    for name in viz.__all__:
        assert getattr(viz, name) is not None, name
    assert set(viz.__all__) <= set(dir(viz))
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        viz.nonesuch  # noqa: B018


_SHEET = """
import json, sys
import numpy as np
import luxkit
from luxkit import viz
from luxkit.report import cone_rows
d = luxkit.read(sys.argv[1])
grid = viz.isolux_grid(d, height_m=3.0, n=21)
row = cone_rows(d, [2.0])[0]
print(json.dumps({"numba": sorted(m for m in sys.modules if m.split(".")[0] == "numba"),
                  "centre_lx": float(grid.lux[10, 10]), "axis_lx": row.illuminance_lx,
                  "nadir_cd": float(d.intensity(0.0, 0.0))}))
"""


def test_isolux_and_cone_rows_need_no_compiled_kernel():
    """The isolux grid and the cone table of a datasheet follow E = I cos^3(gamma) / h^2
    without loading numba (its import and kernel load took 0.6-0.9 s of a cold sheet)."""
    res = _run(_SHEET, str(SAMPLE))
    assert res.returncode == 0, res.stderr
    found = json.loads(res.stdout)
    assert found["numba"] == []
    # straight below the luminaire: E = I(0) / h^2 (closed form of the point-source law)
    assert found["centre_lx"] == pytest.approx(found["nadir_cd"] / 3.0 ** 2, rel=1e-12)
    assert found["axis_lx"] == pytest.approx(found["nadir_cd"] / 2.0 ** 2, rel=1e-12)
