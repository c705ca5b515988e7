"""README's two set-up commands, in order, in one fresh virtual environment (issue 17.1).

The venv sees the machine's site-packages (``--system-site-packages``) so the
dependencies need not be downloaded again, but luxkit itself is installed into
the venv by the commands exactly as README gives them: first ``pip install ".[all]"``
and the main job, then the editable install. The test suite part of the second
command is narrowed to one small test file (running the whole suite inside the
suite would double its time). Afterwards ``luxkit --help`` and the sample
scene's JSON report must work from another folder.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import REPO


def _readme_commands() -> list[str]:
    text = (REPO / "README.md").read_text(encoding="utf-8")
    block = text.split("## Set up", 1)[1].split("\n## ", 1)[0]
    return [line.strip() for line in block.splitlines() if line.startswith("    ")]


def _copy_checkout(dst: Path) -> None:
    files = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True,
                           check=True).stdout.decode().split("\0")
    for name in filter(None, files):
        src = REPO / name
        if src.is_file():
            (dst / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst / name)


def _run(command: str, cwd: Path, env: dict) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", command], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=900)


def test_readme_has_exactly_two_setup_commands():
    commands = _readme_commands()
    assert len(commands) == 2
    # the main job's install takes every optional part (issue 29: ``luxkit[all]``)
    assert commands[0].startswith('python3 -m pip install ".[all]" && luxkit ')
    assert commands[1].startswith('python3 -m pip install -e ".[test]" && ')


def test_readme_setup_commands_in_order_leave_a_working_luxkit(tmp_path):
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("needs a git checkout")
    checkout, venv, elsewhere = tmp_path / "luxkit", tmp_path / "venv", tmp_path / "elsewhere"
    checkout.mkdir()
    elsewhere.mkdir()
    _copy_checkout(checkout)
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)],
                   check=True, timeout=300)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{venv / 'bin'}:{env.get('PATH', '/usr/bin:/bin')}"
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    first, second = _readme_commands()
    res = _run(first, checkout, env)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    assert "work plane" in res.stdout
    second = re.sub(r"python3 -m pytest -q$", "python3 -m pytest -q -p no:cacheprovider "
                    "tests/test_samples.py", second)
    res = _run(second, checkout, env)
    assert res.returncode == 0, res.stdout[-2000:] + res.stderr[-2000:]
    res = _run("luxkit --help", elsewhere, env)
    assert res.returncode == 0 and "illuminance" in res.stdout, res.stderr[-2000:]
    # from another folder, with the editable install (not the office again: a new
    # install path compiles the kernels again, 30-60 s on the CI machine)
    sample = checkout / "data" / "scenes" / "luminaires" / "downlight.ies"
    res = _run(f"luxkit info {sample} --json", elsewhere, env)
    assert res.returncode == 0, res.stderr[-2000:]
    doc = json.loads(res.stdout)
    assert doc["total_flux_lm"] > 0 and Path(doc["file"]).name == "downlight.ies"
    # the editable install is the one in use, not a stale copy in site-packages
    res = _run("python3 -c 'import luxkit; print(luxkit.__file__)'", elsewhere, env)
    assert Path(res.stdout.strip()).resolve() == (checkout / "luxkit" / "__init__.py").resolve()
