"""Shared support of the test suite: reference implementations and the repository root.

Test modules import these as ``from tests.support import paper`` (the ``tests`` directory
is a package, so pytest puts the repository root on ``sys.path``); nothing here is collected
as a test.

- ``paper``: the paper's closed-form coefficients, the reference of the symbolic engine.
- ``old_pulse``, ``old_dimer``, ``lm_numpy``: earlier implementations kept verbatim as the
  references of the current ones.
- ``dissipative_reference``: the damped chain integrated by SciPy, independently of lwa.chain.
"""

from pathlib import Path

import pytest

#: The repository root (the directory holding ``lwa/``, ``docs/``, ``README.md``), found from
#: this file so that tests read the repository's files whatever the working directory.
REPO = Path(__file__).resolve().parents[2]

#: The tests that run the compiled dissipative kernels (lwa.chain.dissipative): one
#: pytest-xdist group, so that under the README's test command (``-n auto --dist
#: loadgroup``) one worker compiles them once.
DISSIPATIVE = pytest.mark.xdist_group("dissipative")
#: The tests of the built Sphinx site: one group, so that its module-scoped fixture builds
#: the site once (two builds would write docs/auto_examples and docs/derivations at once).
SITE = pytest.mark.xdist_group("site")
