"""The dissertation's own gauss8 and sin8 (Appendix A.1, A.2; Section 4.3.5): MATLAB's free fits.

The default fits of this package (:func:`~.gaussian.fit_gauss`, :func:`~.sinusoid.fit_sin`)
pose gauss8 and sin8 so that every coefficient means the same thing for every histogram:
centres fixed on the slice grid, frequencies on the cycle grid (docs/deviations.md,
"Well-posed Gaussian and sinusoid fits").  The text ran MATLAB's Curve Fitting Toolbox
library models as they come, with every centre, width and frequency free.  This module
reproduces that procedure, so that the study can be run both ways (``fits.style: matlab``,
``configs/dissertation-fits.yaml``; docs/deviations.md, "The text's own fits as an overlay"):

* the models and MATLAB's default bounds (``REFERENCE-NOTES.md``, "Curve fitting"): gauss8
  ``sum a_i exp(-((x - b_i)/c_i)^2)`` with lower bounds ``[-Inf, -Inf, 0]`` per term and no
  upper bounds; sin8 ``sum a_i sin(b_i x + c_i)`` with ``b_i >= 0`` and no other bound;
* MATLAB's start points: gauss by peeling the highest remaining peak, sin by the FFT peaks
  of the residual;
* MATLAB's ``fit`` defaults: trust region (scipy's ``least_squares``, method ``'trf'``),
  TolFun = TolX = 1e-6 (``solver.FTOL``, ``solver.XTOL``), MaxIter 400, MaxFunEvals 600
  (``MATLAB_MAX_ITER``, ``MATLAB_MAX_FUN_EVALS``), one start point: a fit that runs out of
  iterations or evaluations is kept as it stands (``status = "not_converged"``), as MATLAB
  returns it with a warning;
* MATLAB's separable least squares: the unbounded linear coefficients (the amplitudes; sin's
  ``a sin(b x + c)`` as ``alpha sin(b x) + beta cos(b x)``, the same curves) are solved at
  every step by plain linear least squares, without the truncated SVD of the default fits
  (``INNER_RCOND`` does not apply: numpy's cut-off ``eps * max(m, n)``, no regularization).

Where this departs from MATLAB, and why (docs/deviations.md):

* coefficients are reported in a canonical order, Gaussians by centre ``b`` (then width)
  and sinusoids by frequency ``b``, with ``c > 0`` for gauss and ``a >= 0``, ``c`` wrapped to
  ``(-pi, pi]`` for sin: MATLAB's order is whatever its heuristic found, and its ``a``/``c``
  pair is one of the equivalent forms of the same sinusoid;
* only when the MATLAB start raises or goes non-finite (where MATLAB stops with an error)
  is the fit retried from evenly spaced starts (gauss: centres in the middles of ``order``
  equal parts of the x range, widths 1, 2 and 1/2 times their spacing; sin: 1, 2, ...
  half-cycles and whole cycles over the x range), so that one histogram does not drop an
  object from the study.

Same units, scaling and result type as the default fits (``x`` in descriptor units, ``y``
probability per bin, exact internal scaling; coefficients ``a1 b1 c1 ... an bn cn``), so the
feature vectors keep their 203/263 attributes.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from .sinusoid import _phase_wrap
from .solver import (
    BasisFn,
    DBasisFn,
    StartRule,
    _Attempt,
    _finish,
    _prepare,
    _run_starts,
    _Scaled,
    _VarPro,
)

#: MATLAB ``fit``'s MaxIter and MaxFunEvals (``fitoptions``' defaults for library models).
MATLAB_MAX_ITER = 400
MATLAB_MAX_FUN_EVALS = 600


# --------------------------------------------------------------------------------------------
# MATLAB's budget: one start, MaxIter and MaxFunEvals (the driver is solver._run_starts)
# --------------------------------------------------------------------------------------------
class _IterationCap:
    """``least_squares`` callback: stop after ``MATLAB_MAX_ITER`` iterations (MaxIter)."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.iterations = 0

    def __call__(self, intermediate_result: object) -> None:
        self.iterations += 1
        if self.iterations >= self.limit:
            raise StopIteration


def _matlab_rule() -> StartRule:
    """MATLAB ``fit``'s way through the start points (:class:`~.solver.StartRule`), from this
    module's budget at call time: the first start's result is kept whether it converged or ran
    out of iterations (the cap's stop) or evaluations (MATLAB returns it, with a warning); a
    later start is tried only when an earlier one raised or went non-finite."""
    return StartRule(
        max_nfev=MATLAB_MAX_FUN_EVALS,
        total_nfev=math.inf,
        callback=lambda: _IterationCap(MATLAB_MAX_ITER),
        first_finite=True,
        callback_stop_converges=False,
        status_text=((-2, f"MaxIter ({MATLAB_MAX_ITER}) reached"),
                     (0, f"MaxFunEvals ({MATLAB_MAX_FUN_EVALS}) reached")),
        nonfinite_status=False,
        unconverged_info=True,
    )


# --------------------------------------------------------------------------------------------
# gauss8
# --------------------------------------------------------------------------------------------
def _gauss_free_basis(u: NDArray[np.float64], n: int) -> tuple[BasisFn, DBasisFn]:
    """Columns ``exp(-((u - b_j) / c_j)^2)``; ``theta`` = the centres, then the widths."""
    uc = u[:, None]
    cols = np.concatenate([np.arange(n), np.arange(n)])[:, None]

    def basis(theta: NDArray[np.float64]) -> NDArray[np.float64]:
        z = (uc - theta[:n]) / theta[n:]
        return np.exp(-(z * z))

    def dbasis(theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        c = theta[n:]
        z = (uc - theta[:n]) / c
        e = np.exp(-(z * z))
        db = e * (2.0 * z / c)  # d/db_j of column j
        dc = db * z  # d/dc_j of column j: e * 2 z^2 / c
        return np.concatenate([db, dc], axis=1)[:, :, None], cols

    return basis, dbasis


def _gauss_peel_start(data: _Scaled, n: int, c_floor: float) -> NDArray[np.float64]:
    """MATLAB's gauss start point: peel the highest remaining peak ``n`` times.

    Each peak gives ``b`` = its position and ``c`` from the half-height half width of the
    points below it (``c = hwhm / sqrt(ln 2)``, interpolated between the samples either side
    that drop below half the peak).  The peak's Gaussian is subtracted and the search
    repeats.  Once nothing positive is left (below 1e-3 of the data maximum), the missing
    peaks get centres spread evenly over the x range with width equal to their spacing.
    Widths are at least ``c_floor`` (a start must lie strictly inside ``c > 0``), and
    repeated components are widened apart (identical columns would be collinear).
    """
    u, res = data.u, data.v.copy()
    top = float(res.max())
    b_list: list[float] = []
    c_list: list[float] = []
    for _ in range(n):
        i = int(np.argmax(res))
        a = float(res[i])
        if not a > 1e-3 * top or top <= 0.0:
            break
        half = 0.5 * a
        widths = []
        below = np.nonzero(res[:i] < half)[0]
        if below.size:
            j = int(below[-1])  # res[j] < half <= res[j+1]
            t = (res[j + 1] - half) / (res[j + 1] - res[j])
            widths.append(u[i] - (u[j + 1] - t * (u[j + 1] - u[j])))
        above = np.nonzero(res[i + 1 :] < half)[0]
        if above.size:
            j = i + 1 + int(above[0])  # res[j] < half <= res[j-1]
            t = (res[j - 1] - half) / (res[j - 1] - res[j])
            widths.append((u[j - 1] + t * (u[j] - u[j - 1])) - u[i])
        hwhm = float(np.mean(widths)) if widths else 0.5 * (u[-1] - u[0])
        c = max(hwhm / math.sqrt(math.log(2.0)), c_floor)
        b_list.append(float(u[i]))
        c_list.append(c)
        res = res - a * np.exp(-(((u - u[i]) / c) ** 2))
    missing = n - len(b_list)
    if missing:
        spacing = (u[-1] - u[0]) / missing
        b_list.extend(u[0] + spacing * (np.arange(missing) + 0.5))
        c_list.extend([spacing] * missing)
    b, c = np.array(b_list), np.array(c_list)
    for k in range(1, n):
        for _ in range(n):
            same = np.isclose(b[:k], b[k], rtol=0, atol=1e-9) & np.isclose(c[:k], c[k], rtol=1e-6, atol=0)
            if not same.any():
                break
            c[k] = max(c[k] * 1.25, c_floor)
    return np.concatenate([b, c])


def _gauss_even_start(data: _Scaled, n: int, width_factor: float) -> NDArray[np.float64]:
    lo, hi = float(data.u[0]), float(data.u[-1])
    spacing = (hi - lo) / n
    b = lo + spacing * (np.arange(n) + 0.5)
    return np.concatenate([b, np.full(n, spacing * width_factor)])


def fit_gauss_matlab(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """MATLAB's ``gauss<order>`` as the text ran it: free centres and widths (Appendix A.1).

    ``sum_i a_i exp(-((x - b_i)/c_i)^2)`` with MATLAB's default bounds, ``c_i >= 0`` and
    nothing else, from MATLAB's peak-peeling start point, with MATLAB's tolerances and budget
    (module docstring).  Variable projection over ``(b, c)``, the amplitudes by linear least
    squares at every step.  Output sorted by centre (then width); see
    :func:`~.gaussian.fit_gauss` for the parameters, the result and the errors.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    lb = np.concatenate([np.full(n, -np.inf), np.zeros(n)])
    ub = np.full(2 * n, np.inf)
    basis, dbasis = _gauss_free_basis(data.u, n)
    problem = _VarPro(data.v, basis, dbasis, rcond=None)
    c_floor = 0.1 * data.spacing
    starts = [
        ("MATLAB peak peeling", _gauss_peel_start(data, n, c_floor)),
        ("even centres, width = spacing", _gauss_even_start(data, n, 1.0)),
        ("even centres, width = 2 spacing", _gauss_even_start(data, n, 2.0)),
        ("even centres, width = spacing/2", _gauss_even_start(data, n, 0.5)),
    ]
    attempt, tried, log = _run_starts(problem, starts, lb, ub, _matlab_rule())

    def convert(at: _Attempt) -> NDArray[np.float64]:
        b = at.theta[:n] * data.xrange
        c = np.abs(at.theta[n:]) * data.xrange
        a = at.lin * data.yscale
        idx = np.lexsort((c, b))
        return np.stack([a[idx], b[idx], c[idx]], axis=1).reshape(-1)

    return _finish("gauss", n, data, attempt, tried, log, convert)


# --------------------------------------------------------------------------------------------
# sin8
# --------------------------------------------------------------------------------------------
def _sin_free_basis(u: NDArray[np.float64], n: int) -> tuple[BasisFn, DBasisFn]:
    """Columns ``sin(b_j u)``, ``cos(b_j u)`` interleaved and their derivative in ``b_j``."""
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
    """MATLAB's sin start: the FFT peaks of the residual on a uniform grid, one at a time.

    Each round takes the largest |FFT| bin ``k`` of the current residual not used before,
    adds the frequency ``b = 2 pi max(0.5, k) / (x range)``, refits the sin/cos columns of all
    frequencies so far by linear least squares and recomputes the residual.
    """
    ug, vg = data.uniform()
    span = float(ug[-1] - ug[0])
    basis, _ = _sin_free_basis(ug, 1)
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
        else:  # more terms than FFT bins: the half-bin frequencies above them
            b = 2.0 * math.pi * (n_bins - 0.5 + (len(freqs) - n_bins + 1)) / span
        freqs.append(b)
        cols.append(basis(np.array([b])))
        phi = np.concatenate(cols, axis=1)
        lin = np.linalg.lstsq(phi, vg, rcond=None)[0]
        res = vg - phi @ lin
    return np.array(freqs)


def fit_sin_matlab(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """MATLAB's ``sin<order>`` as the text ran it: free frequencies (Appendix A.2).

    ``sum_i a_i sin(b_i x + c_i)``, no constant term, with MATLAB's default bounds, ``b_i >= 0``
    and nothing else, from MATLAB's FFT-peak start, with MATLAB's tolerances and budget
    (module docstring).  Variable projection over the frequencies ``b``; the linear part is
    ``alpha_i sin(b_i x) + beta_i cos(b_i x)``, reported as amplitude
    ``a_i = hypot(alpha, beta) >= 0`` and phase ``c_i = atan2(beta, alpha)`` wrapped to
    ``(-pi, pi]`` (``c_i = 0`` when ``a_i = 0``).  Output sorted by frequency; see
    :func:`~.gaussian.fit_gauss` for the parameters, the result and the errors.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    span = float(data.u[-1] - data.u[0])
    lb = np.zeros(n)
    ub = np.full(n, np.inf)
    basis, dbasis = _sin_free_basis(data.u, n)
    problem = _VarPro(data.v, basis, dbasis, rcond=None)
    cycles = np.arange(1, n + 1)
    starts = [
        ("MATLAB FFT peaks", _sin_fft_start(data, n)),
        ("half-integer cycles", math.pi * cycles / span),
        ("integer cycles", 2.0 * math.pi * cycles / span),
    ]
    attempt, tried, log = _run_starts(problem, starts, lb, ub, _matlab_rule())

    def convert(at: _Attempt) -> NDArray[np.float64]:
        alpha, beta = at.lin[0::2] * data.yscale, at.lin[1::2] * data.yscale
        a = np.hypot(alpha, beta)
        c = np.where(a > 0.0, _phase_wrap(np.arctan2(beta, alpha)), 0.0)
        b = np.abs(at.theta) / data.xrange
        idx = np.lexsort((c, a, b))
        return np.stack([a[idx], b[idx], c[idx]], axis=1).reshape(-1)

    return _finish("sin", n, data, attempt, tried, log, convert)
