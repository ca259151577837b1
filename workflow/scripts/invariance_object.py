"""Rule invariance_object: the invariance rows of one sampled object (both alignments).

The reference features of the configured alignment are the object's own feature document."""

from _glue import run


def main(snakemake):
    import json

    from cloudsig.atomic import atomic_write_text
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.invariance import invariance_rows

    document = read_feature_document(snakemake.input.features)
    params = snakemake.params.features
    points = read_ply_points(snakemake.input.cloud)
    rows = []
    for align in ("none", "pca"):
        reference = document["features"] if align == params["normalization"]["align"] else None
        rows += invariance_rows(
            snakemake.wildcards.object,
            points,
            params,
            int(snakemake.params.object_seed),
            snakemake.params.invariance["n_trials"],
            snakemake.params.seed,
            align,
            reference_features=reference,
        )
    atomic_write_text(snakemake.output.rows, json.dumps(rows))


run(snakemake, main)  # noqa: F821
