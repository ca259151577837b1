"""Tests of cloudsig.features.fitting: the Appendix A approximation functions (gauss8, sin8, fourier8,
poly55) fitted MATLAB's way (variable projection, MATLAB start points, canonical order)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from cloudsig.features import fitting
from cloudsig.features.fitting import (
    FitResult,
    coefficient_names,
    evaluate,
    evaluate_poly,
    fit_fourier,
    fit_gauss,
    fit_poly_surface,
    fit_sin,
)

X01 = np.linspace(0.0, 1.0, 64)
X0PI = np.linspace(0.0, math.pi, 64)


def _box_d1_histogram(seed: int = 7, n: int = 20000) -> tuple[np.ndarray, np.ndarray]:
    """D1 (distance to the centroid) of a surface sample of a 1 x 0.6 x 0.4 box, 64 bins."""
    rng = np.random.default_rng(seed)
    dims = np.array([1.0, 0.6, 0.4])
    areas = np.array([dims[1] * dims[2], dims[0] * dims[2], dims[0] * dims[1]])
    axis = rng.choice(3, size=n, p=areas / areas.sum())
    pts = (rng.random((n, 3)) - 0.5) * dims
    pts[np.arange(n), axis] = rng.choice([-0.5, 0.5], size=n) * dims[axis]
    d1 = np.linalg.norm(pts - pts.mean(axis=0), axis=1)
    counts, edges = np.histogram(d1, bins=64, range=(0.0, math.sqrt(3) / 2))
    return 0.5 * (edges[:-1] + edges[1:]), counts / counts.sum()


def _gauss_mixture(a, b, c, x=X01):
    return sum(ai * np.exp(-(((x - bi) / ci) ** 2)) for ai, bi, ci in zip(a, b, c))


# ---------------------------------------------------------------------------- names, evaluate
def test_coefficient_names_match_matlab():
    assert coefficient_names("gauss")[:6] == ("a1", "b1", "c1", "a2", "b2", "c2")
    assert len(coefficient_names("gauss")) == 24
    assert len(coefficient_names("sin")) == 24
    fourier = coefficient_names("fourier")
    assert len(fourier) == 18 and fourier[:3] == ("a0", "a1", "b1") and fourier[-1] == "w"
    matlab_poly55 = (
        "p00 p10 p01 p20 p11 p02 p30 p21 p12 p03 p40 p31 p22 p13 p04 p50 p41 p32 p23 p14 p05"
    )
    assert coefficient_names("poly") == tuple(matlab_poly55.split(" "))
    assert coefficient_names("gauss", 2) == ("a1", "b1", "c1", "a2", "b2", "c2")
    with pytest.raises(ValueError):
        coefficient_names("spline")
    with pytest.raises(ValueError):
        coefficient_names("gauss", 0)


def test_evaluate_formulas():
    x = np.array([0.0, 0.3, 1.1])
    g = evaluate("gauss", [2.0, 0.5, 0.2, 1.0, 1.0, 0.5], x)
    np.testing.assert_allclose(
        g, 2 * np.exp(-(((x - 0.5) / 0.2) ** 2)) + np.exp(-(((x - 1) / 0.5) ** 2))
    )
    s = evaluate("sin", [2.0, 3.0, 0.5], x)
    np.testing.assert_allclose(s, 2 * np.sin(3 * x + 0.5))
    f = evaluate("fourier", [1.0, 0.5, -0.2, 0.1, 0.3, 2.0], x)
    np.testing.assert_allclose(
        f, 1 + 0.5 * np.cos(2 * x) - 0.2 * np.sin(2 * x) + 0.1 * np.cos(4 * x) + 0.3 * np.sin(4 * x)
    )
    p = np.zeros(21)
    p[coefficient_names("poly").index("p21")] = 2.0
    np.testing.assert_allclose(evaluate_poly(p, x, x + 1), 2 * x**2 * (x + 1))
    pts = np.stack([x, x + 1, np.zeros_like(x)], axis=1)
    np.testing.assert_allclose(evaluate("poly", p, pts), 2 * x**2 * (x + 1))


# ---------------------------------------------------------------------------- gauss
def _grid(x: np.ndarray, order: int) -> np.ndarray:
    """The gauss centres of ``order`` components on ``x``: the slice centres of the support."""
    spacing = (x[-1] - x[0]) / (x.size - 1)
    return fitting.gaussian.slice_centres(x[0] - spacing / 2, x[-1] + spacing / 2, order)


def _grid_width(x: np.ndarray, order: int, k: int) -> float:
    """Width ``k`` of the gauss width grid on ``x`` (descriptor units)."""
    spacing = (x[-1] - x[0]) / (x.size - 1)
    return float(fitting.gaussian.width_grid(spacing, spacing * x.size / order)[k])


def test_gauss_recovers_three_components_on_the_grid_and_gauss8_fits():
    """A mixture on the slice grid with a width of the width grid is recovered exactly."""
    width = _grid_width(X01, 3, 20)
    a, b, c = (0.10, 0.05, 0.08), _grid(X01, 3), (width,) * 3
    y = _gauss_mixture(a, b, c)
    res = fit_gauss(X01, y, order=3)
    assert res.status == "ok" and res.model == "gauss" and res.order == 3
    got = res.coefficients.reshape(3, 3)
    np.testing.assert_allclose(got[:, 0], a, rtol=1e-9)
    np.testing.assert_allclose(got[:, 1], b, atol=1e-12)
    np.testing.assert_allclose(got[:, 2], c, rtol=1e-12)
    assert res.r2 > 1 - 1e-12
    width8 = _grid_width(X01, 8, 30)
    a8, b8, c8 = np.linspace(0.02, 0.09, 8), _grid(X01, 8), np.full(8, width8)
    res8 = fit_gauss(X01, _gauss_mixture(a8, b8, c8))
    np.testing.assert_allclose(res8.coefficients.reshape(8, 3), np.array([a8, b8, c8]).T, rtol=1e-9, atol=1e-12)


def test_gauss_recovers_overlapping_pair_in_descriptor_units():
    x = np.linspace(0.0, math.sqrt(3), 64)
    width = _grid_width(x, 2, 40)
    a, b, c = (0.04, 0.025), _grid(x, 2), (width, width)
    y = _gauss_mixture(a, b, c, x)
    res = fit_gauss(x, y, order=2)
    got = res.coefficients.reshape(2, 3)
    np.testing.assert_allclose(got, np.array([a, b, c]).T, rtol=1e-9, atol=1e-12)


def test_gauss_width_between_two_grid_widths_goes_to_a_neighbour():
    """The shared width is a grid value: a mixture whose width lies between two grid widths
    is fitted with one of them, and fits well."""
    low, high = _grid_width(X01, 4, 24), _grid_width(X01, 4, 25)
    res = fit_gauss(X01, _gauss_mixture((0.1, 0.05, 0.02, 0.07), _grid(X01, 4), (np.sqrt(low * high),) * 4), order=4)
    assert res.coefficients[2::3][0] in (pytest.approx(low, rel=1e-12), pytest.approx(high, rel=1e-12))
    assert res.r2 > 0.99  # the price of a width on the grid (measured: 0.997)


def test_gauss_centres_do_not_follow_an_off_grid_peak():
    """Component i describes slice i of every histogram: an off-grid peak changes the
    amplitudes and widths, never the centres."""
    res = fit_gauss(X01, _gauss_mixture((0.1,), (0.43,), (0.08,)), order=4)
    np.testing.assert_allclose(res.coefficients[1::3], _grid(X01, 4), atol=1e-12)
    assert res.status == "ok" and res.r2 > 0.5  # the price: a peak between two centres is smeared


def test_gauss_canonical_order():
    y = _gauss_mixture((0.05, 0.1), (0.8, 0.3), (0.1, 0.05))  # given out of order
    res = fit_gauss(X01, y, order=2)
    b = res.coefficients[1::3]
    assert np.all(np.diff(b) >= 0)
    assert np.all(res.coefficients[2::3] > 0)


# ---------------------------------------------------------------------------- sin
def _frequencies(x: np.ndarray, order: int) -> np.ndarray:
    """The sin frequencies of ``order`` components on ``x``: 0.5, 1, 2, ... cycles over the
    support (the x range widened by half a mean spacing on each side)."""
    support = (x[-1] - x[0]) * x.size / (x.size - 1)
    return 2 * math.pi * np.maximum(0.5, np.arange(order)) / support


def test_sin_cycle_grid_is_matlabs_fft_start_frequencies():
    np.testing.assert_array_equal(fitting.sinusoid.cycle_grid(8), [0.5, 1, 2, 3, 4, 5, 6, 7])
    np.testing.assert_array_equal(fitting.sinusoid.cycle_grid(1), [0.5])


def test_sin_recovers_two_grid_sinusoids_with_canonical_form():
    b = _frequencies(X0PI, 8)
    y = 0.05 * np.sin(b[2] * X0PI + 0.3) + 0.02 * np.sin(b[5] * X0PI - 1.0)
    res = fit_sin(X0PI, y)
    assert res.status == "ok" and res.r2 > 1 - 1e-12
    got = res.coefficients.reshape(8, 3)
    np.testing.assert_allclose(got[:, 1], b, rtol=1e-12)
    np.testing.assert_allclose(got[[2, 5], 0], [0.05, 0.02], rtol=1e-9)
    np.testing.assert_allclose(got[[2, 5], 2], [0.3, -1.0], atol=1e-9)
    assert np.abs(np.delete(got[:, 0], [2, 5])).max() < 1e-12


def test_sin_negative_amplitude_becomes_phase_shift():
    b = _frequencies(X0PI, 1)[0]
    y = -0.04 * np.sin(b * X0PI + 2.5)  # = 0.04 sin(b x + 2.5 - pi)
    res = fit_sin(X0PI, y, order=1)
    a, got_b, c = res.coefficients
    assert a > 0 and -math.pi < c <= math.pi
    np.testing.assert_allclose([a, got_b, c], [0.04, b, 2.5 - math.pi], rtol=1e-9, atol=1e-12)


def test_sin8_canonical_order():
    y = np.exp(-(((X0PI - 1.2) / 0.5) ** 2)) / 20
    res = fit_sin(X0PI, y)
    a, b, c = res.coefficients[0::3], res.coefficients[1::3], res.coefficients[2::3]
    assert np.all(a >= 0) and np.all(np.diff(b) > 0)
    assert np.all((c > -math.pi) & (c <= math.pi))
    assert res.r2 > 0.99


def test_sin_frequencies_do_not_follow_an_off_grid_sinusoid():
    """Component i has the same frequency on every histogram: an off-grid sinusoid changes
    the amplitudes and phases, never the frequencies."""
    x = np.linspace(0.0, 2.0, 64)
    y = 0.03 * np.sin(2.6 * _frequencies(x, 8)[1] * x + 0.4)
    res = fit_sin(x, y)
    np.testing.assert_allclose(res.coefficients[1::3], _frequencies(x, 8), rtol=1e-12)
    assert res.status == "ok" and res.r2 > 0.9  # spread over the neighbouring components


# ---------------------------------------------------------------------------- fourier
def test_fourier_recovers_known_series():
    w = 2.0
    coeffs = np.array([0.02, 0.01, -0.005, 0.004, 0.003, -0.002, 0.001, w])
    y = evaluate("fourier", coeffs, X0PI)
    res = fit_fourier(X0PI, y, order=3)
    assert res.status == "ok" and res.coefficients[-1] > 0
    np.testing.assert_allclose(res.coefficients, coeffs, rtol=1e-6, atol=1e-9)
    res8 = fit_fourier(X0PI, y, order=8)
    assert res8.coefficients.size == 18 and res8.r2 > 1 - 1e-9
    np.testing.assert_allclose(evaluate("fourier", res8, X0PI), y, atol=1e-9)


def test_fourier_w_positive_on_symmetric_support():
    x = np.linspace(-math.pi, math.pi, 64)
    y = 0.02 + 0.01 * np.cos(1.5 * x) + 0.004 * np.sin(3.0 * x)
    res = fit_fourier(x, y)
    assert res.coefficients[-1] > 0 and res.r2 > 1 - 1e-8


def test_nonuniform_x_is_accepted():
    x = np.sort(np.random.default_rng(3).uniform(0, math.pi, 64))
    y = 0.03 * np.sin(5.0 * x + 0.2) + 0.03
    assert fit_fourier(x, y).r2 > 0.999
    # sin8 has no constant term and fixed frequencies: a sum of its own components is the
    # case it must fit exactly on scattered x (the support uses the mean spacing)
    b = _frequencies(x, 3)
    y_sin = 0.03 * np.sin(b[1] * x + 0.2) + 0.02 * np.sin(b[2] * x)
    assert fit_sin(x, y_sin, order=3).r2 > 1 - 1e-12


# ---------------------------------------------------------------------------- poly55
def test_poly55_recovers_exact_polynomial_in_matlab_order():
    rng = np.random.default_rng(11)
    xy = rng.uniform(-0.5, 0.5, size=(500, 2))
    p = rng.normal(size=21)
    z = evaluate_poly(p, xy[:, 0], xy[:, 1])
    # independent check of the MATLAB order: p_ij multiplies x^i y^j
    manual = sum(
        p[k] * xy[:, 0] ** int(name[1]) * xy[:, 1] ** int(name[2])
        for k, name in enumerate(coefficient_names("poly"))
    )
    np.testing.assert_allclose(z, manual, rtol=1e-12, atol=1e-12)
    res = fit_poly_surface(np.column_stack([xy, z]))
    assert res.status == "ok" and res.rank == 21 and res.message == ""
    np.testing.assert_allclose(res.coefficients, p, atol=1e-8)
    assert res.r2 > 1 - 1e-12


def test_poly55_rank_deficient_points_on_a_line():
    t = np.linspace(-0.5, 0.5, 200)
    pts = np.column_stack([t, 0.5 * t + 0.1, np.sin(3 * t)])
    res = fit_poly_surface(pts)
    assert res.status == "ok" and res.rank is not None and res.rank < 21
    assert res.message.startswith("rank-deficient: rank ")
    assert np.isfinite(res.coefficients).all() and np.isfinite(res.r2)


def test_poly55_vertical_plane_and_few_points():
    rng = np.random.default_rng(5)
    pts = np.column_stack([np.zeros(300), rng.uniform(-0.5, 0.5, (300, 2))])  # plane x = 0
    res = fit_poly_surface(pts)
    assert res.rank < 21 and np.isfinite(res.coefficients).all()
    few = fit_poly_surface(rng.uniform(-0.5, 0.5, (10, 3)))
    assert few.rank <= 10 and np.isfinite(few.coefficients).all()
    with pytest.raises(ValueError):
        fit_poly_surface(rng.uniform(size=(10, 2)))


# ---------------------------------------------------------------------------- robustness
@pytest.mark.parametrize("fitter", [fit_gauss, fit_sin, fit_fourier])
def test_spike_histogram_gives_finite_result(fitter):
    y = np.zeros(64)
    y[40] = 1.0  # a delta: D1 of a sphere
    res = fitter(X01, y)
    assert res.status in ("ok", "not_converged")
    assert np.isfinite(res.coefficients).all() and 0.0 <= res.r2 <= 1.0


@pytest.mark.parametrize("fitter", [fit_gauss, fit_sin, fit_fourier])
def test_constant_zero_y(fitter):
    res = fitter(X01, np.zeros(64))
    assert res.status == "ok" and res.r2 == 1.0 and res.rmse == 0.0
    assert np.isfinite(res.coefficients).all()
    assert np.all(evaluate(res.model, res, X01) == 0.0)


def test_constant_nonzero_y_r2_convention():
    res = fit_fourier(X01, np.full(64, 1 / 64))
    assert res.r2 == 1.0  # SST = 0 and SSE ~ 0


def test_failed_fit_has_nan_coefficients_and_none_in_dict(monkeypatch):
    import scipy.optimize

    def boom(*args, **kwargs):
        raise np.linalg.LinAlgError("synthetic failure")

    monkeypatch.setattr(scipy.optimize, "least_squares", boom)
    res = fit_fourier(X01, _gauss_mixture((0.1,), (0.5,), (0.1,)))
    assert res.status == "failed" and res.n_starts == 8
    assert np.isnan(res.coefficients).all() and math.isnan(res.r2)
    assert "synthetic failure" in res.message
    d = res.to_dict()
    assert d["coefficients"] == [None] * 18 and d["r2"] is None and d["rmse"] is None
    json.dumps(d)
    back = FitResult.from_dict(json.loads(json.dumps(d)))
    assert back == res and np.isnan(back.coefficients).all()


def test_not_converged_keeps_best_coefficients(monkeypatch):
    # the solver reads its budgets from cloudsig.features.fitting.solver at call time
    monkeypatch.setattr(fitting.solver, "MAX_NFEV", 2)
    monkeypatch.setattr(fitting.solver, "STALL_WINDOW", 0)
    x, y = _box_d1_histogram()
    res = fit_fourier(x, y)
    assert res.status == "not_converged" and res.n_starts == 8
    assert np.isfinite(res.coefficients).all() and np.isfinite(res.r2)


def test_to_dict_roundtrip_and_json():
    x, y = _box_d1_histogram()
    res = fit_fourier(x, y)
    d = json.loads(json.dumps(res.to_dict()))
    assert d["coefficient_names"] == list(coefficient_names("fourier"))
    back = FitResult.from_dict(d)
    assert back == res
    np.testing.assert_array_equal(back.coefficients, res.coefficients)
    assert res.as_mapping()["w"] == res.coefficients[-1]
    with pytest.raises(ValueError):
        res.coefficients[0] = 1.0  # read-only


def test_deterministic():
    x, y = _box_d1_histogram()
    for fitter in (fit_gauss, fit_sin, fit_fourier):
        r1, r2 = fitter(x, y), fitter(x, y)
        np.testing.assert_array_equal(r1.coefficients, r2.coefficients)
        assert r1 == r2


def test_input_validation():
    with pytest.raises(ValueError):
        fit_gauss(X01, X01[:-1])
    with pytest.raises(ValueError):
        fit_sin([0.0, 1.0], [0.0, 1.0])
    with pytest.raises(ValueError):
        fit_fourier(X01, np.where(X01 > 0.5, np.nan, 0.0))
    with pytest.raises(ValueError):
        fit_gauss(np.ones(10), np.arange(10.0))
    with pytest.raises(ValueError):
        fit_gauss(X01[:, None], X01[:, None])
    with pytest.raises(ValueError):
        fit_gauss(X01, X01, order=0)


#: The R² each model reaches on the box's D1 histogram. gauss8 on its fixed grid of eight
#: centres, with one width of the width grid for all eight, cannot follow the histogram's
#: sharp rise at the box's half-height (docs/deviations.md, "Well-posed Gaussian and sinusoid
#: fits", "gauss8: one width per distribution, on a grid"). Measured: 0.768 on the clean
#: histogram and 0.745-0.813 on the noisy ones (a free width per component gave 0.764-0.829).
BOX_D1_R2 = {"gauss": 0.7, "sin": 0.95, "fourier": 0.95}


@pytest.mark.parametrize("model", ["gauss", "sin", "fourier"])
def test_realistic_d1_histogram_fits_well(model):
    x, y = _box_d1_histogram()
    res = {"gauss": fit_gauss, "sin": fit_sin, "fourier": fit_fourier}[model](x, y)
    assert res.status in ("ok", "not_converged")
    assert res.r2 > BOX_D1_R2[model]
    r2, rmse = fitting.goodness_of_fit(y, evaluate(model, res, x))
    assert r2 == pytest.approx(res.r2) and rmse == pytest.approx(res.rmse)


# ---------------------------------------------------------------------------- internals
@pytest.mark.parametrize(
    "make, theta",
    [
        (lambda u: fitting.fourier._fourier_basis(u, 4), np.array([3.3])),
    ],
)
def test_variable_projection_jacobian_matches_finite_differences(make, theta):
    u = np.linspace(0.0, 1.0, 40)
    v = np.exp(-(((u - 0.4) / 0.15) ** 2)) + 0.3 * u
    problem = fitting.solver._VarPro(v, *make(u))
    jac = problem.jac(theta)
    h = 1e-6
    num = np.empty_like(jac)
    for k in range(theta.size):
        e = np.zeros_like(theta)
        e[k] = h
        num[:, k] = (problem.fun(theta + e) - problem.fun(theta - e)) / (2 * h)
    np.testing.assert_allclose(jac, num, rtol=1e-5, atol=1e-6 * np.abs(num).max())


def test_chunked_poly_fit_equals_the_one_shot_solve(monkeypatch):
    """Large clouds are fitted in chunks (bounded memory) with the same solution and rank."""
    import cloudsig.features.fitting as fitting

    rng = np.random.default_rng(5)
    xy = rng.uniform(-0.5, 0.5, size=(3000, 2))
    z = np.sin(3 * xy[:, 0]) * xy[:, 1] + 0.01 * rng.normal(size=3000)
    pts = np.column_stack([xy, z])
    one_shot = fitting.fit_poly_surface(pts)
    monkeypatch.setattr(fitting.polynomial, "POLY_CHUNK_ROWS", 700)  # read there at call time
    chunked = fitting.fit_poly_surface(pts)
    np.testing.assert_allclose(chunked.coefficients, one_shot.coefficients, rtol=1e-9, atol=1e-12)
    assert chunked.rank == one_shot.rank == 21
    assert chunked.r2 == pytest.approx(one_shot.r2, rel=1e-12)
    line = np.column_stack([np.linspace(-0.5, 0.5, 3000), np.zeros(3000), np.linspace(0, 1, 3000)])
    assert fitting.fit_poly_surface(line).rank < 21


# ---------------------------------------------------------------------------- well-posed fits
def test_gauss_switches_off_a_component_with_no_mass_and_keeps_it_in_its_slice():
    # order 4: slices of width ~0.25; mass only on the centres of slices 1 and 3
    grid = _grid(X01, 4)
    width = _grid_width(X01, 4, 10)
    a, b, c = (0.08, 0.05), grid[[0, 2]], (width, width)
    res = fit_gauss(X01, _gauss_mixture(a, b, c), order=4)
    got = res.coefficients.reshape(4, 3)
    assert res.r2 > 1 - 1e-12
    np.testing.assert_allclose(got[[0, 2]], np.array([a, b, c]).T, rtol=1e-9, atol=1e-12)
    spacing = X01[1] - X01[0]
    for i in (1, 3):  # off: a = 0, at its slice's centre, narrowest width
        assert got[i, 0] == 0.0
        assert got[i, 1] == pytest.approx(grid[i])
        assert got[i, 2] == pytest.approx(spacing)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_gauss8_on_noisy_histograms_has_no_sub_bin_width_and_no_negative_amplitude(seed):
    x, y = _box_d1_histogram(seed=seed, n=2000)  # 2 000 samples for 64 bins: visibly noisy
    res = fit_gauss(x, y)
    coefficients = res.coefficients.reshape(8, 3)
    spacing = x[1] - x[0]
    assert (coefficients[:, 0] >= 0).all()
    assert (coefficients[:, 2] >= spacing * (1 - 1e-9)).all()
    np.testing.assert_allclose(coefficients[:, 1], _grid(x, 8), atol=1e-12)
    assert res.r2 > BOX_D1_R2["gauss"]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_sin8_on_noisy_histograms_keeps_the_grid_and_does_not_cancel(seed):
    x, y = _box_d1_histogram(seed=seed, n=2000)  # a positive histogram: the sin model has no constant
    res = fit_sin(x, y)
    a, b = res.coefficients[0::3], res.coefficients[1::3]
    np.testing.assert_allclose(b, _frequencies(x, 8), rtol=1e-12)
    assert b[-1] <= math.pi / (x[1] - x[0])  # below Nyquist
    assert np.abs(a).max() < 2 * y.max()  # no pair of huge cancelling amplitudes
    assert res.status == "ok" and res.r2 > 0.8


def test_sin_recovers_a_sum_with_the_half_cycle_hump():
    """The half-cycle component is the hump that carries a histogram's mean."""
    x = np.linspace(0.0, 2.0, 64)
    b = _frequencies(x, 4)
    a, c = (0.03, 0.0, 0.02, 0.01), (1.3, 0.0, -2.0, 3.0)
    y = sum(ai * np.sin(bi * x + ci) for ai, bi, ci in zip(a, b, c))
    res = fit_sin(x, y, order=4)
    np.testing.assert_allclose(res.coefficients.reshape(4, 3), np.array([a, b, c]).T, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("class_name", ["boot", "chair", "clip", "glass_bottle", "truck"])
def test_default_data_histograms_get_no_sub_bin_gaussian_and_no_near_zero_frequency(repo_root, class_name):
    """The default configuration's shape distributions of five embedded objects (Chapter 4's
    examples): every Gaussian at least one bin wide, and every sinusoid on the cycle grid (the
    lowest half a cycle over the support) with no cancelling amplitudes."""
    import yaml

    from cloudsig.data import generator
    from cloudsig.data.sampling import sample_surface
    from cloudsig.features.extraction import extract_features, feature_params

    config = yaml.safe_load((repo_root / "config.yaml").read_text())
    seed = generator.object_seed(config["seed"], f"{class_name}_001")
    mesh = generator.generate_object(class_name, seed)
    points = sample_surface(mesh, config["cloud"]["n_points"], np.random.default_rng(seed))
    document = extract_features(points, feature_params(config), seed)
    rtol = _stored_rtol(config["fits"])
    for name, entry in document["descriptors"].items():
        edges = np.asarray(entry["histogram"]["edges"])
        width, span = edges[1] - edges[0], edges[-1] - edges[0]
        for model, fit in entry["fits"].items():
            c = np.asarray(fit["coefficients"], dtype=float)
            if model == "gauss":
                assert (c[2::3] >= width * (1 - rtol)).all(), (name, c[2::3] / width)
                assert (c[0::3] >= 0).all(), name
            if model == "sin":
                cycles = np.maximum(0.5, np.arange(c.size // 3))
                np.testing.assert_allclose(c[1::3], 2 * np.pi * cycles / span, rtol=rtol, err_msg=name)
                assert np.abs(c[0::3]).max() < 2 * max(entry["histogram"]["probabilities"]), name


def _stored_rtol(fits: dict) -> float:
    """Half a unit in the last stored digit (``fits.stored_digits``), relative: how far a stored
    value may be from the exact one (1e-9 at full precision)."""
    digits = fits.get("stored_digits")
    return 1e-9 if digits is None else 0.5 * 10.0 ** (1 - int(digits))


def test_a_linear_problem_has_no_jacobian():
    """sin8's problem has fixed frequencies and no basis derivative: only its linear solve applies."""
    problem = fitting.solver._VarPro(np.sin(2.0 * X01 + 0.5), fitting.sinusoid._sin_basis(X01, 1))
    lin, cost, rank = problem.linear(np.array([2.0]))
    assert rank == 2 and cost < 1e-20
    with pytest.raises(TypeError, match="no basis derivative"):
        problem.jac(np.array([2.0]))


# ---------------------------------------------------------------------------- the text's own fits (fits.style: matlab)
def test_matlab_gauss_recovers_free_centres_off_the_slice_grid():
    """MATLAB's gauss (Appendix A.1 as the text ran it) finds each Gaussian where it is, centres
    and widths free, from MATLAB's peak-peeling start: three components off the slice grid."""
    a, b, c = (0.10, 0.05, 0.08), (0.23, 0.43, 0.71), (0.05, 0.10, 0.07)
    assert np.abs(np.subtract.outer(b, _grid(X01, 3))).min() > 0.05  # off the grid
    res = fitting.fit_gauss_matlab(X01, _gauss_mixture(a, b, c), order=3)
    assert res.status == "ok" and res.model == "gauss" and res.coefficient_names == coefficient_names("gauss", 3)
    np.testing.assert_allclose(res.coefficients.reshape(3, 3), np.array([a, b, c]).T, rtol=1e-6, atol=1e-9)
    pair = fitting.fit_gauss_matlab(X01, _gauss_mixture((0.04, 0.09), (0.31, 0.62), (0.06, 0.12)), order=2)
    np.testing.assert_allclose(pair.coefficients.reshape(2, 3), [[0.04, 0.31, 0.06], [0.09, 0.62, 0.12]], rtol=1e-6)
    res8 = fitting.fit_gauss_matlab(X01, _gauss_mixture(a, b, c))  # gauss8: 24 coefficients, sorted by centre
    assert res8.coefficients.size == 24 and res8.r2 > 1 - 1e-9
    assert np.all(np.diff(res8.coefficients[1::3]) >= 0) and np.all(res8.coefficients[2::3] > 0)


def test_matlab_sin_recovers_two_sinusoids_at_non_grid_frequencies():
    """MATLAB's sin8 (Appendix A.2 as the text ran it): free frequencies from the FFT-peak start
    recover two sinusoids halfway between the cycle grid's frequencies, amplitudes and phases
    too; the six spare components are left with no amplitude."""
    y = 0.05 * np.sin(4.9 * X0PI + 0.3) + 0.02 * np.sin(8.8 * X0PI - 1.0)
    assert np.abs(np.subtract.outer([4.9, 8.8], _frequencies(X0PI, 8))).min() > 0.9  # off the grid
    res = fitting.fit_sin_matlab(X0PI, y)
    assert res.status == "ok" and res.model == "sin" and res.r2 > 1 - 1e-9
    got = res.coefficients.reshape(8, 3)
    strong = np.argsort(-got[:, 0])[:2]
    np.testing.assert_allclose(got[np.sort(strong)], [[0.05, 4.9, 0.3], [0.02, 8.8, -1.0]], rtol=1e-5, atol=1e-5)
    assert np.abs(np.delete(got[:, 0], strong)).max() < 1e-6
    b, c = got[:, 1], got[:, 2]
    assert np.all(b >= 0) and np.all(np.diff(b) >= 0)  # MATLAB's bound b >= 0, sorted by frequency
    assert np.all(got[:, 0] >= 0) and np.all((c > -math.pi) & (c <= math.pi))


def test_matlab_fits_run_within_matlabs_budget(monkeypatch):
    """MATLAB's MaxIter caps the trust region: a fit that runs out is kept, not converged, as
    MATLAB returns it (with a warning)."""
    monkeypatch.setattr(fitting.matlab, "MATLAB_MAX_ITER", 1)
    _, y = _box_d1_histogram()
    res = fitting.fit_gauss_matlab(np.linspace(0.0, 1.0, y.size), y)
    assert res.status == "not_converged" and res.n_starts == 1
    assert "MaxIter (1) reached" in res.message and np.isfinite(res.coefficients).all()


def test_fit_styles_choose_the_fitters():
    assert fitting.FIT_STYLES == ("well_posed", "matlab")
    assert fitting.curve_fitters() == {"gauss": fit_gauss, "sin": fit_sin, "fourier": fit_fourier}
    assert fitting.curve_fitters("matlab") == {
        "gauss": fitting.fit_gauss_matlab, "sin": fitting.fit_sin_matlab, "fourier": fit_fourier,
    }
    with pytest.raises(ValueError, match="unknown fit style"):
        fitting.curve_fitters("free")


def test_default_fit_style_is_the_well_posed_one(chair_points, feature_params):
    """``fits.style`` left out and ``well_posed`` give the same features, centres on the slice
    grid and frequencies on the cycle grid; ``matlab`` frees them and changes only gauss and sin."""
    import copy

    from cloudsig.features.extraction import extract_features, fit_style

    assert feature_params["fits"]["style"] == "well_posed"  # config.yaml's default
    legacy = copy.deepcopy(feature_params)
    del legacy["fits"]["style"]
    assert fit_style(legacy) == "well_posed"
    matlab = copy.deepcopy(feature_params)
    matlab["fits"]["style"] = "matlab"

    def fits(params):
        doc = extract_features(chair_points, params, object_seed=11)
        return {name: entry["fits"] for name, entry in doc["descriptors"].items()}, doc

    default, doc = fits(feature_params)
    assert fits(legacy)[0] == default
    rtol = _stored_rtol(feature_params["fits"])
    free = fits(matlab)[0]
    for name, entry in doc["descriptors"].items():
        edges = np.asarray(entry["histogram"]["edges"])
        spacing, span = edges[1] - edges[0], edges[-1] - edges[0]
        for model, fit in default[name].items():
            c = np.asarray(fit["coefficients"], dtype=float)
            if model == "gauss":
                centres = fitting.gaussian.slice_centres(edges[0], edges[-1], 8)
                np.testing.assert_allclose(c[1::3], centres, rtol=rtol, atol=1e-12 * spacing, err_msg=name)
            elif model == "sin":
                cycles = np.maximum(0.5, np.arange(8))
                np.testing.assert_allclose(c[1::3], 2 * np.pi * cycles / span, rtol=rtol, err_msg=name)
            if model == "fourier":
                assert free[name][model] == fit, name
            else:
                assert free[name][model]["coefficients"] != fit["coefficients"], (name, model)
                assert len(free[name][model]["coefficients"]) == len(fit["coefficients"]) == 24


def test_fits_style_is_validated_and_the_overlay_sets_matlab(repo_root, default_config):
    """A bad ``fits.style`` fails when the configuration is parsed, naming the key and the
    allowed values; ``configs/dissertation-fits.yaml`` sets ``matlab`` and is valid."""
    import copy

    import yaml
    from snakemake.utils import update_config

    from cloudsig.config import validate_schema
    from cloudsig.errors import ConfigError

    schema = repo_root / "workflow/schemas/config.schema.yaml"
    bad = copy.deepcopy(default_config)
    bad["fits"]["style"] = "free"
    with pytest.raises(ConfigError) as error:
        validate_schema(bad, schema)
    assert error.value.key == "fits.style"
    assert "allowed values: ['well_posed', 'matlab']" in str(error.value)
    overlaid = copy.deepcopy(default_config)
    update_config(overlaid, yaml.safe_load((repo_root / "configs/dissertation-fits.yaml").read_text(encoding="utf-8")))
    validate_schema(overlaid, schema)
    assert overlaid["fits"] == {**default_config["fits"], "style": "matlab"}
