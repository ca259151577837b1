"""gauss8 (Appendix A.1): ``sum_i a_i exp(-((x - b_i)/c_i)^2)``.

The Gaussian basis on a fixed grid of centres and its derivative in the widths, the grid and
:func:`fit_gauss`. The solver is :mod:`.solver`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order
from .solver import (
    SWITCHED_OFF,
    BasisFn,
    DBasisFn,
    _Attempt,
    _finish,
    _prepare,
    _run_starts,
    _VarPro,
)


def _gauss_basis(u: NDArray[np.float64], centres: NDArray[np.float64]) -> tuple[BasisFn, DBasisFn]:
    """Columns ``exp(-((u - b_j) / c_j)^2)`` with the centres ``b`` fixed; ``theta`` = the widths."""
    z0 = u[:, None] - centres
    cols = np.arange(centres.size)[:, None]

    def basis(theta: NDArray[np.float64]) -> NDArray[np.float64]:
        z = z0 / theta
        return np.exp(-(z * z))

    def dbasis(theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        z = z0 / theta
        return (np.exp(-(z * z)) * (2.0 * z * z / theta))[:, :, None], cols  # d/dc_j of column j

    return basis, dbasis


#: Narrowest Gaussian, in bin spacings: a component narrower than one bin fits the sampling
#: noise of single bins, not the shape of the distribution (c is the 1/e half width).
GAUSS_MIN_WIDTH_BINS = 1.0
#: Widest Gaussian, in slices of the support (see :func:`slice_centres`): a wider component
#: would describe the parts of the distribution that belong to its neighbours.
GAUSS_MAX_WIDTH_SLICES = 2.0


def slice_centres(lo: float, hi: float, n: int) -> NDArray[np.float64]:
    """The centres of the ``n`` equal slices of ``[lo, hi]``: the grid of the gauss components."""
    edges = np.linspace(lo, hi, n + 1)
    return 0.5 * (edges[:-1] + edges[1:])


def fit_gauss(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``gauss<order>``: ``sum_i a_i exp(-((x - b_i)/c_i)^2)`` (Appendix A.1).

    The fit is posed so that every coefficient means the same thing for every histogram
    (docs/deviations.md, "Well-posed Gaussian and sinusoid fits"):

    * the support (the x range widened by half a bin on each side) is cut into ``order``
      equal slices, and Gaussian i is centred on slice i: ``b_i`` is the slice centre, so
      component i always describes the same part of the distribution (free centres trade
      off against the widths from one sample of an object to the next);
    * amplitudes ``a >= 0`` (non-negative least squares inside the variable projection): a
      histogram is a mixture of non-negative bumps, and no two components can cancel;
    * widths ``c`` in ``[GAUSS_MIN_WIDTH_BINS`` bins, ``GAUSS_MAX_WIDTH_SLICES`` slices``]``:
      no sub-bin spikes, and no component spread over its neighbours' slices.

    Variable projection over the widths, trust-region reflective with the analytic Jacobian.
    Starts: every width one slice; on failure half a slice, then two slices.  A component
    the fit switches off (``a = 0``, or at most ``SWITCHED_OFF`` of the largest amplitude) is
    reported with ``c`` = the narrowest width.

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
    centres = slice_centres(lo, hi, n)
    slice_width = (hi - lo) / n
    c_min = GAUSS_MIN_WIDTH_BINS * data.spacing
    c_max = max(GAUSS_MAX_WIDTH_SLICES * slice_width, 2.0 * c_min)
    basis, dbasis = _gauss_basis(data.u, centres)
    problem = _VarPro(data.v, basis, dbasis, nonnegative=True)
    starts = [
        (f"width = {label}", np.full(n, width))
        for label, width in (("slice", slice_width), ("slice/2", 0.5 * slice_width), ("2 slices", 2 * slice_width))
    ]
    attempt, tried, log = _run_starts(problem, starts, np.full(n, c_min), np.full(n, c_max))

    def convert(at: _Attempt) -> NDArray[np.float64]:
        live = at.lin > SWITCHED_OFF * float(np.abs(at.lin).max(initial=0.0))
        a = np.where(live, at.lin, 0.0) * data.yscale
        c = np.where(live, at.theta, c_min) * data.xrange
        return np.stack([a, centres * data.xrange, c], axis=1).reshape(-1)

    return _finish("gauss", n, data, attempt, tried, log, convert)
