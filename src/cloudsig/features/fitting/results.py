"""Fit results and the models themselves: :class:`FitResult`, MATLAB's coefficient names,
evaluation of the Appendix A models and MATLAB's goodness of fit.

* :class:`FitResult` and its JSON form (non-finite numbers become ``None``);
* :func:`coefficient_names` (from the study catalog, :mod:`cloudsig.catalog.descriptors`):
  MATLAB's names in MATLAB's order (Appendix A.1-A.4;
  ``REFERENCE-NOTES.md``, "Curve fitting");
* :func:`evaluate` (gauss, sin, fourier, poly) and :func:`evaluate_poly` with the Poly(5,5)
  term order and design matrix (``_poly_exponents``, ``_poly_design``, shared with
  :mod:`.polynomial`);
* :func:`goodness_of_fit`: ``R² = 1 - SSE/SST`` and RMSE, MATLAB's gof;
* ``_failed``: the result of a fit that produced nothing finite.
"""

from __future__ import annotations

import dataclasses

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.catalog.descriptors import CURVE_FAMILIES, FIT_FAMILIES, coefficient_names
from cloudsig.catalog.descriptors import check_order as _check_order  # noqa: F401 (the model modules import it from here)
from cloudsig.catalog.descriptors import curve_order as _curve_order
from cloudsig.catalog.descriptors import poly_exponents as _poly_exponents

MODELS: tuple[str, ...] = tuple(FIT_FAMILIES)
CURVE_MODELS: tuple[str, ...] = CURVE_FAMILIES
STATUSES: tuple[str, ...] = ("ok", "not_converged", "failed")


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

    def rounded(self, digits: int | None) -> FitResult:
        """This fit with its coefficients, R² and RMSE at ``digits`` significant digits, the
        stored precision (:mod:`cloudsig.precision`); ``None`` returns it unchanged."""
        if digits is None:
            return self
        from cloudsig.precision import stored_value, stored_values

        return dataclasses.replace(self, coefficients=stored_values(self.coefficients, digits),
                                   r2=stored_value(self.r2, digits), rmse=stored_value(self.rmse, digits))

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


# --------------------------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------------------------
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


def _failed(model: str, order: int, tried: int, message: str) -> FitResult:
    """A failed fit: NaN coefficients, R² and RMSE, with the reason in the message."""
    names = coefficient_names(model, order)
    nan = float("nan")
    return FitResult(
        model, order, names, np.full(len(names), nan), nan, nan, "failed", tried, message
    )
