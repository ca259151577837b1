"""Rule contact_sheet: one instance per class as a point scatter, titled by class."""

from _glue import run


def main(snakemake):
    from cloudsig.data.dataset import read_table
    from cloudsig.data.io import load_geometry
    from cloudsig.figures.contact_sheet import contact_sheet

    first_per_class = {}
    for row in read_table(snakemake.input.manifest):
        first_per_class.setdefault(row["class"], row)
    meshes = {}
    for class_name, row in sorted(first_per_class.items()):
        units = snakemake.params.units if row["source"] in ("mesh", "cloud") else "m"
        meshes[class_name] = load_geometry(row["path"], units)
    contact_sheet(meshes, snakemake.output.png, snakemake.output.pdf, seed=snakemake.params.seed)


run(snakemake, main)  # noqa: F821
