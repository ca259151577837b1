"""Rule cloud: sample, scan or pass through one object's point cloud (Sections 3.2-3.4)."""

from _glue import run


def main(snakemake):
    import json

    from cloudsig.clouds import make_cloud
    from cloudsig.io import write_ply_points
    from cloudsig.provenance import code_version

    row = snakemake.params.row
    points = make_cloud(row, snakemake.params.cloud, snakemake.params.units)
    provenance = {
        "stage": "cloud",
        "object_id": row["object_id"],
        "source": row["source"],
        "seed": str(row["seed"]),
        "cloud": snakemake.params.cloud,
        "units": snakemake.params.units,
        "code": code_version(),
    }
    comment = "cloudsig " + json.dumps(provenance, sort_keys=True, separators=(",", ":"), ensure_ascii=True)
    write_ply_points(snakemake.output.cloud, points, comments=[comment])


run(snakemake, main)  # noqa: F821
