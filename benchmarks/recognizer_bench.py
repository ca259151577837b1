"""Train the recognizer (``recognizer.choice: auto``) on a finished run's feature documents, as
the workflow's ``recognizer`` rule does, and report the choice, the nested estimate, the test
split's accuracies and the time, with the machine's load.

The settings are the ``recognizer`` and ``learning.hyperparameters`` sections of ``config.yaml``
with each ``--config`` overlay on top (the workflow's merge). ``--per-class N`` keeps N training
objects a class (the first N by object id) and the whole test split: how accuracy grows with data.

    .venv/bin/python benchmarks/recognizer_bench.py RUN/results --config configs/best.yaml -o out.json
    .venv/bin/python benchmarks/recognizer_bench.py RUN/results --config configs/best.yaml --per-class 20
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path


def merged_config(overlays: list[str]) -> dict:
    """``config.yaml`` with each overlay merged over it, section by section (Snakemake's merge)."""
    import yaml

    root = Path(__file__).resolve().parents[1]
    config = yaml.safe_load((root / "config.yaml").read_text(encoding="utf-8"))

    def merge(base: dict, over: dict) -> dict:
        for key, value in over.items():
            base[key] = merge(dict(base.get(key) or {}), value) if isinstance(value, dict) and isinstance(base.get(key), dict) else value
        return base

    for path in overlays:
        config = merge(config, yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {})
    return config


def documents(results: Path, per_class: int | None, views: int | None = None,
              populations: tuple[str, ...] = ()) -> list[dict]:
    """The run's feature documents (excluded objects left out); with ``per_class`` the first
    ``per_class`` training objects of each class by id, and every test object. With ``views``
    (a grid) each document gains the ``views`` section the feature stage would store with
    ``views.enabled`` (:func:`cloudsig.features.views.view_document`), from the run's cloud.
    With ``populations`` (setting names) each gains its descriptors at those settings, as rule
    recognizer_population computes them from the cloud and the manifest's object seed."""
    from cloudsig.features.extraction import read_feature_document

    docs = [d for d in (read_feature_document(p) for p in sorted((results / "features").glob("*.json")))
            if "excluded" not in d]
    if per_class is not None:
        kept, counts = [], {}
        for doc in sorted(docs, key=lambda d: d["object_id"]):
            if doc.get("split") == "test":
                kept.append(doc)
            elif counts.get(doc["label"], 0) < per_class:
                counts[doc["label"]] = counts.get(doc["label"], 0) + 1
                kept.append(doc)
        docs = kept
    if views is not None:
        from cloudsig.data.io.ply import read_ply_points
        from cloudsig.features.extraction import stored_digits
        from cloudsig.features.views import view_document

        for doc in docs:
            points = read_ply_points(results / "clouds" / f"{doc['object_id']}.ply")
            doc["features"]["views"] = view_document(points, {"grid": views}, stored_digits(doc["parameters"]))
    if populations:
        docs = with_populations(results, docs, populations)
    return docs


def object_seeds(results: Path) -> dict[str, int]:
    """Each object's seed, from the run's manifest: the seed its cloud and features were made with."""
    import csv

    with open(results / "dataset" / "manifest.tsv", encoding="utf-8") as handle:
        return {row["object_id"]: int(row["seed"]) for row in csv.DictReader(handle, delimiter="\t")}


def with_populations(results: Path, docs: list[dict], settings: tuple[str, ...]) -> list[dict]:
    """``docs`` with their descriptors at each of ``settings`` attached (:func:`documents`)."""
    from cloudsig.catalog.descriptors import parse_setting
    from cloudsig.data.io.ply import read_ply_points
    from cloudsig.features.populations import descriptors_at_population, with_population

    seeds = object_seeds(results)
    out = []
    for doc in docs:
        points = read_ply_points(results / "clouds" / f"{doc['object_id']}.ply")
        for setting in settings:
            rate, bins = parse_setting(setting)
            descriptors, _ = descriptors_at_population(points, doc["parameters"], rate, [bins],
                                                       seeds[doc["object_id"]])[bins]
            doc = with_population(doc, setting, descriptors)
        out.append(doc)
    return out


def main() -> None:
    from cloudsig.recognizer.training import train_recognizer

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (its features/)")
    parser.add_argument("--config", action="append", default=[], help="an overlay, e.g. configs/best.yaml")
    parser.add_argument("--per-class", type=int, default=None, help="training objects kept a class")
    parser.add_argument("--views", type=int, default=None, help="add the views (this grid) from the run's clouds")
    parser.add_argument("--jobs", type=int, default=None, help="worker processes (default recognizer.threads)")
    parser.add_argument("-o", "--output", type=Path, default=None, help="write the report here as JSON")
    parser.add_argument("--model", type=Path, default=None, help="save the recognizer here (.skops)")
    args = parser.parse_args()
    import logging

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    config = merged_config(args.config)
    settings = config["recognizer"]
    docs = documents(args.results, args.per_class, args.views)
    load_before = os.getloadavg()
    start = time.perf_counter()
    estimator, metadata, report = train_recognizer(docs, settings, config["learning"]["hyperparameters"],
                                                   int(config["seed"]), jobs=args.jobs or int(settings["threads"]))
    if args.model:
        from cloudsig.data.dataset import max_file_bytes
        from cloudsig.features.extraction import feature_params
        from cloudsig.recognizer.training import save_recognizer

        pipeline = {"features": feature_params(config), "cloud": config["cloud"], "units": config["dataset"]["units"],
                    "max_bytes": max_file_bytes(config["dataset"])}
        save_recognizer(estimator, metadata, report, pipeline, config["dataset"], "benchmark", str(args.model),
                        str(args.model.with_suffix(".json")))
    report.pop("training_labels")
    report.update({"wall_seconds": time.perf_counter() - start, "load_before": load_before,
                   "load_after": os.getloadavg(), "per_class": args.per_class, "chosen": metadata["recognizer"]})
    text = json.dumps(report, indent=1, default=float)
    if args.output:
        args.output.write_text(text + "\n", encoding="utf-8")
    nested, test = report["nested_cv"], report.get("test")
    print(f"{len(docs)} objects, {report['n_training_objects']} training; chosen {metadata['recognizer']['chosen']}, "
          f"runner-up {metadata['recognizer']['runner_up']}")
    print(f"nested CV {nested['accuracy']:.4f} ± {nested['accuracy_se']:.4f}; "
          + (f"test {test['accuracy']:.4f} ({test['correct']}/{test['n_test_objects']}), mean per class "
             f"{test['mean_per_class_accuracy']:.4f}; " if test else "")
          + f"{report['wall_seconds']:.0f} s, load {load_before[0]:.1f} -> {report['load_after'][0]:.1f}")


if __name__ == "__main__":
    main()
