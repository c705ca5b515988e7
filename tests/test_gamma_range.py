"""Type C gamma (vertical) lists that cover part of the sphere (issue 14).

- IES: a list that reaches gamma 90 (starts within 0..90, ends within 90..180, e.g.
  0..140) reads in strict mode with a note that nothing is emitted outside it; one
  that stops short of 90 (0..60, 100..180) is a problem.
- The model is 0 outside the stored range: the flux of an isotropic source over
  gamma a..b is 2 pi I (cos a - cos b).
- The writers never write a list luxkit refuses and never change the flux by
  more than 1e-9: EULUMDAT gets a zero at gamma 0 (line 29 starts at 0) and IES a
  zero at gamma 90 for lists that stop short of it, each with a zero just beside
  the data so the step stays a step.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import luxkit
from luxkit import Distribution, ParseError
from luxkit.photometry import luminous_flux
from luxkit.resample import EDGE_STEPS_DEG, closed_gamma

I_CD = 100.0


def ies_text(gamma, values, h=(0.0,)):
    """An LM-63-2002 type C file, absolute candela."""
    rows = np.broadcast_to(np.asarray(values, dtype=float), (len(h), len(gamma)))
    lines = ["IESNA:LM-63-2002", "[TEST] t", "[TESTLAB] t", "[ISSUEDATE] t", "[MANUFAC] t",
             "TILT=NONE", f"1 -1 1 {len(gamma)} {len(h)} 1 2 0 0 0", "1 1 10",
             " ".join(f"{g:g}" for g in gamma), " ".join(f"{c:g}" for c in h)]
    lines += [" ".join(repr(float(x)) for x in row) for row in rows]
    return "\r\n".join(lines) + "\r\n"


def ldt_text(gamma, values, *, isym=1, c_all=(0.0,)):
    """A EULUMDAT file with one 2000 lm lamp set; ``values`` in cd/klm, stored planes x gamma."""
    head = ["ACME", "1", str(isym), str(len(c_all)), "0", str(len(gamma)), "0", "rep", "lum",
            "no", "f.ldt", "date", "100", "0", "30", "80", "0", "0", "0", "0", "0", "100",
            "85", "1", "0", "1", "1", "LED", "2000", "3000K", "80", "20"]
    tail = ["0.5"] * 10 + [repr(float(c)) for c in c_all] + [repr(float(g)) for g in gamma]
    tail += [repr(float(x)) for x in np.ravel(values)]
    return "\n".join(head + tail) + "\n"


def isotropic_flux(a_deg, b_deg, i_cd=I_CD):
    """Closed form: 2 pi I (cos a - cos b)."""
    return 2 * np.pi * i_cd * (np.cos(np.radians(a_deg)) - np.cos(np.radians(b_deg)))


def roundtrip(dist, tmp_path, *exts):
    """dist written and read back (strictly) through each extension in turn."""
    cur = dist
    for k, ext in enumerate(exts):
        out = tmp_path / f"step{k}{ext}"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            luxkit.write(cur, out, lossy="allow")
        cur = luxkit.read(out)
    return cur


# -- reading IES ----------------------------------------------------------------

@pytest.mark.parametrize("gamma, quiet_side", [
    (np.arange(0.0, 141.0, 10.0), "above gamma 140"),
    (np.arange(0.0, 101.0, 5.0), "above gamma 100"),
    (np.arange(30.0, 181.0, 10.0), "below gamma 30"),
    (np.linspace(10.0, 170.0, 17), "below gamma 10 and above gamma 170"),
], ids=["0..140", "0..100", "30..180", "10..170"])
def test_ies_gamma_reaching_the_horizon_reads_strictly_with_a_note(gamma, quiet_side):
    d = luxkit.parse(ies_text(gamma, I_CD), format="ies", source="partial.ies")
    notes = [w for w in d.warnings if "vertical angles" in w.message]
    assert len(notes) == 1
    assert quiet_side in notes[0].message and "emits nothing" in notes[0].message
    assert notes[0].line == 9  # the vertical-angle line
    # the model: the data inside, 0 outside
    assert float(d.intensity(0.0, gamma[0] + 1.0)) == pytest.approx(I_CD)
    assert float(d.intensity(0.0, gamma[-1] - 1.0)) == pytest.approx(I_CD)
    if gamma[-1] < 180:
        assert float(d.intensity(0.0, gamma[-1] + 0.5)) == 0.0
    if gamma[0] > 0:
        assert float(d.intensity(0.0, gamma[0] - 0.5)) == 0.0


@pytest.mark.parametrize("gamma", [np.arange(0.0, 91.0, 10.0), np.arange(90.0, 181.0, 10.0),
                                   np.arange(0.0, 181.0, 10.0)],
                         ids=["0..90", "90..180", "0..180"])
def test_ies_standard_gamma_ranges_read_without_a_note(gamma):
    d = luxkit.parse(ies_text(gamma, I_CD), format="ies")
    assert not [w for w in d.warnings if "vertical angles" in w.message]


@pytest.mark.parametrize("gamma", [np.arange(0.0, 61.0, 10.0), np.arange(100.0, 181.0, 10.0)],
                         ids=["0..60", "100..180"])
def test_ies_gamma_stopping_short_of_the_horizon_is_an_error(gamma):
    text = ies_text(gamma, I_CD)
    with pytest.raises(ParseError, match=r"partial\.ies:9:1: expected type C vertical angles "
                                         r"that start within 0\.\.90 and end within 90\.\.180, "
                                         rf"found {gamma[0]:g}\.\.{gamma[-1]:g}"):
        luxkit.parse(text, format="ies", source="partial.ies")
    d = luxkit.parse(text, format="ies", strict=False)
    assert any("no light outside that range" in w.message for w in d.warnings)


# -- the model's flux: the integral over the stored range, 0 outside ---------------

@pytest.mark.parametrize("a, b", [(0, 140), (0, 100), (30, 180), (10, 170), (0, 90),
                                  (90, 180), (0, 180)])
def test_flux_of_a_partial_isotropic_file_is_the_closed_form(a, b):
    gamma = np.linspace(a, b, 9)
    d = luxkit.parse(ies_text(gamma, I_CD, h=(0.0, 90.0, 180.0, 270.0, 360.0)), format="ies")
    assert luminous_flux(d) == pytest.approx(isotropic_flux(a, b), rel=1e-12)


def test_flux_of_a_partial_ldt_file_is_the_closed_form():
    # 100 cd/klm x 2000 lm = 200 cd over gamma 0..140
    d = luxkit.parse(ldt_text(np.arange(0.0, 141.0, 5.0), np.full(29, 100.0)), format="ldt")
    assert luminous_flux(d) == pytest.approx(isotropic_flux(0, 140, 200.0), rel=1e-12)


# -- writing: nothing refused, nothing changed ----------------------------------------

def test_ldt_gamma_0_to_140_converts_to_ies_and_back_exactly(tmp_path):
    gamma = np.arange(0.0, 141.0, 5.0)
    values = 100.0 + 50.0 * np.cos(np.radians(gamma))
    src = luxkit.parse(ldt_text(gamma, values), format="ldt")
    ies = roundtrip(src, tmp_path, ".ies")
    assert ies.v_stored_deg.tolist() == gamma.tolist()
    assert any("above gamma 140" in w.message for w in ies.warnings)
    back = roundtrip(ies, tmp_path, ".ldt")
    assert back.v_stored_deg.tolist() == gamma.tolist()
    np.testing.assert_array_equal(back.values_stored, src.values_stored)
    assert luminous_flux(back) == pytest.approx(luminous_flux(src), rel=1e-12)


@pytest.mark.parametrize("start", [90.0, 30.0, 5.0])
def test_ldt_gamma_not_starting_at_0_round_trips_through_ies(tmp_path, start):
    """LDT gamma start..180 -> IES -> LDT: every stored node kept, flux within 1e-9
    (the old writer added zeros at 0..85 every 5 deg: +4.4 % for 90..180)."""
    gamma = np.arange(start, 181.0, 5.0)
    values = np.vstack([200.0 - 0.5 * gamma, 150.0 + 0 * gamma])  # Isym 2: C0, C90, C180
    values = np.vstack([values, values[:1]])
    src = luxkit.parse(ldt_text(gamma, values, isym=2, c_all=np.arange(0.0, 360.0, 90.0)),
                       format="ldt")
    back = roundtrip(src, tmp_path, ".ies", ".ldt")
    assert back.v_stored_deg[0] == 0.0
    kept = np.isin(back.v_stored_deg, gamma)
    assert back.v_stored_deg[kept].tolist() == gamma.tolist()
    assert (~kept).sum() == 2  # gamma 0 and the zero just below the first angle
    assert np.all(back.values_stored[:, ~kept] == 0.0)
    np.testing.assert_array_equal(back.values_stored[:, kept], src.values_stored)
    assert abs(luminous_flux(back) / luminous_flux(src) - 1) < 1e-9
    # the model is unchanged off the sliver below the first angle
    g = np.linspace(0.0, 180.0, 721)
    g = g[np.abs(g - start) > 1e-6]
    np.testing.assert_allclose(back.intensity(45.0, g), src.intensity(45.0, g), rtol=0,
                               atol=1e-9 * src.max_intensity_cd)


def test_ldt_writer_notes_the_added_zero_and_keeps_the_step(tmp_path):
    d = Distribution.from_arrays([0.0], [90.0, 180.0], [[100.0, 100.0]])
    out = tmp_path / "up.ldt"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rep = luxkit.write(d, out, lossy="error")  # a note is not a loss: written
    assert any("zeros added at gamma 0, 89.99999999 " in n for n in rep.notes)
    back = luxkit.read(out)
    assert back.v_stored_deg.tolist() == [0.0, 89.99999999, 90.0, 180.0]
    assert abs(rep.flux_change) < 1e-9
    assert luminous_flux(back) == pytest.approx(isotropic_flux(90, 180), rel=1e-9)


@pytest.mark.parametrize("gamma", [np.arange(0.0, 61.0, 10.0), np.arange(100.0, 181.0, 10.0),
                                   np.array([20.0, 40.0, 60.0])],
                         ids=["0..60", "100..180", "20..60"])
def test_ies_writer_closes_gamma_lists_that_stop_short_of_the_horizon(tmp_path, gamma):
    values = 100.0 + gamma  # not 0 at the edges: the sliver matters
    src = Distribution.from_arrays([0.0, 90.0], gamma, np.vstack([values, 2 * values]))
    out = tmp_path / "a.ies"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rep = luxkit.write(src, out, lossy="allow")
    assert any("stop short of gamma 90" in n for n in rep.notes)
    back = luxkit.read(out)  # strict
    assert 90.0 in back.v_stored_deg.tolist()
    kept = np.isin(back.v_stored_deg, gamma)
    np.testing.assert_array_equal(back.values_stored[:, kept], src.values_stored)
    assert np.all(back.values_stored[:, ~kept] == 0.0)
    assert abs(luminous_flux(back) / luminous_flux(src) - 1) < 1e-9


def test_closed_gamma_bound_holds_for_random_tables():
    rng = np.random.default_rng(14)
    for _ in range(30):
        n = int(rng.integers(2, 12))
        lo, hi = sorted(rng.uniform(1.0, 179.0, 2))
        gamma = np.linspace(lo, hi, n)
        h = np.array([0.0, 45.0, 90.0])
        vals = rng.uniform(0.0, 1000.0, (3, n))
        d = Distribution.from_arrays(h, gamma, vals)
        z = closed_gamma(d, gamma, vals, start_deg=0.0, end_deg=180.0)
        assert z.gamma_deg[0] == 0.0 and z.gamma_deg[-1] == 180.0
        assert np.all(np.diff(z.gamma_deg) > 0)
        assert set(z.added_deg).isdisjoint(gamma.tolist())
        e = Distribution.from_arrays(h, z.gamma_deg, z.values)
        change = abs(luminous_flux(e) / luminous_flux(d) - 1)
        assert change <= z.flux_change_bound * (1 + 1e-6) + 1e-15
        assert z.flux_change_bound <= 1e-9
        # each sliver is one of the published widths (up to the rounding of the angle)
        for edge, beside in ((gamma[0], z.gamma_deg[1]), (gamma[-1], z.gamma_deg[-2])):
            assert min(abs(abs(edge - beside) / s - 1) for s in EDGE_STEPS_DEG) < 0.2


def test_closed_gamma_adds_only_the_target_when_the_edge_is_dark():
    d = Distribution.from_arrays([0.0], [30.0, 90.0], [[0.0, 5.0]])
    z = closed_gamma(d, d.v_stored_deg, d.values_stored, start_deg=0.0)
    assert z.added_deg == (0.0,) and z.flux_change_bound == 0.0


# -- corpus data cut to partial ranges --------------------------------------------------

def _full_gamma_ldt():
    from conftest import corpus_params, read_quietly

    params = [p for p in corpus_params(fmt="ldt")]
    if params and params[0].values[0] is None:
        return params
    out = []
    for p in params:
        d = read_quietly(p.values[0])
        if d.v_stored_deg[0] == 0.0 and d.v_stored_deg[-1] == 180.0 and len(d.v_stored_deg) > 4:
            out.append(p)
    return out


@pytest.mark.parametrize("path", _full_gamma_ldt())
@pytest.mark.parametrize("lo, hi", [(90.0, 180.0), (0.0, 140.0), (25.0, 180.0)],
                         ids=["90..180", "0..140", "25..180"])
def test_corpus_ldt_cut_to_a_partial_range_round_trips_through_ies(path, lo, hi, tmp_path):
    """Real planes and symmetries, gamma cut to lo..hi: LDT -> IES -> LDT keeps every
    stored node and the flux within 1e-9."""
    from dataclasses import replace

    from conftest import read_quietly

    full = read_quietly(path)
    keep = (full.v_stored_deg >= lo) & (full.v_stored_deg <= hi)
    src = replace(full, v_stored_deg=full.v_stored_deg[keep],
                  values_stored=full.values_stored[:, keep], warnings=())
    if luminous_flux(src) == 0:
        pytest.skip("nothing emitted in that range")
    ies = roundtrip(src, tmp_path, ".ies")
    assert ies.v_stored_deg.tolist() == src.v_stored_deg.tolist()
    back = roundtrip(ies, tmp_path, ".ldt")
    kept = np.isin(back.v_stored_deg, src.v_stored_deg)
    assert back.v_stored_deg[kept].tolist() == src.v_stored_deg.tolist()
    assert np.all(back.values_stored[:, ~kept] == 0.0)
    np.testing.assert_allclose(back.values_stored[:, kept], src.values_stored, rtol=1e-12)
    assert abs(luminous_flux(back) / luminous_flux(src) - 1) < 1e-9
