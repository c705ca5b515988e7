"""Issue 10, defects 7 and 11: every number is range-checked where it enters, every result
is finite or a luxkit error; ``Distribution.from_arrays`` validates like the readers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import luxkit
from cli.main import app
from luxkit import viz
from luxkit.distribution import MAX_INTENSITY_CD, Distribution, LampSet, Metadata
from luxkit.errors import InputError, ParseError, UnitError
from luxkit.formats.eulumdat import parse_ldt
from luxkit.formats.eulumdat_writer import format_ldt
from luxkit.formats.ies import parse_ies
from luxkit.illuminance import Luminaire, illuminance
from luxkit.scene import parse_scene
from luxkit.surfaces import Grid
from luxkit.units import convert

runner = CliRunner()
SAMPLE = Path(__file__).resolve().parents[1] / "data" / "ies_samples" / "downlight.ies"


def ies_variant(*, multiplier: str | None = None, ballast: str | None = None,
                zero: bool = False) -> str:
    """The downlight sample with line 10's multiplier / line 11's ballast factor replaced."""
    lines = SAMPLE.read_text().splitlines()
    t = next(k for k, line in enumerate(lines) if line.startswith("TILT"))
    l10, l11 = lines[t + 1].split(), lines[t + 2].split()
    if multiplier is not None:
        l10[2] = multiplier
    if ballast is not None:
        l11[0] = ballast
    lines[t + 1], lines[t + 2] = " ".join(l10), " ".join(l11)
    if zero:
        n_v, n_h = int(l10[3]), int(l10[4])
        numbers = " ".join(lines[t + 3:]).split()
        lines = lines[:t + 3] + [" ".join(numbers[:n_v + n_h]), " ".join(["0"] * (n_v * n_h))]
    return "\n".join(lines) + "\n"


def iso(_path=None) -> Distribution:
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 1000.0)])
    return Distribution.from_arrays([0.0], [0.0, 90.0, 180.0], [[100.0, 100.0, 100.0]],
                                    meta=meta)


# -- factors from a file ---------------------------------------------------------------

def test_ballast_factor_1e308_is_a_parse_error_not_a_traceback(tmp_path):
    path = tmp_path / "bf.ies"
    path.write_text(ies_variant(ballast="1e308"))
    with pytest.raises(ParseError) as info:
        parse_ies(path.read_text(), source="bf.ies")
    assert "largest intensity" in info.value.message and "inf" in info.value.message
    assert info.value.line_text.startswith("1e308")  # points at the ballast line
    result = runner.invoke(app, ["info", str(path)])
    assert result.exit_code == 1
    assert isinstance(result.exception, SystemExit)  # a clean exit, not a ValueError
    assert "largest intensity" in result.output


def test_candela_multiplier_1e300_is_refused_where_it_enters():
    with pytest.raises(ParseError) as info:
        parse_ies(ies_variant(multiplier="1e300"), source="m.ies")
    err = info.value
    assert f"at most {MAX_INTENSITY_CD:g} cd" in err.message
    assert err.line_text.split()[2] == "1e300" and err.column == 8  # the multiplier
    # the largest sensible multiplier still reads, and its flux code stays short
    d = parse_ies(ies_variant(multiplier="1e6"))
    assert len(str(luxkit.classification.cie_flux_code(d))) < 40


def test_lenient_negative_multiplier_is_repaired_to_1_not_used_as_it_is():
    d = parse_ies(ies_variant(multiplier="-2"), strict=False)
    assert d.candela_factor == 1.0
    assert any("multiplier" in w.message and "used 1" in w.message for w in d.warnings)
    assert float(d.intensity(0.0, 0.0)) > 0


def test_eulumdat_lamp_flux_that_overflows_the_intensity_is_a_parse_error():
    d = iso()
    text = format_ldt(d)
    lines = text.split("\r\n")
    k = lines.index("1000")  # 26c, the flux of lamp set 1
    lines[k] = "1e300"
    with pytest.raises(ParseError, match="largest intensity"):
        parse_ldt("\r\n".join(lines))


def test_distribution_refuses_factors_that_overflow():
    d = iso()
    with pytest.raises(InputError, match="largest intensity"):
        d.with_scale(1e308)
    with pytest.raises(InputError, match="operating_factor"):
        d._derived(operating_factor=float("nan"))


def test_lamp_flux_that_gives_an_infinite_lor_is_an_error():
    meta = Metadata("ies", "LM-63-2002", lamps=[LampSet(1, 1e-320)])
    d = Distribution.from_arrays([0.0], [0.0, 180.0], [[1e6, 1e6]], meta=meta)
    with pytest.raises(InputError, match="finite light output ratio"):
        luxkit.photometry.output_ratios(d)


# -- a distribution that emits nothing ---------------------------------------------------

def test_zero_flux_file_is_written_as_eulumdat_with_lorl_and_dff_0(tmp_path):
    d = parse_ies(ies_variant(zero=True), source="zero.ies")
    assert luxkit.luminous_flux(d) == 0
    with pytest.warns(luxkit.errors.LuxkitWarning, match="TESTLAB"):
        text = format_ldt(d)
    back = parse_ldt(text)
    assert back.meta.lorl_pct == 0 and back.meta.dff_pct == 0
    assert np.all(back.values_stored == 0)
    path = tmp_path / "zero.ies"
    path.write_text(ies_variant(zero=True))
    result = runner.invoke(app, ["convert", str(path), str(tmp_path / "zero.ldt"),
                                 "--to", "ldt"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "zero.ldt").is_file()


# -- grids, scenes and geometry -----------------------------------------------------------

def test_grid_spacing_5e_324_is_an_input_error_not_an_overflow():
    with pytest.raises(InputError, match="larger spacing"):
        Grid((0, 0, 0), (4, 0, 0), (0, 3, 0), spacing_m=5e-324)


def test_deeply_nested_toml_is_an_input_error(tmp_path):
    text = "x = " + "[" * 3000 + "]" * 3000 + "\n"
    with pytest.raises(InputError, match="nested too deep"):
        parse_scene(text, source="deep.toml", base_dir=tmp_path, reader=iso)


@pytest.mark.parametrize("mf", [5, 1e308, 0, -0.5])
def test_maintenance_factor_must_be_in_0_1(tmp_path, mf):
    with pytest.raises(InputError, match=r"maintenance_factor.*> 0 and <= 1"):
        parse_scene(f"maintenance_factor = {mf}\n", source="s.toml", base_dir=tmp_path,
                    reader=iso)
    luminaire = (f'[[luminaire]]\nfile = "a.ies"\nposition = [0, 0, 3]\n'
                 f'maintenance_factor = {mf}\n')
    with pytest.raises(InputError, match=r"#1.*maintenance_factor"):
        parse_scene(luminaire, source="s.toml", base_dir=tmp_path, reader=iso)
    with pytest.raises(InputError, match="maintenance_factor"):
        Luminaire(iso(), position=(0, 0, 3), maintenance_factor=mf)


@pytest.mark.parametrize("extra, match", [
    ("position = [0, 0, 1e308]", "within"),
    ("position = [0, 0, 3]\nflux_lm = 0", "flux_lm"),
    ("position = [0, 0, 3]\nflux_lm = 1e300", "largest intensity"),
])
def test_scene_luminaire_numbers_out_of_range(tmp_path, extra, match):
    text = f'[[luminaire]]\nfile = "a.ies"\n{extra}\n'
    with pytest.raises(InputError, match=match):
        parse_scene(text, source="s.toml", base_dir=tmp_path, reader=iso)


def test_cylinder_axis_of_1e_320_is_the_direction_it_points():
    lum = Luminaire(iso(), position=(0, 0, 2))
    pts = [[0.5, 0, 0], [1, 1, 0]]
    want = illuminance(pts, None, [lum], mode="cylindrical", axis=(0, 0, 1))
    got = illuminance(pts, None, [lum], mode="cylindrical", axis=(0, 0, 1e-320))
    assert want.min() > 0
    np.testing.assert_allclose(got, want, rtol=1e-12)
    huge = illuminance(pts, [0, 0, 1e300], [lum], mode="planar")
    np.testing.assert_allclose(huge, illuminance(pts, [0, 0, 1], [lum]), rtol=1e-12)


def test_a_point_next_to_the_luminaire_gets_a_finite_value():
    lum = Luminaire(iso(), position=(0, 0, 2))
    # 1e-160 m aside, facing the luminaire: 100 cd / (1e-160 m)^2 overflowed to inf lx
    e = illuminance([[1e-160, 0, 2], [0, 0, 0]], [[-1, 0, 0], [0, 0, 1]], [lum])
    assert np.all(np.isfinite(e)) and e[1] == pytest.approx(25.0)


# -- plots and units ------------------------------------------------------------------------

@pytest.mark.parametrize("height", [1e-300, -1e-300, 1e300])
def test_isolux_height_out_of_range_is_an_input_error(height):
    with pytest.raises(InputError, match="mounting height"):
        viz.isolux_grid(iso(), height_m=height)


def test_cli_isolux_height_1e_300_fails_cleanly(tmp_path):
    result = runner.invoke(app, ["plot", str(SAMPLE), "--kind", "isolux", "--height",
                                 "1e-300", "-o", str(tmp_path / "i.png")])
    assert result.exit_code == 1
    assert "mounting height" in result.output
    assert not (tmp_path / "i.png").exists()


def test_unit_conversion_that_overflows_is_a_unit_error():
    with pytest.raises(UnitError, match="beyond the range"):
        convert(1e308, "fc", "lx")
    with pytest.raises(UnitError, match="beyond the range"):
        convert([1.0, 1e308], "fc", "lx")
    assert convert(1e300, "fc", "lx").value == pytest.approx(1e300 * 10.7639104)
    result = runner.invoke(app, ["units", "1e308", "fc", "lx"])
    assert result.exit_code == 1 and "inf lx" not in result.output


# -- Distribution.from_arrays (defect 11) -------------------------------------------------------

@pytest.mark.parametrize("h, v, cd, message", [
    ([0.0], [90.0, 0.0], [[1.0, 2.0]], "expected increasing vertical angles, found 0 after 90"),
    ([0.0], [0.0, 45.0, 45.0], [[1.0, 2.0, 3.0]],
     "expected increasing vertical angles, found 45 after 45"),
    ([0.0, 90.0, 45.0], [0.0, 90.0], np.ones((3, 2)),
     "expected increasing horizontal angles, found 45 after 90"),
    ([0.0], [0.0, np.nan], [[1.0, 2.0]], "expected finite vertical angles, found nan"),
    ([0.0], [0.0, 200.0], [[1.0, 2.0]],
     "expected type C vertical angles within 0..180, found 0..200"),
    ([0.0, 400.0], [0.0, 90.0], np.ones((2, 2)),
     "expected type C horizontal angles within 0..360, found 0..400"),
    ([0.0], [0.0, 90.0], [[np.nan, 1.0]], "expected finite candela values, found nan"),
    ([0.0], [0.0, 90.0], [[-1.0, 1.0]], "expected candela values >= 0, found -1"),
    ([0.0], [0.0, 90.0], [1.0, 1.0], "expected candela values of shape (1, 2)"),
    ([0.0], [], np.ones((1, 0)), "expected vertical angles as a non-empty list"),
])
def test_from_arrays_validates_like_the_readers(h, v, cd, message):
    with pytest.raises(InputError) as info:
        Distribution.from_arrays(h, v, cd)
    assert message in str(info.value)


def test_from_arrays_type_b_ranges_and_the_isym3_c_form():
    with pytest.raises(InputError, match="type B vertical angles within -90..90"):
        Distribution.from_arrays([0.0], [-95.0, 0.0], [[1.0, 1.0]], photometric_type="B")
    d = Distribution.from_arrays([-90.0, 0.0, 90.0], [0.0, 90.0], np.ones((3, 2)))
    assert d.symmetry == "bilateral-c90"


def test_the_ies_reader_and_from_arrays_word_an_angle_error_alike():
    text = ("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 2 1 1 2 0 0 0\n1 1 0\n90 0\n0\n1 2\n")
    with pytest.raises(ParseError) as read:
        parse_ies(text)
    with pytest.raises(InputError) as built:
        Distribution.from_arrays([0.0], [90.0, 0.0], [[1.0, 2.0]])
    assert read.value.message == str(built.value)
