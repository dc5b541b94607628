# Reduced polydisperse study for CI (tests/test_polydisperse_pipeline.py):
# snakemake --cores 2 polydisperse --configfile tests/config_ci.yaml tests/config_polydisperse_ci.yaml
polydisperse:
  families: [lognormal, gamma]
  polydispersity: [0.0, 0.1]
  seeds: [1, 2]
  n_particles: 64
  theory_points: 11
