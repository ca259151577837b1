"""Rule matrix: one feature vector's matrix (Table 4.3) as Parquet and ARFF."""

from _glue import run


def main(snakemake):
    import json

    from cloudsig.batches import indexed_files
    from cloudsig.data.dataset import write_table
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.matrices import build_matrix, write_arff, write_parquet, write_split_arffs
    from cloudsig.provenance import code_version

    documents, excluded = [], []
    for path in indexed_files(snakemake.input.feature_batches):
        document = read_feature_document(path)
        if "excluded" in document:
            excluded.append((document["object_id"], document["excluded"]))
        else:
            documents.append(document)
    vector = snakemake.wildcards.vector
    frame, failed = build_matrix(documents, vector, snakemake.params.on_bad_object)
    excluded += failed
    provenance = {
        "stage": "matrix",
        "vector": vector,
        "code": code_version(),
        "seed": snakemake.params.seed,
        "parameters": snakemake.params.features,
    }
    write_parquet(frame, snakemake.output.parquet, provenance)
    comment = json.dumps(provenance, sort_keys=True)
    write_arff(frame, snakemake.output.arff, relation=vector, comment=comment)
    if "train_arff" in snakemake.output.keys():
        write_split_arffs(frame, snakemake.output.train_arff, snakemake.output.test_arff, vector, comment)
    write_table(
        [{"object_id": o, "reason": r} for o, r in excluded], ("object_id", "reason"), snakemake.output.excluded
    )


run(snakemake, main)  # noqa: F821
