"""Hostile inputs and a new user's first day with the CLI (issue 23, items 7, 10, 11, 14-18)."""

from __future__ import annotations

import glob
import json
import os
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

import luxkit

from conftest import SAMPLES
from test_linear import deadline as _deadline

runner = CliRunner()


def _cli(*args, **kwargs):
    from cli.main import app

    return runner.invoke(app, [str(a) for a in args], **kwargs)


# -- 7: a glob through self-links ends ------------------------------------------------------

def _self_linked(tmp_path: Path) -> Path:
    d = tmp_path / "d"
    (d / "sub").mkdir(parents=True)
    shutil.copy(SAMPLES / "downlight.ies", d / "a.ies")
    shutil.copy(SAMPLES / "office.ies", d / "sub" / "b.ies")
    os.symlink(".", d / "l1")
    os.symlink(".", d / "l2")
    return d


def test_a_glob_through_two_self_links_ends_in_convert_and_catalog(tmp_path, monkeypatch):
    _self_linked(tmp_path)
    monkeypatch.chdir(tmp_path)
    with _deadline(20):
        res = _cli("convert", "d/**/*.ies", "out", "--to", "ldt")
    assert res.exit_code == 0, res.output
    assert sorted(str(p.relative_to(tmp_path / "out")) for p in (tmp_path / "out").rglob("*.ldt")) \
        == ["a.ldt", "sub/b.ldt"]
    pytest.importorskip("pandas")
    with _deadline(20):
        res = _cli("catalog", "d/**/*.ies", "-o", "c.csv", "-q")
    assert res.exit_code == 0, res.output
    from luxkit.catalog import read_catalog

    assert sorted(read_catalog(tmp_path / "c.csv")["path"]) == ["a.ies", "sub/b.ies"]


@pytest.mark.parametrize("pattern", ["t/**/*.ies", "t/*/*.ies", "t/**", "t/*", "t/.*",
                                     "t/**/.*", "t/[ab]*/*.i?s", "t/a/**/*", "t/**/x/*.ies",
                                     "t/*.nothing"])
def test_glob_paths_match_what_glob_matches_without_loops(tmp_path, monkeypatch, pattern):
    """The loop-safe glob agrees with :func:`glob.glob` (recursive) on a tree without links:
    hidden names, ``**`` at the end, character classes."""
    for name in ("a/x/1.ies", "a/x/.h.ies", "a/2.ies", "b/.hid/3.ies", "b/4.ldt", ".c/5.ies",
                 "6.ies", ".7.ies", "a/x/y/x/8.ies"):
        f = tmp_path / "t" / name
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text("")
    monkeypatch.chdir(tmp_path)
    from luxkit.convert import glob_paths

    assert sorted(map(str, glob_paths(pattern))) == \
        sorted(p.rstrip("/") for p in glob.glob(pattern, recursive=True) if p != "t/")


# -- 10: a file name that is not UTF-8 keeps its row ----------------------------------------

@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_non_utf8_file_name_keeps_its_row_escaped_and_updates(tmp_path, suffix):
    pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    from luxkit.catalog import read_catalog

    src = tmp_path / "d"
    src.mkdir()
    shutil.copy(SAMPLES / "downlight.ies", src / "good.ies")
    shutil.copy(SAMPLES / "downlight.ies", os.fsencode(src) + b"/bad\xff\xfe.ies")
    out = tmp_path / f"c{suffix}"
    res = _cli("catalog", src, "-o", out, "--json")
    assert res.exit_code == 0, res.output
    df = read_catalog(out)
    assert sorted(df["path"]) == ["bad\\xff\\xfe.ies", "good.ies"]  # the bytes, as \xNN
    assert df["error"].isna().all()
    assert df["max_intensity_cd"].iloc[0] == df["max_intensity_cd"].iloc[1]  # same content
    res = _cli("catalog", src, "-o", out, "--update", "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["files_read"] == 0  # the escaped row matched again


# -- 11: --update on a damaged table --------------------------------------------------------

def _damaged_tables(tmp_path: Path) -> dict[str, bytes]:
    """A table written by luxkit, truncated; a CSV cut inside a quote; a bad number; a
    table of something else."""
    pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    good = tmp_path / "good.parquet"
    assert _cli("catalog", SAMPLES, "-o", good, "-q").exit_code == 0
    return {"truncated.parquet": good.read_bytes()[:300],
            "text.parquet": b"path,sha256\na.ies,00\n",
            "quote.csv": b'path,sha256\n"a.ies,00\n',
            "number.csv": b"path,sha256,size_bytes\na.ies,00,many\n",
            "other.csv": b"name,price\nlamp,3\n"}


def test_update_on_a_damaged_table_is_one_error_line_and_the_table_is_kept(tmp_path):
    for name, data in _damaged_tables(tmp_path).items():
        out = tmp_path / name
        out.write_bytes(data)
        res = _cli("catalog", SAMPLES, "-o", out, "--update")
        assert res.exit_code == 1, (name, res.output)
        (line,) = res.output.strip().splitlines()
        assert line.startswith(f"luxkit: error: {out}: not a catalogue table"), line
        assert "without --update" in line
        assert out.read_bytes() == data  # nothing written over it


# -- 14: control characters from a file never reach the terminal raw -----------------------

#: What a hostile [MANUFAC] carries: an OSC window title, clear screen, an 8-bit CSI, rich
#: markup that does not close, a bidirectional override.
HOSTILE_NAME = "Acme \x1b]0;owned\x07\x1b[2J\x9b31m [/bold] \u202eGmbH"


def _hostile_ies(tmp_path: Path, name: str = "hostile.ies") -> Path:
    text = (SAMPLES / "downlight.ies").read_text(encoding="latin-1")
    path = tmp_path / name
    path.write_text(text.replace("[MANUFAC] luxkit samples", f"[MANUFAC] {HOSTILE_NAME}"),
                    encoding="utf-8")
    return path


def _raw_controls(text: str) -> list[str]:
    """The characters of ``text`` a terminal acts on (newlines between lines aside)."""
    return sorted({c for c in text if not c.isprintable() and c != "\n"})


def test_info_escapes_control_characters_and_markup_from_the_file(tmp_path):
    path = _hostile_ies(tmp_path)
    res = _cli("info", path)
    assert res.exit_code == 0, res.output
    assert _raw_controls(res.stdout) == []
    line = next(x for x in res.stdout.splitlines() if x.startswith("manufacturer"))
    assert "Acme \\x1b]0;owned\\x07\\x1b[2J\\x9b31m [/bold] \\u202eGmbH" in line


def test_json_output_carries_no_raw_c1_or_format_characters_and_decodes_back(tmp_path):
    path = _hostile_ies(tmp_path)
    res = _cli("info", path, "--json")
    assert res.exit_code == 0, res.output
    assert _raw_controls(res.stdout) == []
    assert json.loads(res.stdout)["manufacturer"] == HOSTILE_NAME


def test_a_member_name_with_a_newline_prints_as_one_line(tmp_path):
    from test_gldf import _PRODUCT, _zip

    product = _PRODUCT.replace(">rel.ldt<", ">re&#10;l.ldt<")
    box = _zip(tmp_path / "nl.gldf", {"product.xml": product,
                                      "ldc/re\nl.ldt": (SAMPLES / "office.ldt").read_bytes(),
                                      "ldc/abs.ies": (SAMPLES / "streetlight.ies").read_bytes()})
    res = _cli("convert", box, tmp_path / "out")
    assert res.exit_code == 0, res.output
    assert f"wrote {tmp_path / 'out'}/re\\nl.ldt" in res.stdout.splitlines()
    assert (tmp_path / "out" / "re\nl.ldt").is_file()  # the file itself keeps its name


def test_info_escapes_a_gldf_products_names(tmp_path):
    # the product block of a container (manufacturer, variant names) is the file's words:
    # an 8-bit CSI (allowed in XML text) or a newline must not reach the terminal raw
    from test_gldf import _PRODUCT, _zip

    product = _PRODUCT.replace("<Manufacturer>ACME<", "<Manufacturer>AC\x9b2JME&#10;x<")
    box = _zip(tmp_path / "p.gldf", {"product.xml": product,
                                     "ldc/rel.ldt": (SAMPLES / "office.ldt").read_bytes(),
                                     "ldc/abs.ies": (SAMPLES / "streetlight.ies").read_bytes()})
    res = _cli("info", box)
    assert res.exit_code == 0, res.output
    assert _raw_controls(res.output) == []
    (line,) = [x for x in res.stdout.splitlines() if x.startswith("product")]
    assert "AC\\x9b2JME\\nx" in line


def test_error_and_batch_lines_escape_file_names(tmp_path):
    bad = tmp_path / "x\x1b[2J\ny.ies"
    bad.write_text("not photometric")
    res = _cli("info", bad)
    assert res.exit_code == 1
    assert _raw_controls(res.output) == [] and len(res.output.strip().splitlines()) == 1
    res = _cli("convert", tmp_path, tmp_path / "out", "--to", "ldt")
    assert res.exit_code == 1
    assert _raw_controls(res.output) == [] and "x\\x1b[2J\\ny.ies" in res.output


# -- 16: what OUT means to convert ----------------------------------------------------------

def test_a_trailing_slash_or_an_existing_folder_means_a_folder(tmp_path):
    res = _cli("convert", SAMPLES / "downlight.ies", f"{tmp_path}/newdir/", "--to", "ldt")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "newdir").is_dir()
    back = luxkit.read(tmp_path / "newdir" / "downlight.ldt")
    assert back.intensity(0.0, 0.0) == pytest.approx(
        luxkit.read(SAMPLES / "downlight.ies").intensity(0.0, 0.0))
    res = _cli("convert", SAMPLES / "office.ies", tmp_path / "newdir", "--to", "ldt")
    assert res.exit_code == 0 and (tmp_path / "newdir" / "office.ldt").is_file(), res.output
    res = _cli("convert", SAMPLES / "office.ies", f"{tmp_path}/other/")  # no --to
    assert res.exit_code == 2 and "give --to" in res.output
    assert not (tmp_path / "other").exists()


def test_a_gldf_into_a_folder_whose_name_has_a_dot(tmp_path):
    box = tmp_path / "lamp.gldf"
    assert _cli("convert", SAMPLES / "office.ldt", box).exit_code == 0
    for out in (f"{tmp_path}/Philips_SP542P_0.9_DEMO/", tmp_path / "Acme_1.5_x"):
        res = _cli("convert", box, out)
        assert res.exit_code == 0, res.output
        (extracted,) = Path(out).iterdir()
        assert extracted.name == "lamp.ldt"
        assert luxkit.read(extracted).values_stored.tolist() == \
            luxkit.read(SAMPLES / "office.ldt").values_stored.tolist()
    res = _cli("convert", box, tmp_path / "first.ies")  # a photometric extension: a file
    assert res.exit_code == 0 and (tmp_path / "first.ies").is_file(), res.output


def test_a_gldf_with_photometry_by_url_only_extracts_nothing_and_says_so(tmp_path):
    from test_gldf import _PRODUCT, _zip

    product = _PRODUCT.replace('type="localFileName">rel.ldt',
                               'type="url">https://example.org/rel.ldt').replace(
        'type="localFileName">abs.ies', 'type="url">https://example.org/abs.ies')
    box = _zip(tmp_path / "Just_URLs.gldf", {"product.xml": product})
    res = _cli("convert", box, f"{tmp_path}/out/")
    assert res.exit_code == 1
    (line,) = res.output.strip().splitlines()
    assert "nothing extracted" in line and "3 given by URL (not fetched)" in line
    assert "https://example.org/rel.ldt" in line
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


# -- 17: --json when a command fails; info's warnings; help and wording ---------------------

#: command -> arguments that fail (tmp_path given), and the exit code
FAILING = {
    "info": (lambda t: [t / "missing.ies"], 1),
    "validate": (lambda t: [t / "missing"], 1),
    "texture": (lambda t: [SAMPLES / "downlight.ies", t / "x.tif"], 1),
    "view": (lambda t: [t / "missing.ies", "-o", t / "v.html"], 1),
    "units": (lambda t: ["5", "lx", "cd"], 1),
    "ugr": (lambda t: [t / "bad.ies"], 1),
    "cu": (lambda t: [t / "bad.ies"], 1),
    "illuminance": (lambda t: [t / "missing.toml"], 1),
    "plot": (lambda t: [t / "bad.ies", "-o", t / "p.png"], 1),
    "render": (lambda t: [t / "missing.toml", "-o", t / "r.png"], 1),
    "report": (lambda t: [t / "bad.ies", "-o", t / "s.html"], 1),
    "convert": (lambda t: [SAMPLES / "downlight.ies", t / "x.foo"], 1),
    "catalog": (lambda t: [t, "-o", t / "c.txt"], 2),
    "edit": (lambda t: [t / "bad.ies", t / "out.ies", "--scale", "2"], 1),
    "lint": (lambda t: [t / "missing.ies"], 1),
    "road": (lambda t: [t / "missing.toml"], 1),
    "emergency": (lambda t: [t / "missing.toml"], 1),
    "emergency-spacing": (lambda t: [t / "bad.ies"], 1),
}


def test_the_failing_cases_cover_every_command():
    import typer

    from cli.main import app

    assert set(FAILING) == set(typer.main.get_command(app).commands)


@pytest.mark.parametrize("name", sorted(FAILING))
@pytest.mark.parametrize("quiet", [False, True])
def test_a_failing_json_run_prints_the_error_document(name, quiet, tmp_path):
    (tmp_path / "bad.ies").write_text("not a photometric file")
    make_args, code = FAILING[name]
    res = _cli(name, *make_args(tmp_path), "--json", *(["-q"] if quiet else []))
    assert res.exit_code == code, res.output
    doc = json.loads(res.stdout)
    assert set(doc) == {"error", "warnings"} and doc["warnings"] == []
    assert doc["error"]["exit_code"] == code
    (line,) = res.stderr.strip().splitlines()  # the error line is on stderr as ever
    assert line == f"luxkit: error: {doc['error']['message']}"


def test_a_usage_error_with_json_prints_the_error_document_too():
    res = _cli("info", "--json", "--no-such-option", SAMPLES / "downlight.ies")
    assert res.exit_code == 2
    doc = json.loads(res.stdout)
    assert doc["error"]["exit_code"] == 2 and "--no-such-option" in doc["error"]["message"]


def test_the_warnings_before_the_error_are_in_the_error_document(tmp_path, monkeypatch):
    import warnings

    import cli.convert

    def warn_then_fail(*args, **kwargs):
        warnings.warn("a repair", luxkit.LuxkitWarning)
        raise luxkit.InputError("x.ies: it went wrong")

    monkeypatch.setattr(cli.convert, "convert", warn_then_fail)
    res = _cli("convert", SAMPLES / "downlight.ies", tmp_path / "x.ldt", "--json")
    assert res.exit_code == 1
    assert json.loads(res.stdout) == {"error": {"message": "x.ies: it went wrong",
                                                "exit_code": 1}, "warnings": ["a repair"]}
    assert res.stderr == "luxkit: error: x.ies: it went wrong\n"  # the warning is in the JSON


def test_info_warnings_go_to_stderr_as_warning_lines(tmp_path):
    text = (SAMPLES / "downlight.ies").read_text(encoding="latin-1")
    path = tmp_path / "one_watt.ies"
    path.write_text(text.replace("\n1 1 19\n", "\n1 1 1\n"))  # 2000 lm from 1 W
    res = _cli("info", path)
    assert res.exit_code == 0, res.output
    assert "efficacy" in res.stdout  # the row
    assert "warning(s)" not in res.stdout and "lm/W is above" not in res.stdout
    (line,) = res.stderr.strip().splitlines()
    assert line.startswith("luxkit: warning: efficacy ") and "lm/W is above" in line
    doc = json.loads(_cli("info", path, "--json").stdout)
    assert [w for w in doc["warnings"] if w.startswith("efficacy ")] == [line[17:]]
    quiet = _cli("info", path, "-q")
    assert quiet.stdout == quiet.stderr == ""


def test_help_shows_the_dask_extra_literally():
    res = _cli("illuminance", "--help", env={"COLUMNS": "200"})
    assert "(luxkit[dask])" in res.stdout and "(luxkit)." not in res.stdout


def test_errors_name_the_cli_options_not_the_python_arguments(tmp_path):
    res = _cli("convert", SAMPLES / "downlight.ies", tmp_path / "x.foo")
    assert res.exit_code == 1 and res.output.rstrip().endswith("or give --to")
    assert "format=" not in res.output
    res = _cli("illuminance", Path(__file__).parent.parent / "data/scenes/office.toml",
               "--limit", "points=10")
    assert res.exit_code == 1
    assert res.output.rstrip().endswith("raise it with --limit points=N"), res.output
    assert "ResourceLimits" not in res.output


# -- 18: what README promises a newcomer ----------------------------------------------------

README = (Path(__file__).resolve().parent.parent / "README.md").read_text(encoding="utf-8")
#: README and the documentation's pages (the tour moved from README to docs/, issue 32)
USER_DOCS = README + "".join(
    p.read_text(encoding="utf-8")
    for p in sorted((Path(__file__).resolve().parent.parent / "docs").rglob("*.md"))
    if "_build" not in p.parts)


def _c0_lobe() -> luxkit.Distribution:
    """1000 cd at C0, gamma 45 and nothing in any other plane (linear between planes)."""
    zero = [0.0, 0.0, 0.0]
    return luxkit.Distribution.from_arrays([0.0, 90.0, 180.0, 270.0, 360.0], [0.0, 45.0, 90.0],
                                           [[0.0, 1000.0, 0.0], zero, zero, zero,
                                            [0.0, 1000.0, 0.0]])


def test_spin_turns_c0_the_way_readme_says(tmp_path):
    """A downlight 3 m above the floor aimed straight down: its C0 lobe at gamma 45 lights
    the floor point 3 m away along C0 with E = 1000 cos 45 / 18 = 39.28 lx (closed form),
    every other axis point with 0. README's sentence says where C0 goes at spin +90."""
    import re

    import numpy as np

    said = re.search(r"`spin_deg = \+90` turns C0 from \+x to ([+-][xy])", USER_DOCS)
    assert said, "the documentation states which way spin_deg turns"
    axes = {"+x": (3, 0, 0), "+y": (0, 3, 0), "-x": (-3, 0, 0), "-y": (0, -3, 0)}
    points = np.array(list(axes.values()), dtype=float)
    normals = np.tile([0.0, 0.0, 1.0], (4, 1))
    e_lobe = 1000.0 * np.cos(np.radians(45.0)) / 18.0
    for spin, lit in ((0.0, "+x"), (90.0, said.group(1)), (-90.0, "+y")):
        lum = luxkit.Luminaire(_c0_lobe(), position=(0, 0, 3), aim=(0, 0, 0), spin_deg=spin)
        got = luxkit.illuminance(points, normals, [lum])
        want = [e_lobe if name == lit else 0.0 for name in axes]
        assert got == pytest.approx(want, abs=1e-9), (spin, lit, got)
    assert said.group(1) == "-y"  # today's pose (luxkit/geometry.py), stated in README
    # the command line's --spin is the same
    ies = tmp_path / "lobe.ies"
    luxkit.write(_c0_lobe(), ies)
    csv = tmp_path / "p.csv"
    csv.write_text("".join(f"{x},{y},{z},0,0,1\n" for x, y, z in axes.values()))
    res = _cli("illuminance", "--luminaire", ies, "--position", "0,0,3", "--aim", "0,0,0",
               "--spin", "90", "--points", csv, "--json")
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["lux"] == pytest.approx([0, 0, 0, e_lobe], abs=1e-6)


def test_readme_states_python_venv_extras_test_time_and_poppler():
    import re

    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib

    project = tomllib.loads((Path(__file__).resolve().parent.parent / "pyproject.toml")
                            .read_text())["project"]
    setup = README.split("## Set up", 1)[1].split("\n## ", 1)[0]
    minimum = project["requires-python"].removeprefix(">=")
    assert f"Python {minimum} or newer" in setup
    assert "python3 -m venv" in setup and "virtual environment" in setup
    for extra in set(project["optional-dependencies"]) - {"test"}:
        assert f'pip install ".[{extra}]"' in setup, extra
    assert re.search(r"suite takes about \d+ to \d+ minutes", setup)
    assert "pdftoppm" in setup and "poppler-utils" in setup
    assert "MANIFEST.tsv" in USER_DOCS and "../shared/photometry/corpus/" in USER_DOCS


def test_readme_documents_catalog_and_every_observer_key():
    import typer

    from cli.main import app
    from luxkit.scene.observers import OBSERVER_KEYS  # the parser's own key set

    assert "## Catalogues" in USER_DOCS
    catalog = typer.main.get_command(app).commands["catalog"]
    for option in ("--update", "--workers"):
        assert any(option in p.opts for p in catalog.params)
        assert "luxkit catalog data/ies_samples/ -o catalogue" in USER_DOCS
        assert option in USER_DOCS
    block = USER_DOCS.split("[[observer]]\nname", 1)[1].split("```", 1)[0]
    assert sorted(k for k in OBSERVER_KEYS if f"{k} =" in "name =" + block) == \
        sorted(OBSERVER_KEYS)


def test_read_and_parse_are_typed_as_returning_a_distribution():
    import typing

    for func in (luxkit.read, luxkit.parse):
        assert typing.get_type_hints(func)["return"] is luxkit.Distribution
