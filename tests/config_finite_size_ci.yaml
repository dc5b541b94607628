# Reduced finite-size study for CI (tests/test_finite_size_pipeline.py):
# snakemake --cores 2 finite_size --configfile tests/config_ci.yaml tests/config_finite_size_ci.yaml
finite_size:
  points:
    - {size_ratio: 1.0, x_small: 0.0}
    - {size_ratio: 0.9, x_small: 0.1}
  sizes:
    - {n_particles: 32, n_seeds: 3}
    - {n_particles: 64, n_seeds: 3}
    - {n_particles: 128, n_seeds: 2}
