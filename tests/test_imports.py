"""Imports run one way and a command loads only what it uses (checked in a fresh process)."""

import os
import subprocess
import sys

import pytest

HEAVY = ("sympy", "numba", "scipy", "matplotlib")


def _loaded(code: str, names=HEAVY, env=None) -> set[str]:
    """Which of ``names`` are in sys.modules after running ``code`` in a fresh process
    (environment ``env``, default this one's)."""
    probe = f"{code}\nimport sys\nprint(' '.join(m for m in {tuple(names)!r} if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
        env=env,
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


def test_simulate_prints_the_same_with_numba_loaded_as_it_loads_by_itself():
    """What ``lwa simulate`` prints with numba loaded without its SciPy probes (the
    command's way) equals what it prints with numba imported first, SciPy and all (the
    general import, which ``_load_numba_without_scipy`` then leaves alone)."""
    argv = ["simulate", "--materials", "steel", "--cell", "1", "--beads", "20"]
    argv += ["--velocity", "1", "--t-end", "1e-4", "--sensors", "5,10", "--format", "json"]
    argv.append("--no-progress")
    run = "import runpy, sys\nsys.argv = ['lwa', *sys.argv[1:]]\ntry:\n"
    run += "    runpy.run_module('lwa.cli', run_name='__main__')\nfinally:\n"
    run += "    print('scipy' in sys.modules, file=sys.stderr)\n"
    outs = {}
    for first in ("", "import numba, numba.np.arraymath\n"):
        code = first + run
        out = subprocess.run(
            [sys.executable, "-c", code, *argv],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert out.returncode == 0, out.stderr
        outs[out.stderr.split()[-1]] = out.stdout
    assert set(outs) == {"False", "True"}  # without SciPy, and with it
    assert outs["False"] == outs["True"] and '"velocity_m_per_s"' in outs["False"]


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


def test_parser_loads_no_numpy():
    """Building the parser (``--closure`` choices from :mod:`lwa.symbolic.closures`, the
    models' help on demand) loads neither NumPy nor SymPy."""
    assert _loaded("import lwa.cli.command as c; c.build_parser()", ("numpy", "sympy")) == set()


def test_second_coeffs_process_loads_neither_numpy_nor_sympy(tmp_path):
    """A second ``lwa coeffs`` prints from the disk cache a first one filled, loading neither
    NumPy nor SymPy (what keeps it within its 0.3 s, see benchmarks/bench_symbolic.py)."""
    argv = ["coeffs", "--k", "3/2", "--order", "2", "--closure", "m2", "--format", "json"]
    env = dict(os.environ, LWA_CACHE_DIR=str(tmp_path))
    env.pop("LWA_NO_CACHE", None)
    cmd = [sys.executable, "-m", "lwa.cli", *argv]
    first = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True, timeout=300)
    code = (
        "import contextlib, io\nfrom lwa.cli import main\nout = io.StringIO()\n"
        f"with contextlib.redirect_stdout(out):\n    assert main({argv!r}) == 0\n"
        f"assert out.getvalue() == {first.stdout!r}"
    )
    assert _loaded(code, ("numpy", "sympy"), env=env) == set()
