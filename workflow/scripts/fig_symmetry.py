"""Rule fig_symmetry: the 26 directions (4.64), a symmetric (4.65) and a non-symmetric (4.66)
direction of a real cloud."""

from _glue import run


def main(snakemake):

    from cloudsig.catalog.figures import FIGURES
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.geometry import normalize
    from cloudsig.features.symmetry import symmetry_details
    from cloudsig.figures.symmetry import (
        choose_directions,
        closest_direction,
        plot_direction,
        plot_directions,
    )

    out, style = snakemake.output, snakemake.params.style
    plot_directions([out.directions_png, out.directions_pdf], style,
                    title=f"Figure {FIGURES['symmetry_directions'].number}: 13 critical directions (solid) "
                    "and their mirrors (dashed)")
    document = read_feature_document(snakemake.input.features)
    params = document["parameters"]
    norm, sym = params["normalization"], params["symmetry"]
    points = normalize(read_ply_points(snakemake.input.cloud), cube_side=float(norm["cube_side"]),
                       align=str(norm["align"]))
    details = symmetry_details(points, float(sym["sphere_fraction"]), float(sym["rotation_deg"]),
                               int(sym["n_rotations"]))
    symmetric, nonsymmetric = choose_directions(details)
    for choice, png, pdf, what, number in (
        (symmetric, out.symmetric_png, out.symmetric_pdf, "symmetric", FIGURES["symmetric_direction"].number),
        (nonsymmetric, out.nonsymmetric_png, out.nonsymmetric_pdf, "non-symmetric", FIGURES["nonsymmetric_direction"].number),
    ):
        title = f"Figure {number}: {snakemake.params.title}"
        if choice is None:  # e.g. a cloud with no symmetric direction: show the closest one
            choice = closest_direction(details, symmetric=what == "symmetric")
            title += f" (no {what} direction: the closest one)"
        plot_direction(points, details, choice[0], choice[1], title, [png, pdf], style)


run(snakemake, main)  # noqa: F821
