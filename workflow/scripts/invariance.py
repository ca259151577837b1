"""Rule invariance: the measured invariance report of every feature group, from the rows of
the sampled objects (rule invariance_object, one job per object)."""

from _glue import run


def main(snakemake):
    import json

    from cloudsig.atomic import atomic_write_text
    from cloudsig.features.invariance import summarize

    rows = []
    for path in sorted(snakemake.input.rows):
        with open(path, encoding="utf-8") as handle:
            rows += json.load(handle)
    atomic_write_text(snakemake.output.report, summarize(rows).to_csv(index=False, float_format="%.6g"))


run(snakemake, main)  # noqa: F821
