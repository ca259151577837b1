"""The ``cloudsig`` command line: predict, inspect features, plot distributions, benchmark, fuzz the readers."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path


def _printable(text: str) -> str:
    """``text`` with the undecodable bytes of a file name (surrogate escapes) shown as ``\\xNN``,
    so it prints on any terminal encoding instead of raising UnicodeEncodeError."""
    try:
        return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    except UnicodeEncodeError:
        return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _predict(args: argparse.Namespace) -> int:
    from cloudsig.errors import CloudsigError
    from cloudsig.learning.predict import predict_files

    try:
        results = predict_files(args.model, args.files, top=args.top)
    except CloudsigError as error:
        print(_printable(f"cloudsig predict: {error}"), file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(results, indent=1))
    for result in results:
        if not result["ok"]:
            print(_printable(f"error: {result['error']}"), file=sys.stderr)
        elif not args.json:
            ranked = ", ".join(f"{t['class']} {t['probability']:.3f}" for t in result["top"])
            print(_printable(f"{result['file']}: {result['predicted']}  ({ranked})"))
    return 0 if all(r["ok"] for r in results) else 1


def _features(args: argparse.Namespace) -> int:
    from cloudsig.errors import CloudsigError
    from cloudsig.features.extraction import feature_params
    from cloudsig.learning.predict import file_features

    config = load_config(args.config)
    pipeline = {
        "features": feature_params(config),
        "cloud": config["cloud"],
        "units": args.units or config["dataset"]["units"],
    }
    try:
        features = file_features(args.file, pipeline, int(config["seed"]))
    except CloudsigError as error:
        print(f"cloudsig features: {error}", file=sys.stderr)
        return 1
    text = json.dumps({"file": args.file, "features": features}, indent=1)
    if args.output:
        from cloudsig.atomic import atomic_write_text

        atomic_write_text(args.output, text)
    else:
        print(text)
    return 0


def _plot(args: argparse.Namespace) -> int:
    from cloudsig.figures.plots import plot_distributions

    with open(args.features, encoding="utf-8") as handle:
        document = json.load(handle)
    features = document.get("features", document)
    title = document.get("object_id") or document.get("file") or args.features
    plot_distributions(features, args.output, title=str(title))
    return 0


def load_config(path: str) -> dict:
    """The YAML configuration file at ``path`` (the ``features`` and ``bench`` sub-commands)."""
    import yaml

    with open(path, encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def bench_feature_params(path: str) -> dict:
    """The feature parameters (:func:`cloudsig.features.extraction.feature_params`) of the
    configuration file at ``path`` (``cloudsig bench --config``); a :class:`CloudsigError`
    whose one-line message names the file when it is missing, unreadable or lacks a section."""
    import yaml

    from cloudsig.errors import CloudsigError
    from cloudsig.features.extraction import FEATURE_SECTIONS, feature_params

    try:
        config = load_config(path)
    except FileNotFoundError:
        raise CloudsigError(f"config file not found: {path}") from None
    except OSError as error:
        raise CloudsigError(f"cannot read config file {path}: {error.strerror or error}") from None
    except yaml.YAMLError as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise CloudsigError(f"config file {path} is not valid YAML: {reason}") from None
    if not isinstance(config, dict):
        raise CloudsigError(f"config file {path} does not hold a mapping of sections")
    missing = [key for key in FEATURE_SECTIONS if key not in config]
    if missing:
        raise CloudsigError(f"config file {path} lacks the feature section(s) {', '.join(missing)}")
    return feature_params(config)


def _bench(args: argparse.Namespace) -> int:
    from cloudsig.bench import run_benchmarks
    from cloudsig.errors import CloudsigError

    try:
        params = bench_feature_params(args.config)
    except CloudsigError as error:
        print(_printable(f"cloudsig bench: {error}"), file=sys.stderr)
        return 2
    return run_benchmarks(args.what, args.output, feature_params=params, results=args.results)


def _fuzz(args: argparse.Namespace) -> int:
    from cloudsig.atomic import atomic_write_text
    from cloudsig.bench.fuzz import OUTCOMES, run_fuzz

    report = run_fuzz(cases=args.cases, seed=args.seed, workers=args.workers, timeout_s=args.timeout,
                      memory_mb=args.memory_mb)
    atomic_write_text(args.output, json.dumps(report, indent=1) + "\n")
    counts = report["counts"]
    print(f"{report['cases']} cases (seed {report['seed']}) in {report['seconds']} s: "
          + ", ".join(f"{counts[name]} {name}" for name in OUTCOMES) + f" -> {args.output}")
    for case in report["not_clean"][:20]:
        print(_printable(f"  {case['outcome']}: {case['seed_file']} after {', '.join(case['mutations'])}: "
                         f"{case['message']}"))
    return 0 if report["counts"]["loaded"] + report["counts"]["clean error"] == report["cases"] else 1


def _weka_parity(args: argparse.Namespace) -> int:
    from cloudsig.bench.weka import parity_report

    folder = Path(args.matrices)
    matrices = {v: (folder / f"{v}.parquet", folder / f"{v}.arff") for v in args.vectors}
    missing = [str(p) for pair in matrices.values() for p in pair if not p.is_file()]
    if missing or not Path(args.jar).is_file():
        print(f"cloudsig weka-parity: missing {', '.join(missing or [args.jar])} "
              "(run `snakemake -j2 matrices`; Weka: `apt-get install weka`)", file=sys.stderr)
        return 2
    report = parity_report(args.jar, matrices, args.models, args.seeds, args.fold_models, Path(args.output))
    print(f"weka parity -> {report}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="cloudsig", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("predict", help="classify mesh or cloud files with a saved model")
    p.add_argument("model", help="a model file written by the workflow (results/models/*.skops)")
    p.add_argument("files", nargs="+", help="mesh (.off .ply .obj .stl) or cloud (.ply .pcd .xyz .npy) files")
    p.add_argument("--top", type=int, default=5, help="number of ranked classes to print")
    p.add_argument("--json", action="store_true", help="print machine-readable JSON")
    p.set_defaults(func=_predict)

    p = sub.add_parser("features", help="compute one file's feature document")
    p.add_argument("file")
    p.add_argument("--config", default="config.yaml")
    p.add_argument("--units", choices=["m", "cm", "mm"], default=None)
    p.add_argument("-o", "--output", default=None, help="write JSON here instead of stdout")
    p.set_defaults(func=_features)

    p = sub.add_parser("plot-distributions", help="the ten distributions of one object with both fits")
    p.add_argument("features", help="a results/features/*.json (or `cloudsig features` output)")
    p.add_argument("-o", "--output", required=True, help="PNG or PDF path")
    p.set_defaults(func=_plot)

    p = sub.add_parser("bench", help="benchmarks (results under results/benchmarks/)")
    p.add_argument("what", choices=["features", "all"])
    p.add_argument("--config", default="config.yaml",
                   help="configuration whose feature parameters are benchmarked (default: %(default)s)")
    p.add_argument("--output", default="results/benchmarks", help="where to write (default: %(default)s)")
    p.add_argument("--results", default="results",
                   help="a workflow's results folder: with `all`, its benchmarks/rules/ add the "
                        "workflow summary (default: %(default)s)")
    p.set_defaults(func=_bench)

    p = sub.add_parser("fuzz", help="mutated files of every format through the readers: loaded, clean "
                                    "error, uncaught exception, crash or hang")
    p.add_argument("--cases", type=int, default=10_000, help="number of mutated files (default: %(default)s)")
    p.add_argument("--seed", type=int, default=0, help="seed of the mutations (default: %(default)s)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default: %(default)s)")
    p.add_argument("--timeout", type=float, default=20.0, help="seconds before a case is a hang (default: %(default)s)")
    p.add_argument("--memory-mb", type=int, default=2048, help="address-space limit of a worker (default: %(default)s)")
    p.add_argument("--output", default="results/benchmarks/fuzz.json", help="report (default: %(default)s)")
    p.set_defaults(func=_fuzz)

    p = sub.add_parser("weka-parity", help="the models run by real Weka (3.6) beside cloudsig's, same data")
    p.add_argument("--jar", default="/usr/share/java/weka.jar", help="Weka's jar (default: Debian's, %(default)s)")
    p.add_argument("--matrices", default="results/matrices", help="folder of the matrices (default: %(default)s)")
    p.add_argument("--vectors", nargs="+", default=["fourier_polynomial", "gaussian_sinusoid_polynomial"])
    p.add_argument("--models", nargs="+", default=["tree", "forest", "bagging_tree", "boosting_tree",
                                                   "bagging_forest", "boosting_forest"],
                   help="models of both sides (default: %(default)s; the network's take Weka ~20 min a run)")
    p.add_argument("--fold-models", nargs="+", default=["tree", "forest"], help="models compared fold by fold")
    p.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3, 4, 5])
    p.add_argument("--output", default="results/reports/weka_parity", help="report stem (default: %(default)s)")
    p.set_defaults(func=_weka_parity)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
