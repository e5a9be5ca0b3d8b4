"""The periodic cell of a granular chain: masses, contact exponent, contact stiffnesses.

A :class:`Cell` is the one description of a periodic chain that every layer shares: the
models of the pulse (:mod:`lwa.models`) predict from it, the comparison harness builds its
chain from it, the CLI parses into it.

Conventions
-----------
* ``masses[i]`` is bead ``i`` of the cell (bead 0 is the paper's m1, the bead at x of
  eq1); ``stiffness[i]`` is the contact between bead ``i`` and bead ``i+1`` (the last one
  joins the cell to the next). The contact force is ``stiffness * delta**k``.
* All bead centres are ``spacing`` (= D) apart; model lengths are in units of D.
* Only ratios matter to the models: the pulse of the chain with masses ``c * m`` and
  stiffnesses ``a * A`` is the same pulse in a rescaled time, so models see
  :meth:`Cell.omega` (= m2/m1 for a two-bead cell) and the stiffness ratios.
"""

from __future__ import annotations

from dataclasses import dataclass

from .validate import check_k, check_masses, check_positive, check_stiffness, parse_counts

__all__ = ["Cell"]


@dataclass(frozen=True)
class Cell:
    """A periodic cell of a granular chain.

    Parameters
    ----------
    masses : sequence of float
        Masses of the beads of the cell, in chain order (> 0).
    k : float, default 1.5
        Contact exponent of the power law ``F = A delta**k`` (> 1; 3/2 is Hertz).
    stiffness : sequence of float, optional
        Contact stiffness A of each contact of the cell (one value or one per bead;
        default all 1).
    spacing : float, default 1
        Distance D between neighbouring bead centres.

    Examples
    --------
    >>> c = Cell.dimer(0.25)
    >>> c.masses, c.omega, c.n
    ((1.0, 0.25), 0.25, 2)
    >>> c.relabelled().omega        # the same chain, the light bead called m1
    4.0
    >>> Cell((1, 0.5, 1, 0.5)).reduced() == Cell((1, 0.5))
    True
    """

    masses: tuple
    k: float = 1.5
    stiffness: tuple | None = None
    spacing: float = 1.0

    def __post_init__(self):
        masses = check_masses(self.masses)
        object.__setattr__(self, "masses", masses)
        object.__setattr__(self, "k", check_k(self.k))
        object.__setattr__(self, "stiffness", check_stiffness(self.stiffness, len(masses)))
        object.__setattr__(self, "spacing", check_positive(self.spacing, "spacing"))

    # -- constructors ----------------------------------------------------------------
    @classmethod
    def monomer(cls, k=1.5) -> Cell:
        """The uniform chain (one bead of mass 1 per cell)."""
        return cls((1.0,), k)

    @classmethod
    def from_materials(cls, materials: str, cell: str | None = None) -> Cell:
        """The cell of a chain of the paper's materials, in SI units (Hertz, k = 3/2).

        ``materials`` like ``"steel:ptfe"``, ``cell`` the beads of each per cell like
        ``"2:1"`` (default one each). Masses in kg, the Hertz stiffness of each contact
        (bead i to bead i+1, the last to the next cell) in N/m^(3/2) and the spacing (the
        mean bead diameter, m) from :mod:`lwa.chain.materials`, as ``lwa simulate``
        builds its chains.

        Examples
        --------
        >>> c = Cell.from_materials("steel:ptfe", "2:1")
        >>> c.n, c.masses[2], round(c.spacing * 1e3, 2)
        (3, 0.000123, 4.76)
        """
        from .chain.materials import get_material, hertz_coefficient

        names = [n.strip() for n in str(materials).split(":")]
        counts = [1] * len(names) if cell is None else parse_counts(cell, "cell", len(names))
        mats = [get_material(n) for n, c in zip(names, counts) for _ in range(c)]
        n = len(mats)
        stiffness = [hertz_coefficient(mats[i], mats[(i + 1) % n]) for i in range(n)]
        spacing = sum(2 * m.radius for m in mats) / n
        return cls(tuple(m.mass for m in mats), 1.5, tuple(stiffness), spacing)

    @classmethod
    def dimer(cls, omega, k=1.5) -> Cell:
        """The 1:1 dimer with masses ``(1, omega)``, unit stiffness."""
        return cls((1.0, check_positive(omega, "omega", "a finite mass ratio > 0")), k)

    # -- properties ------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of beads in the cell."""
        return len(self.masses)

    @property
    def uniform_stiffness(self) -> bool:
        """Whether every contact has the same stiffness."""
        return len(set(self.stiffness)) == 1

    @property
    def is_monomer(self) -> bool:
        """Whether the chain is uniform (all masses and stiffnesses equal)."""
        return self.reduced().n == 1

    @property
    def omega(self) -> float:
        """``m2/m1`` of a two-bead cell (1 for the monomer).

        Raises
        ------
        ValueError
            For a cell of more than two beads (after :meth:`reduced`).
        """
        c = self.reduced()
        if c.n == 1:
            return 1.0
        if c.n != 2:
            raise ValueError(f"cell={self.masses!r}: omega = m2/m1 is defined for two-bead cells")
        return c.masses[1] / c.masses[0]

    @property
    def mean_mass(self) -> float:
        """Mean bead mass of the cell."""
        return sum(self.masses) / self.n

    # -- transformations -------------------------------------------------------------
    def relabelled(self, shift: int = 1) -> Cell:
        """The same chain with its cell starting ``shift`` beads later."""
        s = shift % self.n
        return Cell(
            self.masses[s:] + self.masses[:s],
            self.k,
            self.stiffness[s:] + self.stiffness[:s],
            self.spacing,
        )

    def reduced(self) -> Cell:
        """The shortest cell that repeats to the same chain (``(1, w, 1, w) -> (1, w)``)."""
        n = self.n
        for p in range(1, n + 1):
            if n % p == 0 and all(
                self.masses[i] == self.masses[i % p] and self.stiffness[i] == self.stiffness[i % p]
                for i in range(n)
            ):
                if p == n:
                    return self
                return Cell(self.masses[:p], self.k, self.stiffness[:p], self.spacing)
        return self  # pragma: no cover - p = n always matches

    def heavy_first(self) -> Cell:
        """The labelling whose first bead is the heaviest (the first of them)."""
        i = max(range(self.n), key=lambda j: (self.masses[j], -j))
        return self.relabelled(i)

    def light_first(self) -> Cell:
        """The labelling whose first bead is the lightest (the first of them)."""
        i = min(range(self.n), key=lambda j: (self.masses[j], j))
        return self.relabelled(i)

    def to_dict(self) -> dict:
        """Plain-data form (JSON-ready)."""
        return {
            "masses": list(self.masses),
            "k": self.k,
            "stiffness": list(self.stiffness),
            "spacing": self.spacing,
        }
