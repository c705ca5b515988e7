"""A manufacturer's photometry library, generated: many small real-sized IES and EULUMDAT files.

A lighting manufacturer publishes a tree of product families, each product in
several variants (optic, flux package, colour temperature), every variant as an
EULUMDAT and/or an IES LM-63-2002 file of a few kB to a few tens of kB. This
module writes such a tree with luxkit's own writers (format_ies, format_ldt) from
synthetic distributions that vary the way real ones do:

- downlights and spots: rotational symmetry, I = I0 cos^n(gamma) below the
  horizon (n 1 to 40: wide to narrow beams), gamma every 1, 2.5 or 5 degrees;
- linear direct/indirect: quadrant symmetry, a batwing I = A cos(g)(1 + a sin^2(C)
  sin(g)) down and B |cos g| up, C every 5, 10 or 15 degrees;
- street lights: bilateral about C0-C180, two lobes towards C = +-(60..80),
  gamma = 55..70, full cutoff;
- wall washers and asymmetric optics: no symmetry, C 0..345 every 15 degrees,
  a lobe off axis.

Each file gets its own flux (lamp and luminaire), watts, luminous opening,
dimensions, catalogue number and keywords, rounded as manufacturers' files are
(intensities to 0.1 cd/klm in EULUMDAT, to 0.01 cd in IES). Nothing is copied
from the shared corpus. The tree is deterministic for a given seed and count.

    PYTHONPATH=$PWD python3 benchmarks/manufacturer_tree.py OUT_DIR [--files 8055] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

_FAMILIES = ("downlight", "linear", "street", "washer")
_FAMILY_SHARE = (0.40, 0.30, 0.15, 0.15)
_VARIANTS_PER_PRODUCT = 12


def _grid(step: float, top: float = 180.0) -> np.ndarray:
    return np.round(np.arange(0.0, top + step / 2, step), 6)


def _downlight(rng) -> tuple[str, np.ndarray, np.ndarray, np.ndarray]:
    g = _grid(float(rng.choice([1.0, 2.5, 5.0])))
    n = rng.uniform(1.0, 40.0)
    cd = np.where(g < 90.0, np.cos(np.radians(np.minimum(g, 90.0))) ** n, 0.0)
    cd += rng.uniform(0.0, 0.02) * (g > 90.0)  # a little spill upwards
    return "rotational", np.array([0.0]), g, cd[None, :]


def _linear(rng):
    c = _grid(float(rng.choice([5.0, 10.0, 15.0])), 90.0)
    g = _grid(float(rng.choice([2.5, 5.0])))
    cc, gg = np.meshgrid(np.radians(c), np.radians(g), indexing="ij")
    a, b = rng.uniform(0.2, 1.2), rng.uniform(0.0, 0.5)
    down = np.cos(gg) * (1.0 + a * np.sin(cc) ** 2 * np.sin(gg))
    cd = np.where(gg <= np.pi / 2, down, b * np.abs(np.cos(gg)))
    return "quadrant", c, g, cd


def _street(rng):
    c = _grid(float(rng.choice([5.0, 10.0])), 180.0)
    g = _grid(float(rng.choice([2.5, 5.0])))
    cc, gg = np.meshgrid(c, g, indexing="ij")
    c0, g0 = rng.uniform(60.0, 80.0), rng.uniform(55.0, 70.0)
    lobe = np.exp(-((cc - c0) / 25.0) ** 2 - ((gg - g0) / 14.0) ** 2)  # C -c0: the mirror
    lobe += 0.35 * np.exp(-((cc - 180.0) / 60.0) ** 2 - (gg / 40.0) ** 2)
    cd = np.where(gg < 90.0, lobe, 0.0)
    return "bilateral-c0", c, g, cd


def _washer(rng):
    c = _grid(15.0, 345.0)
    g = _grid(float(rng.choice([2.5, 5.0])))
    cc, gg = np.meshgrid(c, g, indexing="ij")
    aim = rng.uniform(20.0, 45.0)
    dc = (cc + 180.0) % 360.0 - 180.0
    cd = np.exp(-(dc / 50.0) ** 2 - ((gg - aim) / 22.0) ** 2) + 0.05 * np.cos(np.radians(gg))
    cd = np.where(gg < 95.0, np.maximum(cd, 0.0), 0.0)
    return "none", c, g, cd


_SHAPES = {"downlight": _downlight, "linear": _linear, "street": _street, "washer": _washer}


def _distribution(family: str, product: int, variant: int, rng):
    from luxkit.distribution import Distribution, LampSet, LuminousOpening, Metadata
    from luxkit.photometry import luminous_flux

    symmetry, c, g, shape = _SHAPES[family](rng)
    flux_lm = float(np.round(rng.uniform(400.0, 18000.0), -1))
    watts = float(np.round(flux_lm / rng.uniform(90.0, 160.0), 1))
    number = f"{family[:2].upper()}-{product:04d}-{variant:02d}"
    if family == "linear":
        dims = (rng.uniform(0.6, 1.8), rng.uniform(0.05, 0.3))
        opening = LuminousOpening("rectangular", dims[0], dims[1], 0.0)
    elif family == "downlight":
        d = rng.uniform(0.05, 0.3)
        opening = LuminousOpening("circular", d, d, 0.0)
    else:
        dims = (rng.uniform(0.2, 0.8), rng.uniform(0.1, 0.4))
        opening = LuminousOpening("rectangular", dims[0], dims[1], 0.0)
    cct = int(rng.choice([2700, 3000, 3500, 4000, 5000]))
    lamp = LampSet(1, flux_lm, watts, f"LED {cct} K", f"{cct} K", "80")
    keywords = {"TEST": f"RPT-{number}", "TESTLAB": "Example photometry lab",
                "ISSUEDATE": "2025-03-01", "MANUFAC": "Example Lighting GmbH",
                "LUMCAT": number, "LUMINAIRE": f"{family} {product} variant {variant}",
                "LAMP": f"LED module {flux_lm:g} lm {cct} K"}
    meta = Metadata("ies", "LM-63-2002", keywords=keywords, lamps=[lamp],
                    lumens_per_lamp=flux_lm, input_watts=watts, units_type=2, opening=opening,
                    company="Example Lighting GmbH", luminaire_name=keywords["LUMINAIRE"],
                    luminaire_number=number, measurement_report=keywords["TEST"])
    # candela for the luminaire flux at a light output ratio of 0.75 to 0.95
    raw = Distribution.from_arrays(c, g, shape, symmetry=symmetry, meta=meta)
    k = rng.uniform(0.75, 0.95) * flux_lm / luminous_flux(raw)
    return Distribution.from_arrays(c, g, np.round(shape * k, 2), symmetry=symmetry, meta=meta)


def write_tree(root: Path, n_files: int, seed: int = 0) -> list[Path]:
    """Write ``n_files`` files under ``root`` (family/product/variant.{ldt,ies}); the paths.

    About two thirds are EULUMDAT and one third IES, in product folders of
    12 variants, the families in the shares of :data:`_FAMILY_SHARE`.
    """
    import warnings

    from luxkit.errors import LuxkitWarning
    from luxkit.formats.eulumdat_writer import format_ldt
    from luxkit.formats.ies_writer import format_ies

    rng = np.random.default_rng(seed)
    paths: list[Path] = []
    product = 0
    while len(paths) < n_files:
        family = str(rng.choice(_FAMILIES, p=_FAMILY_SHARE))
        folder = root / family / f"{family}-{product:04d}"
        folder.mkdir(parents=True, exist_ok=True)
        for variant in range(min(_VARIANTS_PER_PRODUCT, n_files - len(paths))):
            dist = _distribution(family, product, variant, rng)
            ldt = rng.uniform() < 0.65
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", LuxkitWarning)  # the writers' notes
                text = format_ldt(dist) if ldt else format_ies(dist)
            path = folder / f"{family}-{product:04d}-{variant:02d}.{'ldt' if ldt else 'ies'}"
            path.write_bytes(text.encode("latin-1", errors="replace"))
            paths.append(path)
        product += 1
    return paths


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--files", type=int, default=8055)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    t0 = time.perf_counter()
    paths = write_tree(args.out, args.files, args.seed)
    size = sum(p.stat().st_size for p in paths)
    print(f"{len(paths)} files, {size / 1e6:.1f} MB ({size / len(paths) / 1e3:.1f} kB a file) "
          f"under {args.out} in {time.perf_counter() - t0:.1f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
