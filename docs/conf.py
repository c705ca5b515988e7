"""Sphinx configuration of luxkit's documentation.

Build it from the repository root with one command (``pip install -e ".[docs]"`` first)::

    python3 -m sphinx -W -n -b html docs docs/_build/html

``-W`` turns every warning into an error and ``-n`` (nitpicky) makes every cross-reference
that does not resolve a warning. The API and command-line references, the scene keys, the
``--json`` keys and the error tables are generated from the code by ``_ext/luxkit_docs.py``
when the build starts; the gallery (``../examples``) and the validation figures
(``_ext/validation_figures.py``) are made by running their scripts.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
REPO = DOCS.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(DOCS / "_ext"))
os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("PYVISTA_OFF_SCREEN", "true")

import luxkit  # noqa: E402

project = "luxkit"
author = "the luxkit developers"
copyright = "luxkit developers"
release = luxkit.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "luxkit_docs",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
smartquotes = False  # "--json" stays two hyphens, quotes stay straight
exclude_patterns = ["_build", "_generated/*.md", "make_*.py", "conftest.py",
                    "**/sg_execution_times.rst"]
templates_path: list[str] = []

# -- Markdown (MyST) -----------------------------------------------------------------------
myst_enable_extensions = ["colon_fence", "deflist", "dollarmath", "attrs_inline"]
myst_heading_anchors = 3

# -- the API reference -------------------------------------------------------------------
autodoc_typehints = "none"           # the numpydoc sections give types with units
autodoc_member_order = "bysource"
autodoc_default_options = {"show-inheritance": False}
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_param = False       # types as text: '(n, 3) float' is no cross-reference
napoleon_use_ivar = True
napoleon_custom_sections = [("Keys", "params_style")]  # photometry.Summary's keys
add_module_names = False

nitpicky = True
# names of other projects (no intersphinx: the build needs no network)
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|np|pathlib|typing|collections|pandas|pd|matplotlib|pyvista|pv|trimesh"
               r"|scipy|dask|distributed|click|typer|datetime|io|os|enum|concurrent|zipfile|webbrowser)\b.*"),
    (r"py:.*", r"(str|int|float|bool|bytes|dict|list|tuple|set|frozenset|object|callable"
               r"|None|Path|ndarray|array_like|optional|iterable|sequence|mapping|any|type"
               r"|ValueError|TypeError|Exception|UserWarning|Warning|OSError|KeyError"
               r"|IndexError|RuntimeError|FileNotFoundError)"),
]

# -- the gallery ----------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": [str(REPO / "examples"), str(REPO / "benchmarks" / "validation")],
    "gallery_dirs": ["gallery", "validation"],
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "capture_repr": (),
    "show_memory": False,
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
}

# -- HTML --------------------------------------------------------------------------------
html_theme = "furo"
html_title = f"luxkit {release}"
html_static_path: list[str] = []
html_show_sourcelink = False
html_theme_options = {"navigation_with_keys": True}
