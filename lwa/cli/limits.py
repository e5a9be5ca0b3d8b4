"""Up-front checks of the ``lwa`` command: writable outputs, resource estimates, Hertz range.

Everything here runs *before* any work starts, so a run that cannot finish, or whose result
cannot be written, ends at once with one line (:class:`~lwa.cli.parsers.CLIError`, exit 2).

Resource estimates
------------------
The cost of a chain run is ``bead-steps = n_steps x (n + 1)`` (one force evaluation per
particle per step), with ``n_steps = t_end / dt`` from the library's own automatic ``dt``
and default duration; the memory is the chain's arrays (about :data:`BYTES_PER_BEAD` per
bead) plus the recorded samples (``samples x (n + 1) x 8`` bytes per recorded array, times
:data:`POSTPROCESS_COPIES` for the force arrays derived from them). Refused beyond
``--max-bead-steps`` (default :data:`MAX_BEAD_STEPS`) or ``--max-memory`` (GB, default
:data:`MAX_MEMORY_GB`); the message gives the estimate and the option that lifts the limit.
Times are quoted at :data:`BEAD_STEPS_PER_S` (where that rate comes from:
docs/measured_constants.md).

Hertz range
-----------
The estimated largest overlap of contact c is an upper bound from energy conservation: the
static overlap (gravity, precompression; :func:`lwa.chain.statics.static_state`) plus
the overlap that stores the whole kinetic energy of the kicked particle in that contact,
``A_c delta^(k+1) / (k+1) = m v^2 / 2``. It scales as ``v^(2/(k+1))`` (``v^(4/5)`` for
Hertz), like the Nesterenko solitary wave's overlap, and exceeds the two-body Hertz impact
overlap of the striker by ``2^(1/(k+1))`` (1.32) for equal masses. (Without gravity it
is a strict bound; with it, the work of gravity during the pulse is neglected.) Checked
against simulations: 4.47e-5 m against 3.29e-5 m reached (steel:PTFE 1:1, 38 beads,
1.37 m/s; the PTFE contacts, 1.4 % of the radius), 2.15e-4 m against 1.63e-4 m at 10 m/s.
A warning is printed when ``delta / R > WARN_OVERLAP`` (5 %: the contact radius
``a = sqrt(R delta / 2)`` of equal spheres is then R/6, while Hertz's law assumes
``a << R``), and the run is refused when ``delta / R > 1``.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
import threading
import time

from .parsers import CLIError

__all__ = [
    "MAX_BEAD_STEPS",
    "MAX_MEMORY_GB",
    "BEAD_STEPS_PER_S",
    "BYTES_PER_BEAD",
    "WARN_OVERLAP",
    "check_output_file",
    "check_output_dir",
    "check_resources",
    "hertz_overlap",
    "format_bytes",
    "format_seconds",
    "TIME_BUDGET_S",
    "time_budget",
]

#: Default limit on n_steps x (n + 1) of one command (about 8 min at BEAD_STEPS_PER_S).
MAX_BEAD_STEPS = 1e10
#: Default limit on the estimated memory, GB.
MAX_MEMORY_GB = 2.0
#: Throughput used for the time estimates, bead-steps per second and core.
BEAD_STEPS_PER_S = 2e7
#: Memory of a chain per bead, bytes (parameters, state, forces, names), an upper estimate.
BYTES_PER_BEAD = 200
#: Arrays of the record's size built when measuring (overlaps, forces, dynamic forces).
POSTPROCESS_COPIES = 3
#: Overlap / radius above which the Hertz range warning is printed: the contact radius
#: a = sqrt(R delta / 2) of two equal spheres is then R/6 (Hertz assumes a << R).
WARN_OVERLAP = 0.05


#: Default time budget of a derivation a command starts (exact SymPy work), seconds.
TIME_BUDGET_S = 120.0


class _OverBudget(BaseException):
    """Raised by the alarm inside the budgeted block (a BaseException, so that no
    ``except Exception`` of the library swallows it)."""


@contextlib.contextmanager
def time_budget(seconds: float | None, what: str, hint: str):
    """Run the block for at most ``seconds`` (wall clock), else a one-line CLIError.

    The message names ``what`` ran out of time and ``hint`` (what to change, e.g. the
    option that raises the budget). Uses ``SIGALRM``: active in the main thread of a
    POSIX process; elsewhere (or for ``seconds=None``) the block runs unbounded. Pure
    Python work (SymPy) is interrupted between bytecodes.

    Examples
    --------
    >>> with time_budget(5, "the derivation", "raise --time-budget"):
    ...     pass
    """
    usable = (
        seconds is not None
        and hasattr(signal, "SIGALRM")
        and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return

    def _alarm(signum, frame):
        # fire again shortly, in case this one lands where exceptions are ignored (a
        # __del__ or a weakref callback) and is swallowed
        signal.setitimer(signal.ITIMER_REAL, 0.05)
        raise _OverBudget

    start = time.monotonic()
    outer, _ = signal.getitimer(signal.ITIMER_REAL)  # an enclosing budget's time left
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, min(float(seconds), outer) if outer else float(seconds))
    try:
        yield
    except _OverBudget:
        signal.setitimer(signal.ITIMER_REAL, 0)
        raise CLIError(
            f"{what} did not finish within its time budget of {format_seconds(seconds)}; {hint}"
        ) from None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer:  # re-arm the enclosing budget with what is left of it
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.monotonic() - start), 1e-3))


def format_bytes(n: float) -> str:
    """``1.5e9`` -> ``'1.5 GB'``."""
    for unit, f in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n >= f:
            return f"{n / f:.3g} {unit}"
    return f"{n:.0f} B"


def format_seconds(s: float) -> str:
    """``7200`` -> ``'2 h'``."""
    for unit, f in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if s >= f:
            return f"{s / f:.3g} {unit}"
    return f"{s:.2g} s"


def check_output_file(path: str | None, option: str, suffixes: tuple[str, ...]) -> None:
    """An output file: the right suffix, an existing writable folder, not a folder itself.

    Examples
    --------
    >>> check_output_file("run.txt", "-o", (".npz",))
    Traceback (most recent call last):
    ...
    lwa.cli.parsers.CLIError: -o='run.txt' is not allowed; the file name must end in .npz
    """
    if path is None:
        return
    if not path.lower().endswith(suffixes):
        allowed = suffixes[0] if len(suffixes) == 1 else ", ".join(suffixes[:-1])
        allowed += f" or {suffixes[-1]}" if len(suffixes) > 1 else ""
        raise CLIError(f"{option}={path!r} is not allowed; the file name must end in {allowed}")
    if os.path.isdir(path):
        raise CLIError(f"{option}={path!r} is not allowed; it is a folder, give a file name")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise CLIError(f"{option}={path!r}: cannot write, the folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise CLIError(f"{option}={path!r}: cannot write, permission denied")


def check_output_dir(path: str, option: str) -> None:
    """An output folder: existing and writable, or creatable (its nearest existing parent
    is a writable folder)."""
    p = os.path.abspath(path)
    if os.path.exists(p) and not os.path.isdir(p):
        raise CLIError(f"{option}={path!r} is not allowed; it exists and is not a folder")
    probe = p
    while not os.path.exists(probe):
        probe = os.path.dirname(probe)
    if not os.path.isdir(probe):
        raise CLIError(f"{option}={path!r}: cannot create the folder, {probe!r} is a file")
    if not os.access(probe, os.W_OK):
        raise CLIError(f"{option}={path!r}: cannot write in {probe!r}, permission denied")


def check_resources(
    bead_steps: float,
    memory_bytes: float,
    *,
    max_bead_steps: float,
    max_memory_gb: float,
    what: str,
) -> None:
    """Refuse a run whose estimate exceeds a limit (one line, the estimate and the option).

    Examples
    --------
    >>> check_resources(1e9, 1e6, max_bead_steps=1e10, max_memory_gb=2, what="the run")
    >>> check_resources(2e11, 1e6, max_bead_steps=1e10, max_memory_gb=2, what="the run")
    Traceback (most recent call last):
    ...
    lwa.cli.parsers.CLIError: the run needs about 2e+11 bead-steps (n_steps x particles), \
about 2.78 h at 2e+07 bead-steps/s; the limit is --max-bead-steps=1e+10 (raise it to run anyway)
    """
    if not (bead_steps <= max_bead_steps):
        raise CLIError(
            f"{what} needs about {bead_steps:.3g} bead-steps (n_steps x particles), about "
            f"{format_seconds(bead_steps / BEAD_STEPS_PER_S)} at {BEAD_STEPS_PER_S:.3g} "
            f"bead-steps/s; the limit is --max-bead-steps={max_bead_steps:.3g} "
            "(raise it to run anyway)"
        )
    if not (memory_bytes <= max_memory_gb * 1e9):
        raise CLIError(
            f"{what} needs about {format_bytes(memory_bytes)} of memory; the limit is "
            f"--max-memory={max_memory_gb:g} (GB; raise it to run anyway)"
        )


def hertz_overlap(chain, excitation) -> tuple[float, float, int]:
    """Upper estimate of the largest overlap (m), its ratio to the smaller radius, the contact.

    For each contact c: the static overlap plus the overlap that would store the whole
    kinetic energy ``E = m v^2 / 2`` of the kicked particle in that one contact,
    ``A_c delta^(k+1) / (k+1) = E`` (energy conservation bounds every dynamic overlap by
    it). Contacts with zero stiffness are skipped. ``excitation``: an
    :class:`lwa.chain.Excitation` or an impact velocity > 0 (m/s) of the striker.

    Examples
    --------
    >>> from lwa.chain import hertz_chain
    >>> d, ratio, c = hertz_overlap(hertz_chain("steel", beads=10), 1.0)
    >>> 1e-6 < d < 1e-4, ratio < 0.01
    (True, True)
    """
    import numpy as np

    from ..chain.excitations import as_excitation
    from ..chain.statics import static_state

    exc = as_excitation(chain, excitation)
    i, velocity = exc.particle, exc.velocity
    energy = 0.5 * float(chain.masses[i]) * velocity * velocity
    k = chain.exponent
    A = np.asarray(chain.stiffness, float)
    ok = A > 0
    delta = np.zeros_like(A)
    static = np.asarray(static_state(chain).overlaps, float)
    delta[ok] = ((k + 1) * energy / A[ok]) ** (1.0 / (k + 1)) + np.maximum(static[ok], 0.0)
    r = np.asarray(chain.radii, float)
    rmin = np.minimum(r, np.concatenate([r[1:], r[-1:]]))  # the wall: the last bead's radius
    ratio = np.where(ok & (rmin > 0), delta / np.where(rmin > 0, rmin, 1.0), 0.0)
    c = int(np.argmax(ratio))
    return float(delta[c]), float(ratio[c]), c


def finite_option(value, option: str, what: str, *, minimum=None, strict=False):
    """A float option that must be finite (and >= or > minimum); None passes through."""
    if value is None:
        return None
    ok = math.isfinite(value) and (
        minimum is None or (value > minimum if strict else value >= minimum)
    )
    if not ok:
        raise CLIError(f"{option}={value!r} is not allowed; {what}")
    return value
