# Conda environment of the workflow's jobs (`snakemake --use-conda`; every rule names it).
# It carries what the jobs import, pinned to the versions of requirements.txt: the scientific
# stack, skops, pyyaml, jsonschema, tqdm, and snakemake itself (a job unpickles the `snakemake`
# object its script receives). Not here: the SLURM executor plugins, pytest and pytest-xdist,
# which only the process that runs `snakemake` or the tests needs. cloudsig is not installed into it either:
# the jobs' glue (workflow/scripts/_glue.py) imports it from this repository's src/, the code
# whose digest decided what to re-run, wherever Snakemake keeps its copy of this file.
name: cloudsig
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - snakemake==9.27.1
      - numpy==2.4.6
      - scipy==1.17.1
      - scikit-learn==1.9.1
      - pandas==3.1.2
      - matplotlib==3.11.2
      - pyarrow==26.0.1
      - open3d-cpu==0.20.0; sys_platform == "linux" and platform_machine == "x86_64"
      - open3d==0.20.0; sys_platform != "linux" or platform_machine != "x86_64"
      - skops==0.16.0
      - threadpoolctl==3.8.0
      - pyyaml==6.0.4
      - jsonschema==4.26.0
      - tqdm==4.70.1
