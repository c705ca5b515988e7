"""The project report (``luxkit illuminance SCENE --report``): the PDF and HTML a client gets.

The sample office is computed once (direct + interreflected) and written as PDF and
HTML. The PDF is read back with poppler (pdftotext finds every surface with its Em,
U0 and requirement; pdftoppm renders every page without a word on stderr); the HTML
is opened in headless Chromium (no console problem, no request but the file, the
same figures as the PDF). The isolux lines of the work-plane plan are checked
against the false colour they are drawn over: along each labelled line the raster's
value is the label's; and the raster at the grid points is the computed illuminance.
"""

from __future__ import annotations

import html.parser
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from _chromium import (DevTools, chromium_args, console_problems, evaluate, needs_chromium,
                       non_blank_fraction, open_tab, requested_urls)
from cli.main import app
from luxkit.report import ProjectReport, project_report, project_sheet
from luxkit.report.plan import draw_plan, isolux_levels, surface_plan, value_table
from luxkit.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
OFFICE = ROOT / "data" / "scenes" / "office.toml"
POPPLER = shutil.which("pdftoppm") and shutil.which("pdftotext")
needs_poppler = pytest.mark.skipif(not POPPLER, reason="poppler-utils not installed")

@pytest.fixture(scope="module")
def office(tmp_path_factory):
    """(scene, result, PDF path, HTML path) of the sample office."""
    out = tmp_path_factory.mktemp("office")
    sc = load_scene(OFFICE)
    result = sc.compute()
    rep = ProjectReport.build(sc, result, date="2025-01-31")
    return sc, result, project_report(rep, out / "office.pdf"), \
        project_report(rep, out / "office.html")


def _columns(line: str) -> list[str]:
    return [c for c in re.split(r"\s{2,}", line.strip()) if c]


def _results_rows(text: str) -> dict[str, list[str]]:
    """The cover's results table from pdftotext -layout: surface -> its columns."""
    rows = {}
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.split()[:2] == ["surface", "kind"])
    for line in lines[start + 1:]:
        cols = _columns(line)
        if len(cols) < 4:   # the note under the table
            break
        rows[cols[0]] = cols
    return rows


def _pdf_text(path: Path) -> list[str]:
    out = subprocess.run(["pdftotext", "-layout", str(path), "-"], capture_output=True,
                         text=True, check=True)
    assert out.stderr == ""
    return out.stdout.split("\f")[:-1]


@needs_poppler
def test_pdf_gives_every_surface_its_em_u0_and_requirement(office):
    sc, result, pdf, _ = office
    pages = _pdf_text(pdf)
    rows = _results_rows(pages[0])
    assert set(rows) == {s.name for s in sc.surfaces} | {"no observer"}
    for st in result.stats:
        cols = rows[st.name]
        # surface, kind, Emin, Em, Emax, U0, Ud, requirement, result (no UGR without observers)
        em, u0 = float(cols[3]), float(cols[5])
        assert abs(em - st.e_avg_lx) <= 0.5 * (10 ** -len(cols[3].partition(".")[2])) + 1e-9
        assert abs(u0 - st.u0) <= 0.005 + 1e-9
    # the scene's requirement (EN 12464-1 ref. 34.2) over the room: its work plane
    assert rows["work plane"][-2:] == ["Em \u2265 500 lx; U0 \u2265 0.60", "FAIL"]
    assert rows["floor"][-2:] == ["-", "-"]
    assert rows["no observer"][1:] == ["UGR, CIE 117", "-", "UGR \u2264 19.0", "open"]
    compliance = pages[0][pages[0].index("Requirements and compliance"):]
    work = result.stats[0]
    assert work.e_avg_lx < 500 <= work.e_avg_lx / 0.9 and work.u0 >= 0.6
    assert re.search(rf"work plane\s+Em\s+\u2265 500 lx\s+{work.e_avg_lx:.0f}\s+FAIL\s+"
                     r"EN 12464-1:2021 Table 34, ref\. no\. 34\.2", compliance)
    assert re.search(rf"work plane\s+U0\s+\u2265 0\.60\s+{work.u0:.2f}\s+pass", compliance)
    body = "\n".join(pages)
    for s in sc.surfaces:  # each surface has its page, titled by its name
        assert f"Surface: {s.name}" in body
    assert "sample office" in pages[0] and "152 W" in pages[0] and "0.8" in pages[0]


@needs_poppler
def test_every_page_renders_in_poppler_without_a_warning(office, tmp_path):
    _, _, pdf, _ = office
    out = subprocess.run(["pdftoppm", "-r", "30", "-png", str(pdf), str(tmp_path / "p")],
                         capture_output=True, text=True)
    assert out.returncode == 0 and out.stderr == ""
    pngs = sorted(tmp_path.glob("p-*.png"))
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True)
    assert info.stderr == ""
    assert len(pngs) == int(re.search(r"Pages:\s+(\d+)", info.stdout)[1]) >= 7
    for png in pngs:
        assert non_blank_fraction(png.read_bytes()) > 0.02, png.name


def _plan_of(sc, result, name: str):
    k = [s.name for s in result.surfaces].index(name)
    return surface_plan(sc, result.surfaces[k], result.lux[k]), result.lux[k]


def test_isolux_lines_lie_where_the_false_colour_has_their_labelled_value(office):
    """Along every labelled isolux line of the work-plane plan, the false colour's data
    (the raster drawn) is the label's value within 2 %; the raster at the grid points
    is the computed illuminance."""
    from matplotlib.figure import Figure

    sc, result, _, _ = office
    plan, lux = _plan_of(sc, result, "work plane")
    fig = Figure(figsize=(7.1, 5.0))
    ax = draw_plan(plan, fig)
    fig.draw_without_rendering()
    image = np.ma.filled(ax.images[0].get_array().astype(float), np.nan)
    x0, x1, y0, y1 = ax.images[0].get_extent()
    ny, nx = image.shape

    def colour_at(points):
        i = np.clip(((points[:, 1] - y0) / (y1 - y0) * ny).astype(int), 0, ny - 1)
        j = np.clip(((points[:, 0] - x0) / (x1 - x0) * nx).astype(int), 0, nx - 1)
        return image[i, j]

    labels = [t for t in ax.texts if re.fullmatch(r"\d+", t.get_text())]
    assert len(labels) >= 3
    lines = next(c for c in ax.collections if hasattr(c, "levels"))
    paths = {float(v): p for v, p in zip(lines.levels, lines.get_paths())}
    for t in labels:
        value = float(t.get_text())
        at = np.array(t.get_position())
        near = min(paths, key=lambda v: np.min(np.linalg.norm(
            paths[v].vertices - at, axis=1)) if len(paths[v].vertices) else np.inf)
        assert near == value, f"label {value} sits on the {near} line"
        drawn = colour_at(paths[near].vertices)
        drawn = drawn[np.isfinite(drawn)]
        assert drawn.size > 5
        assert np.all(np.abs(drawn - value) <= 0.02 * value), \
            f"{value} lx line over colours {drawn.min():.0f}..{drawn.max():.0f} lx"
    at_points = colour_at(plan.points)
    assert np.allclose(at_points, lux, rtol=0.02)


def test_the_3d_view_draws_the_solvers_patches_without_solving_again(office, monkeypatch):
    """viz.result_render colours each mesh by its solver patches' total illuminance (no
    second solve: solving is made to fail) and draws something."""
    from luxkit import viz

    sc, result, _, _ = office
    monkeypatch.setattr(type(sc), "solve_interreflections",
                        lambda *a, **k: pytest.fail("solved again"))
    plotter = viz.result_render(sc, result, size_px=(400, 300))
    try:
        image = plotter.screenshot(return_img=True)
    finally:
        plotter.close()
    sol = result.solution
    info = plotter.luxkit_info
    assert info["drawn"] == "meshes" and info["interreflections"]
    for j, name in enumerate(sol.surface_names):
        mine = sol.surface_index == j
        assert np.array_equal(info["lux"][name], sol.direct_lx[mine] + sol.indirect_lx[mine])
    assert image.shape == (300, 400, 3)
    assert np.mean(np.abs(image.astype(int) - 255).sum(axis=-1) > 30) > 0.1


def test_isolux_levels_follow_the_step_rule():
    assert isolux_levels(345.6, 752.6).tolist() == [400, 500, 600, 700]
    assert isolux_levels(41.6, 270.5).tolist() == [50, 100, 150, 200, 250]
    assert isolux_levels(563.0, 752.2).tolist() == [600, 650, 700, 750]
    assert isolux_levels(0.8, 19.0).tolist() == [2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 17.5]
    for lo, hi in ((1.0, 1e4), (0.01, 0.05), (3.0, 3.5)):
        levels = isolux_levels(lo, hi)
        assert 1 <= len(levels) <= 7 and np.all((levels > lo) & (levels < hi))
        assert len(set(np.round(np.diff(levels), 9))) <= 1


def test_value_table_shows_the_computed_values_thinned(office):
    """The desk top (16 x 8 points) shows every 2nd point each way: the computed lux there."""
    sc, result, _, _ = office
    plan, lux = _plan_of(sc, result, "desk top")
    table = value_table(plan)
    assert table.lux.shape == (4, 8) and "every 2nd point" in table.note
    grid = result.surfaces[1].surface
    values = lux.reshape(grid.shape)          # [u, v], u along x, v along y
    expected = values[1::2, 1::2].T[::-1]     # rows from the largest y down
    assert np.array_equal(table.lux, expected)
    pts = grid.points.reshape(*grid.shape, 3)
    assert np.allclose(table.x_m, pts[1::2, 0, 0]) and np.allclose(table.y_m,
                                                                   pts[0, 1::2, 1][::-1])


def test_plans_keep_their_labels_inside_their_panel(office):
    """Plans are placed by hand (no layout pass pulls them in): every text they draw lies
    inside the panel, for each office surface."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    sc, result, _, _ = office
    for s, lux in zip(result.surfaces, result.lux):
        plan = surface_plan(sc, s, lux)
        fig = Figure(figsize=(7.1, 7.1 * min(1.1, plan.aspect)))
        draw_plan(plan, fig)
        renderer = FigureCanvasAgg(fig).get_renderer()
        box = fig.bbox
        for ax in fig.axes:
            got = ax.get_tightbbox(renderer)
            assert box.x0 - 0.5 <= got.x0 and got.x1 <= box.x1 + 0.5, s.name
            assert box.y0 - 0.5 <= got.y0 and got.y1 <= box.y1 + 0.5, s.name


class _Cells(html.parser.HTMLParser):
    """The rows of the HTML's tables (header and body cells as text)."""

    def __init__(self):
        super().__init__()
        self.rows, self._row, self._cell = [], None, None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


@needs_chromium
@needs_poppler
def test_html_opens_in_chromium_without_problems_and_gives_the_pdfs_numbers(office,
                                                                           tmp_path):
    sc, _, pdf, page = office
    parser = _Cells()
    parser.feed(page.read_text(encoding="utf-8"))
    html_rows = {r[0]: r for r in parser.rows if len(r) == 10}
    pdf_rows = _results_rows(_pdf_text(pdf)[0])
    for s in sc.surfaces:
        assert html_rows[s.name][2:7] == pdf_rows[s.name][2:7]     # Emin .. Ud
        assert html_rows[s.name][8:] == pdf_rows[s.name][-2:]      # requirement, result
    url = page.resolve().as_uri()
    tools = DevTools(chromium_args(tmp_path / "profile"))
    try:
        session = open_tab(tools, url, width=1280, height=900)
        shown = evaluate(tools, session, "[document.querySelectorAll('svg').length, "
                         "document.body.innerText.includes('work plane')]")
        tools.send("Runtime.evaluate", {"expression": "1"}, session=session)  # drain events
    finally:
        tools.close()
    assert console_problems(tools.events) == []
    assert [u for u in requested_urls(tools.events) if not u.startswith("data:")] == [url]
    assert shown[0] >= 7 and shown[1]


def test_excluded_points_and_the_maintenance_factors_reach_the_summary(office):
    """The optional sections: points left out inside objects, the factors of the MF."""
    sc, result, _, _ = office
    rep = ProjectReport.build(sc, result, date="2025-01-31", render=False,
                              excluded_points={"work plane": 3},
                              maintenance_factors=[("LLMF x LSF x LMF x RSMF", "0.8")])
    doc = project_sheet(rep)
    facts = {b.title: dict(b.rows) for sec in doc.sections for b in sec.blocks
             if type(b).__name__ == "Facts"}
    assert facts["Project"]["  LLMF x LSF x LMF x RSMF"] == "0.8"
    work = next(dict(b.rows) for sec in doc.sections if sec.title == "Surface: work plane"
                for b in sec.blocks if type(b).__name__ == "Facts")
    assert work["points"] == "45 (3 inside objects left out)"


def test_points_inside_objects_are_counted_in_the_report_and_blank_on_the_plan():
    """The L-shaped sample: the work plane's points inside the cabinets and the column are
    left out of its statistics; the report says how many, the plan leaves them blank."""
    sc = load_scene(ROOT / "data" / "scenes" / "open_plan.toml")
    result = sc.compute(interreflections=False)
    k = [s.name for s in result.surfaces].index("work plane")
    s = result.surfaces[k]
    inside = int(np.count_nonzero(s.inside & ~s.outside))
    assert inside > 0 and result.stats[k].points == int(np.count_nonzero(s.counted()))
    doc = project_sheet(ProjectReport.build(sc, result, date="2025-01-31", render=False,
                                            observers=()))  # UGR needs interreflections here
    work = next(dict(b.rows) for sec in doc.sections if sec.title == "Surface: work plane"
                for b in sec.blocks if type(b).__name__ == "Facts")
    assert work["points"] == f"{result.stats[k].points} ({inside} inside objects left out)"
    plan = surface_plan(sc, s, result.lux[k], counted=s.counted())
    assert np.isnan(plan.point_lux[s.inside]).all()
    assert np.isfinite(plan.point_lux[s.counted()]).all()


def test_cli_writes_the_report_and_lists_it(tmp_path):
    """A small scene without meshes: --report FILE.html next to --json; a .png is refused."""
    lum = ROOT / "data" / "scenes" / "luminaires" / "downlight.ies"
    (tmp_path / "l.ies").write_bytes(lum.read_bytes())
    scene = tmp_path / "s.toml"
    scene.write_text('title = "one downlight"\n[[luminaire]]\nfile = "l.ies"\n'
                     'position = [2, 1.5, 2.8]\ndirection = [0, 0, -1]\n'
                     '[[surface]]\nname = "floor grid"\ngrid = { origin = [0, 0, 0], '
                     'u = [4, 0, 0], v = [0, 3, 0], spacing = 0.25 }\n')
    runner = CliRunner()
    out = tmp_path / "r.html"
    res = runner.invoke(app, ["illuminance", str(scene), "--report", str(out), "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert [o["path"] for o in doc["outputs"]] == [str(out)]
    text = out.read_text(encoding="utf-8")
    assert "one downlight" in text and "floor grid" in text and "Surface: floor grid" in text
    bad = runner.invoke(app, ["illuminance", str(scene), "--report", str(tmp_path / "r.png")])
    assert bad.exit_code == 1 and "--report" in bad.stderr and not (tmp_path / "r.png").exists()
