"""``luxkit info``: the catalogue UGR pair (4H x 8H, 70/50/20, SHR 0.25)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import luxkit
from cli.main import app
from luxkit.glare import ugr_table

runner = CliRunner()
SAMPLE = Path(__file__).parent / "data" / "ugr" / "sample_01.ldt"

POINT_IES = """IESNA:LM-63-2002
TILT=NONE
1 1000 1 3 1 1 2 0 0 0
1 1 25
0 45 90
0
100 50 0
"""


def test_info_json_has_the_table_pair():
    res = runner.invoke(app, ["info", str(SAMPLE), "--json"])
    assert res.exit_code == 0, res.output
    pair = json.loads(res.stdout)["ugr_4h8h_70_50_20"]
    table = ugr_table(luxkit.read(SAMPLE))
    assert set(pair) == {"crosswise", "endwise"}
    for view in pair:
        assert pair[view] == pytest.approx(table.value(4, 8, view=view), abs=0.006)
    assert pair["crosswise"] != pair["endwise"]   # this file is linear: the views differ


def test_info_json_pair_is_null_without_luminous_area(tmp_path):
    path = tmp_path / "point.ies"
    path.write_text(POINT_IES)
    res = runner.invoke(app, ["info", str(path), "--json"])
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["ugr_4h8h_70_50_20"] is None


def test_info_human_shows_the_pair():
    res = runner.invoke(app, ["info", str(SAMPLE)])
    assert res.exit_code == 0, res.output
    line = next(x for x in res.stdout.splitlines() if x.startswith("UGR 4H x 8H"))
    table = ugr_table(luxkit.read(SAMPLE))
    assert f"crosswise {table.value(4, 8, view='crosswise'):.4g}" in line
