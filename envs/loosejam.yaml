# conda environment for loosejam, for users who work with conda. CI and the README's
# commands use a pip virtual environment from requirements.lock instead.
#
# Create and use it from the repository root:
#   conda env create -f envs/loosejam.yaml && conda activate loosejam
# conda installs the packages below from conda-forge/bioconda (pyproject.toml's ranges;
# tests/test_environment.py keeps the list in step with pyproject.toml), then runs pip
# with the requirements below. conda resolves the pip section's paths relative to this
# file (envs/), hence '..': pip installs the exact pins of requirements.lock over the
# conda packages and then loosejam itself, editable, from the repository root.
#
# The Snakefile's rules declare no `conda:` environment: Snakemake would copy this file
# under .snakemake/conda/, where '..' no longer points at the repository (and naming the
# environment instead makes Snakemake run `conda env export` after every job, which fails
# where conda is absent). Activate this environment and run snakemake in it.
name: loosejam
channels:
  - conda-forge
  - bioconda
dependencies:
  - python>=3.11
  - pip
  - snakemake>=8.0
  - numpy>=1.26
  - scipy>=1.15
  - numba>=0.59
  - xarray>=2024.1
  - netCDF4>=1.6
  - matplotlib>=3.8
  - pandas>=2.1
  - pyyaml>=6.0
  - jsonschema>=4.17
  - pygments>=2.15
  # slurm extra
  - snakemake-executor-plugin-slurm>=2.8
  # test extra
  - pytest>=7.4
  - hypothesis>=6.90
  - ruff>=0.4
  - compliance-checker>=5.1
  - packaging>=23.0
  - pytest-xdist>=3.5
  - pip:
      - -r ../requirements.lock
      - -e ..
