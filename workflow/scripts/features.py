"""Rule features: one object's per-object feature JSON (Chapter 4), descriptors cached."""

from _glue import run


def main(snakemake):
    import json

    from cloudsig.atomic import atomic_write_text
    from cloudsig.errors import BadInputError
    from cloudsig.features import extract_features
    from cloudsig.io import read_ply_points
    from cloudsig.provenance import code_version

    row = snakemake.params.row
    document = {
        "object_id": row["object_id"],
        "label": row["class"],
        "split": row["split"],
        "source": row["source"],
        "parameters": snakemake.params.features,
        "code": code_version(),
    }
    points = read_ply_points(snakemake.input.cloud)
    try:
        document["features"] = extract_features(
            points,
            snakemake.params.features,
            int(row["seed"]),
            cache_dir=snakemake.params.cache_dir,
            source=f"{row['object_id']} ({snakemake.input.cloud})",
        )
    except BadInputError as error:
        if snakemake.params.on_bad_object == "fail":
            raise
        document["excluded"] = error.reason
    atomic_write_text(snakemake.output.features, json.dumps(document, indent=1))


run(snakemake, main)  # noqa: F821
