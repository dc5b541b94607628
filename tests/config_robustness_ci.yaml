# Reduced robustness study for CI: snakemake robustness --cores 2
#   --configfile tests/config_ci.yaml tests/config_robustness_ci.yaml
# (into results_ci/). Tiny N and a fast strain rate: this checks the plumbing and the
# dataset's numbers, not the physics of the verdict.
robustness:
  n_particles: 64
  points:
    - {size_ratio: 1.0, x_small: 0.0}
    - {size_ratio: 0.9, x_small: 0.1}
  seeds: [1, 2]
  protocols: [extrapolate, paper_z6, paper_md_z6, paper_md_knee]
  protocol_settings:
    md_strain_rate: 1.0e-4
    md_probe_every: 4
