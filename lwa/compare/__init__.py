"""Theory versus simulation: the settled pulse of the discrete dimer against the LWA.

The harness integrates the non-dimensional 1:1 dimer of eq1-eq2 (contact force
``delta**k``, unit stiffness, masses ``1`` and ``omega`` alternating, bead 1 of mass 1
kicked, no striker, no wall, no gravity) with :func:`lwa.chain.simulate`, measures the
settled solitary pulse far from the kick, and holds every measurement against
:mod:`lwa.theory` for each closure and for both labellings of the chain.

Measurement of the settled pulse (:func:`measure_pulse`)
--------------------------------------------------------
Positions are in units of D (bead-centre spacing; bead ``j`` sits at ``x = j``, contact
``c`` between beads ``c`` and ``c+1`` at ``x = c + 1/2``). Only the contacts of a
*window* far from the kick are used (default: contacts ``0.2 n .. n - 40`` of an
``n``-bead chain; the run stops when the pulse peak reaches bead ``n - 20``, so every
window contact has seen the whole pulse go by). The state is sampled at every time step
(~20 per bead passage).

* **Peak** of contact ``c``: the maximum of its overlap history ``delta_c(t)``, refined by
  the parabola through the three samples around it (time ``t_c``, value ``B_c``). The
  peak strain ``B`` is the mean of ``B_c`` over the window (overlap/D; the theory's
  ``v = u_x``); the peak force is the mean of ``B_c**k``.
* **Speed** ``c``: least-squares line through ``(x_c, t_c)``, ``c = 1/slope`` (D per time
  unit), i.e. a time of flight over the ~160 contacts of the window; ``V_s`` is ``c`` in
  the rescaled time tau of eq4, ``V_s = c / sqrt(2k/(1 + omega))``
  (:func:`lwa.theory.rescaled_speed`). The peak trajectory ``X(t)`` is the quadratic
  through ``(t_c, x_c)`` (a decaying pulse slows down).
* **Profile**: every sample ``(xi, delta_c(t))`` of every window contact, with
  ``xi = x_c - X(t)`` (co-moving coordinate, ``xi > 0`` ahead of the peak), divided by
  the slowly decaying amplitude ``A(X(t))`` (log-linear fit of ``B_c``) and multiplied
  by ``B``; binned on a 0.05 D grid (:class:`Profile`: mean, spread, count). The samples
  cover every phase of the pulse relative to the lattice (~10^5 samples), so the
  lattice-sampling bias of a single snapshot of a 2-3 bead pulse averages out.
* **FWHM** (strain and force, units of D): each window contact's temporal FWHM
  (half-maximum crossings nearest to its peak, linear between time steps) times the local
  speed ``dX/dt``; the median over each kind of contact (odd/even), then the mean of the
  two kinds (the median ignores the few contacts whose history has a wake above half the
  peak). This is the paper's time-history method and has no lattice-sampling bias.
  Cross-checks: ``fwhm_strain_profile``, the FWHM of the co-moving mean profile (which
  averages over lattice phases; for small omega the two contacts around a light bead
  carry the same overlap 1 D apart, and the phase average smears that pair, widening it
  by up to ~7 %), and ``fwhm_strain_snapshot``, the mean spline FWHM of ~80
  instantaneous profiles (the lattice-biased estimate).
* **Shape**: least-squares fit of ``B cos^(2/(k-1))(beta (xi - xi0))`` (zero outside one
  arch; free ``B, beta, xi0``) to the raw samples of the core of the pulse (from the
  maximum of the mean profile outwards while it stays above 1 % of it and has not passed
  a minimum below 1/4 of it, so the radiation behind a dimer pulse is left out);
  ``fit.rms`` is the rms residual of the samples over ``B`` (including the scatter of the
  discrete pulse about its mean profile), ``fit.rms_mean`` that of the mean profile (the
  shape error alone).
* **Settling**: the window is cut in two halves and every quantity re-measured in each;
  ``settle`` holds the relative changes (second half minus first, over the mean).
  ``settled`` requires an absolute change below 1 % for the strain FWHM and for
  ``B / V_s^(2/(k-1))``, a wake (largest mean-profile value outside the main hump)
  below half the peak, and a ``split`` (relative difference of the FWHMs of the two
  kinds of contact) below 20 % (above it one kind sees a second hump above half maximum:
  the pulse is not a single arch). The peak itself is not required to be stable: a dimer pulse
  sheds radiation and decays (``decay_per_100`` is the relative loss of ``B`` per 100
  beads: < 0.1 % near the special ratios of exact solitary waves, tens of % for
  intermediate ratios), while its scale-free shape stays put (the chain is scale
  invariant).
* **Alternation**: contacts of the two kinds (heavy bead above or below the light one)
  peak differently; ``alternation = B_odd / B_even - 1`` (odd ``c``: bead ``c`` has mass 1).

Every registered model (:mod:`lwa.models`) is held against the measurement; the
modules of this package: :mod:`~lwa.compare.pulse` (measurement),
:mod:`~lwa.compare.predictions` (models under both labellings),
:mod:`~lwa.compare.results` (data objects with ``.plot()``), :mod:`~lwa.compare.sweep`
(orchestration on any executor) and :mod:`~lwa.compare.outputs` (CSV, Markdown, JSON,
figures).

``event_refinement=1`` (no contact-event sub-stepping) is the default: it is ~15x faster
for chains with rattling light beads, and its relative energy drift (~1e-7) changes the
measured widths and amplitude constant by < 1e-5 relative (checked in the tests), far
below the effects measured here.

Labellings and the omega <-> 1/omega symmetry
---------------------------------------------
The infinite chain with masses ``(1, omega)`` is the chain ``(omega, 1)`` shifted by one
bead, i.e. ``(1, 1/omega)`` with time rescaled by ``sqrt(omega)``. Widths (units of D),
the peak strain and ``V_s`` (tau uses ``m1 + m2``) are invariant, so the measured
FWHM and ``B / V_s^(2/(k-1))`` must agree at ``omega`` and ``1/omega``
(:func:`symmetry_table`). The paper's theory is not invariant: it depends on which bead
is called ``m1``. Every comparison therefore carries each model under both labellings:
``"heavy"`` (m1 = the heavy bead, model at ``min(omega, 1/omega)``) and ``"light"``
(m1 = the light bead, model at ``max(omega, 1/omega)``).

Examples
--------
>>> from lwa.compare import measure_pulse
>>> m = measure_pulse(1.0, k=1.5, beads=160)
>>> round(m.fwhm_strain, 2), round(m.amplitude_constant, 2)     # monomer
(1.73, 3.35)
"""

from ..validate import check_k, check_omega
from .outputs import markdown_table, write_csv, write_json, write_markdown, write_outputs
from .predictions import LABELLINGS, TheoryPoint, labelled_cell, theory_point, theory_predictions
from .pulse import (
    DEFAULT_BEADS,
    DEFAULT_VELOCITIES,
    ArchFit,
    Profile,
    PulseMeasurement,
    fit_arch,
    measure_pulse,
)
from .results import Comparison, Sweep, SweepPlan, symmetry_table
from .sweep import compare_point, sweep

__all__ = [
    "LABELLINGS",
    "DEFAULT_VELOCITIES",
    "DEFAULT_BEADS",
    "Profile",
    "ArchFit",
    "PulseMeasurement",
    "TheoryPoint",
    "Comparison",
    "Sweep",
    "SweepPlan",
    "measure_pulse",
    "fit_arch",
    "labelled_cell",
    "theory_point",
    "theory_predictions",
    "compare_point",
    "sweep",
    "symmetry_table",
    "check_omega",
    "check_k",
    "write_csv",
    "write_markdown",
    "write_json",
    "write_outputs",
    "markdown_table",
]
