"""sin8 (Appendix A.2): ``sum_i a_i sin(b_i x + c_i)``, no constant term.

The sin/cos basis, the fixed grid of frequencies, the phase wrap to
``(-pi, pi]`` and :func:`fit_sin`. The linear solve is :mod:`.solver`'s.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from .solver import SWITCHED_OFF, BasisFn, _Attempt, _finish, _prepare, _VarPro


def _sin_basis(u: NDArray[np.float64], n: int) -> BasisFn:
    """Columns ``sin(b_j u)``, ``cos(b_j u)`` interleaved; ``theta`` = the ``n`` frequencies."""
    uc = u[:, None]

    def basis(theta: NDArray[np.float64]) -> NDArray[np.float64]:
        arg = uc * theta
        out = np.empty((u.size, 2 * n))
        out[:, 0::2] = np.sin(arg)
        out[:, 1::2] = np.cos(arg)
        return out

    return basis


def _phase_wrap(c: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap angles to (-pi, pi]."""
    out = np.mod(c + math.pi, 2.0 * math.pi) - math.pi
    return np.where(out <= -math.pi, out + 2.0 * math.pi, out)


#: Lowest frequency, in cycles over the support: half a cycle, the frequency MATLAB's own FFT
#: start gives the constant FFT bin (``max(0.5, k)``).  A half-cycle sinusoid is a single hump
#: over the support, so it carries the histogram's mean, which sin8 has no constant term for.
SIN_MIN_CYCLES = 0.5


def cycle_grid(n: int) -> NDArray[np.float64]:
    """The frequencies of the sin8 components, in cycles over the support: MATLAB's FFT start
    frequencies of the first ``n`` FFT bins, ``max(SIN_MIN_CYCLES, k)`` for ``k = 0 .. n-1``
    (0.5, 1, 2, ..., 7 for sin8)."""
    return np.maximum(SIN_MIN_CYCLES, np.arange(n, dtype=np.float64))


def fit_sin(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``sin<order>``: ``sum_i a_i sin(b_i x + c_i)``, no constant (Appendix A.2).

    The fit is posed so that every coefficient means the same thing for every histogram
    (docs/deviations.md, "Fixed frequencies: sin8 on the cycle grid"): the frequencies are
    fixed on :func:`cycle_grid`, ``b_i`` = ``cycle_grid(order)[i - 1]`` cycles over the support
    (the x range widened by half a bin on each side, as for :func:`fit_gauss`), so component i
    always describes the same scale of the distribution.  With free frequencies the
    components swap scales from one sample of an object to the next, and amplitude i and
    phase i of two objects describe different things.  The whole-cycle components are
    orthogonal on the support; the half-cycle one is the hump that carries the mean.

    With the frequencies fixed, the fit is linear least squares in
    ``alpha_i sin(b_i x) + beta_i cos(b_i x)`` (minimum-norm truncated SVD, as the inner solve
    of the other fits), converted to amplitude ``a_i = hypot(alpha, beta) >= 0`` and phase
    ``c_i = atan2(beta, alpha)`` wrapped to ``(-pi, pi]``.  A component at most ``SWITCHED_OFF``
    of the largest amplitude is round-off, and is reported as ``a_i = 0``, ``c_i = 0``.
    Output sorted by frequency.  See :func:`fit_gauss` for parameters and errors.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    support = float(data.u[-1] - data.u[0]) + data.spacing
    frequencies = 2.0 * math.pi * cycle_grid(n) / support
    lin, cost, rank = _VarPro(data.v, _sin_basis(data.u, n)).linear(frequencies)
    finite = bool(np.isfinite(lin).all() and math.isfinite(cost))
    attempt = _Attempt(frequencies, lin, cost, True, rank, 2 * n, "the cycle grid (linear least squares)")
    log = [] if finite else ["non-finite linear solve on the cycle grid"]

    def convert(at: _Attempt) -> NDArray[np.float64]:
        alpha, beta = at.lin[0::2] * data.yscale, at.lin[1::2] * data.yscale
        a = np.hypot(alpha, beta)
        live = a > SWITCHED_OFF * float(a.max(initial=0.0))
        c = np.where(live, _phase_wrap(np.arctan2(beta, alpha)), 0.0)
        return np.stack([np.where(live, a, 0.0), at.theta / data.xrange, c], axis=1).reshape(-1)

    return _finish("sin", n, data, attempt if finite else None, 1, log, convert)
