"""The registered models' predictions for a simulated dimer, under both labellings.

The simulated chain has masses ``(1, omega)``. A model sees a :class:`~lwa.cell.Cell`
whose first bead is its m1; the chain has two such cells:

* labelling ``"heavy"``: m1 is the heavy bead, the cell ``(1, min(omega, 1/omega))``;
* labelling ``"light"``: m1 is the light bead, the cell ``(1, max(omega, 1/omega))``.

A model that respects the chain's symmetry gives the same numbers for both. For an N1:N2
cell (N1 beads of mass 1, N2 of mass omega) the labellings are the cell started at its
first heavy bead and at its first light bead (:meth:`lwa.cell.Cell.heavy_first`,
:meth:`~lwa.cell.Cell.light_first`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..cell import Cell
from ..models import get_model, parse_models
from ..validate import check_k, check_positive

__all__ = ["LABELLINGS", "TheoryPoint", "labelled_cell", "theory_point", "theory_predictions"]

#: The two labellings of a chain: which of its beads the theory calls m1.
LABELLINGS = ("heavy", "light")


@dataclass
class TheoryPoint:
    """One model's prediction for one labelling of a chain.

    ``omega`` is the ratio m2/m1 the model is evaluated at (``min(w, 1/w)`` for labelling
    ``"heavy"``, ``max(w, 1/w)`` for ``"light"``). ``exists`` is False where the model has
    no pulse: then every value is NaN and ``reason`` says why. Lengths in D, the amplitude
    constant in the rescaled time of eq4 (see :mod:`lwa.models.base`).
    """

    model: str
    labelling: str
    omega: float
    exists: bool
    beta: float
    width: float
    fwhm_strain: float
    fwhm_force: float
    amplitude_constant: float
    reason: str = ""
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready: model, labelling, exists, the numbers (None where none), reason."""
        out = {"model": self.model, "labelling": self.labelling, "omega": self.omega}
        out["exists"] = self.exists
        for q in ("beta", "width", "fwhm_strain", "fwhm_force", "amplitude_constant"):
            v = getattr(self, q)
            out[q] = float(v) if math.isfinite(v) else None
        out["reason"] = self.reason
        out.update(self.extra)
        return out


def labelled_cell(omega: float, k: float, labelling: str, cell=None) -> Cell:
    """The cell a model sees for the simulated chain and a labelling.

    For the 1:1 dimer ``(1, omega)`` this is ``(1, omega')`` with ``omega'`` the ratio of
    the other bead to the first; for an N1:N2 cell the cell started at its first heavy
    (``"heavy"``) or light (``"light"``) bead.

    Examples
    --------
    >>> labelled_cell(2.0, 1.5, "heavy").masses, labelled_cell(2.0, 1.5, "light").masses
    ((1.0, 0.5), (1.0, 2.0))
    >>> labelled_cell(0.5, 1.5, "light", "2:1").masses
    (0.5, 1.0, 1.0)
    """
    from ..measure.pulse import cell_masses, check_cell

    omega = check_positive(omega, "omega", "a finite mass ratio > 0")
    if labelling not in LABELLINGS:
        raise ValueError(f"labelling={labelling!r} is not allowed; use heavy or light")
    if check_cell(cell) != (1, 1):
        c = Cell(tuple(cell_masses(omega, cell)), check_k(k))
        return c.heavy_first() if labelling == "heavy" else c.light_first()
    ot = min(omega, 1.0 / omega) if labelling == "heavy" else max(omega, 1.0 / omega)
    return Cell((1.0, ot), check_k(k))


def theory_point(
    omega_theory: float, k: float, model, labelling: str = "heavy", cell: Cell | None = None
) -> TheoryPoint:
    """One model's prediction for the cell ``(1, omega_theory)`` (or ``cell``; NaN where none).

    Examples
    --------
    >>> tp = theory_point(1.0, 1.5, "m1")
    >>> round(tp.width, 4), tp.exists
    (4.9673, True)
    """
    m = get_model(model)
    if cell is None:
        cell = Cell((1.0, check_positive(omega_theory, "omega", "a finite mass ratio > 0")), k)
    p = m.predict(cell)
    return TheoryPoint(
        m.name,
        labelling,
        float(omega_theory),
        p.exists,
        p.beta,
        p.width,
        p.fwhm_strain,
        p.fwhm_force,
        p.amplitude_constant,
        p.reason,
        dict(p.extra),
    )


def theory_predictions(omega: float, k: float, models="all", cell=None) -> dict:
    """``{(labelling, model): TheoryPoint}`` for the chain with masses (1, omega).

    Labelling ``"heavy"`` evaluates each model at ``min(omega, 1/omega)`` (m1 = the heavy
    bead), ``"light"`` at ``max(omega, 1/omega)``; for an N1:N2 ``cell`` see
    :func:`labelled_cell` (``TheoryPoint.omega`` is then the same min/max ratio).

    Examples
    --------
    >>> p = theory_predictions(2.0, 1.5, ["m1"])
    >>> round(p[("heavy", "m1")].width, 2), round(p[("light", "m1")].width, 2)
    (6.4, 4.1)
    """
    k = check_k(k)
    names = parse_models(models)
    out = {}
    for lab in LABELLINGS:
        c = labelled_cell(omega, k, lab, cell)
        ot = min(omega, 1.0 / omega) if lab == "heavy" else max(omega, 1.0 / omega)
        for name in names:
            out[(lab, name)] = theory_point(ot, k, name, lab, cell=c)
    return out
