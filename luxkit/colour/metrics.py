"""Colour metrics of a spectrum, computed by colour-science.

From a :class:`~luxkit.Spectrum` (tabulated, blackbody or a single wavelength):

- chromaticity: CIE 1931 x, y (2 degree observer) and CIE 1976 u', v';
- CCT and Duv (CIE 015; Ohno 2013 on the CIE 1960 uv diagram, Duv > 0 above
  the Planckian locus); no CCT farther than 0.05 from the locus (CIE 015);
- CIE 13.3 Ra and R1-R14 (colour-science ``colour_rendering_index``, method
  "CIE 1995"); a warning when Duv is beyond 5.4e-3, the chromaticity distance
  up to which CIE 13.3 calls its reference meaningful;
- ANSI/IES TM-30 Rf and Rg, the 16 hue-bin Rf,hj, Rcs,hj and Rhs,hj, and the
  colour vector graphic's points (colour-science ``colour_fidelity_index``,
  method "ANSI/IES TM-30-18"; TM-30-20 changed no formula);
- S/P ratio = K'_m int S V' / (K_m int S V) (:meth:`luxkit.Spectrum.luminous_efficacy`);
- melanopic ELR and DER (CIE S 026, :mod:`luxkit.colour.melanopic`).

colour-science is imported here only, when a metric is first computed.

Spectra reach colour-science as they are when uniformly spaced at 1, 5, 10 or
20 nm (ASTM E308, colour-science's integration), else resampled linearly to 1
nm (a note says so); colour-science interpolates them linearly wherever it
needs other wavelengths (as :meth:`luxkit.Spectrum.sampled` does, and as CIE
015 advises for spectra with lines: its default, Sprague, overshoots at them).
A spectrum not covering 380-780 nm is taken as 0 outside its range (a warning
says so; colour-science would repeat its end values) and one without power at
360-830 nm has no colour (a :class:`~luxkit.UnitError`). A blackbody is
colour-science's Planck spectrum at 360-830 nm, 1 nm.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..errors import LuxkitError, UnitError
from ..spectrum import Spectrum
from .melanopic import melanopic_der, melanopic_elr_mw_per_lm

__all__ = ["ColourMetrics", "colour_metrics", "CCT_MAX_DUV", "CCT_RANGE_K", "CRI_MAX_DUV",
           "TM30_BINS"]

#: Farthest chromaticity from the Planckian locus that has a CCT (CIE 015), Duv.
CCT_MAX_DUV = 0.05
#: The CCTs the Ohno 2013 method finds (its Planckian table in colour-science), K.
CCT_RANGE_K = (1000.0, 100000.0)
#: Distance from the locus beyond which CIE 13.3 calls Ra not meaningful, Duv.
CRI_MAX_DUV = 5.4e-3
#: The number of TM-30 hue bins.
TM30_BINS = 16
_INTERVALS_NM = (1.0, 5.0, 10.0, 20.0)


@dataclass(frozen=True, eq=False)
class ColourMetrics:
    """What a spectrum's colour is (see the module docstring); None where undefined.

    Attributes
    ----------
    spectrum : str
        The spectrum's description.
    x, y, u_prime, v_prime : float
        CIE 1931 and CIE 1976 UCS chromaticity.
    cct_k, duv : float or None
        Correlated colour temperature (K) and the signed distance from the locus.
    ra : float or None
        CIE general colour rendering index.
    ri : tuple of 14 float, or None
        R1..R14.
    rf, rg : float or None
        TM-30 fidelity and gamut index.
    rf_bins, rcs_bins, rhs_bins : (16,) float or None
        TM-30 per hue bin: local fidelity, chroma shift (a fraction, 0.1 = +10 %)
        and hue shift (radians).
    cvg_reference, cvg_test : (16, 2) float or None
        The colour vector graphic: the reference on the unit circle at each bin's
        mean hue, the test at reference + (test - reference) / abs(reference).
    sp_ratio : float or None
        Scotopic / photopic ratio.
    melanopic_elr_mw_per_lm, melanopic_der : float or None
    notes, warnings : tuple of str
    """

    spectrum: str
    x: float
    y: float
    u_prime: float
    v_prime: float
    cct_k: float | None = None
    duv: float | None = None
    ra: float | None = None
    ri: tuple[float, ...] | None = None
    rf: float | None = None
    rg: float | None = None
    rf_bins: np.ndarray | None = None
    rcs_bins: np.ndarray | None = None
    rhs_bins: np.ndarray | None = None
    cvg_reference: np.ndarray | None = None
    cvg_test: np.ndarray | None = None
    sp_ratio: float | None = None
    melanopic_elr_mw_per_lm: float | None = None
    melanopic_der: float | None = None
    notes: tuple[str, ...] = ()
    warnings: tuple[str, ...] = field(default_factory=tuple)

    @property
    def r9(self) -> float | None:
        """R9 (saturated red), the special index datasheets quote next to Ra."""
        return None if self.ri is None else self.ri[8]

    def as_dict(self) -> dict:
        """The JSON object (``luxkit info --json`` key ``colour.computed``)."""
        bins = None
        if self.rf_bins is not None:
            assert self.rcs_bins is not None and self.rhs_bins is not None
            bins = [{"bin": k + 1, "rf": float(self.rf_bins[k]),
                     "rcs_percent": 100.0 * float(self.rcs_bins[k]),
                     "rhs": float(self.rhs_bins[k])} for k in range(TM30_BINS)]
        return {"spectrum": self.spectrum, "x": self.x, "y": self.y, "u_prime": self.u_prime,
                "v_prime": self.v_prime, "cct_k": self.cct_k, "duv": self.duv, "ra": self.ra,
                "r9": self.r9,
                "ri": None if self.ri is None else {f"R{k + 1}": v for k, v in
                                                     enumerate(self.ri)},
                "tm30_rf": self.rf, "tm30_rg": self.rg, "tm30_hue_bins": bins,
                "sp_ratio": self.sp_ratio,
                "melanopic_elr_mw_per_lm": self.melanopic_elr_mw_per_lm,
                "melanopic_der": self.melanopic_der, "notes": list(self.notes),
                "warnings": list(self.warnings)}


def _tabulated_sd(spectrum: Spectrum, notes: list[str], warns: list[str]):
    """colour-science's SpectralDistribution of a tabulated spectrum (see the module
    docstring): as it is, or on 1 nm at 360-830 nm with 0 outside the spectrum."""
    import colour

    wl, v = spectrum.wavelengths_nm, spectrum.values
    assert wl is not None and v is not None
    steps = np.diff(wl)
    uniform = bool(np.allclose(steps, steps[0], rtol=0, atol=1e-9)) and \
        any(abs(steps[0] - s) < 1e-9 for s in _INTERVALS_NM)
    covers = wl[0] <= 380.0 and wl[-1] >= 780.0
    if not covers:
        # colour-science would extend the end values: state 0 outside instead
        warns.append(f"the spectrum covers {wl[0]:g}-{wl[-1]:g} nm only: taken as 0 outside "
                     "it (CIE 13.3 and TM-30 ask for 380-780 nm)")
    if not (uniform and covers):
        fine = np.arange(360.0, 831.0, 1.0)
        if not uniform:
            notes.append(f"resampled linearly to 1 nm ({wl.size} samples, not uniformly "
                         "spaced at 1, 5, 10 or 20 nm)")
        wl, v = fine, spectrum.sampled(fine)
    if not np.any(v > 0):
        raise UnitError(f"no power at 360-830 nm in the spectrum {spectrum.description}: it "
                        "has no colour")
    return colour.SpectralDistribution(v, wl, name=spectrum.description,
                                       interpolator=colour.LinearInterpolator)


def _chromaticity(spectrum: Spectrum, sd) -> tuple[np.ndarray, np.ndarray]:
    """(xy, CIE 1960 uv)."""
    import colour

    if sd is None:  # a single wavelength: the spectrum locus
        xyz = colour.wavelength_to_XYZ(float(spectrum.wavelength_nm or 0.0))
    else:
        xyz = colour.sd_to_XYZ(sd)
    xy = colour.XYZ_to_xy(xyz)
    return xy, colour.xy_to_UCS_uv(xy)


def _tm30(sd) -> dict:
    """Rf, Rg, the hue-bin values and the colour vector graphic (TM-30-18)."""
    import colour

    spec = colour.colour_fidelity_index(sd, additional_data=True, method="ANSI/IES TM-30-18")
    ref_hue = np.radians([np.mean(spec.colorimetry_data[1].JMh[spec.bins == j, 2])
                          for j in range(TM30_BINS)])
    ref_xy = np.column_stack([np.cos(ref_hue), np.sin(ref_hue)])
    offsets = (np.asarray(spec.averages_test) - np.asarray(spec.averages_reference)) \
        / np.asarray(spec.average_norms)[:, None]
    return {"rf": float(spec.R_f), "rg": float(spec.R_g),
            "rf_bins": np.asarray(spec.R_fs, float), "rcs_bins": np.asarray(spec.R_cs, float)
            / 100.0, "rhs_bins": np.asarray(spec.R_hs, float), "cvg_reference": ref_xy,
            "cvg_test": ref_xy + offsets}


def _rendering(sd, duv: float, warns: list[str]) -> dict:
    """Ra, R1..R14 and TM-30 for a spectrum with a CCT."""
    import colour

    cri = colour.colour_rendering_index(sd, additional_data=True, method="CIE 1995")
    out = {"ra": float(cri.Q_a), "ri": tuple(float(cri.Q_as[k].Q_a) for k in range(1, 15))}
    if abs(duv) > CRI_MAX_DUV:
        warns.append(f"Duv {duv:+.4f} is beyond +-{CRI_MAX_DUV:g}: CIE 13.3 calls Ra not "
                     "meaningful that far from the Planckian locus")
    out.update(_tm30(sd))
    return out


def _efficacy_ratios(spectrum: Spectrum, warns: list[str]) -> dict:
    out: dict = {}
    photopic = spectrum.luminous_efficacy()
    if photopic > 0:
        out["sp_ratio"] = spectrum.luminous_efficacy(scotopic=True) / photopic
    try:
        out["melanopic_elr_mw_per_lm"] = melanopic_elr_mw_per_lm(spectrum)
        out["melanopic_der"] = melanopic_der(spectrum)
    except LuxkitError as exc:
        warns.append(f"melanopic DER not computed: {exc}")
    return out


def _with_cct(sd, uv, warns: list[str]) -> dict:
    """CCT, Duv and the rendering indices; none of them beyond :data:`CCT_MAX_DUV`."""
    import colour

    cct, duv = (float(v) for v in colour.uv_to_CCT(uv, method="Ohno 2013"))
    if abs(duv) > CCT_MAX_DUV or not math.isfinite(cct):
        warns.append(f"the chromaticity is {abs(duv):.3f} from the Planckian locus (more "
                     f"than {CCT_MAX_DUV:g}, CIE 015): no CCT, Ra or TM-30")
        return {}
    if not CCT_RANGE_K[0] <= cct <= CCT_RANGE_K[1]:
        warns.append(f"the nearest Planckian temperature is {cct:.0f} K, outside "
                     f"{CCT_RANGE_K[0]:g}-{CCT_RANGE_K[1]:g} K where CCTs are found: no CCT, "
                     "Ra or TM-30")
        return {}
    return {"cct_k": cct, "duv": duv, **_rendering(sd, duv, warns)}


@lru_cache(maxsize=32)
def colour_metrics(spectrum: Spectrum) -> ColourMetrics:
    """Chromaticity, CCT/Duv, Ra and R1-R14, TM-30, S/P and melanopic DER of a spectrum.

    Parameters
    ----------
    spectrum : Spectrum

    Returns
    -------
    ColourMetrics
        Values that do not exist are None with a warning (no CCT beyond
        :data:`CCT_MAX_DUV` from the locus, and then no Ra or TM-30; a single
        wavelength has no CCT).

    Raises
    ------
    UnitError
        No power at 360-830 nm.

    Examples
    --------
    >>> m = colour_metrics(Spectrum.illuminant("A"))
    >>> round(m.cct_k), round(m.ra), round(m.x, 4), round(m.y, 4)
    (2856, 100, 0.4476, 0.4074)
    """
    import colour

    notes: list[str] = []
    warns: list[str] = []
    with warnings.catch_warnings():  # colour-science's own; luxkit states what matters
        warnings.simplefilter("ignore")
        if spectrum.wavelengths_nm is not None:
            sd = _tabulated_sd(spectrum, notes, warns)
        elif spectrum.temperature_k is not None:
            sd = colour.sd_blackbody(spectrum.temperature_k, colour.SpectralShape(360, 830, 1))
        else:
            sd = None
        xy, uv = _chromaticity(spectrum, sd)
        up = colour.xy_to_Luv_uv(xy)
        found = {} if sd is None else _with_cct(sd, uv, warns)
    if sd is None:
        warns.append("a single wavelength has no CCT and no colour rendering")
    found.update(_efficacy_ratios(spectrum, warns))
    return ColourMetrics(spectrum.description, float(xy[0]), float(xy[1]), float(up[0]),
                         float(up[1]), notes=tuple(notes), warnings=tuple(warns), **found)
