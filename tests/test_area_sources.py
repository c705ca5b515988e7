"""Luminous areas near the work plane (issue 26): luxkit.light's area sources.

Independent truths: the Lambertian closed forms (a disc on its axis, E = pi L
sin^2(alpha); Howell's configuration factors of a rectangle, parallel and
perpendicular to a point element, by superposition of corner rectangles), Radiance
emitting from the files' own openings (benchmarks/radiance_area.py wrote
tests/data/area_radiance.json: ies2rad without -i, rtrace -ab 0, 5 mm pieces; its own
error there: 0.2 % against the same closed forms, 0.12 % between 5 and 10 mm pieces),
an exact half shadow, and the flux bookkeeping of a closed room.
"""

from __future__ import annotations

import dataclasses
import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import trimesh

import luxkit
from conftest import CORPUS, REPO
from luxkit.distribution import Distribution, LuminousOpening, Metadata
from luxkit.errors import InputError, LuxkitWarning
from luxkit.illuminance import Luminaire, Occluder, illuminance
from luxkit.light import NearFieldLog, area_model, far_distance_m, plan
from luxkit.light.area import opening_facets
from luxkit.photometry import luminous_flux

L_CD_M2 = 1000.0
OFFICE = REPO / "data" / "scenes" / "office.toml"
RADIANCE = json.loads((REPO / "tests" / "data" / "area_radiance.json").read_text())


def lambertian(shape: str, length: float, width: float) -> Distribution:
    """A downward Lambertian emitter of luminance L_CD_M2 with that opening (0.25 degree
    steps: the bilinear model of cos is within 1e-5 of it)."""
    g = np.arange(0.0, 90.01, 0.25)
    area = length * width if shape == "rectangular" else math.pi * length * width / 4.0
    cd = L_CD_M2 * area * np.cos(np.radians(g))
    cd[-1] = 0.0
    meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening(shape, length, width, 0.0))
    return Distribution.from_arrays([0.0], g, [cd], meta=meta)


# --- Howell's catalogue: configuration factors of a rectangle from a point element ----

def _parallel_corner(a, b, c):
    """Element a distance c below a corner of a parallel a x b rectangle (Howell B-1)."""
    x, y = a / c, b / c
    return (x / np.sqrt(1 + x * x) * np.arctan(y / np.sqrt(1 + x * x))
            + y / np.sqrt(1 + y * y) * np.arctan(x / np.sqrt(1 + y * y))) / (2 * math.pi)


def _perpendicular_corner(along, away, c):
    """Element in a plane perpendicular to a rectangle, a distance c from the rectangle's
    plane, opposite a corner: ``along`` the rectangle's side on the planes' line,
    ``away`` its side perpendicular to it (Howell B-3, X = away/along, Y = c/along)."""
    x, y = away / along, c / along
    r = np.sqrt(x * x + y * y)
    return (np.arctan(1 / y) - y / r * np.arctan(1 / r)) / (2 * math.pi)


def _signed(f, lo, hi, *rest):
    """Superposition over one side of a corner formula: the strip [lo, hi] (lo < hi)."""
    def part(t):
        return np.sign(t) * f(np.abs(t), *rest) if np.ndim(t) else \
            (math.copysign(1.0, t) * f(abs(t), *rest) if t != 0 else 0.0)
    return part(hi) - part(lo)


def howell_parallel(x0, y0, depth, length, width):
    """E (lux) at (x0, y0, -depth), facing up, under the Lambertian rectangle
    [-l/2, l/2] x [-w/2, w/2] in z = 0: pi L F, F by superposition of corners."""
    f = 0.0
    for xa, xs in ((length / 2 - x0, 1), (-length / 2 - x0, -1)):
        for ya, ys in ((width / 2 - y0, 1), (-width / 2 - y0, -1)):
            if xa != 0 and ya != 0:
                f += xs * ys * np.sign(xa) * np.sign(ya) * _parallel_corner(abs(xa), abs(ya),
                                                                             depth)
    return math.pi * L_CD_M2 * f


def howell_perpendicular(x0, y0, depth, length, width):
    """E at (x0, y0, -depth) on a vertical receiver facing -x, beyond or under the
    rectangle: it sees the part x < x0, i.e. [-l/2, min(x0, l/2)] (as the strip
    [-l/2, x0] minus [l/2, x0] when x0 > l/2), split at y0."""
    def strip_from_line(away):   # a rectangle x in [x0 - away, x0], y in [-w/2, w/2]
        f = 0.0
        for ya in (width / 2 - y0, y0 + width / 2):
            if ya > 0:
                f += _perpendicular_corner(ya, away, depth)
            elif ya < 0:
                f -= _perpendicular_corner(-ya, away, depth)
        return f
    f = strip_from_line(x0 + length / 2)
    if x0 > length / 2:
        f -= strip_from_line(x0 - length / 2)
    return math.pi * L_CD_M2 * f


def test_howell_formulas_are_the_contour_integral():
    # the test's own closed forms, checked once against Lambert's contour integral
    def contour(q, n, v):
        r = v - q
        r1 = np.roll(r, -1, axis=0)
        cr = np.cross(r, r1)
        th = np.arccos(np.clip((r * r1).sum(1) / np.linalg.norm(r, axis=1)
                               / np.linalg.norm(r1, axis=1), -1, 1))
        return abs(0.5 * L_CD_M2 * (th * (cr @ n) / np.linalg.norm(cr, axis=1)).sum())
    v = np.array([[-0.3, -0.1, 0], [0.3, -0.1, 0], [0.3, 0.1, 0], [-0.3, 0.1, 0.0]])
    for x0, y0, d in ((0.0, 0.0, 0.5), (0.4, 0.25, 0.2), (-1.0, 0.05, 2.0)):
        assert howell_parallel(x0, y0, d, 0.6, 0.2) == pytest.approx(
            contour(np.array([x0, y0, -d]), np.array([0, 0, 1.0]), v), rel=1e-12)
    for x0, y0, d in ((0.1, 0.0, 0.5), (0.5, 0.3, 0.2), (2.0, -0.05, 1.0)):
        x1 = min(x0, 0.3)                   # the part in front of the receiver's plane
        seen = np.array([[-0.3, -0.1, 0], [x1, -0.1, 0], [x1, 0.1, 0], [-0.3, 0.1, 0.0]])
        assert howell_perpendicular(x0, y0, d, 0.6, 0.2) == pytest.approx(
            contour(np.array([x0, y0, -d]), np.array([-1.0, 0, 0]), seen), rel=1e-12)


# --- closed forms ---------------------------------------------------------------------

DEPTHS = np.geomspace(0.05, 10.0, 24)


def test_lambertian_disc_on_its_axis():
    diameter = 0.5
    lum = Luminaire(lambertian("circular", diameter, diameter), position=(0, 0, 0))
    pts = np.c_[np.zeros_like(DEPTHS), np.zeros_like(DEPTHS), -DEPTHS]
    e = illuminance(pts, [0, 0, 1], [lum])
    a2 = (diameter / 2) ** 2
    exact = math.pi * L_CD_M2 * a2 / (a2 + DEPTHS ** 2)      # pi L sin^2(alpha)
    rel = np.abs(e / exact - 1)
    assert rel.max() < 0.005                                # the bound
    assert rel.max() < 2e-3                                 # what the rule keeps (near_field)
    # the point source (what luxkit did before) is 26 x too high at 5 cm: (a^2 + h^2) / h^2
    point = illuminance(pts, [0, 0, 1], [dataclasses.replace(lum, point_source=True)])
    assert point[0] / exact[0] == pytest.approx(1 + a2 / DEPTHS[0] ** 2, rel=1e-3)


@pytest.mark.parametrize("size", [(0.6, 0.3), (1.2, 0.2)], ids=["0.6x0.3", "1.2x0.2"])
def test_lambertian_rectangle_off_axis_howell(size):
    length, width = size
    lum = Luminaire(lambertian("rectangular", length, width), position=(0, 0, 0))
    rows = [(fx * length, fy * width, d) for d in DEPTHS
            for fx, fy in ((0, 0), (0.3, 0.2), (0.5, 0.5), (0.8, 0.1), (1.5, 1.0), (3.0, 0.0))]
    pts = np.array([(x, y, -d) for x, y, d in rows])
    e = illuminance(pts, [0, 0, 1], [lum])
    exact = np.array([howell_parallel(x, y, d, length, width) for x, y, d in rows])
    assert np.max(np.abs(e / exact - 1)) < 2e-3
    # beside it: vertical receivers facing back, in planes that cut the opening or not
    rows = [(fx * length, fy * width, d) for d in DEPTHS
            for fx, fy in ((0.1, 0.0), (0.45, 0.3), (0.55, 0.0), (1.0, 0.5), (2.5, 0.0))]
    pts = np.array([(x, y, -d) for x, y, d in rows])
    e = illuminance(pts, [-1.0, 0, 0], [lum])
    exact = np.array([howell_perpendicular(x, y, d, length, width) for x, y, d in rows])
    assert np.max(np.abs(e / exact - 1)) < 2e-3


def test_far_away_the_area_is_the_point_source():
    # at 20 x the opening's size (its enclosing sphere's diameter) luxkit uses the point
    # source; the exact integral (Howell) is that within 0.05 % up to 20 degrees off the
    # axis (0.06 % at 40), and within 0.25 % at any angle (a long Lambertian opening
    # seen at 85 degrees along its length: the point source itself is 0.20 % off there,
    # the physics, not the rule) - well inside the 0.5 % bound of the closed forms
    for length, width in ((1.2, 0.2), (0.6, 0.6)):
        lum = Luminaire(lambertian("rectangular", length, width), position=(0.0, 0.0, 0.0))
        size = area_model(lum.dist).size_m
        assert far_distance_m(area_model(lum.dist)) <= 20 * size
        theta, phi = np.meshgrid(np.radians([0, 20, 40, 60, 75, 85]), np.radians([0, 45, 90]))
        r = 20 * size
        pts = np.c_[(r * np.sin(theta) * np.cos(phi)).ravel(),
                    (r * np.sin(theta) * np.sin(phi)).ravel(), -(r * np.cos(theta)).ravel()]
        e = illuminance(pts, [0, 0, 1], [lum])
        np.testing.assert_array_equal(
            e, illuminance(pts, [0, 0, 1], [dataclasses.replace(lum, point_source=True)]))
        exact = np.array([howell_parallel(x, y, -z, length, width) for x, y, z in pts])
        rel = np.abs(e / exact - 1)
        assert rel[theta.ravel() <= np.radians(20)].max() < 5e-4
        assert rel.max() < 2.5e-3
    for dist in (lambertian("circular", 0.5, 0.5),
                 luxkit.read(REPO / "data" / "ies_samples" / "office.ies")):
        model = area_model(dist)
        far = far_distance_m(model)
        assert far <= 20 * model.size_m
        d = np.random.default_rng(7).normal(size=(200, 3))
        d[:, 2] = -np.abs(d[:, 2])
        d /= np.linalg.norm(d, axis=1)[:, None]
        assert len(plan(model, d * 20 * model.size_m).near) == 0
        assert len(plan(model, d * 0.98 * far).near) > 0     # the switch is where it says


# --- Radiance, three real files and the sample ----------------------------------------

@pytest.mark.parametrize("key", sorted(RADIANCE["files"]))
def test_against_radiance_emitting_from_the_opening(key):
    ref = RADIANCE["files"][key]
    path = CORPUS / ref["file"] if not ref["file"].startswith("data/") else REPO / ref["file"]
    if not path.is_file():
        pytest.skip(f"{ref['file']} not present")
    pts, nrm = np.array(RADIANCE["points"]), np.array(RADIANCE["normals"])
    rad = np.array(ref["lux"])
    big = rad > 0.01 * rad.max()
    assert big.sum() > 50
    lum = Luminaire(luxkit.read(path), position=(0.0, 0.0, 0.0))
    rel = np.abs(illuminance(pts, nrm, [lum])[big] / rad[big] - 1)
    assert rel.max() < 0.02, f"worst {rel.max():.2%} at {pts[big][np.argmax(rel)]}"
    assert rel.max() < 0.01                     # measured: at most 0.77 %
    # Radiance's own uncertainty there is far below the tolerance
    assert ref["coarse_max_rel"] < 0.002
    # the point source misses by far more near the opening
    point = illuminance(pts, nrm, [dataclasses.replace(lum, point_source=True)])
    assert np.max(np.abs(point[big] / rad[big] - 1)) > 0.5


# --- the sample office --------------------------------------------------------------

def test_office_desk_top_changes_by_the_near_field_and_agrees_with_radiance():
    # Radiance (benchmarks/radiance_area.py --office-only --office 10,512): the direct
    # light from the openings (ies2rad without -i, 10 mm pieces, -ab 0); the
    # interreflections -ab 10 -ad 512 -aa 0 -lw 1e-9 -lr 100 with the desk light's
    # opening as a 5 cm grid of 5 mm -i spheres (Radiance's emitting polygons are black to
    # ambient rays and hide the ceiling above the light from the desk: 14 % less first
    # bounce; luxkit's luminaires, like the point reference's -i spheres, hide nothing).
    # At -ad 512 the point reference's desk-top Eavg is within 0.01 % of -ad 2048
    # (docs/radiosity.md)
    ref = RADIANCE["office"]
    area = luxkit.load_scene(OFFICE)
    point = luxkit.load_scene(OFFICE)
    point.luminaires[:] = [dataclasses.replace(lum, point_source=True)
                           for lum in point.luminaires]
    res = area.compute()
    desk = {s.name: s for s in res.stats}["desk top"]
    direct = {s.name: s for s in res.direct_stats}["desk top"]
    before = {s.name: s for s in point.compute(interreflections=False).stats}["desk top"]
    # the near-field correction: the 1.2 m desk light 1.45 m above gives 3 % less
    assert direct.e_avg_lx / before.e_avg_lx - 1 == pytest.approx(-0.030, abs=0.003)
    assert direct.e_avg_lx == pytest.approx(ref["direct_avg_lx"], rel=0.002)
    assert desk.e_avg_lx == pytest.approx(ref["total_avg_lx"], rel=0.01)   # measured 0.03 %
    assert desk.e_avg_lx - direct.e_avg_lx == pytest.approx(ref["indirect_avg_lx"], rel=0.02)
    # the point source's direct light is off Radiance's area source by the correction
    assert abs(before.e_avg_lx / ref["direct_avg_lx"] - 1) > 0.025
    rows = {r["luminaire"]: r for r in res.area_sources}
    assert rows["desk light"]["model"] == "area" and rows["desk light"]["points"] > 0
    assert rows["downlight"]["copies"] == 6


# --- the rule, the facets, the options -------------------------------------------------

def test_sub_sources_only_where_the_rule_asks():
    model = area_model(luxkit.read(REPO / "data" / "ies_samples" / "office.ies"))
    depths = np.array([0.05, 0.2, 0.5, 1.45, 3.0, 8.0, 19.0, 21.0, 50.0])
    p = plan(model, np.c_[np.zeros_like(depths), np.zeros_like(depths), -depths])
    counts = np.zeros(len(depths), dtype=int)
    for pairs in p.pairs:
        counts[p.near] += np.bincount(pairs.point, minlength=len(p.near))
    assert list(p.near) == [0, 1, 2, 3, 4, 5, 6]       # beyond 20.3 m: the point source
    assert np.all(np.diff(counts[:7]) <= 0) and counts[0] > 10 * counts[5] > 0
    assert p.capped == 0


def test_solid_facets_add_up_to_the_file_in_every_direction():
    g = np.arange(0.0, 181.0, 5.0)
    c = np.arange(0.0, 361.0, 30.0)
    cd = 100 + 50 * np.cos(np.radians(g))[None, :] * (1 + 0.3 * np.cos(np.radians(c)))[:, None]
    rng = np.random.default_rng(3)
    d = rng.normal(size=(500, 3))
    for shape, dims in (("box", (0.6, 0.3, 0.1)), ("vertical cylinder", (0.3, 0.3, 0.2)),
                        ("horizontal cylinder along y", (0.2, 1.0, 0.2)),
                        ("sphere", (0.3, 0.3, 0.3))):
        meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening(shape, *dims))
        dist = Distribution.from_arrays(c, g, cd, meta=meta)
        model = area_model(dist)
        assert not model.flat and len(model.dists) == len(opening_facets(dist))
        total = sum(f.intensity_at(d) for f in model.dists)
        np.testing.assert_allclose(total, dist.intensity_at(d), rtol=1e-9)
        # the faces' areas: the box's six, the sphere's polyhedron close to 4 pi r^2
        area = sum(f.measure for f in model.facets)
        if shape == "box":
            assert area == pytest.approx(2 * (0.18 + 0.06 + 0.03))
        if shape == "sphere":
            assert area == pytest.approx(4 * math.pi * 0.15 ** 2, rel=0.04)  # 3.2 % inside
        # and far away the area model is the point source
        lum = Luminaire(dist, position=(0, 0, 0))
        q = d[:20] * 30
        np.testing.assert_array_equal(
            illuminance(q, -d[:20], [lum]),
            illuminance(q, -d[:20], [dataclasses.replace(lum, point_source=True)]))


def test_no_opening_stays_a_point_source():
    g = np.arange(0.0, 91.0, 5.0)
    dist = Distribution.from_arrays([0.0], g, [np.full(len(g), 1000.0)])
    lum = Luminaire(dist, position=(0, 0, 0.1))
    assert lum.area is None
    pts = np.array([[0.0, 0.0, 0.0], [0.05, 0.0, 0.0]])
    d2 = 0.1 ** 2 + 0.05 ** 2
    cos = 0.1 / math.sqrt(d2)
    # I cos / d^2 of the point, even 5 cm off (an area would give less)
    assert illuminance(pts, [0, 0, 1], [lum]) == pytest.approx(
        [1000 / 0.01, 1000 * cos / d2], rel=1e-12)


def test_soft_shadow_of_a_plate_that_hides_half_the_opening():
    lum = Luminaire(lambertian("rectangular", 0.6, 0.3), position=(0, 0, 0))
    plate = trimesh.creation.box(bounds=[(0.0, -2.0, -0.51), (2.0, 2.0, -0.49)])
    q = np.array([[0.0, 0.0, -1.0]])
    e = illuminance(q, [0, 0, 1], [lum], Occluder(plate))
    # from q the plate covers exactly the directions with x > 0: the half x < 0 lights it
    half = howell_parallel(-0.15, 0.0, 1.0, 0.3, 0.3)
    assert e[0] == pytest.approx(half, rel=3e-3)
    # the point source is either wholly lit or wholly hidden: not the half
    point = illuminance(q, [0, 0, 1], [dataclasses.replace(lum, point_source=True)],
                        Occluder(plate))
    assert abs(point[0] / half - 1) > 0.5


def test_interreflections_take_their_direct_light_from_the_area_model():
    import sys
    sys.path.insert(0, str(REPO / "tests"))
    from _radiance_rooms import box_room
    from luxkit import radiosity

    dist = luxkit.read(REPO / "data" / "ies_samples" / "office.ies")
    room = box_room((4.0, 3.0, 2.8))
    lum = Luminaire(dist, position=(2.0, 1.5, 2.5))          # 0.3 m under the ceiling
    sol = radiosity.solve([(room, 0.0)], [lum])
    # exact bookkeeping: a closed room's patches receive the emitted flux
    assert (sol.direct_lx * sol.areas_m2).sum() == pytest.approx(
        luminous_flux(dist) * lum.scale, rel=1e-9)
    # the ceiling over the luminaire gets the opening's light, not the point's
    ceiling = np.flatnonzero(sol.triangles.mean(axis=1)[:, 2] > 2.79)
    top = ceiling[np.argmax(sol.direct_lx[ceiling])]
    centre = sol.triangles[top].mean(axis=0)[None, :]
    area = illuminance(centre, [0, 0, -1], [lum])[0]
    point = illuminance(centre, [0, 0, -1], [dataclasses.replace(lum, point_source=True)])[0]
    assert abs(point / area - 1) > 0.3
    assert sol.direct_lx[top] == pytest.approx(area, rel=0.03)


def test_point_source_option(tmp_path):
    scene = OFFICE.read_text()
    (tmp_path / "luminaires").mkdir()
    for f in ("downlight.ies", "office.ies"):
        (tmp_path / "luminaires" / f).write_bytes((OFFICE.parent / "luminaires" / f).read_bytes())
    for f in ("room.ply", "window_wall.ply", "floor.ply", "desk.ply"):
        (tmp_path / f).write_bytes((OFFICE.parent / f).read_bytes())
    one = tmp_path / "one.toml"
    one.write_text(scene.replace('name = "desk light"', 'name = "desk light"\npoint_source = true'))
    sc = luxkit.load_scene(one)
    assert [lum.point_source for lum in sc.luminaires] == [False] * 6 + [True]
    every = tmp_path / "every.toml"
    every.write_text("point_source = true\n" + scene)
    assert all(lum.point_source for lum in luxkit.load_scene(every).luminaires)
    both = tmp_path / "both.toml"
    both.write_text("point_source = true\n" + scene.replace(
        'name = "desk light"', 'name = "desk light"\npoint_source = false'))
    assert [lum.point_source for lum in luxkit.load_scene(both).luminaires] == [True] * 6 + [False]
    bad = tmp_path / "bad.toml"
    bad.write_text(scene.replace('name = "desk light"', 'name = "desk light"\npoint_source = 1'))
    with pytest.raises(InputError, match=r"\[\[luminaire\]\] #2: expected 'point_source' as "
                                         r"true or false, found 1"):
        luxkit.load_scene(bad)
    with pytest.raises(InputError, match="point_source must be True or False, found 'yes'"):
        Luminaire(sc.luminaires[0].dist, position=(0, 0, 1), point_source="yes")


def test_an_implausible_opening_is_used_as_given_and_noted():
    g = np.arange(0.0, 91.0, 1.0)
    meta = Metadata("ies", "LM-63-2002", opening=LuminousOpening("circular", 2.0, 2.0, 0.0))
    spot = Distribution.from_arrays([0.0], g, [1e4 * np.exp(-(g / 5.0) ** 2)], meta=meta)
    lum = Luminaire(spot, position=(0, 0, 0), name="spot")
    assert "beam" in lum.area.note
    log = NearFieldLog()
    with pytest.warns(LuxkitWarning, match="luminaire 'spot': a 2 m luminous opening for a "
                                           "8.3 degree beam"):
        e = illuminance([[0.0, 0.0, -1.0]], [0, 0, 1], [lum], near_field=log)
    assert log.as_list()[0].note == lum.area.note
    # used as given: the same light as without the note, which is the area model's
    assert e[0] != pytest.approx(illuminance([[0.0, 0.0, -1.0]], [0, 0, 1],
                                             [dataclasses.replace(lum, point_source=True)])[0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        illuminance([[0.0, 0.0, -100.0]], [0, 0, 1], [lum])   # far: no area, no note


def test_cli_reports_the_area_sources():
    from typer.testing import CliRunner

    from cli.main import app

    res = CliRunner().invoke(app, ["illuminance", str(OFFICE), "--direct-only", "--json"])
    assert res.exit_code == 0, res.output
    rows = {r["luminaire"]: r for r in json.loads(res.stdout)["area_sources"]}
    desk = rows["desk light"]
    assert desk["opening"] == "rectangular 1.2 x 0.2 m" and desk["model"] == "area"
    assert desk["far_distance_m"] == pytest.approx(1.2166 / 0.06, rel=1e-3)
    assert desk["max_correction_lx"] > 10 and desk["where"]
    text = CliRunner().invoke(app, ["illuminance", str(OFFICE), "--direct-only"]).stdout
    assert "luminous openings" in text and "rectangular 1.2x0.2 m" in text


def test_the_project_report_names_the_area_sources():
    from luxkit.report.project import NOT_MODELLED, ProjectReport, project_sheet

    sc = luxkit.load_scene(OFFICE)
    res = sc.compute(interreflections=False)
    sheet = project_sheet(ProjectReport.build(sc, res, observers=[], render=False))
    blocks = [b for sec in sheet.sections for b in sec.blocks]
    (facts,) = [b for b in blocks if getattr(b, "title", "") == "Luminous openings"]
    rows = dict(facts.rows)
    desk = {r["luminaire"]: r for r in res.area_sources}["desk light"]
    assert rows["desk light (rectangular 1.2 x 0.2 m)"].startswith(
        f"area source at {desk['points']} points within 20.28 m; largest change "
        f"{desk['max_correction_lx']:+.1f} lx")
    method = [b for b in blocks if getattr(b, "title", "") == "Method"][0].lines[0]
    assert "the opening itself emits" in method and "point source at its" not in method
    assert not any("Luminaire size" in line for line in NOT_MODELLED)
