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
accuracy:            # snakemake --cores 2 --configfile tests/config_ci.yaml accuracy
  methods:
    - {name: extrapolate, protocol: extrapolate, knob: pressure_floor,
       levels: [1.0e-4, 1.0e-5, 1.0e-6, 5.0e-7], n_particles: [64, 128], seeds: [1, 2, 3]}
    - {name: bisect, protocol: bisect, knob: bisect_tol,
       levels: [2.0e-3, 2.0e-4], n_particles: [64], seeds: [1, 2]}
  theory_resolutions: [11, 21, 41]
