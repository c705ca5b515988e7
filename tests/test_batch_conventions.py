"""Batch convert as a new user expects it (issue 17.5), four formats (issue 14), and format
detection by content (issue 17.6)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luxkit
from luxkit.errors import InputError
from luxkit.formats import detect_format

from conftest import SAMPLES

runner = CliRunner()


def _cli(*args):
    from cli.main import app

    return runner.invoke(app, [str(a) for a in args])


def test_sample_folder_to_ldt_converts_all_eight(tmp_path):
    res = _cli("convert", SAMPLES, tmp_path / "out", "--to", "ldt")
    assert res.exit_code == 0, res.output
    names = sorted(p.name for p in (tmp_path / "out").iterdir())
    stems = sorted(p.stem for p in SAMPLES.glob("*.ies"))
    assert names == sorted([f"{s}.ldt" for s in stems] + [f"{s}.ies.ldt" for s in stems])
    for stem in stems:  # the converted IES file holds the IES file's data
        a = luxkit.read(SAMPLES / f"{stem}.ies")
        b = luxkit.read(tmp_path / "out" / f"{stem}.ies.ldt", strict=False)
        assert luxkit.luminous_flux(b) == pytest.approx(luxkit.luminous_flux(a), rel=2e-3)


def test_folders_are_walked_recursively_and_the_tree_is_kept(tmp_path):
    src = tmp_path / "lib"
    (src / "vendor_a").mkdir(parents=True)
    (src / "vendor_b" / "deep").mkdir(parents=True)
    shutil.copy(SAMPLES / "downlight.ies", src / "vendor_a" / "lamp.ies")
    shutil.copy(SAMPLES / "office.ies", src / "vendor_b" / "deep" / "lamp.ies")
    shutil.copy(SAMPLES / "office.ies", src / "vendor_b" / ".hidden.ies")
    res = _cli("convert", src, tmp_path / "out", "--to", "ldt")
    assert res.exit_code == 0, res.output
    found = sorted(str(p.relative_to(tmp_path / "out")) for p in (tmp_path / "out").rglob("*")
                   if p.is_file())
    assert found == ["vendor_a/lamp.ldt", "vendor_b/deep/lamp.ldt"]
    down = luxkit.read(tmp_path / "out" / "vendor_a" / "lamp.ldt")
    assert down.intensity(0.0, 0.0) == pytest.approx(
        luxkit.read(SAMPLES / "downlight.ies").intensity(0.0, 0.0))


def test_an_output_folder_inside_the_input_folder_is_not_walked_again(tmp_path):
    src = tmp_path / "lib"
    src.mkdir()
    shutil.copy(SAMPLES / "downlight.ies", src / "a.ies")
    for _ in range(2):
        res = _cli("convert", src, src / "converted", "--to", "ldt")
        assert res.exit_code == 0, res.output
    assert sorted(str(p.relative_to(src)) for p in src.rglob("*") if p.is_file()) == \
        ["a.ies", "converted/a.ldt"]


def test_several_inputs_as_a_shell_glob_gives_them(tmp_path):
    res = _cli("convert", SAMPLES / "downlight.ies", SAMPLES / "office.ldt", tmp_path,
               "--to", "ies")
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["downlight.ies", "office.ies"]


def test_quiet_batch_prints_nothing_on_success(tmp_path):
    res = _cli("convert", SAMPLES, tmp_path / "out", "--to", "ies", "-q")
    assert res.exit_code == 0 and res.output == ""
    loud = _cli("convert", SAMPLES, tmp_path / "out2", "--to", "ies")
    assert "converted" in loud.output


def test_ies_version_option_does_not_clash_with_luxkit_version(tmp_path):
    res = _cli("convert", SAMPLES / "downlight.ldt", tmp_path / "d.ies", "--ies-version", "2019")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "d.ies").read_text().startswith("IES:LM-63-2019")


@pytest.mark.parametrize("fmt,ext", [("tm33", ".xml"), ("gldf", ".gldf"), ("ies", ".ies"),
                                     ("ldt", ".ldt")])
def test_every_sample_converts_to_each_format_and_back(tmp_path, fmt, ext):
    for src in sorted(SAMPLES.glob("*.ldt")) + sorted(SAMPLES.glob("*.ies")):
        mid = tmp_path / f"{src.stem}_{src.suffix[1:]}{ext}"
        res = _cli("convert", src, mid)
        assert res.exit_code == 0, res.output
        back = tmp_path / f"{mid.stem}_back{src.suffix}"
        res = _cli("convert", mid, back)
        assert res.exit_code == 0, res.output
        a, b = luxkit.read(src), luxkit.read(back, strict=False)
        if a.photometric_type == b.photometric_type:
            assert luxkit.luminous_flux(b) == pytest.approx(luxkit.luminous_flux(a), rel=1e-6)


def test_gldf_to_a_folder_extracts_its_photometry(tmp_path):
    box = tmp_path / "lamp.gldf"
    assert _cli("convert", SAMPLES / "office.ldt", box).exit_code == 0
    res = _cli("convert", box, tmp_path / "out")
    assert res.exit_code == 0, res.output
    (extracted,) = list((tmp_path / "out").iterdir())
    assert np.array_equal(luxkit.read(extracted).values_stored,
                          luxkit.read(SAMPLES / "office.ldt").values_stored)


# -- format detection by content -----------------------------------------------------------

def test_ies_text_named_ldt_and_ldt_text_named_ies_read_by_content(tmp_path):
    (tmp_path / "really_ies.ldt").write_bytes((SAMPLES / "downlight.ies").read_bytes())
    (tmp_path / "really_ldt.ies").write_bytes((SAMPLES / "downlight.ldt").read_bytes())
    a = luxkit.read(tmp_path / "really_ies.ldt")
    b = luxkit.read(tmp_path / "really_ldt.ies")
    assert a.meta.format == "ies" and b.meta.format == "ldt"
    assert a.intensity(0.0, 30.0) == pytest.approx(b.intensity(0.0, 30.0), rel=1e-3)


@pytest.mark.parametrize("data,found", [
    (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "binary data"),
    (b"<?xml version='1.0'?><svg/>", "XML document"),
    (b'title = "office"\n[[mesh]]\nfile = "room.ply"\n', "text starting 'title = "),
    (b"", "an empty file")])
def test_not_a_photometric_file_says_so(tmp_path, data, found):
    path = tmp_path / "x.dat"
    path.write_bytes(data)
    with pytest.raises(InputError, match="not a photometric file") as err:
        luxkit.read(path)
    assert found in str(err.value)
    res = _cli("info", path)
    assert res.exit_code == 1 and "not a photometric file" in res.output
    assert "Traceback" not in res.output


def test_a_png_named_ies_is_not_a_photometric_file():
    with pytest.raises(InputError, match="not a photometric file.*binary data"):
        detect_format(b"\x89PNG\r\n\x1a\n\x00\x00", "lamp.ies")


def test_format_option_still_overrides(tmp_path):
    path = tmp_path / "x.txt"
    path.write_bytes((SAMPLES / "downlight.ldt").read_bytes())
    assert luxkit.read(path, format="ldt").meta.format == "ldt"
