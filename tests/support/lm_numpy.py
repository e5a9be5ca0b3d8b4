"""The numpy Levenberg-Marquardt arch fit that :func:`lwa.measure.pulse._levenberg_marquardt`
replaced by a compiled one, kept verbatim as the reference of tests/compare/test_sweep.py."""

import math

import numpy as np


def _arch_parts(xi, p, power):
    """``c = cos(beta (xi - xi0))`` inside the arch (0 outside), ``c**(power - 1)``, and
    ``dx = xi - xi0``, ``ph = beta dx``.

    ``c**(power - 1)`` by repeated products when ``power - 1`` is a small whole number
    (k = 3/2: power 4), which is 4x faster than ``pow`` and equal to it to round-off.
    """
    dx = xi - p[2]
    ph = p[1] * dx
    inside = np.abs(ph) <= 0.5 * math.pi
    c = np.cos(np.clip(ph, -0.5 * math.pi, 0.5 * math.pi))
    c *= inside
    np.maximum(c, 0.0, out=c)
    e = power - 1.0
    if e == int(e) and 0 <= e <= 8:
        cp1 = np.ones_like(c)
        for _ in range(int(e)):
            cp1 *= c
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            cp1 = np.where(c > 0, c**e, 0.0)
    return dx, ph, c, cp1


def levenberg_marquardt_numpy(xi, y, power, p, xtol=1e-12, ftol=1e-12, max_iter=300):
    """Least squares of ``B c**power - y`` over ``p = (B, beta, xi0)`` (see :func:`fit_arch`).

    Levenberg-Marquardt with the analytic Jacobian and Marquardt's scaling (the damping
    times the diagonal of ``J^T J``); stops when a step changes every parameter by less
    than ``xtol`` relative, or when the actual and the predicted relative reductions of
    the cost are both below ``ftol`` (MINPACK's tests). The same minimum as MINPACK's
    ``lmder`` with these tolerances (agreement ~1e-8 relative, the conditioning of the
    fit), without its per-call overhead on 2e4 samples; the sums are plain numpy
    reductions (a threaded BLAS on a busy machine made the fit 10x slower).

    Returns the parameters and the residuals.
    """
    dx, ph, c, cp1 = _arch_parts(xi, p, power)
    r = p[0] * (c * cp1) - y
    cost = float(np.sum(r * r))
    lam = 1e-3
    for _ in range(max_iter):
        # sin(ph) = sign(ph) sqrt(1 - c^2) on the arch (where dph is not zero)
        sin = np.copysign(np.sqrt(np.maximum(1.0 - c * c, 0.0)), ph)
        dph = -p[0] * power * cp1 * sin
        cols = (c * cp1, dph * dx, -dph * p[1])
        A = np.empty((3, 3))
        for i in range(3):
            for j in range(i, 3):
                A[i, j] = A[j, i] = float(np.sum(cols[i] * cols[j]))
        g = np.array([float(np.sum(a * r)) for a in cols])
        diag = np.maximum(np.diag(A), 1e-300)
        while True:
            try:
                step = np.linalg.solve(A + lam * np.diag(diag), -g)
            except np.linalg.LinAlgError:
                step = np.full(3, np.nan)
            q = p + step
            parts = _arch_parts(xi, q, power)
            r_new = q[0] * (parts[2] * parts[3]) - y
            cost_new = float(np.sum(r_new * r_new)) if np.all(np.isfinite(step)) else math.inf
            if cost_new <= cost:
                # MINPACK's tests: relative step below xtol, or actual and predicted
                # relative reductions of the cost both below ftol
                small = np.all(np.abs(step) <= xtol * (np.abs(p) + xtol))
                pred = (float(step @ A @ step) + 2.0 * lam * float(step @ (diag * step))) / cost
                act = 1.0 - cost_new / cost if cost > 0 else 0.0
                done = small or (act <= ftol and pred <= ftol) or cost_new == 0.0
                p, r, cost = q, r_new, cost_new
                dx, ph, c, cp1 = parts
                lam = max(lam / 10.0, 1e-12)
                break
            lam *= 10.0
            if lam > 1e16:
                return p, r
        if done:
            return p, r
    return p, r
