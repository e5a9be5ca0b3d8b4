"""Every input gets a result or a one-line error, checked in-process.

Each refused case asserts: exit status 2, exactly one line on stderr that names the option
or the limit, no traceback, and no file written (the checks run before any work). Each
accepted case asserts the numbers printed.
"""

import importlib.util
import json
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import lwa
from lwa.cli import main

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "afile").write_text("a file, not a folder")
    return tmp_path


def _run(capsys, argv):
    try:
        rc = main(argv)
    except SystemExit as exc:  # a usage error of argparse (also one line)
        rc = exc.code
    out = capsys.readouterr()
    return rc, out.out, out.err


_VERSION = lwa.__version__  # the one home of the version
SIM = ["simulate", "--velocity", "1", "--no-progress"]
#: The 60-bead steel:PTFE chain of the --record-beads and --stream-peaks cases.
REC = ["simulate", "--materials", "steel:ptfe", "--cell", "1:1", "--beads", "60"]
REC += ["--velocity", "1.37", "--no-progress", "--format", "json"]
ND = ["simulate", "--velocity", "1", "--no-progress", "--k", "2", "--masses", "1,0.5"]

# The one table of the command line's answers to bad, conflicting or unusual input:
# (argv, exit status, a substring of the answer). Exit 2: the substring is in the one line
# on stderr (nothing on stdout, no traceback, no file written); exit 0: it is in stdout.
# 'afile' is a file in the working folder.
CASES = [
    # -- output paths
    (SIM + ["-o", "afile/run.npz"], 2, "-o='afile/run.npz': cannot write, the folder"),
    (SIM + ["--plot", "afile/a.png"], 2, "--plot='afile/a.png': cannot write"),
    (SIM + ["--spacetime", "afile/st.png"], 2, "--spacetime='afile/st.png': cannot write"),
    (SIM + ["-o", "run.txt"], 2, "-o='run.txt' is not allowed; the file name must end in .npz"),
    (SIM + ["--plot", "forces.txt"], 2, "must end in .png, .pdf or .svg"),
    (["plot-beta", "-o", "x.gif"], 2, ".png, .pdf or .svg"),
    (["plot-beta", "-o", "/nonexistent/dir/x.png"], 2, "cannot write, the folder"),
    (["compare", "--omega", "0.5", "-o", "afile/c"], 2, "-o='afile/c': cannot create the folder"),
    (["exact", "-o", "afile/x.csv"], 2, "-o='afile/x.csv': cannot write"),
    (["exact", "--plot", "x.txt"], 2, "must end in .png, .pdf or .svg"),
    (["check", "-o", "afile/rep"], 2, "-o='afile/rep': cannot create the folder"),
    # -- simulate: values, resources, reach
    (SIM + ["--dt", "1"], 2, "--dt=1.0 is not allowed; it must resolve the shortest contact"),
    (SIM + ["--t-end", "1e-9"], 2, "--t-end=1e-09 is too short for sensor bead 25"),
    (SIM + ["--t-end", "1e-4"], 2, "the pulse needs at least 0.000147 s to reach it"),
    (SIM + ["--t-end", "1.5e-4"], 2, "the pulse did not reach sensor bead 25"),
    (
        ["simulate", "--beads", "2000", "--velocity", "1", "--record-beads", "sensors"]
        + ["--stream-peaks", "--t-end", "3e-3", "--no-progress"],
        2,
        "--t-end=0.003 is too short for sensor bead 1333",
    ),
    (SIM + ["--sensors", "36,38", "--stop-at-bead", "20"], 2, "every sensor must be <= 20"),
    (SIM + ["--sensors", "24,13"], 2, "--sensors='24,13' is not allowed; give at least two"),
    (SIM + ["--sensors", "13,50"], 2, "--sensors='13,50' is not allowed"),
    (SIM + ["--k", "1e6", "--masses", "1,1"], 2, "--k='1e6' is not allowed for the chain"),
    (SIM + ["--k", "0.9"], 2, "--k='0.9' is not allowed"),
    (SIM + ["--masses", "1,-2"], 2, "--masses='1,-2' is not allowed"),
    (SIM + ["--beads", "100000000"], 2, "needs about 20 GB of memory; the limit is --max-memory=2"),
    (SIM + ["--beads", "1e9"], 2, "needs about 200 GB of memory"),
    (SIM + ["--beads", "2.5"], 2, "--beads='2.5' is not allowed; give an integer >= 2"),
    (SIM + ["--beads", "1"], 2, "--beads=1 is not allowed; give an integer >= 2 (the speed is"),
    (SIM + ["--beads", "0"], 2, "--beads=0 is not allowed"),
    (SIM + ["--dt", "1e-12"], 2, "the limit is --max-bead-steps=1e+10"),
    (SIM + ["--t-end", "1e3"], 2, "the limit is --max-bead-steps=1e+10"),
    (SIM + ["--plot-beads", "0,50"], 2, "--plot-beads='0,50' is not allowed; give beads in 1..38"),
    (SIM + ["--sample-interval", "1"], 2, "--sample-interval=1.0 is not allowed"),
    (SIM + ["--kick", "striker", "--striker", "none"], 2, "the chain has no striker"),
    (SIM + ["--gravity", "nan"], 2, "argument --gravity: 'nan' is not allowed; give a finite"),
    (SIM + ["--precompression", "-1"], 2, "--precompression=-1.0 is not allowed"),
    (SIM + ["--energy-tolerance", "inf"], 2, "argument --energy-tolerance: 'inf' is not allowed"),
    (SIM + ["--velocity", "0"], 2, "--velocity=0.0 is not allowed"),
    (["simulate", "--velocity", "1e9"], 2, "x the bead radius at the contact of beads 37 and 38"),
    (["simulate", "--height", "1e9"], 2, "x the bead radius"),
    (SIM + ["--precompression", "1e9"], 2, "the Hertz contact law is meaningless beyond"),
    (SIM + ["--gravity", "1e9"], 2, "the Hertz contact law is meaningless beyond"),
    (SIM + ["--materials", "steel:foo"], 2, "foo"),
    (SIM + ["--materials", "steel:ptfe", "--cell", "2:1:1"], 2, "--cell='2:1:1' is not allowed"),
    (SIM + ["--materials", "steel:ptfe", "--cell", "0:1"], 2, "--cell='0:1' is not allowed"),
    (SIM + ["--materials", "steel:ptfe", "--cell", "21:1"], 2, "give 2 bead counts in 1..20"),
    # -- simulate: conflicting or ignored options (both named)
    (SIM + ["--materials", ""], 2, "--materials='' is not allowed; give material names"),
    (SIM + ["--materials", "steel:"], 2, "--materials='steel:' is not allowed"),
    (SIM + ["--sequence", "steel,,ptfe"], 2, "--sequence='steel,,ptfe' is not allowed"),
    (
        SIM + ["--no-gravity", "--gravity", "9.8"],
        2,
        "--no-gravity cannot be combined with --gravity",
    ),
    (
        SIM + ["--sequence", "steel,ptfe", "--materials", "steel"],
        2,
        "--sequence cannot be combined with --materials",
    ),
    (
        SIM + ["--sequence", "steel,ptfe", "--cell", "2:1"],
        2,
        "--sequence cannot be combined with --cell",
    ),
    (ND + ["--materials", "steel"], 2, "--materials cannot be combined with --k/--masses"),
    (ND + ["--gravity", "9.8"], 2, "--gravity cannot be combined with --k/--masses"),
    (ND + ["--precompression", "1"], 2, "--precompression cannot be combined with --k/--masses"),
    (SIM + ["--kappa", "2"], 2, "--kappa goes with --k/--masses"),
    (SIM + ["--striker-mass", "1"], 2, "--striker-mass goes with --k/--masses"),
    # -- simulate: --record-beads and --stream-peaks
    (REC + ["--record-beads", "20,40"], 2, "--record-beads='20,40' needs --t-end"),
    (REC + ["--t-end", "1e-3", "--record-beads", "0,20"], 2, "give beads in 1..60"),
    (REC + ["--t-end", "1e-3", "--record-beads", "20,x"], 2, "--record-beads='20,x' is not allo"),
    (REC + ["--t-end", "1e-3", "--record-beads", "20"], 2, "the default sensors (n/3, 2n/3) 40"),
    (
        REC + ["--t-end", "1e-3", "--sensors", "10,30", "--record-beads", "10,20"],
        2,
        "does not record --sensors 30",
    ),
    (
        REC + ["--t-end", "1e-3", "--record-beads", "sensors", "--stop-at-bead", "50"],
        2,
        "not allowed with --stop-at-bead",
    ),
    (
        REC + ["--t-end", "1e-3", "--record-beads", "sensors", "--spacetime", "st.png"],
        2,
        "not allowed with --spacetime",
    ),
    (
        REC + ["--t-end", "1e-3", "--record-beads", "sensors", "--plot-beads", "5"],
        2,
        "does not record the --plot-beads 5",
    ),
    (REC + ["--stream-peaks"], 2, "--stream-peaks is not allowed without --t-end or --sample-int"),
    (
        REC + ["--stream-peaks", "--t-end", "1e-3", "--stop-at-bead", "50"],
        2,
        "is not allowed with --stop-at-bead=50",
    ),
    # -- beta
    (["beta", "--omega", "x"], 2, "--omega='x'"),
    (["beta", "--omega", ","], 2, "--omega=','"),
    (
        ["beta", "--omega", "1e100"],
        2,
        "--omega='1e100' is not allowed; give mass ratios 0 <= omega",
    ),
    (["beta", "--omega", "1e160"], 2, "--omega='1e160' is not allowed"),
    (["beta", "--omega", "0.5", "--D", "1e-300"], 2, "--D=1e-300 is not allowed"),
    (["beta", "--omega", "1", "--D", "-1"], 2, "--D='-1' is not allowed; give a bead spacing"),
    (["beta", "--omega", "0.1:1:100000000"], 2, "the count must be in 1..1000000"),
    (["beta", "--omega", "1,,2"], 2, "--omega='1,,2' is not allowed; an item of the list is empty"),
    (["beta", "--omega", "inf:1:3"], 2, "--omega='inf:1:3' is not allowed; the start 'inf'"),
    (["beta", "--omega", "nan"], 2, "--omega='nan' is not allowed"),
    (["beta", "--omega", "-1"], 2, "--omega='-1' is not allowed; give mass ratios m2/m1 >= 0"),
    (["beta", "--omega", "3", "--k", "2"], 2, "so B is not finite and positive"),
    (["beta", "--omega", "8", "--k", "3"], 2, "no arch solution"),
    (["beta", "--omega", "1", "--k", "1"], 2, "--k='1' is not allowed"),
    (["beta", "--omega", "1", "--k", "k"], 2, "needs a number"),
    (["beta", "--masses", "1,1e200"], 2, "the largest over the smallest must be <= 1e+12"),
    (["beta", "--masses", "1,0.5", "--D", "2"], 2, "--D=2.0 cannot be combined with --masses"),
    (["beta", "--masses", "1,8", "--k", "3"], 2, "has no pulse for k=3, cell masses 1, 8"),
    (["beta", "--masses", "1,0.5", "--omega", "1"], 2, "--omega cannot be combined with --masses"),
    (["beta", "--materials", ""], 2, "--materials='' is not allowed; give material names"),
    (["beta", "--materials", "steel", "--masses", "1"], 2, "--materials cannot be combined with"),
    (["beta", "--omega", "1", "--model", "nosuch"], 2, "--model"),
    (["beta", "--model", "twofield", "--omega", "0.5"], 0, "infinite support: the profile has"),
    (["beta", "--model", "pade", "--omega", "1"], 0, "pi/beta = inf: infinite support"),
    (["beta", "--model", "all", "--omega", "1"], 0, "model = exact"),
    (["beta", "--model", "all", "--masses", "1,0.5"], 0, "model = twofield"),
    (["beta", "--omega", "0.5", "--k", "1.0000001"], 0, "k = 1.0000001, D = 1, model = m1"),
    # -- plot-beta
    (["plot-beta", "--k", "k"], 2, "needs a number"),
    (["plot-beta", "--model", "pade"], 2, "--model pade: no beta to plot"),
    (["plot-beta", "--model", "all", "-o", "all.png"], 0, "wrote all.png"),
    # -- coeffs
    (["coeffs", "--order", "50"], 2, "give an integer in [1, 12] (the time grows about 1.9x"),
    (["coeffs", "--k", "3/2", "--order", "0"], 2, "order=0"),
    (["coeffs", "--k", "3/2", "--m1", "inf"], 2, "--m1='inf' is not allowed"),
    (["coeffs", "--k", "3/2", "--m1", "-1"], 2, "--m1='-1' is not allowed"),
    (["coeffs", "--k", "3/2", "--m2", "1e-999"], 2, "outside the range of a double"),
    (["coeffs", "--m2", "0." + "3" * 31], 2, "at most 30 significant digits"),
    (["coeffs", "--k", "1.001"], 2, "too large to print exactly"),
    (["coeffs", "--k", "3/2", "--m1", "1", "--masses", "1,2"], 2, "--m1 cannot be combined with"),
    (["coeffs", "--m2", "1", "--materials", "steel:ptfe"], 2, "--m2 cannot be combined with --mat"),
    (["coeffs", "--materials", ""], 2, "--materials='' is not allowed"),
    (["coeffs", "--k", "3/2", "--m1", "1e-300", "--m2", "1"], 2, "the larger over the smaller"),
    (["coeffs", "--m1", "1e300", "--m2", "1e-300"], 2, "must be <= 1e+12"),
    (["coeffs", "--k", "3/2", "--time-budget", "0"], 2, "--time-budget=0.0 is not allowed"),
    (["coeffs", "--k", "3/2", "--m1", "1", "--m2", "0.2787", "--D", "1"], 0, "beta = 0.41565"),
    (["coeffs", "--k", "3/2", "--m1", "1e-100", "--m2", "1e-100"], 0, "b2 = 0.5 b3 = "),
    (["coeffs", "--k", "3/2", "--m1", "1e-200", "--m2", "1e-200", "--D", "1"], 0, "b2 = 0.5 b3 = "),
    # -- compare
    (["compare", "--omega", "1e6", "--velocities", "1"], 2, "of memory; the limit is --max-mem"),
    (["compare", "--k", "1e6", "--omega", "0.5"], 2, "--k='1e6' is not allowed for the chain"),
    (["compare", "--k", "1.0000001"], 2, "--k='1.0000001' is not allowed for lwa compare"),
    (["compare", "--omega", "0.5", "--max-bead-steps", "1e3"], 2, "--max-bead-steps=1e+03"),
    (["compare", "--cell", "2:1:1"], 2, "--cell='2:1:1' is not allowed; give 2 bead counts"),
    (["compare", "--scheduler-timeout", "2"], 2, "--scheduler-timeout goes with --scheduler"),
    (["compare", "--damping", "elastic", "--omega", "1"], 2, "--damping='elastic' is elastic"),
    (
        ["compare", "--damping", "viscoelastic:tau=1e-3", "--model", "m1"],
        2,
        "--model does not go with --damping",
    ),
    (
        ["compare", "--damping", "viscoelastic:tau=1e-3", "--cell", "2:1"],
        2,
        "--cell does not go with --damping",
    ),
    (
        ["compare", "--damping", "viscoelastic:tau=1e-3", "--omega", "1", "--after", "130,50"],
        2,
        "--after='130,50': give increasing bead counts > 0",
    ),
    (
        ["compare", "--damping", "viscoelastic:tau=1e-3", "--omega", "1", "--beads", "150"],
        2,
        "--beads=150 is too short for --after=50,130: the chain must reach bead 160",
    ),
    (
        ["compare", "--damping", "viscoelastic:tau=1e-3", "--beads", "3000"],
        2,
        "--beads",
    ),
    pytest.param(
        ["compare", "--omega", "0.5", "--scheduler", "tcp://127.0.0.1:1", "--no-figures"],
        2,
        "after 3 s; is a scheduler running at that address?",
        marks=pytest.mark.skipif(
            importlib.util.find_spec("distributed") is None, reason="the distributed extra"
        ),
    ),
    # -- exact and check
    (["exact", "--k", "1e6"], 2, "--k='1e6' is not allowed for lwa exact; give 1.01 <= k <= 50"),
    (["exact", "--k", "1.0000001"], 2, "is not allowed for lwa exact"),
    (["exact", "--omega", "1e100"], 2, "--omega=1e+100 is not allowed for lwa exact"),
    (
        ["exact", "--k", "2.345", "--time-budget", "0.001"],
        2,
        "lwa exact did not finish within its time budget of 0.001 s; give fewer",
    ),
    (["exact", "--time-budget", "nan"], 2, "argument --time-budget: 'nan' is not allowed"),
    (["beta", "--omega", "1", "--time-budget", "-1"], 2, "--time-budget=-1.0 is not allowed"),
    (["check", "--workers", "0"], 2, "--workers=0 is not allowed"),
    (["check", "--jobs", "1"], 2, "unrecognized arguments: --jobs"),
    # -- attenuation
    (["attenuation", "--beads", "10,5", "--speed", "1"], 2, "--beads='10,5' is not allowed"),
    (
        ["attenuation", "--beads", "1,2", "--speed", "1", "--damping", "viscous:tau=1"],
        2,
        "contact law 'viscous' is not allowed",
    ),
    (
        ["attenuation", "--beads", "1,2", "--speed", "1", "--damping", "restitution:e=0.9"],
        2,
        "needs the impact velocity",
    ),
    (["attenuation", "--materials", "steel", "--beads", "1,2"], 2, "--force (N,"),
    (
        ["attenuation", "--materials", "steel", "--k", "2", "--force", "1", "--beads", "1,2"],
        2,
        "--k is not allowed with --materials",
    ),
    (["attenuation", "--beads", "1,2", "--speed", "1", "--force", "1"], 2, "exactly one of"),
    (
        ["attenuation", "--beads", "1,2", "--speed", "1", "--omega", "0.25", "--wave", "exact"],
        2,
        "no localized exact travelling wave",
    ),
    (
        ["attenuation", "--beads", "1,2", "--speed", "1", "--omega", "0.25", "--radiation", "x"],
        2,
        "--radiation",
    ),
    (
        ["attenuation", "--materials", "steel:ptfe:rubber", "--force", "1", "--beads", "1,2"],
        2,
        "give one material",
    ),
    # -- conventions: the version, limits and units in --help
    (["--version"], 0, f"lwa {_VERSION}"),
    (["--help"], 0, "is a file for simulate (.npz), exact (.csv) and plot-beta"),
    (["compare", "--help"], 0, "chain length, 140..100000 (default 250)"),
    (["compare", "--help"], 0, "contact-event sub-steps of the integrator, 1..1024"),
    (["compare", "--help"], 0, "then N2 of mass omega, each 1..20"),
    (["exact", "--help"], 0, "1:1 dimer; 1 <= N <= 6"),
    (["exact", "--help"], 0, "(default 3/2); 1.01 <= k <= 50"),
    (["simulate", "--help"], 0, "m/s in SI mode, D per time unit"),
    (["beta", "--help"], 0, "bead spacing, 1e-100 <= D <= 1e+100"),
    (["beta", "--help"], 0, "where coeffs also takes the symbol k"),
    (["beta", "--help"], 0, "latex (a tabular per model) or json"),
    (["coeffs", "--help"], 0, "lwa beta's default is 3/2"),
    (["check", "--help"], 0, "--workers"),
]


def _case_id(case) -> str:
    argv = case.values[0] if hasattr(case, "values") else case[0]  # a pytest.param
    return " ".join(argv).replace(" --no-progress", "")[:90]


@pytest.mark.parametrize(("argv", "code", "message"), CASES, ids=[_case_id(c) for c in CASES])
def test_cli_input_table(here, capsys, argv, code, message):
    before = sorted(os.listdir(here))
    rc, out, err = _run(capsys, argv)
    assert rc == code, err
    assert "Traceback" not in err
    if code == 0:
        assert message in " ".join(out.split())  # help texts wrap at the terminal width
        return
    lines = [ln for ln in err.splitlines() if "warning:" not in ln]
    assert len(lines) == 1 and lines[0].startswith(f"lwa {argv[0]}: error: "), err
    assert message in lines[0]
    assert out == ""
    assert sorted(os.listdir(here)) == before  # nothing written


def test_check_only_unknown_prefix(here, capsys):
    rc, _, err = _run(capsys, ["check", "--only", "nosuchprefix", "--no-figures"])
    assert rc == 2 and "no check id starts with it" in err
    assert not os.path.exists(here / "report")


def test_coeffs_no_arch_agrees_with_beta(capsys):
    """k = 2, m2/m1 = 3: lwa beta refuses (no arch); coeffs gives the PDE coefficients and
    the same sentence, with no numbers for beta, B and the other wave quantities."""
    rc, out, err = _run(capsys, ["beta", "--omega", "3", "--k", "2"])
    why = err.split(": ", 3)[-1].strip()
    assert rc == 2 and why.startswith("no arch solution for k=2, omega=3")
    rc, out, _ = _run(
        capsys, ["coeffs", "--k", "2", "--m1", "1", "--m2", "3", "--order", "3", "--format", "json"]
    )
    d = json.loads(out)
    assert rc == 0 and d["numeric_exists"] is False and d["numeric_why"] == why
    assert all(d["numeric"].get(q) is None for q in ("beta", "B", "p1", "p2", "mu", "sigma"))
    assert d["numeric"]["b2"] == pytest.approx(0.25, rel=1e-15)  # m1/(m1+m2)


def test_coeffs_cell_no_arch_agrees_with_beta(capsys):
    """The cell path of coeffs (--masses) gives the same verdict as lwa beta, and no beta."""
    rc, _, err = _run(capsys, ["beta", "--masses", "1,8", "--k", "3"])
    why = err.split(": ", 3)[-1].strip()
    rc, out, _ = _run(capsys, ["coeffs", "--masses", "1,8", "--k", "3", "--order", "2"])
    assert rc == 0 and f"no arch (beta and B_over_Vs do not exist): {why}" in out
    assert " beta = " not in out
    assert "tau = sqrt(6)*D**2*t/3" in out  # tau = sqrt(6) D^2 t / sqrt(m1 + m2), k = 3


def test_beta_large_omega_limit(capsys):
    """At omega = 1e12 the m1 closure's beta is its omega -> inf limit
    sqrt(6)(k-1)/(2 sqrt(4-2k)) = 0.612372 (k = 3/2), the exact form agrees."""
    rc, out, _ = _run(capsys, ["beta", "--omega", "1e12", "--format", "json"])
    d = json.loads(out)
    limit = math.sqrt(6) * 0.5 / (2 * math.sqrt(1.0))
    assert rc == 0 and d["beta"] == pytest.approx(limit, rel=1e-11)
    import sympy as sp

    assert float(sp.sympify(d["beta_exact"])) == pytest.approx(d["beta"], rel=1e-12)


def test_beta_shows_k_in_full(capsys):
    rc, out, _ = _run(capsys, ["beta", "--omega", "0.5", "--k", "1.0000001"])
    assert rc == 0 and out.startswith("k = 1.0000001,")
    # beta ~ (k-1) sqrt(6)(omega+1)/(2 sqrt(k^2 + k + ...)) -> 1.5e-7 at omega = 1/2
    assert float(out.splitlines()[2].split()[1]) == pytest.approx(1.5e-7, rel=1e-6)


@pytest.mark.parametrize("D", [1e-3, 1.0, 1e3])
def test_beta_scales_with_D(capsys, D):
    """beta ~ 1/D and the widths ~ D (k = 3/2, omega = 1/2: beta D = 3 sqrt(21)/28)."""
    rc, out, _ = _run(capsys, ["beta", "--omega", "0.5", "--D", repr(D), "--format", "json"])
    d = json.loads(out)
    assert rc == 0
    assert d["beta"] * D == pytest.approx(3 * math.sqrt(21) / 28, rel=1e-12)
    assert d["width"] == pytest.approx(math.pi / d["beta"], rel=1e-12)


def test_simulate_json_finite_with_units(here, capsys):
    rc, out, err = _run(capsys, SIM + ["--beads", "20", "--format", "json", "-o", "run.npz"])
    d = json.loads(out)  # allow_nan=False in the CLI: only finite numbers or null
    assert rc == 0 and os.listdir(here).count("run.npz") == 1
    assert d["units"] == "SI" and d["conventions"]["speed"] == "m/s"
    assert d["conventions"]["force"] == "N"
    assert len(d["chain"]["bead_names"]) == d["chain"]["n_beads"] == 20
    # a 1 m/s steel striker on steel beads: 600-700 m/s (module doc of lwa.measure.sensors)
    assert 600 < d["speed_m_per_s"] < 700 and d["not_measured"] == []


@pytest.mark.parametrize(("velocity", "warns"), [(1.37, False), (10.0, True)])
def test_simulate_hertz_warning(here, capsys, velocity, warns):
    """steel:PTFE 1:1: the paper's 1.37 m/s reaches 1.4 % of the PTFE radius (bound 1.9 %,
    no warning); 10 m/s reaches 6.8 % (bound 9.0 %): a warning and still a result."""
    argv = SIM + ["--materials", "steel:ptfe", "--cell", "1:1", "--velocity", repr(velocity)]
    rc, out, err = _run(capsys, argv)
    assert rc == 0 and ("warning: estimated largest overlap" in err) == warns
    if warns:
        ratio = float(err.split(" = ")[1].split(" x ")[0])
        assert ratio == pytest.approx(0.0902, rel=0.01)


def test_hertz_overlap_bounds_the_simulated_overlap():
    """The energy bound of lwa.cli.limits.hertz_overlap is above the largest overlap the
    chain reaches, and within a factor 1.5 of it (steel:PTFE 1:1, 20 beads, 1.37 m/s)."""
    import numpy as np

    from lwa.chain import hertz_chain, simulate
    from lwa.cli.limits import hertz_overlap

    ch = hertz_chain("steel:ptfe", cell="1:1", beads=20)
    bound, _, _ = hertz_overlap(ch, 1.37)
    reached = float(np.max(simulate(ch, 1.37).overlaps))
    assert reached < bound < 1.5 * reached


def test_speed_force_fit_line_passes_through_points():
    """The fit line of report/speed_vs_force.png is a power law through its points: for
    exact data V = 116 F^(1/6) the drawn line equals the data at every F (log-log fit)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from paper_checks.figures import draw_speed_force

    F = np.geomspace(1.3, 35.0, 11)
    V = 116.0 * F ** (1 / 6)
    fig, ax = plt.subplots()
    gamma, c, line = draw_speed_force(ax, F, V, "o", "test")
    x, y = line.get_data()
    assert gamma == pytest.approx(1 / 6, rel=1e-12) and c == pytest.approx(116.0, rel=1e-12)
    assert np.interp(np.log(F), np.log(x), np.log(y)) == pytest.approx(np.log(V), abs=1e-3)
    assert y.max() <= V.max() * (1 + 1e-9)  # no line bending away from the data
    labels = [h.get_label() for h in ax.get_legend_handles_labels()[0]]
    assert any(lab.startswith("fit V_s = 116") for lab in labels)
    plt.close(fig)


def _finite_or_null(obj) -> bool:
    if isinstance(obj, dict):
        return all(_finite_or_null(v) for v in obj.values())
    if isinstance(obj, list):
        return all(_finite_or_null(v) for v in obj)
    if isinstance(obj, float):
        return math.isfinite(obj)
    return True


_numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -1.0, 1e-320, 1e-300, 1e300, 1.0000001, 1e12, 1e13]),
)


@settings(
    max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(k=_numbers, lo=_numbers, hi=_numbers, D=_numbers)
def test_beta_fuzz_result_or_one_line(capsys, k, lo, hi, D):
    """Any k, omega range and D: exit 0 with only finite numbers or null in the JSON, or
    exit 2 with one line naming an option (never a traceback, never NaN printed)."""
    argv = ["beta", "--k", repr(k), "--omega", f"{lo!r}:{hi!r}:11", f"--D={D!r}"]
    rc, out, err = _run(capsys, argv + ["--format", "json"])
    if rc == 0:
        d = json.loads(out)
        assert _finite_or_null(d) and err == ""
        for r in d["rows"]:
            assert (r["beta"] is not None) == r["exists"]
            if r["exists"]:
                assert r["width"] == pytest.approx(math.pi / r["beta"], rel=1e-12)
    else:
        assert rc == 2 and out == ""
        assert err.count("\n") == 1 and err.startswith("lwa beta: error: ")
        assert any(o in err for o in ("--k=", "--omega=", "--D=", "no pulse for", "argument --"))


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    opt=st.sampled_from(
        [
            "--velocity",
            "--height",
            "--gravity",
            "--precompression",
            "--t-end",
            "--dt",
            "--beads",
            "--sample-interval",
            "--energy-tolerance",
            "--max-memory",
        ]
    ),
    value=st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e308", "abc", ""]),
)
def test_simulate_fuzz_refused_before_any_work(here, capsys, opt, value):
    """Meaningless values of the numeric options of simulate: one line naming the option
    or the limit it breaks, exit 2, nothing written, and no integration run (-o would be
    written by a run)."""
    if os.path.exists(here / "run.npz"):  # hypothesis reuses the folder between examples
        os.remove(here / "run.npz")
    argv = ["simulate", "--velocity", "1", "--no-progress", "-o", "run.npz", opt, value]
    rc, out, err = _run(capsys, argv)
    valid = (("--gravity", "0"), ("--precompression", "0"), ("--energy-tolerance", "1e308"))
    if (opt, value) in valid + (("--max-memory", "1e308"),):  # valid input: a result
        assert rc == 0 and os.path.exists(here / "run.npz") and "m/s" in out
        return
    assert rc == 2, (argv, err)
    assert err.count("\n") == 1 and err.startswith("lwa simulate: error: ")
    assert opt in err or "--max-" in err or "overlap" in err or "did not reach" in err
    assert not os.path.exists(here / "run.npz") or "did not reach" in err


def test_simulate_height_uses_the_chain_gravity(here, capsys):
    """--height h with --gravity g: impact velocity sqrt(2 g h) (0.98995 m/s for g = 4.9,
    h = 0.1 m), not the standard g."""
    argv = SIM + ["--height", "0.1", "--gravity", "4.9", "--beads", "20", "--format", "json"]
    argv.remove("--velocity"), argv.remove("1")
    rc, out, _ = _run(capsys, argv)
    d = json.loads(out)
    assert rc == 0 and d["velocity_m_per_s"] == pytest.approx(math.sqrt(2 * 4.9 * 0.1), rel=1e-14)
    assert d["chain"]["gravity_m_per_s2"] == 4.9


@pytest.mark.parametrize(
    "text", ["k", " k ", "3/2", "1.5", "2", "2.50", "10/4", "1.005", "7/4", "3", "1e1"]
)
def test_cli_exact_k_is_the_engine_k(text):
    """The CLI's exact k (lwa.validate's grammar) is the engine's normalise_k of the text."""
    from lwa.cli.parsers import parse_exact_k
    from lwa.symbolic.series import normalise_k

    assert str(parse_exact_k(text)) == str(normalise_k(text))


@pytest.mark.parametrize("text", ["1", "0.5", "sqrt(2)", "3/0", "-2", "x", "nan", "1e999"])
def test_cli_exact_k_refused(text):
    from lwa.cli.parsers import CLIError, parse_exact_k

    with pytest.raises(CLIError, match="--k="):
        parse_exact_k(text)


# -- no user text is evaluated ------------------------------------------------------------
#: Texts a user (or an attacker) may type where a number is expected.
HOSTILE = [
    "__import__('os').system('touch PWNED')",
    "open('PWNED', 'w').write('x')",
    "(lambda: open('PWNED', 'w'))()",
    "exec(\"open('PWNED', 'w')\")",
    "Rational(3, 2)",
    "sqrt(2)",
    "k + 1",
    "9**9**9",
    "10**10**10",
    "1e999",
    "-1e999",
    "1e-999",
    "nan",
    "inf",
    "-inf",
    "",
    " ",
    "\u0663",  # ARABIC-INDIC DIGIT THREE (float() reads it as 3)
    "\uff11.\uff15",  # fullwidth 1.5
    "1_5",
    "0x10",
    "3/0",
    "1/2/3",
    "3/2\x00",
    "1" * 5000,
]

#: Every option that reads user text as a number (X: the hostile text), and its name.
PARSED = [
    (["coeffs", "--k=X"], "--k"),
    (["coeffs", "--k=3/2", "--m1=X", "--m2=1"], "--m1"),
    (["coeffs", "--k=3/2", "--m1=1", "--m2=X"], "--m2"),
    (["coeffs", "--k=3/2", "--m1=1", "--m2=1", "--D=X"], "--D"),
    (["coeffs", "--k=3/2", "--masses=X"], "--masses"),
    (["coeffs", "--k=3/2", "--masses=1,X"], "--masses"),
    (["coeffs", "--k=3/2", "--masses=1,1", "--stiffness=X"], "--stiffness"),
    (["coeffs", "--materials=steel:ptfe", "--cell=X"], "--cell"),
    (["coeffs", "--k=3/2", "--order=X"], "--order"),
    (["beta", "--k=X", "--omega=0.5"], "--k"),
    (["beta", "--omega=X"], "--omega"),
    (["beta", "--omega=0.5,X"], "--omega"),
    (["beta", "--omega=0:X:3"], "--omega"),
    (["beta", "--omega=0.5", "--D=X"], "--D"),
    (["beta", "--masses=X"], "--masses"),
    (["beta", "--masses=1,0.5", "--stiffness=X"], "--stiffness"),
    (["beta", "--materials=steel:ptfe", "--cell=X"], "--cell"),
    (["plot-beta", "--k=X"], "--k"),
    (["simulate", "--velocity=X"], "--velocity"),
    (SIM + ["--k=X", "--masses=1,0.5"], "--k"),
    (SIM + ["--masses=X"], "--masses"),
    (SIM + ["--materials=steel:ptfe", "--cell=X"], "--cell"),
    (SIM + ["--beads=X"], "--beads"),
    (SIM + ["--sensors=X"], "--sensors"),
    (SIM + ["--gravity=X"], "--gravity"),
    (["compare", "--k=X"], "--k"),
    (["compare", "--omega=X"], "--omega"),
    (["compare", "--velocities=X"], "--velocities"),
    (["compare", "--cell=X"], "--cell"),
    (["compare", "--beads=X"], "--beads"),
    (["compare", "--damping=X"], "--damping"),
    (["compare", "--damping=viscoelastic:tau=1e-3", "--after=X"], "--after"),
    (["exact", "--k=X"], "--k"),
    (["exact", "--omega=X"], "--omega"),
]


class _Evaluated(BaseException):
    """A user text reached an evaluator (a BaseException: no ``except Exception`` hides it)."""


@pytest.fixture
def evaluators(monkeypatch):
    """Make sympify, parse_expr, eval and exec raise when handed the current user text.

    The text is "handed" when an argument equals it, or contains it (texts of 4 or more
    characters); every such call is recorded in the returned list.
    """
    import builtins
    import sys

    import sympy
    import sympy.parsing.sympy_parser

    sympify_module = sys.modules["sympy.core.sympify"]  # sympy.core.sympify is the function

    state = {"text": None, "hits": []}

    def guard(name, real):
        def wrapper(*args, **kwargs):
            text = state["text"]
            for a in (*args, *kwargs.values()):
                if isinstance(a, str) and text is not None:
                    if a == text or (len(text.strip()) >= 4 and text in a):
                        state["hits"].append((name, a[:80]))
                        raise _Evaluated(name)
            return real(*args, **kwargs)

        return wrapper

    for owner, name in (
        (sympy, "sympify"),
        (sympify_module, "sympify"),
        (sympy, "parse_expr"),
        (sympy.parsing.sympy_parser, "parse_expr"),
        (builtins, "eval"),
        (builtins, "exec"),
    ):
        monkeypatch.setattr(owner, name, guard(f"{owner.__name__}.{name}", getattr(owner, name)))
    return state


@pytest.mark.parametrize("text", HOSTILE, ids=[repr(t)[:40] for t in HOSTILE])
@pytest.mark.parametrize(("template", "option"), PARSED, ids=[" ".join(a) for a, _ in PARSED])
def test_hostile_text_is_refused_not_evaluated(here, capsys, evaluators, template, option, text):
    """Exit 2, one line on stderr naming the option, no file created, and the text never
    handed to sympify / parse_expr / eval / exec."""
    argv = [a.replace("X", text) if a.endswith("X") or "X:" in a else a for a in template]
    before = sorted(os.listdir(here))
    evaluators["text"] = text
    try:
        rc, out, err = _run(capsys, argv)
    finally:
        evaluators["text"] = None
    assert evaluators["hits"] == []
    assert rc == 2, (argv, out[:200], err)
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"lwa {argv[0]}: error: "), err
    assert option in lines[0] and "Traceback" not in err and out == ""
    assert not os.path.exists(here / "PWNED")
    assert sorted(os.listdir(here)) == before


#: Functions that evaluate text (or read it through an evaluator).
_EVALUATORS = {"sympify", "S", "parse_expr", "eval", "exec", "compile", "nsimplify", "__import__"}
#: Constructors that fall back to sympify for a text they cannot read themselves.
_READERS = {"Rational", "Float", "Integer", "Number"}


def _evaluator_calls(path) -> list[str]:
    """Calls in ``path`` that could evaluate user text (see the test below)."""
    import ast

    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
        first = node.args[0] if node.args else None
        if name == "compile" and isinstance(f, ast.Attribute):
            continue  # re.compile of a pattern, not the builtin
        if name in _EVALUATORS:
            # allowed: the generated closed forms, library text (EXPRESSIONS[...][...])
            root = first
            while isinstance(root, ast.Subscript):
                root = root.value
            if not (isinstance(root, ast.Name) and root.id == "EXPRESSIONS"):
                found.append(f"{path.name}:{node.lineno} {name}(...)")
        elif name in _READERS and len(node.args) == 1 and not node.keywords:
            if not isinstance(first, (ast.Starred, ast.Constant)):
                found.append(f"{path.name}:{node.lineno} {name}(<one argument>)")
    return found


def test_cli_and_validate_call_no_evaluator():
    """lwa/cli and lwa/validate call no sympify / parse_expr / eval / exec / compile /
    nsimplify (the one exception: the generated closed forms, library text), and no SymPy
    number constructor with a lone argument that could be text (those fall back to
    sympify)."""
    from pathlib import Path

    import lwa

    root = Path(lwa.__file__).parent
    files = [root / "validate.py", *sorted((root / "cli").glob("*.py"))]
    assert len(files) > 5
    assert [c for p in files for c in _evaluator_calls(p)] == []


def test_evaluator_scan_finds_a_sympify(tmp_path):
    """The scan above is not blind: it reports the calls it forbids."""
    src = tmp_path / "bad.py"
    src.write_text("import sympy as sp\nsp.sympify(text)\nsp.Rational(t)\neval(x)\n")
    assert len(_evaluator_calls(src)) == 3


# -- budgets ------------------------------------------------------------------------------
@settings(
    max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    m2=st.integers(1, 9999).map(lambda n: f"0.{n:04d}"),
    k=st.sampled_from(["3/2", "2", "5/2", "7/4"]),
)
def test_coeffs_four_digit_ratios_within_budget(capsys, m2, k):
    """Any four-digit mass ratio: coeffs finishes within its time budget (20 s here; it
    exits 2 with the budget message otherwise) with finite numbers or null."""
    argv = ["coeffs", "--k", k, "--m1", "1", "--m2", m2, "--D", "1", "--format", "json"]
    rc, out, err = _run(capsys, argv + ["--time-budget", "20"])
    assert rc == 0, err
    d = json.loads(out)
    assert _finite_or_null(d)
    assert d["numeric"]["b2"] == pytest.approx(1 / (1 + float(m2)), rel=1e-15)


# the alarm may land in a gc callback of hypothesis, which ignores (and reports) it; the
# budget then fires again 50 ms later (lwa.cli.limits.time_budget)
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_coeffs_time_budget_stops_the_derivation(capsys, monkeypatch):
    """A derivation past its budget ends with one line naming what to change."""
    monkeypatch.setenv("LWA_NO_CACHE", "1")
    argv = ["coeffs", "--k", "13/7", "--order", "7", "--time-budget", "0.05"]
    rc, out, err = _run(capsys, argv)
    assert rc == 2 and out == "", err
    assert err.count("\n") == 1, err
    assert "the derivation of order 7 did not finish within its time budget of 0.05 s" in err
    assert "give a lower --order" in err and "raise --time-budget" in err


def test_time_budgets_nest():
    """An inner budget (the exact forms of lwa beta) neither disarms nor extends the outer
    one: the inner fires at its own time, the outer at its own."""
    import time

    from lwa.cli.limits import time_budget
    from lwa.cli.parsers import CLIError

    t0 = time.monotonic()
    with pytest.raises(CLIError, match="outer did not finish within its time budget"):
        with time_budget(0.4, "outer", "h"):
            with pytest.raises(CLIError, match="inner did not finish"):
                with time_budget(0.05, "inner", "h"):
                    while True:
                        pass
            t_inner = time.monotonic() - t0
            while True:
                pass
    t_outer = time.monotonic() - t0
    assert 0.05 <= t_inner < 0.3 and 0.4 <= t_outer < 1.0


def test_beta_model_all_is_every_model(capsys):
    """beta --model all: one block per registered model, each the rows of --model NAME
    alone; the split models (twofield, pade) give their FWHMs where their profile has
    exponential tails (width null, with the note), as compare shows them."""
    from lwa.models import model_names

    argv = ["beta", "--omega", "0.5,1", "--format", "json"]
    rc, out, _ = _run(capsys, argv + ["--model", "all"])
    blocks = json.loads(out)["models"]
    assert rc == 0 and [b["model"] for b in blocks] == list(model_names())
    for b in blocks:
        rc, one, _ = _run(capsys, argv + ["--model", b["model"]])
        if rc == 0:
            assert json.loads(one)["rows"] == b["rows"], b["model"]
        else:  # that model alone has no pulse at either omega: exit 2, as before
            assert not any(r["exists"] for r in b["rows"])
    twofield = next(b for b in blocks if b["model"] == "twofield")["rows"][0]
    assert twofield["exists"] and twofield["fwhm_strain"] > 0 and twofield["width"] is None
    assert twofield["width_note"].startswith("infinite support")


def test_default_record_resolves_the_pulse_on_a_long_chain(capsys):
    """Where the record of every particle would sample coarser than T/2, the sensors are
    recorded every step instead (the 1e6-bead case of the same chain measures the same
    697.41 m/s; this 20000-bead run is its cheap stand-in)."""
    argv = "simulate --materials steel --cell 1 --beads 20000 --striker steel --velocity 1.37"
    argv += " --no-gravity --no-wall --t-end 0.002 --sensors 20,100 --format json --no-progress"
    rc, out, err = _run(capsys, argv.split())
    assert rc == 0, err
    d = json.loads(out)
    assert d["record_beads"] == [20, 100]
    assert "recorded the sensors only" in d["conventions"]["record_beads"]
    assert d["speed_m_per_s"] == pytest.approx(697.409, rel=1e-5)
    # a shorter chain keeps the record of every particle
    rc, out, err = _run(capsys, argv.replace("20000", "200").split())
    assert rc == 0, err
    assert "record_beads" not in json.loads(out)["conventions"]
