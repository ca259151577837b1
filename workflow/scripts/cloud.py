"""Rule cloud (one per batch): sample, scan or pass through each object's point cloud
(Sections 3.2-3.4), all in this one process.

The validated rows come from the manifest. An object the manifest excluded, or whose cloud
turns out unusable (skip mode), gets an empty cloud whose header says why; the features stage
carries the reason on to the matrix's excluded list.
"""

from _glue import run


def main(snakemake):
    import sys

    import numpy as np

    from cloudsig.batches import progress_line, run_batch, write_batch_index
    from cloudsig.data.clouds import make_cloud
    from cloudsig.data.dataset import read_table
    from cloudsig.data.io import provenance_comment, write_ply_points
    from cloudsig.provenance import code_version

    rows = {row["object_id"]: row for row in read_table(snakemake.input.manifest)}
    excluded = {row["object_id"]: row["reason"] for row in read_table(snakemake.input.excluded)}
    outputs = dict(zip(snakemake.params.objects, snakemake.output.clouds))
    code = code_version()

    def provenance(object_id, **fields):
        return provenance_comment({"stage": "cloud", "object_id": object_id, "cloud": snakemake.params.cloud,
                                   "units": snakemake.params.units, "code": code, **fields})

    def exclude(object_id, reason):
        write_ply_points(outputs[object_id], np.empty((0, 3)), comments=[provenance(object_id, excluded=reason)])

    def compute(object_id):
        if object_id in excluded:
            exclude(object_id, excluded[object_id])
            return
        row = rows[object_id]
        points = make_cloud(row, snakemake.params.cloud, snakemake.params.units, snakemake.params.max_bytes)
        comment = provenance(object_id, source=row["source"], seed=str(row["seed"]))
        write_ply_points(outputs[object_id], points, comments=[comment])

    run_batch(snakemake.params.objects, compute, exclude, snakemake.params.on_bad_object, log=sys.stderr)
    write_batch_index(snakemake.output.index, snakemake.params.batch, outputs)
    line = progress_line(snakemake.params.progress_plan, "clouds")
    if line is not None:
        print(line, file=sys.__stderr__, flush=True)  # the terminal: the stage's progress


run(snakemake, main)  # noqa: F821
