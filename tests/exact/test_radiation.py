"""The radiation rate of the dimer pulse: the tangent-chain theory of lwa.exact.radiation.

Target (stated before the comparison, docs/pulse_models.md "Radiation rate"): within 20 %
of the chain's ``decay_per_100``, or within 1 %/100 beads absolute where the chain loses
less than 1 %/100; 0 at the anti-resonances.
"""

import json
import math
import subprocess
import sys
from dataclasses import asdict

import pytest

from lwa.cell import Cell
from lwa.exact import radiation
from lwa.exact.radiation import antiresonance_tails, radiation_rate
from lwa.measure.pulse import measure_pulse
from lwa.models import get_model
from tests.support import REPO

K = 1.5


def test_table_is_current_and_covers_the_ks():
    data = json.loads(radiation.TABLE_FILE.read_text())
    assert data["versions"] == radiation._versions()
    for k in radiation.TABLE_KS:
        tails = antiresonance_tails(k)
        assert [t.n for t in tails] == [1, 2, 3]
        assert tails[0].epsilon > tails[1].epsilon > tails[2].epsilon
        for t in tails:
            assert t.residual < 1e-7  # the exact wave of an anti-resonance
            # the tail is the same in every cell: C ~ v^2 is then known to 2 x spread, and
            # 1 % is ample against the 20 % target (measured: <= 1.0e-3, k = 5/2 eps_1)
            assert 2 * t.spread < 1e-2


def test_tail_carries_no_momentum():
    # the forcing -u0'' of the light beads has no net impulse, so behind the pulse
    # v_H + eps_n v_L = 0 (not imposed by the computation; measured <= 2.5e-3 |v_H|, at
    # k = 5/2 eps_1, where the tail is the least converged, spread 1e-3)
    for k in radiation.TABLE_KS:
        for t in antiresonance_tails(k):
            assert abs(t.v_heavy + t.epsilon * t.v_light) < 5e-3 * abs(t.v_heavy)


@pytest.mark.parametrize("w", [0.154754, 0.342846, 1 / 0.342846, 1.0])
def test_prediction_vanishes_at_the_antiresonances(w):
    # the registered entry is exactly 0 where the exact wave exists; the formula itself
    # at these labels of the anti-resonances (|d| <= 5e-6 from the Fourier minima) is
    # C d^2 <= 20 * 2.5e-11 = 5e-10, far below the chain's floor (~1e-6)
    p = get_model("branch").predict(Cell((1.0, w), K))
    assert p.extra["regime"] == "exact" and p.extra["decay_per_100"] == 0.0
    if w != 1.0:
        assert 0.0 <= radiation_rate(K, w).decay_per_100 < 5e-10


@pytest.mark.parametrize("w", [0.3478, 0.4])
def test_matches_the_chain_within_the_target(w):
    # measured (docs/pulse_models.md): chain 0.0259 % / 3.83 %, predicted 0.0250 % / 3.22 %
    chain = measure_pulse(w, k=K, velocity=1.0).decay_per_100
    p = get_model("branch").predict(Cell((1.0, w), K)).extra["decay_per_100"]
    assert chain > radiation_rate(K, 0.342846).decay_per_100 + 1e-4  # radiates measurably
    assert p == pytest.approx(chain, rel=0.2)


def test_the_two_labellings_agree():
    m = get_model("branch")
    a = m.predict(Cell((1.0, 0.25), K)).extra
    b = m.predict(Cell((1.0, 4.0), K)).extra
    assert a["decay_per_100"] == b["decay_per_100"] > 0
    assert a["radiation_anchor"] == b["radiation_anchor"] == antiresonance_tails(K)[0].epsilon


@pytest.mark.parametrize(
    "w, why", [(0.7, "extended"), (0.9, "extended"), (0.05, "below the smallest")]
)
def test_null_where_the_model_cannot_say(w, why):
    p = get_model("branch").predict(Cell((1.0, w), K))
    assert p.extra["decay_per_100"] is None and p.extra["radiation_anchor"] is None
    if why == "extended":
        assert p.extra["regime"] == "extended"
    else:
        r = radiation_rate(K, w)
        assert math.isnan(r.decay_per_100) and why in r.reason
    assert get_model("exact").predict(Cell((1.0, w), K)).extra["decay_per_100"] is None


def test_anchor_is_the_smaller_of_the_bracketing_expansions():
    t1, t2, t3 = antiresonance_tails(K)
    for w in (0.2, 0.25, 0.1, 0.45):
        r = radiation_rate(K, w)
        below = max((t for t in (t1, t2, t3) if t.epsilon <= w), key=lambda t: t.epsilon)
        above = [t for t in (t1, t2, t3) if t.epsilon > w]
        cands = [below] + above[-1:]
        assert r.decay_per_100 == min(t.decay_per_100(w) for t in cands)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="omega=-1"):
        radiation_rate(K, -1)
    with pytest.raises(ValueError, match="heavy='both'"):
        radiation.tail_response(K, 0.3428, heavy="both")


def test_exact_cli_reports_the_radiating_pulse():
    out = subprocess.run(
        [sys.executable, "-m", "lwa.cli", "exact", "--k", "3/2", "--omega", "0.3", "--format",
         "json"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    d = json.loads(out.stdout)
    rad = d["radiating"]
    t1 = antiresonance_tails(K)[0]
    assert d["exists"] is False and rad["anchor"] == t1.epsilon and rad["n"] == 1
    assert rad["core_fwhm_strain"] == pytest.approx(3.24051, abs=1e-5)
    assert rad["core_amplitude_constant"] == pytest.approx(3.26656, abs=1e-5)
    assert rad["tail_amplitude_radiated"] == pytest.approx(t1.tail_amplitude(0.3))
    assert 0 < rad["tail_amplitude_radiated"] < 1
    assert rad["decay_per_100"] == pytest.approx(radiation_rate(K, 0.3).decay_per_100)
    for key in ("radiating", "tail_amplitude_radiated", "decay_per_100", "core_fwhm_strain"):
        assert key in d["conventions"]


@pytest.mark.slow
def test_table_entry_recomputes():
    t = antiresonance_tails(K)[0]
    fresh = radiation._tail_response(K, t.epsilon, 1)
    for key, v in asdict(t).items():
        assert getattr(fresh, key) == pytest.approx(v, rel=1e-6, abs=1e-9), key


def test_wave_energy_is_the_monomers():
    # the energy from the strain profile (the E of C_n) against the monomer solver's own
    # (measured 2.823481 against 2.823487)
    import numpy as np

    from lwa.exact import monomer_wave

    w = monomer_wave(K)
    E = radiation.wave_energy(K, 1.0, w.xi, np.asarray(w.strain))
    assert E == pytest.approx(w.energy, rel=1e-5)


@pytest.mark.slow
def test_docs_radiation_block_is_the_scripts(tmp_path):
    """docs/pulse_models.md's radiation table is what docs/figures/radiation.py writes."""
    import importlib.util
    import re
    import shutil

    docs = REPO / "docs"
    spec = importlib.util.spec_from_file_location("radiation_doc", docs / "figures/radiation.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    shutil.copy(docs / "pulse_models.md", tmp_path / "pulse_models.md")
    (tmp_path / "figures").mkdir()
    script.main(["-o", str(tmp_path)])
    block = re.compile(r"<!-- radiation:begin -->.*<!-- radiation:end -->", re.S)
    new = block.search((tmp_path / "pulse_models.md").read_text()).group(0)
    assert new == block.search((docs / "pulse_models.md").read_text()).group(0)
