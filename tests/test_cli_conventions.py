"""Command-line conventions (issue 17.7, 17.8): -h, one error style, CLI words, negative values."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from cli.main import app
from conftest import SAMPLES

runner = CliRunner()


def run(*args):
    return runner.invoke(app, [str(a) for a in args])


@pytest.mark.parametrize("args", [["-h"], ["info", "-h"], ["convert", "-h"], ["units", "-h"],
                                  ["illuminance", "-h"], ["plot", "-h"]])
def test_dash_h_is_help(args):
    res = run(*args)
    assert res.exit_code == 0 and "Usage" in res.output


def test_shell_completion_is_offered():
    assert "--install-completion" in run("--help").output


@pytest.mark.parametrize("args,needle", [
    (["info"], "Missing argument"),
    (["convert", "--to", "pdf", "a.ies", "b/"], "'pdf' is not one of"),
    (["plot", str(SAMPLES / "office.ies"), "--kind", "bogus", "-o", "x.png"], "bogus"),
    (["units"], "give VALUE FROM TO"),
])
def test_usage_errors_are_one_line_like_data_errors(args, needle):
    res = run(*args)
    assert res.exit_code == 2
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("luxkit: error: "), res.output
    assert needle in lines[0] and "-h'" in lines[0]
    assert "\u2500" not in res.output and "\u256d" not in res.output   # no boxed panel


def test_parse_errors_suggest_lenient_unless_given(tmp_path):
    # a stray token that lenient reading skips: the strict error suggests --lenient
    bad = tmp_path / "bad.ies"
    bad.write_text("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 x 90\n"
                   "0\n1 2 3\n")
    res = run("info", bad)
    assert res.exit_code == 1 and "--lenient" in res.output
    res = run("info", bad, "--lenient")
    assert res.exit_code == 0 and "--lenient reads" not in res.output


@pytest.mark.parametrize("command", ["info", "plot", "report"])
def test_no_lenient_hint_where_lenient_reading_fails_too(tmp_path, command):
    # issue 23 item 19: the hint on an error that --lenient cannot get past (a file that
    # ends before its data) sent the user to an option that fails the same way
    bad = tmp_path / "short.ies"
    bad.write_text("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 x\n"
                   "0\n1 2 3\n")
    extra = {"plot": ["-o", str(tmp_path / "p.png")], "report": ["-o", str(tmp_path / "s.html")]
             }.get(command, [])
    res = run(command, bad, *extra)
    assert res.exit_code == 1 and "expected" in res.output
    assert "--lenient" not in res.output
    assert run(command, bad, "--lenient", *extra).exit_code == 1  # it fails leniently too


def test_cli_messages_name_options_not_python_arguments(tmp_path):
    src = tmp_path / "a.ies"
    src.write_bytes((SAMPLES / "downlight.ies").read_bytes())
    res = run("convert", src, src)
    assert res.exit_code == 1 and "--force" in res.output and "force=True" not in res.output
    ro = tmp_path / "ro.ldt"
    ro.write_text("x")
    ro.chmod(0o444)
    res = run("convert", src, ro)
    assert "--force" in res.output and "force=True" not in res.output


def test_python_messages_name_arguments(tmp_path):
    import luxkit

    src = tmp_path / "a.ies"
    src.write_bytes((SAMPLES / "downlight.ies").read_bytes())
    with pytest.raises(luxkit.InputError, match=r"force=True\)") as err:
        luxkit.convert(src, src)
    assert "--force" not in str(err.value)


def test_negative_values_convert():
    res = run("units", "-5", "lx", "fc")
    assert res.exit_code == 0 and res.output.startswith("-0.4645152 fc")
    res = run("units", "--bogus", "5", "lx")
    assert res.exit_code == 2 and "no such option: --bogus" in res.output


def test_planes_outside_0_360_are_refused(tmp_path):
    res = run("plot", SAMPLES / "office.ies", "--kind", "polar", "--planes", "0,400",
              "-o", tmp_path / "p.png")
    assert res.exit_code == 1 and "0 to 360" in res.output and "400" in res.output
    assert not (tmp_path / "p.png").exists()


def test_render_without_output_names_only_what_it_writes():
    res = run("render", "data/scenes/office.toml")
    assert res.exit_code == 1 and "-o OUT.png" in res.output and ".svg" not in res.output


def test_a_numpy_runtime_warning_is_not_a_luxkit_warning(monkeypatch):
    # issue 23 item 19: a RuntimeWarning (numpy overflow) raised while a command runs was
    # printed as "luxkit: warning: ..." and listed in --json's warnings, as if luxkit had
    # found something in the file; a luxkit warning still is one
    import json
    import warnings

    import luxkit
    from luxkit.errors import LuxkitWarning

    real = luxkit.efficacy_lm_per_w

    def noisy(dist):
        warnings.warn("overflow encountered in multiply", RuntimeWarning)
        warnings.warn("a luxkit finding", LuxkitWarning)
        return real(dist)

    monkeypatch.setattr(luxkit, "efficacy_lm_per_w", noisy)
    runner = CliRunner()
    res = runner.invoke(app, ["info", str(SAMPLES / "downlight.ies"), "--lumens", "1000"])
    assert res.exit_code == 0, res.output
    lines = res.stderr.splitlines()
    assert "luxkit: warning: a luxkit finding" in lines
    assert not any(x.startswith("luxkit: warning:") and "overflow" in x for x in lines)
    assert any(x.startswith("luxkit: RuntimeWarning from ") and "overflow" in x for x in lines)
    res = runner.invoke(app, ["info", str(SAMPLES / "downlight.ies"), "--lumens", "1000",
                              "--json"])
    doc = json.loads(res.stdout)
    assert "a luxkit finding" in doc["warnings"]
    assert not any("overflow" in w for w in doc["warnings"]) and res.stderr == ""
