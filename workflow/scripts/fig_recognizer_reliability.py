"""Rule fig_recognizer_reliability: the recognizer's reliability diagram from its evidence."""

from _glue import run


def main(snakemake):
    import json
    from pathlib import Path

    from cloudsig.figures.learning import plot_reliability

    report = json.loads(Path(snakemake.input.report).read_text(encoding="utf-8"))
    plot_reliability(report["confidence"], [snakemake.output.figure], snakemake.params.style,
                     report.get("test", {}).get("confidence"))


run(snakemake, main)  # noqa: F821
