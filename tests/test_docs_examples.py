"""Every example of the guides runs and what it prints is checked (issue 32).

The pages ``docs/*.md``, ``docs/guides/*.md`` and ``docs/concepts/*.md`` hold two kinds of
example, and each page's examples run here in a temporary folder in which ``data/`` is the
repository's ``data/`` (so ``data/ies_samples/...`` and ``data/scenes/...`` resolve and
whatever an example writes lands in the temporary folder):

- a ```` ```python ```` block is a doctest (``>>>`` lines and the output they print); the
  blocks of a page share one namespace, in page order, and a python block without ``>>>``
  fails (nothing of it would be checked);
- a shell example (an indented block or a ```` ```sh ````/```` ```console ```` block whose
  lines start with ``luxkit``, ``$ luxkit`` or ``cat ... | luxkit``) runs each ``luxkit``
  line through the typer app (typer's ``CliRunner``, from this checkout) and must exit 0, or
  the status :data:`EXIT_STATUS` gives; where the block shows output (a ``$``-prompted
  command followed by lines without the prompt) the output is compared, doctest-style
  (``...`` matches anything, runs of white space are equal); a ``$ cat > FILE <<EOF``
  line writes the here-document that follows it to FILE.

An example that cannot run here is listed in :data:`NOT_RUN` with the reason, and the list
is checked against the pages, so an entry cannot outlive its example.
"""

from __future__ import annotations

import doctest
import glob
import io
import os
import re
import shlex
import warnings
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
PAGES = sorted(str(p.relative_to(DOCS)) for pattern in ("*.md", "guides/*.md", "concepts/*.md")
               for p in DOCS.glob(pattern))

#: Examples that are not run: (page, the example's first line as the page has it) -> why.
#: Only the two install commands: every other example runs (the Dask one on a cluster in
#: this process, the interpolation on files the page makes first).
NOT_RUN = {
    ("getting-started.md", "python3 -m venv .venv && . .venv/bin/activate"):
        "installs luxkit into a new virtual environment (the test runs this checkout)",
    ("development.md", 'python3 -m pip install -e ".[docs]"'):
        "installs packages and builds the docs (the build is .ci/run's docs job)",
}

#: Examples that take seconds each (a radiosity solve of the office, a rendered picture, a
#: PDF, a spacing sweep): run only with LUXKIT_DOCS_SLOW=1, as ``.ci/run``'s docs job does.
#: (page, start of the command line) -> seconds measured on the 2-core CI machine.
SLOW = {
    ("getting-started.md", "luxkit illuminance data/scenes/office.toml"): 6,
    ("getting-started.md", "luxkit render data/scenes/office.toml"): 17,
    ("guides/cli-conventions.md", "luxkit render data/scenes/office.toml"): 17,
    ("guides/reports.md", "luxkit report data/ies_samples/streetlight.ies -o sheet.pdf"): 6,
    ("guides/reports.md", "luxkit report data/ies_samples/ "): 20,
    ("guides/reports.md", "luxkit illuminance data/scenes/office.toml --report"): 10,
    ("guides/scenes.md", "luxkit illuminance data/scenes/office.toml "): 5,
    ("guides/viewer.md", "luxkit render data/scenes/office.toml"): 17,
    ("guides/viewer.md", "luxkit illuminance data/scenes/office.toml --view"): 5,
    ("guides/emergency.md", "luxkit emergency-spacing"): 3,
    ("guides/roads.md", "luxkit road data/roads/street.toml --json --csv"): 2,
}
RUN_SLOW = os.environ.get("LUXKIT_DOCS_SLOW") == "1"

#: The exit status an example's text gives it, when not 0: (page, command line) -> status.
EXIT_STATUS: dict[tuple[str, str], int] = {}

DOCTEST_FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
SHELL_LANGUAGES = {"sh", "bash", "console", "shell"}


@dataclass
class Example:
    """One example of a page: ``kind`` "python" or "shell", its first line and its text."""

    page: str
    line: int
    kind: str
    text: str

    @property
    def first_line(self) -> str:
        return self.text.strip().splitlines()[0].strip()


# -- finding the examples ------------------------------------------------------------------

def page_examples(page: str, text: str) -> list[Example]:
    """The python and shell examples of a page's Markdown ``text``, in page order."""
    examples = []
    lines = text.splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        if line.startswith("```"):
            language = line[3:].strip()
            end = next(j for j in range(k + 1, len(lines)) if lines[j].startswith("```"))
            body = "\n".join(lines[k + 1:end]) + "\n"
            if language == "python":
                examples.append(Example(page, k + 2, "python", body))
            elif language in SHELL_LANGUAGES:
                examples.append(Example(page, k + 2, "shell", body))
            k = end + 1
            continue
        if line.startswith("    ") and (k == 0 or not lines[k - 1].strip()):
            end = k
            while end < len(lines) and (lines[end].startswith("    ") or not lines[end].strip()):
                end += 1
            body = "\n".join(row[4:] for row in lines[k:end]).strip("\n") + "\n"
            if re.match(r"(\$ )?(luxkit|cat \S+ \| luxkit)\b", body):
                examples.append(Example(page, k + 1, "shell", body))
            k = end
            continue
        k += 1
    return examples


def all_examples() -> list[Example]:
    """Every example of every page."""
    return [ex for page in PAGES for ex in page_examples(page, (DOCS / page).read_text())]


# -- running them --------------------------------------------------------------------------

def run_python(example: Example, namespace: dict) -> None:
    """Run a python block as a doctest in ``namespace``; fail with the doctest's report."""
    test = doctest.DocTestParser().get_doctest(example.text, namespace, example.page,
                                               example.page, example.line - 1)
    assert test.examples, f"{example.page}:{example.line}: a python block without >>>"
    report = io.StringIO()
    runner = doctest.DocTestRunner(optionflags=DOCTEST_FLAGS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        runner.run(test, out=report.write, clear_globs=False)
    namespace.update(test.globs)
    assert runner.failures == 0, report.getvalue()


def shell_commands(text: str) -> list[tuple[str, str]]:
    """(command line, the output the block shows for it) pairs of a shell block."""
    prompted = any(row.startswith("$ ") for row in text.splitlines())
    joined = re.sub(r"\s*\\\n\s*", " ", text)
    commands: list[tuple[str, str]] = []
    for row in joined.splitlines():
        stripped = row.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if prompted and not row.startswith("$ "):
            command, output = commands[-1]
            commands[-1] = (command, output + row + "\n")
            continue
        commands.append((stripped.removeprefix("$ "), ""))
    return commands


def cli_call(command: str) -> tuple[list[str], bytes | None]:
    """The luxkit arguments and standard input of one shell line (``cat f |``, ``| less``,
    ``&& echo ...`` and ``*`` globs are the only shell it may use)."""
    words = shlex.split(command, comments=True)
    stdin = None
    if words[0] == "cat":
        stdin = Path(words[1]).read_bytes()
        words = words[3:]
    for stop in ("|", "&&"):
        if stop in words:
            words = words[:words.index(stop)]
    assert words[0] == "luxkit", command
    args = []
    for word in words[1:]:
        args.extend(sorted(glob.glob(word)) if "*" in word else [word])
    return args, stdin


def write_here_document(command: str, shown: str) -> bool:
    """Write the file of a ``$ cat > FILE <<EOF`` line (its "output" is the here-document,
    up to the ``EOF`` line); whether the line was one."""
    match = re.fullmatch(r"cat > (\S+) <<'?(\w+)'?", command)
    if match is None:
        return False
    rows = shown.splitlines(keepends=True)
    assert rows and rows[-1].strip() == match[2], f"{command}: no closing {match[2]} line"
    Path(match[1]).write_text("".join(rows[:-1]))
    return True


def skipped(page: str, command: str) -> bool:
    """Whether a command line is not run (:data:`NOT_RUN`, or :data:`SLOW` in a quick run)."""
    line = command.split("  #")[0].strip()
    if (page, line) in NOT_RUN:
        return True
    return not RUN_SLOW and any(p == page and command.startswith(start) for p, start in SLOW)


def run_shell(example: Example) -> None:
    """Run each luxkit line of a shell block; check its exit status and shown output."""
    from typer.testing import CliRunner

    from cli.main import app

    for command, shown in shell_commands(example.text):
        if skipped(example.page, command):
            continue
        if write_here_document(command, shown):
            continue
        args, stdin = cli_call(command)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            result = CliRunner().invoke(app, args, input=stdin)
        where = f"{example.page}:{example.line}: {command}"
        status = EXIT_STATUS.get((example.page, command), 0)
        assert result.exit_code == status, f"{where}\n{result.output}\n{result.exception!r}"
        if shown:
            checker = doctest.OutputChecker()
            assert checker.check_output(shown, result.output, DOCTEST_FLAGS), (
                f"{where}\nshown:\n{shown}\nprinted:\n{result.output}")


def run_page(page: str, text: str) -> int:
    """Run every example of a page that is not in :data:`NOT_RUN`; the number run."""
    namespace: dict = {}
    run = 0
    for example in page_examples(page, text):
        if (page, example.first_line) in NOT_RUN:
            continue
        if example.kind == "python":
            run_python(example, namespace)
        else:
            run_shell(example)
        run += 1
    return run


@pytest.fixture
def in_scratch(tmp_path, monkeypatch):
    """A temporary working folder whose ``data/`` is the repository's."""
    (tmp_path / "data").symlink_to(REPO / "data", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr("webbrowser.open", lambda *a, **k: True)  # luxkit view --open
    return tmp_path


@pytest.mark.parametrize("page", PAGES)
def test_every_example_of_the_page_runs_and_prints_what_the_page_shows(page, in_scratch):
    run_page(page, (DOCS / page).read_text())


def test_the_examples_are_found_and_every_skipped_one_is_on_its_page():
    examples = all_examples()
    kinds = {kind: sum(ex.kind == kind for ex in examples) for kind in ("python", "shell")}
    assert kinds["python"] >= 8 and kinds["shell"] >= 15, kinds
    present = {(ex.page, ex.first_line) for ex in examples}
    present |= {(ex.page, command.split("  #")[0].strip()) for ex in examples
                if ex.kind == "shell" for command, _ in shell_commands(ex.text)}
    assert set(NOT_RUN) <= present, set(NOT_RUN) - present
    for page, start in SLOW:
        assert any(p == page and c.startswith(start) for p, c in present), (page, start)
    assert all(page in PAGES for page, _ in EXIT_STATUS)


def test_a_broken_example_fails(in_scratch):
    """A guide's example that stops working (a renamed function, a wrong printed value, a
    command whose file went away) makes its page's test fail."""
    page = "guides/photometry.md"
    text = (DOCS / page).read_text()
    assert "luxkit.luminous_flux(" in text
    with pytest.raises(AssertionError, match="AttributeError"):
        run_page(page, text.replace("luxkit.luminous_flux(", "luxkit.luminous_flux_lm("))
    shell = "\n    luxkit info data/ies_samples/no-such-file.ies\n"
    with pytest.raises(AssertionError, match="no-such-file"):
        run_page("x.md", shell)
    wrong = "```console\n$ luxkit units 500 lx fc\n46.0 fc\n```\n"
    with pytest.raises(AssertionError, match="shown:"):
        run_page("x.md", wrong)
    unclosed = "```console\n$ cat > p.csv <<EOF\n0,0,0,0,0,1\n```\n"
    with pytest.raises(AssertionError, match="no closing EOF"):
        run_page("x.md", unclosed)
