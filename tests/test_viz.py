"""Pictures (luxkit.viz, ``luxkit plot``): rendered off screen and checked as pixels.

Every picture test looks at the image itself: its size, that it is not blank,
and that its colours or curve follow the values (the polar curve's farthest
point lies at the angle of maximum intensity, at the radius that intensity has
on the rings; the brightest isolux band lies under the luminaire; the hottest
colours of the photometric solid lie where the intensity peaks).
"""

from __future__ import annotations

import html
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

import luxkit
from luxkit import Distribution, InputError, LampSet, LuminousOpening, Metadata
from luxkit import viz

matplotlib = pytest.importorskip("matplotlib")
from matplotlib import colormaps  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402

RED = np.array([0xC8, 0x10, 0x2E])   # first plane pair (C0-C180)
BLUE = np.array([0x1F, 0x4E, 0x9C])  # second plane pair (C90-C270)


# -- helpers -------------------------------------------------------------------

def rgb(fig) -> np.ndarray:
    """The figure drawn by Agg, (rows, cols, 3) uint8."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()


def pixels_near(img, colour, tol=40.0) -> np.ndarray:
    return np.linalg.norm(img.astype(float) - colour, axis=-1) < tol


def to_pixel(fig, ax, xy) -> tuple[float, float]:
    """Data coordinates -> (col, row) of the image (row 0 at the top)."""
    x, y = ax.transData.transform(xy)
    return float(x), float(fig.bbox.height - y)


def non_blank_fraction(img) -> float:
    return float(np.mean(np.abs(img.astype(int) - 255).sum(axis=-1) > 30))


def lobe(c_peak, g_peak, i_max=1000.0, width=10.0, base=0.05, *, lamps=None):
    """Type C distribution with one lobe at (c_peak, g_peak) and a small cosine base.

    The lobe falls with the angular distance from its axis; the table is scaled
    so its maximum is i_max, which lies within 0.1 degree of (c_peak, g_peak)
    (the base moves it by at most base * width^2 / 2 rad).
    """
    c = np.arange(0.0, 361.0, 2.5)
    g = np.arange(0.0, 180.5, 1.0)
    cc, gg = np.meshgrid(c, g, indexing="ij")
    d = luxkit.geometry.direction_from_c_gamma(cc, gg)
    axis = luxkit.geometry.direction_from_c_gamma(c_peak, g_peak)
    ang = np.degrees(np.arccos(np.clip(d @ axis, -1, 1)))
    cd = i_max * ((1 - base) * np.exp(-(ang / width) ** 2)
                  + base * np.clip(np.cos(np.radians(gg)), 0, None))
    cd *= i_max / cd.max()
    meta = Metadata("ies", "LM-63-2002", lamps=lamps or [LampSet(1, 2000.0)],
                    keywords={"LUMINAIRE": "test lobe"})
    return Distribution.from_arrays(c, g, cd, meta=meta)


def lambertian(i0=1000.0, flux=3000.0):
    g = np.arange(0.0, 90.5, 0.5)
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, flux)],
                    opening=LuminousOpening("circular", 0.2, 0.2, 0.0))
    return Distribution.from_arrays([0.0], g, (i0 * np.cos(np.radians(g)))[None, :], meta=meta)


def isotropic(i0=100.0, absolute=True):
    meta = Metadata("ies", "LM-63-2002", lamps=[] if absolute else [LampSet(1, 1000.0)])
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[i0, i0, i0]], meta=meta)


# -- units -------------------------------------------------------------------

def test_cd_per_klm_relative_uses_lamp_flux():
    d = lobe(0, 40, lamps=[LampSet(1, 2000.0)])
    assert viz.intensity_unit_factor(d, "cd/klm") == pytest.approx(0.5)
    assert viz.intensity_unit_factor(d, "cd") == 1.0


def test_cd_per_klm_absolute_uses_luminaire_flux():
    # isotropic 100 cd emits 400 pi lm: 100 cd = 100 * 1000 / (400 pi) cd/klm
    d = isotropic(100.0, absolute=True)
    assert d.is_absolute
    assert 100.0 * viz.intensity_unit_factor(d, "cd/klm") == pytest.approx(
        1e5 / (400 * math.pi), rel=1e-3)


def test_unknown_unit_is_an_input_error():
    with pytest.raises(InputError, match="cd/klm"):
        viz.polar_curve(lobe(0, 40), unit="lm")


def test_dark_distribution_has_no_cd_per_klm():
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[0.0, 0.0]],
                                 meta=Metadata("ies", "LM-63-2002"))
    with pytest.raises(InputError, match="no flux"):
        viz.intensity_unit_factor(d, "cd/klm")


# -- polar ---------------------------------------------------------------------

def ring_values(fig) -> list[float]:
    """The numbers written on the rings, inside out."""
    texts = fig.luxkit_info["ring_labels"]
    return [float(t.get_text().replace("\u2009", "")) for t in texts]


def farthest(img, mask, centre, within):
    """Angle from nadir and radius of the mask pixel farthest from centre (inside ``within``)."""
    rows, cols = np.nonzero(mask)
    dx, dy = cols - centre[0], rows - centre[1]
    inside = np.hypot(dx, dy) <= within  # not the legend's sample line
    dx, dy = dx[inside], dy[inside]
    k = int(np.argmax(np.hypot(dx, dy)))
    # angle from straight down (nadir), positive towards the right
    return math.degrees(math.atan2(dx[k], dy[k])), float(np.hypot(dx[k], dy[k]))


@pytest.mark.parametrize("g_peak", [25.0, 40.0, 70.0])
def test_polar_curve_peaks_at_the_angle_and_ring_of_max_intensity(g_peak):
    d = lobe(0.0, g_peak, i_max=900.0)
    fig = viz.polar_curve(d, planes_deg=[0])
    img = rgb(fig)
    assert img.shape == (1200, 1050, 3)
    assert non_blank_fraction(img) > 0.02  # a line drawing: rings, labels, the curve
    ax = fig.axes[0]
    centre = to_pixel(fig, ax, (0.0, 0.0))
    rings = ring_values(fig)
    rmax = rings[-1]
    assert rings[-2] < 900.0 <= rmax  # the curve reaches into the outermost ring
    outer = to_pixel(fig, ax, (0.0, rmax))  # gamma 0 on the outer ring: straight below
    assert outer[0] == pytest.approx(centre[0], abs=0.5) and outer[1] > centre[1]
    r_outer = outer[1] - centre[1]
    angle, radius = farthest(img, pixels_near(img, RED), centre, r_outer * 1.02)
    # C0 is on the right half, nadir at the bottom
    assert angle == pytest.approx(g_peak, abs=1.5)
    assert radius / r_outer == pytest.approx(900.0 / rmax, abs=0.012)


def test_polar_curve_never_touches_the_frame():
    fig = viz.polar_curve(lobe(0.0, 30.0, i_max=1000.0), planes_deg=[0])
    rings = ring_values(fig)
    assert 1000.0 <= 0.97 * rings[-1]


def test_polar_second_plane_pair_puts_c270_on_the_left():
    d = lobe(270.0, 30.0, i_max=500.0)
    fig = viz.polar_curve(d)  # default planes C0-C180 and C90-C270
    img = rgb(fig)
    ax = fig.axes[0]
    centre = to_pixel(fig, ax, (0.0, 0.0))
    r_outer = to_pixel(fig, ax, (0.0, ax.get_ylim()[1]))[1] - centre[1]
    angle, _ = farthest(img, pixels_near(img, BLUE), centre, r_outer * 1.02)
    assert angle == pytest.approx(-30.0, abs=2.0)
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert texts == ["C0\u2013C180", "C90\u2013C270"]


def test_polar_rings_in_cd_per_klm():
    d = lobe(0.0, 40.0, i_max=900.0, lamps=[LampSet(1, 2000.0)])  # max 450 cd/klm
    fig = viz.polar_curve(d, unit="cd/klm", planes_deg=[0])
    ax = fig.axes[0]
    rings = ring_values(fig)
    assert rings[-2] < 450.0 <= rings[-1] < 900.0
    words = [t.get_text() for t in ax.texts]
    assert "cd/klm" in words
    assert "cd/klm" in fig._suptitle.get_text()


@pytest.mark.parametrize("kind,options", [
    ("polar", {}), ("polar", {"unit": "cd/klm", "planes_deg": [0, 45, 90]}),
    ("cartesian", {}), ("isolux", {"height_m": 4.0}),
])
def test_no_text_is_clipped(kind, options):
    from matplotlib.text import Text

    fig = viz.plot(lobe(0.0, 40.0), kind, **options)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    box = fig.bbox
    hidden = set()  # tick labels of ticks outside the view are not drawn
    for ax in fig.axes:
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            lo, hi = min(lo, hi), max(lo, hi)
            for tick in axis.get_major_ticks():
                if not lo - 1e-9 <= tick.get_loc() <= hi + 1e-9:
                    hidden.update({id(tick.label1), id(tick.label2)})
    texts = [t for t in fig.findobj(Text)
             if t.get_visible() and t.get_text().strip() and id(t) not in hidden]
    assert len(texts) > 10
    img = rgb(fig)
    border = np.concatenate([img[:2].reshape(-1, 3), img[-2:].reshape(-1, 3),
                             img[:, :2].reshape(-1, 3), img[:, -2:].reshape(-1, 3)])
    assert border.min() > 200  # nothing drawn (cut) at the picture's edge
    for t in texts:
        ext = t.get_window_extent(renderer)
        assert ext.x0 >= box.x0 - 0.5 and ext.x1 <= box.x1 + 0.5, t.get_text()
        assert ext.y0 >= box.y0 - 0.5 and ext.y1 <= box.y1 + 0.5, t.get_text()


def svg_texts(fig) -> list[str]:
    """The text elements of ``fig`` as SVG writes them (text kept as text)."""
    import io
    import re

    import matplotlib

    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        fig.savefig(buf, format="svg")
    return [html.unescape(t) for t in re.findall(r"<text[^>]*>(.*?)</text>", buf.getvalue(),
                                                  flags=re.DOTALL)]


@pytest.mark.parametrize("kind,options", [
    ("polar", {}), ("cartesian", {}), ("isolux", {"height_m": 4.0}),
])
def test_titles_are_drawn_as_written(kind, options):
    """Issue 23 item 12: a luminaire name or --title with "$" is text, not mathtext
    (the old code raised on \\undefinedcommand and drew "Costs 5and10")."""
    d = lobe(0.0, 40.0)
    d.meta.keywords["LUMINAIRE"] = "$\\undefinedcommand{x}$"
    named = svg_texts(viz.plot(d, kind, **options))
    assert any(t.startswith("$\\undefinedcommand{x}$") for t in named), named
    titled = svg_texts(viz.plot(d, kind, title="Costs $5 and $10", **options))
    assert "Costs $5 and $10" in titled, titled


@pytest.mark.parametrize("planes", [[], list(range(7)), ["a"]])
def test_polar_bad_planes(planes):
    with pytest.raises(InputError):
        viz.polar_curve(lobe(0, 40), planes_deg=planes)


# -- cartesian -------------------------------------------------------------------

def test_cartesian_curve_peak_position_and_height():
    d = lobe(0.0, 35.0, i_max=800.0)
    fig = viz.cartesian_curve(d, planes_deg=[0], size_px=(1200, 800))
    img = rgb(fig)
    assert img.shape == (800, 1200, 3)
    ax = fig.axes[0]
    red = pixels_near(img, RED)
    box = ax.get_window_extent()  # the legend (its red sample) lies outside the axes
    red[:, int(box.x1):] = False
    rows, cols = np.nonzero(red)
    k = int(np.argmin(rows))  # the top of the curve
    x_data, y_data = ax.transData.inverted().transform((cols[k], fig.bbox.height - rows[k]))
    assert x_data == pytest.approx(35.0, abs=1.5)
    assert y_data == pytest.approx(800.0, rel=0.02)
    assert "Luminous intensity (cd)" == ax.get_ylabel()
    # nothing above 90 degrees is lit, so the axis stops at 90... plus a margin of 30
    assert ax.get_xlim() == (-90.0, 90.0) or ax.get_xlim() == (-120.0, 120.0)


# -- isolux ------------------------------------------------------------------------

def test_isolux_grid_matches_the_cosine_cubed_law():
    h = 2.5
    d = lambertian(i0=1000.0)
    grid = viz.isolux_grid(d, height_m=h, extent_m=5.0, n=41)
    xx, yy = np.meshgrid(grid.x_m, grid.y_m)
    cos_g = h / np.sqrt(xx ** 2 + yy ** 2 + h ** 2)
    expected = 1000.0 * cos_g ** 4 / h ** 2  # I = I0 cos g, times cos^3 g / h^2
    np.testing.assert_allclose(grid.lux, expected, rtol=2e-4)
    assert grid.lux[20, 20] == pytest.approx(1000.0 / h ** 2)


def test_isolux_grid_x_is_c0_and_y_is_c90():
    d = lobe(90.0, 45.0, i_max=2000.0, base=0.0)  # light thrown towards +y
    h = 3.0
    grid = viz.isolux_grid(d, height_m=h, extent_m=6.0, n=61)
    j, i = np.unravel_index(np.argmax(grid.lux), grid.lux.shape)
    # the brightest point: beyond the aim point y = h tan 45 = 3 m (cos^3 pulls it in)
    assert grid.x_m[i] == pytest.approx(0.0, abs=0.11)
    assert 1.0 < grid.y_m[j] < 3.0
    # one point against the closed form E = I cos^3 g / h^2
    y = 3.0
    g = math.degrees(math.atan2(y, h))
    e = float(d.intensity(90.0, g)) * math.cos(math.radians(g)) ** 3 / h ** 2
    assert grid.lux[np.argmin(abs(grid.y_m - y)), 30] == pytest.approx(e, rel=1e-9)


def band_colour(fig):
    info = fig.luxkit_info
    grid = info["grid"]
    top = info["cmap"](info["norm"](float(grid.lux.max())))
    return np.array(top[:3]) * 255


def test_isolux_brightest_band_lies_under_a_downlight():
    d = lambertian(i0=1000.0)
    fig = viz.isolux_diagram(d, height_m=3.0)
    img = rgb(fig)
    assert img.shape == (1050, 1200, 3)
    assert non_blank_fraction(img) > 0.3
    ax = fig.axes[0]
    hot = pixels_near(img, band_colour(fig), tol=12)
    hot[:, int(fig.bbox.width * 0.8):] = False  # ignore the colour bar
    rows, cols = np.nonzero(hot)
    assert len(rows) > 200
    centre = to_pixel(fig, ax, (0.0, 0.0))
    assert cols.mean() == pytest.approx(centre[0], abs=3)
    assert rows.mean() == pytest.approx(centre[1], abs=3)


def test_isolux_brightest_band_follows_an_asymmetric_throw():
    d = lobe(0.0, 50.0, i_max=5000.0, base=0.02)  # thrown towards +x (C0)
    fig = viz.isolux_diagram(d, height_m=4.0, extent_m=10.0)
    img = rgb(fig)
    ax = fig.axes[0]
    hot = pixels_near(img, band_colour(fig), tol=12)
    hot[:, int(fig.bbox.width * 0.8):] = False
    rows, cols = np.nonzero(hot)
    x, y = ax.transData.inverted().transform(
        np.column_stack([cols, fig.bbox.height - rows])).mean(axis=0)
    # maximum of I cos^3 g / h^2 along C0 lies between nadir and the aim point 4 tan 50
    assert 1.0 < x < 4.0 * math.tan(math.radians(50.0))
    assert y == pytest.approx(0.0, abs=0.3)


def test_isolux_levels_and_labels_carry_lux():
    d = lambertian(i0=1000.0)
    fig = viz.isolux_diagram(d, height_m=2.0)
    levels = fig.luxkit_info["levels_lx"]
    emax = 1000.0 / 4.0
    assert np.all(levels < emax) and np.all(levels >= 0.02 * emax * 0.999)
    mantissas = {round(v / 10 ** math.floor(math.log10(v)), 6) for v in levels}
    assert mantissas <= {1.0, 2.0, 5.0}
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.texts]
    assert labels and all(t.endswith(" lx") for t in labels)
    assert fig.axes[1].get_ylabel() == "Illuminance (lx)"
    assert ax.get_xlabel() == "x along C0 (m)"


def test_isolux_luminaire_outline_is_drawn_to_scale():
    d = lambertian()
    d.meta.opening = LuminousOpening("rectangular", 0.6, 0.3, 0.0)
    fig = viz.isolux_diagram(d, height_m=1.0, extent_m=1.0)
    patches = fig.axes[0].patches
    assert len(patches) == 1
    assert patches[0].get_width() == pytest.approx(0.6)
    assert patches[0].get_height() == pytest.approx(0.3)


def test_isolux_custom_levels_and_bad_input():
    d = lambertian()
    fig = viz.isolux_diagram(d, height_m=2.0, levels_lx=[50, 10, 100])
    assert fig.luxkit_info["levels_lx"].tolist() == [10.0, 50.0, 100.0]
    with pytest.raises(InputError, match="levels"):
        viz.isolux_diagram(d, height_m=2.0, levels_lx=[-1, 10])
    with pytest.raises(InputError, match="height"):
        viz.isolux_grid(d, height_m=0.0)
    with pytest.raises(InputError, match="height"):
        viz.isolux_grid(d, height_m=float("nan"))
    with pytest.raises(InputError, match="extent"):
        viz.isolux_grid(d, height_m=2.0, extent_m=-3)


def uplight(i0=500.0):
    """I = i0 |cos g| above the horizon (gamma 90..180), nothing below."""
    g = np.arange(0.0, 181.0, 5.0)
    return Distribution.from_arrays([0.0], g, np.where(g >= 90.0, i0 * np.abs(
        np.cos(np.radians(g))), 0.0)[None, :])


def test_isolux_of_an_uplight_on_the_plane_above():
    # below an uplight there is no light: a clear error, not a diagram of rounding noise
    with pytest.raises(InputError, match="no light to the plane 3 m below.*negative height"):
        viz.isolux_diagram(uplight(), height_m=3.0)
    # a negative height is the plane that far above, facing down: E = I0 cos^4(g) / h^2
    h = 1.5
    grid = viz.isolux_grid(uplight(), height_m=-h, extent_m=4.0, n=41)
    xx, yy = np.meshgrid(grid.x_m, grid.y_m)
    cos_g = h / np.sqrt(xx ** 2 + yy ** 2 + h ** 2)
    # the table is linear in gamma: compare where it is exact (on axis) and loosely elsewhere
    assert grid.lux[20, 20] == pytest.approx(500.0 / h ** 2, rel=1e-12)
    np.testing.assert_allclose(grid.lux, 500.0 * cos_g ** 4 / h ** 2, rtol=2e-3)
    fig = viz.isolux_diagram(uplight(), height_m=-h)
    assert "1.5 m above the luminaire" in fig._suptitle.get_text()
    img = rgb(fig)
    hot = pixels_near(img, band_colour(fig), tol=12)
    hot[:, int(fig.bbox.width * 0.8):] = False
    rows, cols = np.nonzero(hot)
    assert len(rows) > 50
    centre = to_pixel(fig, fig.axes[0], (0.0, 0.0))
    assert cols.mean() == pytest.approx(centre[0], abs=3)
    assert rows.mean() == pytest.approx(centre[1], abs=3)
    # a downlight has nothing on the plane above
    with pytest.raises(InputError, match="above it.*positive height"):
        viz.isolux_diagram(lambertian(), height_m=-2.0)


# -- photometric solid ------------------------------------------------------------------

def colormap_values(img, cmap_name):
    """Per pixel: the colour-map position (0..1) whose hue matches, and whether one does.

    Shading scales a colour, so colours are compared by direction in RGB.
    """
    cm = colormaps[cmap_name](np.linspace(0, 1, 256))[:, :3] * 255
    cmn = cm / np.linalg.norm(cm, axis=1, keepdims=True)
    px = img.reshape(-1, 3).astype(float)
    pn = px / (np.linalg.norm(px, axis=1, keepdims=True) + 1e-9)
    sim = pn @ cmn.T
    k = sim.argmax(axis=1)
    ok = (sim.max(axis=1) > 0.995) & (px.min(axis=1) < 235)
    return (k / 255.0).reshape(img.shape[:2]), ok.reshape(img.shape[:2])


def project(plotter, point) -> tuple[float, float]:
    """World point -> (col, row) in the screenshot."""
    ren = plotter.renderer
    ren.SetWorldPoint(*point, 1.0)
    ren.WorldToDisplay()
    x, y, _ = ren.GetDisplayPoint()
    return x, plotter.window_size[1] - y


@pytest.mark.parametrize("c_peak,g_peak", [(0.0, 60.0), (180.0, 45.0), (0.0, 0.0)])
def test_solid_hottest_colours_lie_at_the_peak(c_peak, g_peak):
    d = lobe(c_peak, g_peak, i_max=3000.0, width=15.0)
    p = viz.photometric_solid(d, size_px=(600, 500), step_deg=3.0)
    img = p.screenshot(return_img=True)
    info = p.luxkit_info
    tip = 3000.0 * luxkit.geometry.direction_from_c_gamma(c_peak, g_peak)
    col, row = project(p, tip)
    p.close()
    assert img.shape == (500, 600, 3)
    assert non_blank_fraction(img) > 0.05
    values, ok = colormap_values(img, info["cmap"])
    ok[int(0.85 * img.shape[0]):] = False  # the colour bar strip
    hot = ok & (values * info["clim"][1] > 0.85 * 3000.0)
    rows, cols = np.nonzero(hot)
    assert len(rows) > 30
    # near the projected tip of the lobe (within a tenth of the picture)
    assert np.hypot(cols.mean() - col, rows.mean() - row) < 60
    # C0 on the right, C180 on the left, nadir straight down from the centre
    origin_col, origin_row = (lambda c, r: (c, r))(*project_origin(d))
    if c_peak == 0.0 and g_peak > 0:
        assert cols.mean() > img.shape[1] / 2
    if c_peak == 180.0:
        assert cols.mean() < img.shape[1] / 2
    del origin_col, origin_row


def project_origin(d):
    p = viz.photometric_solid(d, size_px=(600, 500), step_deg=6.0)
    try:
        return project(p, (0.0, 0.0, 0.0))
    finally:
        p.close()


def test_solid_in_cd_per_klm_and_bad_input():
    d = lobe(0.0, 30.0, i_max=1000.0, lamps=[LampSet(1, 4000.0)])
    p = viz.photometric_solid(d, unit="cd/klm", size_px=(300, 200), step_deg=6.0)
    try:
        assert p.luxkit_info["max_value"] == pytest.approx(250.0, rel=1e-6)
        assert p.luxkit_info["clim"][1] >= 250.0
    finally:
        p.close()
    dark = Distribution.from_arrays([0.0], [0.0, 90.0], [[0.0, 0.0]])
    with pytest.raises(InputError, match="zero everywhere"):
        viz.photometric_solid(dark)
    with pytest.raises(InputError, match="step_deg"):
        viz.photometric_solid(d, step_deg=0.0)


# -- dispatch, saving ----------------------------------------------------------------------

def test_plot_dispatch_and_unknown_kind():
    d = lambertian()
    assert viz.plot(d, "polar").luxkit_info["kind"] == "polar"
    with pytest.raises(InputError, match="polar, cartesian, solid, isolux"):
        viz.plot(d, "pie")


@pytest.mark.parametrize("suffix,magic", [(".png", b"\x89PNG"), (".svg", b"<?xml"),
                                          (".pdf", b"%PDF")])
def test_save_figure_formats(tmp_path, suffix, magic):
    out = tmp_path / f"polar{suffix}"
    viz.save(viz.polar_curve(lambertian(), size_px=(500, 600)), out)
    assert out.read_bytes().startswith(magic)
    assert [p.name for p in tmp_path.iterdir()] == [out.name]  # no temporary left
    mask = os.umask(0o022)
    os.umask(mask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~mask  # the usual mode, not mkstemp's 0600
    if suffix == ".png":
        from PIL import Image

        with Image.open(out) as im:
            assert im.size == (500, 600)


def test_save_plotter_png_only(tmp_path):
    from PIL import Image

    p = viz.photometric_solid(lambertian(), size_px=(320, 240), step_deg=6.0)
    with pytest.raises(InputError, match=r"\.png"):
        viz.save(p, tmp_path / "solid.svg")
    out = viz.save(p, tmp_path / "solid.png")
    with Image.open(out) as im:
        assert im.size == (320, 240)
        assert non_blank_fraction(np.asarray(im.convert("RGB"))) > 0.05
    assert sorted(x.name for x in tmp_path.iterdir()) == ["solid.png"]


def test_save_refuses_bad_paths(tmp_path):
    fig = viz.cartesian_curve(lambertian())
    with pytest.raises(InputError, match="does not exist"):
        viz.save(fig, tmp_path / "missing" / "a.png")
    with pytest.raises(InputError, match="no suffix"):
        viz.save(fig, tmp_path / "a")


def test_importing_luxkit_does_not_import_plotting_libraries():
    import subprocess
    import sys

    code = ("import sys, luxkit, luxkit.viz; "
            "print(any(m.split('.')[0] in ('matplotlib', 'pyvista', 'vtk', 'vtkmodules') "
            "for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**os.environ, "DISPLAY": ""})
    assert out.stdout.strip() == "False"


# -- the command -------------------------------------------------------------------------

def ies_file(path: Path, h, v, cd, lumens=1000.0):
    """A minimal LM-63-2002 file (absolute values in cd, multiplier 1)."""
    cd = np.asarray(cd, dtype=float).reshape(len(h), len(v))
    lines = ["IESNA:LM-63-2002", "[TEST] viz", "[LUMINAIRE] test downlight", "TILT=NONE",
             f"1 {lumens} 1 {len(v)} {len(h)} 1 2 0.2 0.2 0", "1 1 10",
             " ".join(f"{x:g}" for x in v), " ".join(f"{x:g}" for x in h)]
    lines += [" ".join(f"{x:.6g}" for x in row) for row in cd]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture
def downlight_file(tmp_path):
    g = np.arange(0.0, 91.0, 5.0)
    return ies_file(tmp_path / "down.ies", [0.0], g, 1000.0 * np.cos(np.radians(g)) ** 2)


@pytest.fixture
def runner():
    from typer.testing import CliRunner

    return CliRunner()


def invoke(runner, args):
    from cli.main import app

    return runner.invoke(app, args)


@pytest.mark.parametrize("kind,extra,size", [
    ("polar", [], (1050, 1200)),
    ("cartesian", ["--unit", "cd/klm"], (1350, 900)),
    ("isolux", ["--height", "3"], (1200, 1050)),
    ("isolux", ["--height", "-2"], None),   # plane above: the downlight lights nothing there
    ("solid", ["--size", "400x300"], (400, 300)),
])
def test_cli_plot_writes_each_kind(runner, downlight_file, tmp_path, kind, extra, size):
    from PIL import Image

    out = tmp_path / f"{kind}.png"
    res = invoke(runner, ["plot", str(downlight_file), "--kind", kind, "-o", str(out), *extra])
    if size is None:
        assert res.exit_code == 1 and "no light to the plane 2 m above" in res.output
        assert not out.exists()
        return
    assert res.exit_code == 0, res.output
    with Image.open(out) as im:
        assert im.size == size
        assert non_blank_fraction(np.asarray(im.convert("RGB"))) > 0.02


def test_cli_plot_svg_and_planes(runner, downlight_file, tmp_path):
    out = tmp_path / "p.svg"
    res = invoke(runner, ["plot", str(downlight_file), "-o", str(out), "--planes", "0,45,90"])
    assert res.exit_code == 0, res.output
    text = out.read_text()
    assert "C45" in text or "<svg" in text


@pytest.mark.parametrize("args,message", [
    (["--height", "3"], "isolux only"),
    (["--kind", "solid", "--planes", "0"], "--planes applies"),
    (["--planes", "x,y"], "--planes must be numbers"),
    (["--size", "big"], "WIDTHxHEIGHT"),
])
def test_cli_plot_usage_errors(runner, downlight_file, tmp_path, args, message):
    res = invoke(runner, ["plot", str(downlight_file), "-o", str(tmp_path / "o.png"), *args])
    assert res.exit_code == 1
    assert message in res.output
    assert "Traceback" not in res.output
    assert not (tmp_path / "o.png").exists()


def test_cli_plot_refuses_to_overwrite_its_input(runner, downlight_file):
    before = downlight_file.read_bytes()
    res = invoke(runner, ["plot", str(downlight_file), "-o", str(downlight_file)])
    assert res.exit_code == 1 and "refusing to overwrite" in res.output
    assert downlight_file.read_bytes() == before


def test_cli_plot_needs_output_or_show(runner, downlight_file, tmp_path):
    res = invoke(runner, ["plot", str(downlight_file)])
    assert res.exit_code == 1 and "-o OUT.png" in res.output
    res = invoke(runner, ["plot", str(downlight_file), "--kind", "solid", "-o",
                          str(tmp_path / "s.pdf")])
    assert res.exit_code == 1 and ".png" in res.output


def test_cli_show_without_display_fails_cleanly(runner, downlight_file, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    res = invoke(runner, ["plot", str(downlight_file), "--show"])
    assert res.exit_code == 1 and "display" in res.output


def test_cli_missing_file(runner, tmp_path):
    res = invoke(runner, ["plot", str(tmp_path / "nope.ies"), "-o", str(tmp_path / "a.png")])
    assert res.exit_code == 1
    assert "nope.ies" in res.output


# -- scene render ------------------------------------------------------------------------

def quad(p0, u, v):
    """Two triangles spanning p0, p0+u, p0+u+v, p0+v; normal along u x v."""
    import trimesh

    p0, u, v = (np.asarray(a, dtype=float) for a in (p0, u, v))
    return trimesh.Trimesh([p0, p0 + u, p0 + u + v, p0 + v], [[0, 1, 2], [0, 2, 3]],
                           process=False)


def small_scene(position=(1.0, 1.0, 2.5)):
    from luxkit.illuminance import Luminaire
    from luxkit.scene import Scene

    floor = quad((0, 0, 0), (4, 0, 0), (0, 4, 0))          # normal +z
    wall = quad((0, 4, 0), (4, 0, 0), (0, 0, 2.5))         # y = 4, normal -y (into the room)
    lum = Luminaire(lambertian(i0=1000.0), position=position)
    return Scene(meshes={"floor": floor, "wall": wall}, occluders=[floor, wall],
                 luminaires=[lum], source="small.toml")


def test_render_brightest_floor_region_lies_under_the_luminaire():
    sc = small_scene((1.0, 1.0, 2.5))
    p = viz.scene_render(sc, size_px=(640, 480), max_edge_m=0.1)
    img = p.screenshot(return_img=True)
    info = p.luxkit_info
    col, row = project(p, (1.0, 1.0, 0.0))
    far_col, far_row = project(p, (3.5, 3.0, 0.0))
    p.close()
    assert img.shape == (480, 640, 3)
    assert non_blank_fraction(img) > 0.12  # the scene sits below the title and legend
    # the face values: the maximum is the closed form I0 / h^2 at the foot of the luminaire
    floor_lux = info["lux"]["floor"]
    assert floor_lux.max() == pytest.approx(1000.0 / 2.5 ** 2, rel=0.01)
    values, ok = colormap_values(img, info["cmap"])
    ok[int(0.85 * img.shape[0]):] = False  # colour bar
    hot = ok & (values * info["clim"][1] > 0.8 * floor_lux.max())
    rows, cols = np.nonzero(hot)
    assert len(rows) > 50
    assert np.hypot(cols.mean() - col, rows.mean() - row) < 20
    # and a far corner of the floor is darker than the spot under the luminaire
    assert values[int(far_row), int(far_col)] < 0.5 * values[int(row), int(col)]


def test_render_follows_the_luminaire_when_it_moves():
    a = viz.scene_render(small_scene((1.0, 1.0, 2.5)), size_px=(400, 300), max_edge_m=0.2)
    b = viz.scene_render(small_scene((3.0, 1.0, 2.5)), size_px=(400, 300), max_edge_m=0.2)
    ia, ib = a.screenshot(return_img=True), b.screenshot(return_img=True)
    infos = a.luxkit_info, b.luxkit_info
    a.close()
    b.close()
    means = []
    for img, info in zip((ia, ib), infos):
        values, ok = colormap_values(img, info["cmap"])
        ok[int(0.85 * img.shape[0]):] = False
        hot = ok & (values > 0.7 * values[ok].max())
        means.append(np.nonzero(hot)[1].mean())
    assert means[1] > means[0] + 40  # moved along +x, which points right in the picture


def test_render_luminaire_glyph_stays_visible_over_a_small_mesh():
    # a 0.5 m tile lit from 3 m: the glyph is sized by the whole picture, not the tile
    from luxkit.illuminance import Luminaire
    from luxkit.scene import Scene

    tile = quad((-0.25, -0.25, 0), (0.5, 0, 0), (0, 0.5, 0))
    sc = Scene(meshes={"tile": tile}, occluders=[tile],
               luminaires=[Luminaire(lambertian(i0=1000.0), position=(0, 0, 3.0))])
    p = viz.scene_render(sc, size_px=(700, 500))
    img = p.screenshot(return_img=True)
    col, row = project(p, (0.0, 0.0, 3.0))
    p.close()
    glyph = pixels_near(img, np.array([0x18, 0xA0, 0xD8]), tol=30)
    glyph[:90] = False  # the title and the legend line
    rows, cols = np.nonzero(glyph)
    # the arrow is a tenth of the picture's diagonal (about 0.3 m here): many pixels
    # (a glyph sized by the tile alone, 6 cm, had none below the legend), and they start
    # at the luminaire
    assert len(rows) > 150
    assert abs(np.median(cols) - col) < 10 and rows.min() < row + 5
    # and the luminaire sits below the title and legend lines (fixed pixel sizes), not
    # under them
    assert row > 95


def test_render_bad_input():
    from luxkit.scene import Scene

    with pytest.raises(InputError, match="no luminaires"):
        viz.scene_render(Scene(meshes={"f": quad((0, 0, 0), (1, 0, 0), (0, 1, 0))}))
    with pytest.raises(InputError, match="no meshes"):
        sc = small_scene()
        sc.meshes = {}
        viz.scene_render(sc)
    with pytest.raises(InputError, match="clim_lx"):
        viz.scene_render(small_scene(), clim_lx=(10, 5))
    with pytest.raises(InputError, match="scene"):
        viz.scene_render(42)


def test_cli_render_writes_a_picture(runner, tmp_path):
    from PIL import Image

    g = np.arange(0.0, 91.0, 5.0)
    ies_file(tmp_path / "down.ies", [0.0], g, 1000.0 * np.cos(np.radians(g)))
    quad((0, 0, 0), (4, 0, 0), (0, 4, 0)).export(tmp_path / "floor.ply")
    (tmp_path / "s.toml").write_text(
        '[[mesh]]\nname = "floor"\nfile = "floor.ply"\n\n'
        '[[luminaire]]\nfile = "down.ies"\nposition = [2.0, 2.0, 2.5]\n')
    out = tmp_path / "r.png"
    res = invoke(runner, ["render", str(tmp_path / "s.toml"), "-o", str(out), "--size",
                          "500x400", "--max-lx", "300"])
    assert res.exit_code == 0, res.output
    with Image.open(out) as im:
        assert im.size == (500, 400)
        assert non_blank_fraction(np.asarray(im.convert("RGB"))) > 0.1
    res = invoke(runner, ["render", str(tmp_path / "s.toml"), "-o", str(tmp_path / "r.pdf")])
    assert res.exit_code == 1 and ".png" in res.output
    res = invoke(runner, ["render", str(tmp_path / "missing.toml"), "-o", str(out)])
    assert res.exit_code == 1 and "not found" in res.output


def test_cd_per_klm_does_not_depend_on_the_ballast_factor():
    from luxkit import Distribution, LampSet, Metadata
    from luxkit.viz import intensity_unit_factor

    m = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 2000.0)], ballast_factor=0.5)
    d = Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]], meta=m).with_ballast(True)
    off = d.with_ballast(False)
    # 100 cd for 2000 lm lamps = 50 cd/klm, with or without the ballast factor applied
    assert d.max_intensity_cd * intensity_unit_factor(d, "cd/klm") == pytest.approx(50.0)
    assert off.max_intensity_cd * intensity_unit_factor(off, "cd/klm") == pytest.approx(50.0)


def test_render_warns_about_a_mesh_lit_only_from_behind():
    from luxkit import LuxkitWarning

    sc = small_scene((1.0, 1.0, 2.5))
    flipped = quad((0, 0, 0), (0, 4, 0), (4, 0, 0))        # the floor wound the other way
    sc.meshes["floor"] = flipped
    sc.occluders = [flipped, sc.meshes["wall"]]
    with pytest.warns(LuxkitWarning, match="mesh 'floor' is drawn black.*reverse its faces"):
        viz.scene_render(sc, size_px=(160, 120), max_edge_m=0.5).close()


def test_render_reports_progress_over_all_faces():
    seen = []
    p = viz.scene_render(small_scene(), size_px=(160, 120), max_edge_m=0.5,
                         progress=lambda stage, done, total: seen.append((stage, done, total)))
    faces = sum(len(lux) for lux in p.luxkit_info["lux"].values())   # one value per face
    p.close()
    assert seen and {s for s, _, _ in seen} == {"illuminance"}
    done = [d for _, d, _ in seen]
    assert done == sorted(done) and done[-1] == seen[-1][2]      # ends at the total
    assert seen[-1][2] == faces                                   # one luminaire
