"""GLDF containers (luxkit.formats.gldf)."""

from __future__ import annotations

import random
import zipfile
from pathlib import Path

import numpy as np
import pytest

import luxkit
from luxkit.convert import ConversionReport, format_text
from luxkit.errors import InputError, LuxkitError, ParseError
from luxkit.formats import gldf, parse
from luxkit.formats.gldf import (extract_photometry, format_gldf, gldf_info, open_gldf,
                                 read_gldf)

SAMPLES = Path(__file__).parent.parent / "data" / "ies_samples"


def _report(target="x.gldf"):
    return ConversionReport(None, target, "gldf")


def _zip(path: Path, members: dict[str, bytes | str]) -> Path:
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as z:
        for name, data in members.items():
            z.writestr(name, data)
    return path


@pytest.mark.parametrize("sample", ["office.ldt", "streetlight.ies", "downlight.ldt"])
def test_a_written_container_reads_back_to_the_same_model_and_metadata(tmp_path, sample):
    d = luxkit.read(SAMPLES / sample)
    report = _report()
    p = tmp_path / "lum.gldf"
    p.write_bytes(format_gldf(d, report=report, name=Path(sample).stem))
    back = read_gldf(p)
    # the embedded file is what luxkit writes for that format, read by the same reader
    direct = parse(format_text(d, d.meta.format, _report()).decode("cp1252"),
                   format=d.meta.format)
    assert back.meta.format == d.meta.format
    assert np.array_equal(back.values_stored, d.values_stored)
    assert back.candela_factor == direct.candela_factor and back.factor == direct.factor
    assert luxkit.luminous_flux(back) == luxkit.luminous_flux(direct)
    for name in ("manufacturer", "luminaire", "lamps", "input_watts", "luminaire_dims_m",
                 "lorl_pct", "dff_pct", "keyword_lines"):
        assert getattr(back.meta, name) == getattr(direct.meta, name), name
    g = back.meta.extra["gldf"]
    assert g["variant"] == "variant-1" and g["file"] == f"ldc/{sample}"
    assert g["rated_flux_lm"] == round(d.lamp_flux_lm or luxkit.luminous_flux(d))
    assert g["input_power_w"] == pytest.approx(luxkit.photometry.input_watts(d))
    desc = g["descriptive_photometry"]
    s = luxkit.summary(d)
    assert float(desc["DownwardFluxFraction"]) == pytest.approx(s["dff"], abs=1e-6)
    assert desc["CIE-FluxCode"] == s["cie_flux_code"]
    if s["lor"] is not None:
        assert float(desc["LightOutputRatio"]) == pytest.approx(s["lor"], abs=1e-6)
    beams = luxkit.beam_angles(d, planes_deg=[0.0, 90.0])
    assert float(desc["HalfPeakDivergence/C0-C180"]) == pytest.approx(beams.beam_deg[0],
                                                                      abs=1e-5)
    with zipfile.ZipFile(p) as z:
        assert sorted(z.namelist()) == ["ldc/" + sample, "product.xml"]


def test_a_tm33_source_is_embedded_as_eulumdat(tmp_path):
    from luxkit.formats.tm33 import parse_tm33
    from luxkit.formats.tm33_writer import format_tm33

    d = parse_tm33(format_tm33(luxkit.read(SAMPLES / "office.ldt"), report=_report()))
    report = _report()
    p = tmp_path / "t.gldf"
    p.write_bytes(format_gldf(d, report=report, name="office"))
    assert any("embedded as EULUMDAT" in n for n in report.notes)
    back = read_gldf(p)
    assert back.meta.format == "ldt"
    assert np.allclose(back.stored_cd, d.stored_cd, rtol=1e-12, atol=0)


_PRODUCT = """<?xml version="1.0" encoding="utf-8"?>
<Root>
 <Header><Manufacturer>ACME</Manufacturer><FormatVersion major="1" minor="0" pre-release="3"/>
  <CreatedWithApplication>hand</CreatedWithApplication>
  <GldfCreationTimeCode>2024-01-01T00:00:00Z</GldfCreationTimeCode>
  <UniqueGldfId>x</UniqueGldfId></Header>
 <GeneralDefinitions>
  <Files>
   <File id="relLdt" contentType="ldc/eulumdat" type="localFileName">rel.ldt</File>
   <File id="absIes" contentType="ldc/ies" type="localFileName">abs.ies</File>
   <File id="remote" contentType="ldc/eulumdat" type="url">https://example.org/x.ldt</File>
   <File id="img" contentType="image/png" type="localFileName">pic.png</File>
  </Files>
  <Photometries>
   <Photometry id="pRel"><PhotometryFileReference fileId="relLdt"/></Photometry>
   <Photometry id="pAbs"><PhotometryFileReference fileId="absIes"/></Photometry>
   <Photometry id="pUrl"><PhotometryFileReference fileId="remote"/></Photometry>
  </Photometries>
  <LightSources>
   <FixedLightSource id="fixed"><Name><Locale language="en">LED</Locale></Name>
    <RatedInputPower>31.5</RatedInputPower></FixedLightSource>
   <ChangeableLightSource id="lamp"><Name><Locale language="en">T5</Locale></Name>
    <RatedInputPower>28</RatedInputPower><RatedLuminousFlux>2600</RatedLuminousFlux>
   </ChangeableLightSource>
  </LightSources>
  <Equipments>
   <Equipment id="eq"><LightSourceReference changeableLightSourceId="lamp"/>
    <RatedInputPower>32</RatedInputPower></Equipment>
  </Equipments>
  <Emitters>
   <Emitter id="eFixed"><FixedLightEmitter><PhotometryReference photometryId="pAbs"/>
    <LightSourceReference fixedLightSourceId="fixed"/><RatedLuminousFlux>3100</RatedLuminousFlux>
   </FixedLightEmitter></Emitter>
   <Emitter id="eChange"><ChangeableLightEmitter><PhotometryReference photometryId="pRel"/>
    <EquipmentReference equipmentId="eq"/></ChangeableLightEmitter></Emitter>
   <Emitter id="eUrl"><LightEmitter photometryId="pUrl"/></Emitter>
  </Emitters>
 </GeneralDefinitions>
 <ProductDefinitions>
  <ProductMetaData><UniqueProductId>P1</UniqueProductId>
   <ProductNumber><Locale language="en">P-1</Locale></ProductNumber>
   <Name><Locale language="de">Leuchte</Locale><Locale language="en">Luminaire</Locale></Name>
  </ProductMetaData>
  <Variants>
   <Variant id="v-led"><Name><Locale language="en">LED version</Locale></Name>
    <Geometry><EmitterReference emitterId="eFixed"/></Geometry></Variant>
   <Variant id="v-t5"><Name><Locale language="en">T5 version</Locale></Name>
    <Geometry><ModelGeometryReference geometryId="g"><EmitterReference emitterId="eChange"/>
    </ModelGeometryReference></Geometry></Variant>
   <Variant id="v-remote"><Name><Locale language="en">Remote</Locale></Name>
    <EmitterReference emitterId="eUrl"/></Variant>
  </Variants>
 </ProductDefinitions>
</Root>"""


@pytest.fixture
def product(tmp_path) -> Path:
    ies = (SAMPLES / "streetlight.ies").read_bytes()
    ldt = (SAMPLES / "office.ldt").read_bytes()
    return _zip(tmp_path / "multi.gldf", {"product.xml": _PRODUCT, "ldc/rel.ldt": ldt,
                                          "ldc/abs.ies": ies, "image/pic.png": b"\x89PNG"})


def test_several_variants_relative_and_absolute_photometry(product):
    info = gldf_info(product)
    assert (info["manufacturer"], info["product"], info["product_number"]) == \
        ("ACME", "Luminaire", "P-1")
    rows = {v["id"]: v for v in info["variants"]}
    assert rows["v-led"]["rated_flux_lm"] == 3100 and rows["v-led"]["input_power_w"] == 31.5
    assert rows["v-t5"]["rated_flux_lm"] == 2600 and rows["v-t5"]["input_power_w"] == 32
    assert rows["v-t5"]["file"]["member"] == "ldc/rel.ldt"
    assert rows["v-remote"]["file"]["type"] == "url"
    assert rows["v-remote"]["file"]["name"] == "https://example.org/x.ldt"

    first = read_gldf(product)  # the first variant, with a warning naming the others
    assert first.meta.format == "ies" and first.meta.extra["gldf"]["variant"] == "v-led"
    assert any("3 variants" in w.message for w in first.warnings)
    assert np.array_equal(first.values_stored,
                          luxkit.read(SAMPLES / "streetlight.ies").values_stored)
    t5 = read_gldf(product, variant="T5 version")
    same = read_gldf(product, variant=2)
    assert t5.meta.format == "ldt" and np.array_equal(t5.values_stored, same.values_stored)
    assert not any("variants" in w.message for w in read_gldf(product, variant="v-t5").warnings)
    # the relative file is not rescaled to the variant's rated flux, and says so
    assert t5.lamp_flux_lm == luxkit.read(SAMPLES / "office.ldt").lamp_flux_lm
    assert any("rates 2600 lm" in w.message for w in t5.warnings)
    with pytest.raises(InputError, match="variant must be one of 'v-led', 'v-t5'"):
        read_gldf(product, variant="nope")


def test_a_url_file_is_listed_never_fetched(product, tmp_path, monkeypatch):
    import urllib.request

    def no_network(*a, **k):  # pragma: no cover (fails the test if called)
        raise AssertionError("luxkit tried to fetch a URL")

    monkeypatch.setattr(urllib.request, "urlopen", no_network)
    with pytest.raises(InputError, match="does not fetch"):
        read_gldf(product, variant="v-remote")
    written, urls = extract_photometry(product, tmp_path / "out")
    assert sorted(p.name for p in written) == ["abs.ies", "rel.ldt"]
    assert [u.name for u in urls] == ["https://example.org/x.ldt"]
    assert (tmp_path / "out" / "rel.ldt").read_bytes() == (SAMPLES / "office.ldt").read_bytes()
    with pytest.raises(InputError, match="exists"):
        extract_photometry(product, tmp_path / "out")


def test_a_path_escaping_the_archive_is_refused(tmp_path):
    ldt = (SAMPLES / "office.ldt").read_bytes()
    evil = _zip(tmp_path / "evil.gldf", {"product.xml": _PRODUCT, "../rel.ldt": ldt})
    with pytest.raises(InputError, match="outside the archive"):
        open_gldf(evil)
    absolute = _zip(tmp_path / "abs.gldf", {"product.xml": _PRODUCT, "/etc/rel.ldt": ldt})
    with pytest.raises(InputError, match="outside the archive"):
        open_gldf(absolute)
    named = _PRODUCT.replace(">rel.ldt<", ">../../rel.ldt<")
    p = _zip(tmp_path / "named.gldf", {"product.xml": named, "ldc/rel.ldt": ldt})
    with pytest.raises(InputError, match="outside the archive"):
        open_gldf(p)
    assert not (tmp_path.parent / "rel.ldt").exists()


def test_zip_bombs_are_refused_before_decompressing(tmp_path, monkeypatch):
    bomb = _zip(tmp_path / "bomb.gldf", {"product.xml": b" " * (30 * 2 ** 20)})
    with zipfile.ZipFile(bomb) as z:
        info = z.getinfo("product.xml")
        assert info.file_size / info.compress_size > gldf.MAX_RATIO
    opened = []
    real_open = zipfile.ZipFile.open
    monkeypatch.setattr(zipfile.ZipFile, "open",
                        lambda self, *a, **k: opened.append(a) or real_open(self, *a, **k))
    with pytest.raises(InputError, match="zip bomb"):
        open_gldf(bomb)
    assert opened == []  # refused from the directory alone
    monkeypatch.setattr(gldf, "MAX_MEMBER_BYTES", 1000)
    big = _zip(tmp_path / "big.gldf", {"product.xml": _PRODUCT})
    with pytest.raises(InputError, match="uncompressed"):
        open_gldf(big)
    monkeypatch.setattr(gldf, "MAX_MEMBER_BYTES", 64 * 2 ** 20)
    monkeypatch.setattr(gldf, "MAX_TOTAL_BYTES", len(_PRODUCT) + 10)
    p = _zip(tmp_path / "total.gldf", {"product.xml": _PRODUCT,
                                       "ldc/abs.ies": (SAMPLES / "streetlight.ies").read_bytes()})
    open_gldf(p)  # product.xml alone fits
    with pytest.raises(InputError, match="in all"):
        read_gldf(p)


def test_damaged_archives_give_a_clear_error(tmp_path, product):
    data = product.read_bytes()
    for name, blob in (("text.gldf", b"IESNA:LM-63-2002\n"), ("empty.gldf", b""),
                       ("cut.gldf", data[: len(data) // 2])):
        p = tmp_path / name
        p.write_bytes(blob)
        with pytest.raises(InputError, match="damaged or unreadable archive"):
            open_gldf(p)
    # flip bytes inside the compressed product.xml: CRC or inflate error, never a traceback
    with zipfile.ZipFile(product) as z:
        info = z.getinfo("product.xml")
    start = info.header_offset + 30 + len(info.filename) + 10
    broken = bytearray(data)
    broken[start:start + 20] = b"\x00" * 20
    p = tmp_path / "crc.gldf"
    p.write_bytes(bytes(broken))
    with pytest.raises(LuxkitError):
        open_gldf(p)
    no_product = _zip(tmp_path / "np.gldf", {"ldc/rel.ldt": b"x"})
    with pytest.raises(InputError, match="product.xml"):
        open_gldf(no_product)
    doctype = _zip(tmp_path / "dt.gldf", {
        "product.xml": '<!DOCTYPE Root [<!ENTITY a "b">]><Root/>'})
    with pytest.raises(ParseError, match="DOCTYPE"):
        open_gldf(doctype)


def test_fuzzed_containers_raise_only_luxkit_errors(tmp_path, product):
    data = product.read_bytes()
    rng = random.Random(5)
    p = tmp_path / "fuzz.gldf"
    for k in range(120):
        blob = bytearray(data)
        if k % 3 == 0:
            blob = blob[: rng.randrange(len(blob))]
        else:
            for _ in range(rng.randint(1, 6)):
                at = rng.randrange(len(blob))
                blob[at] = rng.randrange(256)
        p.write_bytes(bytes(blob))
        try:
            gldf_info(p)
            read_gldf(p, variant=2)
        except LuxkitError:
            pass
    wrong_types = _PRODUCT.replace(">3100<", ">lots<").replace('major="1"', 'major="x"')
    q = _zip(tmp_path / "types.gldf", {"product.xml": wrong_types,
                                       "ldc/abs.ies": (SAMPLES / "streetlight.ies").read_bytes()})
    info = gldf_info(q)
    assert info["variants"][0]["rated_flux_lm"] is None
    assert any("lots" in w for w in info["warnings"])
