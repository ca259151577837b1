"""Rule manifest: build and validate the object table (and the embedded meshes)."""

from _glue import run


def main(snakemake):
    from pathlib import Path

    from cloudsig.data.dataset import (
        EXCLUDED_COLUMNS,
        MANIFEST_COLUMNS,
        folder_manifest,
        synthetic_manifest,
        write_table,
    )

    dataset = snakemake.params.dataset
    if dataset["kind"] == "synthetic":
        mesh_dir = Path(snakemake.output.manifest).parent / "meshes"
        rows, excluded = synthetic_manifest(dataset, snakemake.params.seed, mesh_dir), []
        missing = sorted(set(snakemake.output.meshes) - {row["path"] for row in rows})
        if missing:
            raise RuntimeError(f"generator plan differs from the workflow's: {missing[:3]}")
    else:
        rows, excluded = folder_manifest(dataset, snakemake.params.seed)
    for row in excluded:
        print(f"excluded {row['path']}: {row['reason']}")
    write_table(excluded, EXCLUDED_COLUMNS, snakemake.output.excluded)
    write_table(rows, MANIFEST_COLUMNS, snakemake.output.manifest)


run(snakemake, main)  # noqa: F821
