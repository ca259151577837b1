"""Rule table_feature_vectors: Table 4.3, counted from the feature matrices' real columns."""

from _glue import run


def main(snakemake):
    import pyarrow as pa
    import pyarrow.parquet as pq

    from cloudsig.catalog.figures import TABLES
    from cloudsig.figures.tables import feature_vector_table
    from cloudsig.tabular import write_table

    columns, nominal = {}, {}
    for vector, path in zip(snakemake.params.vectors, snakemake.input.matrices):
        schema = pq.read_schema(path)
        fields = [f for f in schema if f.name not in ("object_id", "label", "split")]
        columns[vector] = [f.name for f in fields]
        nominal[vector] = [f.name for f in fields if not (pa.types.is_floating(f.type) or pa.types.is_integer(f.type))]
    frame = feature_vector_table(columns, nominal)
    out = snakemake.output
    write_table(frame, out.csv, out.md, title=TABLES["feature_vectors"].heading,
                note="Counted from the attribute columns of results/matrices/{vector}.parquet.", html_path=out.html)


run(snakemake, main)  # noqa: F821
