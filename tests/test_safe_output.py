"""Outputs never destroy a file (issue 10, defects 1, 2, 3, 9 and the batch part of 7).

Writers look at the target before replacing it (no device, FIFO, link or read-only file
is replaced without being told), a batch plans its outputs so that no input is ever
overwritten, temporary files are invisible to later runs and cleaned when stale, a
batch goes on after any one file's error, and a scene run's outputs are neither its
inputs (TILT files included) nor each other.
"""

from __future__ import annotations

import fcntl
import importlib
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luxkit
from luxkit._io import (TEMP_SUFFIX, atomic_output, check_outputs, is_temp_name,
                        remove_stale_temps, write_atomic)
from luxkit.convert import convert_many, expand_inputs, write
from luxkit.distribution import Distribution
from luxkit.errors import InputError

from conftest import REPO, SAMPLES

ALLOW = dict(lossy="allow")
lconvert = importlib.import_module("luxkit.convert")  # the module (luxkit.convert is the function)
needs_samples = pytest.mark.skipif(not (SAMPLES / "streetlight.ies").is_file(),
                                   reason="sample files not built")


def lamp() -> Distribution:
    return Distribution.from_arrays([0.0], [0.0, 45.0, 90.0], [[100.0, 80.0, 0.0]])


def cli(*args):
    from cli.main import app

    return CliRunner().invoke(app, [str(a) for a in args])


def special_file(folder: Path, kind: str) -> Path:
    """A character device (a copy of /dev/null) or a FIFO in ``folder``; skip if impossible."""
    path = folder / f"{kind}.ldt"
    try:
        if kind == "chardev":
            os.mknod(path, stat.S_IFCHR | 0o666, os.stat("/dev/null").st_rdev)
        else:
            os.mkfifo(path)
    except (OSError, AttributeError) as exc:
        pytest.skip(f"cannot make a {kind} here: {exc}")
    return path


# -- defect 1: the target is looked at first -------------------------------------------------

@pytest.mark.parametrize("kind", ["chardev", "fifo"])
def test_a_device_or_fifo_target_is_refused_and_stays(tmp_path, kind):
    node = special_file(tmp_path, kind)
    test = stat.S_ISCHR if kind == "chardev" else stat.S_ISFIFO
    write(lamp(), tmp_path / "in.ies", **ALLOW)
    r = cli("convert", tmp_path / "in.ies", node, "--to", "ldt")
    assert r.exit_code == 1, r.output
    assert "not a regular file" in r.output and "Traceback" not in r.output
    assert test(os.lstat(node).st_mode)
    for writer in (lambda p: write(lamp(), p, format="ldt", **ALLOW),
                   lambda p: write_atomic(p, "x,y\n")):          # CSV, VTK, PLY writers
        with pytest.raises(InputError, match="not a regular file"):
            writer(node)
        assert test(os.lstat(node).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["in.ies", node.name])


@pytest.mark.parametrize("dangling", [False, True])
def test_a_symlink_target_is_refused_not_replaced(tmp_path, dangling):
    real = tmp_path / "real.ldt"
    if not dangling:
        real.write_bytes(b"keep me")
    link = tmp_path / "link.ldt"
    link.symlink_to(real)
    with pytest.raises(InputError, match="symbolic link"):
        write(lamp(), link, **ALLOW)
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.exists() != dangling
    if not dangling:
        assert real.read_bytes() == b"keep me"


@pytest.mark.parametrize("mode", [0o600, 0o640, 0o755])
def test_an_existing_target_keeps_its_permission_bits(tmp_path, mode):
    target = tmp_path / "a.ies"
    target.write_bytes(b"old")
    target.chmod(mode)
    write(lamp(), target, **ALLOW)
    assert stat.S_IMODE(os.stat(target).st_mode) == mode
    assert luxkit.read(target).values_stored.tolist() == [[100.0, 80.0, 0.0]]
    new = write_atomic(tmp_path / "new.csv", "a\n")
    umask = os.umask(0o022)
    os.umask(umask)
    assert stat.S_IMODE(os.stat(new).st_mode) == 0o666 & ~umask


def test_a_read_only_target_needs_force(tmp_path):
    target = tmp_path / "a.ies"
    target.write_bytes(b"read only")
    target.chmod(0o444)
    with pytest.raises(InputError, match=r"read-only.*writable, or use force=True\)"):
        write(lamp(), target, **ALLOW)
    assert target.read_bytes() == b"read only"
    write(lamp(), tmp_path / "in.ies", **ALLOW)
    r = cli("convert", tmp_path / "in.ies", target)
    assert r.exit_code == 1 and "--force" in r.output
    assert target.read_bytes() == b"read only"
    r = cli("convert", tmp_path / "in.ies", target, "--force")
    assert r.exit_code == 0, r.output
    assert luxkit.read(target).values_stored.tolist() == [[100.0, 80.0, 0.0]]
    assert stat.S_IMODE(os.stat(target).st_mode) == 0o444   # and it stays read-only


# -- defect 2: a batch plans its outputs; no input is ever overwritten ----------------------

@needs_samples
def test_batch_into_its_own_folder_never_overwrites_an_input(tmp_path):
    c = tmp_path / "c"
    c.mkdir()
    shutil.copy(SAMPLES / "streetlight.ies", c / "lamp.ies")
    shutil.copy(SAMPLES / "downlight.ldt", c / "lamp.ldt")
    before = {p.name: p.read_bytes() for p in c.iterdir()}
    r = cli("convert", c, c, "--to", "ldt")
    assert r.exit_code == 1   # lamp.ldt -> c/lamp.ldt is refused
    after = {p.name: p.read_bytes() for p in c.iterdir()}
    assert {k: after[k] for k in before} == before   # no input changed
    # lamp.ies keeps its extension in its output name, next to the input lamp.ldt
    assert set(after) == {"lamp.ies", "lamp.ldt", "lamp.ies.ldt"}
    (c / "lamp.ies.ldt").unlink()
    res = convert_many(c, c, to="ldt")
    reasons = dict((Path(f).name, why) for f, why in res.failed)
    assert list(reasons) == ["lamp.ldt"]
    assert "is this input file; not overwritten" in reasons["lamp.ldt"]
    assert [Path(r.target).name for r in res.converted] == ["lamp.ies.ldt"]
    assert {p.name: p.read_bytes() for p in c.iterdir() if p.name in before} == before
    # an output that is another input of the batch is refused too
    shutil.copy(SAMPLES / "downlight.ldt", c / "lamp.ies.ldt")
    before = {p.name: p.read_bytes() for p in c.iterdir()}
    res = convert_many(c, c, to="ldt")
    reasons = dict((Path(f).name, why) for f, why in res.failed)
    assert "is the input" in reasons["lamp.ies"] and "not overwritten" in reasons["lamp.ies"]
    assert {p.name: p.read_bytes() for p in c.iterdir()} == before


def test_batch_fails_both_inputs_of_one_output_and_writes_neither(tmp_path):
    a, b, out = tmp_path / "a", tmp_path / "b", tmp_path / "out"
    a.mkdir()
    b.mkdir()
    write(lamp(), a / "lamp.ies", **ALLOW)
    write(lamp(), b / "lamp.ies", **ALLOW)
    write(lamp(), a / "other.ies", **ALLOW)
    # two globs: both lamp.ies files land on out/lamp.ies
    res = convert_many([f"{a}/*.ies", f"{b}/*.ies"], out, to="ies", force=True)
    assert sorted(str(Path(f).relative_to(tmp_path)) for f, _ in res.failed) == \
        ["a/lamp.ies", "b/lamp.ies"]
    assert all("also the output of" in why for _, why in res.failed)   # force never allows it
    assert sorted(p.name for p in out.iterdir()) == ["other.ies"]


# -- defect 3: temporary files -------------------------------------------------------------

def test_temporary_files_are_hidden_with_a_suffix_no_reader_takes(tmp_path, monkeypatch):
    seen = []
    real_replace = os.replace

    def spy(a, b):
        seen.append(Path(a).name)
        real_replace(a, b)

    monkeypatch.setattr(os, "replace", spy)
    write(lamp(), tmp_path / "lamp.ldt", **ALLOW)
    write(lamp(), tmp_path / ("x" * 250 + ".ies"), **ALLOW)   # a name near NAME_MAX
    assert len(seen) == 2
    for name in seen:
        assert name.startswith(".") and name.endswith(TEMP_SUFFIX) and is_temp_name(name)
        assert len(os.fsencode(name)) <= 255
    assert seen[0].startswith(".lamp.ldt.")


def test_batch_skips_dotfiles_and_leftover_temporary_files(tmp_path):
    c = tmp_path / "c"
    c.mkdir()
    write(lamp(), c / "lamp.ldt", **ALLOW)
    good = (c / "lamp.ldt").read_bytes()
    (c / ".lamp.a1b2c3d4.ldt").write_bytes(good[: len(good) // 2])   # an old-style leftover
    (c / ".lamp.ldt.a1b2c3d4.luxkit-tmp").write_bytes(good[:100])
    assert [p.name for p in expand_inputs(c)] == ["lamp.ldt"]
    assert [p.name for p in expand_inputs(f"{c}/.*")] == [".lamp.a1b2c3d4.ldt"]
    assert expand_inputs(f"{c}/.*tmp") == []
    res = convert_many(c, tmp_path / "out", to="ies")
    assert res.ok and [Path(r.source).name for r in res.converted] == ["lamp.ldt"]


def test_stale_temporary_files_are_removed_live_and_foreign_ones_kept(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    old = time.time() - 3600
    names = {"stale": ".a.ldt.abcd1234.luxkit-tmp", "locked": ".b.ldt.efgh5678.luxkit-tmp",
             "fresh": ".c.ldt.ijkl9012.luxkit-tmp", "foreign": ".notes.luxkit-tmp",
             "visible": "d.ldt.mnop3456.luxkit-tmp", "user": ".e.ldt.abcd1234.tmp"}
    for key, name in names.items():
        (out / name).write_bytes(b"partial")
        if key != "fresh":
            os.utime(out / name, (old, old))
    fd = os.open(out / names["locked"], os.O_RDWR)   # a live writer holds its lock
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        write(lamp(), tmp_path / "a.ies", **ALLOW)
        convert_many([tmp_path / "a.ies"], out, to="ldt")
        left = sorted(p.name for p in out.iterdir())
    finally:
        os.close(fd)
    assert names["stale"] not in left
    assert set(left) == {"a.ldt"} | {n for k, n in names.items() if k != "stale"}
    assert remove_stale_temps(out) == [out / names["locked"]]  # its writer is gone now


def test_a_killed_writer_leaves_a_temporary_file_that_is_then_stale(tmp_path):
    code = ("import sys, time\n"
            "from luxkit._io import atomic_output\n"
            "with atomic_output(sys.argv[1]) as tmp:\n"
            "    open(tmp, 'w').write('partial')\n"
            "    print(tmp, flush=True)\n"
            "    time.sleep(60)\n")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-c", code, str(tmp_path / "a.csv")],
                            stdout=subprocess.PIPE, text=True, env=env)
    try:
        tmp = Path(proc.stdout.readline().strip())
        assert is_temp_name(tmp) and tmp.parent == tmp_path
        os.utime(tmp, (time.time() - 3600,) * 2)
        assert remove_stale_temps(tmp_path) == [] and tmp.exists()   # its writer is alive
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    assert tmp.exists() and not (tmp_path / "a.csv").exists()
    assert remove_stale_temps(tmp_path) == [tmp] and not tmp.exists()


# -- defect 7 (batch part): one file's error of any kind never stops a batch --------------

def test_batch_goes_on_after_any_error_of_one_file(tmp_path, monkeypatch):
    src = tmp_path / "in"
    src.mkdir()
    for name in ("a", "b", "c", "d"):
        write(lamp(), src / f"{name}.ies", **ALLOW)
    zero = Distribution.from_arrays([0.0], [0.0, 90.0], [[0.0, 0.0]])
    write(zero, src / "zero.ies", **ALLOW)           # emits no flux: not writable as EULUMDAT
    real = lconvert.format_text
    crash = {"a.ldt": TypeError("'NoneType' object is not subscriptable"),
             "c.ldt": RecursionError("maximum recursion depth exceeded")}

    def flaky(dist, fmt, report, **kw):
        exc = crash.get(Path(report.target).name)
        if exc is not None:
            raise exc
        return real(dist, fmt, report, **kw)

    monkeypatch.setattr(lconvert, "format_text", flaky)
    res = convert_many(src, tmp_path / "out", to="ldt")
    assert [Path(r.target).name for r in res.converted] == ["b.ldt", "d.ldt"]
    why = {Path(f).name: w for f, w in res.failed}
    assert set(why) == {"a.ies", "c.ies", "zero.ies"}
    assert why["a.ies"].startswith("unexpected TypeError") and "\n" not in why["a.ies"]
    assert why["c.ies"].startswith("unexpected RecursionError")
    assert "no flux" in why["zero.ies"]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["b.ldt", "d.ldt"]
    crash["b.ldt"] = KeyboardInterrupt()              # an interrupt still stops the batch
    with pytest.raises(KeyboardInterrupt):
        convert_many(src, tmp_path / "out2", to="ldt")


# -- defect 9: a scene run's outputs -------------------------------------------------------

TILT_BLOCK = "1\n3\n0 45 90\n1.0 0.8 0.5\n"
SCENE = """
[[luminaire]]
file = "lamp.ies"
position = [1.0, 1.0, 2.0]
[[surface]]
name = "plane"
grid = { origin = [0, 0, 0], u = [2, 0, 0], v = [0, 2, 0], spacing = 1.0 }
"""


def tilted_scene(folder: Path) -> Path:
    from luxkit.formats.ies_writer import format_ies

    g = np.arange(0.0, 90.01, 15.0)
    d = Distribution.from_arrays([0.0], g, (500.0 * np.cos(np.radians(g)))[None, :])
    text = format_ies(d)
    assert "TILT=NONE" in text
    (folder / "lamp.ies").write_text(text.replace("TILT=NONE", "TILT=lamp.tilt"))
    (folder / "lamp.tilt").write_text(TILT_BLOCK)
    (folder / "s.toml").write_text(SCENE)
    return folder / "s.toml"


def test_scene_outputs_may_not_be_the_same_file(tmp_path):
    scene = tilted_scene(tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    for a, b in (("same.ply", "same.ply"), ("same.vtk", "./same.vtk")):
        r = cli("illuminance", scene, "--csv", tmp_path / a, "--out", tmp_path / b)
        assert r.exit_code == 1, r.output
        assert "two outputs of one run are the same file" in r.output
        assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    with pytest.raises(InputError, match="same file"):
        check_outputs([tmp_path / "x.csv", tmp_path / "." / "x.csv"], [])


def test_scene_and_quick_outputs_never_overwrite_a_tilt_file(tmp_path):
    scene = tilted_scene(tmp_path)
    (tmp_path / "p.csv").write_text("1,1,0,0,0,1\n")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    r = cli("illuminance", scene, "--csv", tmp_path / "lamp.tilt")
    assert r.exit_code == 1 and "refusing to overwrite the input file" in r.output
    r = cli("illuminance", "--luminaire", tmp_path / "lamp.ies", "--position", "1,1,2",
            "--points", tmp_path / "p.csv", "--csv", tmp_path / "lamp.tilt")
    assert r.exit_code == 1 and "refusing to overwrite the input file" in r.output
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    sc = luxkit.scene.load_scene(scene)
    assert (tmp_path / "lamp.tilt").resolve() in {Path(p).resolve() for p in sc.input_files}
    r = cli("illuminance", scene, "--csv", tmp_path / "e.csv", "--out", tmp_path / "e.vtk")
    assert r.exit_code == 0, r.output
    assert (tmp_path / "e.csv").read_text().startswith("x,y,z,nx,ny,nz,lux,surface\n")


def test_atomic_output_checks_the_target_again_before_the_rename(tmp_path):
    target = tmp_path / "a.csv"
    with pytest.raises(InputError, match="symbolic link"):
        with atomic_output(target) as tmp:
            Path(tmp).write_text("new")
            target.symlink_to(tmp_path / "elsewhere")   # appears while we write
    assert target.is_symlink() and not (tmp_path / "elsewhere").exists()
    assert not [p for p in tmp_path.iterdir() if is_temp_name(p)]
