"""gauss8 (Appendix A.1): ``sum_i a_i exp(-((x - b_i)/c_i)^2)``, fitted in batches.

The fit is posed so that it has one answer, reached the same way on every machine
(docs/deviations.md, "gauss8: one width per distribution, on a grid"):

* the centres ``b_i`` are fixed on the slice grid (:func:`slice_centres`);
* all components share one width ``c``, chosen from a fixed log-spaced grid of
  ``GAUSS_WIDTH_GRID`` widths between one bin and two slices (:func:`width_grid`);
* the amplitudes are non-negative least squares (NNLS) on that grid of bases.

Every histogram of a batch has the same abscissae, so everything that depends on the basis
alone is computed once per grid and cached (:func:`_basis_tables`): the bases, their Gram
matrices and the pseudo-inverse of the Gram matrix of every subset of components. The NNLS
solution is the cheapest subset whose unconstrained solution is positive (the optimum of a
convex problem with its active set known), so the fit of a whole batch is a few stacked
products and one comparison per (width, subset). The choice is made with a tolerance
(``GAUSS_TIE_RTOL``): candidates within it of the best are equal, and the narrowest width
with the fewest components wins, so last-bit differences between kernels do not move it.
The chosen width is an exact grid value; the amplitudes are re-solved on the chosen columns.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _check_order, _failed
from .solver import SWITCHED_OFF, _Attempt, _finish, _one_histogram, _prepare_batch, _Scaled

#: Narrowest Gaussian, in bin spacings: a component narrower than one bin fits the sampling
#: noise of single bins, not the shape of the distribution (c is the 1/e half width).
GAUSS_MIN_WIDTH_BINS = 1.0
#: Widest Gaussian, in slices of the support (see :func:`slice_centres`): a wider component
#: would describe the parts of the distribution that belong to its neighbours.
GAUSS_MAX_WIDTH_SLICES = 2.0
#: Widths of the grid the shared width is chosen from (log-spaced, both bounds included).
GAUSS_WIDTH_GRID = 48
#: Candidates whose cost is within this fraction of ``|v|^2`` of the best are ties.
GAUSS_TIE_RTOL = 1e-9
#: The most components the subset enumeration allows (2**order - 1 subsets).
GAUSS_MAX_ORDER = 10
#: Histograms solved together in one stacked product (bounds the working memory).
GAUSS_CHUNK_ROWS = 32


def slice_centres(lo: float, hi: float, n: int) -> NDArray[np.float64]:
    """The centres of the ``n`` equal slices of ``[lo, hi]``: the grid of the gauss components."""
    edges = np.linspace(lo, hi, n + 1)
    return 0.5 * (edges[:-1] + edges[1:])


def width_grid(spacing: float, slice_width: float) -> NDArray[np.float64]:
    """The candidate widths (scaled units): ``GAUSS_WIDTH_GRID`` log-spaced values from
    ``GAUSS_MIN_WIDTH_BINS`` bins to ``GAUSS_MAX_WIDTH_SLICES`` slices (at least twice the
    narrowest)."""
    c_min = GAUSS_MIN_WIDTH_BINS * spacing
    c_max = max(GAUSS_MAX_WIDTH_SLICES * slice_width, 2.0 * c_min)
    return np.geomspace(c_min, c_max, GAUSS_WIDTH_GRID)


@functools.lru_cache(maxsize=32)
def _subsets(n: int) -> NDArray[np.bool_]:
    """Every non-empty subset of ``n`` components as a boolean mask (S, n), fewest first."""
    masks = ((np.arange(1, 2**n)[:, None] >> np.arange(n)) & 1).astype(bool)
    order = np.lexsort((np.arange(len(masks)), masks.sum(axis=1)))
    return masks[order]


@functools.lru_cache(maxsize=16)
def _basis_tables(u_bytes: bytes, n: int, tables_key: tuple) -> tuple:
    """For the abscissae ``u`` (scaled) and ``n`` components: the centres, the width grid, the
    bases (G, m, n) and, per (width, subset), the pseudo-inverse of the subset's Gram matrix
    zero-padded to (n, n): shape (G, S, n, n). ``tables_key`` carries the module constants
    so that changing one rebuilds the tables."""
    u = np.frombuffer(u_bytes, dtype=np.float64)
    spacing = float(u[-1] - u[0]) / (u.size - 1)
    lo, hi = float(u[0]) - 0.5 * spacing, float(u[-1]) + 0.5 * spacing
    centres = slice_centres(lo, hi, n)
    widths = width_grid(spacing, (hi - lo) / n)
    z = (u[None, :, None] - centres[None, None, :]) / widths[:, None, None]
    bases = np.exp(-(z * z))  # (G, m, n)
    gram = np.einsum("gmk,gml->gkl", bases, bases)
    masks = _subsets(n)
    pair = masks[:, :, None] & masks[:, None, :]  # (S, n, n)
    padded = np.where(pair[None], gram[:, None], 0.0)
    inverses = np.linalg.pinv(padded, rcond=1e-12, hermitian=True) * pair[None]
    return centres, widths, bases, inverses, masks


def _choose(
    v: NDArray[np.float64], bases: NDArray[np.float64], inverses: NDArray[np.float64], masks: NDArray[np.bool_]
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Per row of ``v`` (B, m): the width index and subset index of the NNLS optimum over the
    grid, ties (``GAUSS_TIE_RTOL``) going to the narrowest width, then the fewest components.
    Subset index ``-1`` is the empty fit (every amplitude zero)."""
    g_count, s_count, n, _ = inverses.shape
    moments = np.einsum("bm,gmk->gbk", v, bases)  # Phi_g^T v, (G, B, n)
    # (G, B, S*n): every subset's solution, the inactive components exactly zero
    solutions = moments @ inverses.reshape(g_count, s_count * n, n).transpose(0, 2, 1)
    solutions = solutions.reshape(g_count, -1, s_count, n)
    inactive = np.where(masks, 0.0, np.inf)  # (S, n): an inactive component is never negative
    feasible = (solutions + inactive).min(axis=3) > 0.0  # (G, B, S)
    explained = np.einsum("gbsn,gbn->gbs", solutions, moments)
    norm2 = np.einsum("bm,bm->b", v, v)
    cost = np.where(feasible, norm2[None, :, None] - explained, np.inf)
    flat = cost.transpose(1, 0, 2).reshape(len(v), g_count * s_count)  # (B, G*S), width-major
    margin = flat.min(axis=1) + GAUSS_TIE_RTOL * norm2
    empty = norm2 <= margin  # the empty fit has the fewest components of all
    g_index, s_index = np.divmod(np.argmax(flat <= margin[:, None], axis=1), s_count)
    return g_index, np.where(empty, -1, s_index)


def fit_gauss_batch(x: ArrayLike, ys: ArrayLike, order: int = 8) -> list[FitResult]:
    """Fit MATLAB's ``gauss<order>`` (Appendix A.1) to every row of ``ys`` on the shared bin
    centres ``x``, as posed in this module's docstring.

    Parameters
    ----------
    x : array_like, shape (m,)
        Bin centres (descriptor units), shared by the batch. ``m >= 3``, finite, not constant.
    ys : array_like, shape (B, m)
        One histogram (probabilities per bin) per row.
    order : int
        Number of Gaussians (8 in the dissertation; at most ``GAUSS_MAX_ORDER``).

    Returns
    -------
    list of FitResult
        One per row, coefficients ``a1 b1 c1 ... an bn cn`` in the units of ``x`` and ``y``,
        ordered by slice. A component that is off (``a = 0``, or at most ``SWITCHED_OFF`` of
        the largest amplitude) is reported with ``c`` = the narrowest width. A row's result
        does not depend on the other rows of the batch.

    Raises
    ------
    ValueError
        Wrong shapes, fewer than 3 points, non-finite input, zero x range, bad order.
    """
    n = _check_order(order)
    if n > GAUSS_MAX_ORDER:
        raise ValueError(f"gauss order must be at most {GAUSS_MAX_ORDER}, got {order}")
    rows = _prepare_batch(x, ys)
    if not rows:
        return []
    u = rows[0].u
    key = (GAUSS_WIDTH_GRID, GAUSS_MIN_WIDTH_BINS, GAUSS_MAX_WIDTH_SLICES)
    centres, widths, bases, inverses, masks = _basis_tables(np.ascontiguousarray(u).tobytes(), n, key)
    results: list[FitResult] = []
    for start in range(0, len(rows), GAUSS_CHUNK_ROWS):
        chunk = rows[start : start + GAUSS_CHUNK_ROWS]
        v = np.stack([row.v for row in chunk])
        g_index, s_index = _choose(v, bases, inverses, masks)
        for row, g, s in zip(chunk, g_index, s_index):
            active = masks[s] if s >= 0 else np.zeros(n, dtype=bool)
            results.append(_gauss_result(row, n, centres, widths, bases[g], int(g), active))
    return results


def _gauss_result(
    data: _Scaled, n: int, centres: NDArray[np.float64], widths: NDArray[np.float64],
    basis: NDArray[np.float64], g: int, active: NDArray[np.bool_],
) -> FitResult:
    """One row's :class:`FitResult`: the amplitudes re-solved on the chosen columns."""
    lin = np.zeros(n)
    if active.any():
        lin[active] = np.linalg.lstsq(basis[:, active], data.v, rcond=None)[0]
    if not np.isfinite(lin).all():
        return _failed("gauss", n, 1, "non-finite amplitudes on the width grid")
    residual = basis @ lin - data.v
    theta = np.full(n, widths[g])
    attempt = _Attempt(theta, lin, 0.5 * float(residual @ residual), True, int(active.sum()),
                       int(active.sum()), f"the width grid (width {g + 1} of {widths.size}, NNLS)")

    def convert(at: _Attempt) -> NDArray[np.float64]:
        live = at.lin > SWITCHED_OFF * float(np.abs(at.lin).max(initial=0.0))
        a = np.where(live, at.lin, 0.0) * data.yscale
        c = np.where(live, at.theta, widths[0]) * data.xrange
        return np.stack([a, centres * data.xrange, c], axis=1).reshape(-1)

    return _finish("gauss", n, data, attempt, 1, [], convert)


def fit_gauss(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``gauss<order>`` to one histogram: :func:`fit_gauss_batch` of one row
    (the same values as the same row in any batch). See it for parameters and errors."""
    return fit_gauss_batch(x, _one_histogram(x, y), order)[0]
