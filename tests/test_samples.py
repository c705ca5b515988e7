"""The bundled sample files read cleanly and hold the analytic distributions they were made from."""

from __future__ import annotations

import numpy as np
import pytest

import luxkit

from conftest import SAMPLES

NAMES = ["downlight", "office", "streetlight", "floodlight"]


@pytest.mark.parametrize("ext", ["ies", "ldt"])
@pytest.mark.parametrize("name", NAMES)
def test_sample_reads_strictly_without_warnings(name, ext):
    d = luxkit.read(SAMPLES / f"{name}.{ext}")
    assert d.warnings == ()
    assert d.meta.format == ext


@pytest.mark.parametrize("ext", ["ies", "ldt"])
def test_downlight_is_cos3_with_85_percent_lor(ext):
    d = luxkit.read(SAMPLES / f"downlight.{ext}")
    g = np.arange(0.0, 90.0, 7.5)  # sample angles (the file has 2.5 deg steps)
    i0 = float(d.intensity(0.0, 0.0))
    # I = I0 cos^3(gamma), Phi = 2 pi I0 / 4, LOR = Phi / 2000 lm = 0.85
    np.testing.assert_allclose(d.intensity(33.0, g), i0 * np.cos(np.radians(g)) ** 3,
                               atol=0.02, rtol=2e-3)
    # normalised on the sampled model, whose flux is 0.05 % above the smooth cos^3
    assert i0 == pytest.approx(2 * 0.85 * 2000 / np.pi, rel=1e-3)
    assert luxkit.output_ratios(d).lor == pytest.approx(0.85, abs=2e-3)
    beam = float(luxkit.beam_angles(d).beam_deg[0])
    assert beam == pytest.approx(2 * np.degrees(np.arccos(0.5 ** (1 / 3))), abs=0.3)


@pytest.mark.parametrize("ext", ["ies", "ldt"])
def test_office_flux_split(ext):
    d = luxkit.read(SAMPLES / f"office.{ext}")
    r = luxkit.output_ratios(d)
    # 3600 lm down, 900 lm up of a 5000 lm lamp; bilinear sampling error on 15 x 5 deg < 0.5 %
    assert r.dlor == pytest.approx(0.72, rel=5e-3)
    assert r.ulor == pytest.approx(0.18, rel=5e-3)
    # C90 (across the luminaire) is broader than C0 (along it)
    assert float(d.intensity(90.0, 60.0)) > float(d.intensity(0.0, 60.0)) * 1.3


def test_streetlight_throws_to_the_street_side_with_full_cutoff():
    d = luxkit.read(SAMPLES / "streetlight.ies")
    assert float(d.intensity(75.0, 62.0)) > 2 * float(d.intensity(255.0, 62.0))
    assert float(d.intensity(75.0, 90.0)) == 0.0
    assert luxkit.cutoff_class(d) == "full cutoff"


def test_floodlight_is_type_b_with_an_elliptical_beam():
    d = luxkit.read(SAMPLES / "floodlight.ies")
    assert d.photometric_type == "B" and d.is_absolute
    i0 = float(d.intensity_native(0.0, 0.0))
    assert float(d.intensity_native(20.0, 0.0)) == pytest.approx(i0 * np.exp(-(20 / 18) ** 2),
                                                                 rel=1e-4)
    assert float(d.intensity_native(-20.0, 10.0)) == pytest.approx(
        i0 * np.exp(-(20 / 18) ** 2 - (10 / 12) ** 2), rel=1e-3)
