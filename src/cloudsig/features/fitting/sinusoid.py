"""sin8 (Appendix A.2): ``sum_i a_i sin(b_i x + c_i)``, no constant term.

The sin/cos basis and its derivative, MATLAB's FFT-peak start point (``REFERENCE-NOTES.md``,
"Curve fitting"), the phase wrap to ``(-pi, pi]`` and :func:`fit_sin`. The solver is
:mod:`.solver`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from .solver import BasisFn, DBasisFn, _Attempt, _finish, _prepare, _run_starts, _Scaled, _VarPro


def _sin_basis(u: NDArray[np.float64], n: int) -> tuple[BasisFn, DBasisFn]:
    uc = u[:, None]
    m = u.size
    cols = np.stack([2 * np.arange(n), 2 * np.arange(n) + 1], axis=1)

    def basis(theta: NDArray[np.float64]) -> NDArray[np.float64]:
        arg = uc * theta
        out = np.empty((m, 2 * n))
        out[:, 0::2] = np.sin(arg)
        out[:, 1::2] = np.cos(arg)
        return out

    def dbasis(theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        arg = uc * theta
        out = np.empty((m, n, 2))
        out[:, :, 0] = uc * np.cos(arg)  # d sin(b_j u) / db_j
        out[:, :, 1] = -uc * np.sin(arg)  # d cos(b_j u) / db_j
        return out, cols

    return basis, dbasis


def _sin_fft_start(data: _Scaled, n: int) -> NDArray[np.float64]:
    """MATLAB's sin start: repeated FFT peak of the residual on a uniform grid.

    Each round takes the largest |FFT| bin ``k`` of the current residual not used before,
    adds the frequency ``b = 2 pi max(0.5, k) / (x range)``, refits the sin/cos columns of all
    frequencies so far linearly and recomputes the residual.
    """
    ug, vg = data.uniform()
    span = float(ug[-1] - ug[0])
    basis, _ = _sin_basis(ug, 1)
    res = vg.copy()
    used: list[int] = []
    freqs: list[float] = []
    cols: list[NDArray[np.float64]] = []
    n_bins = ug.size // 2 + 1
    for _ in range(n):
        spec = np.abs(np.fft.rfft(res))
        if used:
            spec[used] = -1.0
        if len(used) < n_bins:
            k = int(np.argmax(spec))
            used.append(k)
            b = 2.0 * math.pi * max(0.5, k) / span
        else:  # more terms than FFT bins: use the half-bin frequencies above them
            b = 2.0 * math.pi * (n_bins - 0.5 + (len(freqs) - n_bins + 1)) / span
        freqs.append(b)
        cols.append(basis(np.array([b])))
        phi = np.concatenate(cols, axis=1)
        lin = np.linalg.lstsq(phi, vg, rcond=None)[0]
        res = vg - phi @ lin
    return np.array(freqs)


def _phase_wrap(c: NDArray[np.float64]) -> NDArray[np.float64]:
    """Wrap angles to (-pi, pi]."""
    out = np.mod(c + math.pi, 2.0 * math.pi) - math.pi
    return np.where(out <= -math.pi, out + 2.0 * math.pi, out)


#: Lowest frequency, in cycles over the x range: half a cycle, the lowest frequency of MATLAB's
#: own FFT start (``k = 0.5``).  Slower sinusoids are nearly constant on the data and pair up
#: into huge cancelling amplitudes.
SIN_MIN_CYCLES = 0.5
#: Smallest gap between two frequencies, in cycles over the x range: two sinusoids closer than
#: half a cycle are nearly the same column on the data and can cancel each other.
SIN_MIN_GAP_CYCLES = 0.5


class _OrderedFrequencies:
    """The sin8 problem in gap coordinates: ``b_k = b_min + (k - 1) gap + sum_{j <= k} d_j``
    with ``d >= 0``, so the frequencies are sorted, at least ``b_min`` and at least ``gap``
    apart by construction (box bounds on ``d`` alone), and ``sum d`` is bounded so that the
    highest frequency stays at most Nyquist."""

    def __init__(self, problem: _VarPro, n: int, b_min: float, gap: float, nyquist: float) -> None:
        self.problem = problem
        self.offset = b_min + gap * np.arange(n)
        room = max(nyquist - float(self.offset[-1]), 0.0)
        self.upper = np.full(n, room / n)

    def frequencies(self, d: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.offset + np.cumsum(d)

    def gaps(self, b: NDArray[np.float64]) -> NDArray[np.float64]:
        """The gap coordinates of sorted start frequencies, raised to the floor and the gap."""
        b = np.sort(np.asarray(b, dtype=np.float64))
        raised = np.maximum.accumulate(np.maximum(b - self.offset, 0.0))
        return np.clip(np.diff(raised, prepend=0.0), 0.0, self.upper)

    def fun(self, d: NDArray[np.float64]) -> NDArray[np.float64]:
        return self.problem.fun(self.frequencies(d))

    def jac(self, d: NDArray[np.float64]) -> NDArray[np.float64]:
        jac_b = self.problem.jac(self.frequencies(d))
        return np.cumsum(jac_b[:, ::-1], axis=1)[:, ::-1]  # d b_k / d d_j = 1 for k >= j

    def linear(self, d: NDArray[np.float64]) -> tuple[NDArray[np.float64], float, int]:
        return self.problem.linear(self.frequencies(d))

    @property
    def n_solves(self) -> int:
        return self.problem.n_solves

    @property
    def n_lin(self) -> int:
        return self.problem.n_lin


def fit_sin(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``sin<order>``: ``sum_i a_i sin(b_i x + c_i)``, no constant (Appendix A.2).

    Variable projection over the frequencies ``b``; the linear part is
    ``alpha_i sin(b_i x) + beta_i cos(b_i x)``, converted to amplitude
    ``a_i = hypot(alpha, beta) >= 0`` and phase ``c_i = atan2(beta, alpha)`` wrapped to
    ``(-pi, pi]``.  The fit is posed so that every coefficient means the same thing for every
    histogram: the frequencies are sorted, at least ``SIN_MIN_CYCLES`` cycles over the x
    range, at least ``SIN_MIN_GAP_CYCLES`` cycles apart and at most the Nyquist frequency of
    the mean bin spacing (:class:`_OrderedFrequencies`), so no two components can cancel.
    Start: MATLAB's FFT-peak heuristic, raised into those bounds; on failure half-integer and
    integer numbers of cycles over the x range.  Output sorted by frequency.  See
    :func:`fit_gauss` for parameters and errors.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    span = float(data.u[-1] - data.u[0])
    nyquist = math.pi / data.spacing
    cycle = 2.0 * math.pi / span
    b_min = min(SIN_MIN_CYCLES * cycle, 0.5 * nyquist)
    gap = min(SIN_MIN_GAP_CYCLES * cycle, max(0.9 * nyquist - b_min, 0.0) / max(n - 1, 1))
    basis, dbasis = _sin_basis(data.u, n)
    problem = _OrderedFrequencies(_VarPro(data.v, basis, dbasis), n, b_min, gap, nyquist)
    cycles = np.arange(1, n + 1)
    starts = [
        ("FFT peaks", problem.gaps(_sin_fft_start(data, n))),
        ("half-integer cycles", problem.gaps(math.pi * cycles / span)),
        ("integer cycles", problem.gaps(2.0 * math.pi * cycles / span)),
    ]
    attempt, tried, log = _run_starts(problem, starts, np.zeros(n), problem.upper)  # type: ignore[arg-type]

    def convert(at: _Attempt) -> NDArray[np.float64]:
        alpha, beta = at.lin[0::2] * data.yscale, at.lin[1::2] * data.yscale
        a = np.hypot(alpha, beta)
        c = np.where(a > 0.0, _phase_wrap(np.arctan2(beta, alpha)), 0.0)
        b = problem.frequencies(at.theta) / data.xrange
        return np.stack([a, b, c], axis=1).reshape(-1)

    return _finish("sin", n, data, attempt, tried, log, convert)
