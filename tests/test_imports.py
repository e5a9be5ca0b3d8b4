"""Imports run one way and a command loads only what it uses (checked in a fresh process)."""

import subprocess
import sys

import pytest

HEAVY = ("sympy", "numba", "scipy", "matplotlib")


def _loaded(code: str, names=HEAVY) -> set[str]:
    """Which of ``names`` are in sys.modules after running ``code`` in a fresh process."""
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {tuple(names)!r} if m in sys.modules))"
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


def test_simulate_never_loads_scipy():
    """``lwa simulate`` (integration, summary, reach test) runs without SciPy, numba's
    probes of it included; SciPy imports normally in the same process afterwards."""
    names = ("scipy", "scipy.linalg", "scipy.interpolate", "scipy.optimize")
    code = (
        "import contextlib, io\nfrom lwa.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['simulate', '--beads', '10', '--velocity', '1', '--no-progress']) == 0"
    )
    assert _loaded(code, names) == set()
    after = code + "\nimport scipy.linalg\nassert scipy.linalg.solve([[2.0]], [1.0])[0] == 0.5"
    assert _loaded(after, names) >= {"scipy", "scipy.linalg"}


@pytest.mark.parametrize(
    "code",
    [
        "import lwa",
        "import lwa.validate as v; v.check_k('3/2'); v.check_count(3, 'n')",
        "import lwa.cli.parsers as p; p.parse_k('3/2'); p.finite_json([float('nan')])",
    ],
)
def test_startup_loads_neither_numpy_nor_metadata(code):
    """What every ``lwa`` process pays: neither NumPy (~0.2 s) nor importlib.metadata."""
    assert _loaded(code, ("numpy", "importlib.metadata")) == set()


def test_version_on_first_use():
    code = "import lwa, importlib.metadata as md\nassert lwa.__version__ == md.version('lwa')"
    subprocess.run([sys.executable, "-c", code], check=True, timeout=300)


def test_builtin_command_skips_plugin_discovery():
    """``lwa coeffs`` does not scan entry points; ``lwa check`` (a plug-in) still works."""
    code = (
        "import contextlib, io\nfrom lwa.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['beta', '--k', '3/2', '--omega', '0.5']) == 0"
    )
    assert "importlib.metadata" not in _loaded(code, ("importlib.metadata",))
    out = subprocess.run(
        [sys.executable, "-m", "lwa.cli", "check", "--help"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0 and "--quick" in out.stdout


def test_coeffs_closures_from_the_shipped_table():
    """``lwa coeffs --closure`` choices come from the shipped table, equal to CLOSURES."""
    from lwa.cli.theory import _Closures
    from lwa.symbolic import CLOSURES

    assert tuple(_Closures()) == tuple(CLOSURES) and "m1" in _Closures()
    assert "nope" not in _Closures()


@pytest.mark.parametrize(
    "code",
    [
        "import lwa.cli.command as c; c.build_parser()",
        # order 4 at a shipped k prints from lwa/symbolic/generated/coefficients.json
        "import contextlib, io\nfrom lwa.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['coeffs', '--k', '3/2', '--closure', 'm2']) == 0",
    ],
)
def test_parser_and_shipped_coeffs_load_no_numpy(code):
    assert _loaded(code, ("numpy", "sympy")) == set()
