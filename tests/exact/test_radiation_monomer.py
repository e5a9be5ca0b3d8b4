"""The tangent chain about the monomer's exact wave (lwa.exact.radiation_monomer)."""

import pytest

from lwa.exact.radiation_monomer import monomer_tail_response, near_monomer_decay


@pytest.mark.slow
def test_first_order_tail_about_the_monomer_is_far_below_the_chain():
    """A negative result kept as a test: the first-order tail about the monomer predicts
    a decay of ~1.6e-5 per 100 beads at omega = 0.9, where the undamped chain loses
    2.8e-2 (docs/dissipation_theory.md); the tail itself is converged."""
    t = monomer_tail_response(1.5)
    assert t.epsilon == 1.0 and t.spread < 1e-3
    assert t.v_heavy == pytest.approx(-t.v_light, rel=1e-2)  # no net impulse
    assert near_monomer_decay(1.5, 1.0) == 0.0
    assert near_monomer_decay(1.5, 0.9) == pytest.approx(near_monomer_decay(1.5, 1 / 0.9))
    assert near_monomer_decay(1.5, 0.9) < 1e-4
    # the values quoted (docs/dissipation_theory.md, the module's docstring): C_0 = 0.0016
    # (computed 0.0016207), the tail at +-0.0151 d (computed 0.015123, -0.015129)
    assert t.coefficient == pytest.approx(0.00162, rel=0.05)
    assert abs(t.v_heavy) == pytest.approx(0.0151, rel=0.01)
    assert near_monomer_decay(1.5, 0.9) == pytest.approx(1.6e-5, rel=0.05)
