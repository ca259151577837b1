"""Rule table_size_classes: Table 4.2, size-class thresholds with an example object per class."""

from _glue import run


def main(snakemake):

    from cloudsig.batches import indexed_files
    from cloudsig.catalog.figures import TABLES
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.figures.tables import size_class_table
    from cloudsig.tabular import write_table

    objects = []
    for path in indexed_files(snakemake.input.feature_batches):
        document = read_feature_document(path)
        if "features" in document:
            f = document["features"]
            objects.append({"object_id": document["object_id"], "class": document["label"],
                            "size_class": f["size_class"], "volume_cm3": float(f["bbox_volume_cm3"])})
    frame = size_class_table(objects, snakemake.params.thresholds, preferred=snakemake.params.preferred)
    out = snakemake.output
    write_table(frame, out.csv, out.md, title=TABLES["size_classes"].heading,
                note="Bounding-box volume in cm³; lower bounds inclusive (config size_classes.thresholds_cm3). "
                     "Example: a Chapter 4 example object where one falls in the class, else the object "
                     "closest to the class's geometric centre.",
                html_path=out.html)


run(snakemake, main)  # noqa: F821
