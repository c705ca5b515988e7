"""The catalogue table (luxkit.catalog, ``luxkit catalog``): rows equal ``luxkit info --json``."""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

pd = pytest.importorskip("pandas")
pytest.importorskip("pyarrow")

from cli.main import app  # noqa: E402
from luxkit.catalog import COLUMNS, catalog, read_catalog  # noqa: E402
from luxkit.convert import batch_inputs  # noqa: E402
from luxkit.errors import InputError  # noqa: E402
from test_gldf import _PRODUCT, _zip  # noqa: E402  (the three-variant container)

CATALOG = sys.modules["luxkit.catalog"]
CORPUS = Path("/work/shared/photometry/corpus")
SAMPLES = Path(__file__).parent.parent / "data" / "ies_samples"
#: Copies of the corpus in the tree (50 in benchmarks/bench_catalog.py: a few thousand files).
COPIES = int(os.environ.get("LUXKIT_CATALOG_COPIES", "2"))
BROKEN = {"mdl-sdk/test_file_format_error.ies", "wei-lim-lighting/0_CIE-2010-Table7.ldt"}
needs_corpus = pytest.mark.skipif(not CORPUS.is_dir(), reason="corpus not available")
runner = CliRunner()

#: catalogue column -> info --json key, for the columns copied as they are
SAME = {k: k for k in ("format", "version", "manufacturer", "luminaire", "lamp_flux_lm",
                       "input_watts", "efficacy_lm_per_w", "lor", "dlor", "ulor",
                       "beam_angle_deg", "field_angle_deg", "max_intensity_cd",
                       "cie_flux_code", "bug_rating", "cutoff_class", "symmetry", "n_c",
                       "n_gamma")}
SAME["luminaire_flux_lm"] = "total_flux_lm"


def _value(x):
    """A table cell as a JSON value (missing -> None)."""
    if x is pd.NA or (isinstance(x, float) and x != x):
        return None
    return x.item() if hasattr(x, "item") else x


def _info_json(path: Path) -> dict:
    result = runner.invoke(app, ["info", str(path), "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("catalogue")
    files = [f for f, _ in batch_inputs(CORPUS)] if CORPUS.is_dir() else []
    for i in range(COPIES):
        for f in files:
            target = root / f"copy{i:02d}" / f.relative_to(CORPUS)
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(f, target)
    return root


@pytest.fixture(scope="module")
def table(tree):
    return catalog(tree)


@needs_corpus
def test_one_row_per_file_with_the_values_of_info_json(tree, table):
    files = batch_inputs(tree)
    assert list(table["path"]) == [str(rel) for _, rel in files]
    assert list(table.columns) == list(COLUMNS)
    assert table["sha256"].str.len().eq(64).all() and (table["size_bytes"] > 0).all()
    ok = table[table["error"].isna()]
    assert len(ok) == len(table) - COPIES * len(BROKEN)
    for _, row in ok.iloc[::17].iterrows():  # a sample over every folder of the corpus
        info = _info_json(tree / row["path"])
        for column, key in SAME.items():
            assert _value(row[column]) == (info[key] if info[key] != "" else None), \
                (row["path"], column)
        assert _value(row["photometric_type"]) == str(info["photometric_type"])
        assert _value(row["warnings"]) == len(info["warnings"])
        number = info["keywords"].get("LUMCAT") or (info.get("ldt") or {}).get(
            "luminaire_number")
        assert _value(row["catalogue_number"]) == (number or None)
        assert row["sha256"] == CATALOG._sha256(tree / row["path"])[1]


@needs_corpus
def test_broken_files_are_error_rows_with_the_message_of_info(tree, table):
    bad = table[table["error"].notna()]
    assert {p.split("/", 1)[1] for p in bad["path"]} == BROKEN
    assert bad[["lor", "n_c", "format"]].isna().all().all()
    for _, row in bad.iterrows():
        result = runner.invoke(app, ["info", str(tree / row["path"]), "--json"])
        assert result.exit_code == 1
        assert row["error"] in result.stderr  # file:line:col and the same words


@needs_corpus
def test_update_on_an_unchanged_tree_reads_nothing(tree, tmp_path, monkeypatch):
    reads = []
    real = CATALOG._variant_row
    monkeypatch.setattr(CATALOG, "_variant_row",
                        lambda *a, **k: reads.append(a[0]) or real(*a, **k))
    sub = tree / "copy00"
    for suffix in (".parquet", ".csv"):
        out = tmp_path / f"catalogue{suffix}"
        first = runner.invoke(app, ["catalog", str(sub), "-o", str(out), "-q"])
        assert first.exit_code == 0, first.output
        assert len(reads) == len(batch_inputs(sub))
        before = read_catalog(out)
        reads.clear()
        again = runner.invoke(app, ["catalog", str(sub), "-o", str(out), "--update", "-q"])
        assert again.exit_code == 0, again.output
        assert reads == []
        pd.testing.assert_frame_equal(read_catalog(out), before)
        reads.clear()


def test_update_rereads_only_a_changed_file(tmp_path, monkeypatch):
    for name in ("office.ldt", "streetlight.ies", "downlight.ies"):
        shutil.copyfile(SAMPLES / name, tmp_path / name)
    old = catalog(tmp_path)
    text = (tmp_path / "downlight.ies").read_text()
    (tmp_path / "downlight.ies").write_text(text.replace("\n", "\n", 1) + "\n")
    reads = []
    real = CATALOG._variant_row
    monkeypatch.setattr(CATALOG, "_variant_row",
                        lambda *a, **k: reads.append(Path(a[0]).name) or real(*a, **k))
    new = catalog(tmp_path, previous=old)
    assert reads == ["downlight.ies"]
    assert (new["sha256"] != old["sha256"]).tolist() == [True, False, False]


def test_ballast_columns_and_no_ballast(tmp_path, monkeypatch):
    # 100 cd everywhere, BF 1.06: 1.06 x 400 pi lm with the factor (LM-63), 400 pi without
    from test_cli_info import BALLAST_IES

    (tmp_path / "bf.ies").write_text(BALLAST_IES)
    shutil.copyfile(SAMPLES / "office.ldt", tmp_path / "office.ldt")
    on = catalog(tmp_path).set_index("path")
    off = catalog(tmp_path, ballast=False).set_index("path")
    assert on.loc["bf.ies", "luminaire_flux_lm"] == pytest.approx(1.06 * 400 * math.pi)
    assert off.loc["bf.ies", "luminaire_flux_lm"] == pytest.approx(400 * math.pi)
    assert off.loc["bf.ies", "efficacy_lm_per_w"] == pytest.approx(400 * math.pi / 30)
    assert (on.loc["bf.ies", "ballast_factor"], on.loc["bf.ies", "ballast_factor_applied"]) \
        == (1.06, 1.06)
    assert (off.loc["bf.ies", "ballast_factor"], off.loc["bf.ies", "ballast_factor_applied"]) \
        == (1.06, 1.0)
    assert on.loc["office.ldt", "ballast_factor"] == 1.0  # EULUMDAT has none
    # an update with the other choice reads again the file whose factor it changes
    reads = []
    real = CATALOG._variant_row
    monkeypatch.setattr(CATALOG, "_variant_row",
                        lambda *a, **k: reads.append(Path(a[0]).name) or real(*a, **k))
    again = catalog(tmp_path, ballast=False, previous=on.reset_index())
    assert reads == ["bf.ies"]
    assert again.set_index("path").loc["bf.ies", "ballast_factor_applied"] == 1.0
    out = tmp_path / "c.csv"
    res = runner.invoke(app, ["catalog", str(tmp_path), "-o", str(out), "--no-ballast", "-q"])
    assert res.exit_code == 0, res.output
    assert read_catalog(out).set_index("path").loc["bf.ies", "ballast_factor_applied"] == 1.0


def test_strict_and_lenient(tmp_path):
    text = (SAMPLES / "office.ldt").read_text(encoding="latin-1")
    (tmp_path / "extra.ldt").write_text(text + "12.5\n", encoding="latin-1")
    strict = catalog(tmp_path)
    lenient = catalog(tmp_path, strict=False)
    assert strict["error"].notna().all() and "extra.ldt:" in strict["error"][0]
    assert lenient["error"].isna().all() and lenient["warnings"][0] >= 1
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["catalog", str(tmp_path), "-o", str(out), "--lenient", "-q"])
    assert result.exit_code == 0 and read_catalog(out)["error"].isna().all()


def test_a_gldf_container_gives_one_row_per_variant(tmp_path):
    _zip(tmp_path / "multi.gldf", {"product.xml": _PRODUCT,
                                   "ldc/rel.ldt": (SAMPLES / "office.ldt").read_bytes(),
                                   "ldc/abs.ies": (SAMPLES / "streetlight.ies").read_bytes()})
    df = catalog(tmp_path)
    assert list(df["variant"]) == ["v-led", "v-t5", "v-remote"]
    assert list(df["format"][:2]) == ["ies", "ldt"]
    assert df["error"][:2].isna().all() and "does not fetch" in df["error"][2]
    assert df["sha256"].nunique() == 1


def test_a_missing_pandas_names_the_extra(monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(InputError, match=r"luxkit\[catalog\]"):
        catalog(tmp_path)


def test_cli_refuses_other_output_suffixes(tmp_path):
    result = runner.invoke(app, ["catalog", str(tmp_path), "-o", str(tmp_path / "c.xlsx")])
    assert result.exit_code == 2 and ".parquet or .csv" in result.stderr


def test_a_bulk_run_imports_numba_first_and_a_small_one_does_not(tmp_path):
    """A catalogue of at least luxkit._jit.BULK_FILES files imports numba before reading (the
    compiled scanner and beam walk then serve every file); fewer files leave it unloaded.
    The threshold is lowered to 3 in a fresh process."""
    import subprocess

    for i in range(3):
        shutil.copy(SAMPLES / "downlight.ldt", tmp_path / f"l{i}.ldt")
    code = ("import sys, luxkit, luxkit._jit as j; j.BULK_FILES = 3; "
            "df = luxkit.catalog(sys.argv[1:]); "
            "print(len(df), df['error'].isna().all(), 'numba' in sys.modules)")
    repo = Path(__file__).parent.parent
    env = {**os.environ, "PYTHONPATH": str(repo)}
    files = sorted(str(p) for p in tmp_path.glob("*.ldt"))
    for given, loaded in ((files[:2], "False"), (files, "True")):
        out = subprocess.run([sys.executable, "-c", code, *given], capture_output=True,
                             text=True, env=env, cwd=repo, check=True).stdout.split()
        assert out == [str(len(given)), "True", loaded]


def test_workers_on_a_short_run_stay_in_this_process_and_say_so(tmp_path, monkeypatch):
    """Below PARALLEL_MIN_FILES files a run with workers is read serially (no process is
    started: the forked reader would fail here) and the note says so; the CLI prints it on
    stderr, -q keeps it quiet."""
    for f in SAMPLES.glob("*.ldt"):
        shutil.copy(f, tmp_path / f.name)

    def no_pool(*args, **kwargs):
        raise AssertionError("a worker pool was started for a short run")

    monkeypatch.setattr(CATALOG, "_read_forked", no_pool)
    notes: list[str] = []
    table = catalog(tmp_path, workers=2, note=notes.append)
    pd.testing.assert_frame_equal(table, catalog(tmp_path))
    assert len(notes) == 1 and "read in this process, not on 2 workers" in notes[0]
    assert f"from {CATALOG.PARALLEL_MIN_FILES} files" in notes[0]
    out = tmp_path / "c.csv"
    result = runner.invoke(app, ["catalog", str(tmp_path), "-o", str(out), "--workers", "2"])
    assert result.exit_code == 0, result.output
    assert "luxkit catalog: " in result.stderr and "read in this process" in result.stderr
    quiet = runner.invoke(app, ["catalog", str(tmp_path), "-o", str(out), "--workers", "2",
                                "-q"])
    assert quiet.exit_code == 0 and quiet.stderr == ""


def test_workers_on_a_long_run_read_in_batches_and_give_the_serial_table(tree, table,
                                                                         monkeypatch):
    """Above the threshold (lowered to 1 here) the files go to 2 forked processes in batches
    of at most _BATCH_FILES (3 here): progress comes a batch at a time, the table is the
    serial one cell for cell."""
    monkeypatch.setattr(CATALOG, "PARALLEL_MIN_FILES", 1)
    monkeypatch.setattr(CATALOG, "_BATCH_FILES", 3)
    steps: list[int] = []
    notes: list[str] = []
    parallel = catalog(tree, workers=2, progress=steps.append, note=notes.append)
    pd.testing.assert_frame_equal(parallel, table)
    assert notes == [] and sum(steps) == len(batch_inputs(tree)) and max(steps) <= 3
    assert CATALOG._batches(list(range(10)), 2) == [[0], [1], [2], [3], [4], [5], [6], [7],
                                                    [8], [9]]


def test_summary_of_the_catalogue_keys_and_its_ugr_equal_the_full_ones():
    """The catalogue's row computes only CATALOGUE_SUMMARY_KEYS and the one UGR room it
    shows: each value is the full summary's and the full UGR table's, bit for bit, on every
    corpus file that reads (and the sample files)."""
    import warnings

    import numpy as np

    from luxkit import read
    from luxkit.glare import UGR_ROOMS, catalogue_ugr_values, ugr_table
    from luxkit.photometry import CATALOGUE_SUMMARY_KEYS, summary

    files = [f for f, _ in batch_inputs(CORPUS)] if CORPUS.is_dir() else []
    files += [f for f, _ in batch_inputs(SAMPLES)]
    row = UGR_ROOMS.index((4, 8))
    compared = with_ugr = 0
    for f in files:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                dist = read(f, strict=False)
        except Exception:  # noqa: BLE001  (the broken files are error rows elsewhere)
            continue
        full = summary(dist)
        part = summary(dist, keys=CATALOGUE_SUMMARY_KEYS)
        assert list(part) == list(CATALOGUE_SUMMARY_KEYS)
        assert {k: full[k] for k in CATALOGUE_SUMMARY_KEYS} == dict(part), f
        compared += 1
        try:
            table = ugr_table(dist).table
        except InputError:
            continue
        pair = catalogue_ugr_values(dist)
        np.testing.assert_array_equal(pair, table[row, [0, 5]], err_msg=str(f))
        with_ugr += 1
    assert compared >= 10 and with_ugr >= 3
