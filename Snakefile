# cloudsig: reproduce the point-cloud recognition study end to end.
#   snakemake -j2                 everything (default target `all`)
#   snakemake -j2 matrices        up to the two feature matrices and the invariance report
#   snakemake -j2 learning        up to the learning summary, impact tables and saved models
#   snakemake -j2 figures         re-draw every figure and table from cached results
#   snakemake -j2 reports         the coefficient-stability report and the population x bins ablation
#   snakemake -j2 recognizer      the recognizer chosen for the data (recognizer.choice: auto)
#   snakemake --report results/report.html
from snakemake.utils import min_version

min_version("9.0")


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/dataset.smk"
include: "workflow/rules/clouds.smk"
include: "workflow/rules/features.smk"
include: "workflow/rules/matrices.smk"
include: "workflow/rules/learning.smk"
include: "workflow/rules/impact.smk"
include: "workflow/rules/recognizer.smk"
include: "workflow/rules/reports.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/hooks.smk"


rule all:
    default_target: True
    input:
        TARGETS["dataset"],
        TARGETS["features"],
        TARGETS["learning"],
        TARGETS["figures"],
        TARGETS["stability"],
        TARGETS["ablation"],
        TARGETS["recognizer"],


rule matrices:
    input:
        TARGETS["features"],


rule learning:
    input:
        TARGETS["learning"],


rule figures:
    input:
        TARGETS["figures"],


rule reports:
    input:
        TARGETS["stability"],
        TARGETS["ablation"],
