"""The package's layering, read from the source (AST): no cycles, no private reach-ins.

Layers, bottom up (a module imports only from its own layer or below)::

    0  errors            luxkit.errors
    1  support           _checks (argument checks), jsonable (JSON values), _io (safe
                         outputs), _input (bounded, confined reads), _jit (numba cache), _lazy (names loaded on first use),
                         _dask (dask clusters), _version
    2  geometry          coordinate systems, the pose, FOOT_M
    3  distribution      the intensity model and its evaluators
    4  formats           the readers: _tokens, _scan, _xml, ies, eulumdat, tm33
       photometry        the package around its private engine; classification (re-export)
    5  conversion        units, spectrum, resample, the writers (ies_writer, eulumdat_writer,
                         tm33_writer), gldf (containers: read, embed the written IES/LDT),
                         the formats package itself (read/parse over every format), convert;
                         composite (distributions turned and added in one frame)
       illuminance       placed luminaires, the numba kernel; glare, utilisation; light
                         (luminous openings as area sources: area, near_field)
    6  surfaces / scene  calculation surfaces, scene files (the scene package: _tables,
                         limits, parts, results, chunks, diagnostics, gather, orientation,
                         observers, model, meshes, parse, rooms, objects, layout,
                         requirements, compliance, maintenance); radiosity (interreflections
                         between scene surfaces) and its kernels, _patches; road (EN 13201 /
                         RP-8: r-tables, layouts, luminance, TI, classes, optimiser);
                         emergency (EN 1838 / NFPA 101: targets, rules, luminaires, parse,
                         calculation, glare, results, spacing)
       edit              transforms, sums, metadata and lint rules of photometric files
    7  viz / report      pictures (matplotlib, pyvista); the report package: datasheet
                         builds a layout, pdf and html draw it; road.report and
                         road.plan (the road report and its plan picture); emergency.report
                         and emergency.plan (the report section and the plan picture)
    8  cli               the typer app

    (texture, layer 6: light profiles for renderers, the Blender-ready IES, glTF lights;
    viewer, layer 7: the HTML pages for the browser)

Rules checked on every module of ``luxkit/`` and ``cli/``:

- no import cycle among them, counting imports inside functions (a function-level
  import only hides a cycle);
- no private name (``_x``) imported from another module, nor reached as an attribute of an
  imported luxkit module; a private module (``luxkit/_io.py``, ``formats/_tokens.py``,
  ``photometry/_engine.py``) is imported only from inside its own package (the top-level
  ones of ``luxkit/`` also from ``cli/``, luxkit's own command line);
- no function-level import of a luxkit module except the few in :data:`LAZY`, each for an
  optional or heavy dependency (``luxkit info`` must not start numba, matplotlib, pyvista,
  scipy or colour);
- every import goes to the same layer or one below.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

LAYERS = {
    "luxkit.errors": 0,
    "luxkit.texture": 6, "luxkit.viewer": 7,  # renderers' light profiles; browser pages
    "luxkit._checks": 1, "luxkit.jsonable": 1, "luxkit._io": 1, "luxkit._input": 1,
    "luxkit._jit": 1, "luxkit._dask": 1, "luxkit._lazy": 1,
    "luxkit.geometry": 2,
    "luxkit.distribution": 3,
    "luxkit.formats._tokens": 4, "luxkit.formats._scan": 4, "luxkit.formats._xml": 4,
    "luxkit.formats.ies": 4, "luxkit.formats.eulumdat": 4, "luxkit.formats.tm33": 4,
    "luxkit._version": 1,
    "luxkit.photometry": 4, "luxkit.classification": 4,
    "luxkit.units": 5, "luxkit.spectrum": 5, "luxkit.resample": 5, "luxkit.convert": 5,
    "luxkit.formats.ies_writer": 5, "luxkit.formats.eulumdat_writer": 5,
    "luxkit.formats.tm33_writer": 5, "luxkit.formats.gldf": 5, "luxkit.formats": 5,
    "luxkit.formats.gldf_product": 5, "luxkit.formats.gldf_writer": 5,
    "luxkit.light": 5,  # luminous openings as area sources, under illuminance
    "luxkit.illuminance": 5, "luxkit.glare": 5, "luxkit.utilisation": 5,
    "luxkit.composite": 5,
    "luxkit.surfaces": 6, "luxkit.scene": 6, "luxkit.radiosity": 6,
    # the scene package, one module per job (the package's __init__ re-exports them)
    "luxkit.scene._tables": 6, "luxkit.scene.limits": 6, "luxkit.scene.parts": 6,
    "luxkit.scene.results": 6, "luxkit.scene.chunks": 6, "luxkit.scene.diagnostics": 6,
    "luxkit.scene.gather": 6, "luxkit.scene.orientation": 6, "luxkit.scene.observers": 6,
    "luxkit.scene.model": 6, "luxkit.scene.meshes": 6, "luxkit.scene.parse": 6,
    "luxkit.scene.rooms": 6, "luxkit.scene.objects": 6, "luxkit.scene.layout": 6,
    "luxkit.scene.requirements": 6, "luxkit.scene.compliance": 6,
    "luxkit.scene.maintenance": 6,
    "luxkit.road": 6,  # a domain package: imports the engine, never the reverse
    "luxkit.emergency": 6,  # EN 1838 / NFPA 101: a domain package above the engine
    "luxkit._radiosity_kernels": 6, "luxkit._patches": 6, "luxkit.catalog": 6,
    "luxkit.edit": 6, "luxkit.colour": 6,
    "luxkit.viz": 7, "luxkit.viz_colour": 7,
    "luxkit.report": 7,  # the report package: datasheet, layout, pdf, html
    "luxkit.road.report": 7, "luxkit.road.plan": 7,
    "luxkit.emergency.plan": 7, "luxkit.emergency.report": 7,
    "luxkit": 8,  # the public API re-exports every layer
    "cli": 9,
}

#: Function-level imports of luxkit modules that are allowed, (importer, imported): why.
LAZY = {
    ("cli.plot", "luxkit.viz"): "pictures: the plotting module loads only for plot/render",
    ("cli.road", "luxkit.road.plan"): "pictures: matplotlib loads only for luxkit road --plan",
    ("cli.road", "luxkit.road.report"): "the report engine loads only for luxkit road --report",
    ("cli.illuminance", "luxkit.report"): "the report engine loads only for luxkit "
    "illuminance --report",
    ("cli.illuminance", "luxkit.emergency.report"): "the report engine loads only for "
    "luxkit illuminance --report of a scene with emergency tables",
    ("cli.emergency", "luxkit.emergency.plan"): "pictures: matplotlib loads only for luxkit "
    "emergency --plan",
    ("cli.emergency", "luxkit.emergency.report"): "the report engine loads only for luxkit "
    "emergency --report",
    ("luxkit.formats", "luxkit.formats.gldf"): "GLDF containers: zipfile, the XML reader and "
    "the GLDF model load only when a .gldf is read (8-13 ms of every luxkit info)",
    ("cli.info", "cli._gldf"): "the GLDF product block: loads the GLDF model only when "
    "luxkit info is given a container",
    ("luxkit.report.datasheet", "luxkit.convert"): "batch planning: every writer and the "
    "GLDF code load only for report_many, not for one sheet (issue 29)",
    ("cli.report", "luxkit.convert"): "the batch's file list: the writers load only for "
    "luxkit report FOLDER (issue 29)",
    ("luxkit.colour.sources", "luxkit.formats.gldf"): "a GLDF light source's spectrum: the "
    "GLDF code loads only for a luminaire read from a .gldf (as luxkit.formats does)",
}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _sources() -> dict[str, Path]:
    files = sorted((REPO / "luxkit").rglob("*.py")) + sorted((REPO / "cli").rglob("*.py"))
    return {_module_name(p): p for p in files}


SOURCES = _sources()


def _layer(module: str) -> int:
    while module not in LAYERS and "." in module:
        module = module.rsplit(".", 1)[0]
    return LAYERS[module]


class _Import:
    def __init__(self, target: str, names: list[str], line: int, in_function: bool):
        self.target, self.names, self.line, self.in_function = target, names, line, in_function


def _imports(module: str) -> list[_Import]:
    """Every import of a luxkit / cli module in ``module``, resolved to the module imported.

    ``from .pkg import name`` counts as an import of ``pkg.name`` when that is a module
    (``from . import geometry``), else of ``pkg``. Imports under ``if TYPE_CHECKING:``
    are skipped.
    """
    path = SOURCES[module]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    out: list[_Import] = []

    def visit(node: ast.AST, in_function: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and "TYPE_CHECKING" in ast.unparse(child.test):
                continue
            inside = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef,
                                                       ast.Lambda))
            if isinstance(child, ast.ImportFrom):
                base = child.module or ""
                if child.level:
                    up = package[:len(package) - (child.level - 1)]
                    base = ".".join(up + ([base] if base else []))
                if base.split(".")[0] in ("luxkit", "cli"):
                    for alias in child.names:
                        sub = f"{base}.{alias.name}"
                        target = sub if sub in SOURCES else base
                        out.append(_Import(target, [] if target == sub else [alias.name],
                                           child.lineno, inside))
            elif isinstance(child, ast.Import):
                for alias in child.names:
                    if alias.name.split(".")[0] in ("luxkit", "cli"):
                        out.append(_Import(alias.name, [], child.lineno, inside))
            visit(child, inside)

    visit(tree, False)
    return out


IMPORTS = {m: _imports(m) for m in SOURCES}


def _is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def test_every_module_has_a_layer():
    missing = [m for m in SOURCES if not any(m == k or m.startswith(k + ".") for k in LAYERS)]
    assert missing == [], f"add these modules to LAYERS in {__file__}: {missing}"


def test_no_import_cycles():
    graph = {m: {i.target for i in IMPORTS[m] if i.target in SOURCES and i.target != m}
             for m in SOURCES if m != "luxkit"}  # the public API imports everything
    graph = {m: {t for t in ts if t != "luxkit"} for m, ts in graph.items()}
    cycles, state, stack = [], {}, []

    def dfs(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in sorted(graph.get(m, ())):
            if state.get(t) == 1:
                cycles.append(stack[stack.index(t):] + [t])
            elif t not in state:
                dfs(t)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            dfs(m)
    assert cycles == [], "import cycles: " + "; ".join(" -> ".join(c) for c in cycles)


def _private_module_allowed(importer: str, target: str) -> bool:
    """A private module is for its own package; luxkit's top-level ones also for cli/."""
    parts = target.split(".")
    private_at = [k for k, p in enumerate(parts) if _is_private(p)]
    if not private_at:
        return True
    owner = ".".join(parts[:private_at[0]])  # the package the private module belongs to
    if owner == "luxkit" and importer.split(".")[0] == "cli":
        return True  # the command line is luxkit's own app
    return importer == owner or importer.startswith(owner + ".")


def test_no_private_names_across_modules():
    bad = []
    for m, imports in IMPORTS.items():
        for i in imports:
            for name in i.names:
                if _is_private(name):
                    bad.append(f"{m}:{i.line} imports {name} from {i.target}")
            if not _private_module_allowed(m, i.target):
                bad.append(f"{m}:{i.line} imports the private module {i.target}")
    assert bad == [], "\n".join(bad)


def test_no_private_attributes_of_imported_modules():
    bad = []
    for m, path in SOURCES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        aliases = {}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level:
                for a in node.names:
                    aliases[a.asname or a.name] = a.name
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.split(".")[0] in ("luxkit", "cli"):
                        aliases[a.asname or a.name.split(".")[0]] = a.name
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and _is_private(node.attr)):
                bad.append(f"{m}:{node.lineno} uses {node.value.id}.{node.attr}")
    assert bad == [], "\n".join(bad)


def test_function_level_imports_are_the_named_lazy_ones():
    bad = []
    for m, imports in IMPORTS.items():
        for i in imports:
            target = i.target
            if i.in_function and (m, target) not in LAZY:
                bad.append(f"{m}:{i.line} imports {target} inside a function")
    assert bad == [], "\n".join(bad)


@pytest.mark.parametrize("pair", sorted(LAZY), ids=lambda p: f"{p[0]}->{p[1]}")
def test_each_named_lazy_import_exists(pair):
    importer, target = pair
    assert any(i.target == target and i.in_function for i in IMPORTS[importer]), \
        f"{importer} no longer imports {target} lazily: remove it from LAZY"


def test_imports_go_down_the_layers():
    bad = []
    for m, imports in IMPORTS.items():
        for i in imports:
            if i.target in SOURCES and _layer(i.target) > _layer(m):
                bad.append(f"{m} (layer {_layer(m)}) imports {i.target} "
                           f"(layer {_layer(i.target)}) at line {i.line}")
    assert bad == [], "\n".join(bad)


def test_a_plain_import_loads_no_heavy_dependency():
    """``import luxkit`` and the info command's path load none of the heavy extras."""
    import subprocess
    import sys

    code = ("import sys, luxkit, cli.main, cli.info; "
            "print(sorted(m for m in ('numba', 'matplotlib', 'pyvista', 'scipy', 'colour') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True,
                         text=True, timeout=120, env={"PYTHONPATH": str(REPO), "PATH": ""})
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
