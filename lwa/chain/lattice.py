"""Chains of beads: the data the integrator works on.

Conventions (used everywhere in :mod:`lwa.chain`)
-------------------------------------------------
* Particles are indexed ``0..n``: particle 0 is the striker, particles
  ``1..n`` are the beads of the chain, bead 1 just below the striker, bead
  ``n`` next to the wall (paper, section "Numerical simulations").
* Contacts are indexed ``c = 0..n``: contact ``c`` is the contact *below*
  particle ``c``, between particle ``c`` and ``c+1``; contact ``n`` is the
  bead-wall contact. The paper's ``delta_j`` / ``F_j`` (the contact *above*
  bead ``j``) is contact ``c = j - 1`` here, and the paper's wall contact
  ``delta_{n+1}`` is contact ``n``.
* Displacements ``u`` are measured from the "just touching" configuration,
  positive towards the wall (downwards for a vertical chain), as the paper's
  ``y_j``. The overlap of contact ``c`` is ``delta_c = max(u_c - u_{c+1}, 0)``
  with ``u_{n+1} = 0`` for the wall.
* Contact force ``F_c = A_c delta_c^k`` (k = 3/2 for Hertz; eq. (motion)).

Examples
--------
>>> from lwa.chain import hertz_chain
>>> ch = hertz_chain("steel:ptfe", cell="1:1", beads=38)
>>> ch.n_beads, ch.names[:4]
(38, ('steel', 'steel', 'ptfe', 'steel'))
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .materials import Material, get_material, hertz_coefficient, wall_coefficient

__all__ = [
    "STANDARD_GRAVITY",
    "drop_velocity",
    "Chain",
    "hertz_chain",
    "nondimensional_chain",
    "parse_pattern",
    "parse_cell",
]

#: Standard gravitational acceleration (m/s^2).
STANDARD_GRAVITY = 9.80665


def drop_velocity(height: float, gravity: float = STANDARD_GRAVITY) -> float:
    """Impact velocity ``sqrt(2 g h)`` (m/s) of a striker dropped from ``height`` (m).

    Free fall without air resistance, as the paper converts drop heights (e.g. 4 cm ->
    0.886 m/s, caption 0.89 m/s).

    Examples
    --------
    >>> round(drop_velocity(0.04), 3)
    0.886
    """
    import math

    if not (math.isfinite(height) and height > 0):
        raise ValueError(f"height={height!r} is not allowed; the drop height must be > 0 (m)")
    return math.sqrt(2.0 * gravity * height)


@dataclass(frozen=True, eq=False)
class Chain:
    """A one-dimensional chain: striker, beads, contacts, optional wall.

    Attributes
    ----------
    masses : ndarray, shape (n+1,)
        Particle masses (kg; arbitrary mass unit in non-dimensional mode);
        index 0 is the striker.
    stiffness : ndarray, shape (n+1,)
        Contact coefficients ``A_c`` (N/m^k), contact ``c`` between particle
        ``c`` and ``c+1``; ``stiffness[n]`` is the wall contact (0 without a
        wall); ``stiffness[0] = 0`` when there is no striker.
    exponent : float
        Contact-law exponent ``k`` (3/2 for Hertz).
    radii : ndarray, shape (n+1,)
        Particle radii (m); in non-dimensional mode all radii are 1/2 so the
        bead spacing is the unit of length.
    names : tuple of str
        Material (or mass) label of every particle.
    gravity : float
        Gravitational acceleration pushing the beads towards the wall
        (m/s^2); 0 for a horizontal chain.
    precompression : float
        Constant force (N) applied to bead 1 towards the wall.
    wall : bool
        Whether a fixed wall is in contact with bead n.
    wall_material : str or None
        Name of the wall material.
    has_striker : bool
        False if particle 0 is a detached placeholder (initial condition then
        is a velocity given to bead 1).
    units : {"SI", "nondimensional"}
        Unit system of the chain.
    """

    masses: np.ndarray
    stiffness: np.ndarray
    exponent: float
    radii: np.ndarray
    names: tuple[str, ...]
    gravity: float = 0.0
    precompression: float = 0.0
    wall: bool = True
    wall_material: str | None = "steel"
    has_striker: bool = True
    units: str = "SI"
    materials: tuple[Material | None, ...] = field(default=(), repr=False)

    @property
    def n_beads(self) -> int:
        """Number of beads n (the striker not counted)."""
        return len(self.masses) - 1

    @property
    def n_contacts(self) -> int:
        """Number of contacts n + 1 (striker-bead 1, ..., bead n-wall)."""
        return len(self.masses)

    @property
    def external_forces(self) -> np.ndarray:
        """Constant external force on every particle (N), towards the wall.

        ``m_j g`` for every particle that feels gravity (all beads and a real
        striker) plus the precompression force on bead 1.
        """
        f = self.masses * self.gravity
        if not self.has_striker:
            f[0] = 0.0
        f[1] += self.precompression
        return f

    @property
    def centres(self) -> np.ndarray:
        """Centre positions in the just-touching configuration (m), from particle 0.

        ``x_0 = 0`` and ``x_j = x_{j-1} + R_{j-1} + R_j``; increasing towards the wall.
        """
        r = self.radii
        return np.concatenate([[0.0], np.cumsum(r[:-1] + r[1:])])

    def distance(self, j1: int, j2: int) -> float:
        """Centre-to-centre distance between beads j1 and j2 (m); (j2-j1) d for equal beads."""
        x = self.centres
        return float(x[j2] - x[j1])

    def bead_label(self, j: int) -> str:
        """'j (material)' label of bead j, as in the paper's figures."""
        return f"{j} ({self.names[j]})"

    def to_dict(self) -> dict:
        """JSON-serialisable description (SI units)."""
        return {
            "n_beads": self.n_beads,
            "masses_kg": self.masses.tolist(),
            "stiffness_N_per_m_k": self.stiffness.tolist(),
            "exponent": self.exponent,
            "radii_m": self.radii.tolist(),
            "names": list(self.names),
            "gravity_m_per_s2": self.gravity,
            "precompression_N": self.precompression,
            "wall": self.wall,
            "wall_material": self.wall_material,
            "has_striker": self.has_striker,
            "units": self.units,
        }

    @classmethod
    def from_dict(cls, d: dict) -> Chain:
        """Inverse of :meth:`to_dict`."""
        return cls(
            masses=np.asarray(d["masses_kg"], float),
            stiffness=np.asarray(d["stiffness_N_per_m_k"], float),
            exponent=float(d["exponent"]),
            radii=np.asarray(d["radii_m"], float),
            names=tuple(d["names"]),
            gravity=float(d["gravity_m_per_s2"]),
            precompression=float(d["precompression_N"]),
            wall=bool(d["wall"]),
            wall_material=d["wall_material"],
            has_striker=bool(d["has_striker"]),
            units=d["units"],
        )


def parse_pattern(materials: str | Sequence) -> list:
    """Split ``"steel:ptfe"`` into ``["steel", "ptfe"]``; sequences pass through."""
    if isinstance(materials, (str, Material)):
        items = materials.split(":") if isinstance(materials, str) else [materials]
    else:
        items = list(materials)
    if not items or any(isinstance(i, str) and not i.strip() for i in items):
        raise ValueError(
            f"materials={materials!r} is not allowed; give names separated by ':' "
            "such as 'steel:ptfe'"
        )
    return [i.strip() if isinstance(i, str) else i for i in items]


def parse_cell(cell, n_materials: int) -> list[int]:
    """Parse a cell pattern ``"2:1"`` (or a sequence of ints) with one count per material."""
    if cell is None:
        return [1] * n_materials
    try:
        counts = (
            [int(c) for c in cell.split(":")] if isinstance(cell, str) else [int(c) for c in cell]
        )
    except (TypeError, ValueError):
        raise ValueError(
            f"cell={cell!r} is not allowed; give positive integers separated by ':' such as '2:1'"
        ) from None
    if len(counts) != n_materials or any(c <= 0 for c in counts):
        raise ValueError(
            f"cell={cell!r} does not match the {n_materials} material(s); give "
            f"{n_materials} positive integer(s) separated by ':'"
        )
    return counts


def _check_beads(beads) -> int:
    if isinstance(beads, bool) or not isinstance(beads, (int, np.integer)) or beads <= 0:
        raise ValueError(f"beads={beads!r} is not allowed; it must be a positive integer")
    return int(beads)


def _sequence_from_cell(items: list, counts: list[int], beads: int) -> list:
    cellseq = [m for m, c in zip(items, counts, strict=True) for _ in range(c)]
    return [cellseq[i % len(cellseq)] for i in range(beads)]


def hertz_chain(
    materials: str | Sequence = "steel",
    cell: str | Sequence[int] | None = None,
    beads: int | None = None,
    *,
    sequence: Sequence[str | Material] | None = None,
    striker: str | Material | None = "steel",
    wall: bool = True,
    wall_material: str | Material = "steel",
    gravity: bool | float = True,
    precompression: float = 0.0,
) -> Chain:
    """Build a Hertzian chain (eq. (motion)) from a material pattern or explicit list.

    Parameters
    ----------
    materials : str or sequence
        ``"steel:ptfe"`` (names separated by ``:``, case-insensitive) or a
        list of names / :class:`Material`. Bead 1 (just below the striker)
        is the first-named material.
    cell : str or sequence of int, optional
        Number of consecutive beads of each material in the unit cell,
        ``"2:1"`` = two steel then one PTFE, repeated. Default: one of each.
    beads : int
        Number of beads n (striker not counted). Required unless ``sequence``
        is given.
    sequence : sequence, optional
        Explicit list of bead materials, bead 1 first (overrides materials/cell).
    striker : str, Material or None
        Striker material (particle 0); None for no striker (then give the
        initial velocity to bead 1, see :func:`lwa.chain.simulate`).
    wall : bool
        Fixed flat wall below bead n.
    wall_material : str or Material
        Material of the wall (default steel); the wall has infinite radius.
    gravity : bool or float
        True for g = 9.80665 m/s^2, False for a horizontal chain, or a
        value in m/s^2. Gravity pushes every particle (striker included)
        towards the wall.
    precompression : float
        Constant force on bead 1 towards the wall (N), >= 0.

    Returns
    -------
    Chain

    Examples
    --------
    >>> from lwa.chain import hertz_chain
    >>> ch = hertz_chain("steel:bronze:ptfe", cell="1:1:1", beads=36)
    >>> ch.names[1:4], ch.gravity
    (('steel', 'bronze', 'ptfe'), 9.80665)
    """
    if sequence is not None:
        mats = [get_material(m, parameter="sequence") for m in sequence]
        if not mats:
            raise ValueError("sequence=[] is not allowed; give at least one bead material")
    else:
        if beads is None:
            raise ValueError("beads=None is not allowed; give the number of beads (>= 1)")
        n = _check_beads(beads)
        items = [get_material(m, parameter="materials") for m in parse_pattern(materials)]
        counts = parse_cell(cell, len(items))
        mats = _sequence_from_cell(items, counts, n)
    if beads is not None and sequence is not None and _check_beads(beads) != len(mats):
        raise ValueError(f"beads={beads!r} does not match len(sequence)={len(mats)}")
    g = STANDARD_GRAVITY if gravity is True else (0.0 if gravity is False else float(gravity))
    if not (math.isfinite(g) and g >= 0):
        raise ValueError(f"gravity={gravity!r} is not allowed; use True, False or a value >= 0")
    if not (math.isfinite(precompression) and precompression >= 0):
        raise ValueError(f"precompression={precompression!r} is not allowed; it must be >= 0 (N)")
    if precompression > 0 and not wall:
        raise ValueError("precompression > 0 requires a wall (wall=True): nothing holds the chain")
    wall_mat = get_material(wall_material, parameter="wall_material")
    has_striker = striker is not None
    s = get_material(striker, parameter="striker") if has_striker else mats[0]
    parts = [s] + mats
    n = len(mats)
    A = np.zeros(n + 1)
    A[0] = hertz_coefficient(parts[0], parts[1]) if has_striker else 0.0
    for c in range(1, n):
        A[c] = hertz_coefficient(parts[c], parts[c + 1])
    A[n] = wall_coefficient(parts[n], wall_mat) if wall else 0.0
    # without a wall the whole chain falls freely: gravity acts on all particles alike and
    # leaves the relative motion unchanged (equivalence principle); we keep g for honesty.
    return Chain(
        masses=np.array([p.mass for p in parts]),
        stiffness=A,
        exponent=1.5,
        radii=np.array([p.radius for p in parts]),
        names=tuple([s.name if has_striker else "none"] + [m.name for m in mats]),
        gravity=g,
        precompression=float(precompression),
        wall=bool(wall),
        wall_material=wall_mat.name if wall else None,
        has_striker=has_striker,
        units="SI",
        materials=tuple([s if has_striker else None] + mats),
    )


def nondimensional_chain(
    masses: Sequence[float] | float = (1.0,),
    beads: int | None = None,
    *,
    k: float = 1.5,
    kappa: Sequence[float] | float = 1.0,
    cell: str | Sequence[int] | None = None,
    striker_mass: float | None = None,
    wall: bool = False,
) -> Chain:
    """A non-dimensional chain with contact law ``F = kappa delta^k`` (k > 1), no gravity.

    Used to integrate the theory's dimer, eqs. (eq1)-(eq2):
    ``m1 u_j'' = (w_j - u_j)^k - (u_j - w_{j-1})^k`` etc. (unit stiffness).
    The masses are given per unit cell and repeated; the bead spacing ``D``
    is the unit of length (it does not enter the equations of motion: only
    relative displacements do), and time is in units set by ``m``,
    ``kappa`` and ``D``.

    Parameters
    ----------
    masses : sequence of float or float
        Masses of the cell (e.g. ``[1, 0.5]`` for a 1:1 dimer with m2/m1 = 1/2),
        repeated along the chain; bead 1 has ``masses[0]``. All > 0.
    beads : int
        Number of beads n.
    k : float
        Contact exponent, > 1.
    kappa : float or sequence of float
        Contact stiffness, a scalar for all contacts or one value per contact
        ``c = 0..n`` (see :mod:`lwa.chain.lattice` for contact indexing).
    cell : str or sequence of int, optional
        Repetition counts of each mass in the cell (like ``"2:1"``).
    striker_mass : float or None
        Mass of the striker (particle 0); None for no striker (the initial
        condition is then a velocity of bead 1).
    wall : bool
        Fixed wall below bead n (default False: free end).

    Examples
    --------
    >>> from lwa.chain import nondimensional_chain
    >>> ch = nondimensional_chain([1, 0.5], beads=6, k=2.0)
    >>> ch.masses[1:].tolist(), ch.has_striker
    ([1.0, 0.5, 1.0, 0.5, 1.0, 0.5], False)
    """
    if beads is None:
        raise ValueError("beads=None is not allowed; give the number of beads (>= 1)")
    n = _check_beads(beads)
    if not (isinstance(k, (int, float)) and math.isfinite(k) and k > 1):
        raise ValueError(f"k={k!r} is not allowed; the contact exponent must be > 1")
    ms = np.atleast_1d(np.asarray(masses, dtype=float))
    if ms.ndim != 1 or ms.size == 0 or not np.all(np.isfinite(ms)) or np.any(ms <= 0):
        raise ValueError(f"masses={masses!r} is not allowed; all masses must be > 0")
    counts = parse_cell(cell, ms.size)
    seq = _sequence_from_cell(list(ms), counts, n)
    has_striker = striker_mass is not None
    if has_striker and not (math.isfinite(striker_mass) and striker_mass > 0):
        raise ValueError(f"striker_mass={striker_mass!r} is not allowed; it must be > 0")
    m = np.array([striker_mass if has_striker else seq[0]] + seq, dtype=float)
    kap = np.asarray(kappa, dtype=float)
    if kap.ndim == 0:
        A = np.full(n + 1, float(kap))
    elif kap.shape == (n + 1,):
        A = kap.copy()
    else:
        raise ValueError(
            f"kappa has shape {kap.shape}; allowed: a scalar or one value per contact ({n + 1},)"
        )
    if not np.all(np.isfinite(A)) or np.any(A <= 0):
        raise ValueError(f"kappa={kappa!r} is not allowed; stiffnesses must be > 0")
    if not has_striker:
        A[0] = 0.0
    if not wall:
        A[n] = 0.0
    names = tuple([f"m={m[0]:g}" if has_striker else "none"] + [f"m={x:g}" for x in seq])
    return Chain(
        masses=m,
        stiffness=A,
        exponent=float(k),
        radii=np.full(n + 1, 0.5),
        names=names,
        gravity=0.0,
        precompression=0.0,
        wall=bool(wall),
        wall_material="rigid" if wall else None,
        has_striker=has_striker,
        units="nondimensional",
        materials=(),
    )
