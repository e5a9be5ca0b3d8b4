"""The measured front of a piston-driven shock (lwa.measure.shock): the count, the
bisection, the tail's exponents, inputs."""

from __future__ import annotations

import pytest

from lwa.chain import Piston, nondimensional_chain, simulate
from lwa.compare.shock import piston_front
from lwa.exact.shock import critical_g, front_exponents
from lwa.measure.shock import (
    bisect_transition,
    count_oscillations,
    measure_front,
    measure_series,
    tail_exponents,
)
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels

V = 0.1


def _chain(k=1.5, beads=30, masses=(1.0,)):
    return nondimensional_chain(masses, beads=beads, k=k, striker_mass=1.0)


def test_count_and_bisection():
    assert count_oscillations([-0.5, -0.1, 0.02, -0.0005, 0.003, -0.002], 1e-3) == 2
    assert count_oscillations([-0.5, -0.1, -0.01, -0.0001], 1e-3) == 0
    lo, hi = bisect_transition(lambda p: p < 0.3, 0.0, 1.0, 1e-3)
    assert lo < 0.3 <= hi and hi - lo <= 1e-3
    with pytest.raises(ValueError, match="lo=0.5"):
        bisect_transition(lambda p: p < 0.3, 0.5, 1.0, 1e-3)


def test_tail_holds_the_lattice_complex_root_where_the_count_is_zero():
    """k = 3/2, dashpot, g = 0.9 g_c (above the measured transition, 0.85 g_c): no
    half-oscillation beyond 1e-3, but the matrix pencil of the tail finds the lattice's
    complex root 1.804 + 2.610i (fitted 1.811 + 2.487i: 3.9 % of |lambda|; at 0.6 g_c the
    fit is within 0.1 %)."""
    g = 0.9 * critical_g(1.0, 1.5)
    m, r = piston_front(1.5, g, beads=160)
    assert m.oscillations == 0
    pred = front_exponents(g, 1.0, 1.5)[0]
    assert pred.imag > 0
    fit = [z for z in tail_exponents(r, 40) if z.imag > 0.5]
    assert min(abs(z - pred) for z in fit) < 0.05 * abs(pred)


def test_measure_front_refuses_bad_input():
    r = simulate(_chain(beads=5), 0.1, t_end=5.0, damping="dashpot:gamma=0.01")
    with pytest.raises(ValueError, match="result.kick='striker'"):
        measure_front(r, 2)
    rp = simulate(_chain(beads=10), Piston(V), t_end=5.0)
    with pytest.raises(ValueError, match="contact=0"):
        measure_front(rp, 0)
    with pytest.raises(ValueError, match="has not reached contact 8"):
        measure_front(rp, 8)
    with pytest.raises(ValueError, match="threshold=2"):
        measure_front(rp, 1, threshold=2)


def test_measure_series_is_measure_front_on_a_profile():
    """The profile measure (used for the long-wave front) is the contact measure with the
    time signal read as s = c t: the same count, and the same widths in contacts."""
    import numpy as np

    from lwa.chain.piston import front_state

    m, r = piston_front(1.5, 0.2, beads=70, contact=30)
    F, c = front_state(r.chain, V)
    x = (r.u[:, r._col(30)] - r.u[:, r._col(31)]) / F ** (1 / 1.5)
    p = measure_series(c * r.t, x)
    assert p.oscillations == m.oscillations > 0
    assert p.width == pytest.approx(m.width, rel=1e-12)
    assert p.settling == pytest.approx(m.settling, rel=1e-12)
    assert p.overshoot == m.overshoot
    with pytest.raises(ValueError, match="s increasing"):
        measure_series(np.zeros(5), np.ones(5))


def test_measure_series_names_the_series_in_its_errors():
    import numpy as np

    s = np.linspace(0.0, 10.0, 101)
    with pytest.raises(ValueError, match="x never reaches 1/2 in the test front"):
        measure_series(s, 0.1 * np.ones_like(s), what="the test front")
    with pytest.raises(ValueError, match=r"at the end of the test front \(s = 10\) is not within"):
        measure_series(s, 1 - np.exp(-s) * np.cos(2 * s), 1e-6, what="the test front")
