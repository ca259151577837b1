"""Rule stability: the coefficient-stability report (per attribute, per descriptor and fit
family, and a Markdown table; its figure is rule fig_stability)."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.atomic import atomic_write, atomic_write_text
    from cloudsig.features.stability import group_summary, stability_markdown, stability_table

    rows = pd.concat([pd.read_parquet(path) for path in snakemake.input.parts], ignore_index=True)
    table = stability_table(rows)
    groups = group_summary(table)
    for frame, path in ((table, snakemake.output.attributes), (groups, snakemake.output.groups)):
        with atomic_write(path, "w") as handle:
            frame.to_csv(handle, index=False, float_format="%.6g")
    atomic_write_text(snakemake.output.table, stability_markdown(table, groups, rows, snakemake.params.stability))


run(snakemake, main)  # noqa: F821
