"""Rule fig_models: accuracy and weighted ROC area of the models on both vectors (5.1-5.9), each
bar with its 95 % interval where the summary has one."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.figures.learning import interval_note, plot_model_bars

    summary = pd.read_csv(snakemake.input.summary)
    # The evaluation section made the summary's intervals (it is upstream of the summary), so it
    # names what the error bars are.
    evaluation = snakemake.config.get("evaluation", {})
    for spec, png, pdf in zip(snakemake.params.specs, snakemake.output.png, snakemake.output.pdf):
        plot_model_bars(summary, spec["models"], spec["metric"], f"Figure {spec['number']}: {spec['title']}",
                        [png, pdf], snakemake.params.style, vectors=snakemake.params.vectors,
                        note=interval_note(evaluation, spec["metric"]))


run(snakemake, main)  # noqa: F821
