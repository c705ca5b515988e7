"""The browser viewer (luxkit.viewer, ``luxkit view``, ``luxkit illuminance --view``).

The pages are opened in headless Chromium over the DevTools protocol (tests/_chromium.py):
the browser's request log must hold the page alone, the console no error or warning,
the summary cells the numbers ``luxkit info --json`` prints, the plotted curves (read back
from the SVG) the model's intensities at the chosen plane, the isolux computed in the page
luxkit's illuminance kernel, the screenshot of the 3-D solid something drawn. Software
WebGL (SwiftShader, opted in with ``--enable-unsafe-swiftshader`` as Chromium asks)
writes "GL Driver Message ... Performance" notes to the browser's log whenever the page
is composited, even for a page that only clears a WebGL canvas: those notes are not the
page's and are left out; the canvas fallback test runs without WebGL and allows nothing.
"""

from __future__ import annotations

import base64
import html.parser
import io
import json
import re
import webbrowser
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luxkit
from cli.main import app
from luxkit.errors import InputError
from luxkit.illuminance import Luminaire, illuminance
from luxkit.viewer import viewer_html, write_viewer

from _chromium import (CHROMIUM, DevTools, chromium_args, console_problems, evaluate, needs_chromium,
                       non_blank_fraction, open_tab, requested_urls)
from conftest import SAMPLES

runner = CliRunner()
FILES = ["streetlight.ies", "downlight.ies", "floodlight.ies"]


def _fine_file(tmp: Path) -> Path:
    """A 1-degree full-sphere file (361 planes x 181 angles, no symmetry)."""
    c, g = np.arange(0.0, 361.0), np.arange(0.0, 181.0)
    cc, gg = np.radians(c)[:, None], np.radians(g)[None, :]
    cd = 1000 * np.clip(np.cos(gg), 0, None) ** 3 * (1 + 0.5 * np.cos(cc) ** 2) + 20
    meta = luxkit.Metadata("ies", "LM-63-2002", keywords={"TEST": "fine", "MANUFAC": "luxkit"})
    path = tmp / "fine.ies"
    luxkit.write(luxkit.Distribution.from_arrays(c, g, cd, meta=meta), path)
    return path


def _page_problems(events) -> list:
    """Console problems that are the page's (not the software GL driver's notes)."""
    return [e for e in console_problems(events)
            if not (e.get("method") == "Log.entryAdded"
                    and e["params"]["entry"].get("source") == "rendering"
                    and "GL Driver Message" in e["params"]["entry"]["text"]
                    and "Performance" in e["params"]["entry"]["text"])]


# -- the page as a file ----------------------------------------------------------------

class _Tags(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags: list[tuple[str, dict]] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def test_page_is_self_contained_and_forbids_fetching():
    text = viewer_html([luxkit.read(SAMPLES / f) for f in FILES])
    parser = _Tags()
    parser.feed(text)
    tags = [t for t, _ in parser.tags]
    assert not set(tags) & {"link", "img", "iframe", "object", "embed"}
    assert all("src" not in a and "href" not in a for _, a in parser.tags)
    assert tags.count("script") == 2     # the data and the code, both inline
    assert not re.search(r"url\(|@import|fetch\(|XMLHttpRequest|import\(", text)
    csp = next(a["content"] for t, a in parser.tags
               if t == "meta" and a.get("http-equiv") == "Content-Security-Policy")
    assert csp.startswith("default-src 'none'")


def test_file_text_cannot_break_out_of_the_data():
    g = np.arange(0.0, 181.0, 10.0)
    meta = luxkit.Metadata("ies", "LM-63-2002", source="</script><script>alert(1)</script>.ies",
                           keywords={"MANUFAC": "</script><b>bold</b>&amp;\u2028"})
    d = luxkit.Distribution.from_arrays([0.0], g, [np.full(len(g), 10.0)], meta=meta)
    text = viewer_html([d])
    assert "<script>alert(1)" not in text and "<b>bold" not in text
    data = text.split('id="luxkit-data">', 1)[1].split("</script>", 1)[0]
    assert json.loads(data)["files"][0]["facts"]["keywords"]["MANUFAC"] == \
        "</script><b>bold</b>&amp;\u2028"


def test_a_fine_full_sphere_page_is_under_5_mb(tmp_path):
    page = write_viewer([luxkit.read(_fine_file(tmp_path))], tmp_path / "fine.html")
    assert page.stat().st_size < 5_000_000


def test_view_command_writes_and_opens(tmp_path, monkeypatch):
    opened = []
    monkeypatch.setattr(webbrowser, "open", lambda url, *a, **k: opened.append(url) or True)
    out = tmp_path / "page.html"
    res = runner.invoke(app, ["view", *(str(SAMPLES / f) for f in FILES[:2]), "-o", str(out),
                              "--open", "--json"])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    assert doc["outputs"][0]["path"] == str(out) and out.stat().st_size > 10_000
    assert opened == [out.resolve().as_uri()]
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(app, ["view", str(SAMPLES / "office.ldt")])
    assert res.exit_code == 0 and (tmp_path / "office.html").is_file()


def test_view_refuses_a_page_that_is_not_html(tmp_path):
    res = runner.invoke(app, ["view", str(SAMPLES / "office.ldt"), "-o", str(tmp_path / "x.png")])
    assert res.exit_code == 1 and "a viewer page is written as .html" in res.stderr
    with pytest.raises(InputError, match="one or more luxkit.Distribution"):
        viewer_html([])


# -- in the browser ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if CHROMIUM is None:
        pytest.skip("chromium not installed")
    tools = DevTools(chromium_args(tmp_path_factory.mktemp("profile"),
                                   "--enable-unsafe-swiftshader"))
    yield tools
    tools.close()


def _open(tools, path: Path, width=1280, height=1000) -> str:
    tools.events.clear()
    session = open_tab(tools, path.resolve().as_uri(), width=width, height=height)
    assert evaluate(tools, session, "document.documentElement.dataset.ready") == "1"
    return session


def _screenshot_of(tools, session, selector: str) -> bytes:
    rect = evaluate(tools, session, f"(() => {{ const e = document.querySelector('{selector}');"
                    " e.scrollIntoView(); const r = e.getBoundingClientRect();"
                    " return [r.x + scrollX, r.y + scrollY, r.width, r.height]; })()")
    evaluate(tools, session, "new Promise(r => requestAnimationFrame(() => "
                             "requestAnimationFrame(r)))", await_promise=True)
    shot = tools.send("Page.captureScreenshot", {
        "format": "png", "captureBeyondViewport": True,
        "clip": {"x": rect[0], "y": rect[1], "width": rect[2], "height": rect[3],
                 "scale": 1}}, session=session)
    return base64.b64decode(shot["data"])


def _info(path) -> dict:
    res = runner.invoke(app, ["info", str(path), "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


@pytest.fixture(scope="module")
def three_files(browser, tmp_path_factory):
    page = write_viewer([luxkit.read(SAMPLES / f) for f in FILES],
                        tmp_path_factory.mktemp("view") / "three.html")
    session = _open(browser, page)
    return page, session


@needs_chromium
def test_page_opens_with_no_request_and_no_console_problem(browser, three_files):
    page, session = three_files
    evaluate(browser, session, "luxkitViewer.selectFile(2); luxkitViewer.setPlane(33); 1")
    assert requested_urls(browser.events) == [page.resolve().as_uri()]
    assert _page_problems(browser.events) == []


@needs_chromium
@pytest.mark.parametrize("index", [0, 1, 2], ids=FILES)
def test_summary_numbers_equal_info_json(browser, three_files, index):
    _, session = three_files
    cells = evaluate(browser, session, f"luxkitViewer.selectFile({index}); "
                     "[...document.querySelectorAll('#summary td[data-key]')]"
                     ".map(td => [td.dataset.key, td.dataset.value, td.textContent])")
    info = _info(SAMPLES / FILES[index])
    assert len(cells) >= 20
    for key, value, text in cells:
        assert json.loads(value) == info[key], key
        if isinstance(info[key], float) and key in ("max_intensity_cd", "total_flux_lm",
                                                    "efficacy_lm_per_w", "field_angle_deg"):
            x = info[key]
            assert text.split()[0] == (f"{x:.0f}" if abs(x) >= 1e4 else f"{x:.4g}"), key


@needs_chromium
def test_the_plane_selector_changes_the_plotted_curve(browser, three_files):
    """Moving the C-plane slider (an input event, as a user's drag) redraws the polar and
    cartesian curves; the data read back from the SVG paths are the model's intensities
    at that plane (luxkit's Distribution, independently), and the path's points lie
    where the polar mapping puts those intensities."""
    _, session = three_files
    dist = luxkit.read(SAMPLES / FILES[0])
    read = ("[...document.querySelectorAll('#polar path.curve')].map(p => [+p.dataset.cDeg,"
            " JSON.parse(p.dataset.gamma), JSON.parse(p.dataset.cd), p.getAttribute('d'),"
            " +p.closest('svg').dataset.rmax])")
    evaluate(browser, session, "luxkitViewer.selectFile(0); luxkitViewer.state.perKlm = false;"
             " const s = document.getElementById('plane'); s.value = 0;"
             " s.dispatchEvent(new Event('input')); 1")
    before = evaluate(browser, session, read)
    evaluate(browser, session, "(() => { const s = document.getElementById('plane');"
             " s.value = 72.5; s.dispatchEvent(new Event('input')); })(); 1")
    after = evaluate(browser, session, read)
    assert [c for c, *_ in before] == [0, 180] and [c for c, *_ in after] == [72.5, 252.5]
    assert before[0][2] != after[0][2]
    for c, gamma, cd, d, rmax in after:
        truth = dist.intensity(c, np.array(gamma))
        assert np.allclose(cd, truth, rtol=1e-6, atol=1e-6 * dist.max_intensity_cd), c
        points = np.array([[float(v) for v in p.split(",")] for p in d[1:].split("L")])
        side = 1 if c == 72.5 else -1
        r = np.hypot(points[:, 0] - 200, points[:, 1] - 200)
        assert np.allclose(r, 170 * np.array(cd) / rmax, atol=0.02)
        lit = np.array(cd) > 0.01 * dist.max_intensity_cd
        assert np.all(np.sign(points[lit & (np.array(gamma) > 1), 0] - 200) == side)
    cart = evaluate(browser, session, "[...document.querySelectorAll('#cartesian path.curve')]"
                    ".map(p => +p.dataset.cDeg)")
    assert cart == [72.5, 252.5]


@needs_chromium
def test_isolux_in_the_page_equals_luxkit_illuminance(browser, three_files):
    """The page computes E = I cos^3 / h^2 from its embedded grid; luxkit's kernel on the
    same points (a luminaire at the origin, the plane 3 m below) agrees within 0.1 %."""
    _, session = three_files
    dist = luxkit.read(SAMPLES / FILES[0])
    rng = np.random.default_rng(7)
    pts = rng.uniform(-8, 8, size=(12, 2))
    page = evaluate(browser, session, "(" + json.dumps(pts.tolist()) +
                    ").map(p => luxkitViewer.illuminance(0, 3, p[0], p[1]))")
    lum = Luminaire(dist, position=(0, 0, 0), point_source=True)  # an isolux diagram is far field
    kernel = illuminance(np.column_stack([pts, np.full(len(pts), -3.0)]), (0, 0, 1), [lum])
    assert np.allclose(page, kernel, rtol=1e-3, atol=1e-6 * kernel.max())


@needs_chromium
def test_the_solid_is_drawn(browser, three_files):
    _, session = three_files
    evaluate(browser, session, "luxkitViewer.selectFile(0); 1")
    assert evaluate(browser, session, "luxkitViewer.view().mode") == "webgl"
    png = _screenshot_of(browser, session, "#solid-view")
    assert non_blank_fraction(png) > 0.02
    from PIL import Image
    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    coloured = (rgb.max(axis=-1) - rgb.min(axis=-1)) > 60      # the colour map, not grey
    assert coloured.mean() > 0.01
    hover = evaluate(browser, session, "(() => { const v = luxkitViewer.view(), "
                     "r = v.canvas.getBoundingClientRect(); for (let y = 0.2; y < 0.9; y += 0.02)"
                     " for (let x = 0.2; x < 0.9; x += 0.02) { const h = v.pick(x * r.width, "
                     "y * r.height); if (h) return v.options.onPick(h[0], h[1], h[2]); } "
                     "return null; })()")
    assert re.match(r"C [\d.]+°, gamma [\d.]+°: [\d.]+ cd", hover), hover
    assert _page_problems(browser.events) == []


@needs_chromium
def test_a_fine_full_sphere_page_opens_in_under_2_s(browser, tmp_path):
    """A 1-degree full-sphere file: the page is under 5 MB and ready (its script done:
    summary, curves, solid, isolux drawn) under 2 s after navigation began (the better of
    two loads, the machine being shared)."""
    page = write_viewer([luxkit.read(_fine_file(tmp_path))], tmp_path / "fine.html")
    assert page.stat().st_size < 5_000_000
    times = []
    for _ in range(2):
        session = _open(browser, page)
        times.append(float(evaluate(browser, session,
                                    "document.documentElement.dataset.readyMs")))
    assert min(times) < 2000, times
    assert _page_problems(browser.events) == []


@needs_chromium
def test_without_webgl_the_canvas_draws_the_solid(tmp_path):
    tools = DevTools(chromium_args(tmp_path / "profile", "--disable-webgl"))
    try:
        page = write_viewer([luxkit.read(SAMPLES / "office.ldt")], tmp_path / "office.html")
        session = _open(tools, page)
        assert evaluate(tools, session, "luxkitViewer.view().mode") == "canvas"
        png = _screenshot_of(tools, session, "#solid-view")
        evaluate(tools, session, "1")
    finally:
        tools.close()
    assert non_blank_fraction(png) > 0.02
    assert console_problems(tools.events) == []
    assert requested_urls(tools.events) == [page.resolve().as_uri()]


SCENE = """
title = "test room"
[[luminaire]]
name = "down"
file = "{lum}"
position = [1.0, 1.0, 2.5]
direction = [0.0, 0.0, -1.0]
[[surface]]
name = "floor"
grid = {{ origin = [0.0, 0.0, 0.0], u = [2.0, 0.0, 0.0], v = [0.0, 2.0, 0.0], spacing = 0.25 }}
"""


@needs_chromium
def test_scene_page_shows_the_values_on_hover(browser, tmp_path):
    """``luxkit illuminance SCENE --view``: the page shows the grid in false colour; the
    value under the pointer (a real mouse move over the canvas) is the value luxkit
    computed at that cell's point (its CSV)."""
    scene = tmp_path / "room.toml"
    scene.write_text(SCENE.format(lum=(SAMPLES / "downlight.ies").as_posix()))
    out, csv = tmp_path / "room.html", tmp_path / "room.csv"
    res = runner.invoke(app, ["illuminance", str(scene), "--view", str(out), "--csv", str(csv),
                              "--allow-outside", "-q"])
    assert res.exit_code == 0, res.output
    lux = np.loadtxt(csv, delimiter=",", skiprows=1, usecols=6)
    session = _open(browser, out)
    # the screen point of (0.6, 1.3, 0) on the floor, from the page's own projection
    x, y = evaluate(browser, session, "(() => { const v = luxkitScene.view(), c = v.canvas;"
                    " c.scrollIntoView(); const r = c.getBoundingClientRect();"
                    " const s = v.project(v.matrix(r.width, r.height), [0.6, 1.3, 0],"
                    " r.width, r.height); return [r.left + s[0], r.top + s[1]]; })()")
    browser.send("Input.dispatchMouseEvent", {"type": "mouseMoved", "x": x, "y": y},
                 session=session)
    tip, face = evaluate(browser, session, "(() => { const v = luxkitScene.view(), "
                         "r = v.canvas.getBoundingClientRect(); const h = v.pick("
                         f"{x} - r.left, {y} - r.top); return [v.tip.hidden ? null : "
                         "v.tip.textContent, h ? h[1] : null]; })()")
    assert face is not None and tip is not None, tip
    value = float(re.search(r": ([\d.]+) lx", tip).group(1))
    assert value == pytest.approx(float(lux[face // 2]), rel=5e-4)
    # cell (2, 5) of the 8 x 8 grid (u index slowest) holds the point (0.625, 1.375)
    assert face // 2 == 2 * 8 + 5
    png = _screenshot_of(browser, session, "#scene-view")
    assert non_blank_fraction(png) > 0.02
    assert requested_urls(browser.events) == [out.resolve().as_uri()]
    assert _page_problems(browser.events) == []


def test_every_asset_ships_as_package_data():
    """``pip install .`` carries the assets only if pyproject.toml's package-data names them."""
    import fnmatch
    import tomllib

    conf = tomllib.loads((Path(__file__).parents[1] / "pyproject.toml").read_text())
    patterns = conf["tool"]["setuptools"]["package-data"]["luxkit.viewer"]
    assets = Path(__file__).parents[1] / "luxkit" / "viewer" / "assets"
    names = [f"assets/{p.name}" for p in assets.iterdir()]
    assert names and all(any(fnmatch.fnmatch(n, p) for p in patterns) for n in names)
    assert {"luxkit.viewer", "luxkit.texture"} <= set(conf["tool"]["setuptools"]["packages"])
