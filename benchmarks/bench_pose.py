"""When no pose is given: a descriptor model beside the network on raw voxels, every object
turned by its own random rotation, on N training objects a class, scored on the whole test split.

Every object used (the first ``max(--sizes)`` training objects of each class by id, and every
test object) is rotated as ``bench_voxel_network.py --rotate`` rotates it. Its features are then
made from the rotated cloud by the feature stage's own code (:func:`cloudsig.features.extraction.extract_features`
with the run's parameters and object seed, the views added at ``--views``), and its occupancy
voxels as the voxel benchmark makes them. For each size the descriptor model (``--model`` of
config.yaml's recognizer catalog on ``--vector``: by default boosted J48 with 100 members on
VP, the recognizer's choice on ModelNet10 at 5, 10 and 38 objects a class) and the voxel network
(the voxel benchmark's settings) are fitted on the same rotated rows and compared on the same
rotated test objects by McNemar's exact test.

    .venv/bin/python benchmarks/bench_pose.py RUN/results --sizes 5 10 20 38 60 -o pose.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

_JOB: dict = {}


def _rotated(task: tuple[str, int]) -> tuple[dict, np.ndarray]:
    """One object's features and voxels, made from its randomly rotated cloud."""
    from bench_voxel_network import occupancy, random_rotation

    from cloudsig.data.io.ply import read_ply_points
    from cloudsig.features.extraction import extract_features

    object_id, object_seed = task
    rotation = random_rotation(object_id, _JOB["seed"])
    points = read_ply_points(_JOB["results"] / "clouds" / f"{object_id}.ply") @ rotation.T
    return (extract_features(points, _JOB["params"], object_seed),
            occupancy(points, _JOB["grid"]))


def main() -> None:
    from bench_voxel_network import first_per_class, voxel_network
    from recognizer_bench import documents, merged_config, object_seeds

    from cloudsig.features.matrices import build_matrix
    from cloudsig.learning.columns import attribute_columns, encode_features
    from cloudsig.learning.metrics.paired_tests import mcnemar_test
    from cloudsig.learning.models import build_model
    from cloudsig.recognizer.training import holdout_report

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (features, clouds, manifest), with a test split")
    parser.add_argument("--sizes", type=int, nargs="+", default=[5, 10, 20, 38, 60])
    parser.add_argument("--vector", default="view_polynomial")
    parser.add_argument("--model", default="boosting_tree_100")
    parser.add_argument("--views", type=int, default=8)
    parser.add_argument("--grid", type=int, default=16)
    parser.add_argument("--hidden", type=int, nargs="+", default=[512, 128])
    parser.add_argument("--epochs", type=int, default=200)
    parser.add_argument("--alpha", type=float, default=1e-3)
    parser.add_argument("--seed", type=int, default=20161212)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config([])
    spec = config["recognizer"]["models"][args.model]
    hyperparameters = {**config["learning"]["hyperparameters"], **(spec.get("hyperparameters") or {})}
    docs = documents(args.results, max(args.sizes))
    seeds = object_seeds(args.results)
    _JOB.update(results=args.results, seed=args.seed, grid=args.grid,
                params={**docs[0]["parameters"], "views": {"enabled": True, "grid": args.views}})
    start = time.perf_counter()
    with Pool(args.jobs, initializer=_JOB.update, initargs=(dict(_JOB),)) as pool:
        made = pool.map(_rotated, [(d["object_id"], seeds[d["object_id"]]) for d in docs], chunksize=8)
    feature_seconds = time.perf_counter() - start
    rotated = [{**d, "features": features} for d, (features, _) in zip(docs, made, strict=True)]
    frame, excluded = build_matrix(rotated, args.vector, on_bad_object="skip")
    kept = {o: i for i, o in enumerate(frame["object_id"])}
    voxels = np.stack([v for d, (_, v) in zip(docs, made, strict=True) if d["object_id"] in kept])
    X = encode_features(frame, attribute_columns(frame))
    ids, labels = frame["object_id"].to_numpy().astype(str), frame["label"].to_numpy().astype(str)
    split = frame["split"].to_numpy().astype(str)
    test, classes = np.flatnonzero(split == "test"), sorted(set(labels))
    points = []
    for size in args.sizes:
        train = first_per_class(ids, labels, np.flatnonzero(split == "train"), size)
        load, begin = os.getloadavg()[0], time.perf_counter()
        descriptor = build_model(spec["model"], hyperparameters, X.shape[1], len(classes), args.seed)
        described = descriptor.fit(X[train], labels[train]).predict(X[test])
        network = voxel_network(args.hidden, args.alpha, args.epochs, args.seed, len(train))
        learnt = network.fit(voxels[train], labels[train]).predict(voxels[test])
        truth = labels[test]
        versus = mcnemar_test(described == truth, learnt == truth)
        entry = {"per_class": size, "training_rows": int(len(train)), "seconds": time.perf_counter() - begin,
                 "load_before": load, "load_after": os.getloadavg()[0],
                 "descriptor": {k: v for k, v in holdout_report(truth, described, classes).items() if k != "per_class_accuracy"},
                 "network": {k: v for k, v in holdout_report(truth, learnt, classes).items() if k != "per_class_accuracy"},
                 "mcnemar_p": versus.p_value}
        points.append(entry)
        d, n = entry["descriptor"], entry["network"]
        print(f"{size} a class ({len(train)} rows): {args.model} on {args.vector} {d['accuracy']:.3f} "
              f"[{d['accuracy_ci_low']:.3f}, {d['accuracy_ci_high']:.3f}], voxel network {n['accuracy']:.3f} "
              f"[{n['accuracy_ci_low']:.3f}, {n['accuracy_ci_high']:.3f}], McNemar p {versus.p_value:.3g}; "
              f"{entry['seconds']:.0f} s, load {load:.1f}", flush=True)
    if args.output:
        args.output.write_text(json.dumps({"vector": args.vector, "model": args.model, "objects": len(docs),
                                           "excluded": excluded, "feature_seconds": feature_seconds,
                                           "points": points}, indent=1, default=float) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
