"""Long tests (``pytest -m slow``): the long-chain paper checks and a full compare sweep.

Not run in CI (``-m "not slow"``); each names what it reproduces.
"""

import json

import pytest

pytestmark = pytest.mark.slow


def test_long_chain_paper_checks_match_the_baseline():
    """The long rows of lwa check (Fig. longchains, N1 up to 22, and the experimental rows
    with the fitted dissipative model) against paper_checks/expected_long.json (verdicts
    exactly, numbers to 1e-6)."""
    from paper_checks.context import Context
    from paper_checks.expected import BASELINE_LONG, differences, snapshot
    from paper_checks.runner import load_sections, run_checks

    reg = load_sections()
    ids = [i for i, (claim, *_) in reg.items() if claim.long]
    baseline = json.loads(BASELINE_LONG.read_text())
    assert set(ids) == set(baseline)  # 13 rows: 4 long chains, 9 experimental
    rows = run_checks(Context(quick=False), only=ids, progress=False)
    got = snapshot([r.to_dict() for r in rows])
    assert set(got) == set(ids)
    diff = differences(baseline, got)
    assert not diff, "long paper-check rows changed:\n" + "\n".join(diff)


def test_readme_compare_numbers_k32():
    """README "How good is the theory?", k = 3/2, the m1 closure with the heavy bead as m1,
    on docs/figures/make_figures.py's grid (omega = 0.05, 0.10, ..., 1 and 0.27; 250 beads,
    kick velocities 0.5, 1, 2): -10.2 % (strain FWHM) and -2.6 % (B/V_s^4) at omega = 0.27,
    worst -26.9 % (FWHM, omega = 0.4) and +5.1 % (B/V_s^4, omega = 1) over settled
    omega <= 1 (settled: at most 5 % of the amplitude lost per 100 beads, so omega = 0.7,
    which loses 48 %, is not). The README rounds to 0.1 %."""
    import numpy as np

    from lwa.compare import sweep

    omegas = sorted(set(np.round(np.linspace(0.05, 1, 20), 6)) | {0.27})
    sw = sweep(omegas, 1.5, models="m1", progress=False)
    c = next(c for c in sw.comparisons if c.omega == 0.27)
    assert round(100 * c.error("fwhm_strain", "heavy", "m1"), 1) == -10.2
    assert round(100 * c.error("amplitude_constant", "heavy", "m1"), 1) == -2.6
    o, e = sw.worst("fwhm_strain", "heavy", "m1")
    assert o == pytest.approx(0.4) and round(100 * e, 1) == -26.9
    o, e = sw.worst("amplitude_constant", "heavy", "m1")
    assert o == pytest.approx(1.0) and round(100 * e, 1) == 5.1
