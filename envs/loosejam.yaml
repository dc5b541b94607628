# conda environment for loosejam (kept in step with pyproject.toml's dependencies and
# its 'test' extra by tests/test_environment.py). CI uses a pip virtual environment.
# Create and use: conda env create -f envs/loosejam.yaml && conda activate loosejam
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
  # test extra
  - pytest>=7.4
  - hypothesis>=6.90
  - ruff>=0.4
  - snakemake-executor-plugin-slurm>=2.8
  - pip:
      - -e ..
