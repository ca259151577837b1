"""``predict``'s time a file once the model is loaded, for recognizers on given vectors.

Trains one recognizer per ``--vector`` on a finished run's feature documents (one candidate: the
``--model`` of config.yaml's recognizer catalog, so no choice is timed), saves it with the run's
feature pipeline and times :meth:`cloudsig.Recognizer.predict` on ``FILES`` one after another in
one process; the first file (imports, first calls) is reported apart. A vector marked with a
population setting (``fourier_polynomial:rate10_bins32``) re-computes that setting's ten
distributions for every file, which is what this measures beside the run's own vector.

    .venv/bin/python benchmarks/bench_predict.py RUN/results --views 8 \\
        --vector fourier_polynomial+view_polynomial --vector fourier_polynomial:rate10_bins32+view_polynomial \\
        --files ../shared/datasets/modelnet10-pcd1024/test/chair/*.pcd
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def main() -> None:
    from recognizer_bench import documents, merged_config

    from cloudsig import Recognizer
    from cloudsig.catalog.descriptors import vector_settings
    from cloudsig.features.extraction import feature_params
    from cloudsig.recognizer.training import save_recognizer, train_recognizer

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (features, clouds, manifest)")
    parser.add_argument("--vector", action="append", required=True, help="a recognizer's vector (repeatable)")
    parser.add_argument("--model", default="boosting_tree_100", help="a model of the recognizer catalog")
    parser.add_argument("--views", type=int, default=None, help="add the views (this grid) from the run's clouds")
    parser.add_argument("--files", nargs="+", required=True, type=Path)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config([])
    if args.views is not None:
        config["views"] = {"enabled": True, "grid": args.views}
    settings = {**config["recognizer"], "soft_vote": False, "models": {args.model: config["recognizer"]["models"][args.model]}}
    populations = tuple(dict.fromkeys(s for v in args.vector for s in vector_settings(v)))
    docs = documents(args.results, None, args.views, populations)
    pipeline = {"features": {**feature_params(config), **docs[0]["parameters"],
                             **({"views": config["views"]} if args.views is not None else {})},
                "cloud": config["cloud"], "units": config["dataset"]["units"]}
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for vector in args.vector:
            estimator, metadata, report = train_recognizer(docs, {**settings, "vectors": [vector]},
                                                           config["learning"]["hyperparameters"], int(config["seed"]), jobs=2)
            model = Path(folder) / "model.skops"
            save_recognizer(estimator, metadata, report, pipeline, config["dataset"], "bench", str(model),
                            str(Path(folder) / "model.json"))
            start = time.perf_counter()
            recognizer = Recognizer(str(model))
            loading = time.perf_counter() - start
            load, times = os.getloadavg()[0], []
            for path in args.files:
                start = time.perf_counter()
                result = recognizer.predict(str(path))
                times.append(time.perf_counter() - start)
                if not result["ok"]:
                    raise SystemExit(f"{path}: {result}")
            rows.append({"vector": vector, "model": args.model, "load_model_s": loading, "first_file_s": times[0],
                         "files": len(times) - 1, "mean_s": statistics.fmean(times[1:]),
                         "median_s": statistics.median(times[1:]), "load_before": load,
                         "load_after": os.getloadavg()[0]})
    print("| vector | model | loading s | first file s | mean s a file (median) | files | load |\n|---|---|---|---|---|---|---|")
    for row in rows:
        print(f"| {row['vector']} | {row['model']} | {row['load_model_s']:.2f} | {row['first_file_s']:.2f} | "
              f"{row['mean_s']:.3f} ({row['median_s']:.3f}) | {row['files']} | "
              f"{row['load_before']:.1f}–{row['load_after']:.1f} |")
    if args.output:
        args.output.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
