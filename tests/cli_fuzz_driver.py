"""Run luxkit's CLI over fuzzed photometric files under resource limits (used by test_fuzz_cli).

    python tests/cli_fuzz_driver.py CASES_DIR OUT_DIR

For every file in CASES_DIR it runs ``info``, ``info --lenient --json`` and
``convert`` to both formats through the typer app in this process, each with a
10 s alarm, and prints one JSON object: how many runs, the slowest run's
seconds, the peak RSS in MB, and every run that ended in anything but exit 0/1
with luxkit's one-line error (a traceback, another exit code, a hang).
"""

from __future__ import annotations

import json
import resource
import signal
import sys
import time
import traceback
from pathlib import Path

LIMIT_S = 10


class _Hang(BaseException):  # not caught by CliRunner
    pass


def _alarm(signum, frame):
    raise _Hang()


def _commands(case: Path, out_dir: Path) -> list[list[str]]:
    stem = out_dir / case.name.replace(".", "_")
    return [["info", str(case)],
            ["info", str(case), "--lenient", "--json"],
            ["convert", str(case), str(stem) + ".ldt", "--lenient"],
            ["convert", str(case), str(stem) + ".ies", "--lenient"]]


def main(cases_dir: str, out_dir: str) -> None:
    from typer.testing import CliRunner

    from cli.main import app

    runner = CliRunner()
    signal.signal(signal.SIGALRM, _alarm)
    out = Path(out_dir)
    problems, runs, slowest = [], 0, 0.0
    for case in sorted(Path(cases_dir).iterdir()):
        for args in _commands(case, out):
            start = time.perf_counter()
            signal.alarm(LIMIT_S)
            try:
                res = runner.invoke(app, args)
            except _Hang:
                problems.append({"args": args, "problem": f"over {LIMIT_S} s"})
                continue
            finally:
                signal.alarm(0)
            slowest = max(slowest, time.perf_counter() - start)
            runs += 1
            text = res.output  # stdout and stderr interleaved (click 8.2)
            exc = res.exception
            if exc is not None and not isinstance(exc, SystemExit):
                problems.append({"args": args, "problem": "".join(
                    traceback.format_exception(type(exc), exc, exc.__traceback__))[-800:]})
            elif res.exit_code not in (0, 1) or "Traceback" in text:
                problems.append({"args": args, "problem": f"exit {res.exit_code}: {text[-400:]}"})
            elif res.exit_code == 1 and "luxkit: error:" not in text:
                problems.append({"args": args, "problem": f"exit 1 without an error line: "
                                                          f"{text[-400:]}"})
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps({"runs": runs, "slowest_s": slowest, "max_rss_mb": rss_mb,
                      "problems": problems}))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
