"""Rule fig_distributions: the ten shape distributions of each example object with their fits
(Figures 4.8-4.58)."""

from _glue import run


def main(snakemake):

    from cloudsig.catalog.figures import example_number
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.figures.objects import plot_distribution
    from cloudsig.figures.style import plot_placeholder

    params = snakemake.params
    outputs = iter(zip(snakemake.output.png, snakemake.output.pdf))
    for example in params.examples:
        document = None
        if example["object_id"] is not None:
            document = read_feature_document(snakemake.input[f"features.{example['class']}"])
        for descriptor in params.descriptors:
            png, pdf = next(outputs)
            number = example_number("distribution", example["position"], descriptor)
            if document is None or "features" not in document:
                why = "excluded" if document is not None else "not in this dataset"
                plot_placeholder(f"{example['title']}: {why}", [png, pdf], params.style, f"Figure {number}: {descriptor}")
                continue
            plot_distribution(descriptor, document["features"]["descriptors"][descriptor], example["title"],
                              [png, pdf], params.style, number=number)


run(snakemake, main)  # noqa: F821
