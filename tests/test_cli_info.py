"""``luxkit info``: JSON fields, human output, errors as one line with exit code 1."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from cli.main import app
from conftest import corpus_params

runner = CliRunner()

IES = """IESNA:LM-63-2002
[TEST] T1
[MANUFAC] ACME
[LUMINAIRE] Test downlight
TILT=NONE
2 1000 1.5 3 1 1 2 -0.2 -0.2 0
0.9 1 25
0 45 90
0
100 50 0
"""


def test_info_json_fields(tmp_path):
    path = tmp_path / "d.ies"
    path.write_text(IES)
    res = runner.invoke(app, ["info", str(path), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["format"] == "ies" and data["version"] == "LM-63-2002"
    assert data["photometric_type"] == "C" and data["symmetry"] == "rotational"
    assert data["n_c"] == 1 and data["n_gamma"] == 3
    # multiplier 1.5 and ballast factor 0.9 apply to operating candela
    assert data["max_intensity_cd"] == pytest.approx(100 * 1.5 * 0.9)
    assert data["lamp_flux_lm"] == pytest.approx(2000)
    assert data["keywords"]["MANUFAC"] == "ACME"
    assert data["warnings"] == []
    assert data["luminous_opening"]["shape"] == "circular"


def test_info_human_output_names_the_essentials(tmp_path):
    path = tmp_path / "d.ies"
    path.write_text(IES)
    res = runner.invoke(app, ["info", str(path)])
    assert res.exit_code == 0, res.output
    for text in ("LM-63-2002", "ACME", "Test downlight", "rotational", "135 cd", "2000 lm"):
        assert text in res.stdout


def test_malformed_file_is_one_line_on_stderr_exit_1(tmp_path):
    path = tmp_path / "bad.ies"
    path.write_text(IES.replace("100 50 0", "100 fifty 0"))
    res = runner.invoke(app, ["info", str(path)])
    assert res.exit_code == 1
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1
    assert f"{path}:10:5: expected candela values (numbers), found 'fifty'" in lines[0]
    assert "Traceback" not in res.output


def test_missing_file_is_one_line(tmp_path):
    res = runner.invoke(app, ["info", str(tmp_path / "none.ies")])
    assert res.exit_code == 1
    assert "no such file" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_lenient_mode_lists_repairs(tmp_path):
    path = tmp_path / "neg.ies"
    path.write_text(IES.replace("100 50 0", "100 -50 0"))
    assert runner.invoke(app, ["info", str(path)]).exit_code == 1
    res = runner.invoke(app, ["info", str(path), "--lenient", "--json"])
    assert res.exit_code == 0
    warnings = json.loads(res.stdout)["warnings"]
    assert any("negative" in w for w in warnings)


@pytest.mark.parametrize("path", corpus_params())
def test_info_json_on_every_readable_corpus_file(path):
    res = runner.invoke(app, ["info", str(path), "--json"])
    assert res.exit_code == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["format"] in ("ies", "ldt")
    assert data["max_intensity_cd"] > 0
    assert isinstance(data["keywords"], dict) and isinstance(data["warnings"], list)
    assert np.isfinite(data["max_intensity_cd"])


@pytest.mark.parametrize("path", corpus_params(broken=True))
def test_info_on_broken_corpus_file_fails_cleanly(path):
    res = runner.invoke(app, ["info", str(path)])
    assert res.exit_code == 1
    assert len(res.stderr.strip().splitlines()) == 1
    assert res.stderr.startswith("luxkit: error: ")
    lenient = runner.invoke(app, ["info", str(path), "--lenient", "--json"])
    assert lenient.exit_code == 0, lenient.stderr
    assert json.loads(lenient.stdout)["warnings"]


def test_version_option():
    import luxkit

    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0 and res.stdout.strip() == f"luxkit {luxkit.__version__}"
