"""-q/--quiet and --json on every command that prints, warnings as one line, one progress
display (issue 17.8, 17.9)."""

from __future__ import annotations

import json
import re
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from cli import _app
from cli.main import app
from conftest import SAMPLES
from luxkit.errors import LuxkitWarning

runner = CliRunner()
SCENES = Path(__file__).resolve().parent.parent / "data" / "scenes"
OFFICE_LDT = SAMPLES / "office.ldt"
DOWNLIGHT = SAMPLES / "downlight.ies"


def run(*args, **kw):
    return runner.invoke(app, [str(a) for a in args], **kw)


def _commands() -> dict:
    return typer.main.get_command(app).commands


def _back_lit_scene(folder: Path) -> Path:
    """A 2 x 2 m floor whose faces point down, under a downlight: lit only from behind."""
    import trimesh

    folder.mkdir(exist_ok=True)
    trimesh.Trimesh([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0]], [[0, 2, 1], [0, 3, 2]],
                    process=False).export(folder / "floor.ply")
    shutil.copy(DOWNLIGHT, folder / "d.ies")
    scene = folder / "s.toml"
    scene.write_text('[[mesh]]\nname = "floor"\nfile = "floor.ply"\n\n'
                     '[[luminaire]]\nfile = "d.ies"\nposition = [1.0, 1.0, 2.0]\n'
                     'direction = [0.0, 0.0, -1.0]\n')
    return scene


def _points_csv(folder: Path) -> Path:
    p = folder / "points.csv"
    p.write_text("0,0,0,0,0,1\n1,0,0,0,0,1\n")
    return p


# command -> (arguments given tmp_path, keys the JSON must have, files it must list)
CASES = {
    "info": (lambda t: [DOWNLIGHT], {"format", "total_flux_lm", "warnings"}, 0),
    "validate": (lambda t: [SAMPLES], None, 0),          # a JSON array of results
    "texture": (lambda t: [DOWNLIGHT, t / "d.png"],
                {"outputs", "scale_to_cd", "flux_lm", "axes", "warnings"}, 2),
    "view": (lambda t: [DOWNLIGHT, "-o", t / "d.html"], {"files", "outputs", "warnings"}, 1),
    "units": (lambda t: ["-5", "lx", "fc"], {"value", "unit", "input", "warnings"}, 0),
    "ugr": (lambda t: [OFFICE_LDT], {"table", "warnings"}, 0),
    "cu": (lambda t: [OFFICE_LDT], {"cu", "direct_ratios", "warnings"}, 0),
    "illuminance": (lambda t: ["--luminaire", DOWNLIGHT, "--position", "0,0,3",
                               "--points", _points_csv(t), "--csv", t / "lux.csv"],
                    {"unit", "lux", "outputs", "warnings"}, 1),
    "plot": (lambda t: [OFFICE_LDT, "--size", "300x300", "-o", t / "polar.svg"],
             {"outputs", "warnings"}, 1),
    "render": (lambda t: [SCENES / "office.toml", "--direct-only", "--size", "160x120",
                          "--max-edge", "1", "-o", t / "r.png"], {"outputs", "warnings"}, 1),
    "report": (lambda t: [OFFICE_LDT, "-o", t / "sheet.html"],
               {"outputs", "failed", "warnings"}, 1),
    "convert": (lambda t: [DOWNLIGHT, t / "d.ldt"],
                {"target", "warnings", "outputs", "flux_change"}, 1),
    "catalog": (lambda t: [SAMPLES, "-o", t / "cat.csv"],
                {"outputs", "rows", "errors", "files_read", "warnings"}, 1),
    "road": (lambda t: [SCENES.parent / "roads" / "street.toml", "--csv", t / "grid.csv"],
             {"figures", "lanes", "compliance", "rp8", "outputs", "warnings"}, 1),
    "emergency": (lambda t: [SCENES / "emergency.toml", "--rules", "en1838-2013"],
                  {"targets", "assessments", "outputs", "warnings"}, 0),
    "emergency-spacing": (lambda t: [DOWNLIGHT, "--factor", "0.05", "--heights", "3",
                                     "--cases", "route"], {"rows", "rules", "warnings"}, 0),
    "lint": (lambda t: [DOWNLIGHT], None, 0),            # a JSON array of results
    "edit": (lambda t: [DOWNLIGHT, t / "d2.ies", "--scale", "2", "--rotate", "90"],
             {"target", "operations", "flux_change", "outputs", "warnings"}, 1),
}


def test_every_printing_command_has_the_shared_quiet_and_json_options():
    """A new command cannot forget them: every command prints, so every one has both,
    with the one definition of cli._app (same flags, same help)."""
    quiet_help = _app.Quiet.__metadata__[0].help
    json_help = _app.Json.__metadata__[0].help
    missing = []
    for name, cmd in _commands().items():
        opts = {tuple(sorted(p.opts)): p for p in cmd.params}
        q, j = opts.get(("--quiet", "-q")), opts.get(("--json",))
        if q is None or j is None or q.help != quiet_help or j.help != json_help:
            missing.append(name)
    assert missing == []


def test_the_cases_cover_every_command():
    assert set(CASES) == set(_commands())


@pytest.mark.parametrize("name", sorted(CASES))
def test_quiet_prints_nothing_and_json_parses(name, tmp_path):
    make_args, keys, n_outputs = CASES[name]
    quiet = run(name, *make_args(tmp_path), "-q")
    assert quiet.exit_code == 0, quiet.output
    assert quiet.stdout == "" and quiet.stderr == "", quiet.output
    (tmp_path / "j").mkdir()
    loud = run(name, *make_args(tmp_path / "j"), "--json")
    assert loud.exit_code == 0, loud.output
    assert loud.stderr == "", loud.stderr          # warnings go into the JSON
    doc = json.loads(loud.stdout)
    if keys is None:
        assert isinstance(doc, list) and all(r["ok"] for r in doc)
        return
    assert keys <= set(doc), sorted(doc)
    assert isinstance(doc["warnings"], list)
    if n_outputs:
        assert len(doc["outputs"]) == n_outputs
        for out in doc["outputs"]:
            assert Path(out["path"]).stat().st_size == out["bytes"] > 0
            assert Path(out["path"]).parent == tmp_path / "j"


@pytest.mark.parametrize("args", [["units", "500", "lx", "fc"], ["ugr", OFFICE_LDT],
                                  ["info", DOWNLIGHT, SAMPLES / "office.ldt"]])
def test_json_and_quiet_together_give_the_json_alone(args):
    both, alone = run(*args, "--json", "-q"), run(*args, "--json")
    assert both.exit_code == 0 and both.stderr == ""
    assert json.loads(both.stdout) == json.loads(alone.stdout)


def test_units_json_has_the_value_unit_and_the_input():
    doc = json.loads(run("units", "-5", "lx", "fc", "--json").stdout)
    assert doc["unit"] == "fc" and doc["value"] == pytest.approx(-5 / 10.763910416709722)
    assert doc["input"] == {"value": -5.0, "unit": "lx"}
    listing = json.loads(run("units", "--list", "--json").stdout)
    lux = {u["symbol"]: u for u in listing["kinds"]["illuminance"]["units"]}
    assert listing["kinds"]["illuminance"]["si"] == "lx"
    assert lux["fc"]["factor"] == pytest.approx(10.763910416709722)


def test_batch_json_lists_every_output_and_quiet_keeps_the_errors(tmp_path):
    src = tmp_path / "in"
    src.mkdir()
    shutil.copy(DOWNLIGHT, src / "a.ies")
    shutil.copy(OFFICE_LDT, src / "b.ldt")
    (src / "bad.ies").write_text("junk\n")
    res = run("convert", src, tmp_path / "out", "--to", "ies", "--json")
    assert res.exit_code == 1 and res.stderr == ""
    doc = json.loads(res.stdout)
    assert sorted(Path(o["path"]).name for o in doc["outputs"]) == ["a.ies", "b.ies"]
    assert [Path(f["source"]).name for f in doc["failed"]] == ["bad.ies"]
    res = run("convert", src, tmp_path / "out2", "--to", "ies", "-q")
    assert res.exit_code == 1 and res.stdout == ""
    assert res.stderr.count("luxkit: error:") == 1 and "bad.ies" in res.stderr


def test_convert_warnings_are_lines_on_stderr_or_in_the_json(tmp_path):
    loud = run("convert", OFFICE_LDT, tmp_path / "o.ies")
    lines = loud.stderr.strip().splitlines()
    assert lines and all(ln.startswith("luxkit: warning: o.ies: ") for ln in lines)
    doc = json.loads(run("convert", OFFICE_LDT, tmp_path / "p.ies", "--json").stdout)
    assert doc["warnings"] and any("LORL" in w for w in doc["warnings"])
    quiet = run("convert", OFFICE_LDT, tmp_path / "q.ies", "-q")
    assert quiet.stdout == quiet.stderr == ""


# -- warnings ---------------------------------------------------------------------------

def test_render_of_a_back_lit_mesh_warns_in_one_luxkit_line(tmp_path):
    """The viz LuxkitWarning came out as Python's 'plot.py:177: LuxkitWarning: ...' plus the
    source line; now it is one 'luxkit: warning:' line (and an entry of --json)."""
    pytest.importorskip("pyvista")
    scene = _back_lit_scene(tmp_path / "scene")
    res = run("render", scene, "--size", "160x120", "-o", tmp_path / "r.png")
    assert res.exit_code == 0, res.output
    assert res.stdout.strip() == str(tmp_path / "r.png")
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("luxkit: warning: mesh 'floor' is drawn "
                                                   "black"), res.stderr
    assert "UserWarning" not in res.stderr and "LuxkitWarning" not in res.stderr
    assert not re.search(r"\.py:\d", res.stderr)
    res = run("render", scene, "--size", "160x120", "-o", tmp_path / "j.png", "--json")
    assert res.stderr == ""
    [note] = json.loads(res.stdout)["warnings"]
    assert note.startswith("mesh 'floor' is drawn black")


def test_illuminance_warnings_are_luxkit_lines_on_stderr(tmp_path):
    scene = _back_lit_scene(tmp_path / "scene")
    with open(scene, "a") as fh:
        fh.write('\n[[surface]]\nname = "floor"\nmesh = "floor"\n')
    res = run("illuminance", scene)
    assert res.exit_code == 0, res.output
    assert "warning" not in res.stdout
    assert res.stderr.startswith("luxkit: warning: surface 'floor'"), res.stderr
    assert all(ln.startswith("luxkit: warning: ") for ln in res.stderr.strip().splitlines())
    doc = json.loads(run("illuminance", scene, "--json").stdout)
    assert len(doc["warnings"]) == 1 and doc["warnings"][0].startswith("surface 'floor'")


def test_plot_lenient_lists_each_repair_as_a_warning(tmp_path):
    src = tmp_path / "extra.ies"
    src.write_text("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n"
                   "100 50 10 5\n")
    res = run("plot", src, "--lenient", "--size", "300x300", "-o", tmp_path / "p.svg")
    assert res.exit_code == 0, res.output
    assert res.stderr.startswith("luxkit: warning: extra.ies: expected the end of the file")
    doc = json.loads(run("plot", src, "--lenient", "--size", "300x300", "-o",
                         tmp_path / "q.svg", "--json").stdout)
    assert len(doc["warnings"]) == 1 and "candela values" in doc["warnings"][0]


def test_any_python_warning_in_a_command_becomes_one_line(capsys):
    # one line each; only luxkit's own warnings are "luxkit: warning:" lines, any other
    # names its category and origin (issue 23 item 19)
    with _app._warnings_reported():
        warnings.warn("first line\n  second line", UserWarning)
        warnings.warn("size mismatch", RuntimeWarning)
        warnings.warn("a finding", LuxkitWarning)
        np.float64(1.0) / np.float64(0.0)    # numpy's RuntimeWarning, shown once
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 4
    assert err[0].startswith("luxkit: UserWarning from test_cli_quiet_json.py:")
    assert err[0].endswith(": first line second line")
    assert err[1].startswith("luxkit: RuntimeWarning from ") and err[1].endswith("size mismatch")
    assert err[2] == "luxkit: warning: a finding"
    assert err[3].startswith("luxkit: RuntimeWarning from ") and "divide by zero" in err[3]


# -- progress ---------------------------------------------------------------------------

def test_progress_has_one_implementation():
    """Only cli/_progress.py builds rich progress bars."""
    cli = Path(_app.__file__).parent
    users = [p.name for p in cli.glob("*.py") if "rich.progress" in p.read_text()]
    assert users == ["_progress.py"]


@pytest.mark.parametrize("flags,drawn", [([], True), (["-q"], False), (["--json"], False),
                                         (["-q", "--json"], False)])
def test_progress_is_drawn_on_a_terminal_only_without_quiet_or_json(tmp_path, monkeypatch,
                                                                     flags, drawn):
    from cli import _progress, convert

    seen = []

    class Recording(_progress.Progress):
        def __init__(self, **kw):
            super().__init__(**kw)
            seen.append(self.enabled)

    monkeypatch.setattr(_app, "stderr_is_tty", lambda: True)
    monkeypatch.setattr(convert, "Progress", Recording)
    res = run("convert", SAMPLES / "downlight.ies", SAMPLES / "office.ldt", tmp_path, "--to",
              "ldt", *flags)
    assert res.exit_code == 0, res.output
    assert seen == [drawn]


def test_progress_is_not_drawn_off_a_terminal():
    from cli._progress import Progress

    assert Progress().enabled is False                 # pytest's stderr is no terminal


def test_counter_counts_items_and_shows_their_names():
    from cli._progress import Progress

    with Progress(enabled=True, delay_s=0.0) as bar:
        files = bar.counter("converting", total=3)
        files.step("a/b/x.ies")
        files.step(Path("c/y.ldt"))
        task = bar.bar.tasks[0]
        assert (task.completed, task.total, task.fields["item"]) == (2, 3, "y.ldt")
        rows = bar.counter("cataloguing")
        rows.start(10)
        rows.step(n=4)
        assert bar.bar.tasks[1].completed == 4 and bar.bar.tasks[1].total == 10
    assert bar.stages == ["converting", "cataloguing"] and files.done == 2
