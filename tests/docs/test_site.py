"""Docstring examples run as doctests; the Sphinx site builds without a warning.

Every ``>>>`` example in every module of ``lwa`` is run here, one test per module, so
that the examples users copy from the API reference stay true. ELLIPSIS and
NORMALIZE_WHITESPACE are on (an example may wrap a long line or elide a traceback); the
numbers are compared as printed.

The site build (``sphinx-build -W``, which executes the gallery) runs when the ``docs``
extra is installed and is skipped otherwise. On the built site: no page loads MathJax from
the web (the site serves its own copy), every formula typesets with that copy (run by
node, where node is installed), and no page shows an empty "Section Navigation".
"""

from __future__ import annotations

import doctest
import importlib
import io
import json
import os
import pkgutil
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import lwa
from tests.support import DISSIPATIVE, REPO, SITE

ROOT = REPO
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _modules() -> list[str]:
    names = ["lwa"]
    names += [m.name for m in pkgutil.walk_packages(lwa.__path__, "lwa.")]
    # a __main__ module runs its command on import
    return sorted(n for n in names if not n.endswith(".__main__"))


def _doctests(name: str) -> list[doctest.DocTest]:
    module = importlib.import_module(name)
    # only objects defined in this module (re-exports are tested where they live)
    tests = doctest.DocTestFinder(exclude_empty=True).find(module, name)
    return [t for t in tests if t.examples]


def _modules_with_examples() -> list[str]:
    os.environ.setdefault("MPLBACKEND", "Agg")
    return [n for n in _modules() if _doctests(n)]


WITH_EXAMPLES = _modules_with_examples()
#: Modules whose examples run a damped chain (tests.support.DISSIPATIVE).
DAMPED_EXAMPLES = {
    "lwa.chain.excitations",
    "lwa.chain.piston",
    "lwa.compare.damped",
    "lwa.exact.attenuation",
}


def test_the_examples_are_found():
    # a guard against a finder that silently finds nothing (e.g. another lwa imported)
    assert Path(lwa.__file__).resolve().parent == ROOT / "lwa"
    assert "lwa" in WITH_EXAMPLES and "lwa.distributed" in WITH_EXAMPLES
    assert len(WITH_EXAMPLES) >= 10, WITH_EXAMPLES  # 23 modules when this was written
    assert DAMPED_EXAMPLES <= set(WITH_EXAMPLES), DAMPED_EXAMPLES - set(WITH_EXAMPLES)


@pytest.mark.parametrize(
    "name",
    [pytest.param(n, marks=DISSIPATIVE) if n in DAMPED_EXAMPLES else n for n in WITH_EXAMPLES],
)
def test_docstring_examples(name):
    out = io.StringIO()
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    try:
        for test in _doctests(name):
            runner.run(test, out=out.write)
    finally:
        if "matplotlib.pyplot" in sys.modules:
            sys.modules["matplotlib.pyplot"].close("all")
    result = runner.summarize(verbose=False)
    assert result.attempted > 0
    assert result.failed == 0, out.getvalue()


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """``sphinx-build -W -b html docs ...`` with every gallery example executed afresh.

    About 20 s on 2 cores, most of it in the gallery; writes docs/auto_examples/ (git
    ignores it) and the HTML to a temporary directory, which is returned.
    """
    pytest.importorskip("sphinx", reason="the docs extra is not installed")
    for extra in (
        "numpydoc",
        "myst_parser",
        "sphinx_gallery",
        "pydata_sphinx_theme",
        "sphinx-mathjax-offline",
    ):
        pytest.importorskip(extra, reason=f"{extra} (docs extra) is not installed")
    tmp_path = tmp_path_factory.mktemp("docs")
    html = tmp_path / "html"
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=str(ROOT))
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "sphinx",
            "-W",
            "--keep-going",
            "-q",
            "-b",
            "html",
            "-d",
            str(tmp_path / "doctrees"),
            # execute every example even if docs/auto_examples holds an up-to-date run
            "-D",
            "sphinx_gallery_conf.run_stale_examples=True",
            str(ROOT / "docs"),
            str(html),
        ],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-6000:]
    return html


@SITE
def test_sphinx_build(site):
    html = site
    # the pages exist and hold what they should
    theory = (html / "api" / "theory.html").read_text()
    assert 'id="lwa.theory.beta"' in theory
    assert 'id="lwa.distributed.executor"' in (html / "api" / "distributed.html").read_text()
    derivation = (html / "derivations" / "derivation_k3_2.html").read_text()
    assert derivation.count('class="math') > 20  # the $...$ maths became MathJax blocks
    examples = sorted((ROOT / "docs" / "examples").glob("plot_*.py"))
    assert len(examples) >= 4
    for ex in examples:
        page = (html / "auto_examples" / f"{ex.stem}.html").read_text()
        assert "sphx-glr-script-out" in page or "sphx-glr-single-img" in page, ex.name
    for page in ("chain", "compare", "paper_checks", "clusters"):
        assert (html / f"{page}.html").exists()


# -- the maths render without a network ----------------------------------------------------

_SCRIPT = re.compile(r"<script\b[^>]*\bsrc=\"([^\"]+)\"", re.I)
_MATH = re.compile(r"<(span|div) class=\"math notranslate nohighlight\">\s*(.*?)\s*</\1>", re.S)


def _pages(html: Path) -> dict[str, str]:
    return {
        str(p.relative_to(html)): p.read_text()
        for p in sorted(html.rglob("*.html"))
        if "_static" not in p.parts
    }


def _tex(fragment: str) -> str:
    """The TeX of a math element (its ``\\(...\\)`` or ``\\[...\\]`` delimiters removed)."""
    import html as html_lib

    tex = html_lib.unescape(fragment).strip()
    for a, b in (("\\(", "\\)"), ("\\[", "\\]")):
        if tex.startswith(a) and tex.endswith(b):
            return tex[len(a) : -len(b)].strip()
    return tex


@SITE
def test_mathjax_is_served_from_the_site(site):
    """Every page with maths loads MathJax from a file of the built site, none from the web;
    the fonts of MathJax's CommonHTML output are there too."""
    pages = _pages(site)
    with_math = {name: text for name, text in pages.items() if _MATH.search(text)}
    assert len(with_math) >= 4, sorted(with_math)  # the derivations and examples
    for name, text in pages.items():
        scripts = _SCRIPT.findall(text)
        remote = [s for s in scripts if re.match(r"(https?:)?//", s)]
        assert not [s for s in remote if "mathjax" in s.lower()], (name, remote)
        mathjax = [s for s in scripts if "mathjax" in s.lower()]
        if name in with_math:
            assert len(mathjax) == 1, (name, mathjax)
            local = (site / name).parent / mathjax[0]
            assert local.resolve().is_file(), (name, mathjax[0])
            assert local.resolve() == (site / "_static" / "mathjax" / "tex-chtml.js").resolve()
    fonts = site / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert len(list(fonts.glob("*.woff"))) >= 20


@SITE
def test_every_formula_typesets_with_the_sites_mathjax(site, tmp_path):
    """The site's own MathJax copy (run by node, loading only its local files) turns every
    formula of every page into MathML without an error (an undefined macro or a TeX
    syntax error would give an ``merror``)."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed")
    formulas = sorted(
        {_tex(m.group(2)) for text in _pages(site).values() for m in _MATH.finditer(text)}
    )
    assert len(formulas) > 100
    script = tmp_path / "typeset.js"
    script.write_text(
        """
const dir = process.argv[2];
const formulas = JSON.parse(require("fs").readFileSync(0, "utf8"));
require(dir + "/node-main.js").init({
  loader: {paths: {mathjax: dir}, load: ["input/tex", "adaptors/liteDOM"]},
  tex: {packages: {"[-]": ["noundefined"]}},
}).then(async (MathJax) => {
  const failed = [];
  for (const tex of formulas) {
    try {
      const mml = await MathJax.tex2mmlPromise(tex, {display: true});
      if (mml.includes("<merror")) failed.push([tex, mml]);
    } catch (e) {
      failed.push([tex, String(e)]);
    }
  }
  console.log(JSON.stringify(failed));
});
"""
    )
    proc = subprocess.run(
        [node, str(script), str(site / "_static" / "mathjax")],
        input=json.dumps(formulas),
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    failed = json.loads(proc.stdout.strip().splitlines()[-1])
    assert failed == [], failed[:5]


@SITE
def test_no_page_has_an_empty_section_navigation(site):
    nav = re.compile(r"<nav class=\"bd-docs-nav bd-links\"[^>]*>(.*?)</nav>", re.S)
    empty = [
        name
        for name, text in _pages(site).items()
        if (m := nav.search(text)) is not None and "<li" not in m.group(1)
    ]
    assert empty == []
