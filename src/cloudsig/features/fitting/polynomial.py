"""poly55 (Appendix A.4): the surface ``z = sum_{i+j<=5} p_ij x^i y^j`` by linear least squares.

:func:`fit_poly_surface` (one SVD solve with column scaling), its bounded-memory variant for
large clouds (incremental QR in chunks of ``POLY_CHUNK_ROWS`` rows) and the cut-off
``POLY_RCOND``. The code reads the constants from this module at call time; set them here, not
on the package. The term order and design matrix are in :mod:`.results` (``_poly_exponents``,
``_poly_design``), which evaluates the surface too.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import (
    FitResult,
    _check_order,
    _failed,
    _poly_design,
    coefficient_names,
    goodness_of_fit,
)

#: Clouds with more points than this fit Poly(5,5) in chunks of this many rows (bounded memory).
POLY_CHUNK_ROWS = 250_000
#: Relative singular-value cut-off for the poly55 design matrix (column-equilibrated).
POLY_RCOND = 1e-10


def fit_poly_surface(points: ArrayLike, degree: int = 5) -> FitResult:
    """Fit MATLAB's ``poly55`` surface ``z = sum_{i+j<=degree} p_ij x^i y^j`` (Appendix A.4).

    Linear least squares on the columns ``x^i y^j`` of the (normalized) cloud's coordinates,
    coefficients in MATLAB's order (:func:`coefficient_names`).  The columns are scaled to unit
    norm before the SVD solve (``numpy.linalg.lstsq``, relative cut-off ``POLY_RCOND``) and the
    scaling undone afterwards, so the rank decision does not depend on the cloud's units.  A
    singular system (points on a line in xy, a vertical plane, fewer than 21 points) gives the
    minimum-norm solution (in the scaled columns), ``status == "ok"`` and the message
    ``"rank-deficient: rank r of 21"``; ``rank`` is recorded in every case.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        The cloud (x, y, z); z is the response.
    degree : int
        Total degree (5 for poly55).

    Raises
    ------
    ValueError
        If points is not (n, 3) with n >= 3, or is not finite.
    """
    d = _check_order(degree, "degree")
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise ValueError(f"points must have shape (n, 3), got {pts.shape}")
    if pts.shape[0] < 3:
        raise ValueError(f"need at least 3 points to fit a surface, got {pts.shape[0]}")
    if not np.isfinite(pts).all():
        raise ValueError("points must be finite")
    names = coefficient_names("poly", d)
    if pts.shape[0] > POLY_CHUNK_ROWS:
        return _fit_poly_chunked(pts, d, names)
    x, y, z = pts[:, 0], pts[:, 1], pts[:, 2]
    design = _poly_design(x, y, d)
    norms = np.sqrt(np.einsum("ij,ij->j", design, design))
    safe = np.where(norms > 0.0, norms, 1.0)
    try:
        sol, _, rank, _ = np.linalg.lstsq(design / safe, z, rcond=POLY_RCOND)
    except np.linalg.LinAlgError as exc:
        return _failed("poly", d, 1, f"least squares failed: {exc}")
    coeffs = np.where(norms > 0.0, sol / safe, 0.0)
    r2, rmse = goodness_of_fit(z, design @ coeffs)
    return _poly_result(d, names, coeffs, r2, rmse, int(rank))


def _fit_poly_chunked(pts: NDArray[np.float64], d: int, names: tuple[str, ...]) -> FitResult:
    """The same least-squares problem for very large clouds, in bounded memory.

    The design matrix is built ``POLY_CHUNK_ROWS`` rows at a time: one pass for the column
    norms, one for an incremental QR of ``[design / norms | z]`` (its R factor has the scaled
    design's singular values, so the rank decision and the minimum-norm solution are those of
    the one-shot solve), one for R² and RMSE.
    """
    chunks = [slice(i, i + POLY_CHUNK_ROWS) for i in range(0, pts.shape[0], POLY_CHUNK_ROWS)]
    norms2 = sum(np.einsum("ij,ij->j", a, a) for a in (_poly_design(pts[c, 0], pts[c, 1], d) for c in chunks))
    norms = np.sqrt(norms2)
    safe = np.where(norms > 0.0, norms, 1.0)
    p = len(names)
    r_factor = np.zeros((0, p + 1))
    for c in chunks:
        block = np.column_stack([_poly_design(pts[c, 0], pts[c, 1], d) / safe, pts[c, 2]])
        r_factor = np.linalg.qr(np.vstack([r_factor, block]), mode="r")
    try:
        sol, _, rank, _ = np.linalg.lstsq(r_factor[:p, :p], r_factor[:p, p], rcond=POLY_RCOND)
    except np.linalg.LinAlgError as exc:
        return _failed("poly", d, 1, f"least squares failed: {exc}")
    coeffs = np.where(norms > 0.0, sol / safe, 0.0)
    z = pts[:, 2]
    sse = sum(float(np.sum((z[c] - _poly_design(pts[c, 0], pts[c, 1], d) @ coeffs) ** 2)) for c in chunks)
    sst = float(np.sum((z - z.mean()) ** 2))
    r2 = 1.0 - sse / sst if sst > 0.0 else (1.0 if sse <= 1e-6 * float(z @ z) else 0.0)
    return _poly_result(d, names, coeffs, r2, math.sqrt(sse / len(z)), int(rank))


def _poly_result(d: int, names: tuple[str, ...], coeffs: NDArray[np.float64], r2: float, rmse: float, rank: int) -> FitResult:
    p = len(names)
    message = "" if rank == p else f"rank-deficient: rank {rank} of {p}"
    return FitResult("poly", d, names, coeffs, r2, rmse, "ok", 1, message, rank)
