"""sin8 (Appendix A.2): ``sum_i a_i sin(b_i x + c_i)``, no constant term.

The sin/cos basis, the fixed grid of frequencies, the phase wrap to
``(-pi, pi]`` and :func:`fit_sin`. The linear solve is :mod:`.solver`'s.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from . import solver
from .solver import SWITCHED_OFF, BasisFn, _Attempt, _finish, _one_histogram, _prepare_batch, _Scaled, _VarPro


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
    """Fit MATLAB's ``sin<order>`` to one histogram: :func:`fit_sin_batch` of one row (the
    same values as the same row in any batch). See it for the model, parameters and errors."""
    return fit_sin_batch(x, _one_histogram(x, y), order)[0]


@functools.lru_cache(maxsize=32)
def _sin_solver(u_bytes: bytes, n: int, rcond: float | None) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], int]:
    """The cycle-grid frequencies, the basis and its truncated-SVD pseudo-inverse (2n, m) on
    the scaled abscissae ``u``, and the rank kept: shared by every histogram on that grid."""
    u = np.frombuffer(u_bytes, dtype=np.float64)
    spacing = float(u[-1] - u[0]) / (u.size - 1)
    frequencies = 2.0 * math.pi * cycle_grid(n) / (float(u[-1] - u[0]) + spacing)
    (phi, left, singular, right), = _VarPro(np.zeros(u.size), _sin_basis(u, n), rcond=rcond).factors([frequencies])
    return frequencies, phi, right @ (left / singular).T, int(singular.size)


def fit_sin_batch(x: ArrayLike, ys: ArrayLike, order: int = 8) -> list[FitResult]:
    """Fit MATLAB's ``sin<order>``: ``sum_i a_i sin(b_i x + c_i)``, no constant (Appendix A.2),
    to every row of ``ys`` (B, m) on the shared bin centres ``x`` (m,).

    The fit is posed so that every coefficient means the same thing for every histogram
    (docs/deviations.md, "Fixed frequencies: sin8 on the cycle grid"): the frequencies are
    fixed on :func:`cycle_grid`, ``b_i`` = ``cycle_grid(order)[i - 1]`` cycles over the support
    (the x range widened by half a bin on each side, as for gauss8), so component i
    always describes the same scale of the distribution.  With free frequencies the
    components swap scales from one sample of an object to the next, and amplitude i and
    phase i of two objects describe different things.  The whole-cycle components are
    orthogonal on the support; the half-cycle one is the hump that carries the mean.

    With the frequencies fixed, the fit is linear least squares in
    ``alpha_i sin(b_i x) + beta_i cos(b_i x)``: the minimum-norm truncated-SVD solution
    (singular values at most ``solver.INNER_RCOND`` of the largest dropped), one product of
    the batch with the grid's pseudo-inverse, converted to amplitude ``a_i = hypot(alpha,
    beta) >= 0`` and phase ``c_i = atan2(beta, alpha)`` wrapped to ``(-pi, pi]``.  A component
    at most ``SWITCHED_OFF`` of the largest amplitude is round-off, and is reported as
    ``a_i = 0``, ``c_i = 0``.  Output sorted by frequency.  A row's result does not depend on
    the other rows. See :func:`~.gaussian.fit_gauss_batch` for parameters and errors.
    """
    n = _check_order(order)
    rows = _prepare_batch(x, ys)
    if not rows:
        return []
    frequencies, phi, pinv, rank = _sin_solver(np.ascontiguousarray(rows[0].u).tobytes(), n, solver.INNER_RCOND)
    return [_sin_result(row, n, frequencies, phi, pinv @ row.v, rank) for row in rows]


def _sin_result(
    data: _Scaled, n: int, frequencies: NDArray[np.float64], phi: NDArray[np.float64],
    lin: NDArray[np.float64], rank: int,
) -> FitResult:
    residual = phi @ lin - data.v
    cost = 0.5 * float(residual @ residual)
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
