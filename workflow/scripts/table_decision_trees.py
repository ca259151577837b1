"""Rule table_decision_trees: Table 5.1, the decision tree's specifications on both vectors, with
the accuracy's standard error and the fold trees' spread where the runs hold them."""

from _glue import run


def main(snakemake):
    import json
    from pathlib import Path

    from cloudsig.catalog.figures import TABLES
    from cloudsig.figures.tables import decision_tree_note, decision_tree_table
    from cloudsig.tabular import write_table

    runs = {v: json.loads(Path(p).read_text(encoding="utf-8"))
            for v, p in zip(snakemake.params.vectors, snakemake.input.runs)}
    frame = decision_tree_table(runs)
    out = snakemake.output
    write_table(frame, out.csv, out.md, title=TABLES["decision_trees"].heading,
                note=decision_tree_note(runs), html_path=out.html)


run(snakemake, main)  # noqa: F821
