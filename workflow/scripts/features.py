"""Rule features (one per batch): each object's feature JSON (Chapter 4), all in this one
process, descriptors cached."""

from _glue import run


def main(snakemake):
    import json
    import sys

    from cloudsig.atomic import atomic_write_text
    from cloudsig.batches import progress_line, run_batch, write_batch_index
    from cloudsig.data.io import read_ply_points, read_ply_provenance
    from cloudsig.features.extraction import extract_features
    from cloudsig.provenance import code_version

    rows = {row["object_id"]: row for row in snakemake.params.rows}
    with open(snakemake.input.clouds, encoding="utf-8") as handle:
        clouds = json.load(handle)["objects"]
    outputs = dict(zip(snakemake.params.objects, snakemake.output.features))
    code = code_version()

    def document(object_id, provenance):
        row = rows[object_id]
        return {"object_id": object_id, "label": row["class"], "split": row["split"],
                "source": provenance.get("source", ""), "parameters": snakemake.params.features, "code": code}

    def write(object_id, doc):
        atomic_write_text(outputs[object_id], json.dumps(doc, indent=1))

    def exclude(object_id, reason):
        write(object_id, {**document(object_id, read_ply_provenance(clouds[object_id])), "excluded": reason})

    def compute(object_id):
        provenance = read_ply_provenance(clouds[object_id])
        if "excluded" in provenance:
            exclude(object_id, provenance["excluded"])
            return
        doc = document(object_id, provenance)
        points = read_ply_points(clouds[object_id])
        doc["features"] = extract_features(
            points,
            snakemake.params.features,
            int(rows[object_id]["seed"]),
            cache_dir=f"{snakemake.params.cache_root}/{object_id}",
            source=f"{object_id} ({clouds[object_id]})",
        )
        write(object_id, doc)

    run_batch(snakemake.params.objects, compute, exclude, snakemake.params.on_bad_object, log=sys.stderr)
    write_batch_index(snakemake.output.index, snakemake.params.batch, outputs)
    line = progress_line(snakemake.params.progress_plan, "features")
    if line is not None:
        print(line, file=sys.__stderr__, flush=True)  # the terminal: the stage's progress


run(snakemake, main)  # noqa: F821
