"""Rule invariance: the measured invariance report of every feature group."""

from _glue import run


def main(snakemake):
    from pathlib import Path

    from cloudsig.atomic import atomic_write_text
    from cloudsig.generator import object_seed
    from cloudsig.invariance import invariance_rows, summarize
    from cloudsig.io import read_ply_points

    rows = []
    for cloud in snakemake.input.clouds:
        object_id = Path(cloud).stem
        points = read_ply_points(cloud)
        for align in ("none", "pca"):
            rows += invariance_rows(
                object_id,
                points,
                snakemake.params.features,
                object_seed(snakemake.params.seed, object_id),
                snakemake.params.invariance["n_trials"],
                snakemake.params.seed,
                align,
            )
    atomic_write_text(snakemake.output.report, summarize(rows).to_csv(index=False, float_format="%.6g"))


run(snakemake, main)  # noqa: F821
