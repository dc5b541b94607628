# Reduced grid for CI: snakemake --cores 2 --configfile tests/config_ci.yaml
# (deep-merged over config.yaml; lists are replaced).
output_dir: results_ci
figures_dir: results_ci/figures
grid:
  size_ratio: [0.85, 1.0]
  x_small: [0.0, 0.1, 0.5]
  seeds: [1, 2]
simulation:
  n_particles: 256
  save_positions:
    - {size_ratio: 0.85, x_small: 0.0}
    - {size_ratio: 0.85, x_small: 0.1}
theory:
  fine_grid: {n_size_ratio: 41, n_x_small: 41}
