"""Benchmark: 10-fold CV of each of the twelve Chapter 5 models on a dissertation-sized matrix.

A synthetic matrix of 300 objects (50 classes x 6, like the dissertation's data set) with the
Fourier-Polynomial layout (203 attributes) or the Gaussian-Sinusoid-Polynomial one (263) and a
class-dependent signal. Each model is run with :func:`cloudsig.learning.model_selection.evaluation.run_model`
(one thread, as the workflow runs it) and its fit-on-all-data time, CV time and wall time are
printed; the projection at the end estimates the learning stage (24 runs + the 2 x 16 impact
runs of the best models) on ``--cores`` cores.

    .venv/bin/python benchmarks/bench_learning.py                 # both vectors, all models
    .venv/bin/python benchmarks/bench_learning.py --vector fourier --models tree mlp
    .venv/bin/python benchmarks/bench_learning.py --epochs 200    # cheaper MLP setting
    .venv/bin/python benchmarks/bench_learning.py --profile --vector fourier --json before.json
    .venv/bin/python benchmarks/bench_learning.py --profile --vector fourier --compare before.json
    .venv/bin/python benchmarks/bench_learning.py --speed --json speed.json

``--profile`` says where the time goes instead of running the CV. For each model (default
:data:`PROFILE_MODELS`: the three primitives, their bagging and boosting, and one stacking,
whose base layer the three stacking models share) it fits the first CV fold once (270 rows,
not the full 10-fold CV) and reports the fit's wall time without a profiler, and from a
second, cProfile'd run the share of *arithmetic* and of *Python overhead*:

- arithmetic: the own time of cProfile's C-level entries from numpy, scikit-learn or scipy
  (``{method 'argsort' of 'numpy.ndarray' objects}``, ``{method 'reduce' of 'numpy.ufunc'
  objects}``, ``np.take``/``cumsum`` methods, the random Generator, scikit-learn's Cython tree
  builder ``{method 'build' of ...TreeBuilder objects}``); names matched by
  :data:`ARITHMETIC_MARKERS`;
- overhead: everything else: the own time of Python frames (interpreter, call overhead) and
  of the other built-ins (``len``, ``isinstance``, dict methods).

The cProfile split is biased, and the output says so: in CPython 3.11 cProfile sees a call
only to a builtin function or method, so ufuncs called directly (``np.matmul(a, b, out=c)``,
``np.exp``) and array operators (``a += b``, ``a - b``, fancy indexing) count in the calling
Python function's own time (arithmetic reads low), and cProfile's own per-call cost counts
as overhead (the ``cProfile x`` column: profiled over unprofiled wall). Hence two estimates
without a profiler: for the MLP (:func:`mlp_replay`) the fit's numpy operations at its shapes
timed back to back, once call by call (numpy's per-call cost included) and once on 16
stacked batches divided by 16 (the arithmetic alone), against the fit's wall time; for the
forest (:func:`forest_split_timing`) ``perf_counter`` around the split search
(``search_level``/``search_node``) and its gain kernels (``level_gains``/``node_gains``)
against the whole fit (the rest is the tree-building loop). ``--json`` saves the profile with
the git commit, the machine, the load average and the method; ``--compare BEFORE.json``
prints a saved profile beside the new one.

``--speed`` measures what docs/performance.md's targets name, on the first CV fold's rows and
one core: network fits a second with Weka's settings, alone and trained together
(:func:`network_speed`, weights checked bit for bit), and a forest of 10 trees, this
project's RandomTree against scikit-learn's forest with the same K (:func:`forest_speed`).
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
import pandas as pd

DESCRIPTORS = ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2")
POLY = (
    "p00 p10 p01 p20 p11 p02 p30 p21 p12 p03 p40 p31 p22 p13 p04 p50 p41 p32 p23 p14 p05".split()
)
SIZES = ("very_small", "small", "medium", "large", "very_large")


def vector_columns(vector: str) -> list[str]:
    """Attribute columns of a feature vector (Section 4.4)."""
    cols = ["size_class", "symmetry"]
    if vector == "fourier":
        coefs = ["a0"] + [f"{ab}{i}" for i in range(1, 9) for ab in "ab"] + ["w"]
        cols += [f"{d}.fourier.{c}" for d in DESCRIPTORS for c in coefs]
    else:
        for d in DESCRIPTORS:
            model = "sin" if d in ("A1", "A2", "T1", "T2") else "gauss"
            cols += [f"{d}.{model}.{x}{i}" for i in range(1, 9) for x in "abc"]
    return cols + [f"poly.{p}" for p in POLY]


def synthetic_matrix(vector: str, n_classes: int = 50, per_class: int = 6, seed: int = 0,
                     signal: float = 0.6) -> pd.DataFrame:
    """Matrix with class centres N(0, signal^2) plus unit noise; size class from the class."""
    rng = np.random.default_rng(seed)
    columns = vector_columns(vector)
    numeric = [c for c in columns if c != "size_class"]
    y = np.repeat(np.arange(n_classes), per_class)
    centres = rng.normal(scale=signal, size=(n_classes, len(numeric)))
    df = pd.DataFrame(centres[y] + rng.normal(size=(len(y), len(numeric))), columns=numeric)
    df["size_class"] = [SIZES[c % len(SIZES)] for c in y]
    df = df[columns]
    df.insert(0, "split", "all")
    df.insert(0, "label", [f"class_{c:02d}" for c in y])
    df.insert(0, "object_id", [f"class_{c:02d}_{i:03d}" for i, c in enumerate(y)])
    return df


def one_run(args: tuple[str, str, dict, int, int]) -> dict[str, Any]:
    """Run one (vector, model) and return its timings."""
    from cloudsig.learning.model_selection.evaluation import run_model

    vector, model, hyper, folds, threads = args
    df = synthetic_matrix(vector)
    t0 = time.perf_counter()
    metrics, _ = run_model(
        df, model, hyper, {"protocol": "cv", "folds": folds, "repeats": 1, "seed": 1},
        n_threads=threads,
    )
    return {
        "vector": vector,
        "model": model,
        "accuracy": round(metrics["accuracy"], 4),
        "weighted_roc_auc": round(metrics["weighted_roc_auc"], 4),
        "build_time_s": round(metrics["build_time_s"], 2),
        "cv_time_s": round(metrics["cv_time_s"], 2),
        "wall_s": round(time.perf_counter() - t0, 2),
        "n_models": metrics.get("n_models"),
        "n_leaves": metrics.get("n_leaves"),
    }


# --------------------------------------------------------------------------------------
# --profile: where a fit's time goes
# --------------------------------------------------------------------------------------
#: The default models of ``--profile``: the primitives, their bagging and boosting, and one
#: stacking (the three stacking models share one base layer in the workflow; only the meta
#: classifier differs).
PROFILE_MODELS = ("tree", "mlp", "forest", "bagging_tree", "bagging_mlp", "bagging_forest",
                  "boosting_tree", "boosting_mlp", "boosting_forest", "stacking_tree")

#: Names of C-level profile entries counted as arithmetic: numpy, scikit-learn and scipy code.
ARITHMETIC_MARKERS = ("numpy", "ndarray", "ufunc", "sklearn", "scipy", "_tree.", "_criterion",
                      "_splitter", "_random", "Generator", "threadpoolctl")

PROFILE_METHOD = (
    "One fit per model on the first of the 10 CV folds (270 training rows; the model's "
    "predict_proba on the fold's 30 test rows included), seed 1, one BLAS thread. 'wall s' is "
    "that fit timed without a profiler (best of --profile-repeats). cProfile shares come from "
    "a second, profiled run of the same fit: 'arithmetic' is the own time of C-level entries "
    "(cProfile's '~' rows) from numpy, scikit-learn or scipy (numpy methods such as "
    "ndarray.argsort, ufunc.reduce/accumulate, np.take, the Generator, sklearn's Cython tree "
    "builder); 'overhead' is all the rest (Python frames' own time, other built-ins). In "
    "CPython 3.11 cProfile does not see ufuncs called directly (np.matmul(...), np.exp(...)) "
    "nor array operators (a += b, a[i], a - b): their time lands in the calling Python "
    "function's own time, so the cProfile arithmetic share is a lower bound, and cProfile's "
    "per-call cost inflates the overhead (the 'cProfile x' column: profiled / unprofiled wall). "
    "Independent estimates without cProfile: MLP, the same 22 per-batch numpy operations and "
    "the per-epoch shuffle at the fit's shapes, run back to back in the batch's order "
    "(timeit) and multiplied by the batch count ('numpy calls'), and the same operations on 16 stacked batches "
    "divided by 16 ('arithmetic', per-call cost amortized); forest, perf_counter around the "
    "split-search functions ('gain kernels' level_gains/node_gains, 'split search' "
    "search_level/search_node) against the whole fit."
)


def _profile_problem(vector: str):
    """Encoded matrix, labels, the first CV fold's rows and the attribute count."""
    from cloudsig.learning.columns import attribute_columns, encode_features
    from cloudsig.learning.model_selection.evaluation import evaluation_splits

    df = synthetic_matrix(vector)
    cols = attribute_columns(df)
    X = encode_features(df, cols, dtype=np.float32)  # run_model's dtype
    y = df["label"].astype(str).to_numpy()
    _, _, folds = evaluation_splits(df, {"protocol": "cv", "folds": 10, "repeats": 1, "seed": 1})
    tr, te = folds[0][0]
    return X, y, tr, te, len(cols)


def _one_fit(model: str, hyper: dict, X, y, tr, te, n_attr: int) -> None:
    """Fit ``model`` on rows ``tr`` and predict rows ``te``, as one fold of run_model does."""
    from cloudsig.learning.models import build_model

    n_cls = len(np.unique(y[tr]))
    fitted = build_model(model, hyper, n_attr, n_cls, 1).fit(X[tr], y[tr])
    fitted.predict_proba(X[te])


#: Python frames whose own time is a compiled call cProfile does not see (Cython functions
#: are not builtin functions to it): scikit-learn's ``BaseDecisionTree._fit``, whose body's
#: time is the Cython ``builder.build`` (its input checks take well under a millisecond).
COMPILED_BODIES = (("sklearn/tree/_classes.py", "_fit"),)


def _is_arithmetic(key: tuple[str, int, str]) -> bool:
    filename, _, name = key
    if filename == "~":
        return any(m in name for m in ARITHMETIC_MARKERS)
    path = filename.replace("\\", "/")
    return any(path.endswith(f) and name == fn for f, fn in COMPILED_BODIES)


def _short(key: tuple[str, int, str]) -> str:
    filename, line, name = key
    if filename == "~":
        return name
    parts = filename.replace("\\", "/").split("/")
    if "site-packages" in parts:
        parts = parts[parts.index("site-packages") + 1:]
    elif "cloudsig" in parts:
        parts = parts[parts.index("cloudsig"):]
    return f"{'/'.join(parts[-2:])}:{line}({name})"


#: Primitive fit functions: (file suffix, function name) -> family.
#: The function whose cumulative time is a family's fits. A network trains in ``train_networks``,
#: inside its own ``fit`` when alone, after its lockstep step when trained together.
_FAMILY_FITS = {("estimators/j48.py", "fit"): "tree", ("estimators/mlp.py", "train_networks"): "mlp",
                ("estimators/random_forest.py", "fit"): "forest"}


def profile_model(vector: str, model: str, hyper: dict, repeats: int, top: int) -> dict[str, Any]:
    """Unprofiled best-of-``repeats`` wall time and a cProfile breakdown of one fold's fit."""
    import cProfile
    import pstats

    from threadpoolctl import threadpool_limits

    X, y, tr, te, n_attr = _profile_problem(vector)
    with threadpool_limits(limits=1):
        walls = []
        for _ in range(max(1, repeats)):
            t0 = time.perf_counter()
            _one_fit(model, hyper, X, y, tr, te, n_attr)
            walls.append(time.perf_counter() - t0)
        prof = cProfile.Profile()
        t0 = time.perf_counter()
        prof.enable()
        _one_fit(model, hyper, X, y, tr, te, n_attr)
        prof.disable()
        profiled = time.perf_counter() - t0
    stats = pstats.Stats(prof).stats
    own_total = sum(v[2] for v in stats.values())
    arith = sum(v[2] for k, v in stats.items() if _is_arithmetic(k))
    in_base: dict[str, float] = {}
    for (filename, _, name), v in stats.items():
        for (suffix, fn), fam in _FAMILY_FITS.items():
            if name == fn and filename.replace("\\", "/").endswith(suffix):
                in_base[fam] = in_base.get(fam, 0.0) + v[3]
    ranked = sorted(stats.items(), key=lambda kv: -kv[1][2])[:top]
    return {
        "vector": vector, "model": model, "fits": 1, "train_rows": int(len(tr)),
        "wall_s": min(walls), "profiled_s": profiled,
        "cprofile_factor": profiled / min(walls),
        "arithmetic_share": arith / own_total if own_total else 0.0,
        "overhead_share": 1.0 - arith / own_total if own_total else 0.0,
        "base_fit_share": {f: t / own_total for f, t in in_base.items()},
        "top": [{"function": _short(k), "calls": int(v[1]), "own_s": round(v[2], 4),
                 "own_share": round(v[2] / own_total, 4)} for k, v in ranked],
    }


def mlp_replay(vector: str, hyper: dict, fit_s: float, stack: int = 16) -> dict[str, Any]:
    """The MLP fit's numpy operations at its shapes, timed back to back (no training loop).

    ``numpy_calls_s``: every per-batch operation of ``SigmoidMLP.fit`` (3 forward and 2
    backward matmuls, the logistic, the softmax, the deltas, the momentum step) and the
    per-epoch permutation and ``np.take`` shuffle, run back to back in the batch's order
    (``timeit``, best of 3) at the fit's shapes and multiplied by the number of batches (full
    batches and the final partial one) and epochs.
    ``arithmetic_s``: the same operations on ``stack`` batches stacked along the batch rows
    (matmul inner dimension for the weight gradients, ``stack`` parameter vectors for the
    momentum step), divided by ``stack``: the cost with numpy's per-call cost amortized.
    """
    import timeit

    from threadpoolctl import threadpool_limits

    from cloudsig.learning.models import mlp_hidden_units, resolve_hyperparameters

    hp = resolve_hyperparameters(hyper)["mlp"]
    _, y, tr, _, n_attr = _profile_problem(vector)
    n, d, k = len(tr), n_attr, len(np.unique(y[tr]))
    h = mlp_hidden_units(hp["hidden"], d, k)
    bs, epochs = min(int(hp["batch_size"]), n), int(hp["epochs"])
    f32 = np.float32
    rng = np.random.default_rng(0)

    def ops(m: int, r: int) -> list:
        """The batch's operations on ``r`` stacked batches of ``m`` rows, as closures."""
        rows = m * r
        xb = rng.uniform(-1, 1, (rows, d + 1)).astype(f32)  # scaled inputs, Glorot weights
        w1 = rng.uniform(-1, 1, (d + 1, h)).astype(f32) * f32(np.sqrt(2.0 / (d + h)))
        w2 = rng.uniform(-1, 1, (h + 1, k)).astype(f32) * f32(np.sqrt(2.0 / (h + k)))
        hb = np.ones((rows, h + 1), f32)
        hh = hb[:, :h]
        d1 = np.empty((rows, h), f32)
        tb = np.empty((rows, h), f32)
        zb = np.empty((rows, k), f32)
        zmax = np.empty((rows, 1), f32)
        ys = np.zeros((rows, k), f32)
        ys[np.arange(rows), rng.integers(0, k, rows)] = 1.0  # one-hot targets
        n_par = ((d + 1) * h + (h + 1) * k) * r
        params, vel, grads = (np.zeros(n_par, f32) for _ in range(3))
        g1 = np.empty((d + 1, h), f32)
        g2 = np.empty((h + 1, k), f32)
        w2h = w2[:h]
        one, mom, scale = f32(1.0), f32(0.2), f32(-0.3 / m)
        return [
            lambda: np.matmul(xb, w1, out=d1), lambda: np.negative(d1, out=d1),
            lambda: np.exp(d1, out=d1), lambda: d1.__iadd__(one),
            lambda: np.reciprocal(d1, out=hh), lambda: np.matmul(hb, w2, out=zb),
            lambda: np.max(zb, axis=1, keepdims=True, out=zmax), lambda: zb.__isub__(zmax),
            lambda: np.exp(zb, out=zb), lambda: np.sum(zb, axis=1, keepdims=True, out=zmax),
            lambda: zb.__itruediv__(zmax), lambda: zb.__isub__(ys), lambda: zb.__imul__(scale),
            lambda: np.matmul(hb.T, zb, out=g2), lambda: np.matmul(zb, w2h.T, out=d1),
            lambda: np.subtract(1.0, hh, out=tb), lambda: tb.__imul__(hh),
            lambda: d1.__imul__(tb), lambda: np.matmul(xb.T, d1, out=g1),
            lambda: vel.__imul__(mom), lambda: vel.__iadd__(grads), lambda: params.__iadd__(vel),
        ]

    def cost(fns: list, number: int) -> float:
        """Seconds per pass of ``fns`` in order (the batch's data flow), best of 3."""
        def one_pass() -> None:
            for f in fns:
                f()
        return min(timeit.repeat(one_pass, number=number, repeat=3)) / number

    n_full, rest = divmod(n, bs)
    xa = np.zeros((n, d + 1), f32)
    yy = np.zeros((n, k), f32)
    xs, ys_ = np.empty_like(xa), np.empty_like(yy)
    shuffle = [lambda: np.take(xa, rng.permutation(n), axis=0, out=xs),
               lambda: np.take(yy, rng.permutation(n), axis=0, out=ys_)]
    with np.errstate(over="ignore"), threadpool_limits(limits=1):
        per_epoch_calls = n_full * cost(ops(bs, 1), 200) + (cost(ops(rest, 1), 200) if rest else 0)
        per_epoch_arith = n_full * cost(ops(bs, stack), 20) / stack
        if rest:
            per_epoch_arith += cost(ops(rest, stack), 20) / stack
        shuffle_s = cost(shuffle, 200)
        full = ops(bs, 1)
        matmul_calls = n_full * cost([full[i] for i in (0, 5, 13, 14, 18)], 200)
    calls = epochs * (per_epoch_calls + shuffle_s)
    arith = epochs * (per_epoch_arith + shuffle_s)
    return {
        "shape": {"rows": n, "inputs": d + 1, "hidden": h, "classes": k, "batch": bs,
                  "batches_per_epoch": n_full + (1 if rest else 0), "epochs": epochs},
        "fit_s": fit_s, "numpy_calls_s": calls, "arithmetic_s": arith,
        "matmul_calls_s": epochs * matmul_calls,
        "arithmetic_share": arith / fit_s,
        "numpy_call_cost_share": (calls - arith) / fit_s,
        "interpreter_share": max(0.0, fit_s - calls) / fit_s,
        "stack": stack,
    }


def forest_split_timing(vector: str, model: str, hyper: dict) -> dict[str, Any]:
    """Time inside RandomTree's split search (perf_counter wrappers, no profiler) in one fit."""
    from threadpoolctl import threadpool_limits

    from cloudsig.learning.estimators import _split_search, random_tree

    spent = {"gain kernels": 0.0, "split search": 0.0}
    calls = {"gain kernels": 0, "split search": 0}
    saved = {}

    def timed(module, name, bucket):
        original = getattr(module, name)
        saved[(module, name)] = original

        def wrapper(*a, **kw):
            t0 = time.perf_counter()
            try:
                return original(*a, **kw)
            finally:
                spent[bucket] += time.perf_counter() - t0
                calls[bucket] += 1
        setattr(module, name, wrapper)

    X, y, tr, te, n_attr = _profile_problem(vector)
    timed(_split_search, "level_gains", "gain kernels")
    timed(_split_search, "node_gains", "gain kernels")
    timed(random_tree, "search_level", "split search")
    timed(random_tree, "search_node", "split search")
    try:
        with threadpool_limits(limits=1):
            t0 = time.perf_counter()
            _one_fit(model, hyper, X, y, tr, te, n_attr)
            total = time.perf_counter() - t0
    finally:
        for (module, name), original in saved.items():
            setattr(module, name, original)
    return {"fit_s": total, "gain_kernels_s": spent["gain kernels"],
            "gain_kernel_calls": calls["gain kernels"], "split_search_s": spent["split search"],
            "split_search_calls": calls["split search"],
            "gain_kernels_share": spent["gain kernels"] / total,
            "split_search_share": spent["split search"] / total,
            "tree_loop_share": 1.0 - spent["split search"] / total}


def network_speed(vector: str, hyper: dict, count: int = 16, repeats: int = 3) -> dict[str, Any]:
    """``--speed``: network fits a second on the first CV fold's rows, one core, alone and
    trained together (:func:`~cloudsig.learning.estimators.lockstep.fit_together`, stacks of
    ``MAX_STACK``), alternating ``repeats`` times; the weights are checked bit for bit."""
    from threadpoolctl import threadpool_limits

    from cloudsig.learning.estimators.lockstep import fit_together
    from cloudsig.learning.estimators.mlp import MAX_STACK, SigmoidMLP
    from cloudsig.learning.models import mlp_hidden_units, resolve_hyperparameters

    hp = resolve_hyperparameters(hyper)["mlp"]
    X, y, tr, _, n_attr = _profile_problem(vector)
    X, y = X[tr].astype(np.float64), y[tr]
    hidden = mlp_hidden_units(hp["hidden"], n_attr, len(np.unique(y)))

    def networks() -> list:
        return [SigmoidMLP(hidden_units=hidden, learning_rate=float(hp["learning_rate"]),
                           momentum=float(hp["momentum"]), epochs=int(hp["epochs"]),
                           batch_size=int(hp["batch_size"]), random_state=seed) for seed in range(count)]

    alone_s, together_s, same = [], [], True
    with threadpool_limits(limits=1):
        for _ in range(repeats):
            t0 = time.perf_counter()
            alone = [net.fit(X, y) for net in networks()]
            alone_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            together = fit_together([(net, X, y) for net in networks()])
            together_s.append(time.perf_counter() - t0)
            same &= all(np.array_equal(a.w_hidden_, b.w_hidden_) and np.array_equal(a.w_out_, b.w_out_)
                        for a, b in zip(alone, together))
    return {"vector": vector, "rows": int(len(tr)), "inputs": n_attr + 1, "hidden": hidden,
            "networks": count, "stack": MAX_STACK,
            "alone_fits_per_s": count / float(np.median(alone_s)),
            "together_fits_per_s": count / float(np.median(together_s)),
            "same_weights": bool(same)}


def forest_speed(vector: str, fits: int = 20) -> dict[str, Any]:
    """``--speed``: a forest of 10 trees on the first CV fold's rows, one core: Weka's
    RandomTree (this project) and scikit-learn's forest with the same K, fits alternating."""
    from sklearn.ensemble import RandomForestClassifier
    from threadpoolctl import threadpool_limits

    from cloudsig.learning.estimators.random_forest import WekaRandomForest
    from cloudsig.learning.models import _max_features

    X, y, tr, _, n_attr = _profile_problem(vector)
    X, y = X[tr], y[tr]
    k = _max_features("log2+1", n_attr)
    makers = {
        "weka_random_tree_s": lambda seed: WekaRandomForest(n_estimators=10, max_features=k, random_state=seed),
        "sklearn_s": lambda seed: RandomForestClassifier(n_estimators=10, max_features=k, criterion="entropy",
                                                         n_jobs=1, random_state=seed),
    }
    times: dict[str, list[float]] = {name: [] for name in makers}
    with threadpool_limits(limits=1):
        for seed in range(fits):
            for name, make in makers.items():
                t0 = time.perf_counter()
                make(seed).fit(X, y)
                times[name].append(time.perf_counter() - t0)
    row: dict[str, Any] = {"vector": vector, "rows": int(len(tr)), "attributes": n_attr, "k": k, "fits": fits}
    for name, values in times.items():
        row[name.replace("_s", "_median_s")] = float(np.median(values))
        row[name.replace("_s", "_min_s")] = float(np.min(values))
    return row


def run_speed(args: argparse.Namespace, hyper: dict[str, dict[str, Any]]) -> None:
    """``--speed``: the network and forest measures of docs/performance.md, printed and saved."""
    import os

    vectors = ["fourier", "gsp"] if args.vector == "both" else [args.vector]
    report: dict[str, Any] = {"commit": _git_commit(), "loadavg": list(os.getloadavg()),
                              "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs",
                              "overrides": hyper, "networks": [], "forest": []}
    for v in vectors:
        report["networks"].append(network_speed(v, hyper))
        print(json.dumps(report["networks"][-1]), flush=True)
        report["forest"].append(forest_speed(v))
        print(json.dumps(report["forest"][-1]), flush=True)
    report["loadavg_end"] = list(os.getloadavg())
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(report, handle, indent=1)


def _git_commit() -> str:
    import subprocess

    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def print_profile(report: dict[str, Any], before: dict[str, Any] | None = None) -> None:
    """The per-family table (and the before/after columns when ``before`` is given)."""
    old = {(r["vector"], r["model"]): r for r in (before or {}).get("rows", [])}
    print(f"\ncommit {report['commit']}, {report['machine']}, load average "
          f"{' '.join(f'{x:.2f}' for x in report['loadavg'])}")
    if before:
        print(f"before: commit {before['commit']}, load average "
              f"{' '.join(f'{x:.2f}' for x in before['loadavg'])}")
    print("one fit per model (first CV fold, 270 training rows), not the full 10-fold CV\n")
    head = f"{'vector':8} {'model':16} {'fits':>4} {'wall s':>7} {'arith':>6} {'ovhd':>6} {'cProf x':>7}  in base fits"
    if before:
        head += "   | before: wall s  arith  ovhd"
    print(head)
    for r in report["rows"]:
        base = ", ".join(f"{f} {s:.0%}" for f, s in sorted(r["base_fit_share"].items()))
        line = (f"{r['vector']:8} {r['model']:16} {r['fits']:>4} {r['wall_s']:7.3f} "
                f"{r['arithmetic_share']:6.0%} {r['overhead_share']:6.0%} {r['cprofile_factor']:7.2f}  {base}")
        b = old.get((r["vector"], r["model"]))
        if b:
            line += (f"   | {b['wall_s']:7.3f} (x{r['wall_s'] / b['wall_s']:.2f} now) "
                     f"{b['arithmetic_share']:5.0%} {b['overhead_share']:5.0%}")
        print(line)
    for r in report["rows"]:
        print(f"\n  {r['vector']} {r['model']}: top {len(r['top'])} by own time (cProfile)")
        for t in r["top"]:
            print(f"    {t['own_share']:6.1%} {t['own_s']:8.3f} s {t['calls']:>8}  {t['function']}")
    for v, m in report.get("mlp_replay", {}).items():
        b = (before or {}).get("mlp_replay", {}).get(v)
        print(f"\n  mlp replay ({v}, {m['shape']}): fit {m['fit_s']:.3f} s; numpy calls back to back "
              f"{m['numpy_calls_s']:.3f} s (matmuls {m['matmul_calls_s']:.3f} s); arithmetic "
              f"(x{m['stack']} stacked) {m['arithmetic_s']:.3f} s -> arithmetic "
              f"{m['arithmetic_share']:.0%}, numpy per-call cost {m['numpy_call_cost_share']:.0%}, "
              f"interpreter {m['interpreter_share']:.0%}"
              + (f"  | before: fit {b['fit_s']:.3f} s, arithmetic {b['arithmetic_share']:.0%}" if b else ""))
    for key, f in report.get("forest_split", {}).items():
        b = (before or {}).get("forest_split", {}).get(key)
        print(f"\n  forest split search ({key}): fit {f['fit_s']:.3f} s; split search "
              f"{f['split_search_s']:.3f} s in {f['split_search_calls']} calls "
              f"({f['split_search_share']:.0%}), of which gain kernels {f['gain_kernels_s']:.3f} s "
              f"in {f['gain_kernel_calls']} calls ({f['gain_kernels_share']:.0%}); tree-building "
              f"loop and the rest {f['tree_loop_share']:.0%}"
              + (f"  | before: fit {b['fit_s']:.3f} s, split search {b['split_search_share']:.0%}" if b else ""))
    print(f"\nmethod: {report['method']}")


def run_profile(args: argparse.Namespace, hyper: dict[str, dict[str, Any]]) -> None:
    """``--profile``: profile one fold's fit of each model, print, save and compare."""
    import os

    vectors = ["fourier", "gsp"] if args.vector == "both" else [args.vector]
    models = args.models if args.models_given else list(PROFILE_MODELS)
    rows = []
    for v in vectors:
        for m in models:
            rows.append(profile_model(v, m, hyper, args.profile_repeats, 5))
            print(f"{v} {m}: {rows[-1]['wall_s']:.3f} s", flush=True)
    report: dict[str, Any] = {
        "commit": _git_commit(),
        "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
                   f"python {platform.python_version()}, numpy {np.__version__}",
        "loadavg": list(os.getloadavg()), "method": PROFILE_METHOD, "overrides": hyper,
        "rows": rows, "mlp_replay": {}, "forest_split": {},
    }
    for v in vectors:
        if "mlp" in models:
            fit_s = next(r["wall_s"] for r in rows if r["vector"] == v and r["model"] == "mlp")
            report["mlp_replay"][v] = mlp_replay(v, hyper, fit_s)
        if "forest" in models:
            report["forest_split"][f"{v} forest"] = forest_split_timing(v, "forest", hyper)
    report["loadavg_end"] = list(os.getloadavg())
    before = None
    if args.compare:
        with open(args.compare, encoding="utf-8") as handle:
            before = json.load(handle)
    print_profile(report, before)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(report, handle, indent=1)


def main() -> None:
    """Parse arguments, run the benchmark, print a table and a projection."""
    from cloudsig.learning.models import MODEL_NAMES

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vector", choices=["fourier", "gsp", "both"], default="both")
    parser.add_argument("--models", nargs="*", default=None,
                        help="models to run (default: all; with --profile, PROFILE_MODELS)")
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=1, help="runs in parallel (processes)")
    parser.add_argument("--epochs", type=int, default=None, help="override MLP epochs")
    parser.add_argument("--batch-size", type=int, default=None, help="override MLP batch size")
    parser.add_argument("--cores", type=int, default=2, help="cores assumed by the projection")
    parser.add_argument("--json", default=None, help="write the rows (or the profile) to this JSON file")
    parser.add_argument("--profile", action="store_true",
                        help="where one fold's fit spends its time, per model (see the module doc)")
    parser.add_argument("--profile-repeats", type=int, default=2,
                        help="unprofiled timings of each fit (the best is reported)")
    parser.add_argument("--speed", action="store_true",
                        help="network fits a second alone and together, and the forest against scikit-learn's")
    parser.add_argument("--compare", default=None,
                        help="with --profile: a --json profile to print beside this one")
    args = parser.parse_args()
    args.models_given = args.models is not None
    if args.models is None:
        args.models = list(MODEL_NAMES)

    hyper: dict[str, dict[str, Any]] = {}
    if args.epochs is not None:
        hyper.setdefault("mlp", {})["epochs"] = args.epochs
    if args.batch_size is not None:
        hyper.setdefault("mlp", {})["batch_size"] = args.batch_size
    if args.profile:
        run_profile(args, hyper)
        return
    if args.speed:
        run_speed(args, hyper)
        return
    vectors = ["fourier", "gsp"] if args.vector == "both" else [args.vector]
    tasks = [(v, m, hyper, args.folds, args.threads) for v in vectors for m in args.models]
    t0 = time.perf_counter()
    if args.jobs > 1:
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            rows = list(pool.map(one_run, tasks))
    else:
        rows = []
        for task in tasks:
            rows.append(one_run(task))
            print(json.dumps(rows[-1]), flush=True)
    total = time.perf_counter() - t0
    frame = pd.DataFrame(rows)
    machine = platform.processor() or platform.machine()
    print(f"\nmachine: {machine}, python {platform.python_version()}")
    print(f"overrides: {hyper or 'none'}; folds {args.folds}; threads {args.threads}")
    print(frame.to_string(index=False))
    print(f"\nwall time of this benchmark: {total:.1f} s with {args.jobs} job(s)")
    serial = float(frame["wall_s"].sum())
    per_vector_impact = 0.0
    for v in vectors:
        sub = frame[frame["vector"] == v].sort_values("accuracy", ascending=False)
        if len(sub):
            # 8 subtraction + 8 singleton runs of the best model, on fewer columns (<= full cost)
            per_vector_impact += 16 * float(sub.iloc[0]["wall_s"])
    print(
        f"serial sum of runs: {serial:.1f} s; + impact (16 runs of each best model, upper "
        f"bound): {per_vector_impact:.1f} s; projected on {args.cores} cores: "
        f"{(serial + per_vector_impact) / args.cores:.1f} s (perfect packing; the longest run "
        f"{frame['wall_s'].max():.1f} s bounds it from below)"
    )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump({"rows": rows, "overrides": hyper, "total_s": total}, handle, indent=1)


if __name__ == "__main__":
    main()
