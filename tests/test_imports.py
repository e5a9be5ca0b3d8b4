"""Imports run one way and a command loads only what it uses (checked in a fresh process)."""

import subprocess
import sys

import pytest

HEAVY = ("sympy", "numba", "scipy", "matplotlib")


def _loaded(code: str) -> set[str]:
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {HEAVY!r} if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True, timeout=300
    )
    return set(out.stdout.split())


@pytest.mark.parametrize(
    "code, allowed",
    [
        ("import lwa", set()),
        ("import lwa.cli.command as c; c.build_parser()", set()),
        ("import lwa.models as m; m.get_model('m1').predict(m.base.Cell((1, 0.5)))", set()),
        ("import lwa.theory as t; t.beta(0.5)", set()),
        ("import lwa.chain.materials", set()),
        ("from lwa.chain import hertz_chain, static_state, simulate", set()),
    ],
)
def test_light_imports(code, allowed):
    assert _loaded(code) - allowed == set()


def test_simulate_never_loads_sympy():
    code = (
        "import contextlib, io\nfrom lwa.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['simulate', '--beads', '10', '--velocity', '1', '--no-gravity']) == 0"
    )
    loaded = _loaded(code)
    assert "sympy" not in loaded and "numba" in loaded  # the integrator is compiled
