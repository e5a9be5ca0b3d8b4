"""Simulation results: :class:`SimulationResult`, saved and loaded as ``.npz`` with JSON metadata.

This module holds the result type and its file format, so that the integrator
(:mod:`lwa.chain.simulate`) and the readers import it one way (no cycle).

The archive holds the arrays ``t`` (s), ``u`` (m), ``v`` (m/s, if recorded),
``energy`` (J), ``contact_forces`` (N, column c = contact below particle c,
last column = wall), ``sensor_forces`` (N, dynamic F_m of beads 1..n) and
``static_forces`` (N), plus ``metadata``: a JSON string with every run
parameter in SI units, the chain description and the package version.

Examples
--------
>>> import tempfile, os
>>> from lwa.chain import hertz_chain, simulate
>>> from lwa.chain.io import save_result, load_result
>>> r = simulate(hertz_chain("steel", beads=5), 1.0)
>>> path = os.path.join(tempfile.mkdtemp(), "run.npz")
>>> save_result(r, path)
>>> load_result(path).chain.n_beads
5
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .lattice import Chain
from .statics import StaticState, contact_forces_numpy

__all__ = ["SimulationResult", "save_result", "load_result", "load_metadata", "package_version"]


def package_version() -> str:
    """Installed version of lwa: ``lwa.__version__`` (its one home)."""
    import lwa

    return lwa.__version__


@dataclass(eq=False)
class SimulationResult:
    """Result of :func:`lwa.chain.simulate`. Arrays have one row per sample.

    Attributes
    ----------
    chain : Chain
        The simulated chain.
    t : ndarray, shape (n_s,)
        Sample times (s), ``t[0] = 0`` is the initial state.
    u : ndarray, shape (n_s, n+1)
        Displacements (m, towards the wall, from the just-touching
        configuration); column 0 is the striker.
    v : ndarray, shape (n_s, n+1) or None
        Velocities (m/s); None if not recorded.
    energy : ndarray, shape (n_s,)
        Total energy E(t) (J) including the gravitational/precompression
        potential ``-sum f_j u_j``.
    energy_drift : float
        ``max_t |E(t) - E(0)| / E_scale`` over the samples, with ``E_scale`` the
        initial kinetic plus elastic energy (= E(0) without gravity).
    dt : float
        Time step (s).
    n_steps : int
        Number of time steps taken.
    method : str
        Integrator name.
    velocity : float
        Initial velocity (m/s) of the kicked particle.
    kick : str
        The excitation's name (:mod:`lwa.chain.excitations`): 'striker'
        (:class:`lwa.chain.Striker`) or 'bead1' (:class:`lwa.chain.BeadKick`).
    static : StaticState
        The static equilibrium the run started from.
    stopped_early : bool
        True if a stopping observer (:class:`lwa.chain.StopAtBead`) ended the run.
    wall_time : float
        Integration wall-clock time (s).
    particles : ndarray of int or None
        The particles whose columns ``u`` and ``v`` hold (``simulate(record=Record(beads=...))``,
        :mod:`lwa.chain.record`): column q is particle ``particles[q]``. None (the
        default): every particle, column p is particle p. With a subset, the per-contact
        and per-bead methods work where their particles were recorded (else a
        ValueError names the particle) and the whole-chain matrices are not available.
    streamed : lwa.chain.stream.StreamedPeaks or None
        The peaks of every bead measured during the run (``simulate(observers=[StreamPeaks()])``,
        :mod:`lwa.chain.stream`); None otherwise. Saved by :meth:`save`.
    """

    chain: Chain
    t: np.ndarray
    u: np.ndarray
    v: np.ndarray | None
    energy: np.ndarray
    energy_drift: float
    energy_scale: float
    dt: float
    n_steps: int
    method: str
    velocity: float
    kick: str
    static: StaticState
    stopped_early: bool = False
    wall_time: float = 0.0
    parameters: dict = field(default_factory=dict)
    particles: np.ndarray | None = None
    streamed: object = None
    contact_law: object = None
    drag: float = 0.0
    dissipated: np.ndarray | None = None
    dissipated_contacts: np.ndarray | None = None
    law_parameters: tuple | None = None

    @property
    def damped(self) -> bool:
        """Whether the run has a dissipative contact law or drag (``contact_law``, ``drag``):
        its contact forces are the total forces, which need the velocities."""
        return self.contact_law is not None

    @property
    def dissipated_fraction(self) -> float:
        """Energy dissipated by the end of the run over the initial energy (kinetic +
        elastic); 0 for an elastic run."""
        if self.dissipated is None or not self.energy_scale > 0:
            return 0.0
        return float(self.dissipated[-1] / self.energy_scale)

    @property
    def dissipated_J(self) -> float | None:
        """Energy dissipated by the end of the run (J); None for a non-dimensional chain."""
        if self.chain.units != "SI":
            return None
        return 0.0 if self.dissipated is None else float(self.dissipated[-1])

    def _total(self, c: int, d, lower_v):
        """Total force of contact c (the law's, after the clip) from overlaps d."""
        if self.v is None:
            raise ValueError(
                "the contact forces of a damped run need the velocities; simulate with "
                "Record(velocities=True)"
            )
        p1, p2 = self.law_parameters
        w = self.v[:, self._col(c)] - lower_v
        F, _ = self.contact_law.forces(
            d, w, self.chain.stiffness[c], self.chain.exponent, p1[c], p2[c]
        )
        return F, w

    @property
    def n_particles(self) -> int:
        """Particles of the chain (striker included): n + 1."""
        return self.chain.n_beads + 1

    def _col(self, p: int) -> int:
        """Column of ``u`` / ``v`` holding particle p (see ``particles``)."""
        if self.particles is None:
            return p
        q = int(np.searchsorted(self.particles, p))
        if q >= self.particles.size or self.particles[q] != p:
            raise ValueError(
                f"particle {p} was not recorded; recorded: {self.particles.tolist()} "
                "(simulate with the bead in Record(beads=...), or without it)"
            )
        return q

    @property
    def recorded_beads(self) -> np.ndarray:
        """Beads 1..n whose sensor force, rate and curvature the record holds (particles
        ``j-2 .. j+2`` inside the chain; all beads without ``particles``)."""
        n = self.chain.n_beads
        if self.particles is None:
            return np.arange(1, n + 1)
        have = set(self.particles.tolist())
        return np.array(
            [j for j in range(1, n + 1) if set(range(max(0, j - 2), min(n, j + 2) + 1)) <= have]
        )

    def _full(self, what: str) -> None:
        if self.particles is not None:
            raise ValueError(
                f"{what} needs every particle; this run recorded only "
                f"{self.particles.tolist()} (simulate without Record(beads=...))"
            )

    def plot(self, beads=None, ax=None, **kwargs):
        """Sensor forces of ``beads`` against time (:func:`lwa.plots.chain.plot_forces`).

        Returns what was drawn (the Axes and the data).
        """
        from ..plots.chain import plot_forces

        return plot_forces(self, beads, ax=ax, **kwargs)

    @cached_property
    def overlaps(self) -> np.ndarray:
        """Overlaps delta_c(t) of every contact (m), shape (n_s, n+1); column n is the wall."""
        self._full("overlaps")
        lower = np.concatenate([self.u[:, 1:], np.zeros((self.u.shape[0], 1))], axis=1)
        d = np.maximum(self.u - lower, 0.0)
        d[:, self.chain.stiffness == 0] = 0.0
        return d

    @cached_property
    def contact_forces(self) -> np.ndarray:
        """Contact forces F_c(t) (N), shape (n_s, n+1); column c is the contact below particle c.

        The paper's F_j (contact above bead j) is column j-1; column n is the wall force.
        """
        self._full("contact_forces")
        if self.damped:
            return np.stack([self.contact_force(c) for c in range(self.n_particles)], axis=1)
        return contact_forces_numpy(
            self.u, self.chain.stiffness, self.chain.exponent, self.chain.wall
        )

    def contact_force(self, c: int) -> np.ndarray:
        """Force F_c(t) (N) of one contact, shape (n_s,): column c of :attr:`contact_forces`,
        computed from two columns of ``u`` unless the full matrix is already cached (the
        values are identical), so per-bead measurements need O(n_s) memory, not O(n_s n)."""
        if "contact_forces" in self.__dict__:
            return self.contact_forces[:, c]
        n1 = self.n_particles
        if not 0 <= c < n1:
            raise ValueError(f"contact {c!r} is outside the chain; allowed: 0..{n1 - 1}")
        lower = self.u[:, self._col(c + 1)] if c < n1 - 1 else 0.0
        if self.damped:
            lower_v = self.v[:, self._col(c + 1)] if c < n1 - 1 and self.v is not None else 0.0
            return self._total(c, self.u[:, self._col(c)] - lower, lower_v)[0]
        d = np.maximum(self.u[:, self._col(c)] - lower, 0.0)
        return self.chain.stiffness[c] * d**self.chain.exponent

    @cached_property
    def largest_sensor_force(self) -> float:
        """Largest dynamic sensor force of any bead over the record (N), computed once
        (:func:`lwa.measure.sensors.largest_sensor_force`: the maximum of
        :meth:`sensor_forces` without the samples x beads matrix)."""
        from ..measure.primitives import largest_sensor_force

        return largest_sensor_force(self)

    @property
    def wall_force(self) -> np.ndarray:
        """Force on the wall F_{n+1}(t) (N), shape (n_s,); zeros without a wall."""
        return self.contact_force(self.n_particles - 1)

    def _check_bead(self, j) -> int:
        n = self.chain.n_beads
        if isinstance(j, bool) or not isinstance(j, (int, np.integer)) or not 1 <= j <= n:
            raise ValueError(f"bead {j!r} is outside the chain; allowed: 1..{n}")
        return int(j)

    def sensor_force(self, j: int, dynamic: bool = True) -> np.ndarray:
        """Force measured by a sensor inside bead j (N), shape (n_s,).

        ``F_m = (F_j + F_{j+1}) / 2`` in the paper's notation: the mean of the
        two contacts of bead j (columns j-1 and j here). With ``dynamic=True``
        its static value (from gravity/precompression) is subtracted. With a
        dissipative contact law these are the total contact forces (elastic + damping,
        after the clip at zero), as a gauge inside the bead would read them.
        """
        j = self._check_bead(j)
        f = 0.5 * (self.contact_force(j - 1) + self.contact_force(j))
        if dynamic:
            f = f - 0.5 * (self.static.forces[j - 1] + self.static.forces[j])
        return f

    def sensor_forces(self, beads=None, dynamic: bool = True) -> np.ndarray:
        """Sensor forces of several beads (N), shape (n_s, len(beads)); default all beads."""
        if beads is None:
            self._full("sensor_forces() of every bead")
        beads = range(1, self.chain.n_beads + 1) if beads is None else beads
        return np.stack([self.sensor_force(j, dynamic) for j in beads], axis=1)

    @cached_property
    def contact_force_rates(self) -> np.ndarray:
        """Time derivatives dF_c/dt (N/s) of the contact forces, shape (n_s, n+1).

        ``dF_c/dt = k A_c delta_c^(k-1) (v_c - v_{c+1})`` for a closed contact, 0 for an
        open one (``v_{n+1} = 0``: the wall); exact for the recorded state, so accurate to
        the integrator's order. With the forces it gives a cubic Hermite interpolant
        between samples: peak values to O(dt^4), peak times to O(dt^3) (a parabola
        through three samples: O(dt^2)); with :attr:`contact_force_curvatures` too, a
        quintic one reaches the integrator's order. Needs the velocities
        (``Record(velocities=...)``).

        Examples
        --------
        >>> from lwa.chain import hertz_chain, simulate
        >>> r = simulate(hertz_chain("steel", beads=5), 1.0, t_end=2e-5)
        >>> r.contact_force_rates.shape == r.u.shape
        True
        """
        if self.v is None:
            raise ValueError(
                "contact_force_rates need the velocities; simulate with Record(velocities=True)"
            )
        self._full("contact_force_rates")
        if self.damped:
            return np.stack([self.contact_force_rate(c) for c in range(self.n_particles)], 1)
        k = self.chain.exponent
        d = self.overlaps
        lower = np.concatenate([self.v[:, 1:], np.zeros((self.v.shape[0], 1))], axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            dk1 = np.where(d > 0, d ** (k - 1.0), 0.0)
        return k * self.chain.stiffness * dk1 * (self.v - lower)

    @cached_property
    def contact_force_curvatures(self) -> np.ndarray:
        """Second time derivatives d^2F_c/dt^2 (N/s^2), shape (n_s, n+1).

        ``k A_c [(k-1) delta^(k-2) w^2 + delta^(k-1) (a_c - a_{c+1})]`` with the relative
        velocity ``w = v_c - v_{c+1}`` and the accelerations ``a`` of the recorded
        positions (eq. (motion)); 0 for an open contact. With the forces and
        :attr:`contact_force_rates` it gives a quintic Hermite interpolant between
        samples whose peak time is accurate to O(dt^5) (the cubic one: O(dt^3)), so the
        integrator's order is the limit. Needs the velocities.
        """
        if self.damped:
            raise ValueError(
                "contact_force_curvatures are not available for a damped run (the rates are)"
            )
        R = self.contact_force_rates  # checks the velocities
        ch = self.chain
        k, A = ch.exponent, ch.stiffness
        F = self.contact_forces
        acc = ch.external_forces - F
        acc[:, 1:] += F[:, :-1]
        acc /= ch.masses
        zeros = np.zeros((self.v.shape[0], 1))
        w = self.v - np.concatenate([self.v[:, 1:], zeros], axis=1)
        da = acc - np.concatenate([acc[:, 1:], zeros], axis=1)
        d = self.overlaps
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(
                d > 0, k * A * ((k - 1) * d ** (k - 2.0) * w * w + d ** (k - 1.0) * da), 0.0
            )
        del R
        return out

    def _column_overlap(self, c: int) -> np.ndarray:
        """Overlap delta_c(t) of one contact (m), shape (n_s,): column c of :attr:`overlaps`."""
        n1 = self.n_particles
        if not 0 <= c < n1:
            raise ValueError(f"contact {c!r} is outside the chain; allowed: 0..{n1 - 1}")
        lower = self.u[:, self._col(c + 1)] if c < n1 - 1 else 0.0
        d = np.maximum(self.u[:, self._col(c)] - lower, 0.0)
        if self.chain.stiffness[c] == 0:
            d[:] = 0.0
        return d

    def _acceleration(self, p: int) -> np.ndarray:
        """Acceleration of particle p (m/s^2) at the samples, eq. (motion); 0 for the wall."""
        if p >= self.n_particles:
            return np.zeros(self.u.shape[0])
        ch = self.chain
        acc = ch.external_forces[p] - self.contact_force(p)
        if p > 0:
            acc += self.contact_force(p - 1)
        if self.drag:
            acc = acc - self.drag * self.v[:, self._col(p)]
        return acc / ch.masses[p]

    def contact_force_rate(self, c: int) -> np.ndarray:
        """dF_c/dt (N/s) of one contact, shape (n_s,): column c of
        :attr:`contact_force_rates`, from three columns of ``u`` and ``v`` (O(n_s) memory)
        unless the full matrix is already cached (the values are identical)."""
        if "contact_force_rates" in self.__dict__:
            return self.contact_force_rates[:, c]
        if self.v is None:
            raise ValueError(
                "contact_force_rates need the velocities; simulate with Record(velocities=True)"
            )
        k = self.chain.exponent
        if self.damped:
            n1 = self.n_particles
            lu = self.u[:, self._col(c + 1)] if c < n1 - 1 else 0.0
            lv = self.v[:, self._col(c + 1)] if c < n1 - 1 else 0.0
            d = self.u[:, self._col(c)] - lu
            w = self.v[:, self._col(c)] - lv
            dw = self._acceleration(c) - self._acceleration(c + 1)
            p1, p2 = self.law_parameters
            return self.contact_law.force_rates(d, w, dw, self.chain.stiffness[c], k, p1[c], p2[c])
        d = self._column_overlap(c)
        lower = self.v[:, self._col(c + 1)] if c < self.n_particles - 1 else 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            dk1 = np.where(d > 0, d ** (k - 1.0), 0.0)
        return k * self.chain.stiffness[c] * dk1 * (self.v[:, self._col(c)] - lower)

    def contact_force_curvature(self, c: int) -> np.ndarray:
        """d^2F_c/dt^2 (N/s^2) of one contact, shape (n_s,): column c of
        :attr:`contact_force_curvatures` (same formula), from the columns ``c-1..c+2`` of
        ``u`` and ``v`` (O(n_s) memory) unless the full matrix is already cached."""
        if "contact_force_curvatures" in self.__dict__:
            return self.contact_force_curvatures[:, c]
        if self.v is None:
            raise ValueError(
                "contact_force_rates need the velocities; simulate with Record(velocities=True)"
            )
        ch = self.chain
        k, A = ch.exponent, ch.stiffness[c]
        d = self._column_overlap(c)
        n1 = self.n_particles
        w = self.v[:, self._col(c)] - (self.v[:, self._col(c + 1)] if c < n1 - 1 else 0.0)
        da = self._acceleration(c) - self._acceleration(c + 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(
                d > 0, k * A * ((k - 1) * d ** (k - 2.0) * w * w + d ** (k - 1.0) * da), 0.0
            )

    def sensor_force_curvature(self, j: int) -> np.ndarray:
        """d^2F_m/dt^2 (N/s^2) of the sensor force of bead j, shape (n_s,) (O(n_s) memory)."""
        j = self._check_bead(j)
        return 0.5 * (self.contact_force_curvature(j - 1) + self.contact_force_curvature(j))

    def sensor_force_rate(self, j: int) -> np.ndarray:
        """dF_m/dt (N/s) of the sensor force of bead j (:meth:`sensor_force`), shape (n_s,)."""
        j = self._check_bead(j)
        return 0.5 * (self.contact_force_rate(j - 1) + self.contact_force_rate(j))

    def sensor_force_data(self, j: int, *, derivatives: bool | None = None):
        """The dynamic sensor force of bead j with its derivatives, for measurements.

        Parameters
        ----------
        j : int
            Bead 1..n.
        derivatives : bool, optional
            Include dF_m/dt and d^2F_m/dt^2 (default: if the velocities were recorded).

        Returns
        -------
        y, dy, d2y : ndarray (N, N/s, N/s^2), shape (n_s,)
            ``dy`` and ``d2y`` are None without derivatives. ``d2y`` is NaN at samples
            where one of the bead's two contacts is open: the force is not smooth at
            zero overlap, so the interval is interpolated to lower order there
            (:mod:`lwa.measure.primitives`, "Interpolants").
        """
        j = self._check_bead(j)
        y = self.sensor_force(j)
        if derivatives is None:
            derivatives = self.v is not None
        if not derivatives:
            return y, None, None
        dy = self.sensor_force_rate(j)
        if self.damped:  # cubic Hermite: the total force's second derivative is not kept
            return y, dy, None
        d2y = self.sensor_force_curvature(j)
        A = self.chain.stiffness
        opened = np.zeros(y.shape, dtype=bool)
        for c in (j - 1, j):
            if A[c] > 0:
                opened |= ~(self._column_overlap(c) > 0)
        d2y[opened] = np.nan
        return y, dy, d2y

    def contact_forces_at(self, time: float, *, interpolate: bool = True) -> np.ndarray:
        """Contact forces F_c (N) of every contact at ``time`` (s), shape (n+1,).

        Without velocities or with ``interpolate=False``, at the sample nearest ``time``.
        Otherwise, the quintic Hermite
        interpolant in time of each contact force between the two samples around
        ``time`` (values, rates and curvatures from the recorded state; cubic for a
        contact open at either sample), accurate to the integrator's order, so a spatial
        profile is taken at the requested instant, not at the nearest sample.
        """
        self._full("contact_forces_at")
        t = self.t
        if not (t[0] <= time <= t[-1]):
            raise ValueError(f"time={time!r} is outside the record [{t[0]}, {t[-1]}] s")
        if self.v is None or t.size < 2 or not interpolate:
            i = int(np.argmin(np.abs(t - time)))
            return contact_forces_numpy(
                self.u[i : i + 1], self.chain.stiffness, self.chain.exponent, self.chain.wall
            )[0]
        i = min(int(np.searchsorted(t, time, side="right")) - 1, t.size - 2)
        if self.damped:  # cubic Hermite of the total forces (values and rates)
            sl = slice(i, i + 2)
            F = np.stack([self.contact_force(c)[sl] for c in range(self.n_particles)], 1)
            R = np.stack([self.contact_force_rate(c)[sl] for c in range(self.n_particles)], 1)
            h = float(t[i + 1] - t[i])
            coef = _hermite(h, F[0], F[1], R[0], R[1], None, None, False)
            return np.polynomial.polynomial.polyval((time - float(t[i])) / h, coef)
        rows = SimulationResult(
            chain=self.chain,
            t=t[i : i + 2],
            u=self.u[i : i + 2],
            v=self.v[i : i + 2],
            energy=self.energy[i : i + 2],
            energy_drift=self.energy_drift,
            energy_scale=self.energy_scale,
            dt=self.dt,
            n_steps=self.n_steps,
            method=self.method,
            velocity=self.velocity,
            kick=self.kick,
            static=self.static,
        )
        F, R, C = rows.contact_forces, rows.contact_force_rates, rows.contact_force_curvatures
        smooth = np.all(rows.overlaps > 0, axis=0)  # closed at both samples: quintic
        h = float(t[i + 1] - t[i])
        s = (time - float(t[i])) / h
        P = np.polynomial.polynomial
        quintic = P.polyval(s, _hermite(h, F[0], F[1], R[0], R[1], C[0], C[1], True))
        cubic = P.polyval(s, _hermite(h, F[0], F[1], R[0], R[1], None, None, False))
        return np.where(smooth, quintic, cubic)

    def sensor_forces_at(
        self, time: float, dynamic: bool = True, *, interpolate: bool = True
    ) -> np.ndarray:
        """Sensor forces F_m (N) of beads 1..n at ``time`` (s), shape (n,)
        (:meth:`contact_forces_at`; the static values removed if ``dynamic``)."""
        F = self.contact_forces_at(time, interpolate=interpolate)
        f = 0.5 * (F[:-1] + F[1:])
        if dynamic:
            f = f - 0.5 * (self.static.forces[:-1] + self.static.forces[1:])
        return f

    @property
    def n_samples(self) -> int:
        """Number of recorded samples (initial state included)."""
        return self.t.size

    @property
    def metadata(self) -> dict:
        """Every run parameter (SI units), the chain, and the package version."""
        return {
            "package": "lwa",
            "version": package_version(),
            "chain": self.chain.to_dict(),
            "velocity_m_per_s": self.velocity,
            "kick": self.kick,
            "method": self.method,
            "dt_s": self.dt,
            "n_steps": self.n_steps,
            "n_samples": self.n_samples,
            "energy_drift": self.energy_drift,
            "energy_scale_J": self.energy_scale,
            "stopped_early": self.stopped_early,
            "wall_time_s": self.wall_time,
            "parameters": self.parameters,
            "particles": None if self.particles is None else self.particles.tolist(),
            "contact_law": None if self.contact_law is None else self.contact_law.to_dict(),
            "drag_kg_per_s": self.drag,
            "dissipated_fraction": self.dissipated_fraction,
            "dissipated_J": self.dissipated_J,
            "streamed": None
            if self.streamed is None
            else {
                "reflection_time_s": self.streamed.reflection_time,
                "largest_sensor_force_N": self.streamed.largest_sensor_force,
                "fraction": self.streamed.fraction,
            },
        }

    def save(self, path) -> None:
        """Save to ``.npz`` (see :func:`lwa.chain.io.save_result`)."""
        save_result(self, path)


def _hermite(h, y0, y1, m0, m1, c0, c1, quintic):
    from ..measure.primitives import hermite_coefficients

    if quintic:
        return hermite_coefficients(h, y0, y1, m0, m1, c0, c1)
    return hermite_coefficients(h, y0, y1, m0, m1)


def save_result(result, path) -> None:
    """Write ``result`` (a SimulationResult) to ``path`` (.npz, compressed).

    A record of some particles only (``particles``) has no ``contact_forces`` and
    ``sensor_forces`` arrays; its metadata lists the particles. Streamed peaks
    (``streamed``) are stored as ``streamed_times`` (s), ``streamed_forces`` (N),
    ``streamed_index`` and ``streamed_overflowed``, their scalars in the metadata.
    """
    full = result.particles is None
    arrays = {
        "t": result.t,
        "u": result.u,
        "energy": result.energy,
        "static_forces": result.static.forces,
        "static_displacements": result.static.displacements,
        "static_overlaps": result.static.overlaps,
    }
    if full:
        arrays["contact_forces"] = result.contact_forces
        arrays["sensor_forces"] = result.sensor_forces()
    if result.v is not None:
        arrays["v"] = result.v
    if result.dissipated is not None:
        arrays["dissipated"] = result.dissipated
        arrays["dissipated_contacts"] = result.dissipated_contacts
    sp = result.streamed
    if sp is not None:
        arrays["streamed_times"] = sp.times
        arrays["streamed_forces"] = sp.forces
        arrays["streamed_index"] = sp.index
        arrays["streamed_overflowed"] = sp.overflowed
    meta = json.dumps(result.metadata, default=float)
    np.savez_compressed(path, metadata=np.array(meta), **arrays)


def load_metadata(path) -> dict:
    """The JSON metadata of a saved run."""
    with np.load(path, allow_pickle=False) as z:
        return json.loads(str(z["metadata"]))


def load_result(path):
    """Rebuild a :class:`lwa.chain.SimulationResult` from a saved ``.npz``."""
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z["metadata"]))
        st = StaticState(z["static_displacements"], z["static_overlaps"], z["static_forces"])
        streamed = None
        if meta.get("streamed") is not None:
            from .stream import StreamedPeaks

            sm = meta["streamed"]
            streamed = StreamedPeaks(
                beads=np.arange(1, z["streamed_times"].size + 1),
                times=z["streamed_times"],
                forces=z["streamed_forces"],
                index=z["streamed_index"],
                reflection_time=float(sm["reflection_time_s"]),
                largest_sensor_force=float(sm["largest_sensor_force_N"]),
                overflowed=z["streamed_overflowed"],
                fraction=float(sm["fraction"]),
            )
        chain = Chain.from_dict(meta["chain"])
        law = params = None
        if meta.get("contact_law") is not None:
            from .contacts import contact_law

            cl = meta["contact_law"]
            law = contact_law(cl["law"], **cl["parameters"], materials=cl["per_material"])
            params = law.contact_parameters(chain, meta["velocity_m_per_s"])[:2]
        return SimulationResult(
            contact_law=law,
            law_parameters=params,
            drag=meta.get("drag_kg_per_s", 0.0),
            dissipated=z["dissipated"] if "dissipated" in z.files else None,
            dissipated_contacts=(
                z["dissipated_contacts"] if "dissipated_contacts" in z.files else None
            ),
            chain=chain,
            t=z["t"],
            u=z["u"],
            v=z["v"] if "v" in z.files else None,
            energy=z["energy"],
            energy_drift=meta["energy_drift"],
            energy_scale=meta["energy_scale_J"],
            dt=meta["dt_s"],
            n_steps=meta["n_steps"],
            method=meta["method"],
            velocity=meta["velocity_m_per_s"],
            kick=meta["kick"],
            static=st,
            stopped_early=meta["stopped_early"],
            wall_time=meta["wall_time_s"],
            parameters=meta["parameters"],
            particles=(
                None if meta.get("particles") is None else np.array(meta["particles"], np.int64)
            ),
            streamed=streamed,
        )
