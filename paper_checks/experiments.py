"""The paper's experimental numbers against a dissipative chain fitted once.

The paper's model (eq. (motion)) is elastic; its experiments are slower. Here one
dissipative contact law with **one parameter for every material** is fitted on **one
declared chain** and then predicts every other chain's experimental numbers; it is never
fitted per chain.

* Fit chain (:data:`FIT_CHAIN`): the 1:1 steel:PTFE chain of Sec. 1:1 Dimers (38 beads,
  steel striker at 1.37 m/s, gravity and wall, sensors 13/24) and its experimental speed
  127.8 m/s (:data:`FIT_TARGET`).
* Primary model (:data:`PRIMARY`), declared before the predictions were looked at: the
  viscoelastic (Kuwabara–Kono) law ``viscoelastic:tau=T`` with one ``tau`` for every
  material.
* Alternative (:data:`ALTERNATIVE`, reported in the sensitivity, not as the verdict): the
  same coefficient of restitution for every pair, ``restitution:e=E`` (a Hunt–Crossley
  law calibrated at the striker's impact velocity of each chain).
* Fit: :func:`scipy.optimize.brentq` on the logarithm of the parameter, of the simulated
  time-of-flight speed at the fit chain's sensors minus the target, inside a bracket
  stated in :data:`BRACKETS`. The speed is not monotone in either parameter (a scan of
  the fit chain: tau = 1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 1.5e-4, 3e-4, 5e-4, 1e-3 s give
  158, 154, 154, 141, 129, 125, 121, 140, 285 m/s; e = 0.5, 0.2, 0.1, 0.07, 0.05, 0.04,
  0.03, 0.02, 0.01, 0.005 give 160, 158, 133, 131, 129, 126, 120, 118, 120, 138 m/s), so
  the rule is stated: the **least dissipative** value that reaches the target, i.e. the
  first crossing coming from the elastic side, which the brackets enclose. The fit is
  done once per run and cached on the :class:`~paper_checks.context.Context`
  (:func:`fitted`).
* Uncertainty: the paper gives no error bar for 127.8 m/s, so the fit reports a
  **sensitivity**, not a statistical error: the parameter values that would give the
  target +-2 % (:data:`TARGET_BAND`), from the local slope ``d ln V / d ln p`` at the
  root (two more integrations at ``p e^{+-0.05}``), linearised.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

__all__ = [
    "FIT_CHAIN",
    "FIT_TARGET",
    "TARGET_BAND",
    "PRIMARY",
    "ALTERNATIVE",
    "BRACKETS",
    "Fit",
    "law_text",
    "fit_model",
    "fitted",
    "predict",
]

#: The declared fit chain: (materials, cell, beads, striker, velocity m/s, sensors).
FIT_CHAIN = ("steel:ptfe", "1:1", 38, "steel", 1.37, (13, 24))
#: Its experimental speed (m/s), Sec. 1:1 Dimers.
FIT_TARGET = 127.8
#: Relative band on the target for the sensitivity of the fitted value.
TARGET_BAND = 0.02
#: The model of the verdicts and the alternative of the sensitivity.
PRIMARY = "viscoelastic"
ALTERNATIVE = "restitution"
#: ``{model: (parameter name, lower, upper)}``: the bracket of the root search.
BRACKETS = {
    "viscoelastic": ("tau", 1e-5, 3e-4),
    "restitution": ("e", 0.03, 0.2),
}
#: Relative tolerance of the root (in the parameter), far below the target band.
XTOL_LOG = 1e-3
#: Step in ln p of the slope that gives the sensitivity.
SLOPE_STEP = 0.05


def law_text(model: str, value: float) -> str:
    """The contact-law text of ``lwa.chain.simulate(damping=...)`` for one parameter.

    Parameters
    ----------
    model : {"viscoelastic", "restitution"}
    value : float
        ``tau`` in s, or the coefficient of restitution ``e``.
    """
    if model not in BRACKETS:
        raise ValueError(f"model={model!r} is not allowed; use one of {sorted(BRACKETS)}")
    name = BRACKETS[model][0]
    return f"{model}:{name}={value:.12g}"


def predict(ctx, chain, model: str, value: float):
    """:meth:`Context.summary` of a chain tuple under one law (``value=None``: elastic)."""
    materials, cell, beads, striker, velocity, sensors = chain
    kw = {} if value is None else {"damping": law_text(model, value)}
    return ctx.summary(materials, cell, beads, sensors, striker=striker, velocity=velocity, **kw)


@dataclass
class Fit:
    """A parameter fitted on :data:`FIT_CHAIN`.

    Attributes
    ----------
    model, parameter : str
        The law and its parameter name (``tau`` in s, ``e`` dimensionless).
    value : float
        The fitted value.
    speed : float
        The fit chain's simulated speed at ``value`` (m/s).
    band : tuple of float
        The values giving ``FIT_TARGET * (1 - TARGET_BAND)`` and ``* (1 + TARGET_BAND)``
        (a sensitivity, linearised at the root).
    slope : float
        ``d ln V / d ln p`` at the root.
    evaluations : int
        Integrations of the fit chain in the root search.
    seconds : float
        Wall time of the fit (root search and slope).
    chain : tuple
        The fit chain (materials, cell, beads, striker, velocity, sensors).
    target : float
        The speed fitted to (m/s).
    log : list of (float, float)
        ``(parameter, speed)`` of every evaluation, in order.
    """

    model: str
    parameter: str
    value: float
    speed: float
    band: tuple
    slope: float
    evaluations: int
    seconds: float
    chain: tuple = FIT_CHAIN
    target: float = FIT_TARGET
    log: list = field(default_factory=list)

    def describe(self) -> str:
        """One line: the fitted value, its 2 % sensitivity, the fit chain and the cost."""
        lo, hi = sorted(self.band)
        materials, cell, beads, _, _, sensors = self.chain
        return (
            f"{self.model} {self.parameter} = {self.value:.4g} fitted once on {materials} "
            f"{cell} ({beads} beads, sensors {sensors[0]}/{sensors[1]}) to {self.target:g} "
            f"m/s (simulated {self.speed:.2f} "
            f"m/s); target +-{TARGET_BAND:.0%} <-> {self.parameter} in [{lo:.3g}, {hi:.3g}] "
            f"(a sensitivity, not a statistical error: the paper gives no error bar); "
            f"{self.evaluations} integrations, {self.seconds:.0f} s"
        )


def fit_model(ctx, model: str, *, chain=FIT_CHAIN, target: float = FIT_TARGET) -> Fit:
    """Fit the one parameter of ``model`` so that ``chain``'s speed is ``target``.

    Parameters
    ----------
    ctx : paper_checks.context.Context
    model : {"viscoelastic", "restitution"}
    chain : tuple
        (materials, cell, beads, striker, velocity, sensors).
    target : float
        Speed at the chain's sensors (m/s).

    Returns
    -------
    Fit

    Raises
    ------
    ValueError
        If the simulated speed minus the target does not change sign over the bracket.
    """
    from scipy.optimize import brentq

    name, lo, hi = BRACKETS[model] if model in BRACKETS else (None, None, None)
    if name is None:
        raise ValueError(f"model={model!r} is not allowed; use one of {sorted(BRACKETS)}")
    t0 = time.perf_counter()
    log = []

    def speed(x):
        v = predict(ctx, chain, model, math.exp(x)).speed_m_per_s
        log.append((math.exp(x), v))
        return v

    a, b = math.log(lo), math.log(hi)
    fa, fb = speed(a) - target, speed(b) - target
    if not (fa * fb < 0):
        raise ValueError(
            f"{model}: the speed minus {target} m/s has no sign change over {name} in "
            f"[{lo:g}, {hi:g}] ({fa:+.3g}, {fb:+.3g} m/s)"
        )
    x = brentq(lambda x: speed(x) - target, a, b, xtol=XTOL_LOG)
    evaluations = len({p for p, _ in log})
    v0 = predict(ctx, chain, model, math.exp(x)).speed_m_per_s
    vp = speed(x + SLOPE_STEP)
    vm = speed(x - SLOPE_STEP)
    slope = (math.log(vp) - math.log(vm)) / (2 * SLOPE_STEP)
    band = tuple(
        math.exp(x + (math.log(target * (1 + s)) - math.log(v0)) / slope)
        for s in (-TARGET_BAND, TARGET_BAND)
    )
    seconds = time.perf_counter() - t0
    return Fit(model, name, math.exp(x), v0, band, slope, evaluations, seconds, chain, target, log)


def fitted(ctx, model: str = PRIMARY) -> Fit:
    """The fit of ``model`` for this run: computed on the first call, then shared by every
    row (cached on ``ctx.fits``; a fit that failed is not retried: its error is raised
    again)."""
    fits = ctx.__dict__.setdefault("fits", {})
    if model not in fits:
        try:
            fits[model] = fit_model(ctx, model)
        except ValueError as exc:
            fits[model] = exc
    if isinstance(fits[model], ValueError):
        raise fits[model]
    return fits[model]
