"""A network learnt from raw occupancy voxels, on N training objects a class, scored on the
whole test split: the learning curve's end-to-end baseline that needs no descriptor.

Each object's cloud (a finished run's ``results/clouds``) is normalized as the feature stage
normalizes it (4.3.4: centre of geometry at the origin, enclosing sphere inscribed in the unit
cube; the dataset's own orientation) and voxelized into a ``--grid``³ occupancy grid. A
multi-layer perceptron (scikit-learn's ``MLPClassifier``: ``--hidden`` ReLU layers, Adam,
``--epochs`` passes, L2 ``--alpha``; settings fixed in advance, none chosen on the test split)
is fitted on the first N training objects of each class by id, as
``bench_learning_curve.py`` cuts them, and tested once on every test object: accuracy with its
95 % interval and the mean per-class accuracy. It is a dense network on voxels, not a
convolutional one (no deep-learning package is installed here). With ``--rotate`` every object
is first turned by its own random rotation, so no pose is given, as for scans in arbitrary
orientation. The per-object test
predictions are kept in the output, so a later run can pair them.

    .venv/bin/python benchmarks/bench_voxel_network.py RUN/results --sizes 5 10 20 38 60 0 -o voxels.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))


def random_rotation(object_id: str, seed: int) -> np.ndarray:
    """A uniformly random rotation, fixed by the object's id and the seed (a unit quaternion
    from four normal draws)."""
    import zlib

    from cloudsig.rotations import quaternion_matrix

    rng = np.random.default_rng([seed, zlib.crc32(object_id.encode("utf-8"))])
    return quaternion_matrix(rng.normal(size=4))


def occupancy(points: np.ndarray, grid: int, rotation: np.ndarray | None = None) -> np.ndarray:
    """The ``grid``³ occupancy (0/1) of a cloud normalized into the cube [-1/2, 1/2]³, after
    ``rotation`` when one is given."""
    from cloudsig.features.geometry import normalize

    if rotation is not None:
        points = points @ rotation.T
    cells = np.clip(((normalize(points) + 0.5) * grid).astype(int), 0, grid - 1)
    volume = np.zeros((grid, grid, grid), dtype=np.float32)
    volume[cells[:, 0], cells[:, 1], cells[:, 2]] = 1.0
    return volume.ravel()


def first_per_class(ids: np.ndarray, labels: np.ndarray, rows: np.ndarray, size: int) -> np.ndarray:
    """The first ``size`` of ``rows`` of each class by id (all of them for ``size`` 0), as the
    learning curve cuts its training rows."""
    if not size:
        return rows
    by_id = rows[np.argsort(ids[rows], kind="stable")]
    return np.concatenate([by_id[labels[by_id] == c][:size] for c in sorted(set(labels))])


def voxel_network(hidden: list[int], alpha: float, epochs: int, seed: int, rows: int):
    """The benchmark's network: scikit-learn's MLPClassifier with fixed settings."""
    from sklearn.neural_network import MLPClassifier

    return MLPClassifier(hidden_layer_sizes=tuple(hidden), alpha=alpha, max_iter=epochs, random_state=seed,
                         batch_size=min(200, rows))


def main() -> None:
    from recognizer_bench import documents

    from cloudsig.data.io.ply import read_ply_points
    from cloudsig.recognizer.training import holdout_report

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (features, clouds), with a test split")
    parser.add_argument("--sizes", type=int, nargs="+", default=[5, 10, 20, 38, 60, 0])
    parser.add_argument("--grid", type=int, default=16)
    parser.add_argument("--hidden", type=int, nargs="+", default=[512, 128])
    parser.add_argument("--epochs", type=int, default=200)
    parser.add_argument("--alpha", type=float, default=1e-3)
    parser.add_argument("--seed", type=int, default=20161212)
    parser.add_argument("--rotate", action="store_true",
                        help="rotate every object (training and test) by its own random rotation first: no given pose")
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    docs = documents(args.results, None)
    start = time.perf_counter()
    X = np.stack([occupancy(read_ply_points(args.results / "clouds" / f"{d['object_id']}.ply"), args.grid,
                            random_rotation(d["object_id"], args.seed) if args.rotate else None) for d in docs])
    voxel_seconds = time.perf_counter() - start
    ids = np.array([d["object_id"] for d in docs])
    labels = np.array([d["label"] for d in docs]).astype(str)
    split = np.array([d.get("split") for d in docs]).astype(str)
    test = np.flatnonzero(split == "test")
    classes = sorted(set(labels))
    points = []
    for size in args.sizes:
        train = first_per_class(ids, labels, np.flatnonzero(split == "train"), size)
        load, start = os.getloadavg()[0], time.perf_counter()
        network = voxel_network(args.hidden, args.alpha, args.epochs, args.seed, len(train))
        network.fit(X[train], labels[train])
        predicted = network.predict(X[test])
        report = holdout_report(labels[test], predicted, classes)
        points.append({"per_class": size or "all", "training_rows": int(len(train)), "seconds": time.perf_counter() - start,
                       "load_before": load, "load_after": os.getloadavg()[0], "epochs_run": int(network.n_iter_),
                       "network": {k: v for k, v in report.items() if k != "per_class_accuracy"},
                       "predictions": dict(zip(ids[test].tolist(), predicted.tolist(), strict=True))})
        row = points[-1]
        print(f"{row['per_class']} a class ({len(train)} rows): {report['accuracy']:.3f} "
              f"[{report['accuracy_ci_low']:.3f}, {report['accuracy_ci_high']:.3f}], per class "
              f"{report['mean_per_class_accuracy']:.3f}; {row['seconds']:.0f} s, {row['epochs_run']} epochs, "
              f"load {load:.1f}", flush=True)
    if args.output:
        args.output.write_text(json.dumps({"grid": args.grid, "hidden": args.hidden, "epochs": args.epochs,
                                           "rotate": args.rotate,
                                           "alpha": args.alpha, "voxel_seconds": voxel_seconds, "points": points},
                                          indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
