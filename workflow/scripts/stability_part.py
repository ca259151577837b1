"""Rule stability_part: the repeated coefficients of a few sampled objects (one row per
object and repeat), all in this one process."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.atomic import atomic_write
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.stability import repeat_features

    rows = []
    for (object_id, class_name, seed), cloud in zip(snakemake.params.objects, snakemake.input.clouds):
        points = read_ply_points(cloud)
        if len(points) == 0:  # an excluded object's empty cloud
            continue
        repeats = repeat_features(points, snakemake.params.features, seed,
                                  int(snakemake.params.stability["n_repeats"]), int(snakemake.params.seed))
        rows += [{"object_id": object_id, "class": class_name, "repeat": r, **values}
                 for r, values in enumerate(repeats)]
    with atomic_write(snakemake.output.rows, "wb") as handle:
        pd.DataFrame(rows).to_parquet(handle, index=False)


run(snakemake, main)  # noqa: F821
