"""Rule fig_poly: each example's normalized cloud with its fitted Poly(5,5) surface (4.59-4.63)."""

from _glue import run


def main(snakemake):

    from cloudsig.catalog.figures import example_number
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.geometry import normalize
    from cloudsig.figures.objects import plot_poly_surface
    from cloudsig.figures.style import plot_placeholder

    style = snakemake.params.style
    for example, png, pdf in zip(snakemake.params.examples, snakemake.output.png, snakemake.output.pdf):
        number = example_number("poly", example["position"])
        document = None
        if example["object_id"] is not None:
            document = read_feature_document(snakemake.input[f"features.{example['class']}"])
        if document is None or "features" not in document:
            why = "excluded" if document is not None else "not in this dataset"
            plot_placeholder(f"{example['title']}: {why}", [png, pdf], style, f"Figure {number}")
            continue
        norm = document["parameters"]["normalization"]  # the normalization the surface was fitted on
        points = normalize(read_ply_points(snakemake.input[f"cloud.{example['class']}"]),
                           cube_side=float(norm["cube_side"]), align=str(norm["align"]))
        poly = document["features"]["poly_surface"]
        plot_poly_surface(points, poly["coefficients"], poly.get("r2"), example["title"], [png, pdf], style,
                          number=number)


run(snakemake, main)  # noqa: F821
