"""Rule fig_views: 3-D scatter and XY, XZ, YZ views with the bounding box (Figures 4.2-4.6)."""

from _glue import run


def main(snakemake):
    from cloudsig.catalog.figures import example_number
    from cloudsig.data.io import read_ply_points
    from cloudsig.figures.objects import plot_views
    from cloudsig.figures.style import plot_placeholder

    style = snakemake.params.style
    for example, png, pdf in zip(snakemake.params.examples, snakemake.output.png, snakemake.output.pdf):
        title = f"Figure {example_number('views', example['position'])}: {example['title']}"
        if example["object_id"] is None:
            plot_placeholder(f"no object of class '{example['class']}' in this dataset", [png, pdf], style, title)
            continue
        plot_views(read_ply_points(snakemake.input[f"cloud.{example['class']}"]), title, [png, pdf], style)


run(snakemake, main)  # noqa: F821
