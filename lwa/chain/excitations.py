"""Excitations: how a run of the chain is started (:func:`lwa.chain.simulate`).

An excitation names the particle it sets in motion (``particle``: 0 the striker, 1 bead
1, see docs/chain.md for the indices), the velocity it gives it (``velocity``, m/s,
towards the wall) and builds the initial state from the static equilibrium
(:meth:`Excitation.initial_state`). It validates itself when made and refuses, in
:meth:`Excitation.check`, a chain it cannot excite.

- :class:`Striker`: the paper's ("Numerical simulations"): every bead at rest in static
  equilibrium, the striker just touching bead 1 (zero overlap) and moving towards the
  wall with the impact velocity. With gravity the striker feels it too.
- :class:`BeadKick`: bead 1 gets the velocity; the striker, if any, stays at rest.
- :class:`Piston`: particle 0 becomes a piston of infinite mass moving at the velocity
  for the whole run (``prescribed``): the excitation of a steady shock
  (:mod:`lwa.chain.piston`).

A positive number where an excitation is expected means ``Striker(velocity)`` on a chain
with a striker (:func:`as_excitation`) and is refused on a chain without one.

Adding an excitation is one more subclass: set ``name`` (the result's ``kick`` label) and
``particle``, and override :meth:`Excitation.initial_state` if the initial state is not
the static one with one particle moving.

Examples
--------
>>> from lwa.chain import BeadKick, Striker, hertz_chain, nondimensional_chain
>>> Striker(1.37).particle, BeadKick(0.5).particle
(0, 1)
>>> as_excitation(hertz_chain("steel", beads=5), 1.0)
Striker(velocity=1.0)
>>> as_excitation(nondimensional_chain([1.0], beads=5), 1.0)
Traceback (most recent call last):
...
ValueError: excitation=1.0 means Striker(1.0) but the chain has no striker; use BeadKick(1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

__all__ = ["Excitation", "Striker", "BeadKick", "Piston", "as_excitation"]


def _check_velocity(velocity, cls: str) -> float:
    if (
        isinstance(velocity, bool)
        or not isinstance(velocity, (int, float, np.integer, np.floating))
        or not (math.isfinite(velocity) and velocity > 0)
    ):
        raise ValueError(
            f"{cls}(velocity={velocity!r}) is not allowed; the velocity must be a finite "
            "number > 0 (m/s, towards the wall)"
        )
    return float(velocity)


@dataclass(frozen=True)
class Excitation:
    """Base class of the excitations: one particle moving at ``velocity`` (m/s) at t = 0.

    Attributes
    ----------
    velocity : float
        Initial velocity of the excited particle (m/s, towards the wall), > 0.
    name : str
        Label of the excitation in the result (``SimulationResult.kick``).
    particle : int
        Index of the excited particle (0 the striker, j bead j).
    prescribed : bool
        The particle keeps its velocity for the whole run (infinite mass: a piston).
    """

    velocity: float
    name: ClassVar[str] = ""
    particle: ClassVar[int] = -1
    prescribed: ClassVar[bool] = False

    def __post_init__(self):
        if type(self) is Excitation:
            raise TypeError("Excitation is a base class; use Striker or BeadKick")
        object.__setattr__(self, "velocity", _check_velocity(self.velocity, type(self).__name__))

    def check(self, chain) -> None:
        """Raise ValueError if this excitation cannot start ``chain``."""
        if self.particle > chain.n_beads:
            raise ValueError(
                f"{self!r} is not allowed on a chain of {chain.n_beads} beads; "
                f"it needs particle {self.particle}"
            )

    def initial_state(self, chain, static) -> tuple[np.ndarray, np.ndarray]:
        """Displacements (m) and velocities (m/s) at t = 0, shape (n+1,) each.

        Parameters
        ----------
        chain : Chain
        static : lwa.chain.StaticState
            The static equilibrium (:func:`lwa.chain.static_state`) the run starts from.
        """
        u = static.displacements.copy()
        v = np.zeros(chain.n_beads + 1)
        v[self.particle] = self.velocity
        return u, v


@dataclass(frozen=True)
class Striker(Excitation):
    """The striker (particle 0) hits bead 1 at ``velocity`` (m/s), from zero overlap.

    The paper's initial condition: the chain at rest in static equilibrium, the striker
    just touching bead 1.

    Parameters
    ----------
    velocity : float
        Impact velocity (m/s, towards the wall), > 0.

    Examples
    --------
    >>> from lwa.chain import Striker, hertz_chain, simulate
    >>> r = simulate(hertz_chain("steel", beads=10), Striker(1.0), t_end=5e-5)
    >>> r.kick, float(r.v[0, 0])
    ('striker', 1.0)
    """

    name: ClassVar[str] = "striker"
    particle: ClassVar[int] = 0

    def check(self, chain) -> None:
        """Refuse a chain without a striker (the message names :class:`BeadKick`)."""
        if not chain.has_striker:
            raise ValueError(
                f"{self!r} is not allowed: the chain has no striker; "
                f"use BeadKick({self.velocity!r}) to kick bead 1"
            )


@dataclass(frozen=True)
class BeadKick(Excitation):
    """Bead 1 starts at ``velocity`` (m/s); the striker, if any, stays at rest.

    Parameters
    ----------
    velocity : float
        Initial velocity of bead 1 (m/s, towards the wall), > 0.

    Examples
    --------
    >>> from lwa.chain import BeadKick, nondimensional_chain, simulate
    >>> r = simulate(nondimensional_chain([1.0, 0.5], beads=20), BeadKick(1.0), t_end=10.0)
    >>> r.kick, float(r.v[0, 1])
    ('bead1', 1.0)
    """

    name: ClassVar[str] = "bead1"
    particle: ClassVar[int] = 1


@dataclass(frozen=True)
class Piston(Excitation):
    """A piston of infinite mass (particle 0) pushes bead 1 at ``velocity`` for the whole run.

    The chain starts at rest in static equilibrium, the piston just touching bead 1; the
    piston is never accelerated (``u_0 = u_0(0) + V t``), and its work enters the energy
    balance (:mod:`lwa.chain.piston`). It needs the contact between particle 0 and bead 1,
    i.e. a chain built with a striker (whose mass the piston ignores). The run uses the
    Runge-Kutta integrator of :mod:`lwa.chain.dissipative` with any contact law.

    Parameters
    ----------
    velocity : float
        Piston velocity (m/s, or the chain's unit, towards the wall), > 0.

    Examples
    --------
    >>> from lwa.chain import Piston, nondimensional_chain, simulate
    >>> ch = nondimensional_chain(1.0, beads=20, k=1.5, striker_mass=1.0)
    >>> r = simulate(ch, Piston(0.1), damping="dashpot:gamma=0.1", t_end=40.0)
    >>> r.kick, bool(abs(r.u[-1, 0] - r.u[0, 0] - 0.1 * r.t[-1]) < 1e-12)
    ('piston', True)
    """

    name: ClassVar[str] = "piston"
    particle: ClassVar[int] = 0
    prescribed: ClassVar[bool] = True

    def check(self, chain) -> None:
        """Refuse a chain without a contact between particle 0 and bead 1."""
        if not chain.stiffness[0] > 0:
            raise ValueError(
                f"{self!r} is not allowed: the chain has no contact between particle 0 and "
                "bead 1 (stiffness[0] = 0), through which the piston pushes; build it with a "
                "striker (nondimensional_chain(..., striker_mass=1.0), hertz_chain(..., "
                "striker=...)), whose mass the piston ignores"
            )


def as_excitation(chain, excitation) -> Excitation:
    """The excitation of a run: ``excitation`` itself (checked against ``chain``) or, for a
    number > 0, ``Striker(excitation)`` on a chain with a striker.

    Raises
    ------
    ValueError
        For a number on a chain without a striker (the message names :class:`BeadKick`),
        a number that is not a finite velocity > 0, or an excitation the chain refuses.
    TypeError
        For anything else.
    """
    if isinstance(excitation, Excitation):
        excitation.check(chain)
        return excitation
    if isinstance(excitation, bool) or not isinstance(
        excitation, (int, float, np.integer, np.floating)
    ):
        raise TypeError(
            f"excitation={excitation!r} is not allowed; give Striker(velocity), "
            "BeadKick(velocity) or an impact velocity > 0 (m/s)"
        )
    if not (math.isfinite(excitation) and excitation > 0):
        raise ValueError(
            f"excitation={excitation!r} is not allowed; the impact velocity must be > 0 "
            "(m/s, towards the wall)"
        )
    if not chain.has_striker:
        raise ValueError(
            f"excitation={excitation!r} means Striker({excitation!r}) but the chain has no "
            f"striker; use BeadKick({excitation!r})"
        )
    return Striker(excitation)
