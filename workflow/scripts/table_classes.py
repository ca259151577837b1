"""Rule table_classes: Table 3.1, the object classes and their number of instances."""

from _glue import run


def main(snakemake):
    from cloudsig.catalog.figures import TABLES
    from cloudsig.data.dataset import read_table
    from cloudsig.data.generator import CLASS_COUNTS
    from cloudsig.figures.tables import class_table
    from cloudsig.tabular import write_table

    classes = [row["class"] for row in read_table(snakemake.input.manifest)]
    frame = class_table(classes, order=list(CLASS_COUNTS) if snakemake.params.synthetic else None)
    out = snakemake.output
    write_table(frame, out.csv, out.md, title=TABLES["classes"].heading,
                note=f"{int(frame['instances'].sum())} objects in {len(frame)} classes (from results/dataset/manifest.tsv).",
                html_path=out.html)


run(snakemake, main)  # noqa: F821
