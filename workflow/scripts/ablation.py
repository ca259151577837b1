"""Rule ablation: the population x bins settings gathered into one table (CSV and Markdown;
its figure is rule fig_ablation)."""

from _glue import run


def main(snakemake):
    import json

    import pandas as pd

    from cloudsig.atomic import atomic_write, atomic_write_text
    from cloudsig.learning.ablation import ablation_markdown

    records = []
    for path in snakemake.input.settings:
        with open(path, encoding="utf-8") as handle:
            result = json.load(handle)
        setting = {key: result[key] for key in ("setting", "sampling_rate", "bins", "feature_seconds_per_object",
                                                "wall_seconds", "load_average")}
        records += [{**setting, **row} for row in result["rows"]]
    frame = pd.DataFrame.from_records(records).sort_values(["vector", "sampling_rate", "bins"], kind="stable")
    with atomic_write(snakemake.output.csv, "w") as handle:
        frame.to_csv(handle, index=False, float_format="%.6g")
    atomic_write_text(snakemake.output.md, ablation_markdown(frame))


run(snakemake, main)  # noqa: F821
