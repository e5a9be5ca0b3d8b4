"""The radiation rate of the dimer pulse: the tangent-chain theory of lwa.exact.radiation.

Target (stated before the comparison, docs/pulse_models.md "Radiation rate"): within 30 %
of the chain's ``decay_per_100`` where the chain loses 0.5-30 % per 100 beads, and
<= 0.2 %/100 at the anti-resonances, at k = 3/2, 2, 5/2. The ``branch`` model's entry is
the first-order tangent chain (a theory); the chain seeded with the exact wave
(:func:`lwa.exact.radiation.seeded_radiation`, the chain itself) is computed beside it.
"""

import json
import math
import subprocess
import sys
from dataclasses import asdict

import numpy as np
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
        assert [t.n for t in tails] == list(range(1, radiation.COUNT + 1))
        assert all(a.epsilon > b.epsilon for a, b in zip(tails, tails[1:]))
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


@pytest.mark.parametrize("k, w", [(K, 0.4), (2.0, 0.4)])
def test_matches_the_chain_within_the_target(k, w):
    # measured (docs/pulse_models.md): chain 3.83 % / 1.86 %; the seeded chain 3.93 % /
    # 1.89 % (+2.5 %, +1.8 %), held to 10 %, a third of the 30 % target; the first-order
    # tangent chain, the branch model's entry, 3.28 % / 0.258 % (-14 %, -86 %): within
    # the target at k = 3/2 (held to 20 %), outside it at k = 2 (held to be low)
    chain = measure_pulse(w, k=k, velocity=1.0).decay_per_100
    seeded = radiation_rate(k, w, method="seeded").decay_per_100
    p = get_model("branch").predict(Cell((1.0, w), k)).extra["decay_per_100"]
    assert 0.005 < chain < 0.30  # in the target's band
    assert seeded == pytest.approx(chain, rel=0.1)
    assert p == radiation_rate(k, w).decay_per_100
    if k == K:
        assert p == pytest.approx(chain, rel=0.2)
    else:
        assert p < 0.3 * chain


def test_seeded_chain_reduces_to_the_tangent_chain_at_small_d():
    # at small d = eps - eps_n the seeded chain's decay is the first order's C_1 d^2:
    # log-log slope 2 on 0.0005 <= |d| <= 0.002, and decay / d^2 within 10 % of C_1 at
    # |d| = 0.0005 (k = 5/2, eps_1, where C_1 = 0.262 is small; measured: slopes 1.97 and
    # 2.08, decay / d^2 = 0.2465 and 0.2689). The correction is not a clean d^3: its
    # part odd in d is ~|d|^0.7-0.95 in decay / d^2 (docs/pulse_models.md).
    k = 2.5
    t = antiresonance_tails(k)[0]
    ds = np.array([0.0005, 0.002])
    for sign in (1, -1):
        runs = [radiation.seeded_radiation(k, t.epsilon + sign * d, t.epsilon) for d in ds]
        seeded = np.array([r.decay_per_100 for r in runs])
        slope = np.diff(np.log(seeded))[0] / np.diff(np.log(ds))[0]
        assert slope == pytest.approx(2.0, abs=0.1)
        assert seeded[0] / ds[0] ** 2 == pytest.approx(t.coefficient, rel=0.1)


def test_seeded_chain_is_second_order_in_its_step():
    # k = 2, omega = 0.3 seeded from eps_1 with steps 0.01 / 0.005 / 0.0025 (~1.5 s):
    # docs/pulse_models.md quotes 0.30373 / 0.30275 / 0.30251 %; velocity Verlet's error
    # ~h^2 makes the ratio of successive differences 4 (a first-order scheme gives 2;
    # measured 3.9994), and the step the public function uses is SEEDED_DT = 0.005
    from lwa.exact.dimer import dimer_wave

    k = 2.0
    t = antiresonance_tails(k)[0]
    w = dimer_wave(k, t.epsilon)
    x, s = np.asarray(w.xi, float), np.asarray(w.strain, float)
    decay = []
    for dt in (0.01, 0.005, 0.0025):
        e, E, _ = radiation._seeded_chain(k, t.epsilon, 0.3, x, s, dt=dt)
        decay.append(-math.expm1(-50.0 * e / ((k + 1) * E)))
    assert 100 * np.array(decay) == pytest.approx([0.30373, 0.30275, 0.30251], abs=1e-5)
    assert (decay[0] - decay[1]) / (decay[1] - decay[2]) == pytest.approx(4.0, abs=0.2)
    assert radiation.SEEDED_DT == 0.005
    r = radiation.seeded_radiation(k, 0.3, t.epsilon, t.n)
    assert r.decay_per_100 == pytest.approx(decay[1], rel=1e-9)


def test_seeded_chain_final_cells_add_up_and_the_k32_tail_exceeds_the_first_order():
    # the final state's per-cell energies add up to the tail window's energy (beads
    # 40..79 and contacts 40..78: the window's definition), and at k = 3/2 the tail
    # left at d = 1e-5 above eps_1 (every cell between the rattling light beads'
    # collisions) exceeds the tangent chain's e_2 d^2: measured 1.065 x (the median cell;
    # docs/pulse_models.md, "The excess over the first order"), ~0.5 s
    from lwa.exact.dimer import dimer_wave

    k, d = 1.5, 1e-5
    t = antiresonance_tails(k)[0]
    w = dimer_wave(k, t.epsilon)
    x, s = np.asarray(w.xi, float), np.asarray(w.strain, float)
    e, E, halves, st = radiation._seeded_chain(k, t.epsilon, t.epsilon + d, x, s, cells=True)
    lo, hi = radiation.TAIL_BEADS
    window = st["kinetic"][lo:hi].sum() + st["contact"][lo : hi - 1].sum()
    assert window / ((hi - lo) / 2) == pytest.approx(e, rel=1e-12)
    cells = st["cell_energy"]
    assert cells[lo // 2 : hi // 2].sum() == pytest.approx(
        window + st["contact"][hi - 1], rel=1e-12
    )
    plateau = np.median(cells[10:45]) / d**2
    assert plateau / t.tail_energy == pytest.approx(1.065, abs=0.005)
    assert np.ptp(st["V"][21:90:2]) / d > 2.0  # the light beads' velocities change sign


def test_the_two_labellings_agree():
    m = get_model("branch")
    a = m.predict(Cell((1.0, 0.25), K)).extra
    b = m.predict(Cell((1.0, 4.0), K)).extra
    assert a["decay_per_100"] == b["decay_per_100"] > 0
    assert a["radiation_anchor"] == b["radiation_anchor"] == antiresonance_tails(K)[0].epsilon


def test_null_below_the_smallest_antiresonance():
    w = 0.05
    p = get_model("branch").predict(Cell((1.0, w), K))
    assert p.extra["decay_per_100"] is None and p.extra["radiation_anchor"] is None
    r = radiation_rate(K, w, method="seeded")
    assert math.isnan(r.decay_per_100) and "below the smallest" in r.reason
    assert get_model("exact").predict(Cell((1.0, w), K)).extra["decay_per_100"] is None


@pytest.mark.parametrize("w, seed, measured", [(0.6, 0.3428457739, 0.360), (0.9, 1.0, 0.0279)])
def test_seed_is_the_nearest_exact_wave(w, seed, measured):
    # where the light bead is not slaved the seeded chain still computes a rate: from
    # eps_1 at 0.6 (0.257 away, the monomer 0.4), from the monomer at 0.9 (measured:
    # 36.0 % against the chain's 27.4 %, 2.79 % against 2.83 %); the branch model, whose
    # entry is the tangent chain's, has none there
    p = get_model("branch").predict(Cell((1.0, w), K)).extra
    assert p["regime"] == "extended" and p["decay_per_100"] is None
    r = radiation_rate(K, w, method="seeded")
    assert r.seed == pytest.approx(seed, abs=1e-9)
    # the quoted values to their three digits (0.35990 and 0.027928 computed)
    assert r.decay_per_100 == pytest.approx(measured, rel=0.02)


def test_anchor_is_the_smaller_of_the_bracketing_expansions():
    tails = antiresonance_tails(K)
    for w in (0.2, 0.25, 0.1, 0.45):
        r = radiation_rate(K, w)
        below = max((t for t in tails if t.epsilon <= w), key=lambda t: t.epsilon)
        above = [t for t in tails if t.epsilon > w]
        cands = [below] + above[-1:]
        assert r.decay_per_100 == min(t.decay_per_100(w) for t in cands)


def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="eps=-1"):
        radiation_rate(K, -1)
    with pytest.raises(ValueError, match="method='exact'"):
        radiation_rate(K, 0.3, method="exact")
    with pytest.raises(ValueError, match="seed=0"):
        radiation.seeded_radiation(K, 0.3, 0)
    with pytest.raises(ValueError, match="eps=2"):
        radiation.seeded_radiation(K, 2, 0.34)
    with pytest.raises(ValueError, match="tau=1.5"):
        radiation.second_order_tail(K, 0.3428, tau=1.5)
    for eps in (1.0, 2.5):  # light/heavy < 1 (1 is the monomer, no dimer wave)
        with pytest.raises(ValueError, match=f"epsilon={eps!r} is not allowed"):
            radiation.second_order_tail(K, eps)
    # not an anti-resonance: the wave's residual (6.2e-3 at 0.3) is refused before the
    # integration (the dimer solve, cached, is the cost)
    with pytest.raises(ValueError, match=r"epsilon=0.3 is not an anti-resonance.*residual"):
        radiation.second_order_tail(K, 0.3)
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
    # the first-order core (model core) beside it: nearest anchor eps_1, d = 0.3 - eps_1
    from lwa.exact.pulse_core import first_order_pulse

    fo, f = d["first_order"], first_order_pulse(K, 0.3)
    assert fo["anchor"] == t1.epsilon and fo["d"] == pytest.approx(0.3 - t1.epsilon)
    assert fo["fwhm_strain"] == f.fwhm_strain and fo["amplitude_constant"] == f.amplitude_constant
    assert "first_order" in d["conventions"]


@pytest.mark.slow
def test_second_order_reduces_to_the_first_at_small_d():
    # the second-order tangent chain: its first-order part is the table's response, and
    # at small d its decay has log-log slope 2 and differs from the first order's by d^3
    t = antiresonance_tails(2.5)[0]
    s = radiation.second_order_tail(2.5, t.epsilon, t.n)
    # the same equations integrated together with w_2 (other adaptive steps): measured
    # 1.3e-5 relative, below the tail's spread over the cells (1e-3 here)
    assert s.v1_heavy == pytest.approx(t.v_heavy, rel=1e-4)
    assert s.v1_light == pytest.approx(t.v_light, rel=1e-4)
    ds = np.array([1e-4, 2e-4])
    two = np.array([s.decay_per_100(t.epsilon + d) for d in ds])
    one = np.array([t.decay_per_100(t.epsilon + d) for d in ds])
    assert np.diff(np.log(two))[0] / np.log(2) == pytest.approx(2.0, abs=0.01)
    assert np.diff(np.log(np.abs(two - one)))[0] / np.log(2) == pytest.approx(3.0, abs=0.05)


@pytest.mark.slow
def test_table_entry_recomputes():
    t = antiresonance_tails(K)[0]
    fresh = radiation._tail_response(K, t.epsilon, 1)
    for key, v in asdict(t).items():
        if key == "spread":  # a diagnostic, tested below, not a result
            continue
        assert getattr(fresh, key) == pytest.approx(v, rel=1e-6, abs=1e-9), key
    # the spread is the largest relative deviation of the tail beads' velocities from
    # their means (~8e-5 here): the test that the tail is the same in every cell. It is
    # a max over beads of a difference of velocities integrated to rtol 1e-8, so it is
    # not reproducible to the table's 1e-6 (a fresh exact wave, 2e-9 from the stored
    # one, moved it from 8.42e-5 to 8.68e-5); both must show a uniform tail
    assert t.spread < 1e-3 and fresh.spread < 1e-3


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


def test_docs_excess_slope_table_is_the_scripts():
    """docs/pulse_models.md's slope table of the excess over C_n d^2 is what
    docs/figures/radiation_excess.py computes from its cached values of S (no run)."""
    import importlib.util

    docs = REPO / "docs"
    path = docs / "figures/radiation_excess.py"
    spec = importlib.util.spec_from_file_location("radiation_excess_doc", path)
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    assert script.CACHE.exists()
    lines = script.slope_table(script.slope_rows(script.load()))
    text = (docs / "pulse_models.md").read_text()
    assert len(lines) == 17
    missing = [ln for ln in lines if ln not in text.splitlines()]
    assert missing == []
