"""The ``--json`` keys of each command, listed from real runs, so the list cannot drift.

Each command of :data:`SAMPLES` is run (in this process, through typer's ``CliRunner``) on
the repository's sample files with ``--json``; the keys of its document, nested ones as
``a.b`` and items of a list of objects as ``a[].b``, are listed with the JSON types seen and
the unit the key's suffix names (:data:`SUFFIX_UNITS`: ``e_avg_lx`` is in lux). A command
registered on the typer app that has no sample here is listed as missing (and
``tests/test_docs.py`` fails until one is added).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
IES = "data/ies_samples"

#: The runs whose ``--json`` documents list each command's keys (``{tmp}``: a temporary
#: folder for the files a command writes). Several runs of one command add their keys up.
SAMPLES: dict[str, list[list[str]]] = {
    "info": [["info", f"{IES}/downlight.ies"], ["info", f"{IES}/office.ldt"]],
    "units": [["units", "1000", "cd", "lx", "--distance", "10ft", "--angle", "30deg"]],
    "convert": [["convert", f"{IES}/office.ies", "{tmp}/office.ldt"]],
    "edit": [["edit", f"{IES}/office.ldt", "{tmp}/edited.ldt", "--lumens", "4200"]],
    "lint": [["lint", f"{IES}/office.ldt"]],
    "validate": [["validate", IES]],
    "ugr": [["ugr", f"{IES}/office.ldt"]],
    "cu": [["cu", f"{IES}/office.ies"]],
    "plot": [["plot", f"{IES}/office.ies", "--kind", "polar", "-o", "{tmp}/polar.png"]],
    "render": [["render", "data/scenes/street.toml", "--direct-only", "-o", "{tmp}/r.png"]],
    "view": [["view", f"{IES}/streetlight.ies", "-o", "{tmp}/view.html"]],
    "texture": [["texture", f"{IES}/streetlight.ies", "{tmp}/street.png"]],
    "catalog": [["catalog", IES, "-o", "{tmp}/catalogue.csv"]],
    "report": [["report", f"{IES}/streetlight.ies", "-o", "{tmp}/sheet.html"]],
    "road": [["road", "data/roads/street.toml"]],
    "illuminance": [["illuminance", "data/scenes/open_plan.toml"]],
    "emergency": [["emergency", "data/scenes/emergency.toml"]],
    "emergency-spacing": [["emergency-spacing", "data/scenes/luminaires/downlight.ies",
                           "--factor", "0.05", "--heights", "2.5:3:0.5"]],
}

#: A key's unit from how its name ends (the longest ending that matches wins).
SUFFIX_UNITS = {
    "_lm_per_w": "lm/W", "_w_m2_per_100lx": "W/m² per 100 lx", "_w_m2": "W/m²",
    "_cd_m2": "cd/m²", "_cd_per_klm": "cd/klm", "_per_klm": "per 1000 lm", "_lx": "lx",
    "_lm": "lm", "_cd": "cd", "_deg": "°", "_m2": "m²", "_mm": "mm", "_m": "m", "_w": "W",
    "_k": "K", "_nm": "nm", "_sr": "sr", "_s": "s", "seconds": "s", "bytes": "bytes",
    "_pct": "%", "_percent": "%",
}

#: Ratios without a unit suffix, by their whole name.
RATIOS = {"u0", "ud", "uo", "ul", "lor", "dlor", "ulor", "dff", "maintenance_factor",
          "ballast_factor", "residual", "reflectance", "rei"}


def unit_of(key: str) -> str:
    """The unit a JSON key's name gives (``""`` when it names none).

    >>> unit_of("e_avg_lx"), unit_of("efficacy_lm_per_w"), unit_of("u0"), unit_of("name")
    ('lx', 'lm/W', 'ratio', '')
    """
    name = key.rsplit(".", 1)[-1].split("[", 1)[0].lower()
    for suffix in sorted(SUFFIX_UNITS, key=len, reverse=True):
        if name.endswith(suffix) and name != suffix.lstrip("_"):
            return SUFFIX_UNITS[suffix]
        if name == suffix:
            return SUFFIX_UNITS[suffix]
    return "ratio" if name in RATIOS else ""


def _type(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, (int, float)):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, list):
        inner = sorted({_type(v) for v in value})
        return "array" + (f" of {' / '.join(inner)}" if inner else "")
    return "object"


def keys_of(doc, prefix: str = "", out: dict | None = None) -> dict[str, set[str]]:
    """Every key path of a JSON document with the types seen there.

    >>> sorted(keys_of({"a": 1, "b": [{"c": None}], "d": {"e": "x"}}).items())
    [('a', {'number'}), ('b', {'array of object'}), ('b[].c', {'null'}), ('d', {'object'}), \
('d.e', {'string'})]
    """
    out = {} if out is None else out
    if isinstance(doc, dict):
        for key, value in doc.items():
            path = f"{prefix}.{key}" if prefix else str(key)
            out.setdefault(path, set()).add(_type(value))
            keys_of(value, path, out)
    elif isinstance(doc, list):
        for item in doc:
            if isinstance(item, dict):
                keys_of(item, f"{prefix}[]", out)
    return out


def run_json(argv: list[str], tmp: str):
    """The ``--json`` document of one run of ``luxkit ARGV`` (in the repository folder)."""
    from typer.testing import CliRunner

    from cli.main import app

    args = [a.replace("{tmp}", tmp) for a in argv] + ["--json"]
    here = os.getcwd()
    os.chdir(REPO)
    try:
        result = CliRunner().invoke(app, args, catch_exceptions=False)
    finally:
        os.chdir(here)
    if result.exit_code != 0:
        raise RuntimeError(f"luxkit {' '.join(args)} failed ({result.exit_code}): "
                           f"{result.output[-500:]}")
    return json.loads(result.stdout)


def command_keys(name: str) -> dict[str, set[str]]:
    """The keys of command ``name``'s JSON over all its sample runs."""
    keys: dict[str, set[str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for argv in SAMPLES[name]:
            doc = run_json(argv, tmp)
            if isinstance(doc, list):  # several files: an array of one object per file
                keys_of(doc, "[]", keys)
            else:
                keys_of(doc, "", keys)
    return keys


def page(name: str) -> str:
    """The Markdown of one command's key list."""
    lines = [f"## `luxkit {name} --json`", ""]
    if name not in SAMPLES:
        return "\n".join(lines + ["No sample run is registered for this command yet "
                                  "(`docs/_ext/json_schema.py`, `SAMPLES`).", ""])
    runs = "; ".join("`luxkit " + " ".join(a.replace("{tmp}/", "") for a in argv) +
                     " --json`" for argv in SAMPLES[name])
    lines += [f"Keys seen in: {runs}.", "", "| key | JSON type | unit |", "|---|---|---|"]
    for key, types in sorted(command_keys(name).items()):
        lines.append(f"| `{key}` | {' or '.join(sorted(types))} | {unit_of(key)} |")
    return "\n".join(lines) + "\n"


def write_pages(out: Path, write) -> None:
    """``json.md`` under ``out``: every registered command's keys."""
    from luxkit_docs import cli_commands

    names = sorted(cli_commands())
    text = ["# `--json` keys of each command", "",
            "Every command prints one JSON document with `--json`. The keys below were "
            "listed by running each command on the repository's sample files when these "
            "pages were built (`docs/_ext/json_schema.py`), so they are the keys of this "
            "version. The unit is the one the key's name ends with (`_lx` lux, `_lm` lumen, "
            "`_cd` candela, `_deg` degrees, `_m` metres, `_m2` square metres, `_w` watts, "
            "`_lm_per_w` lumen per watt, `_cd_m2` candela per square metre); a `ratio` is a "
            "number from 0 to 1 (u0 = Emin/Eavg, LOR). `a.b` is key `b` of the object under "
            "`a`; `a[].b` key `b` of each object in the list `a`; `[]` at the start: a "
            "command given several files prints one object per file in an array. Keys that "
            "only some inputs give (a spectrum's `colour`, a GLDF's `product`) appear only "
            "when a sample has them.", "",
            "A failing run prints `{\"error\": {\"message\", \"exit_code\"}, \"warnings\"}` "
            "instead (see [the command-line conventions](../guides/cli-conventions.md)).", ""]
    for name in names:
        text.append(page(name))
    write(out / "json.md", "\n".join(text))


def missing_samples() -> list[str]:
    """Registered commands that have no sample run (``tests/test_docs.py`` refuses them)."""
    from luxkit_docs import cli_commands

    return sorted(set(cli_commands()) - set(SAMPLES))
