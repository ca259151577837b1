"""gauss8 (Appendix A.1): ``sum_i a_i exp(-((x - b_i)/c_i)^2)``.

The Gaussian basis and its derivative, MATLAB's peak-peeling start point (``REFERENCE-NOTES.md``,
"Curve fitting"), the evenly spaced alternative starts and :func:`fit_gauss`. The solver is
:mod:`.solver`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from .solver import BasisFn, DBasisFn, _Attempt, _finish, _prepare, _run_starts, _Scaled, _VarPro


def _gauss_basis(u: NDArray[np.float64], n: int) -> tuple[BasisFn, DBasisFn]:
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


def _gauss_peel_start(data: _Scaled, n: int, c_min: float) -> NDArray[np.float64]:
    """MATLAB's gauss start point: peel the highest remaining peak n times.

    Each peak gives ``b`` = its position and ``c`` from the half-height half width
    (``c = hwhm / sqrt(ln 2)``, interpolated between the samples either side that drop below
    half the peak).  The peak's Gaussian is subtracted and the search repeats.  Once nothing
    positive is left (below 1e-3 of the data maximum), the missing peaks get centres spread
    evenly over the x range with width equal to their spacing.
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
        c = max(hwhm / math.sqrt(math.log(2.0)), c_min)
        b_list.append(float(u[i]))
        c_list.append(c)
        res = res - a * np.exp(-(((u - u[i]) / c) ** 2))
    missing = n - len(b_list)
    if missing:
        spacing = (u[-1] - u[0]) / missing
        b_list.extend(u[0] + spacing * (np.arange(missing) + 0.5))
        c_list.extend([spacing] * missing)
    return _separate_duplicates(np.array(b_list), np.array(c_list), c_min)


def _separate_duplicates(
    b: NDArray[np.float64], c: NDArray[np.float64], c_min: float
) -> NDArray[np.float64]:
    """Widen repeated (b, c) pairs so no two start components are identical (collinear)."""
    c = c.copy()
    for k in range(1, b.size):
        for _ in range(b.size):
            same = np.isclose(b[:k], b[k], rtol=0, atol=1e-9) & np.isclose(
                c[:k], c[k], rtol=1e-6, atol=0
            )
            if not same.any():
                break
            c[k] = max(c[k] * 1.25, c_min)
    return np.concatenate([b, c])


#: Narrowest Gaussian, in bin spacings: a component narrower than one bin fits the sampling
#: noise of single bins, not the shape of the distribution (c is the 1/e half width).
GAUSS_MIN_WIDTH_BINS = 1.0


def _slice_bounds(lo: float, hi: float, n: int, c_min: float, c_max: float) -> tuple[NDArray, NDArray]:
    """Bounds of ``(b, c)``: centre i in the i-th of n equal slices of ``[lo, hi]``, width in
    ``[c_min, c_max]``."""
    edges = np.linspace(lo, hi, n + 1)
    lb = np.concatenate([edges[:-1], np.full(n, c_min)])
    ub = np.concatenate([edges[1:], np.full(n, c_max)])
    return lb, ub


def _by_centre(start: NDArray[np.float64], n: int) -> NDArray[np.float64]:
    """A ``(b, c)`` start with its components sorted by centre (component i then starts in or
    nearest to slice i)."""
    order = np.argsort(start[:n], kind="stable")
    return np.concatenate([start[:n][order], start[n:][order]])


def fit_gauss(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``gauss<order>``: ``sum_i a_i exp(-((x - b_i)/c_i)^2)`` (Appendix A.1).

    Variable projection over ``(b, c)``, trust-region reflective with the analytic Jacobian.
    The fit is posed so that every coefficient means the same thing for every histogram:

    * amplitudes ``a >= 0`` (non-negative least squares inside the projection): a histogram is
      a mixture of non-negative bumps, and no two components can cancel;
    * the support (the x range widened by half a bin on each side) is cut into ``order``
      equal slices, and centre ``b_i`` stays in slice i: Gaussian i describes the i-th part of
      the distribution, whatever the others do;
    * widths ``c`` in ``[GAUSS_MIN_WIDTH_BINS * bin spacing, 4 * x range]``: no sub-bin spikes.

    Starts: one Gaussian at the centre of each slice with the slice's width; on failure
    MATLAB's peak-peeling start sorted by centre, then the slice centres with widths 2 and 0.5
    times the slice width.  A component the fit switches off (``a = 0``) is reported with
    ``b`` = its slice's centre and ``c`` = the narrowest width, so that it does not move.

    Parameters
    ----------
    x, y : array_like, shape (m,)
        Bin centres (descriptor units) and probabilities.  ``m >= 3``, finite.
    order : int
        Number of Gaussians (8 in the dissertation).

    Returns
    -------
    FitResult
        Coefficients ``a1 b1 c1 ... an bn cn`` in the units of ``x`` and ``y``, ordered by
        slice (so by centre).

    Raises
    ------
    ValueError
        Wrong shapes, fewer than 3 points, non-finite input, zero x range, bad order.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    lo, hi = float(data.u[0]) - 0.5 * data.spacing, float(data.u[-1]) + 0.5 * data.spacing
    c_min = GAUSS_MIN_WIDTH_BINS * data.spacing
    lb, ub = _slice_bounds(lo, hi, n, c_min, 4.0 * float(data.u[-1] - data.u[0]))
    slice_centres = 0.5 * (lb[:n] + ub[:n])
    slice_width = float(ub[0] - lb[0])
    basis, dbasis = _gauss_basis(data.u, n)
    problem = _VarPro(data.v, basis, dbasis, nonnegative=True)
    starts = [
        ("slice centres, width = slice", np.concatenate([slice_centres, np.full(n, slice_width)])),
        ("peak peeling, by centre", _by_centre(_gauss_peel_start(data, n, c_min), n)),
        ("slice centres, width = 2 slices", np.concatenate([slice_centres, np.full(n, 2 * slice_width)])),
        ("slice centres, width = slice/2", np.concatenate([slice_centres, np.full(n, 0.5 * slice_width)])),
    ]
    attempt, tried, log = _run_starts(problem, starts, lb, ub)

    def convert(at: _Attempt) -> NDArray[np.float64]:
        a = at.lin * data.yscale
        live = a > 0.0
        b = np.where(live, at.theta[:n], slice_centres) * data.xrange
        c = np.where(live, np.abs(at.theta[n:]), c_min) * data.xrange
        return np.stack([a, b, c], axis=1).reshape(-1)

    return _finish("gauss", n, data, attempt, tried, log, convert)
