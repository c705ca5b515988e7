"""Datasheets (luxkit.report, ``luxkit report``): the PDF and HTML a user gets, checked as such.

The PDF is rendered to PNG with poppler's pdftoppm (each page must show something), its
text is read back with pdftotext (every word inside the page, the key figures, zonal
lumens, UGR and intensity tables equal to what ``luxkit info --json`` / ``luxkit ugr
--json`` print for the same file, the footer on every page); the matplotlib pages are
also checked with unhinted text metrics (every text inside the margins). The HTML is
opened in headless Chromium over the DevTools protocol (``--remote-debugging-pipe``,
no extra package): no console error, no request besides the file itself, a non-blank
screenshot, no sideways scrolling on a 390 px phone. Tests that need pdftoppm/pdftotext
or Chromium skip when those are not installed (``.ci/run`` installs them).
"""

from __future__ import annotations

import base64
import hashlib
import html.parser
import json
import math
import re
import shutil
import signal
import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luxkit
from cli.main import app
from luxkit import Distribution, InputError

from luxkit.report import datasheet as REPORT  # ``luxkit.report`` is the function
from luxkit.report import pdf as _report_pdf

SAMPLES = Path(__file__).resolve().parents[1] / "data" / "ies_samples"
POPPLER = shutil.which("pdftoppm") and shutil.which("pdftotext")
needs_poppler = pytest.mark.skipif(not POPPLER, reason="poppler-utils (pdftoppm, pdftotext) "
                                                      "not installed")
from _chromium import needs_chromium, non_blank_fraction  # noqa: E402
from _chromium import DevTools as _DevTools, chromium_args as _chromium_args  # noqa: E402
from _chromium import open_tab  # noqa: E402

runner = CliRunner()


def cli(*args) -> str:
    res = runner.invoke(app, [str(a) for a in args])
    assert res.exit_code == 0, res.output
    return res.stdout


def info_json(path, *extra) -> dict:
    return json.loads(cli("info", path, "--json", *extra))


# -- the sheets under test (made once) -------------------------------------------

@pytest.fixture(scope="module")
def sheets(tmp_path_factory):
    """street light: PDF A4 SI and HTML; office EULUMDAT: PDF Letter, imperial, --lumens."""
    out = tmp_path_factory.mktemp("sheets")
    made = {
        "street_pdf": (SAMPLES / "streetlight.ies", out / "street.pdf", ()),
        "street_html": (SAMPLES / "streetlight.ies", out / "street.html", ()),
        "office_pdf": (SAMPLES / "office.ldt", out / "office.pdf",
                       ("--paper", "letter", "--units", "imperial", "--lumens", "4000")),
    }
    for src, dst, extra in made.values():
        cli("report", src, "-o", dst, *extra)
    return {k: v for k, v in made.items()}


def pdf_words(path) -> list[list[tuple[float, float, float, float, str]]]:
    """Per page, the words pdftotext finds with their boxes (points, y down)."""
    out = subprocess.run(["pdftotext", "-bbox", str(path), "-"], capture_output=True,
                         text=True, check=True).stdout
    pages = []
    for chunk in out.split("<page ")[1:]:
        words = [(float(a), float(b), float(c), float(d), html.unescape(w)) for a, b, c, d, w in
                 re.findall(r'xMin="([-\d.]+)" yMin="([-\d.]+)" xMax="([-\d.]+)" '
                            r'yMax="([-\d.]+)">(.*?)</word>', chunk)]
        size = re.match(r'width="([\d.]+)" height="([\d.]+)"', chunk)
        pages.append((float(size[1]), float(size[2]), words))
    return pages


def pdf_text(path, page: int | None = None) -> list[str]:
    """The text of each page in reading layout (pdftotext -layout)."""
    args = ["pdftotext", "-layout"] + (["-f", str(page), "-l", str(page)] if page else [])
    out = subprocess.run(args + [str(path), "-"], capture_output=True, text=True,
                         check=True).stdout
    return out.split("\f")[:-1] if page is None else [out]


# -- the figures printed = the figures computed ----------------------------------

def _number(text: str):
    """The first number in ``text`` and half a unit of its last printed digit."""
    m = re.search(r"-?\d+(?:\.(\d+))?", text)
    assert m, f"no number in {text!r}"
    return float(m[0]), 0.5 * 10.0 ** -len(m[1] or "")


def assert_printed(text: str, value: float, what: str, *, scale: float = 1.0) -> None:
    """``text`` prints ``value`` (times ``scale``) correctly rounded."""
    printed, half = _number(text)
    assert abs(printed - value * scale) <= half * (1 + 1e-9) + 1e-9, \
        f"{what}: sheet prints {text!r}, luxkit info gives {value * scale!r}"


def check_key_figures(facts: dict[str, str], info: dict) -> int:
    """Compare a sheet's key figures (label -> printed text) with ``info --json``."""
    checks = 0
    assert_printed(facts["luminaire flux"], info["total_flux_lm"], "flux")
    assert_printed(facts["maximum intensity"], info["max_intensity_cd"], "max intensity")
    if info["lamp_flux_lm"] is not None:
        assert_printed(facts["lamp flux"], info["lamp_flux_lm"], "lamp flux")
    if info["efficacy_lm_per_w"] is not None:
        assert_printed(facts["efficacy"], info["efficacy_lm_per_w"], "efficacy")
        assert_printed(facts["input power"], info["input_watts"], "watts")
    lor, dlor, ulor = (t.strip() for t in facts["LOR / DLOR / ULOR"].split("/"))
    for text, key in ((lor, "lor"), (dlor, "dlor"), (ulor, "ulor")):
        assert_printed(text, info[key], key, scale=100.0)
    checks += 8
    for plane, angles in info["beam_angles"].items():
        label = f"beam / field {plane}"
        if label not in facts:
            continue
        beam, fld = facts[label].split("/")
        assert_printed(beam, angles["beam_deg"], f"beam {plane}")
        assert_printed(fld, angles["field_deg"], f"field {plane}")
        checks += 2
    assert checks >= 10, "no beam angle row matched a plane of luxkit info"
    assert facts["CIE flux code"] == info["cie_flux_code"]
    assert facts["BUG rating"] == info["bug_rating"]
    assert facts["IES cutoff class"] == info["cutoff_class"]
    sc = dict(re.findall(r"([\w-]+) ([\d.]+)", facts["spacing criterion"]))
    assert set(sc) == {k for k, v in info["spacing_criterion"].items() if v is not None}
    for k, v in sc.items():
        assert_printed(v, info["spacing_criterion"][k], f"SC {k}")
    return checks


KEY_LABELS = ("luminaire flux", "lamp flux", "maximum intensity", "input power", "efficacy",
              "LOR / DLOR / ULOR", "downward flux fraction", "beam / field C0-C180",
              "beam / field C90-C270", "beam / field all planes", "CIE flux code",
              "BUG rating", "IES cutoff class", "spacing criterion")


def facts_from_layout_text(page: str) -> dict[str, str]:
    """Key figures from pdftotext -layout: the label, spaces, the value; a value that
    wraps continues on the next line in the value's column with nothing under the label."""
    facts = {}
    lines = page.splitlines()
    for i, line in enumerate(lines):
        for label in KEY_LABELS:
            m = re.search(re.escape(label) + r"\s{2,}(\S.*?)(\s{2,}|$)", line)
            if not m:
                continue
            value, lcol, vcol = m[1].strip(), m.start(), m.start(1)
            for nxt in lines[i + 1:]:
                if nxt[lcol:vcol].strip() or len(nxt) <= vcol or nxt[vcol] == " ":
                    break
                value += " " + re.split(r"\s{2,}", nxt[vcol:].strip())[0]
            facts[label] = value
    return facts


@needs_poppler
def test_pdf_key_figures_match_info_json(sheets):
    src, pdf, _ = sheets["street_pdf"]
    facts = facts_from_layout_text(pdf_text(pdf, 1)[0])
    assert check_key_figures(facts, info_json(src)) >= 12


@needs_poppler
def test_pdf_key_figures_match_info_json_with_lumens(sheets):
    src, pdf, _ = sheets["office_pdf"]
    info = info_json(src, "--lumens", "4000")
    facts = facts_from_layout_text(pdf_text(pdf, 1)[0])
    check_key_figures(facts, info)
    assert facts["luminaire flux"] == "4000.0 lm"


@needs_poppler
def test_pdf_zonal_and_ugr_tables_match_the_cli(sheets):
    src, pdf, _ = sheets["street_pdf"]
    info = info_json(src)
    ugr = json.loads(cli("ugr", src, "--json"))
    text = "\n".join(pdf_text(pdf))
    zonal = dict(re.findall(r"^\s*(\d+-\d+)\u00b0\s+([\d.]+)", text, flags=re.M))
    zonal.update(re.findall(r"\s(\d+-\d+)\u00b0\s+([\d.]+)\s+[\d.]+\s+[\d.]+\s*$", text,
                            flags=re.M))
    assert set(info["zonal_lumens"]) <= set(zonal)
    for k, v in info["zonal_lumens"].items():
        assert_printed(zonal[k], v, f"zone {k}")
    rooms = {f"{x}H x {y}H": row for (x, y), row in zip(ugr["rooms"], ugr["table"])}
    found = 0
    for line in text.splitlines():
        m = re.match(r"\s*(\d+H x \d+H)\s+(.*)$", line)
        if m and m[1] in rooms:
            cells = re.findall(r"< 10|n/a|[\d.]+", m[2])
            assert len(cells) == 10
            for cell, v in zip(cells, rooms[m[1]]):
                # the sheet rounds the exact UGR to 0.1, the JSON to 0.01
                if isinstance(v, float):
                    assert abs(float(cell) - v) <= 0.055 + 1e-9, (m[1], cell, v)
                else:
                    assert cell == ("n/a" if v is None else v), (m[1], cell, v)
            found += 1
    assert found == 19


@needs_poppler
def test_pdf_intensity_table_is_paged_and_complete(sheets):
    """Every stored candela value, on column groups and pages that repeat the row names."""
    src, pdf, _ = sheets["street_pdf"]
    dist = luxkit.read(src)
    pages = [p for p in pdf_text(pdf) if "Intensity table" in p]
    rows: dict[str, list[str]] = {}
    headers: list[str] = []
    for page in pages:
        for line in page.splitlines():
            cells = line.split()
            if cells and cells[0] == "\u03b3\\C":
                headers += cells[1:]
            elif cells and re.fullmatch(r"\d+(\.\d+)?\u00b0", cells[0]) and \
                    all(re.fullmatch(r"[\d.]+", c) for c in cells[1:]) and len(cells) > 5:
                rows.setdefault(cells[0], []).extend(cells[1:])
    assert headers == [f"{h:g}\u00b0" for h in dist.h_stored_deg]
    assert list(rows) == [f"{v:g}\u00b0" for v in dist.v_stored_deg]
    expected = dist.stored_cd
    for k, cells in enumerate(rows.values()):
        assert cells == [REPORT._cd_text(x) for x in expected[:, k]]
    assert len(pages) >= 1 and sum("Intensity table" in p for p in pdf_text(pdf)) >= 1


# -- the pages ---------------------------------------------------------------------

@needs_poppler
@pytest.mark.parametrize("key, paper", [("street_pdf", "a4"), ("office_pdf", "letter")])
def test_pdf_pages_are_drawn_inside_the_paper(sheets, key, paper, tmp_path):
    src, pdf, _ = sheets[key]
    w_pt, h_pt = REPORT.PAPER_SIZES[paper]
    subprocess.run(["pdftoppm", "-r", "30", "-png", str(pdf), str(tmp_path / "p")], check=True)
    pngs = sorted(tmp_path.glob("p-*.png"))
    pages = pdf_words(pdf)
    assert len(pngs) == len(pages) >= 5
    for png in pngs:
        assert non_blank_fraction(png.read_bytes()) > 0.01, f"{png.name} is blank"
    digest = hashlib.sha256(src.read_bytes()).hexdigest()
    clear = 18.0  # 6.35 mm: more than the unprintable edge of office printers
    for k, (w, h, words) in enumerate(pages, 1):
        assert (round(w, 1), round(h, 1)) == (round(w_pt, 1), round(h_pt, 1))
        assert len(words) > 20, f"page {k} has almost no text"
        for x0, y0, x1, y1, word in words:
            assert clear <= x0 and x1 <= w - clear and clear <= y0 and y1 <= h - clear, \
                f"page {k}: {word!r} at ({x0:.1f}, {y0:.1f})-({x1:.1f}, {y1:.1f}) pt is " \
                f"within {clear} pt of the edge of a {w:.0f} x {h:.0f} pt page"
        text = " ".join(wd for *_, wd in words)
        assert src.name in text and digest in text and f"luxkit {luxkit.__version__}" in text, \
            f"page {k} lacks the footer"
        assert f"page {k} / {len(pages)}" in text


def drawn_texts(fig):
    """The Text artists Agg actually draws (not, e.g., tick labels outside the view)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    renderer = canvas.get_renderer()
    drawn = {}
    draw_text = renderer.draw_text

    def record(gc, x, y, s, prop, angle, ismath=False, mtext=None):
        if mtext is not None and s.strip():
            drawn[id(mtext)] = mtext
        return draw_text(gc, x, y, s, prop, angle, ismath, mtext)

    renderer.draw_text = record
    canvas.draw()
    return list(drawn.values()), renderer


@pytest.mark.parametrize("name", ["office.ies", "floodlight.ies"])
def test_page_text_stays_inside_the_margins(name):
    """Every text drawn on every page (unhinted metrics, as in the PDF) inside the margins."""
    import matplotlib

    doc = REPORT.sheet(luxkit.read(SAMPLES / name))
    with matplotlib.rc_context({"text.hinting": "none"}):
        figures = _report_pdf.pages(doc, "a4")
        n = 0
        for k, fig in enumerate(figures, 1):
            texts, renderer = drawn_texts(fig)
            n += len(texts)
            w, h = fig.bbox.width * 72 / fig.dpi, fig.bbox.height * 72 / fig.dpi
            for t in texts:
                bb = t.get_window_extent(renderer).transformed(
                    fig.dpi_scale_trans.inverted())
                x0, x1, y0, y1 = bb.x0 * 72, bb.x1 * 72, bb.y0 * 72, bb.y1 * 72
                side = _report_pdf.MARGIN_X_PT - 0.5
                assert x0 >= side and x1 <= w - side, (k, t.get_text(), x0, w - x1)
                assert h - y1 >= _report_pdf.MARGIN_TOP_PT - 0.5 and y0 >= 14.0, \
                    (k, t.get_text(), h - y1, y0)
        assert len(figures) >= 5 and n > 300


def test_long_texts_wrap_instead_of_running_off_the_page():
    meta = luxkit.Metadata("ies", "LM-63-2002", source="<string>",
                           keywords={"LUMINAIRE": "A" * 30 + " very long luminaire name " * 8,
                                     "MANUFAC": "M" * 150})
    g = np.arange(0.0, 181.0, 5.0)
    d = Distribution.from_arrays(np.arange(0.0, 360.0, 5.0), g,
                                 np.tile(100 + 50 * np.cos(np.radians(g)), (72, 1)), meta=meta)
    doc = REPORT.sheet(d)
    flow = _report_pdf._Flow(doc, REPORT.PAPER_SIZES["letter"])
    flow.title_block()
    for sec in doc.sections:
        flow.section(sec)
    for page in flow.pages:
        for t in page.fig.texts:
            x = t.get_position()[0]
            width = _report_pdf.text_width_pt(t.get_text(), t.get_fontsize(),
                                              t.get_fontweight() == "bold")
            left = x - (width if t.get_ha() == "right" else width / 2
                        if t.get_ha() == "center" else 0.0)
            assert left >= _report_pdf.MARGIN_X_PT - 1e-6
            assert left + width <= page.w - _report_pdf.MARGIN_X_PT + 1e-6, t.get_text()
    # 72 C planes x 37 gammas: the intensity table is split into column groups
    titles = [t.get_text() for p in flow.pages for t in p.fig.texts
              if t.get_text().startswith("Intensity table")]
    assert len(titles) >= 4 and any("to 355" in s for s in titles)


@contextmanager
def deadline(seconds: float):
    """Fail (instead of hanging) when the block runs longer than ``seconds``."""
    def expired(signum, frame):
        raise AssertionError(f"took more than {seconds:g} s")

    old = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


#: A 4000-character word of wide and narrow letters (issue 23 item 6: 67 s at 1000).
LONG_WORD = ("WilmAVTo.lumen" * 300)[:4000]


def test_a_4000_character_word_wraps_in_well_under_a_second(monkeypatch):
    """Wrapping measures O(n log n) characters: the old prefix-by-prefix search measured
    millions for this word (> 300 s); every line is as full as the column allows."""
    real = _report_pdf.text_width_pt
    real("x", _report_pdf.BODY_PT)  # matplotlib's font loaded outside the clock
    measured = [0]
    budget = 20 * len(LONG_WORD)

    def counting(text, size, bold=False):
        measured[0] += len(text)
        assert measured[0] <= budget, f"measured more than {budget} characters"
        return real(text, size, bold)

    monkeypatch.setattr(_report_pdf, "text_width_pt", counting)
    width = 300.0
    start = time.process_time()
    lines = _report_pdf.wrap(LONG_WORD, width, _report_pdf.BODY_PT)
    assert time.process_time() - start < 1.0
    assert "".join(lines) == LONG_WORD and len(lines) > 40
    for line, after in zip(lines, lines[1:]):  # fits, and one more character would not
        assert real(line, _report_pdf.BODY_PT) <= width
        assert real(line + after[0], _report_pdf.BODY_PT) > width


def test_fitting_prefix_is_the_longest_prefix_that_fits():
    """Against the definition, every prefix measured, on mixed wide and narrow text."""
    rng = np.random.default_rng(3)
    letters = list("iIlWMm.AVTo ff\u00e9-")
    for case in range(40):
        text = "".join(rng.choice(letters, size=int(rng.integers(1, 50))))
        width, bold = float(rng.uniform(0.0, 200.0)), bool(case % 2)
        fitting = [k for k in range(1, len(text) + 1)
                   if _report_pdf.text_width_pt(text[:k], _report_pdf.BODY_PT, bold) <= width]
        assert _report_pdf.fitting_prefix(text, width, _report_pdf.BODY_PT, bold) == \
            max(fitting, default=1), (text, width)


def _literal_sheet(long_word: str) -> "REPORT.Sheet":
    """A sheet of file-like text: dollars, an undefined TeX command and a long word."""
    facts = REPORT.Facts("Luminaire", (("manufacturer", "Costs $5 and $10"),
                                       ("catalogue", "$\\undefinedcommand{x}$"),
                                       ("long", long_word)))
    table = REPORT.Table("Prices in $", (("item", "$x$"),), (("$a$", "$5"), ("b", "$10")))
    notes = REPORT.Notes("Notes", ("Costs $5 and $10 $\\undefinedcommand{x}$", long_word))
    return REPORT.Sheet("$\\undefinedcommand{x}$ title", "Costs $5 and $10",
                        (REPORT.Section("Text", (facts, table, notes), new_page=False),),
                        "$x$.ies", None, "test")


@needs_poppler
def test_pdf_text_is_drawn_literally_and_long_words_fit(tmp_path):
    """Issue 23 items 12 and 6: "$" is not mathtext (the old code raised on
    \\undefinedcommand and printed "Costs 5and10"); the pieces of a 4000-character
    word lie inside the margins by poppler's own font metrics and fill their lines."""
    with deadline(60.0):
        path = _report_pdf.write_pdf(_literal_sheet(LONG_WORD), tmp_path / "literal.pdf")
    page_text = "\n".join(pdf_text(path))
    assert "Costs $5 and $10" in page_text
    assert page_text.count("$\\undefinedcommand{x}$") >= 3  # title, facts, notes
    assert "Prices in $" in page_text and "$10" in page_text
    pages = pdf_words(path)
    w = pages[0][0]
    words = [word for _w, _h, page_words in pages for word in page_words]
    side = _report_pdf.MARGIN_X_PT - 0.5
    assert all(x0 >= side and x1 <= w - side for x0, _y0, x1, _y1, _t in words)
    pieces = [(x1 - x0, t) for x0, _y0, x1, _y1, t in words if len(t) > 20 and t in LONG_WORD]
    assert "".join(t for _, t in pieces) == LONG_WORD * 2  # facts, then notes, in order
    n_facts = next(k for k in range(len(pieces) + 1)
                   if "".join(t for _, t in pieces[:k]) == LONG_WORD)
    column = w - 2 * _report_pdf.MARGIN_X_PT  # the facts' value column is >= 0.55 of it
    for run in (pieces[:n_facts - 1], pieces[n_facts:-1]):  # all but the last line: full
        assert run and all(width > 0.5 * column for width, _ in run)


@needs_poppler
def test_manufacturer_with_dollars_and_tex_reaches_the_pdf(tmp_path, monkeypatch):
    """The datasheet of a file whose [MANUFAC] is TeX-like text and a 4000-character
    word (the old code raised, and without the TeX ran > 300 s): written whole, the
    pictures left out for time (they draw no file text: the sheet gives them no title)."""
    meta = luxkit.Metadata("ies", "LM-63-2002", source="<string>",
                           keywords={"MANUFAC": "$\\undefinedcommand{x}$ Costs $5 and $10 "
                                                + LONG_WORD})
    g = np.arange(0.0, 181.0, 5.0)
    d = Distribution.from_arrays([0.0], g, [100 + 50 * np.cos(np.radians(g))], meta=meta)
    monkeypatch.setattr(_report_pdf._Page, "draw_pictures", lambda page: None)
    with deadline(60.0):
        path = REPORT.report(d, tmp_path / "dollar.pdf")
    text = "\n".join(pdf_text(path))
    assert text.count("$\\undefinedcommand{x}$ Costs $5 and $10") >= 2  # subtitle, notes
    for w, _h, words in pdf_words(path):
        side = _report_pdf.MARGIN_X_PT - 0.5
        assert all(x0 >= side and x1 <= w - side for x0, _y0, x1, _y1, _t in words)


# -- content ----------------------------------------------------------------------

def test_cone_follows_inverse_square_and_beam_angle():
    dist = luxkit.read(SAMPLES / "downlight.ies")
    info = info_json(SAMPLES / "downlight.ies")
    rows = REPORT.cone_rows(dist, [1.0, 2.5, 10.0])
    axis_cd = float(dist.intensity(0.0, 0.0))
    beam = info["beam_angles"]["C0-C180"]["beam_deg"]
    for r in rows:
        assert r.illuminance_lx == pytest.approx(axis_cd / r.distance_m ** 2, rel=1e-9)
        assert r.diameter_m[0] == pytest.approx(
            2 * r.distance_m * math.tan(math.radians(beam / 2)), rel=1e-9)
    # and the sheet prints those rows, 1..10 m
    doc = REPORT.sheet(dist)
    table = next(b for s in doc.sections for b in s.blocks
                 if isinstance(b, REPORT.Table) and b.title.startswith("Cone"))
    assert [r[0] for r in table.rows] == [str(d) for d in range(1, 11)]
    for d, row in enumerate(table.rows, 1):
        assert_printed(row[-1], axis_cd / d ** 2, f"E at {d} m")
        assert_printed(row[1], 2 * d * math.tan(math.radians(beam / 2)), f"diameter {d} m")


def test_cone_of_an_uplight_points_up_with_the_upward_beam():
    # cos^4 about the zenith, 1000 cd up, nothing below the horizontal: on the upward axis
    # E = 1000 / d^2, the IES beam angle is 2 acos(0.5^(1/4)) = 65.53 deg
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    g = np.arange(0.0, 181.0, 1.0)
    up = Distribution.from_arrays(
        [0.0], g, [np.where(g > 90, 1000 * np.abs(np.cos(np.radians(g))) ** 4, 0.0)])
    half = math.acos(0.5 ** 0.25)
    assert REPORT.cone_axis(up).tolist() == [0.0, 0.0, 1.0]
    for r in REPORT.cone_rows(up, [1.0, 2.5, 10.0]):
        assert r.illuminance_lx == pytest.approx(1000 / r.distance_m ** 2, rel=1e-9)
        assert r.diameter_m[0] == pytest.approx(2 * r.distance_m * math.tan(half), rel=1e-4)
    doc = REPORT.sheet(up)
    blocks = [b for sec in doc.sections for b in sec.blocks]
    table = next(b for b in blocks if isinstance(b, REPORT.Table) and b.title.startswith("Cone"))
    assert table.title == "Cone along the upward axis"
    for d, row in enumerate(table.rows, 1):
        assert_printed(row[-1], 1000 / d ** 2, f"E at {d} m")
        assert_printed(row[1], 2 * d * math.tan(half), f"diameter {d} m")
    pic = next(b for b in blocks if isinstance(b, REPORT.Picture) and b.title.startswith("Cone"))
    fig = Figure()
    pic.draw(fig)
    ax = fig.axes[0]
    lo, hi = ax.get_ylim()
    assert lo < 0 < hi  # distance grows upwards: the luminaire at the bottom, the cone above
    assert [line.get_marker() for line in ax.lines if line.get_marker() not in ("None", None)] \
        == ["^"]


def test_imperial_sheet_uses_feet_and_footcandles():
    dist = luxkit.read(SAMPLES / "downlight.ldt")
    doc = REPORT.sheet(dist, units="imperial")
    blocks = [b for s in doc.sections for b in s.blocks]
    cone = next(b for b in blocks if isinstance(b, REPORT.Table) and b.title.startswith("Cone"))
    assert cone.header[0][0] == "distance (ft)" and cone.header[0][-1] == "E axis (fc)"
    axis_cd = float(dist.intensity(0.0, 0.0))
    for row in cone.rows:
        d_m = float(row[0]) * 0.3048
        assert_printed(row[-1], axis_cd / d_m ** 2 * 0.3048 ** 2, f"E at {row[0]} ft")
    iso = next(b for b in blocks if isinstance(b, REPORT.Picture) and "Isolux" in b.title)
    assert "10 ft below" in iso.title and "(fc)" in iso.title
    facts = dict(blocks[0].rows)
    assert facts["luminous opening"].endswith(" in")


def test_a_file_without_luminous_area_says_what_is_not_shown():
    g = np.arange(0.0, 91.0, 5.0)
    d = Distribution.from_arrays([0.0], g, [1000 * np.cos(np.radians(g)) ** 2])
    doc = REPORT.sheet(d)
    titles = [b.title for s in doc.sections for b in s.blocks]
    assert not any(t.startswith("UGR") or t.startswith("Luminance") for t in titles)
    notes = next(b for b in doc.sections[-1].blocks if b.title == "Not shown").lines
    assert any(n.startswith("UGR table: not shown") and "luminous" in n for n in notes)
    assert any(n.startswith("luminance table: not shown") for n in notes)
    assert doc.sha256 is None and "not read from a file" in doc.footer


def test_isolux_of_uplights_is_above_and_of_dark_files_left_out():
    g = np.arange(0.0, 181.0, 5.0)
    up = Distribution.from_arrays([0.0], g, [np.where(g > 90, 500 * np.abs(np.cos(np.radians(g))),
                                                      0.0)])
    dark = Distribution.from_arrays([0.0], g, [np.zeros_like(g)])

    def isolux_titles(doc):
        return [b.title for s in doc.sections for b in s.blocks
                if isinstance(b, REPORT.Picture) and "Isolux" in b.title]

    assert isolux_titles(REPORT.sheet(up)) == ["Isolux diagram, plane 3 m above the luminaire (lx)"]
    doc = REPORT.sheet(dark)
    assert isolux_titles(doc) == []
    notes = next(b for b in doc.sections[-1].blocks if b.title == "Not shown").lines
    assert "isolux diagram: not shown (no light reaches the plane 3 m below the luminaire)" in notes


@pytest.mark.parametrize("leak, cell", [(1e-3, "< 10"), (0.0, "n/a")])
def test_sheet_ugr_of_uplights_is_below_scale_or_not_applicable(leak, cell):
    # the CIE 117 formula gives -34..-25 (leak) or -inf (none): the sheet says "< 10" / "n/a"
    from test_glare import _uplight

    doc = REPORT.sheet(_uplight(leak))
    ugr = next(b for s in doc.sections for b in s.blocks
               if isinstance(b, REPORT.Table) and b.title.startswith("UGR"))
    assert {c for row in ugr.rows for c in row[1:]} == {cell}
    assert f" {cell}: " in ugr.note


def test_sheet_says_the_ballast_factor_and_can_leave_it_out(tmp_path):
    # 100 cd everywhere, BF 1.06, 30 W: LM-63 gives 1.06 x 400 pi lm; without it 400 pi lm
    from test_cli_info import BALLAST_IES

    src = tmp_path / "bf.ies"
    src.write_text(BALLAST_IES)
    dist = luxkit.read(src)
    for ballast, factor, row in ((True, 1.06, "1.06 applied: flux, intensities and efficacy "
                                              "include it"),
                                 (False, 1.0, "1.06 in the file, not applied (--no-ballast)")):
        doc = REPORT.sheet(dist.with_ballast(ballast))
        facts = dict(doc.sections[0].blocks[1].rows)
        assert facts["ballast factor"] == row
        assert_printed(facts["luminaire flux"], factor * 400 * math.pi, "flux")
        assert_printed(facts["efficacy"], factor * 400 * math.pi / 30, "efficacy")
        assert_printed(facts["maximum intensity"], 100 * factor, "max intensity")
    out = tmp_path / "sheets"
    res = runner.invoke(app, ["report", str(tmp_path), "-o", str(out), "--format", "html",
                              "--no-ballast"])
    assert res.exit_code == 0, res.output
    page = html.unescape(re.sub(r"<[^>]+>", " ", (out / "bf.html").read_text()))
    assert "not applied (--no-ballast)" in page and "1256.6 lm" in page
    plain = REPORT.sheet(luxkit.read(SAMPLES / "downlight.ies"))
    assert "ballast factor" not in dict(plain.sections[0].blocks[1].rows)


def test_outdoor_sheet_shows_the_ies_classification():
    street = REPORT.sheet(luxkit.read(SAMPLES / "streetlight.ies"))
    down = REPORT.sheet(luxkit.read(SAMPLES / "downlight.ies"))
    rows = dict(street.sections[0].blocks[1].rows)
    got = luxkit.photometry.ies_classification(luxkit.read(SAMPLES / "streetlight.ies"))
    assert rows["IES type / throw"] == f"Type {got.ies_type} / {got.throw}"
    assert "IES type / throw" not in dict(down.sections[0].blocks[1].rows)  # indoor: not shown
    assert not any("IES lateral type" in line for b in street.sections[-1].blocks
                   for line in getattr(b, "lines", ()))
    iso = next(b for s in street.sections for b in s.blocks
               if isinstance(b, REPORT.Picture) and "Isolux" in b.title)
    assert "8 m below" in iso.title


def test_reader_warnings_are_on_the_sheet(tmp_path):
    text = (SAMPLES / "downlight.ies").read_text().replace("[MANUFAC]", "[MANUFAC]  ", 1)
    bad = tmp_path / "odd.ies"
    # a keyword line with no closing bracket is a repair in lenient mode
    bad.write_text(text.replace("[LUMCAT]", "[LUMCAT", 1))
    dist = luxkit.read(bad, strict=False)
    assert dist.warnings, "the fixture should give a reader warning"
    doc = REPORT.sheet(dist)
    lines = next(b for b in doc.sections[-1].blocks if b.title == "Reader warnings").lines
    assert [str(w) for w in dist.warnings] == list(lines)


# -- HTML ---------------------------------------------------------------------------

class _Facts(html.parser.HTMLParser):
    """th/td pairs of the sheet's fact tables, and every tag's attributes."""

    def __init__(self):
        super().__init__()
        self.facts, self.attrs, self._cell, self._row = {}, [], None, []

    def handle_starttag(self, tag, attrs):
        self.attrs.append((tag, dict(attrs)))
        if tag in ("th", "td"):
            self._cell = []
        if tag == "tr":
            self._row = []

    def handle_endtag(self, tag):
        if tag in ("th", "td") and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        if tag == "tr" and len(self._row) == 2:
            self.facts.setdefault(self._row[0], self._row[1])

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def test_html_figures_match_info_json_and_need_nothing_else(sheets):
    src, page, _ = sheets["street_html"]
    text = page.read_text(encoding="utf-8")
    parser = _Facts()
    parser.feed(text)
    check_key_figures(parser.facts, info_json(src))
    tags = {t for t, _ in parser.attrs}
    assert not tags & {"script", "link", "img", "iframe", "object", "embed"}
    for tag, attrs in parser.attrs:
        assert "src" not in attrs, tag
        href = attrs.get("href") or attrs.get("xlink:href")
        assert href is None or href.startswith("#"), (tag, href)
    assert not re.search(r"url\((?!#)", text) and "@import" not in text
    assert text.count("<svg") == 4  # polar, cartesian, cone, isolux
    assert hashlib.sha256(src.read_bytes()).hexdigest() in text
    assert '<meta name="viewport"' in text


def _open_on_a_phone(tools: _DevTools, url: str) -> str:
    """A tab 390 px wide (a phone) showing ``url``; returns its session id."""
    return open_tab(tools, url, width=390, height=844, mobile=True)


def _page_widths(tools: _DevTools, session: str) -> list:
    """[scroll width, window width, number of pictures] of the page shown."""
    return tools.send("Runtime.evaluate", {
        "expression": "[document.documentElement.scrollWidth, innerWidth, "
                      "document.querySelectorAll('svg').length]",
        "returnByValue": True}, session=session)["result"]["value"]


@needs_chromium
def test_html_long_words_wrap_on_a_phone(tmp_path, monkeypatch):
    """A 4000-character [MANUFAC] word breaks inside the page (the subtitle ran 13,800 px
    wide), and "$" text is kept as written; pictures stubbed (they hold no file text)."""
    meta = luxkit.Metadata("ies", "LM-63-2002", source="<string>",
                           keywords={"MANUFAC": "Costs $5 and $10 " + LONG_WORD})
    g = np.arange(0.0, 181.0, 5.0)
    d = Distribution.from_arrays([0.0], g, [100 + 50 * np.cos(np.radians(g))], meta=meta)
    monkeypatch.setattr(sys.modules["luxkit.report.html"], "svg_text",
                        lambda pic, width_in, salt: '<svg viewBox="0 0 4 3"></svg>')
    page = REPORT.report(d, tmp_path / "long.html")
    assert "Costs $5 and $10 " + LONG_WORD in page.read_text(encoding="utf-8")
    tools = _DevTools(_chromium_args(tmp_path / "profile"))
    try:
        scroll_width, inner_width, _ = _page_widths(tools, _open_on_a_phone(
            tools, page.resolve().as_uri()))
    finally:
        tools.close()
    assert scroll_width <= inner_width == 390, "a long word runs off the page"


@needs_chromium
def test_html_in_headless_chromium(sheets, tmp_path):
    _, page, _ = sheets["street_html"]
    url = page.resolve().as_uri()
    tools = _DevTools(_chromium_args(tmp_path / "profile"))
    try:
        session = _open_on_a_phone(tools, url)
        width = _page_widths(tools, session)
        shot = tools.send("Page.captureScreenshot", {"format": "png"}, session=session)
        tools.send("Runtime.evaluate", {"expression": "1"}, session=session)  # drain events
    finally:
        tools.close()
    requests = [e["params"]["request"]["url"] for e in tools.events
                if e.get("method") == "Network.requestWillBeSent"]
    assert requests == [url], f"the page made other requests: {requests}"
    errors = [e for e in tools.events if e.get("method") == "Runtime.exceptionThrown"
              or (e.get("method") == "Runtime.consoleAPICalled"
                  and e["params"]["type"] in ("error", "warning", "assert"))
              or (e.get("method") == "Log.entryAdded"
                  and e["params"]["entry"]["level"] in ("error", "warning"))]
    assert errors == []
    scroll_width, inner_width, n_svg = width
    assert n_svg == 4
    assert scroll_width <= inner_width == 390, "the page scrolls sideways on a phone"
    png = base64.b64decode(shot["data"])
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert non_blank_fraction(png) > 0.05


# -- CLI and API edges ------------------------------------------------------------

def test_batch_writes_one_sheet_per_file_and_reports_failures(tmp_path):
    src = tmp_path / "in"
    (src / "sub").mkdir(parents=True)
    shutil.copy(SAMPLES / "downlight.ies", src / "downlight.ies")
    shutil.copy(SAMPLES / "downlight.ldt", src / "sub" / "downlight.ldt")
    (src / "broken.ies").write_text("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3\n")
    out = tmp_path / "sheets"
    res = runner.invoke(app, ["report", str(src), "-o", str(out), "--format", "html"])
    assert res.exit_code == 1
    assert sorted(p.relative_to(out).as_posix() for p in out.rglob("*.html")) == \
        ["downlight.html", "sub/downlight.html"]
    assert "broken.ies" in res.stderr and "luxkit: error:" in res.stderr
    assert "2 written, 1 failed" in res.stdout
    assert not list(out.rglob("*broken*"))


def test_report_refuses_what_it_cannot_write(tmp_path):
    dist = luxkit.read(SAMPLES / "downlight.ies")
    with pytest.raises(InputError, match=r"\.pdf or \.html"):
        luxkit.report(dist, tmp_path / "sheet.png")
    with pytest.raises(InputError, match="paper must be one of a4, letter"):
        luxkit.report(dist, tmp_path / "sheet.pdf", paper="a3")
    with pytest.raises(InputError, match="units must be one of si, imperial"):
        luxkit.report(dist, tmp_path / "sheet.html", units="metric")
    copy = tmp_path / "x.html"
    shutil.copy(SAMPLES / "downlight.ies", copy)
    with pytest.raises(InputError, match="refusing to overwrite the input file"):
        luxkit.report(luxkit.read(copy), copy)
    assert copy.read_bytes() == (SAMPLES / "downlight.ies").read_bytes()
    res = runner.invoke(app, ["report", str(SAMPLES / "downlight.ies"), "-o",
                              str(tmp_path / "a.txt")])
    assert res.exit_code == 2
    assert not list(tmp_path.glob("*.pdf"))
