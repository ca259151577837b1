"""Rule table_bounding_boxes: Table 4.1, the bounding boxes (mm) of the example objects."""

from _glue import run


def main(snakemake):

    from cloudsig.catalog.figures import TABLES
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.figures.tables import bounding_box_table
    from cloudsig.tabular import write_table

    examples = []
    for example in snakemake.params.examples:
        if example["object_id"] is None:
            continue
        document = read_feature_document(snakemake.input[f"features.{example['class']}"])
        if "features" in document:
            examples.append({**example, "features": document["features"]})
    frame = bounding_box_table(examples)
    out = snakemake.output
    write_table(frame, out.csv, out.md, title=TABLES["bounding_boxes"].heading,
                note="Length, width and height are the cloud's extents along x, y and z (4.3.2), in mm.",
                html_path=out.html)


run(snakemake, main)  # noqa: F821
