# Reduced friction study for CI (tests/test_friction_pipeline.py):
# snakemake --cores 2 friction --configfile tests/config_ci.yaml tests/config_friction_ci.yaml
friction:
  n_particles: 128
  mono_mu: [0.0, 1.0]
  mono_seeds: [1, 2]
  points:
    - {size_ratio: 1.0, x_small: 0.0}
    - {size_ratio: 0.9, x_small: 0.1}
  delta_mu: [1.0]
  delta_seeds: [1, 2]
  variants:
    half_rate: {friction_rate: 5.0e-5}
  variant_mu: [1.0]
  protocol_settings: {friction_rate: 1.0e-4}
