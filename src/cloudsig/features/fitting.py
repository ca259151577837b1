"""Approximation functions of Appendix A: gauss8, sin8, fourier8 curve fits and the poly55 surface.

The dissertation names its models after MATLAB's Curve Fitting Toolbox library models
(``gauss8``, ``sin8``, ``fourier8``, ``poly55``; Appendix A.1-A.4).  This module reproduces what
MATLAB's ``fit`` does with them (see ``REFERENCE-NOTES.md``, "Curve fitting"):

* **Separable least squares (variable projection).**  Only the nonlinear coefficients are
  optimized (gauss: centres ``b`` and widths ``c``; sin: frequencies ``b``; fourier: ``w``); the
  linear ones (amplitudes, Fourier ``a_i``/``b_i``) are the linear least-squares solution for the
  current nonlinear ones.  The nonlinear problem is solved with
  :func:`scipy.optimize.least_squares` (trust-region reflective, MATLAB's default family) with
  the analytic Golub-Pereyra Jacobian of the projected residual.
* **MATLAB's start-point heuristics** (gauss: peak peeling; sin: repeated FFT peak of the
  residual; fourier: FFT peak ``w_peak`` and the best of ``w_peak / k``), followed by
  alternative start points when an attempt fails (raises, goes non-finite, or exhausts its
  evaluation budget).
* **Canonical coefficient order** (MATLAB's is whatever its heuristic found): Gaussians sorted
  by centre with ``c > 0``; sinusoids sorted by frequency with ``a >= 0`` and the phase wrapped
  to ``(-pi, pi]``; Fourier ``w > 0``.

Units.  ``x`` is whatever the caller passes, normally the histogram bin centres in the
descriptor's units (cube sides for distances, radians for angles); ``y`` is the probability
per bin.  Both rescale the coefficients, so callers must keep them fixed across objects.
Internally ``x`` is divided by its range and ``y`` by its largest magnitude (exact change of
variables; results are reported in the caller's units).

Only numpy is imported at module level; scipy is imported inside the fitting functions.
Departures from the text and from MATLAB are listed in ``docs/deviations.d/fitting.md``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CURVE_MODELS",
    "MODELS",
    "FitResult",
    "coefficient_names",
    "evaluate",
    "evaluate_poly",
    "fit_fourier",
    "fit_gauss",
    "fit_poly_surface",
    "fit_sin",
    "goodness_of_fit",
]

MODELS: tuple[str, ...] = ("gauss", "sin", "fourier", "poly")
CURVE_MODELS: tuple[str, ...] = ("gauss", "sin", "fourier")
STATUSES: tuple[str, ...] = ("ok", "not_converged", "failed")

#: MATLAB ``fit`` defaults are TolFun = TolX = 1e-6, MaxIter 400, MaxFunEvals 600.
FTOL = 1e-6
XTOL = 1e-6
GTOL = 1e-8
MAX_NFEV = 400
#: Residual evaluations allowed for all start points of one fit together (time budget).
TOTAL_NFEV = 1000
#: Stall test (a windowed TolFun): stop when the cost fell by less than STALL_RTOL (relative)
#: over the last STALL_WINDOW iterations.  Counts as converged ("stalled").
STALL_WINDOW = 50
STALL_RTOL = 1e-3

_EPS = float(np.finfo(np.float64).eps)
#: Relative singular-value cut-off of the inner linear solves of the curve fits. 1e-6 drops
#: near-collinear component pairs whose huge, cancelling amplitudes would make unstable
#: features (measured: the largest |a| shrinks by 1e3-1e6 for a loss of ~5e-4 in mean R^2);
#: None would be numpy.linalg.lstsq's default eps * max(m, n), no regularization (as MATLAB).
INNER_RCOND: float | None = 1e-6
#: Lower bound of the Fourier fundamental w, in full periods over the x range: 1 means the
#: fundamental period is at most the support. Lower frequencies make the harmonics nearly
#: collinear over the range, and their fitted amplitudes huge and unstable between objects.
FOURIER_MIN_PERIODS = 1.0
#: Points of the log-spaced grid of Fourier start frequencies (besides the FFT-peak starts).
FOURIER_GRID_POINTS = 32
#: Clouds with more points than this fit Poly(5,5) in chunks of this many rows (bounded memory).
POLY_CHUNK_ROWS = 250_000
#: Relative singular-value cut-off for the poly55 design matrix (column-equilibrated).
POLY_RCOND = 1e-10
#: A fit whose largest |amplitude| exceeds this multiple of max |y| is flagged in its message
#: (cancelling near-collinear components, the classic gauss8 / sin8 pathology).
CANCEL_RATIO = 100.0


# --------------------------------------------------------------------------------------------
# Result type and naming
# --------------------------------------------------------------------------------------------
def _json_float(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def _from_json_float(value: float | None) -> float:
    return float("nan") if value is None else float(value)


@dataclass(frozen=True, eq=False)
class FitResult:
    """The outcome of one Appendix A approximation (a curve or the poly55 surface).

    Attributes
    ----------
    model : {"gauss", "sin", "fourier", "poly"}
    order : int
        Number of terms (curves) or the total degree (poly).
    coefficient_names : tuple of str
        MATLAB's coefficient names in MATLAB's order, see :func:`coefficient_names`.
    coefficients : ndarray
        Values aligned with ``coefficient_names`` in the caller's units (read-only copy); all
        NaN when ``status == "failed"``.
    r2 : float
        ``1 - SSE/SST`` (NaN if failed; for ``SST == 0`` it is 1 when ``SSE`` is ~0, else 0).
    rmse : float
        ``sqrt(SSE / n)`` (NaN if failed).
    status : {"ok", "not_converged", "failed"}
        ``not_converged``: every attempt hit the evaluation budget; the best finite one is kept.
    n_starts : int
        Number of start points tried.
    message : str
        Human-readable account of how the result was reached (or why it failed).
    rank : int or None
        Numerical rank of the poly55 design matrix (None for the curves).
    """

    model: str
    order: int
    coefficient_names: tuple[str, ...]
    coefficients: NDArray[np.float64]
    r2: float
    rmse: float
    status: str
    n_starts: int
    message: str = ""
    rank: int | None = None

    def __post_init__(self) -> None:
        coeffs = np.array(self.coefficients, dtype=np.float64).reshape(-1)
        coeffs.setflags(write=False)
        object.__setattr__(self, "coefficients", coeffs)
        object.__setattr__(self, "coefficient_names", tuple(self.coefficient_names))
        if len(self.coefficient_names) != coeffs.size:
            raise ValueError(
                f"{len(self.coefficient_names)} coefficient names for {coeffs.size} coefficients"
            )
        if self.model not in MODELS:
            raise ValueError(f"unknown model {self.model!r}; expected one of {MODELS}")
        if self.status not in STATUSES:
            raise ValueError(f"unknown status {self.status!r}; expected one of {STATUSES}")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FitResult):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    __hash__ = None  # type: ignore[assignment]

    @property
    def ok(self) -> bool:
        """True when the fit converged (``status == "ok"``)."""
        return self.status == "ok"

    def as_mapping(self) -> dict[str, float]:
        """Coefficient name -> value (NaN kept as NaN)."""
        return {n: float(v) for n, v in zip(self.coefficient_names, self.coefficients)}

    def to_dict(self) -> dict[str, Any]:
        """JSON-friendly dict; every non-finite number becomes ``None``."""
        return {
            "model": self.model,
            "order": int(self.order),
            "coefficient_names": list(self.coefficient_names),
            "coefficients": [_json_float(v) for v in self.coefficients],
            "r2": _json_float(self.r2),
            "rmse": _json_float(self.rmse),
            "status": self.status,
            "n_starts": int(self.n_starts),
            "message": self.message,
            "rank": None if self.rank is None else int(self.rank),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> FitResult:
        """Inverse of :meth:`to_dict` (``None`` -> NaN)."""
        return cls(
            model=str(data["model"]),
            order=int(data["order"]),
            coefficient_names=tuple(data["coefficient_names"]),
            coefficients=np.array(
                [_from_json_float(v) for v in data["coefficients"]], dtype=np.float64
            ),
            r2=_from_json_float(data.get("r2")),
            rmse=_from_json_float(data.get("rmse")),
            status=str(data["status"]),
            n_starts=int(data.get("n_starts", 0)),
            message=str(data.get("message", "")),
            rank=None if data.get("rank") is None else int(data["rank"]),
        )


def _poly_exponents(degree: int) -> list[tuple[int, int]]:
    """MATLAB polyXY term order: by total degree, then decreasing power of x."""
    return [(d - j, j) for d in range(degree + 1) for j in range(d + 1)]


def _check_order(order: int, name: str = "order") -> int:
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 1:
        raise ValueError(f"{name} must be a positive integer, got {order!r}")
    return int(order)


def coefficient_names(model: str, order: int | None = None) -> tuple[str, ...]:
    """MATLAB's coefficient names, in MATLAB's order (Appendix A; REFERENCE-NOTES table).

    ``gauss``/``sin``: ``a1 b1 c1 ... an bn cn``; ``fourier``: ``a0 a1 b1 ... an bn w``;
    ``poly`` (degree ``order``, default 5, i.e. poly55): ``p00 p10 p01 p20 p11 p02 ...``.
    ``order`` defaults to 8 for the curves.
    """
    if model in ("gauss", "sin"):
        n = _check_order(8 if order is None else order)
        return tuple(f"{p}{i}" for i in range(1, n + 1) for p in "abc")
    if model == "fourier":
        n = _check_order(8 if order is None else order)
        return ("a0", *(f"{p}{i}" for i in range(1, n + 1) for p in "ab"), "w")
    if model == "poly":
        d = _check_order(5 if order is None else order, "degree")
        if d > 9:
            raise ValueError("poly degree above 9 has no MATLAB name (pIJ with single digits)")
        return tuple(f"p{i}{j}" for i, j in _poly_exponents(d))
    raise ValueError(f"unknown model {model!r}; expected one of {MODELS}")


# --------------------------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------------------------
def _curve_order(model: str, n_coeffs: int) -> int:
    if model in ("gauss", "sin"):
        if n_coeffs < 3 or n_coeffs % 3:
            raise ValueError(f"{model} needs 3*order coefficients, got {n_coeffs}")
        return n_coeffs // 3
    if model == "fourier":
        if n_coeffs < 4 or n_coeffs % 2:
            raise ValueError(f"fourier needs 2*order + 2 coefficients, got {n_coeffs}")
        return (n_coeffs - 2) // 2
    raise ValueError(f"unknown curve model {model!r}; expected one of {CURVE_MODELS}")


def evaluate(model: str, coefficients: ArrayLike | FitResult, x: ArrayLike) -> NDArray[np.float64]:
    """Evaluate an Appendix A model at ``x`` with coefficients in MATLAB's order.

    gauss: ``sum a_i exp(-((x - b_i)/c_i)^2)``; sin: ``sum a_i sin(b_i x + c_i)``;
    fourier: ``a0 + sum a_i cos(i w x) + b_i sin(i w x)``.  For ``poly``, ``x`` is an
    ``(n, 2)`` (or ``(n, 3)``, z ignored) array of points; see :func:`evaluate_poly`.
    ``coefficients`` may also be a :class:`FitResult` (its model must match).
    """
    if isinstance(coefficients, FitResult):
        if coefficients.model != model:
            raise ValueError(f"FitResult is a {coefficients.model} fit, not {model}")
        coefficients = coefficients.coefficients
    p = np.asarray(coefficients, dtype=np.float64).reshape(-1)
    if model == "poly":
        pts = np.asarray(x, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] not in (2, 3):
            raise ValueError("poly evaluation needs points of shape (n, 2) or (n, 3)")
        return evaluate_poly(p, pts[:, 0], pts[:, 1])
    n = _curve_order(model, p.size)
    xv = np.asarray(x, dtype=np.float64)
    xs = xv.reshape(-1, 1)
    with np.errstate(all="ignore"):
        if model == "gauss":
            a, b, c = p[0::3], p[1::3], p[2::3]
            out = (a * np.exp(-(((xs - b) / c) ** 2))).sum(axis=1)
        elif model == "sin":
            a, b, c = p[0::3], p[1::3], p[2::3]
            out = (a * np.sin(b * xs + c)).sum(axis=1)
        else:
            w = p[-1]
            k = np.arange(1, n + 1)
            arg = xs * (k * w)
            out = p[0] + (p[1:-1:2] * np.cos(arg) + p[2:-1:2] * np.sin(arg)).sum(axis=1)
    return out.reshape(xv.shape)


def _poly_design(x: NDArray[np.float64], y: NDArray[np.float64], degree: int) -> NDArray:
    # Powers 0 and 1 are exact (pow(x, 0) == 1, pow(x, 1) == x) and not computed; the others
    # come from one broadcast ``**`` over at least two exponents, as before (numpy takes its
    # scalar pow loop for that; a single exponent or a per-column np.power takes a SIMD loop
    # that differs in the last ulp). The products are written column by column from
    # contiguous power rows, ~5x faster than stacking strided columns (same values).
    def powers(v: NDArray[np.float64]) -> NDArray[np.float64]:
        out = np.empty((degree + 1, v.shape[0]), dtype=np.result_type(v, np.float64))
        out[0] = 1.0
        out[1] = v
        if degree >= 2:
            low = 2 if degree >= 3 else 1
            out[low:] = (v[:, None] ** np.arange(low, degree + 1)).T
        return out

    xp, yp = powers(x), powers(y)
    exponents = _poly_exponents(degree)
    design = np.empty((x.shape[0], len(exponents)), dtype=np.result_type(xp, yp))
    for column, (i, j) in enumerate(exponents):
        np.multiply(xp[i], yp[j], out=design[:, column])
    return design


def evaluate_poly(coefficients: ArrayLike, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
    """Evaluate ``z = sum p_ij x^i y^j`` (MATLAB polyNN order, Appendix A.4) at ``(x, y)``.

    The degree is inferred from the number of coefficients ((d+1)(d+2)/2; 21 for poly55).
    """
    p = np.asarray(coefficients, dtype=np.float64).reshape(-1)
    d = round((math.sqrt(8 * p.size + 1) - 3) / 2)
    if (d + 1) * (d + 2) // 2 != p.size or d < 1:
        raise ValueError(f"{p.size} is not a triangular number of polynomial coefficients")
    xv = np.asarray(x, dtype=np.float64)
    yv = np.broadcast_to(np.asarray(y, dtype=np.float64), xv.shape)
    with np.errstate(all="ignore"):
        out = _poly_design(xv.reshape(-1), yv.reshape(-1), d) @ p
    return out.reshape(xv.shape)


def goodness_of_fit(y: ArrayLike, y_hat: ArrayLike) -> tuple[float, float]:
    """``(r2, rmse)`` with ``r2 = 1 - SSE/SST`` and ``rmse = sqrt(SSE/n)`` (MATLAB's gof).

    When ``SST == 0`` (constant data) R² is undefined; we return 1 if the fit reproduces the
    data to a relative RMS error of 1e-3 (``SSE <= 1e-6 * sum(y^2)``) and 0 otherwise.
    """
    yv = np.asarray(y, dtype=np.float64).reshape(-1)
    fv = np.asarray(y_hat, dtype=np.float64).reshape(-1)
    resid = yv - fv
    sse = float(resid @ resid)
    if not math.isfinite(sse):
        return float("nan"), float("nan")
    dev = yv - yv.mean()
    sst = float(dev @ dev)
    rmse = math.sqrt(sse / yv.size)
    if sst > 0.0:
        return 1.0 - sse / sst, rmse
    return (1.0 if sse <= 1e-300 + 1e-6 * float(yv @ yv) else 0.0), rmse


# --------------------------------------------------------------------------------------------
# Input handling
# --------------------------------------------------------------------------------------------
def _check_xy(x: ArrayLike, y: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    xv = np.asarray(x, dtype=np.float64)
    yv = np.asarray(y, dtype=np.float64)
    if xv.ndim != 1 or yv.ndim != 1:
        raise ValueError(f"x and y must be 1-D, got shapes {xv.shape} and {yv.shape}")
    if xv.size != yv.size:
        raise ValueError(f"x and y differ in length ({xv.size} vs {yv.size})")
    if xv.size < 3:
        raise ValueError(f"need at least 3 points to fit a curve, got {xv.size}")
    if not (np.isfinite(xv).all() and np.isfinite(yv).all()):
        raise ValueError("x and y must be finite")
    if not float(xv.max() - xv.min()) > 0.0:
        raise ValueError("x has zero range (all values equal)")
    return xv, yv


@dataclass
class _Scaled:
    """Sorted data with ``u = x / R`` (R = x range) and ``v = y / s`` (s = max |y|)."""

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    u: NDArray[np.float64]
    v: NDArray[np.float64]
    xrange: float
    yscale: float

    @property
    def m(self) -> int:
        return int(self.u.size)

    @property
    def spacing(self) -> float:
        """Mean sample spacing in u."""
        return float(self.u[-1] - self.u[0]) / (self.m - 1)

    def uniform(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(u, v) on a uniform grid of the same size (interpolated if the input is not)."""
        grid = np.linspace(self.u[0], self.u[-1], self.m)
        if np.allclose(self.u, grid, rtol=0.0, atol=1e-9 * (self.u[-1] - self.u[0])):
            return self.u, self.v
        return grid, np.interp(grid, self.u, self.v)


def _prepare(x: ArrayLike, y: ArrayLike) -> _Scaled:
    xv, yv = _check_xy(x, y)
    order = np.argsort(xv, kind="stable")
    xs, ys = xv[order], yv[order]
    xrange = float(xs[-1] - xs[0])
    yscale = float(np.abs(ys).max())
    if yscale == 0.0:
        yscale = 1.0
    return _Scaled(x=xs, y=ys, u=xs / xrange, v=ys / yscale, xrange=xrange, yscale=yscale)


# --------------------------------------------------------------------------------------------
# Variable projection core
# --------------------------------------------------------------------------------------------
BasisFn = Callable[[NDArray[np.float64]], NDArray[np.float64]]
#: Derivative of the basis: ``(G, cols)`` with ``G[:, k, q] = dPhi[:, cols[k, q]] / dtheta_k``
#: (shape (m, K, q)); every other column of ``dPhi/dtheta_k`` is zero.
DBasisFn = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.intp]]]


class _VarPro:
    """Projected residual ``f(theta) = Phi(theta) lin(theta) - v`` and its Jacobian.

    ``lin(theta) = Phi(theta)^+ v`` is the minimum-norm linear least-squares solution (SVD with
    numpy.lstsq's default cut-off), so rank-deficient bases (collinear components) are handled.
    The Jacobian is the full Golub-Pereyra form
    ``J_k = P_perp D_k lin - (Phi^+)^T D_k^T f`` with ``D_k = dPhi/dtheta_k``, evaluated with
    the sparsity of ``D_k`` (each nonlinear parameter moves only a few columns).
    """

    def __init__(self, v: NDArray[np.float64], basis: BasisFn, dbasis: DBasisFn) -> None:
        self.v = v
        self.basis = basis
        self.dbasis = dbasis
        self.n_solves = 0
        self._key: bytes | None = None

    def _solve(self, theta: NDArray[np.float64]) -> None:
        key = theta.tobytes()
        if key == self._key:
            return
        self.n_solves += 1
        phi = self.basis(theta)
        u_, s, vt = np.linalg.svd(phi, full_matrices=False)
        rcond = max(phi.shape) * _EPS if INNER_RCOND is None else INNER_RCOND
        tol = (s[0] if s.size else 0.0) * rcond
        r = int(np.count_nonzero(s > tol)) if s.size and s[0] > 0.0 else 0
        ur, sr, vr = u_[:, :r], s[:r], vt[:r].T
        lin = vr @ ((ur.T @ self.v) / sr)
        self.f = phi @ lin - self.v
        self.lin, self.ur, self.sr, self.vr, self.rank = lin, ur, sr, vr, r
        self.n_lin = phi.shape[1]
        self._key = key

    def fun(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        self._solve(theta)
        return self.f

    def jac(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        self._solve(theta)
        g, cols = self.dbasis(theta)  # (m, K, q), (K, q)
        da = np.einsum("mkq,kq->mk", g, self.lin[cols])  # D_k lin, (m, K)
        jac = da - self.ur @ (self.ur.T @ da)
        gtf = np.einsum("mkq,m->kq", g, self.f)  # D_k^T f, nonzero entries only
        pinv_t = (self.ur / self.sr) @ self.vr.T  # (Phi^+)^T, (m, p)
        jac -= np.einsum("mkq,kq->mk", pinv_t[:, cols], gtf)
        return jac

    def linear(self, theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], float, int]:
        """Linear coefficients, cost 0.5*||f||^2 and rank of the basis at ``theta``."""
        self._solve(theta)
        return self.lin.copy(), 0.5 * float(self.f @ self.f), self.rank


@dataclass
class _Attempt:
    theta: NDArray[np.float64]
    lin: NDArray[np.float64]
    cost: float
    converged: bool
    rank: int
    n_lin: int
    info: str


_LSQ_STATUS = {
    -2: f"stalled (cost fell < {STALL_RTOL:g} over {STALL_WINDOW} iterations)",
    -1: "improper input",
    0: "max_nfev reached",
    1: "gtol satisfied",
    2: "ftol satisfied",
    3: "xtol satisfied",
    4: "ftol and xtol satisfied",
}


class _StallMonitor:
    """``least_squares`` callback: stop (status -2) when the cost has stalled.

    Stalled means the cost fell by at most ``STALL_RTOL`` (relative) over the last
    ``STALL_WINDOW`` iterations, a windowed form of MATLAB's TolFun that ends the slow crawl
    along the valleys that near-collinear component pairs create.
    """

    def __init__(self) -> None:
        self.history: list[float] = []

    def __call__(self, intermediate_result: Any) -> None:
        h = self.history
        h.append(float(intermediate_result.cost))
        if len(h) > STALL_WINDOW and h[-STALL_WINDOW - 1] - h[-1] <= STALL_RTOL * h[-1]:
            raise StopIteration


def _clip_inside(theta: NDArray, lb: NDArray, ub: NDArray) -> NDArray:
    """Clip a start point into the box, a hair inside so ``least_squares`` accepts it."""
    span = ub - lb
    return np.clip(theta, lb + 1e-10 * span, ub - 1e-10 * span)


def _run_starts(
    problem: _VarPro,
    starts: Sequence[tuple[str, NDArray[np.float64]]],
    lb: NDArray[np.float64],
    ub: NDArray[np.float64],
) -> tuple[_Attempt | None, int, list[str]]:
    """Optimize from each start in turn until one converges with finite values.

    Each attempt may use ``MAX_NFEV`` residual evaluations and all attempts together
    ``TOTAL_NFEV``; an attempt that raises, goes non-finite or exhausts its evaluations moves on
    to the next start.  Returns the finite attempt of lowest cost (normally the converged one
    that ended the search; an earlier unconverged attempt is kept only if it is better), the
    number of starts tried and one log line per start.
    """
    from scipy.optimize import least_squares

    best: _Attempt | None = None
    log: list[str] = []
    tried = 0
    remaining = TOTAL_NFEV
    for label, start in starts:
        if remaining <= 0:
            break
        tried += 1
        budget = min(MAX_NFEV, remaining)
        theta0 = _clip_inside(np.asarray(start, dtype=np.float64), lb, ub)
        monitor = _StallMonitor()
        solves_before = problem.n_solves
        try:
            with np.errstate(all="ignore"):
                res = least_squares(
                    problem.fun,
                    theta0,
                    jac=problem.jac,
                    bounds=(lb, ub),
                    method="trf",
                    ftol=FTOL,
                    xtol=XTOL,
                    gtol=GTOL,
                    max_nfev=budget,
                    x_scale="jac",
                    callback=monitor if STALL_WINDOW > 0 else None,
                )
                theta = np.asarray(res.x, dtype=np.float64)
                lin, cost, rank = problem.linear(theta)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError, RuntimeError) as exc:
            remaining -= max(problem.n_solves - solves_before, 1)
            log.append(f"start {tried} ({label}): raised {type(exc).__name__}: {exc}")
            continue
        remaining -= int(res.nfev)
        finite = bool(np.isfinite(theta).all() and np.isfinite(lin).all() and math.isfinite(cost))
        why = _LSQ_STATUS.get(int(res.status), f"status {res.status}")
        if not finite:
            log.append(f"start {tried} ({label}): non-finite result ({why})")
            continue
        log.append(f"start {tried} ({label}): {why} after {res.nfev} evaluations")
        converged = res.status > 0 or res.status == -2
        attempt = _Attempt(
            theta, lin, cost, converged, rank, problem.n_lin, f"start {tried} ({label})"
        )
        if best is None or attempt.cost < best.cost:
            best = attempt
        if converged:
            break
    return best, tried, log


def _failed(model: str, order: int, tried: int, message: str) -> FitResult:
    """A failed fit: NaN coefficients, R² and RMSE, with the reason in the message."""
    names = coefficient_names(model, order)
    nan = float("nan")
    return FitResult(
        model, order, names, np.full(len(names), nan), nan, nan, "failed", tried, message
    )


def _finish(
    model: str,
    order: int,
    data: _Scaled,
    attempt: _Attempt | None,
    tried: int,
    log: list[str],
    to_coefficients: Callable[[_Attempt], NDArray[np.float64]],
) -> FitResult:
    names = coefficient_names(model, order)
    if attempt is None:
        return _failed(model, order, tried, "all start points failed: " + "; ".join(log))
    coeffs = to_coefficients(attempt)
    if not np.isfinite(coeffs).all():
        return _failed(model, order, tried, "non-finite coefficients; " + "; ".join(log))
    with np.errstate(all="ignore"):
        r2, rmse = goodness_of_fit(data.y, evaluate(model, coeffs, data.x))
    if not math.isfinite(r2):
        return _failed(model, order, tried, "non-finite goodness of fit; " + "; ".join(log))
    status = "ok" if attempt.converged else "not_converged"
    notes = []
    if attempt.converged:
        notes.append(f"converged from {attempt.info}")
    else:
        notes.append(f"not converged; best finite attempt kept: {attempt.info}")
    if attempt.rank < attempt.n_lin:
        notes.append(f"rank-deficient basis: rank {attempt.rank} of {attempt.n_lin}")
    if model in ("gauss", "sin"):
        ratio = float(np.abs(coeffs[0::3]).max()) / max(float(np.abs(data.y).max()), 1e-300)
        if ratio > CANCEL_RATIO:
            notes.append(f"cancelling components: max |a| = {ratio:.3g} x max |y|")
    if data.m < len(names):
        notes.append(f"underdetermined: {data.m} points for {len(names)} coefficients")
    if tried > 1:
        notes.append("; ".join(log))
    return FitResult(model, order, names, coeffs, r2, rmse, status, tried, "; ".join(notes))


# --------------------------------------------------------------------------------------------
# gauss8 (Appendix A.1)
# --------------------------------------------------------------------------------------------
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


def _even_start(data: _Scaled, n: int, width_factor: float) -> NDArray[np.float64]:
    lo, hi = float(data.u[0]), float(data.u[-1])
    spacing = (hi - lo) / n
    b = lo + spacing * (np.arange(n) + 0.5)
    return np.concatenate([b, np.full(n, spacing * width_factor)])


def fit_gauss(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``gauss<order>``: ``sum_i a_i exp(-((x - b_i)/c_i)^2)`` (Appendix A.1).

    Variable projection over ``(b, c)`` (``a`` by linear least squares), trust-region
    reflective with the analytic Jacobian, from MATLAB's peak-peeling start point; on failure
    from evenly spaced centres with widths 1, 2 and 0.5 times their spacing.  Bounds:
    ``c`` in ``[0.1 * bin spacing, 4 * x range]``, ``b`` in the x range padded by half of it on
    each side.  Output sorted by centre ``b``; ``c > 0``.

    Parameters
    ----------
    x, y : array_like, shape (m,)
        Bin centres (descriptor units) and probabilities.  ``m >= 3``, finite.
    order : int
        Number of Gaussians (8 in the dissertation).

    Returns
    -------
    FitResult
        Coefficients ``a1 b1 c1 ... an bn cn`` in the units of ``x`` and ``y``.

    Raises
    ------
    ValueError
        Wrong shapes, fewer than 3 points, non-finite input, zero x range, bad order.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    lo, hi = float(data.u[0]), float(data.u[-1])
    width = hi - lo
    c_min = 0.1 * data.spacing
    lb = np.concatenate([np.full(n, lo - 0.5 * width), np.full(n, c_min)])
    ub = np.concatenate([np.full(n, hi + 0.5 * width), np.full(n, 4.0 * width)])
    basis, dbasis = _gauss_basis(data.u, n)
    problem = _VarPro(data.v, basis, dbasis)
    starts = [
        ("peak peeling", _gauss_peel_start(data, n, c_min)),
        ("even centres, width = spacing", _even_start(data, n, 1.0)),
        ("even centres, width = 2 spacing", _even_start(data, n, 2.0)),
        ("even centres, width = spacing/2", _even_start(data, n, 0.5)),
    ]
    attempt, tried, log = _run_starts(problem, starts, lb, ub)

    def convert(at: _Attempt) -> NDArray[np.float64]:
        b = at.theta[:n] * data.xrange
        c = np.abs(at.theta[n:]) * data.xrange
        a = at.lin * data.yscale
        idx = np.lexsort((c, b))
        return np.stack([a[idx], b[idx], c[idx]], axis=1).reshape(-1)

    return _finish("gauss", n, data, attempt, tried, log, convert)


# --------------------------------------------------------------------------------------------
# sin8 (Appendix A.2)
# --------------------------------------------------------------------------------------------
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


def fit_sin(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``sin<order>``: ``sum_i a_i sin(b_i x + c_i)``, no constant (Appendix A.2).

    Variable projection over the frequencies ``b`` (``b >= 0``, at most the Nyquist frequency
    of the mean bin spacing); the linear part is ``alpha_i sin(b_i x) + beta_i cos(b_i x)``,
    converted to amplitude ``a_i = hypot(alpha, beta) >= 0`` and phase
    ``c_i = atan2(beta, alpha)`` wrapped to ``(-pi, pi]``.  Start: MATLAB's FFT-peak heuristic;
    on failure half-integer and integer numbers of cycles over the x range.  Output sorted by
    frequency.  See :func:`fit_gauss` for parameters and errors.
    """
    n = _check_order(order)
    data = _prepare(x, y)
    span = float(data.u[-1] - data.u[0])
    nyquist = math.pi / data.spacing
    lb = np.zeros(n)
    ub = np.full(n, nyquist)
    basis, dbasis = _sin_basis(data.u, n)
    problem = _VarPro(data.v, basis, dbasis)
    cycles = np.arange(1, n + 1)
    starts = [
        ("FFT peaks", _sin_fft_start(data, n)),
        ("half-integer cycles", np.minimum(math.pi * cycles / span, 0.99 * nyquist)),
        ("integer cycles", np.minimum(2.0 * math.pi * cycles / span, 0.99 * nyquist)),
    ]
    attempt, tried, log = _run_starts(problem, starts, lb, ub)

    def convert(at: _Attempt) -> NDArray[np.float64]:
        alpha, beta = at.lin[0::2] * data.yscale, at.lin[1::2] * data.yscale
        a = np.hypot(alpha, beta)
        c = np.where(a > 0.0, _phase_wrap(np.arctan2(beta, alpha)), 0.0)
        b = np.abs(at.theta) / data.xrange
        idx = np.lexsort((c, a, b))
        return np.stack([a[idx], b[idx], c[idx]], axis=1).reshape(-1)

    return _finish("sin", n, data, attempt, tried, log, convert)


# --------------------------------------------------------------------------------------------
# fourier8 (Appendix A.3)
# --------------------------------------------------------------------------------------------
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


def fit_fourier(x: ArrayLike, y: ArrayLike, order: int = 8) -> FitResult:
    """Fit MATLAB's ``fourier<order>``: ``a0 + sum_i a_i cos(i w x) + b_i sin(i w x)`` (A.3).

    Only ``w`` is optimized (variable projection, 1-D trust region with the analytic
    derivative); ``a0, a_i, b_i`` by linear least squares.  Start (MATLAB): the FFT peak of the
    mean-removed data on a uniform grid gives ``w_peak = 2 pi max(0.5, k) / (x range)``; of
    ``w_peak / k``, ``k = 1..order``, the one with the smallest linear residual is the start,
    the others (by residual) are the alternatives on failure.  ``w`` is bounded to
    ``[pi / (2 order range), Nyquist]`` and reported positive.  See :func:`fit_gauss` for
    parameters and errors.
    """
    n = _check_order(order)
    data = _prepare(x, y)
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
    costs = []
    for w in candidates:
        try:
            with np.errstate(all="ignore"):
                costs.append(problem.linear(np.array([w]))[1])
        except np.linalg.LinAlgError:
            costs.append(math.inf)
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


# --------------------------------------------------------------------------------------------
# poly55 (Appendix A.4)
# --------------------------------------------------------------------------------------------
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
