"""Bad input to the radiation, front and attenuation helpers: a ValueError naming it."""

import math

import pytest

from lwa.compare.damped import default_wave
from lwa.compare.shock import piston_front
from lwa.exact import radiation
from lwa.exact.radiation_monomer import monomer_tail_response, near_monomer_decay
from lwa.exact.shock import cell_front_exponents, front_exponents


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: default_wave(0.0, 1.5), "omega=0.0"),
        (lambda: default_wave(-1.0, 1.5), "omega=-1.0"),
        (lambda: default_wave(0.5, 0.5), "k=0.5"),
        (lambda: default_wave(math.nan, 1.5), "omega=nan"),
        (lambda: front_exponents(0.1, omega=-1.0), "omega=-1.0"),
        (lambda: front_exponents(0.1, k=0.5), "k=0.5"),
        (lambda: front_exponents(0.1, re_max=math.nan), "re_max=nan"),
        (lambda: cell_front_exponents(0.1, 1.0), "masses=1.0"),
        (lambda: piston_front(1.5, 0.3, beads="x"), "beads='x'"),
        (lambda: near_monomer_decay(-5, 1.0), "k=-5"),
        (lambda: monomer_tail_response([1.5]), "k=\\[1.5\\]"),
        (lambda: radiation.tail_response(1.5, 0.3428, n="a"), "n='a'"),
        (lambda: radiation.second_order_tail(1.5, [0.3]), "epsilon=\\[0.3\\]"),
    ],
)
def test_refused_with_the_parameter_named(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_seeded_chain_needs_an_exact_seed():
    # the seeded chain's equation assumes the seed's wave is exact: 0.5 is not an
    # anti-resonance (residual 0.046), refused instead of a silent 0
    with pytest.raises(ValueError, match="seed=0.5 is not an anti-resonance"):
        radiation.seeded_radiation(1.5, 0.5, 0.5)


def test_front_profile_limits_are_stated():
    from lwa.exact.shock_profile import front_profile

    with pytest.raises(ValueError, match="length=1000000000.0 with samples=50"):
        front_profile(0.3, (1.0,), 1.5, "dashpot", length=1e9)
    with pytest.raises(ValueError, match="does not reach y = 1/2 within 10000 contacts"):
        front_profile(1e4, (1.0,), 1.5, "dashpot")
