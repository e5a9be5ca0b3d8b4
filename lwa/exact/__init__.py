"""Numerically exact travelling waves of the discrete chain.

* :func:`monomer_wave`: the solitary wave of the uniform chain for any k > 1, to
  round-off (Petviashvili iteration in Fourier space, then Newton).
* :func:`dimer_wave`: the best localized travelling wave of the 1:1 dimer (least squares
  in Fourier space); exact only at the anti-resonances.
* :func:`antiresonances`: the anti-resonant mass ratios of the 1:1 dimer.
* :func:`radiation_rate`: how fast the dimer's pulse radiates between the
  anti-resonances, by the tangent chain about the exact wave of an anti-resonance, its
  second order, or the chain seeded with the nearest exact wave
  (:func:`seeded_radiation`; :mod:`lwa.exact.radiation`).
* :mod:`lwa.exact.radiation_monomer`: the same tangent chain about the monomer's exact
  wave (near the monomer; at k = 3/2 its first-order tail falls far short of the chain's
  decay, at k = 2 and 5/2 it is within 5-34 %).
* :func:`first_order_pulse`: the pulse's FWHM and amplitude constant to first order in
  the mass ratio about the nearest exact wave (:mod:`lwa.exact.pulse_core`; the model
  ``core``).
* :func:`attenuation`: the adiabatic attenuation law of a weakly damped pulse, from the
  energy of these waves (:mod:`lwa.exact.attenuation`).
* :func:`critical_g`: the damping at which a piston-driven shock front stops
  oscillating (:mod:`lwa.exact.shock`); :func:`cell_critical_g` for a cell of N beads.
* :func:`front_profile`: the steady front of the dissipative long-wave PDE, reduced
  from the engines' terms (:mod:`lwa.exact.shock_profile`).

Examples
--------
>>> from lwa.exact import monomer_wave
>>> w = monomer_wave(2.0)
>>> round(w.fwhm_strain, 6), w.residual < 1e-12
(1.441515, True)
"""

from .._lazy import lazy_exports

_EXPORTS = {
    "Attenuation": "attenuation",
    "Damping": "attenuation",
    "attenuation": "attenuation",
    "attenuation_si": "attenuation",
    "travelling_wave": "attenuation",
    "ShockState": "shock",
    "critical_damping": "shock",
    "critical_g": "shock",
    "front_exponents": "shock",
    "shock_state": "shock",
    "cell_critical_g": "shock",
    "cell_front_exponents": "shock",
    "front_ode": "shock_profile",
    "front_profile": "shock_profile",
    "longwave_linear": "shock_profile",
    "longwave_transition": "shock_profile",
    "FrontODE": "shock_profile",
    "FrontProfile": "shock_profile",
    "LongwaveLinear": "shock_profile",
    "cell_matrix": "shock",
    "monomer_tail_response": "radiation_monomer",
    "near_monomer_decay": "radiation_monomer",
    "Antiresonance": "dimer",
    "DimerWave": "dimer",
    "antiresonances": "dimer",
    "decay_rate": "dimer",
    "dimer_wave": "dimer",
    "RadiationRate": "radiation",
    "TailResponse": "radiation",
    "radiation_rate": "radiation",
    "tail_response": "radiation",
    "SecondOrderTail": "radiation",
    "SeededRadiation": "radiation",
    "second_order_tail": "radiation",
    "seeded_radiation": "radiation",
    "CoreCoefficients": "pulse_core",
    "CoreResponse": "pulse_core",
    "FirstOrderPulse": "pulse_core",
    "core_coefficients": "pulse_core",
    "core_response": "pulse_core",
    "first_order_pulse": "pulse_core",
    "antiresonance_epsilons": "radiation",
    "MonomerWave": "monomer",
    "default_grid": "monomer",
    "monomer_wave": "monomer",
    "solve_monomer": "monomer",
}


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)


__all__ = [
    "MonomerWave",
    "monomer_wave",
    "solve_monomer",
    "default_grid",
    "DimerWave",
    "dimer_wave",
    "Antiresonance",
    "antiresonances",
    "decay_rate",
    "RadiationRate",
    "TailResponse",
    "radiation_rate",
    "tail_response",
    "SecondOrderTail",
    "SeededRadiation",
    "second_order_tail",
    "seeded_radiation",
    "antiresonance_epsilons",
    "CoreCoefficients",
    "CoreResponse",
    "FirstOrderPulse",
    "core_coefficients",
    "core_response",
    "first_order_pulse",
    "Damping",
    "Attenuation",
    "attenuation",
    "attenuation_si",
    "travelling_wave",
    "ShockState",
    "shock_state",
    "front_exponents",
    "critical_g",
    "critical_damping",
    "cell_critical_g",
    "cell_front_exponents",
    "front_ode",
    "longwave_transition",
    "FrontODE",
    "FrontProfile",
    "LongwaveLinear",
    "cell_matrix",
    "monomer_tail_response",
    "near_monomer_decay",
    "front_profile",
    "longwave_linear",
]
