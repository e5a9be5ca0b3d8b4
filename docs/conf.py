"""Sphinx configuration of the lwa documentation.

Build (from the repository root)::

    pip install -e ".[docs]"
    sphinx-build -W -b html docs docs/_build/html

The pages are the Markdown guides in ``docs/*.md`` (MyST), the derivation documents of
``derivations/`` (included verbatim, their ``$...$`` maths rendered by MathJax), an API
reference generated from the numpydoc docstrings and a gallery of examples
(``docs/examples/plot_*.py``) that sphinx-gallery executes on every build.

MathJax is served from the built site (``_static/mathjax/``, MathJax 3.2.2 from the
``sphinx-mathjax-offline`` package of the ``docs`` extra), so the formulas render without
a network; ``tests/docs/test_site.py`` checks that no page loads MathJax from elsewhere.
"""

import os
import re
import sys
import warnings
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
# document the source tree this conf.py belongs to, even if another copy is installed
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MPLBACKEND", "Agg")

import lwa  # noqa: E402

# -- the derivation documents: every derivations/*.md becomes a page ------------------------
# (a one-line MyST include, written here so that a new derivation needs no docs change;
# docs/derivations/ is generated and ignored by git)
_DERIVATIONS = DOCS / "derivations"
_DERIVATIONS.mkdir(exist_ok=True)
_wanted = {
    f"{src.stem}.md": f"```{{include}} ../../derivations/{src.name}\n```\n"
    for src in sorted((ROOT / "derivations").glob("*.md"))
}
for _old in _DERIVATIONS.glob("*.md"):
    if _old.name not in _wanted:
        _old.unlink()
for _name, _text in _wanted.items():
    _page = _DERIVATIONS / _name
    if not _page.exists() or _page.read_text() != _text:  # rewrite only on change
        _page.write_text(_text)

# -- project -------------------------------------------------------------------------------
project = "lwa"
author = "the lwa authors"
copyright = "lwa authors"  # noqa: A001 - Sphinx's name
release = lwa.__version__
version = release.split("+")[0]

# -- general -------------------------------------------------------------------------------
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    # a copy of MathJax in the built site (sets mathjax_path to _static/mathjax/tex-chtml.js)
    "sphinx-mathjax-offline",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = [
    "_build",
    # sphinx-gallery writes these; its own .rst/.md outputs are the pages
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "auto_examples/*.zip",
    "auto_examples/*.json",
    "auto_examples/*.codeobj.json",
    # the examples' sources are rendered by the gallery, not as pages
    "examples",
]
templates_path = []
# every cross-reference must resolve (with -W a broken one fails the build), except these
# targets, which public docstrings name but the reference documents under another path:
nitpicky = True
nitpick_ignore = [
    # lwa.symbolic: documented as lwa.symbolic.<name> from the package's __all__,
    # referenced by their submodule paths or unqualified
    ("py:data", "SYMBOLS"),
    ("py:class", "CellConsistency"),
    # lwa.chain: helpers outside lwa.chain's __all__, named from its docstrings
    ("py:func", "shortest_period"),
    ("py:data", "DEFAULT_STEPS_PER_PERIOD"),
    # lwa.models: an attribute listed in a numpydoc "Attributes" section (no target of
    # its own), an unqualified function of lwa.models, a submodule path of lwa.symbolic and
    # lwa.symbolic.CLOSURES (data without a docstring, so autodoc gives it no entry)
    ("py:attr", "Prediction.extra"),
    ("py:func", "register"),
    ("py:data", "lwa.symbolic.CLOSURES"),
    # lwa.compare: Sweep.models is a field listed under "Attributes"
    ("py:attr", "models"),
]
# any reference into lwa.symbolic's submodules (lwa.symbolic.cell, .travelling.<name>, ...):
# the package documents its __all__ only
nitpick_ignore_regex = [(r"py:(mod|func|class|data)", r"lwa\.symbolic\.[a-z_]+(\.\w+)?")]
language = "en"
add_module_names = False

# -- MyST (the Markdown guides and the derivation documents) -------------------------------
# dollarmath: $...$ and $$...$$ as in derivations/*.md; amsmath: \begin{align} blocks
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
# the derivation documents put $$...$$ display maths inside paragraphs (GitHub renders it)
myst_dmath_double_inline = True
myst_heading_anchors = 3

# -- autodoc / numpydoc --------------------------------------------------------------------
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "none"  # the numpydoc "Parameters" sections carry the types
autosummary_generate = False
numpydoc_show_class_members = False  # dataclass attributes are documented in "Attributes"
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True

# -- sphinx-gallery (pattern of py-pde / matplotlib: every plot_*.py is executed) ----------
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",  # execute every example
    "ignore_pattern": r"__init__\.py",
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_signature": False,
    "capture_repr": ("_repr_html_",),
    "image_scrapers": ("matplotlib",),
    "matplotlib_animations": False,
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "reset_modules": ("matplotlib",),
    "write_computation_times": False,  # no sg_execution_times page among the guides
}

# -- HTML ----------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"lwa {version}"
html_theme_options = {
    "navigation_with_keys": False,
    "header_links_before_dropdown": 4,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path = []
# pages without sub-pages (the guides, the derivations) get no primary sidebar: the
# theme's "Section Navigation" would be an empty heading there
html_sidebars = {"*": [], "derivations/*": []}
html_show_sourcelink = False


# -- the top-level page: a table of lwa's names, each linked to where it is documented ------
# lwa/__init__.py re-exports names lazily from the modules below; each object is documented
# once, at its home, and the table is rebuilt from lwa.__all__ on every build (a name found
# in none of these modules fails the build).
DOCUMENTED_MODULES = [
    "lwa.errors",
    "lwa.cell",
    "lwa.symbolic",
    "lwa.theory",
    "lwa.models",
    "lwa.chain",
    "lwa.measure",
    "lwa.compare",
    "lwa.distributed",
]


def _home(obj):
    import importlib

    for modname in DOCUMENTED_MODULES:
        mod = importlib.import_module(modname)
        for attr in getattr(mod, "__all__", ()):
            if getattr(mod, attr, None) is obj:
                return f"{modname}.{attr}"
    return None


def toplevel_table() -> str:
    import inspect

    rows = []
    for name in lwa.__all__:
        if name.startswith("__"):
            continue
        obj = getattr(lwa, name)
        home = _home(obj)
        if home is None:
            raise RuntimeError(
                f"lwa.{name} is in none of the documented modules; add its module to "
                "DOCUMENTED_MODULES in docs/conf.py and a page under docs/api/"
            )
        if inspect.isclass(obj) or inspect.isfunction(obj) or inspect.ismodule(obj):
            target = f":py:obj:`lwa.{name} <{home}>`"
            doc = (inspect.getdoc(obj) or "").strip()
            # first line, cross-references made literals (they are relative to their module)
            summary = re.sub(r":[a-z:]+:`~?([^`<]+?)(?: <[^`]*>)?`", r"``\1``", doc.split("\n")[0])
        else:  # data: no page of its own
            target = f"``lwa.{name}``"
            summary = f"``{obj!r}``"
        rows.append(f"   * - {target}\n     - {summary} (``{home}``)")
    head = "   * - name\n     - summary (where it is defined)"
    return ".. list-table::\n   :header-rows: 1\n   :widths: 30 70\n\n" + "\n".join([head, *rows])


def _add_toplevel_table(app, docname, source):
    if docname == "api/lwa":
        source[0] = source[0].replace(".. lwa-toplevel-table", toplevel_table())


def _toplevel_always_outdated(app, env, added, changed, removed):
    return ["api/lwa"]  # the table follows lwa.__all__, not the page's source


def setup(app):
    app.connect("source-read", _add_toplevel_table)
    app.connect("env-get-outdated", _toplevel_always_outdated)


# matplotlib in examples: no interactive backend, no font-cache chatter in the log
warnings.filterwarnings("ignore", message="Matplotlib is currently using agg")
