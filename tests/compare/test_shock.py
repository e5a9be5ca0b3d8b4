"""The critical damping measured in piston-driven chains (lwa.compare.shock): the far
state, the measured transitions of docs/dissipation_theory.md, the widths, scale-freedom."""

from __future__ import annotations

import numpy as np
import pytest

from lwa.chain.piston import front_state
from lwa.compare.shock import piston_front
from lwa.exact.shock import critical_g, shock_state
from tests.support import DISSIPATIVE

pytestmark = DISSIPATIVE  # tests.support: one xdist worker compiles the kernels

V = 0.1


def test_far_state_is_the_rankine_hugoniot_state():
    """At contact 40 of 120 (g = 0.5, k = 3/2, monotone), when the front is 75 contacts
    on: the overlap is r_f and beads 1..34 move at V to 1e-4 (the slowly relaxing
    remnant of the piston's start is 3e-5 there)."""
    m, r = piston_front(1.5, 0.5)
    assert abs(m.far_state) < 1e-4
    assert np.max(np.abs(r.v[-1, 1:35] / V - 1)) < 1e-4
    F, c = front_state(r.chain, V)
    st = shock_state(V, 1.0, 1.5)
    assert F == pytest.approx(st.strain**1.5, rel=1e-13)
    assert c == pytest.approx(st.speed, rel=1e-13)


def test_measured_transition_k15():
    """The measured transition (docs/dissipation_theory.md): at k = 3/2, contact 40 of 120,
    threshold 1e-3, the oscillation count drops to zero at g = 0.2231 (bisection bracket
    +-0.0003): it oscillates at 0.2231 - 0.0015 and not at 0.2231 + 0.0015, i.e. 15 %
    below the lattice g_c = 0.2632 (and 33 % below the long-wave 1/3)."""
    lo, hi = piston_front(1.5, 0.2216)[0], piston_front(1.5, 0.2246)[0]
    assert lo.oscillations > 0 and lo.overshoot > 1e-3
    assert hi.oscillations == 0
    assert 0.2246 < 0.9 * critical_g(1.0, 1.5)


@pytest.mark.parametrize(
    "law, measured", [("dashpot", 0.2441), ("hunt-crossley", 0.3987)], ids=["dashpot", "hc"]
)
def test_measured_transition_k2(law, measured):
    """k = 2, contact 40 of 120, threshold 1e-3 (bisection bracket +-0.0003): the dashpot's
    count drops to zero at g = 0.2441, 39 % below the lattice g_c = 0.3979; the
    Hunt-Crossley law's at 0.3987, 0.2 % above it (docs/dissipation_theory.md)."""
    lo = piston_front(2.0, measured - 0.0015, law=law)[0]
    hi = piston_front(2.0, measured + 0.0015, law=law)[0]
    assert lo.oscillations > 0
    assert hi.oscillations == 0


def test_front_is_narrowest_near_the_transition():
    """k = 3/2, contact 30 of 70: the settling width (rise + oscillations beyond 1e-3) is
    11.19, 5.37 and 10.07 contacts at g = 0.1, 0.2, 0.3 (narrowest near the transition,
    0.22), while the 10-90 % rise grows with g (1.45, 2.23, 3.26)."""
    m = [piston_front(1.5, g, beads=70, contact=30)[0] for g in (0.1, 0.2, 0.3)]
    assert m[1].settling < 0.6 * min(m[0].settling, m[2].settling)
    assert m[0].width < m[1].width < m[2].width
    assert [x.oscillations > 0 for x in m] == [True, True, False]


@pytest.mark.parametrize("law", ["dashpot", "viscoelastic", "hunt-crossley"])
def test_front_is_scale_free(law):
    """At fixed g the front does not depend on the piston's speed (docs: r -> R r,
    t -> R^(-(k-1)/2) t): V = 0.1 and 0.7 give the same overshoot and widths to 1e-9."""
    a = piston_front(1.5, 0.2216, law=law, velocity=0.1, beads=70, contact=30)[0]
    b = piston_front(1.5, 0.2216, law=law, velocity=0.7, beads=70, contact=30)[0]
    assert a.oscillations == b.oscillations > 0
    assert abs(a.overshoot - b.overshoot) < 1e-9
    assert a.width == pytest.approx(b.width, rel=1e-9)
    assert a.settling == pytest.approx(b.settling, rel=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize(
    "masses, measured, within",
    [((1.0, 0.5, 0.25), 0.5061, True), ((1.0, 1.0, 0.5), 0.4446, False)],
    ids=["1-0.5-0.25", "1-1-0.5"],
)
def test_measured_transition_of_trimers(masses, measured, within):
    """Trimers, k = 3/2, dashpot, contact 40 of 120 (docs/dissipation_theory.md): the
    count drops to zero at the measured g (bisection bracket +-0.0003); the long-wave
    g_c of the cell (engines' I) is within the 10 % target for masses (1, 0.5, 0.25)
    (-3.6 %) and not for (1, 1, 0.5) (-13.9 %)."""
    from lwa.exact.shock import cell_critical_g

    lo = piston_front(1.5, measured - 0.0015, masses=masses)[0]
    hi = piston_front(1.5, measured + 0.0015, masses=masses)[0]
    assert lo.oscillations > 0
    assert hi.oscillations == 0
    lw = cell_critical_g(masses, 1.5, "longwave")
    assert (abs(lw / measured - 1) < 0.1) is within


@pytest.mark.slow
def test_trimer_front_rings_at_the_cell_root():
    """The (1, 1, 0.5) trimer at g = 0.3, k = 3/2 (dashpot, contact 40 of 201): a
    matrix-pencil fit of the tail recovers the cell's dominant lattice root
    0.106 + 1.127i (the slow ringing that the long-wave front lacks) to 1 % of its
    modulus, in two windows."""
    from lwa.exact.shock import cell_front_exponents
    from lwa.measure.shock import tail_exponents

    masses = (1.0, 1.0, 0.5)
    _, r = piston_front(1.5, 0.3, masses=masses, beads=201)
    root = cell_front_exponents(0.3, masses, 1.5)[0]
    assert root.imag > 1.0 and root.real < 0.2
    for window in ((3.0, 30.0), (5.0, 40.0)):
        fit = tail_exponents(r, 40, window=window, order=4, late=(60.0, 150.0))
        assert min(abs(z - root) for z in fit) < 0.01 * abs(root)


def test_omega_and_masses_are_exclusive():
    with pytest.raises(ValueError, match="give one"):
        piston_front(1.5, 0.2, omega=0.5, masses=(1.0, 1.0, 0.5))
    with pytest.raises(ValueError, match="whole"):
        piston_front(1.5, 0.2, masses=(1.0, 1.0, 0.5), beads=170)


def test_whole_cells_are_counted_on_the_reduced_cell():
    """(1, 1) is the monomer: an odd bead count is whole cells of it, the same chain and
    the same front as masses=None."""
    m, r = piston_front(1.5, 0.3, masses=(1.0, 1.0), beads=31, contact=10)
    m1, r1 = piston_front(1.5, 0.3, beads=31, contact=10)
    assert m == m1
    assert np.array_equal(r.u, r1.u)
