"""Rule fig_dataset: Figures 3.1-3.3 (instances per class, per size class, per symmetry degree)."""

from _glue import run


def main(snakemake):

    from cloudsig.batches import indexed_files
    from cloudsig.catalog.figures import FIGURES
    from cloudsig.data.dataset import read_table
    from cloudsig.data.generator import CLASS_COUNTS
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.figures.dataset import (
        plot_class_counts,
        plot_size_classes,
        plot_symmetry_histogram,
    )

    rows = read_table(snakemake.input.manifest)
    counts = {}
    for row in rows:
        counts[row["class"]] = counts.get(row["class"], 0) + 1
    order = [c for c in CLASS_COUNTS if c in counts] if snakemake.params.synthetic else []
    order += sorted(c for c in counts if c not in set(order))
    style = snakemake.params.style
    out = snakemake.output
    plot_class_counts({c: counts[c] for c in order}, [out.class_png, out.class_pdf], style,
                      number=FIGURES["instances_per_class"].number)
    sizes, symmetry = [], []
    for path in indexed_files(snakemake.input.feature_batches):
        document = read_feature_document(path)
        if "features" in document:
            sizes.append(document["features"]["size_class"])
            symmetry.append(document["features"]["symmetry"])
    plot_size_classes(sizes, [out.size_png, out.size_pdf], snakemake.params.thresholds, style,
                      number=FIGURES["instances_per_size_class"].number)
    plot_symmetry_histogram(symmetry, [out.symmetry_png, out.symmetry_pdf], style,
                            number=FIGURES["instances_per_symmetry"].number)


run(snakemake, main)  # noqa: F821
