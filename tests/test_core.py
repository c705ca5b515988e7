"""The photometry core of issue 11: the Distribution's evaluators, one rule per job."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

import luxkit
from cli.main import app
from luxkit import Distribution, LampSet, Metadata, Tilt
from luxkit._checks import check_angles, check_number, split_number_unit
from luxkit.distribution import bilinear, cell_search, lerp, require_distribution
from luxkit.jsonable import finite_or_none, json_ready


def _random_c(rng, n_c: int = 9, n_g: int = 19) -> Distribution:
    c = np.sort(rng.choice(np.arange(0.0, 360.0, 7.5), n_c, replace=False))
    g = np.sort(np.concatenate([[0.0, 180.0], rng.choice(np.arange(2.5, 180.0, 2.5), n_g - 2,
                                                         replace=False)]))
    return Distribution.from_arrays(c, g, rng.uniform(0.0, 500.0, (n_c, n_g)))


# ---------------------------------------------------------------------------
# evaluators owned by the Distribution
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("ptype", ["C", "B", "A"])
def test_intensity_grid_is_the_model_to_the_last_bit(ptype):
    rng = np.random.default_rng(11)
    h = np.array([-90.0, -30.0, 0.0, 45.0, 90.0]) if ptype != "C" else \
        np.array([0.0, 30.0, 90.0, 200.0, 330.0])
    v = np.array([-90.0, -40.0, 0.0, 40.0, 90.0]) if ptype != "C" else \
        np.array([0.0, 30.0, 90.0, 135.0, 180.0])
    d = Distribution.from_arrays(h, v, rng.uniform(0.0, 100.0, (5, 5)), photometric_type=ptype)
    hq = np.concatenate([rng.uniform(-400.0, 400.0, 7), d.h_deg[:3]])
    vq = np.concatenate([rng.uniform(-100.0, 190.0, 9), v])
    np.testing.assert_array_equal(d.intensity_grid(hq, vq),
                                  d.intensity_native(hq[:, None], vq[None, :]))
    # the grid planes (every h weight 0 or 1) take the fast path, same numbers
    mid = np.array([10.0, 33.3, 60.0]) if ptype == "C" else np.array([-33.3, 10.0, 60.0])
    np.testing.assert_array_equal(d.intensity_grid(d.h_deg, mid),
                                  d.intensity_native(d.h_deg[:, None], mid[None, :]))


def test_plane_rows_are_the_model_off_the_poles_and_each_planes_limit_at_them():
    d = _random_c(np.random.default_rng(5))
    c = np.array([0.0, 12.3, 90.0, 181.0, 359.0])
    rows = d.plane_rows(c)
    inner = (d.v_deg > 0) & (d.v_deg < 180) & np.concatenate([np.diff(d.v_deg) > 0, [True]])
    np.testing.assert_allclose(rows[:, inner], d.intensity(c[:, None], d.v_deg[inner][None, :]),
                               rtol=1e-14, atol=0)
    # at gamma 0 each plane's own value, not the pole mean
    np.testing.assert_allclose(rows[:, 0], d.intensity(c, 1e-9), rtol=1e-7)
    with pytest.raises(luxkit.InputError, match="type C"):
        Distribution.from_arrays([0.0, 90.0], [-90.0, 90.0], [[1.0, 1.0], [1.0, 1.0]],
                                 photometric_type="B").plane_rows([0.0])


def test_pole_values_are_what_the_model_returns_at_the_poles():
    d = _random_c(np.random.default_rng(8))
    lo, hi = d.pole_values_cd
    assert isinstance(lo, float) and isinstance(hi, float)
    assert np.all(d.intensity(np.array([0.0, 77.0, 300.0]), 0.0) == lo)
    assert np.all(d.intensity(np.array([0.0, 77.0, 300.0]), 180.0) == hi)


def test_bilinear_evaluator_and_its_compiled_twin_agree():
    from luxkit.illuminance import _fast_intensity_at

    d = _random_c(np.random.default_rng(2))
    i, t = cell_search(d.h_deg, np.array([3.0, 100.0]))
    j, u = cell_search(d.v_deg, np.array([44.0, 170.0]))
    i1 = np.minimum(i + 1, len(d.h_deg) - 1)
    np.testing.assert_array_equal(bilinear(d.intensity_cd, i, t, i1, j, u),
                                  d.intensity_native([3.0, 100.0], [44.0, 170.0]))
    dirs = np.random.default_rng(3).normal(size=(400, 3))
    np.testing.assert_allclose(_fast_intensity_at(d, dirs), d.intensity_at(dirs),
                               rtol=1e-9, atol=1e-9)
    assert lerp(2.0, 4.0, 0.25) == 2.5


def test_scaled_and_tilted_are_the_public_aliases():
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 1000.0)],
                    tilt=Tilt(1, np.array([0.0, 90.0]), np.array([1.0, 0.5])))
    d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 80.0, 10.0]], meta=meta)
    s = d.scaled(3.0)
    assert s.lamp_flux_lm == 3000.0 and s.scale == 3.0
    assert luxkit.output_ratios(s).lor == pytest.approx(luxkit.output_ratios(d).lor, rel=1e-15)
    assert d.scaled(3.0, with_lamps=False).lamp_flux_lm == 1000.0
    r = luxkit.rescale(d, luminaire_flux_lm=500.0)
    assert luxkit.luminous_flux(r) == pytest.approx(500.0, rel=1e-12)
    assert float(luxkit.tilted(d, 90.0).intensity(0.0, 0.0)) == 50.0
    assert float(d.tilted(90.0).intensity(0.0, 0.0)) == 50.0
    assert float(d.in_stored_units().with_scale(2.0).intensity(0.0, 0.0)) == 200.0
    with pytest.raises(luxkit.InputError, match="tilt_deg must be a finite number"):
        d.tilted(float("nan"))


def test_the_caches_are_not_written_into_the_frozen_instance():
    d = _random_c(np.random.default_rng(4))
    before = set(vars(d))
    luxkit.summary(d)
    added = set(vars(d)) - before
    # only the Distribution's own cached properties (expansion, candela, pole values,
    # interpolation indices) appear; no other module writes into the instance
    assert added <= {"_expanded", "intensity_cd", "_pole_values", "_index_cache"}


# ---------------------------------------------------------------------------
# one rule per job
# ---------------------------------------------------------------------------

def test_info_input_watts_is_the_efficacy_rule(tmp_path):
    """A hand-built IES distribution with lamp watts: the watts the efficacy divides by."""
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 1000.0, watts=24.0)])
    g = np.arange(0.0, 91.0, 5.0)
    d = Distribution.from_arrays([0.0], g, [400.0 * np.cos(np.radians(g))], meta=meta)
    info = luxkit.describe(d)
    assert info["input_watts"] == 24.0
    assert info["efficacy_lm_per_w"] == pytest.approx(info["total_flux_lm"] / 24.0, rel=1e-15)
    assert info["input_watts"] == luxkit.photometry.input_watts(d)


def test_info_json_is_describe_of_the_file(tmp_path):
    d = Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 50.0, 0.0]])
    path = tmp_path / "a.ies"
    luxkit.write(d, path)
    res = CliRunner().invoke(app, ["info", "--json", str(path)])
    assert res.exit_code == 0, res.output
    dist = luxkit.read(path)
    # describe, plus the catalogue UGR pair (luxkit.glare sits above the photometry package),
    # the ballast factor the figures include and the colour (none for this file)
    expected = json_ready({**luxkit.describe(dist),
                           "ugr_4h8h_70_50_20": luxkit.glare.catalogue_ugr(dist),
                           "ballast_factor_applied": dist.operating_factor, "colour": None})
    assert json.loads(res.stdout) == expected
    s = luxkit.summary(luxkit.read(path))
    assert list(s.as_dict()) == list(luxkit.photometry.report.SUMMARY_KEYS)
    assert s.lor is s["lor"] and type(s.as_dict()) is dict


def test_json_values_are_cleaned_in_one_place():
    assert json_ready({"a": np.array([1.0, np.nan]), 2: np.int64(3), "t": (np.bool_(False),)}) \
        == {"a": [1.0, None], "2": 3, "t": [False]}
    assert finite_or_none(np.float32(math.inf)) is None


@pytest.mark.parametrize("value, kw, message", [
    ("x", {}, "spin must be a finite number, found 'x'"),
    (True, {}, "spin must be a finite number, found True"),
    (0.0, {"low": 0.0, "low_open": True}, "spin must be a finite number > 0, found 0.0"),
    (1.5, {"low": 0.0, "high": 1.0}, "spin must be a finite number >= 0 and <= 1, found 1.5"),
])
def test_check_number_says_what_was_expected(value, kw, message):
    with pytest.raises(luxkit.InputError) as exc:
        check_number(value, "spin", **kw)
    assert str(exc.value) == message


def test_angle_lists_number_with_unit_and_distributions():
    assert check_angles(5, "c").tolist() == [5.0]
    with pytest.raises(luxkit.InputError, match="finite angles"):
        check_angles([[1.0]], "c")
    assert split_number_unit("3.5 m") == (3.5, "m")
    assert luxkit.units.parse_length("10ft") == pytest.approx(3.048)
    assert luxkit.spectrum.parse_wavelength("0.555 um") == 555.0
    with pytest.raises(luxkit.InputError, match="dist must be a luxkit Distribution"):
        require_distribution({"intensity_cd": 1, "photometric_type": "C"})
    with pytest.raises(luxkit.InputError, match="must be a luxkit Distribution"):
        luxkit.luminous_flux("downlight.ies")


def test_isolux_grid_is_luxkit_illuminance_on_the_plane():
    from luxkit import viz

    g = np.arange(0.0, 181.0, 5.0)
    d = Distribution.from_arrays([0.0, 90.0], g, [np.cos(np.radians(g)).clip(0) * 900,
                                                  np.cos(np.radians(g)).clip(0) * 600])
    grid = viz.isolux_grid(d, height_m=2.5, extent_m=4.0)
    xx, yy = np.meshgrid(grid.x_m, grid.y_m)
    pts = np.column_stack([xx.ravel(), yy.ravel(), np.full(xx.size, -2.5)])
    expected = luxkit.illuminance(pts, [0.0, 0.0, 1.0],
                                  [luxkit.Luminaire(d, position=(0.0, 0.0, 0.0))])
    # the diagram evaluates E = I |h| / D^3 itself (no compiled kernel): the same to rounding
    np.testing.assert_allclose(grid.lux, expected.reshape(xx.shape), rtol=1e-12, atol=0)


def test_inverse_square_cosine_is_the_point_source_over_a_plane():
    """E = I cos^3(gamma) / h^2 for a point source h above a plane (brief's closed form)."""
    from luxkit.geometry import inverse_square_cosine
    h, x = 2.5, np.array([0.0, 1.0, 4.0, 10.0])
    d = np.hypot(h, x)
    gamma = np.degrees(np.arctan2(x, h))
    assert np.allclose(inverse_square_cosine(d, gamma), np.cos(np.radians(gamma)) ** 3 / h ** 2,
                       rtol=1e-14)
    assert inverse_square_cosine(3.0, 90.0) == 0.0


def test_type_b_maximum_above_a_gamma_agrees_with_dense_sampling():
    """Cutoff's max over gamma >= 80 / 90 for a type B file: nodes plus the cone edge
    against the model sampled every 0.1 x 0.05 deg (a lower bound that converges)."""
    from luxkit.photometry import codes
    h = np.arange(-90.0, 91.0, 10.0)
    v = np.arange(-90.0, 91.0, 5.0)
    hh, vv = np.meshgrid(h, v, indexing="ij")
    cd = 1000.0 * np.cos(np.radians(hh - 30.0)) ** 2 * np.cos(np.radians(vv + 20.0)) ** 4 + 5.0
    d = Distribution.from_arrays(h, v, cd, photometric_type="B")
    got = codes._max_at_or_above(d, [80.0, 90.0])
    c = np.arange(0.0, 360.0, 0.1)
    for gd, value in zip((80.0, 90.0), got):
        g = np.arange(gd, 180.0001, 0.05)
        dense = float(np.max(d.intensity(c[:, None], g[None, :])))
        assert dense - 1e-9 <= value <= dense * (1 + 1e-3)


def test_the_first_measured_angle_keeps_its_value():
    """Data that start above 0 (an uplight, gamma 90..180): the model holds the measured
    value at gamma 90 itself and zero just below it (the step used to give the zero at
    the measured angle); the flux of a uniform upper hemisphere stays 2 pi I."""
    g = np.arange(90.0, 181.0, 10.0)
    d = Distribution.from_arrays([0.0], g, [np.full_like(g, 100.0)])
    assert float(d.intensity(0.0, 90.0)) == 100.0
    assert float(d.intensity(0.0, 90.0 - 1e-9)) == 0.0
    assert float(d.intensity_grid([0.0, 45.0], [90.0]).min()) == 100.0
    assert abs(luxkit.luminous_flux(d) / (2 * math.pi * 100.0) - 1) < 1e-12
    lum = luxkit.Luminaire(d, position=(0.0, 0.0, 0.0))
    wall = luxkit.illuminance([[2.0, 0.0, 0.0]], [[-1.0, 0.0, 0.0]], [lum])[0]
    assert abs(wall - 100.0 / 4.0) < 1e-9  # horizontal ray onto a wall facing it: I / d^2


def test_row_interpolation_at_knots_is_the_formula_bit_for_bit():
    """distribution._interp_rows takes the stored rows when every query is a stored angle
    (as in every symmetric expansion): the same bits as (1 - t) f[i] + t f[i + 1], and the
    formula itself where a query falls inside a cell or a row holds a negative zero."""
    from luxkit.distribution import _interp_rows, cell_search

    rng = np.random.default_rng(3)
    x = np.array([0.0, 5.0, 5.0, 10.0, 22.5, 45.0, 90.0])
    rows = rng.uniform(0, 500, (len(x), 7))
    for query in (x, x[::-1], np.array([0.0, 90.0, 22.5, 5.0]), np.array([2.5, 5.0, 60.0])):
        for r in (rows, np.where(rows > 250, rows, 0.0), np.where(rows > 250, rows, -0.0)):
            i, t = cell_search(x, query)
            want = (1.0 - t[:, None]) * r[i] + t[:, None] * r[i + 1]
            assert _interp_rows(query, x, r).tobytes() == want.tobytes()
