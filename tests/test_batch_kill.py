"""Kill a batch convert at random points (issue 10): inputs unchanged, outputs complete.

``luxkit convert IN OUT --to ldt`` runs in a subprocess and gets SIGKILL at 10 random
moments of its batch, always over the same OUT folder (so later batches also replace
earlier outputs). After every kill: every input is unchanged byte for byte, every
visible file in OUT is byte-identical to the output of an uninterrupted run, and every
other file there is a luxkit temporary file that no later batch takes. At the end the
leftovers are stale (their writers are dead) and a complete run removes them.
"""

from __future__ import annotations

import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from luxkit._io import is_temp_name
from luxkit.convert import expand_inputs

from conftest import REPO, SAMPLES

KILLS = 10
DRIVER = ("import sys\n"
          "from cli.main import app\n"
          "print('ready', flush=True)\n"
          "app(sys.argv[1:], prog_name='luxkit')\n")

pytestmark = pytest.mark.skipif(not (SAMPLES / "floodlight.ies").is_file(),
                                reason="sample files not built")


def start(src: Path, out: Path) -> tuple[subprocess.Popen, float]:
    """Start a quiet batch; return it and the time its import finished."""
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-c", DRIVER, "convert", str(src), str(out),
                             "--to", "ldt", "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True, env=env)
    assert proc.stdout.readline().strip() == "ready"
    return proc, time.monotonic()


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def test_killed_batches_leave_inputs_intact_and_outputs_complete(tmp_path):
    src = tmp_path / "in"
    src.mkdir()
    for k in range(3):   # 24 inputs of every sample kind (the floodlight output is 230 kB)
        for f in sorted(SAMPLES.glob("*.ies")) + sorted(SAMPLES.glob("*.ldt")):
            shutil.copy(f, src / f"{k}_{f.stem}_{f.suffix[1:]}{f.suffix}")
    inputs = snapshot(src)

    ref = tmp_path / "ref"
    proc, t0 = start(src, ref)
    proc.communicate(timeout=60)
    batch_s = time.monotonic() - t0
    assert proc.returncode == 0
    expected = snapshot(ref)
    assert len(expected) == len(inputs)

    out = tmp_path / "out"
    rng = random.Random(int(os.environ.get("LUXKIT_KILL_SEED", "20240610")))
    leftovers: set[str] = set()
    for _ in range(KILLS):
        proc, t0 = start(src, out)
        time.sleep(max(0.0, t0 + rng.uniform(0.0, batch_s) - time.monotonic()))
        proc.send_signal(signal.SIGKILL)
        proc.communicate(timeout=60)
        assert snapshot(src) == inputs
        if not out.exists():
            continue
        visible = {n: b for n, b in snapshot(out).items() if not n.startswith(".")}
        hidden = [n for n in os.listdir(out) if n.startswith(".")]
        assert visible == {n: expected[n] for n in visible}     # complete, or absent
        assert all(is_temp_name(n) for n in hidden), hidden
        later = expand_inputs(out) + expand_inputs(f"{out}/*") + expand_inputs(f"{out}/.*")
        assert not [p for p in later if is_temp_name(p)]        # no later batch takes them
        leftovers.update(hidden)

    for p in out.glob(".*"):           # a while later: every writer of those files is dead
        os.utime(p, (time.time() - 60,) * 2)
    proc, _ = start(src, out)
    proc.communicate(timeout=60)
    assert proc.returncode == 0
    assert snapshot(out) == expected   # and the leftovers of the killed runs are gone
    assert snapshot(src) == inputs
    print(f"{KILLS} kills over a {batch_s:.2f} s batch left {len(leftovers)} temporary file(s)")
