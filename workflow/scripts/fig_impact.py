"""Rule fig_impact: attribute subtraction and singleton training, accuracy and ROC (5.10-5.17),
with each group's 95 % interval and a star where its change against the full vector is
significant."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.catalog.figures import MODEL_LABELS, VECTOR_LABELS, describe
    from cloudsig.figures.learning import interval_note, plot_impact

    # The evaluation section made the impact runs' intervals, so it names what the bars are.
    evaluation = snakemake.config.get("evaluation", {})

    for spec, png, pdf in zip(snakemake.params.specs, snakemake.output.png, snakemake.output.pdf):
        path = next(t for t in snakemake.input.tables if t.endswith(f"{spec['vector']}/{spec['analysis']}.csv"))
        table = pd.read_csv(path)
        what = "Attribute subtraction" if spec["analysis"] == "subtraction" else "Singleton training"
        metric = "accuracy" if spec["metric"] == "accuracy" else "average ROC area"
        title = (f"Figure {spec['number']}: {what}, {metric}, {describe(VECTOR_LABELS, spec['vector'])}\n"
                 f"(best model: {describe(MODEL_LABELS, str(table['model'].iloc[0]))})")
        plot_impact(table, spec["metric"], title, [png, pdf], snakemake.params.style,
                    note=interval_note(evaluation, spec["metric"]))


run(snakemake, main)  # noqa: F821
