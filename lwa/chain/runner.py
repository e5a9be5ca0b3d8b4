"""The recording loop over one chain's constants: :func:`make_block_runner`.

A factory in the shape of py-pde's steppers: it packs a chain's constants (masses,
stiffnesses, external forces, exponent, method coefficients, event settings) once into the
tuples the compiled kernels take (:mod:`lwa.chain.kernels`, docs/integrators.md) and
returns a :class:`BlockRunner`, which :func:`lwa.chain.simulate` calls for each block of
samples. The kernels stay compiled functions with a disk cache (numba ``cache=True``),
specialised by the types of their arguments only, so a new chain or exponent compiles
nothing.
"""

from __future__ import annotations

import numpy as np

from .kernels import run_block_columns
from .methods import law_kind, method_coefficients
from .stream import run_block_stream

__all__ = ["BlockRunner", "event_arrays", "make_block_runner"]


def event_arrays(n1: int) -> tuple:
    """Fresh event bookkeeping ``(sgn, pending, plist, state)`` for ``n1`` particles.

    ``state`` counts ``[n_pending, refined_steps, windows, refined_bead_substeps]``
    (see :func:`lwa.chain.kernels.refine_step`).
    """
    return (
        np.zeros(n1, dtype=np.bool_),
        np.zeros(n1, dtype=np.int64),
        np.zeros(n1, dtype=np.int64),
        np.zeros(4, dtype=np.int64),
    )


class BlockRunner:
    """Recording steps over one chain's constants, built by :func:`make_block_runner`.

    Calling it, ``runner(u, v, a, h, n_samples, every, out, i0)``, advances the state
    ``u, v, a`` (synchronised on entry and exit, see :func:`lwa.chain.kernels.advance`) by
    ``n_samples`` blocks of ``every`` steps of size ``h`` (s) and records after each block
    into ``out = (out_u, out_v, out_E)`` at rows ``i0, i0 + 1, ...``
    (:func:`lwa.chain.kernels.run_block_columns`; with an observer
    :func:`lwa.chain.stream.run_block_stream`). ``events`` is the event
    bookkeeping it shares with other runners of the same run (:func:`event_arrays`).
    """

    __slots__ = ("chain", "law", "scheme", "events", "config", "columns", "observer")

    def __init__(self, chain, law, scheme, events, config, columns, observer):
        self.chain = chain
        self.law = law
        self.scheme = scheme
        self.events = events
        self.config = config
        self.columns = columns
        self.observer = observer

    def __call__(self, u, v, a, h, n_samples, every, out, i0) -> None:
        st = (u, v, a)
        cols = np.arange(u.size) if self.columns is None else self.columns
        rec = (cols, out[0], out[1], out[2])
        args = (st, self.chain, self.law, self.scheme, float(h), int(n_samples), int(every))
        if self.observer is None:
            run_block_columns(*args, rec, int(i0), self.events, self.config)
        else:
            whole, obs = self.observer
            run_block_stream(*args, rec, int(i0), self.events, self.config, whole, obs)


def make_block_runner(
    masses,
    stiffness,
    external_forces,
    k: float,
    method: str,
    *,
    refine: int = 1,
    event_speed: float = 0.0,
    lookahead: int = 2,
    tail: int = 2,
    margin: int = 0,
    events: tuple | None = None,
    columns=None,
    observer=None,
) -> BlockRunner:
    """Build the compiled recording loop over one chain's constants.

    Parameters
    ----------
    masses, stiffness, external_forces : array_like, shape (n+1,)
        Particle masses (kg, striker first), contact stiffnesses ``A_c`` (N/m^k, contact
        c below particle c, the last one the wall's; 0 for no contact) and constant
        external forces (N, weight and precompression).
    k : float
        Contact exponent (``F = A max(delta, 0)^k``).
    method : {"bm4", "yoshida4", "verlet"}
        The integrator (:func:`lwa.chain.methods.method_coefficients`).
    refine : int
        Event refinement (substeps of a refined step; 1: off), see :func:`refine_step`.
    event_speed : float
        Smallest relative speed of an event (m/s).
    lookahead, tail : int
        Steps refined ahead of a predicted and after an actual event.
    margin : int
        Beads refined on each side of an event contact (0: ``passes + 1``).
    events : tuple, optional
        Event bookkeeping shared with another runner (:func:`event_arrays`); default new.
    columns : array_like of int, optional
        The particles recorded (default every one).
    observer : tuple, optional
        ``((u_whole, v_whole), obs)`` of :func:`lwa.chain.stream.run_block_stream`: a
        streaming observer updated after every recorded sample.

    Returns
    -------
    BlockRunner

    Examples
    --------
    >>> import numpy as np
    >>> from lwa.chain.kernels import accelerations, law_kind
    >>> from lwa.chain.runner import make_block_runner
    >>> m, A, f = np.ones(3), np.array([1.0, 1.0, 0.0]), np.zeros(3)
    >>> run = make_block_runner(m, A, f, 1.5, "bm4")
    >>> u, v = np.zeros(3), np.array([1.0, 0.0, 0.0])
    >>> a = accelerations(u, A, 1.5, law_kind(1.5), 1 / m, f)
    >>> out = (np.empty((2, 3)), np.empty((2, 3)), np.empty(2))
    >>> run(u, v, a, 1e-3, 2, 10, out, 0)
    >>> bool(abs(out[2][1] - 0.5) < 1e-9)  # the energy, m v^2 / 2
    True
    """
    m = np.ascontiguousarray(masses, dtype=float)
    A = np.ascontiguousarray(stiffness, dtype=float)
    fext = np.ascontiguousarray(external_forces, dtype=float)
    kf = float(k)
    chain = (m, A, 1.0 / m, fext)
    law = (kf, law_kind(kf))
    scheme = method_coefficients(method)
    if events is None:
        events = event_arrays(m.size)
    config = (int(refine), float(event_speed), int(lookahead), int(tail), int(margin))
    cols = None if columns is None else np.ascontiguousarray(columns, dtype=np.int64)
    return BlockRunner(chain, law, scheme, events, config, cols, observer)
