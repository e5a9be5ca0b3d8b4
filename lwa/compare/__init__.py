"""Theory versus simulation: the settled pulse of the discrete dimer against every model.

A comparison simulates the non-dimensional dimer (or N1:N2 cell) at each mass ratio,
measures its settled solitary pulse far from the kick (:func:`lwa.measure.measure_pulse`,
where every measured quantity and the definition of *settled* live) and holds the
measurement against every registered model (:mod:`lwa.models`) under both labellings of
the chain. The modules of this package: :mod:`~lwa.compare.predictions` (models under
both labellings), :mod:`~lwa.compare.results` (data objects with ``.plot()``),
:mod:`~lwa.compare.sweep` (orchestration on any executor) and
:mod:`~lwa.compare.outputs` (CSV, Markdown, JSON, figures).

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
>>> from lwa.compare import compare_point
>>> c = compare_point(1.0, 1.5, velocities=(1.0,), beads=160, models=["m1"])
>>> round(c.fwhm_strain, 2), round(c.amplitude_constant, 2)     # monomer
(1.73, 3.35)
"""

from .damped import DampedComparison, compare_damped
from .outputs import (
    flat_row,
    markdown_table,
    write_csv,
    write_json,
    write_markdown,
    write_outputs,
)
from .predictions import LABELLINGS, TheoryPoint, labelled_cell, theory_point, theory_predictions
from .results import Comparison, Sweep, SweepPlan, symmetry_table
from .sweep import compare_point, sweep

__all__ = [
    "LABELLINGS",
    "TheoryPoint",
    "Comparison",
    "Sweep",
    "SweepPlan",
    "labelled_cell",
    "theory_point",
    "theory_predictions",
    "compare_point",
    "compare_damped",
    "DampedComparison",
    "sweep",
    "symmetry_table",
    "write_csv",
    "flat_row",
    "write_markdown",
    "write_json",
    "write_outputs",
    "markdown_table",
]
