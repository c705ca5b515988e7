"""The built docs site has no broken pictures and no raw markup (issue 32).

Reads the HTML of a built site: ``LUXKIT_DOCS_HTML`` (``.ci/run`` points it at the build it
has just made) or ``docs/_build/html``; skips when neither holds a site. Every ``<img>`` of
every page must name a picture file of the site that is not empty, and no page's text outside
code may show MyST or reST roles, fences or directives (``{doc}`...```, ``:func:`...```,
```` ``` ````), the signs of markup that did not render.
"""

from __future__ import annotations

import os
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

REPO = Path(__file__).resolve().parents[1]
SITE = Path(os.environ.get("LUXKIT_DOCS_HTML", REPO / "docs" / "_build" / "html"))
RAW_MARKUP = re.compile(r"\{(doc|ref|func|class|meth|mod|attr|data|option|include)\}`"
                        r"|:(func|class|meth|mod|attr|doc|ref):`|```|^\.\. \w+::", re.M)


class _Page(HTMLParser):
    """The picture sources of a page and its text outside code, pre and script elements."""

    SKIP = {"pre", "code", "script", "style", "textarea", "kbd", "samp"}

    def __init__(self) -> None:
        super().__init__()
        self.images: list[str] = []
        self.text: list[str] = []
        self._skipping = 0

    def handle_starttag(self, tag, attrs):
        if tag == "img":
            self.images.append(dict(attrs).get("src") or "")
        if tag in self.SKIP:
            self._skipping += 1

    def handle_endtag(self, tag):
        if tag in self.SKIP and self._skipping:
            self._skipping -= 1

    def handle_data(self, data):
        if not self._skipping:
            self.text.append(data)


def site_problems(site: Path) -> list[str]:
    """Broken pictures and raw markup of every page of a built site, one line each."""
    problems = []
    for page in sorted(site.rglob("*.html")):
        if "_static" in page.parts or "_sources" in page.parts:
            continue
        parser = _Page()
        parser.feed(page.read_text(errors="replace"))
        name = page.relative_to(site)
        for src in parser.images:
            url = urlsplit(src)
            if url.scheme == "data" or url.scheme in ("http", "https"):
                continue
            target = (page.parent / unquote(url.path)).resolve()
            if not src or not target.is_file() or target.stat().st_size == 0:
                problems.append(f"{name}: broken picture {src!r}")
        match = RAW_MARKUP.search("".join(parser.text))
        if match:
            problems.append(f"{name}: raw markup {match.group(0)!r}")
    return problems


@pytest.fixture(scope="module")
def site():
    if not (SITE / "index.html").is_file():
        pytest.skip(f"no built docs site at {SITE} (build it: python3 -m sphinx -b html docs "
                    "docs/_build/html)")
    return SITE


def test_the_built_site_has_no_broken_picture_and_no_raw_markup(site):
    assert site_problems(site) == []


def test_a_broken_picture_and_raw_markup_are_found(tmp_path):
    (tmp_path / "ok.png").write_bytes(b"\x89PNG")
    (tmp_path / "index.html").write_text(
        '<p>see {doc}`/guides/scenes`</p><pre>{doc}`in code is fine`</pre>'
        '<img src="ok.png"><img src="gone.png"><img src="data:image/png;base64,AA==">')
    assert site_problems(tmp_path) == ["index.html: broken picture 'gone.png'",
                                       "index.html: raw markup '{doc}`'"]
