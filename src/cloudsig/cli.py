"""The ``cloudsig`` command line: predict, model cards, features, plots, benchmarks, fuzzing."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cloudsig.config import packaged_defaults, read_config


def _printable(text: str) -> str:
    """``text`` with the undecodable bytes of a file name (surrogate escapes) shown as ``\\xNN``,
    so it prints on any terminal encoding instead of raising UnicodeEncodeError."""
    try:
        return text.encode("utf-8", "surrogateescape").decode("utf-8", "backslashreplace")
    except UnicodeEncodeError:
        return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _progress(total: int, enabled: bool) -> Any:
    """A progress bar on a terminal (tqdm, on stderr); None when stderr is not a terminal."""
    if not enabled or not sys.stderr.isatty():
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="file", file=sys.stderr, leave=False)


def _prediction_line(result: dict) -> str:
    ranked = ", ".join(f"{t['class']} {t['probability']:.3f}" for t in result["top"])
    return f"{result['file']}: {result['predicted']}  ({ranked})"


def _csv_rows(result: dict, top: int) -> list[str]:
    cells = [result["file"], "ok" if result["ok"] else "error", result.get("predicted", "")]
    for rank in range(top):
        entry = result["top"][rank] if result["ok"] and rank < len(result["top"]) else None
        cells += [entry["class"], f"{entry['probability']:.6f}"] if entry else ["", ""]
    cells.append(result.get("error", ""))
    return cells


def _predict(args: argparse.Namespace) -> int:
    import csv

    from cloudsig.errors import CloudsigError
    from cloudsig.recognizer.predict import expand_inputs, iter_predictions

    try:
        files = expand_inputs(args.files, recursive=args.recursive)
        results = iter_predictions(args.model, files, top=args.top, jobs=args.jobs,
                                   reject=False if args.no_reject else None, threshold=args.threshold)
        bar = _progress(len(files), not args.quiet)
        writer = csv.writer(sys.stdout, lineterminator="\n") if args.csv else None
        if writer is not None:
            writer.writerow(["file", "status", "predicted"]
                            + [f"{kind}_{rank + 1}" for rank in range(args.top) for kind in ("class", "probability")]
                            + ["error"])
        all_ok = True
        for result in results:
            all_ok &= bool(result["ok"])
            if bar is not None:
                bar.update(1)
            if writer is not None:
                writer.writerow([_printable(c) for c in _csv_rows(result, args.top)])
            elif args.json:
                print(_printable(json.dumps(result)))  # one JSON object per line, as it finishes
            elif result["ok"]:
                print(_printable(_prediction_line(result)))
            if not result["ok"]:
                print(_printable(f"error: {result['error']}"), file=sys.stderr)
            sys.stdout.flush()
        if bar is not None:
            bar.close()
    except CloudsigError as error:
        print(_printable(f"cloudsig predict: {error}"), file=sys.stderr)
        return 2
    return 0 if all_ok else 1


def _probability(text: str) -> float:
    """argparse type: a number between 0 and 1."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"must be between 0 and 1, got {value}")
    return value


def _positive(text: str) -> int:
    """argparse type: an integer of at least 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _features(args: argparse.Namespace) -> int:
    from cloudsig.errors import CloudsigError
    from cloudsig.recognizer.predict import feature_pipeline, file_features

    try:
        if args.config is not None and args.model is not None:
            raise CloudsigError("give --config or --model, not both")
        pipeline, seed = feature_pipeline(args.config, args.model, args.units)
        features = file_features(args.file, pipeline, seed)
        text = json.dumps({"file": args.file, "features": features}, indent=1)
        if args.output:
            from cloudsig.atomic import atomic_write_text

            atomic_write_text(args.output, text)
        else:
            print(text)
    except CloudsigError as error:
        print(_printable(f"cloudsig features: {error}"), file=sys.stderr)
        return 1
    return 0


def _check_determinism(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from cloudsig import determinism
    from cloudsig.errors import CloudsigError

    try:
        config = read_config(args.config)
        ids = args.objects or determinism.every_kth_object(determinism.embedded_object_ids(config), args.every)
        settings = args.settings or [s for s in determinism.SETTINGS if s != "native"]
        reports = determinism.check_determinism(config, ids, settings, jobs=args.jobs)
    except (CloudsigError, ValueError, KeyError) as error:
        print(_printable(f"cloudsig check-determinism: {error}"), file=sys.stderr)
        return 1
    print(f"{len(ids)} objects: {', '.join(ids)}")
    print(determinism.format_reports(reports))
    if args.json:
        from cloudsig.atomic import atomic_write_text

        atomic_write_text(args.json, json.dumps({"objects": ids, "reports": [asdict(r) for r in reports]}, indent=1))
    ran = [r for r in reports if r.error is None]
    return 0 if ran and all(not r.differing for r in ran) else 2


def read_feature_file(path: str) -> tuple[dict, str]:
    """The features and a title from a workflow feature JSON or ``cloudsig features`` output;
    a :class:`CloudsigError` naming the file when it is missing, not JSON or not features."""
    from cloudsig.errors import CloudsigError

    try:
        with open(path, encoding="utf-8") as handle:
            document = json.load(handle)
    except FileNotFoundError:
        raise CloudsigError(f"{path}: file not found") from None
    except OSError as error:
        raise CloudsigError(f"{path}: cannot read: {error.strerror or error}") from None
    except (ValueError, UnicodeDecodeError) as error:
        raise CloudsigError(f"{path}: not a JSON file ({error})") from None
    features = document.get("features", document) if isinstance(document, dict) else None
    if not isinstance(features, dict) or not isinstance(features.get("descriptors"), dict):
        raise CloudsigError(f"{path}: not a feature document (no 'descriptors'; make one with `cloudsig features FILE -o out.json`)")
    title = document.get("object_id") or document.get("file") or path
    return features, str(title)


def _plot(args: argparse.Namespace) -> int:
    from cloudsig.errors import CloudsigError
    from cloudsig.figures.plots import plot_distributions

    try:
        if Path(args.output).suffix.lower() not in (".png", ".pdf", ".svg"):
            raise CloudsigError(f"{args.output}: the output must end in .png, .pdf or .svg")
        features, title = read_feature_file(args.features)
        try:
            plot_distributions(features, args.output, title=title)
        except (KeyError, TypeError, ValueError) as error:
            raise CloudsigError(f"{args.features}: incomplete feature document ({type(error).__name__}: {error})") from None
    except CloudsigError as error:
        print(_printable(f"cloudsig plot-distributions: {error}"), file=sys.stderr)
        return 1
    return 0


def _info(args: argparse.Namespace) -> int:
    from cloudsig.errors import CloudsigError
    from cloudsig.recognizer.card import format_card, model_card
    from cloudsig.recognizer.persistence import read_metadata

    try:
        card = model_card(read_metadata(args.model))
    except CloudsigError as error:
        print(_printable(f"cloudsig info: {error}"), file=sys.stderr)
        return 2
    print(json.dumps(card, indent=1) if args.json else _printable(format_card(card, args.model)))
    return 0


def bench_feature_params(path: str) -> dict:
    """The feature parameters (:func:`cloudsig.features.extraction.feature_params`) of the
    configuration file at ``path`` (``cloudsig bench --config``); a :class:`CloudsigError`
    whose one-line message names the file when it is missing, unreadable or lacks a section."""
    from cloudsig.errors import CloudsigError
    from cloudsig.features.extraction import FEATURE_SECTIONS, feature_params

    config = read_config(path)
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
    from cloudsig.bench.weka import holdout_parity_report, parity_report

    folder = Path(args.matrices)
    arffs = (".train.arff", ".test.arff") if args.holdout else (".arff",)
    matrices = {v: (folder / f"{v}.parquet", *(folder / f"{v}{a}" for a in arffs)) for v in args.vectors}
    missing = [str(p) for pair in matrices.values() for p in pair if not p.is_file()]
    if missing or not Path(args.jar).is_file():
        print(f"cloudsig weka-parity: missing {', '.join(missing or [args.jar])} "
              "(run `snakemake -j2 matrices`; Weka: `apt-get install weka`)", file=sys.stderr)
        return 2
    hyperparameters = None
    if args.ensemble_size is not None:
        hyperparameters = {family: {"n_estimators": args.ensemble_size} for family in ("bagging", "boosting")}
    if args.holdout:
        report = holdout_parity_report(args.jar, matrices, args.models, args.seeds,
                                       Path(args.output or "results/reports/weka_parity_holdout"), hyperparameters)
    else:
        report = parity_report(args.jar, matrices, args.models, args.seeds, args.fold_models,
                               Path(args.output or "results/reports/weka_parity"), hyperparameters)
    print(f"weka parity -> {report}")
    return 0


def _claims_across(args: argparse.Namespace) -> int:
    from cloudsig.atomic import atomic_write_text
    from cloudsig.errors import CloudsigError
    from cloudsig.reproduction.across import across_markdown, claims_across, read_summary

    try:
        summaries = {}
        for item in args.runs:
            name, sep, path = item.partition("=")
            if not sep or not name or not path:
                raise CloudsigError(f"{item!r} is not NAME=SUMMARY.csv")
            if name in summaries:
                raise CloudsigError(f"the name {name!r} is given twice")
            summaries[name] = read_summary(path)
        table = claims_across(summaries, scope=None if args.all else "method")
    except CloudsigError as error:
        print(_printable(f"cloudsig claims-across: {error}"), file=sys.stderr)
        return 1
    text = across_markdown(table, list(summaries))
    if args.output:
        atomic_write_text(args.output, text)
        if args.csv:
            atomic_write_text(args.csv, table.to_csv(index=False))
    else:
        print(text, end="")
    return 0


EXAMPLES = """examples:
  cloudsig info results/models/fourier_polynomial.skops
  cloudsig predict results/models/fourier_polynomial.skops scans/ --recursive -j 2 --csv > predictions.csv
  cloudsig features mug.obj --units mm -o mug.json
  cloudsig features mug.obj --model results/models/fourier_polynomial.skops -o mug.json
  cloudsig plot-distributions mug.json -o mug.png
  cloudsig claims-across embedded=results/report/summary.csv modelnet10=../mn10/results/report/summary.csv
"""


def build_parser() -> argparse.ArgumentParser:
    from cloudsig import __version__

    parser = argparse.ArgumentParser(
        prog="cloudsig",
        description="Recognize objects from their 3D point clouds: predict with a saved model, show a "
                    "model's card, compute and plot one file's signature, benchmark, fuzz the readers.",
        epilog=EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"cloudsig {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("predict", help="classify mesh or cloud files with a saved model",
                       description="Classify mesh or cloud files with a saved model: one result per file, "
                                   "printed as soon as it is done, in the order given.")
    p.add_argument("model", help="a model file written by the workflow (results/models/*.skops)")
    p.add_argument("files", nargs="+", help="mesh (.off .ply .obj .stl) or cloud (.ply .pcd .xyz .npy) files, "
                                            "or folders of them")
    p.add_argument("-r", "--recursive", action="store_true", help="also take the files in sub-folders of a folder")
    p.add_argument("-j", "--jobs", type=_positive, default=1, help="worker processes (default: %(default)s)")
    p.add_argument("--top", type=_positive, default=5, help="ranked classes per file, at least 1 (default: %(default)s)")
    p.add_argument("--no-reject", action="store_true",
                   help="always answer the most probable class, never 'unknown' (a model with a calibrated threshold)")
    p.add_argument("--threshold", type=_probability, default=None, metavar="P",
                   help="answer 'unknown' below this calibrated top probability (default: the model's operating point)")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="one JSON object per file and line")
    out.add_argument("--csv", action="store_true", help="CSV with a header row, one row per file")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar on a terminal")
    p.set_defaults(func=_predict)

    p = sub.add_parser("info", help="a saved model's card: classes, features, model, accuracy, provenance")
    p.add_argument("model", help="a model file written by the workflow (results/models/*.skops)")
    p.add_argument("--json", action="store_true", help="print the card as JSON")
    p.set_defaults(func=_info)

    p = sub.add_parser("features", help="compute one file's feature document (JSON)",
                       description="Compute one file's feature document with the settings of a model "
                                   "file (--model), a configuration (--config) or, by default, the packaged "
                                   "defaults (the workflow's config.yaml defaults).")
    p.add_argument("file", help="a mesh or cloud file")
    p.add_argument("--config", default=None, help="a workflow configuration file (default: the packaged defaults)")
    p.add_argument("--model", default=None, help="take every setting from this model file instead")
    p.add_argument("--units", choices=["m", "cm", "mm"], default=None,
                   help="units of the file's coordinates (default: the settings' dataset.units)")
    p.add_argument("-o", "--output", default=None, help="write JSON here instead of stdout")
    p.set_defaults(func=_features)

    p = sub.add_parser("plot-distributions", help="the ten distributions of one object with both fits")
    p.add_argument("features", help="a results/features/*.json (or `cloudsig features` output)")
    p.add_argument("-o", "--output", required=True, help="PNG, PDF or SVG path")
    p.set_defaults(func=_plot)

    p = sub.add_parser("bench", help="benchmarks (results under results/benchmarks/)")
    p.add_argument("what", choices=["features", "all"],
                   help="features: per-object feature timings; all: also scaling and the workflow summary")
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

    p = sub.add_parser("check-determinism", help="re-compute embedded objects under other machines' kernels "
                                                 "and report every stored value that differs",
                       description="Re-compute objects of the embedded dataset (cloud and every stored feature) "
                                   "under other OpenBLAS kernels and numpy SIMD levels, each in a fresh process, "
                                   "and name the parts that differ from this machine's own setting.")
    p.add_argument("--config", default="config.yaml", help="the workflow configuration (default: %(default)s)")
    p.add_argument("--every", type=_positive, default=15, metavar="K",
                   help="every K-th object of the sorted object ids (default: %(default)s)")
    p.add_argument("--objects", nargs="+", default=None, help="these object ids instead")
    p.add_argument("--settings", nargs="+", default=None,
                   help="settings to emulate (default: all of cloudsig.determinism.SETTINGS)")
    p.add_argument("-j", "--jobs", type=_positive, default=2, help="settings computed at once (default: %(default)s)")
    p.add_argument("--json", default=None, help="also write the report here as JSON")
    p.set_defaults(func=_check_determinism)

    p = sub.add_parser("claims-across", help="the dissertation's claims side by side across datasets' runs",
                       description="Join two or more runs' reproduction summaries: for each claim about "
                                   "the method, its verdict and interval on each dataset, and whether they agree.")
    p.add_argument("runs", nargs="+", metavar="NAME=SUMMARY.csv",
                   help="a dataset's name and its run's results/report/summary.csv")
    p.add_argument("--all", action="store_true", help="also the claims about the dissertation's own objects")
    p.add_argument("-o", "--output", default=None, help="write the Markdown table here instead of stdout")
    p.add_argument("--csv", default=None, help="with --output, also write the table as CSV here")
    p.set_defaults(func=_claims_across)

    p = sub.add_parser("weka-parity", help="the models run by real Weka (3.6) beside cloudsig's, same data")
    p.add_argument("--jar", default="/usr/share/java/weka.jar", help="Weka's jar (default: Debian's, %(default)s)")
    p.add_argument("--matrices", default="results/matrices", help="folder of the matrices (default: %(default)s)")
    p.add_argument("--vectors", nargs="+", default=["fourier_polynomial", "gaussian_sinusoid_polynomial"],
                   help="feature vectors (default: %(default)s)")
    p.add_argument("--models", nargs="+", default=["tree", "forest", "bagging_tree", "boosting_tree",
                                                   "bagging_forest", "boosting_forest"],
                   help="models of both sides (default: %(default)s; the network's take Weka ~20 min a run)")
    p.add_argument("--fold-models", nargs="+", default=["tree", "forest"], help="models compared fold by fold")
    p.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3, 4, 5],
                   help="cross-validation seeds, the same on both sides (default: %(default)s)")
    p.add_argument("--holdout", action="store_true",
                   help="train on the split's train rows and test on its test rows (the <vector>.train.arff "
                        "and .test.arff of a dataset with a train/test split) instead of cross-validating")
    p.add_argument("--ensemble-size", type=_positive, default=None, metavar="N",
                   help="members of the bagging and boosting models on both sides (Weka's -I; "
                        "default: the study's 10)")
    p.add_argument("--output", default=None,
                   help="report stem (default: results/reports/weka_parity, or weka_parity_holdout with --holdout)")
    p.set_defaults(func=_weka_parity)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
