"""The fitting machinery shared by the curve models (Appendix A.1-A.3): MATLAB ``fit``-like
separable least squares (``REFERENCE-NOTES.md``, "Curve fitting").

* the tolerances and budgets (``FTOL``, ``XTOL``, ``GTOL``, ``MAX_NFEV``, ``TOTAL_NFEV``,
  ``STALL_WINDOW``, ``STALL_RTOL``), the inner solve's cut-off ``INNER_RCOND`` and the
  cancellation flag ``CANCEL_RATIO``. The code reads them from this module at call time: to
  change one, set it here (``cloudsig.features.fitting.solver.MAX_NFEV = ...``), not on the
  package;
* input checks and the internal scaling ``u = x / (x range)``, ``v = y / max |y|``
  (``_Scaled``, ``_prepare``);
* variable projection (``_VarPro``: the projected residual and its Golub-Pereyra Jacobian);
* the multi-start driver (``_run_starts``, one for both fit styles: ``StartRule``) with its
  stall monitor (``_StallMonitor``) and the start points' move inside the bounds
  (``_inside_bounds``);
* ``_finish``: the attempt kept, converted to a :class:`~.results.FitResult` with its status
  and message.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .results import FitResult, _failed, coefficient_names, evaluate, goodness_of_fit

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
#: Relative singular-value cut-off of the inner linear solves of the curve fits (``_VarPro``):
#: singular values at most INNER_RCOND times the largest are dropped (truncated SVD). 1e-6 drops
#: near-collinear component pairs whose huge, cancelling amplitudes would make unstable
#: features (measured: the largest |a| shrinks by 1e3-1e6 for a loss of ~5e-4 in mean R^2);
#: None would be numpy.linalg.lstsq's default eps * max(m, n), no regularization (as MATLAB).
INNER_RCOND: float | None = 1e-6
#: A fit whose largest |amplitude| exceeds this multiple of max |y| is flagged in its message
#: (cancelling near-collinear components, the classic gauss8 / sin8 pathology).
CANCEL_RATIO = 100.0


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


def _one_histogram(x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
    """One histogram ``y`` as a batch of one row, after checking that ``x`` and ``y`` are 1-D
    (the single-histogram fits are batches of one; the rest is checked with the batch)."""
    yv = np.asarray(y, dtype=np.float64)
    if np.ndim(x) != 1 or yv.ndim != 1:
        raise ValueError(f"x and y must be 1-D, got shapes {np.shape(x)} and {yv.shape}")
    return yv[None, :]


def _prepare(x: ArrayLike, y: ArrayLike) -> _Scaled:
    """:class:`_Scaled` data of one histogram (1-D ``x`` and ``y``, checked)."""
    return _prepare_batch(x, _one_histogram(x, y))[0]


def _prepare_batch(x: ArrayLike, ys: ArrayLike) -> list[_Scaled]:
    """:class:`_Scaled` data of every row of ``ys`` (shape (B, m)) on the shared abscissae ``x``
    (m,): the batch form of the input checks and the scaling, row by row the same values as
    one histogram alone (the scaling is elementwise)."""
    xv = np.asarray(x, dtype=np.float64)
    yv = np.asarray(ys, dtype=np.float64)
    if yv.ndim != 2:
        raise ValueError(f"a batch of histograms must be 2-D (B, m), got shape {yv.shape}")
    for row in yv if len(yv) else np.zeros((1, xv.size)):  # an empty batch: check x alone
        _check_xy(xv, row)
    order = np.argsort(xv, kind="stable")
    xs = xv[order]
    xrange = float(xs[-1] - xs[0])
    u = xs / xrange
    out = []
    for row in yv[:, order]:
        yscale = float(np.abs(row).max())
        if yscale == 0.0:
            yscale = 1.0
        out.append(_Scaled(x=xs, y=row, u=u, v=row / yscale, xrange=xrange, yscale=yscale))
    return out


#: An amplitude at most this fraction of the largest is the round-off of a component that the
#: fit switched off (the non-negative solve of gauss8, a component the data do not hold in
#: sin8): it is reported as ``a = 0``, with the width or phase of a component that is off.
SWITCHED_OFF = 1e-9


# --------------------------------------------------------------------------------------------
# Variable projection core
# --------------------------------------------------------------------------------------------
BasisFn = Callable[[NDArray[np.float64]], NDArray[np.float64]]
#: Derivative of the basis: ``(G, cols)`` with ``G[:, k, q] = dPhi[:, cols[k, q]] / dtheta_k``
#: (shape (m, K, q)); every other column of ``dPhi/dtheta_k`` is zero.
DBasisFn = Callable[[NDArray[np.float64]], tuple[NDArray[np.float64], NDArray[np.intp]]]


#: ``_VarPro``'s default ``rcond``: read ``INNER_RCOND`` at every solve.
_MODULE_RCOND = object()


class _VarPro:
    """Projected residual ``f(theta) = Phi(theta) lin(theta) - v`` and its Jacobian.

    ``lin(theta) = Phi(theta)^+ v`` is the minimum-norm linear least-squares solution of the
    truncated SVD: singular values at most ``INNER_RCOND`` (1e-6) times the largest are dropped
    (``INNER_RCOND = None``: numpy.linalg.lstsq's default cut-off ``eps * max(m, n)``), so
    rank-deficient and near-collinear bases (collinear components) are handled.
    The Jacobian is the full Golub-Pereyra form
    ``J_k = P_perp D_k lin - (Phi^+)^T D_k^T f`` with ``D_k = dPhi/dtheta_k``, evaluated with
    the sparsity of ``D_k`` (each nonlinear parameter moves only a few columns).

    ``rcond`` overrides ``INNER_RCOND`` for this problem (``None``: numpy's cut-off, no
    regularization, as MATLAB's own fits in :mod:`.matlab`); left out, ``INNER_RCOND`` is read
    at every solve.
    """

    def __init__(
        self,
        v: NDArray[np.float64],
        basis: BasisFn,
        dbasis: DBasisFn | None = None,
        rcond: float | None | object = _MODULE_RCOND,
    ) -> None:
        self.v = v
        self.basis = basis
        self.dbasis = dbasis
        self.rcond = rcond
        self.n_solves = 0
        self._key: bytes | None = None

    def _solve(self, theta: NDArray[np.float64]) -> None:
        key = theta.tobytes()
        if key == self._key:
            return
        self.n_solves += 1
        phi = self.basis(theta)
        u_, s, vt = np.linalg.svd(phi, full_matrices=False)
        r = _rank(s, self._rcond(phi.shape))
        ur, sr, vr = u_[:, :r], s[:r], vt[:r].T
        lin = vr @ ((ur.T @ self.v) / sr)
        pinv_t = (ur / sr) @ vr.T  # (Phi^+)^T
        self.f = phi @ lin - self.v
        self.lin, self.ur, self.pinv_t, self.rank = lin, ur, pinv_t, r
        self.n_lin = int(phi.shape[1])
        self._key = key

    def fun(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        self._solve(theta)
        return self.f

    def jac(self, theta: NDArray[np.float64]) -> NDArray[np.float64]:
        if self.dbasis is None:
            raise TypeError("this problem has no basis derivative: only linear() applies")
        self._solve(theta)
        g, cols = self.dbasis(theta)  # (m, K, q), (K, q)
        da = np.einsum("mkq,kq->mk", g, self.lin[cols])  # D_k lin, (m, K)
        jac = da - self.ur @ (self.ur.T @ da)
        gtf = np.einsum("mkq,m->kq", g, self.f)  # D_k^T f, nonzero entries only
        jac -= np.einsum("mkq,kq->mk", self.pinv_t[:, cols], gtf)
        return jac

    def costs(self, thetas: Sequence[NDArray[np.float64]]) -> list[float]:
        """The cost ``0.5 ||f||^2`` at each of ``thetas``, as :meth:`linear` gives it (the same
        bits: the same basis, SVD, cut-off and products), with one stacked SVD for all of them
        instead of one call each; ``inf`` where a solve fails. For ranking start points (the
        Fourier fit ranks 40 start frequencies); it leaves the problem's state alone."""
        factors = self.factors(thetas) if thetas else None
        if factors is None:
            return [self._cost_alone(theta) for theta in thetas]
        return self.costs_of(factors)

    def factors(self, thetas: Sequence[NDArray[np.float64]]) -> list[tuple[NDArray[np.float64], ...]] | None:
        """The basis and its truncated SVD ``(phi, U_r, s_r, V_r)`` at each of ``thetas``, from one
        stacked SVD; ``None`` when that SVD fails. They depend on the abscissae alone, so a
        fit can reuse them for every histogram on the same grid (:meth:`costs_of`)."""
        with np.errstate(all="ignore"):
            phis = np.stack([self.basis(theta) for theta in thetas])
            try:
                u_, s, vt = np.linalg.svd(phis, full_matrices=False)
            except np.linalg.LinAlgError:
                return None
            rcond = self._rcond(phis.shape[1:])
            out = []
            for phi, ui, si, vti in zip(phis, u_, s, vt):
                r = _rank(si, rcond)
                out.append((phi, ui[:, :r], si[:r], vti[:r].T))
        return out

    def costs_of(self, factors: Sequence[tuple[NDArray[np.float64], ...]]) -> list[float]:
        """The cost ``0.5 ||f||^2`` of this problem's data for each of :meth:`factors`."""
        out = []
        with np.errstate(all="ignore"):
            for phi, ur, sr, vr in factors:
                f = phi @ (vr @ ((ur.T @ self.v) / sr)) - self.v
                out.append(0.5 * float(f @ f))
        return out

    def _rcond(self, shape: tuple[int, ...]) -> float:
        """The relative singular-value cut-off of a basis of ``shape``: ``INNER_RCOND`` (read at
        every solve) or this problem's own, numpy's ``eps * max(m, n)`` for ``None``."""
        cut = INNER_RCOND if self.rcond is _MODULE_RCOND else self.rcond
        return max(shape) * _EPS if cut is None else cut

    def _cost_alone(self, theta: NDArray[np.float64]) -> float:
        try:
            with np.errstate(all="ignore"):
                return self.linear(theta)[1]
        except np.linalg.LinAlgError:
            return math.inf

    def linear(self, theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], float, int]:
        """Linear coefficients, cost 0.5*||f||^2 and rank of the basis at ``theta``."""
        self._solve(theta)
        return self.lin.copy(), 0.5 * float(self.f @ self.f), self.rank


def _rank(s: NDArray[np.float64], rcond: float) -> int:
    """How many singular values ``s`` (descending) the truncated SVD keeps: those above
    ``rcond`` times the largest (none when the largest is zero)."""
    if not (s.size and s[0] > 0.0):
        return 0
    return int(np.count_nonzero(s > s[0] * rcond))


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


def _inside_bounds(theta: NDArray, lb: NDArray, ub: NDArray) -> NDArray:
    """A start point moved a hair inside its bounds (``least_squares`` needs a strictly
    feasible one): 1e-10 of the box's width from a bound where both are finite (the default
    fits), else 1e-10 of ``max(1, |bound|)`` from a finite bound (MATLAB's half-open bounds);
    an infinite bound stays infinite."""
    both = np.isfinite(lb) & np.isfinite(ub)
    with np.errstate(invalid="ignore"):
        span = ub - lb
        lo = np.where(both, lb + 1e-10 * span,
                      np.where(np.isfinite(lb), lb + 1e-10 * np.maximum(1.0, np.abs(lb)), -np.inf))
        hi = np.where(both, ub - 1e-10 * span,
                      np.where(np.isfinite(ub), ub - 1e-10 * np.maximum(1.0, np.abs(ub)), np.inf))
    return np.clip(theta, lo, hi)


@dataclass(frozen=True)
class StartRule:
    """How :func:`_run_starts` goes through its start points.

    The default fits try starts until one converges and keep the finite attempt of lowest
    cost, within ``MAX_NFEV`` evaluations a start and ``TOTAL_NFEV`` in all, a stalled cost
    counting as converged (:data:`WELL_POSED`). MATLAB's own fits (:mod:`.matlab`) keep the
    first finite result, converged or not, with MATLAB's budget (``matlab.MATLAB_RULE``).
    None reads the module's setting at call time.
    """

    max_nfev: int | None = None  # a start's evaluations (None: MAX_NFEV)
    total_nfev: float | None = None  # all starts' together (None: TOTAL_NFEV)
    #: a fresh ``least_squares`` callback per start (None: the stall monitor)
    callback: Callable[[], Callable[[Any], None] | None] | None = None
    #: the first finite attempt is the fit (MATLAB), instead of the best until one converges
    first_finite: bool = False
    #: a stop by the callback (status -2) is convergence (a stall), not a cap
    callback_stop_converges: bool = True
    #: status texts that replace :data:`_LSQ_STATUS`' for this rule
    status_text: tuple[tuple[int, str], ...] = ()
    #: the log line of a non-finite result names the optimizer's status
    nonfinite_status: bool = True
    #: an unconverged attempt's ``info`` says why
    unconverged_info: bool = False


WELL_POSED = StartRule()


def _stall_monitor() -> _StallMonitor | None:
    return _StallMonitor() if STALL_WINDOW > 0 else None


def _run_starts(
    problem: _VarPro,
    starts: Sequence[tuple[str, NDArray[np.float64]]],
    lb: NDArray[np.float64],
    ub: NDArray[np.float64],
    rule: StartRule = WELL_POSED,
) -> tuple[_Attempt | None, int, list[str]]:
    """Optimize from each start in turn (moved inside the bounds), as ``rule`` says.

    With the default rule each attempt may use ``MAX_NFEV`` residual evaluations and all
    attempts together ``TOTAL_NFEV``; an attempt that raises, goes non-finite or exhausts its
    evaluations moves on to the next start, and the result is the finite attempt of lowest
    cost (normally the converged one that ended the search; an earlier unconverged attempt is
    kept only if it is better). With ``rule.first_finite`` the first finite attempt is the
    result. Returns the attempt, the number of starts tried and one log line per start.
    """
    from scipy.optimize import least_squares

    per_start = MAX_NFEV if rule.max_nfev is None else rule.max_nfev
    remaining = TOTAL_NFEV if rule.total_nfev is None else rule.total_nfev
    make_callback = _stall_monitor if rule.callback is None else rule.callback
    texts = {**_LSQ_STATUS, **dict(rule.status_text)}
    best: _Attempt | None = None
    log: list[str] = []
    tried = 0
    for label, start in starts:
        if remaining <= 0:
            break
        tried += 1
        budget = min(per_start, remaining)
        theta0 = _inside_bounds(np.asarray(start, dtype=np.float64), lb, ub)
        callback = make_callback()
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
                    callback=callback,
                )
                theta = np.asarray(res.x, dtype=np.float64)
                lin, cost, rank = problem.linear(theta)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError, RuntimeError) as exc:
            remaining -= max(problem.n_solves - solves_before, 1)
            log.append(f"start {tried} ({label}): raised {type(exc).__name__}: {exc}")
            continue
        remaining -= int(res.nfev)
        finite = bool(np.isfinite(theta).all() and np.isfinite(lin).all() and math.isfinite(cost))
        why = texts.get(int(res.status), f"status {res.status}")
        if not finite:
            reason = f" ({why})" if rule.nonfinite_status else ""
            log.append(f"start {tried} ({label}): non-finite result{reason}")
            continue
        log.append(f"start {tried} ({label}): {why} after {res.nfev} evaluations")
        converged = res.status > 0 or (res.status == -2 and rule.callback_stop_converges)
        info = f"start {tried} ({label})"
        if rule.unconverged_info and not converged:
            info += f", {why}"
        attempt = _Attempt(theta, lin, cost, converged, rank, problem.n_lin, info)
        if rule.first_finite:
            return attempt, tried, log
        if best is None or attempt.cost < best.cost:
            best = attempt
        if converged:
            break
    return best, tried, log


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
