"""Docstring examples run as doctests; the Sphinx site builds without a warning.

Every ``>>>`` example in every module of ``lwa`` is run here, one test per module, so
that the examples users copy from the API reference stay true. ELLIPSIS and
NORMALIZE_WHITESPACE are on (an example may wrap a long line or elide a traceback); the
numbers are compared as printed.

The site build (``sphinx-build -W``, which executes the gallery) runs when the ``docs``
extra is installed and is skipped otherwise.
"""

from __future__ import annotations

import doctest
import importlib
import io
import os
import pkgutil
import subprocess
import sys
from pathlib import Path

import pytest

import lwa

ROOT = Path(__file__).resolve().parents[1]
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


def test_the_examples_are_found():
    # a guard against a finder that silently finds nothing (e.g. another lwa imported)
    assert Path(lwa.__file__).resolve().parent == ROOT / "lwa"
    assert "lwa" in WITH_EXAMPLES and "lwa.distributed" in WITH_EXAMPLES
    assert len(WITH_EXAMPLES) >= 10, WITH_EXAMPLES  # 23 modules when this was written


@pytest.mark.parametrize("name", WITH_EXAMPLES)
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


def test_sphinx_build(tmp_path):
    """``sphinx-build -W -b html docs ...`` with every gallery example executed afresh.

    About 20 s on 2 cores, most of it in the gallery; writes docs/auto_examples/ (git
    ignores it) and the HTML to a temporary directory.
    """
    pytest.importorskip("sphinx", reason="the docs extra is not installed")
    for extra in ("numpydoc", "myst_parser", "sphinx_gallery", "pydata_sphinx_theme"):
        pytest.importorskip(extra, reason=f"{extra} (docs extra) is not installed")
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
