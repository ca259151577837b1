"""The recognizer's choice with and without halving on the ensemble's size, side by side.

Runs :func:`cloudsig.learning.model_selection.selection.select` (the choice alone, not the
nested estimate) on a finished run's feature documents with ``config.yaml``'s recognizer
catalog (overlays with ``--config``), once with each ``--members`` value (``none``: halving on
the rows alone, one round where they are too few to halve), and prints the time, the rounds and
the choice of each, with the machine's load.

    .venv/bin/python benchmarks/bench_halving.py RUN/results --members 10 -o halving.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def main() -> None:
    from recognizer_bench import documents, merged_config

    from cloudsig.learning.model_selection.selection import select
    from cloudsig.recognizer.training import (
        _selection_settings,
        candidates_of,
        recognizer_matrices,
        training_mask,
    )

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (its features/)")
    parser.add_argument("--config", action="append", default=[], help="an overlay, e.g. configs/best.yaml")
    parser.add_argument("--per-class", type=int, default=None, help="training objects kept a class")
    parser.add_argument("--members", nargs="+", default=["none", "10"],
                        help="min_members values to try, in order ('none': the rows alone)")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config(args.config)
    settings = config["recognizer"]
    ids, matrices, _, _ = recognizer_matrices(documents(args.results, args.per_class), list(settings["vectors"]), "skip")
    labels = ids["label"].to_numpy().astype(str)
    rows = [i for i, t in enumerate(training_mask(ids["split"])) if t]
    n_classes = len(set(labels[rows]))
    candidates, _ = candidates_of(settings, len(rows) / n_classes)
    options = _selection_settings(settings, len(rows), n_classes)
    runs = []
    for members in [None if m == "none" else int(m) for m in args.members]:
        load = os.getloadavg()[0]
        start = time.perf_counter()
        chosen = select(matrices, labels, candidates, rows=rows, seed=int(config["seed"]),
                        hyperparameters=config["learning"]["hyperparameters"], jobs=args.jobs,
                        **{**options, "min_members": members})
        seconds = time.perf_counter() - start
        runs.append({"min_members": members, "seconds": seconds, "load_before": load,
                     "load_after": os.getloadavg()[0], "chosen": chosen.chosen, "runner_up": chosen.runner_up,
                     "rounds": chosen.rounds, "finalists": chosen.finalists})
        print(f"min_members {members}: {seconds:.0f} s (load {load:.1f}); chosen {chosen.chosen}; "
              f"rounds {[len(r['scores']) for r in chosen.rounds]}", flush=True)
    if args.output:
        args.output.write_text(json.dumps({"candidates": [c.name for c in candidates], "rows": len(rows),
                                           "runs": runs}, indent=1, default=float) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()
