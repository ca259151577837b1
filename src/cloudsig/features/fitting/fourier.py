"""fourier8 (Appendix A.3): ``a0 + sum_i a_i cos(i w x) + b_i sin(i w x)``.

The Fourier basis and its derivative in ``w``, the lower bound of ``w``
(``FOURIER_MIN_PERIODS``), the start frequencies (MATLAB's FFT peak ``w_peak / k`` and a log
grid, ``FOURIER_GRID_POINTS``) and :func:`fit_fourier`. The code reads the constants from this
module at call time; set them here, not on the package. The solver is :mod:`.solver`.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from . import solver
from .solver import BasisFn, DBasisFn, _Attempt, _finish, _prepare, _prepare_batch, _run_starts, _Scaled, _VarPro

#: Lower bound of the Fourier fundamental w, in full periods over the x range: 1 means the
#: fundamental period is at most the support. Lower frequencies make the harmonics nearly
#: collinear over the range, and their fitted amplitudes huge and unstable between objects.
FOURIER_MIN_PERIODS = 1.0
#: Points of the log-spaced grid of Fourier start frequencies (besides the FFT-peak starts).
FOURIER_GRID_POINTS = 32


def _fourier_basis(u: NDArray[np.float64], n: int) -> tuple[BasisFn, DBasisFn]:
    uc = u[:, None]
    m = u.size
    k = np.arange(1, n + 1)
    cols = np.arange(1, 2 * n + 1)[None, :]

    def basis(theta: NDArray[np.float64]) -> NDArray[np.float64]:
        arg = uc * (k * theta[0])
        out = np.empty((m, 2 * n + 1))
        out[:, 0] = 1.0
        out[:, 1::2] = np.cos(arg)
        out[:, 2::2] = np.sin(arg)
        return out

    def dbasis(theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        arg = uc * (k * theta[0])
        ku = uc * k
        out = np.empty((m, 1, 2 * n))
        out[:, 0, 0::2] = -ku * np.sin(arg)  # d cos(i w u) / dw
        out[:, 0, 1::2] = ku * np.cos(arg)  # d sin(i w u) / dw
        return out, cols

    return basis, dbasis


@functools.lru_cache(maxsize=64)
def _grid_factors(u_bytes: bytes, n: int, grid: tuple[float, ...], rcond: float | None) -> list | None:
    """The basis factors (:meth:`~.solver._VarPro.factors`) of the log grid of start
    frequencies on the scaled abscissae ``u``: the same for every histogram on that grid, so
    they are computed once (``rcond``, the module's ``INNER_RCOND``, is part of the key)."""
    u = np.frombuffer(u_bytes, dtype=np.float64)
    basis, _ = _fourier_basis(u, n)
    return _VarPro(np.zeros(u.size), basis).factors([np.array([w]) for w in grid])


def fit_fourier_batch(x: ArrayLike, ys: ArrayLike, order: int = 8) -> list[FitResult]:
    """:func:`fit_fourier` of every row of ``ys`` (B, m) on the shared bin centres ``x`` (m,).

    The start ranking shares the log grid's bases and SVDs between the rows; each row's search
    and trust-region polish is its own, bit for bit what :func:`fit_fourier` does alone (the
    fourier8 coefficients of the study are unchanged by batching)."""
    return [_fit_fourier_scaled(row, order) for row in _prepare_batch(x, ys)]


def fit_fourier(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``fourier<order>``: ``a0 + sum_i a_i cos(i w x) + b_i sin(i w x)`` (A.3).

    Only ``w`` is optimized (variable projection, 1-D trust region with the analytic
    derivative); ``a0, a_i, b_i`` by linear least squares.  ``w`` is bounded to
    ``[2 pi FOURIER_MIN_PERIODS / (x range), pi / (mean bin spacing)]`` (at least one full
    period over the x range, at most Nyquist) and reported positive.  Start (MATLAB): the FFT
    peak of the mean-removed data on a uniform grid gives ``w_peak = 2 pi max(0.5, k) / (x
    range)``; the candidates are ``w_peak / k``, ``k = 1..order`` (clipped into the bounds),
    and ``FOURIER_GRID_POINTS`` log-spaced frequencies from the lower bound to ``Nyquist /
    order``; the ``order`` candidates of smallest linear residual are the start and the
    alternatives on failure, in that order.  See :func:`fit_gauss` for parameters and errors.
    """
    return _fit_fourier_scaled(_prepare(x, y), order)


def _fit_fourier_scaled(data: _Scaled, order: int) -> FitResult:
    """fourier8 of one prepared histogram (:func:`fit_fourier`)."""
    n = _check_order(order)
    span = float(data.u[-1] - data.u[0])
    lb = np.array([FOURIER_MIN_PERIODS * 2.0 * math.pi / span])
    ub = np.array([math.pi / data.spacing])
    basis, dbasis = _fourier_basis(data.u, n)
    problem = _VarPro(data.v, basis, dbasis)

    _, vg = data.uniform()
    spec = np.abs(np.fft.rfft(vg - vg.mean()))
    k_peak = int(np.argmax(spec))
    w_peak = 2.0 * math.pi * max(0.5, k_peak) / span
    peak_starts = [float(np.clip(w_peak / k, lb[0], ub[0])) for k in range(1, n + 1)]
    # The FFT peak is quantized to whole periods over the range; a coarse log grid of w
    # (ranked by the same linear residual) keeps the start near the best basin.
    grid = np.geomspace(lb[0], max(lb[0], ub[0] / n), FOURIER_GRID_POINTS).tolist()
    candidates = peak_starts + grid
    labels = [f"w_peak/{k}" for k in range(1, n + 1)] + [f"grid {i}" for i in range(len(grid))]
    peak_factors = problem.factors([np.array([w]) for w in peak_starts])
    grid_factors = _grid_factors(np.ascontiguousarray(data.u).tobytes(), n, tuple(grid), solver.INNER_RCOND)
    if peak_factors is None or grid_factors is None:
        costs = [problem._cost_alone(np.array([w])) for w in candidates]
    else:
        costs = problem.costs_of(peak_factors + grid_factors)
    ranked = sorted(range(len(candidates)), key=lambda i: (not math.isfinite(costs[i]), costs[i], i))
    starts = [(labels[i], np.array([candidates[i]])) for i in ranked[:n]]
    attempt, tried, log = _run_starts(problem, starts, lb, ub)

    def convert(at: _Attempt) -> NDArray[np.float64]:
        w = float(at.theta[0]) / data.xrange
        lin = at.lin * data.yscale
        if w < 0.0:  # cannot happen with the bounds; kept for the canonical form
            w = -w
            lin[2::2] = -lin[2::2]
        return np.concatenate([lin, [w]])

    return _finish("fourier", n, data, attempt, tried, log, convert)
