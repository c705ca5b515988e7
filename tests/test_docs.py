"""The documentation cannot fall behind the code (issue 32).

The docs build (``python3 -m sphinx -W -n -b html docs docs/_build/html``, run by ``.ci/run``)
generates the API, CLI, scene-key and ``--json`` references from the code; these tests check
the generators' completeness rules quickly, without building: every public name has a
docstring, every CLI option is on its command's page, and every key the scene parser accepts
is described in the scene guide. Each rule is also shown to fire on a doctored input.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "docs" / "_ext"))

import luxkit_docs  # noqa: E402
import scene_keys  # noqa: E402


# -- docstrings ----------------------------------------------------------------------------

def test_every_public_name_and_luxkit_class_member_has_a_docstring():
    """Every public module, function and class of luxkit (the names of ``__all__`` and of
    the public subpackages), and every public method and property of those classes, has a
    docstring of its own."""
    assert luxkit_docs.undocumented_public_names(methods="all") == []


def test_a_missing_docstring_is_found(monkeypatch):
    import luxkit
    from luxkit import geometry, surfaces

    monkeypatch.setattr(geometry.aim_rotation, "__doc__", None)
    monkeypatch.setattr(surfaces.MeshSurface.area_m2.fget, "__doc__", None)
    missing = luxkit_docs.undocumented_public_names(methods="top")
    assert "luxkit.geometry.aim_rotation" in missing
    assert "luxkit.MeshSurface.area_m2" in missing
    assert luxkit.MeshSurface is surfaces.MeshSurface


def test_no_prose_or_doctest_sits_in_a_parameters_section():
    """Text after the last parameter at the entries' indent (a paragraph, a doctest) shows on
    the API page as more parameters in bold (it did for symmetrise and write_points_csv)."""
    assert luxkit_docs.misparsed_parameters() == []


def test_a_paragraph_after_the_parameters_is_found(monkeypatch):
    from luxkit.edit import transforms

    doc = transforms.symmetrise.__doc__.replace("    Returns\n    -------\n    Distribution\n",
                                                "    A paragraph, not a parameter.\n")
    monkeypatch.setattr(transforms.symmetrise, "__doc__", doc)
    assert luxkit_docs.misparsed_parameters() == [
        "luxkit.edit.symmetrise: A paragraph, not a parameter."]


def test_namedtuple_field_aliases_are_left_out_of_the_api_pages():
    """A NamedTuple's fields would each show "Alias for field number N" (seven on the
    texture page's Convention)."""
    from luxkit.texture.conventions import Convention

    assert luxkit_docs._skip_field_alias(None, "class", "name", Convention.name, False, {})
    assert luxkit_docs._skip_field_alias(None, "function", "light_profile", luxkit_docs.cli_group,
                                         False, {}) is None


# -- the command line ----------------------------------------------------------------------

def test_an_address_in_a_help_text_is_text_not_a_link():
    """docutils made ``--add``'s FILE@x=DEG a mailto: link and ``--scheduler``'s
    tcp://HOST:PORT a web link on the CLI pages."""
    from docutils.core import publish_parts

    commands = luxkit_docs.cli_commands()
    helps = [next(p.help for p in commands[name].params if p.name == option)
             for name, option in (("edit", "add"), ("catalog", "scheduler"))]
    assert "FILE@x=DEG" in helps[0] and "tcp://HOST:PORT" in helps[1]
    for help_text in helps:
        body = publish_parts(luxkit_docs._rst_text(help_text), writer="html")["body"]
        assert "<a " not in body and ("@" in body or "&#64;" in body or "://" in body), body


def test_every_cli_option_is_on_its_generated_page(tmp_path):
    names = luxkit_docs.write_cli(tmp_path)
    assert set(names) == set(luxkit_docs.cli_commands())
    assert luxkit_docs.missing_cli_options(tmp_path) == []
    text = (tmp_path / "info.rst").read_text()
    assert ".. option:: --lenient" in text and "Read what can be read" in text


def test_rich_escaped_brackets_in_help_show_as_brackets(tmp_path):
    """Typer help is rich markup, in which ``\\[`` is a bracket: the page must not show the
    backslash (``--workers`` said ``luxkit\\[dask]`` on the rendered page)."""
    from docutils.core import publish_parts

    luxkit_docs.write_cli(tmp_path)
    page = (tmp_path / "illuminance.rst").read_text()
    section = page.split(".. option:: --workers", 1)[1].split(".. option::", 1)[0]
    html = publish_parts(section, writer="html")["body"]
    assert "(luxkit[dask])" in html and "\\[" not in html


def test_an_option_missing_from_a_page_is_found(tmp_path):
    luxkit_docs.write_cli(tmp_path)
    page = tmp_path / "catalog.rst"
    page.write_text("\n".join(line for line in page.read_text().splitlines()
                              if "--update" not in line))
    (tmp_path / "ugr.rst").unlink()
    missing = luxkit_docs.missing_cli_options(tmp_path)
    assert "luxkit catalog --update" in missing
    assert "luxkit ugr (no page)" in missing


# -- the scene file ------------------------------------------------------------------------

def test_every_scene_key_the_parser_accepts_is_in_the_scene_guide():
    """The guide includes the generated key tables, which describe every key of every table
    the parser checks (the emergency hook's tables too) and nothing else."""
    from luxkit.emergency import EMERGENCY_HOOK
    from luxkit.scene.parse import SCENE_KEYS, scene_keys as parser_scene_keys

    guide = (REPO / "docs" / "guides" / "scenes.md").read_text()
    assert "{include} ../_generated/scene_keys.md" in guide
    scene_keys.check_complete()
    tables = scene_keys.tables_markdown()
    keys = parser_scene_keys((EMERGENCY_HOOK,))
    assert set(SCENE_KEYS) < set(keys)  # the hook adds its tables
    for table, accepted in keys.items():
        section = tables.split(f"### `{scene_keys.TABLES[table][0]}`", 1)[1].split("###")[0]
        for key in accepted:
            assert f"| `{key}` |" in section, (table, key)


def test_a_key_the_guide_lacks_is_found(monkeypatch):
    from luxkit.scene import parse

    keys = dict(parse.SCENE_KEYS)
    keys["luminaire"] = keys["luminaire"] | {"tilt_deg"}
    monkeypatch.setattr(parse, "SCENE_KEYS", keys)
    with pytest.raises(ValueError, match="'tilt_deg' has no description"):
        scene_keys.check_complete()


def test_the_parser_accepts_exactly_the_documented_luminaire_keys(tmp_path):
    """The key sets the guide is generated from are the parser's own: a documented key is
    accepted and an undocumented one refused, with and without the emergency hook."""
    from luxkit import write
    from luxkit.distribution import Distribution
    from luxkit.emergency import EMERGENCY_HOOK
    from luxkit.errors import InputError
    from luxkit.scene import parse_scene

    write(Distribution.from_arrays([0.0], [0.0, 90.0], [[100.0, 0.0]]), tmp_path / "l.ies")
    base = 'title = "t"\n[[luminaire]]\nfile = "l.ies"\nposition = [0, 0, 3]\n'
    parse_scene(base + "spin_deg = 90\n", base_dir=tmp_path)
    with pytest.raises(InputError, match="unknown key 'emergency_factor'"):
        parse_scene(base + "emergency_factor = 0.1\n", base_dir=tmp_path)
    parse_scene(base + "emergency_factor = 0.1\n", base_dir=tmp_path, hooks=(EMERGENCY_HOOK,))
    assert "emergency_factor" in scene_keys.DESCRIPTIONS["luminaire"]
    assert "escape_route" in scene_keys.DESCRIPTIONS[""]


# -- the --json reference ------------------------------------------------------------------

def test_every_command_has_a_json_sample():
    import json_schema

    assert json_schema.missing_samples() == []


def test_the_scene_guides_example_file_parses_and_computes():
    """The TOML example at the top of the scene guide is a valid scene (its luminaire file
    is the one the sample scenes use), and the placed array is where the guide says."""
    from luxkit.scene import parse_scene

    guide = (REPO / "docs" / "guides" / "scenes.md").read_text()
    example = guide.split("```toml\n", 1)[1].split("```", 1)[0]
    scene = parse_scene(example, base_dir=REPO / "data" / "scenes")
    assert [lum.name for lum in scene.luminaires] == [f"downlights[{k}]" for k in range(4)]
    assert scene.luminaires[3].position.tolist() == [4.5, 3.0, 2.8]
    assert scene.maintenance_factor == 0.8
