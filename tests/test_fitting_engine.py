"""The batched fitting engine (:func:`cloudsig.features.fitting.fit_curve_batch`): every row of a
batch fitted as it would be alone, gauss8 against an independent NNLS reference, sin8 against
the per-histogram linear solve, fourier8 against the per-histogram search."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cloudsig.features import fitting
from cloudsig.features.fitting import fit_curve_batch
from cloudsig.features.fitting.gaussian import slice_centres, width_grid
from cloudsig.precision import stored_values

X = np.linspace(0.0, math.sqrt(3), 64)


def _noisy_histograms(n: int, seed: int = 0, x: np.ndarray = X) -> np.ndarray:
    """``n`` histograms of mixed shapes on ``x``: bumps, ramps, spikes and sampling noise."""
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(n):
        centre, width = rng.uniform(0.1, 0.9) * x[-1], rng.uniform(0.02, 0.4) * x[-1]
        shape = np.exp(-(((x - centre) / width) ** 2)) + rng.uniform(0, 0.5) * (x / x[-1]) ** rng.integers(1, 4)
        counts = rng.multinomial(int(rng.integers(200, 20000)), shape / shape.sum())
        rows.append(counts / counts.sum())
    rows.append(np.zeros(x.size))  # an empty histogram
    spike = np.zeros(x.size)
    spike[17] = 1.0
    rows.append(spike)
    return np.array(rows)


def _same(a, b) -> bool:
    return a.to_dict() == b.to_dict()


@pytest.mark.parametrize("model", ["gauss", "sin", "fourier"])
def test_a_batch_of_one_and_a_batch_of_many_give_the_same_values(model):
    ys = _noisy_histograms(40)
    together = fit_curve_batch(model, X, ys)
    alone = [fit_curve_batch(model, X, row[None, :])[0] for row in ys]
    reversed_batch = fit_curve_batch(model, X, ys[::-1])[::-1]
    assert all(_same(a, b) for a, b in zip(together, alone))
    assert all(_same(a, b) for a, b in zip(together, reversed_batch))


def _reference_gauss(x: np.ndarray, y: np.ndarray, order: int) -> tuple[int, np.ndarray]:
    """gauss8 as posed, the slow way: scipy's NNLS at every width of the grid, the cheapest
    (narrowest on a tie) kept. Returns the width index and the amplitudes (caller's units)."""
    from scipy.optimize import nnls

    u = x / (x[-1] - x[0])
    spacing = u[1] - u[0]
    lo, hi = u[0] - spacing / 2, u[-1] + spacing / 2
    centres = slice_centres(lo, hi, order)
    scale = np.abs(y).max() or 1.0
    best = None
    for k, width in enumerate(width_grid(spacing, (hi - lo) / order)):
        basis = np.exp(-(((u[:, None] - centres) / width) ** 2))
        amplitudes, residual = nnls(basis, y / scale)
        cost = residual**2
        if best is None or cost < best[0] - 1e-9 * float((y / scale) @ (y / scale)):
            best = (cost, k, amplitudes * scale)
    return best[1], best[2]


def test_gauss_batch_agrees_with_scipy_nnls_on_every_width_of_the_grid():
    ys = _noisy_histograms(60, seed=3)
    spacing = (X[1] - X[0]) / (X[-1] - X[0])
    widths = width_grid(spacing, spacing * X.size / 8) * (X[-1] - X[0])
    for y, fit in zip(ys, fit_curve_batch("gauss", X, ys)):
        k, amplitudes = _reference_gauss(X, y, 8)
        got = fit.coefficients.reshape(8, 3)
        live = got[:, 0] > 0
        np.testing.assert_array_equal(stored_values(got[:, 0], 6), stored_values(np.where(amplitudes > 1e-9 * amplitudes.max(initial=0), amplitudes, 0), 6))
        if live.any():
            assert got[live, 2] == pytest.approx(widths[k], rel=1e-12)


def test_gauss_batch_on_an_analytic_mixture_of_every_order():
    for order in (1, 2, 5, 8):
        spacing = (X[1] - X[0]) / (X[-1] - X[0])
        width = width_grid(spacing, spacing * X.size / order)[7] * (X[-1] - X[0])
        centres = slice_centres(X[0] - (X[1] - X[0]) / 2, X[-1] + (X[1] - X[0]) / 2, order)
        amplitudes = np.linspace(0.01, 0.05, order)
        y = sum(a * np.exp(-(((X - b) / width) ** 2)) for a, b in zip(amplitudes, centres))
        fit = fit_curve_batch("gauss", X, y[None, :], order=order)[0]
        expected = np.stack([amplitudes, centres, np.full(order, width)], axis=1).reshape(-1)
        np.testing.assert_allclose(fit.coefficients, expected, rtol=1e-9, atol=1e-14)


def test_sin_batch_agrees_with_the_per_histogram_linear_solve():
    """The batch's product with the grid's pseudo-inverse against the per-histogram truncated
    SVD solve of the variable-projection problem: the same values at the stored precision."""
    from cloudsig.features.fitting.sinusoid import _sin_basis, cycle_grid

    ys = _noisy_histograms(60, seed=5)
    u = X / (X[-1] - X[0])
    frequencies = 2 * math.pi * cycle_grid(8) / (u[-1] - u[0] + (u[1] - u[0]))
    for y, fit in zip(ys, fit_curve_batch("sin", X, ys)):
        scale = np.abs(y).max() or 1.0
        lin, _, _ = fitting.solver._VarPro(y / scale, _sin_basis(u, 8)).linear(frequencies)
        alpha, beta = lin[0::2] * scale, lin[1::2] * scale
        amplitude = np.hypot(alpha, beta)
        np.testing.assert_allclose(fit.coefficients[0::3], np.where(amplitude > 1e-9 * amplitude.max(initial=0), amplitude, 0), rtol=1e-9, atol=1e-15)


def test_fourier_start_ranking_from_shared_factors_is_bitwise_the_stacked_one():
    """The shared grid factors give the same costs, bit for bit, as one stacked SVD of all
    the candidates per histogram (the ranking that picks fourier8's start)."""
    from cloudsig.features.fitting.fourier import _fourier_basis

    u = X / (X[-1] - X[0])
    thetas = [np.array([w]) for w in np.geomspace(2 * math.pi, 40.0, 32)]
    for y in _noisy_histograms(10, seed=7):
        problem = fitting.solver._VarPro(y / (np.abs(y).max() or 1.0), _fourier_basis(u, 8)[0])
        shared = fitting.solver._VarPro(np.zeros(u.size), _fourier_basis(u, 8)[0]).factors(thetas)
        assert problem.costs(thetas) == problem.costs_of(shared)


def test_fourier_batch_is_the_per_histogram_fit():
    ys = _noisy_histograms(20, seed=9)
    assert all(_same(a, fitting.fit_fourier(X, y)) for a, y in zip(fit_curve_batch("fourier", X, ys), ys))


def test_the_engine_names_a_bad_model_style_or_shape():
    ys = _noisy_histograms(2)
    with pytest.raises(ValueError, match="unknown curve model"):
        fit_curve_batch("spline", X, ys)
    with pytest.raises(ValueError, match="unknown fit style"):
        fit_curve_batch("gauss", X, ys, style="free")
    with pytest.raises(ValueError, match="2-D"):
        fit_curve_batch("gauss", X, ys[0])
    with pytest.raises(ValueError, match="2-D"):
        fit_curve_batch("sin", X, ys[0], style="matlab")
    with pytest.raises(ValueError, match="differ in length"):
        fit_curve_batch("sin", X[:-1], ys)
    with pytest.raises(ValueError, match="finite"):
        fit_curve_batch("gauss", X, np.where(ys > 0.01, np.nan, ys))
    with pytest.raises(ValueError, match="at most"):
        fit_curve_batch("gauss", X, ys, order=11)
    assert fit_curve_batch("gauss", X, np.zeros((0, X.size))) == []


def test_the_matlab_style_goes_row_by_row_through_the_texts_own_fits():
    ys = _noisy_histograms(3, seed=11)[:3]
    for model, single in (("gauss", fitting.fit_gauss_matlab), ("sin", fitting.fit_sin_matlab)):
        assert all(_same(a, single(X, y)) for a, y in zip(fit_curve_batch(model, X, ys, style="matlab"), ys))
