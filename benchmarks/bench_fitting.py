"""Time gauss8 / sin8 / fourier8 / poly55 fits on realistic synthetic shape distributions.

Not a test: prints per-model mean / max CPU time (process time, one BLAS thread, so a busy
machine inflates it less than wall time) and the R² spread over a set of
64-bin histograms built with plain numpy (D1, D2, A1, T1, Ar1, V1 of surface samples of a
sphere, a cube, boxes and cylinders; see ``docs/deviations.d/fitting.md`` for the fitting
choices).  Run:  ``.venv/bin/python benchmarks/bench_fitting.py [--repeat 3]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from threadpoolctl import threadpool_limits

from cloudsig.features import fitting

BINS = 64


def _sphere(rng: np.random.Generator, n: int) -> np.ndarray:
    p = rng.normal(size=(n, 3))
    return 0.5 * p / np.linalg.norm(p, axis=1, keepdims=True)


def _box(rng: np.random.Generator, n: int, dims: tuple[float, float, float]) -> np.ndarray:
    dims_a = np.asarray(dims, dtype=float)
    areas = np.array([dims_a[1] * dims_a[2], dims_a[0] * dims_a[2], dims_a[0] * dims_a[1]])
    axis = rng.choice(3, size=n, p=areas / areas.sum())
    p = (rng.random((n, 3)) - 0.5) * dims_a
    side = rng.choice([-0.5, 0.5], size=n)
    p[np.arange(n), axis] = side * dims_a[axis]
    return p


def _cylinder(rng: np.random.Generator, n: int, r: float, h: float) -> np.ndarray:
    lateral = 2 * np.pi * r * h
    caps = 2 * np.pi * r * r
    on_side = rng.random(n) < lateral / (lateral + caps)
    t = rng.random(n) * 2 * np.pi
    rad = np.where(on_side, r, r * np.sqrt(rng.random(n)))
    z = np.where(on_side, (rng.random(n) - 0.5) * h, rng.choice([-0.5, 0.5], size=n) * h)
    return np.stack([rad * np.cos(t), rad * np.sin(t), z], axis=1)


def _hist(values: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    counts, edges = np.histogram(values, bins=BINS, range=(lo, hi))
    return 0.5 * (edges[:-1] + edges[1:]), counts / max(counts.sum(), 1)


def descriptors(points: np.ndarray, rng: np.random.Generator, population: int) -> dict:
    """Histograms (x, y, models) of D1, D2, A1, T1, Ar1, V1 for one cloud (cube side 1)."""
    c = points.mean(axis=0)
    idx = rng.integers(0, len(points), size=(population, 4))
    p0, p1, p2, p3 = (points[idx[:, k]] for k in range(4))
    d1 = np.linalg.norm(p0 - c, axis=1)
    d2 = np.linalg.norm(p0 - p1, axis=1)
    e1, e2 = p0 - p1, p2 - p1
    cosang = np.einsum("ij,ij->i", e1, e2) / np.maximum(
        np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1), 1e-12
    )
    a1 = np.arccos(np.clip(cosang, -1, 1))
    n1, n2 = np.cross(p1 - p0, p2 - p1), np.cross(p2 - p1, p3 - p2)
    t1 = np.arctan2(
        np.einsum("ij,ij->i", np.cross(n1, n2), (p2 - p1))
        / np.maximum(np.linalg.norm(p2 - p1, axis=1), 1e-12),
        np.einsum("ij,ij->i", n1, n2),
    )
    ar1 = np.sqrt(0.5 * np.linalg.norm(np.cross(e1, e2), axis=1))
    v1 = np.cbrt(np.abs(np.einsum("ij,ij->i", p1 - p0, np.cross(p2 - p0, p3 - p0))) / 6)
    return {
        "D1": (*_hist(d1, 0, np.sqrt(3) / 2), ("gauss", "fourier")),
        "D2": (*_hist(d2, 0, np.sqrt(3)), ("gauss", "fourier")),
        "A1": (*_hist(a1, 0, np.pi), ("sin", "fourier")),
        "T1": (*_hist(t1, -np.pi, np.pi), ("sin", "fourier")),
        "Ar1": (*_hist(ar1, 0, np.sqrt(np.sqrt(3) / 2)), ("gauss", "fourier")),
        "V1": (*_hist(v1, 0, 0.5), ("gauss", "fourier")),
    }


def shapes(rng: np.random.Generator) -> dict[str, np.ndarray]:
    n = 4000
    return {
        "sphere": _sphere(rng, n),
        "cube": _box(rng, n, (1, 1, 1)),
        "plank": _box(rng, n, (1, 0.3, 0.05)),
        "box": _box(rng, n, (1, 0.6, 0.4)),
        "rod": _cylinder(rng, n, 0.05, 1.0),
        "disc": _cylinder(rng, n, 0.5, 0.05),
        "can": _cylinder(rng, n, 0.3, 0.8),
    }


FITTERS = {"gauss": fitting.fit_gauss, "sin": fitting.fit_sin, "fourier": fitting.fit_fourier}


def main() -> None:
    """Run the benchmark on one BLAS thread (the per-object budget is for one core)."""
    with threadpool_limits(limits=1):
        _run()


def _run() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=1, help="time each fit this many times")
    ap.add_argument("--verbose", action="store_true", help="one line per fit")
    args = ap.parse_args()
    rng = np.random.default_rng(20240501)
    times: dict[str, list[float]] = {m: [] for m in (*FITTERS, "poly")}
    r2s: dict[str, list[float]] = {m: [] for m in (*FITTERS, "poly")}
    status: dict[str, dict[str, int]] = {m: {} for m in (*FITTERS, "poly")}
    t0 = time.perf_counter()
    fitting.fit_fourier(np.linspace(0, 1, 8), np.ones(8))  # pay the scipy import here
    print(f"first call (scipy import): {time.perf_counter() - t0:.3f} s")
    for shape, pts in shapes(rng).items():
        for population in (2000, 20000):
            for desc, (x, y, models) in descriptors(pts, rng, population).items():
                for model in models:
                    best = np.inf
                    for _ in range(args.repeat):
                        t = time.process_time()
                        res = FITTERS[model](x, y, 8)
                        best = min(best, time.process_time() - t)
                    times[model].append(best)
                    r2s[model].append(res.r2)
                    status[model][res.status] = status[model].get(res.status, 0) + 1
                    if args.verbose:
                        print(
                            f"{shape:7s} {population:6d} {desc:4s} {model:8s} "
                            f"{best * 1e3:7.1f} ms r2={res.r2:.4f} {res.status} n={res.n_starts}"
                        )
        t = time.process_time()
        res = fitting.fit_poly_surface(pts - pts.mean(axis=0))
        times["poly"].append(time.process_time() - t)
        r2s["poly"].append(res.r2)
        status["poly"][res.status] = status["poly"].get(res.status, 0) + 1
    print(
        f"{'model':8s} {'fits':>5s} {'cpu mean':>8s} {'cpu max':>8s} "
        f"{'min R2':>7s} {'med R2':>7s}  status"
    )
    for model, ts in times.items():
        r = np.asarray(r2s[model], dtype=float)
        print(
            f"{model:8s} {len(ts):5d} {np.mean(ts) * 1e3:8.1f} {np.max(ts) * 1e3:8.1f} "
            f"{np.nanmin(r):7.4f} {np.nanmedian(r):7.4f}  {status[model]}"
        )
    per_object = (
        6 * np.mean(times["gauss"]) + 4 * np.mean(times["sin"]) + 10 * np.mean(times["fourier"])
    )
    print(f"estimated per object (6 gauss8 + 4 sin8 + 10 fourier8): {per_object:.3f} s")


if __name__ == "__main__":
    main()
