"""Rule stacking_base_layer: the stacking base layer of one vector, shared by its stacking runs."""

from _glue import run


def main(snakemake):
    from cloudsig.learning.study import write_base_layers
    from cloudsig.provenance import code_version

    write_base_layers(
        matrix_path=snakemake.input.matrix,
        hyperparameters=snakemake.params.hyperparameters,
        evaluation=snakemake.params.evaluation,
        seed=snakemake.params.seed,
        threads=snakemake.threads,
        layers_path=snakemake.output.layers,
        provenance={
            "stage": "stacking_base_layer",
            "vector": snakemake.wildcards.vector,
            "code": code_version(),
            "seed": snakemake.params.seed,
            "evaluation": dict(snakemake.params.evaluation),
        },
    )


run(snakemake, main)  # noqa: F821
