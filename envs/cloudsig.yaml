# Conda environment for cloudsig, pinned to the same versions as requirements.txt.
# Use with `snakemake --use-conda` or `conda env create -f envs/cloudsig.yaml`.
name: cloudsig
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - pip:
      - snakemake==9.27.1
      - snakemake-executor-plugin-slurm==2.8.0
      - snakemake-executor-plugin-slurm-jobstep==0.6.1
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
      - tqdm==4.70.1
      - jsonschema==4.26.0
      - pytest==9.2.0
      - -e ..
