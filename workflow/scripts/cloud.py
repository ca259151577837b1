"""Rule cloud: sample, scan or pass through one object's point cloud (Sections 3.2-3.4)."""

from _glue import run


def main(snakemake):
    from cloudsig.clouds import make_cloud
    from cloudsig.io import write_ply_points

    points = make_cloud(snakemake.params.row, snakemake.params.cloud, snakemake.params.units)
    write_ply_points(snakemake.output.cloud, points)


run(snakemake, main)  # noqa: F821
