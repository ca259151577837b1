"""Rule fig_impact: attribute subtraction and singleton training, accuracy and ROC (5.10-5.17)."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.catalog.figures import MODEL_LABELS, VECTOR_LABELS, describe
    from cloudsig.figures.learning import plot_impact

    for spec, png, pdf in zip(snakemake.params.specs, snakemake.output.png, snakemake.output.pdf):
        path = next(t for t in snakemake.input.tables if t.endswith(f"{spec['vector']}/{spec['analysis']}.csv"))
        table = pd.read_csv(path)
        what = "Attribute subtraction" if spec["analysis"] == "subtraction" else "Singleton training"
        metric = "accuracy" if spec["metric"] == "accuracy" else "average ROC area"
        title = (f"Figure {spec['number']}: {what}, {metric}, {describe(VECTOR_LABELS, spec['vector'])}\n"
                 f"(best model: {describe(MODEL_LABELS, str(table['model'].iloc[0]))})")
        plot_impact(table, spec["metric"], title, [png, pdf], snakemake.params.style)


run(snakemake, main)  # noqa: F821
