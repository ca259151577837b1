"""Rule ablation: the population x bins settings gathered into one table (CSV and Markdown;
its figure is rule fig_ablation), each setting tested against the dissertation's on the same
folds and the one-standard-error rule's recommendation marked."""

from _glue import run


def main(snakemake):
    import json

    import pandas as pd

    from cloudsig.atomic import atomic_write, atomic_write_text
    from cloudsig.learning.analyses.ablation import ablation_markdown, compare_settings, reference_setting

    records, run_settings = [], set()
    for path in snakemake.input.populations:
        with open(path, encoding="utf-8") as handle:
            result = json.load(handle)
        for entry in result["settings"]:
            setting = {key: entry[key] for key in ("setting", "sampling_rate", "bins", "feature_seconds_per_object",
                                                   "features_reused")}
            setting.update(population_wall_seconds=result["wall_seconds"], load_average=result["load_average"])
            records += [{**setting, **row} for row in entry["rows"]]
        run_settings.add(result.get("run_setting"))
    frame = pd.DataFrame.from_records(records).sort_values(["vector", "sampling_rate", "bins"], kind="stable")
    run_setting = run_settings.pop() if len(run_settings) == 1 else None
    compared = compare_settings(frame, reference_setting(frame["setting"], run_setting))
    table = compared.assign(fold_accuracies=[json.dumps(f) for f in compared["fold_accuracies"]])
    with atomic_write(snakemake.output.csv, "w") as handle:
        table.to_csv(handle, index=False, float_format="%.6g")
    atomic_write_text(snakemake.output.md, ablation_markdown(compared))


run(snakemake, main)  # noqa: F821
