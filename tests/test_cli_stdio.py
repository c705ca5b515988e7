"""CLI conventions of issue 17.8: ``-`` for stdin/stdout, ``validate``, ``info`` over several files."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

import luxkit
from cli.main import app
from conftest import SAMPLES

runner = CliRunner()
DOWNLIGHT = SAMPLES / "downlight.ies"


def run(*args, input=None):
    return runner.invoke(app, [str(a) for a in args], input=input)


def test_info_reads_standard_input():
    res = run("info", "-", "--json", input=DOWNLIGHT.read_bytes())
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["file"] == "<stdin>" and data["format"] == "ies"
    assert data["max_intensity_cd"] == pytest.approx(json.loads(
        run("info", DOWNLIGHT, "--json").stdout)["max_intensity_cd"])


def test_stdin_has_the_file_size_cap(monkeypatch):
    monkeypatch.setenv("LUXKIT_MAX_INPUT_MB", "0.001")  # 1048 bytes
    res = run("info", "-", input=(SAMPLES / "streetlight.ies").read_bytes())  # 10.6 kB
    assert res.exit_code == 1 and "<stdin>: expected a photometric file of at most" in res.output


def test_convert_writes_standard_output():
    res = run("convert", DOWNLIGHT, "-", "--to", "ldt")
    assert res.exit_code == 0, res.output
    dist = luxkit.formats.read_data(res.stdout_bytes)
    assert dist.meta.format == "ldt"
    assert dist.max_intensity_cd == pytest.approx(luxkit.read(DOWNLIGHT).max_intensity_cd,
                                                  rel=1e-3)


def test_convert_reads_standard_input(tmp_path):
    out = tmp_path / "x.ldt"
    res = run("convert", "-", out, input=DOWNLIGHT.read_bytes())
    assert res.exit_code == 0, res.output
    assert luxkit.read(out).meta.format == "ldt"


def test_convert_to_standard_output_needs_to():
    res = run("convert", DOWNLIGHT, "-")
    assert res.exit_code == 2 and "--to" in res.output


def test_info_over_several_files_shows_the_good_ones_and_fails(tmp_path):
    bad = tmp_path / "bad.ies"
    bad.write_text("junk\n")
    res = run("info", DOWNLIGHT, bad, SAMPLES / "office.ldt")
    assert res.exit_code == 1
    assert res.stdout.count("max intensity") == 2
    assert "bad.ies" in res.stderr and "luxkit: error:" in res.stderr
    res = run("info", DOWNLIGHT, SAMPLES / "office.ldt", "--json")
    assert res.exit_code == 0
    data = json.loads(res.stdout)
    assert [d["format"] for d in data] == ["ies", "ldt"]


def test_info_quiet_prints_nothing():
    res = run("info", DOWNLIGHT, "-q")
    assert res.exit_code == 0 and res.stdout == ""


def test_validate_reports_problem_files_and_exit_status(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "good.ies").write_bytes(DOWNLIGHT.read_bytes())
    (tmp_path / "bad.ldt").write_text("not eulumdat\n")
    res = run("validate", tmp_path)
    assert res.exit_code == 1
    lines = res.stdout.strip().splitlines()
    assert len(lines) == 1 and "bad.ldt" in lines[0]
    assert "2 file(s) checked: 1 ok, 1 failed" in res.stderr
    res = run("validate", tmp_path / "sub", "-q")
    assert res.exit_code == 0 and res.stdout == "" and res.stderr == ""
    res = run("validate", tmp_path, "--json")
    assert sorted((r["file"].endswith("good.ies"), r["ok"]) for r in json.loads(res.stdout)) \
        == [(False, False), (True, True)]


@pytest.mark.parametrize("command", ["illuminance", "render"])
def test_one_spelling_of_the_shadows_flags(command):
    res = run(command, "-h")
    assert "--no-shadows" in res.output and "--shadows" in res.output.replace("--no-shadows", "")


def test_info_lamps_row_reads_as_words():
    """Issue 17.10: no raw EULUMDAT count -1, "absolute" once, a set's flux said to be a total."""
    res = run("info", SAMPLES / "floodlight.ldt")
    row = next(line for line in res.stdout.splitlines() if line.startswith("lamps"))
    assert "-1 x" not in row and row.count("absolute") <= 1, row
    from cli.info import lamp_text
    assert "in total" in lamp_text({"count": 2, "type": "LED", "flux_lm": 379.6, "watts": None})


def test_distribution_repr_is_one_line():
    d = luxkit.read(SAMPLES / "streetlight.ies")
    text = repr(d)
    assert "\n" not in text and len(text) < 200
    assert "type C" in text and "37 x 37" in text and "streetlight.ies" in text


QUICK = ["illuminance", "--luminaire", DOWNLIGHT, "--position", "0,0,3", "--points"]


def test_quick_illuminance_prints_coordinates_and_unit(tmp_path):
    pts = tmp_path / "p.csv"
    pts.write_text("0,0,0,0,0,1\n1,2,0,0,0,1\n")
    res = run(*QUICK, pts)
    assert res.exit_code == 0, res.output
    lines = res.stdout.strip().splitlines()
    assert lines[0] == "x_m,y_m,z_m,lux"
    assert [line.split(",")[:3] for line in lines[1:]] == [["0", "0", "0"], ["1", "2", "0"]]
    res = run(*QUICK, pts, "--imperial")
    assert res.stdout.splitlines()[0] == "x_m,y_m,z_m,fc"


@pytest.mark.parametrize("text", ["0 0 0 0 0 1\n", "x y z nx ny nz\n0 0 0 0 0 1\n",
                                  "0\t0\t0\t0\t0\t1\n"])
def test_space_separated_points_file_asks_for_commas(tmp_path, text):
    pts = tmp_path / "p.csv"
    pts.write_text(text)
    res = run(*QUICK, pts)
    assert res.exit_code == 1 and "expected commas" in res.output, res.output


def test_scene_title_heads_the_report():
    from conftest import REPO
    scene = REPO / "data" / "scenes" / "office.toml"
    assert 'title = "sample office"' in scene.read_text()
    res = run("illuminance", scene)
    assert res.exit_code == 0
    assert res.stdout.lstrip().splitlines()[0].startswith("sample office")
    assert json.loads(run("illuminance", scene, "--json").stdout)["title"] == "sample office"
