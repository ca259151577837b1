# The reproduction summary (every published number beside this run's value) and the
# configuration of the run, both for `snakemake --report results/report.html`.


rule reproduction_summary:
    input:
        unpack(summary_inputs),
    output:
        md=report(LAYOUT.summary("md"), caption="../report/summary.rst",
                  category="Reproduction summary", labels={"file": "summary (Markdown)"}),
        csv=LAYOUT.summary("csv"),
        html=report(LAYOUT.summary("html"), caption="../report/summary.rst",
                    category="Reproduction summary", labels={"file": "summary (HTML)"}),
    params:
        code=code_digest("reproduction"),
        synthetic=SYNTHETIC,
        verdicts=config["verdicts"],
    log:
        log_path("figures", "reproduction_summary"),
    resources:
        mem_mb=1000,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/reproduction_summary.py"


rule config_used:
    output:
        config=report(LAYOUT.config_used, caption="../report/config_used.rst",
                      category="Reproduction summary", labels={"file": "configuration used"}),
    params:
        code=code_digest("figures"),
        config=config,
    log:
        log_path("figures", "config_used"),
    resources:
        mem_mb=200,
        runtime=1,
    priority: STUDY_PRIORITY
    run:
        from cloudsig.figures.tables import write_config

        write_config(params.config, output.config)
