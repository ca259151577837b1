"""Rule fig_confusion: the confusion matrix of each vector's best model (beyond the dissertation)."""

from _glue import run


def main(snakemake):
    import json
    from pathlib import Path

    from cloudsig.catalog.figures import (
        CONFUSION_NUMBER,
        MODEL_LABELS,
        VECTOR_LABELS,
        class_order,
        describe,
    )
    from cloudsig.figures.learning import plot_confusion

    best = json.loads(Path(snakemake.input.best).read_text(encoding="utf-8"))["best"]
    for vector, png, pdf in zip(snakemake.params.vectors, snakemake.output.png, snakemake.output.pdf):
        model = best[vector]["model"]
        path = next(r for r in snakemake.input.runs if r.endswith(f"runs/{vector}/{model}.json"))
        metrics = json.loads(Path(path).read_text(encoding="utf-8"))
        cm = metrics["confusion_matrix"]
        order = class_order(cm["labels"], synthetic=snakemake.params.synthetic)
        title = f"Figure {CONFUSION_NUMBER}: confusion matrix, {describe(MODEL_LABELS, model)} on {describe(VECTOR_LABELS, vector)}"
        plot_confusion(cm["labels"], cm["matrix"], order, title, [png, pdf], snakemake.params.style,
                       synthetic=snakemake.params.synthetic)


run(snakemake, main)  # noqa: F821
