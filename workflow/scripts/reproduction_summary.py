"""Rule reproduction_summary: the dissertation's numbers beside this run's, one row per claim."""

from _glue import run


def main(snakemake):
    from cloudsig.reproduction import VerdictSettings, build_summary, run_facts, write_summary

    inputs = dict(snakemake.input.items())
    paths = {key: inputs.get(key) for key in ("manifest", "summary", "best_models", "invariance")}
    paths["vectors"], paths["examples"] = {}, {}
    for key, value in inputs.items():
        if key.startswith("example."):
            paths["examples"][key.split(".", 1)[1]] = value
        elif "." in key:
            vector, what = key.split(".", 1)
            paths["vectors"].setdefault(vector, {})[what] = value
    frame = build_summary(paths, settings=VerdictSettings.from_mapping(snakemake.params.verdicts),
                          stand_in=snakemake.params.synthetic)
    out = snakemake.output
    write_summary(frame, out.md, out.csv, out.html, synthetic=snakemake.params.synthetic, facts=run_facts(paths))


run(snakemake, main)  # noqa: F821
