"""Approximation functions of Appendix A: gauss8, sin8, fourier8 curve fits and the poly55 surface.

The dissertation names its models after MATLAB's Curve Fitting Toolbox library models
(``gauss8``, ``sin8``, ``fourier8``, ``poly55``; Appendix A.1-A.4).  This package reproduces what
MATLAB's ``fit`` does with them (see ``REFERENCE-NOTES.md``, "Curve fitting"):

* **One engine for batches** (:func:`fit_curve_batch`): every caller hands a batch of
  histograms on shared bin centres to one function per family. Everything that depends on the
  bin centres alone (bases, pseudo-inverses, the Fourier start grid's factors) is computed
  once per grid and cached, and a row's result never depends on the other rows.
* **gauss8** (:mod:`.gaussian`): centres fixed on the slice grid, one width per distribution
  chosen from a fixed grid of widths, non-negative amplitudes; solved exactly (every subset
  of components at every width), so it has one answer on every machine.
* **sin8** (:mod:`.sinusoid`): frequencies fixed on MATLAB's FFT start grid; one linear
  least-squares product (truncated SVD, singular values at most ``solver.INNER_RCOND`` =
  1e-6 times the largest dropped).
* **fourier8** (:mod:`.fourier`): separable least squares (variable projection) in ``w``:
  the linear coefficients are the truncated-SVD solution for the current ``w``, and ``w`` is
  polished by :func:`scipy.optimize.least_squares` (trust-region reflective, MATLAB's default
  family) with the analytic Golub-Pereyra Jacobian, from MATLAB's FFT-peak start ranked with a
  log grid of starts; alternatives when an attempt fails (raises, goes non-finite, or exhausts
  its evaluation budget).
* **Canonical coefficient order** (MATLAB's is whatever its heuristic found): Gaussian i on
  the centre of slice i of the support with ``c > 0``; sinusoid i at ``max(0.5, i - 1)``
  cycles over the support with ``a >= 0`` and the phase wrapped to ``(-pi, pi]``; Fourier
  ``w > 0``.

Units.  ``x`` is whatever the caller passes, normally the histogram bin centres in the
descriptor's units (cube sides for distances, radians for angles); ``y`` is the probability
per bin.  Both rescale the coefficients, so callers must keep them fixed across objects.
Internally ``x`` is divided by its range and ``y`` by its largest magnitude (exact change of
variables; results are reported in the caller's units).

Two fit styles (``fits.style`` of the workflow configuration, :func:`curve_fitters`):
``well_posed`` (the default) is what this docstring describes; ``matlab`` replaces gauss8 and
sin8 by MATLAB's own free fits as the text ran them, free centres, widths and frequencies from
MATLAB's start points within MATLAB's default bounds (:mod:`.matlab`; Section 4.3.5,
Appendix A; docs/deviations.md, "The text's own fits as an overlay"). fourier8 and poly55 are
the same in both.

Modules, by model family:

* :mod:`.results`: :class:`FitResult`, coefficient names, evaluation, goodness of fit;
* :mod:`.solver`: input checks and scaling (one histogram or a batch), variable projection,
  the multi-start driver, tolerances and budgets;
* :mod:`.gaussian` (A.1), :mod:`.sinusoid` (A.2), :mod:`.fourier` (A.3), :mod:`.polynomial`
  (A.4): each family's basis, start points and fit function;
* :mod:`.matlab`: gauss8 and sin8 of the ``matlab`` style.

This package re-exports the public API.  The tuning constants (``INNER_RCOND``, ``MAX_NFEV``,
``FOURIER_MIN_PERIODS``, ``POLY_CHUNK_ROWS``, ...) are not re-exported: the code reads each one
from the module that defines it, at call time, so set or monkeypatch it there
(``cloudsig.features.fitting.solver.INNER_RCOND``); a copy on the package would have no effect.

Only numpy is imported at module level; scipy is imported inside the fitting functions.
Departures from the text and from MATLAB are listed in ``docs/deviations.d/fitting.md``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .fourier import fit_fourier, fit_fourier_batch
from .gaussian import fit_gauss, fit_gauss_batch
from .polynomial import fit_poly_surface
from .results import (
    CURVE_MODELS,
    MODELS,
    STATUSES,  # noqa: F401  (not in __all__, as before; kept importable)
    FitResult,
    coefficient_names,
    evaluate,
    evaluate_poly,
    goodness_of_fit,
)
from .matlab import fit_gauss_matlab, fit_sin_matlab
from .sinusoid import fit_sin, fit_sin_batch

__all__ = [
    "CURVE_MODELS",
    "FIT_STYLES",
    "MODELS",
    "FitResult",
    "coefficient_names",
    "curve_fitters",
    "fit_curve_batch",
    "evaluate",
    "evaluate_poly",
    "fit_fourier",
    "fit_fourier_batch",
    "fit_gauss",
    "fit_gauss_batch",
    "fit_gauss_matlab",
    "fit_poly_surface",
    "fit_sin",
    "fit_sin_batch",
    "fit_sin_matlab",
    "goodness_of_fit",
]

#: The fit styles of ``fits.style``: the default well-posed fits, or MATLAB's own free gauss8
#: and sin8 as the text ran them (the ``configs/dissertation-fits.yaml`` overlay).
FIT_STYLES: tuple[str, ...] = ("well_posed", "matlab")


def curve_fitters(style: str = "well_posed") -> dict:
    """The fit function of each curve model (gauss, sin, fourier) in fit style ``style``.

    ``well_posed``: :func:`fit_gauss` and :func:`fit_sin` (centres on the slice grid,
    frequencies on the cycle grid); ``matlab``: :func:`fit_gauss_matlab` and
    :func:`fit_sin_matlab` (MATLAB's free fits, Section 4.3.5 and Appendix A as the text
    ran them). fourier8 is :func:`fit_fourier` in both.

    Raises
    ------
    ValueError
        ``style`` is not one of :data:`FIT_STYLES`.
    """
    if style == "well_posed":
        return {"gauss": fit_gauss, "sin": fit_sin, "fourier": fit_fourier}
    if style == "matlab":
        return {"gauss": fit_gauss_matlab, "sin": fit_sin_matlab, "fourier": fit_fourier}
    raise ValueError(f"unknown fit style {style!r}; expected one of {FIT_STYLES}")


def fit_curve_batch(model: str, x: ArrayLike, ys: ArrayLike, order: int = 8, style: str = "well_posed") -> list[FitResult]:
    """The fitting engine: curve model ``model`` (gauss, sin, fourier) in fit style ``style``
    fitted to every row of ``ys`` (B, m) on the shared bin centres ``x`` (m,), one
    :class:`FitResult` per row. Every caller that fits a curve comes through here (the feature
    stage, the ablation, the stability and invariance reports, ``cloudsig features`` and
    ``predict``).

    ``well_posed``: gauss8 and sin8 are solved for the whole batch at once (their bases, and
    everything that depends on the bases alone, are shared by the rows and cached per grid);
    fourier8 shares its start grid's factors and polishes each row (:func:`fit_fourier_batch`).
    ``matlab``: the text's free gauss8 and sin8, one row at a time (:mod:`.matlab`). A row's
    result is the same in a batch of one and in any batch.

    Raises
    ------
    ValueError
        An unknown model or style, wrong shapes or bad data (as the per-model functions).
    """
    if model not in CURVE_MODELS:
        raise ValueError(f"unknown curve model {model!r}; expected one of {CURVE_MODELS}")
    if style == "matlab" and model in ("gauss", "sin"):
        rows = np.asarray(ys, dtype=np.float64)
        if rows.ndim != 2:
            raise ValueError(f"a batch of histograms must be 2-D (B, m), got shape {rows.shape}")
        single = curve_fitters(style)[model]
        return [single(x, row, order=order) for row in rows]
    if style not in FIT_STYLES:
        raise ValueError(f"unknown fit style {style!r}; expected one of {FIT_STYLES}")
    batch = {"gauss": fit_gauss_batch, "sin": fit_sin_batch, "fourier": fit_fourier_batch}[model]
    return batch(x, ys, order=order)
