# The software every rule runs: the swarmmap package with its sensor extra. Used only with
# `--software-deployment-method conda`; by default the rules run in the project's venv
# (`make venv`). The pip path is relative to this file's copy in .snakemake/conda/ (and to
# workflow/envs/ itself), two levels below the repository root either way.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - pip
  - pip:
      - "-e ../..[sensor]"
