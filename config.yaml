# loosejam workflow configuration. Every key is described, with its allowed range and
# default, in src/loosejam/schemas/config.schema.yaml; unknown keys are errors.
# All quantities are dimensionless (lengths in units of the large diameter d_l).
# Write floats in exponent form with a dot (1.0e-5): YAML reads 1e-5 as a string.

output_dir: results   # every generated file goes below this folder

grid:
  size_ratio: [0.75, 0.80, 0.85, 0.90, 0.95, 1.0]      # R_r = d_s / d_l, in (0, 1]
  x_small: [0.0, 0.02, 0.05, 0.10, 0.15, 0.20, 0.30, 0.50, 0.70, 1.0]  # X_s, in [0, 1]
  seeds: [1, 2, 3, 4, 5]

simulation:
  n_particles: 5000      # N spheres per packing
  law: hertz             # hertz (the paper's) or harmonic
  protocol: extrapolate  # extrapolate (default), bisect (O'Hern), paper_z6, paper_md_z6, paper_md_knee
  # Protocol knobs (quench_phi, pressure_floor, force_tol, FIRE, ...): each one's
  # default, range and meaning are in src/loosejam/schemas/config.schema.yaml under
  # simulation.protocol_settings; set here only those you change, e.g.
  #   protocol_settings: {pressure_floor: 1.0e-6}
  protocol_settings: {}
  save_positions:        # packings whose positions Figure 2 needs (R_r = 0.85)
    - {size_ratio: 0.85, x_small: 0.0}
    - {size_ratio: 0.85, x_small: 0.02}
    - {size_ratio: 0.85, x_small: 0.05}
    - {size_ratio: 0.85, x_small: 0.10}
    - {size_ratio: 0.85, x_small: 0.20}

theory:
  phi_cp: 0.74          # Z = 12 at phi_CP fixes g0 (pi/sqrt(18) = 0.7404805 is an option)
  z_target: 6.0         # phi_RCP solves Z(phi) = z_target
  rules_phi_mono: 0.64  # phi_J1 of the Santos et al. (2014) rule
  closures:             # label -> closure; Figure 1 uses 'original' and 'fitted'
    original: {kind: bmcsl_modified, n_l: 1.0, n_s: 1.0}
    fitted: {kind: bmcsl_modified, n_l: 0.40, n_s: 0.85}   # Figure 1 caption's assignment
    bmcsl: {kind: bmcsl}
    percus_yevick: {kind: percus_yevick}
  fine_grid:
    n_size_ratio: 201
    n_x_small: 201
    size_ratio_min: 0.5
    x_small_min: 1.0e-4

polydisperse:            # snakemake --cores 2 polydisperse (not in all; protocol from simulation)
  families: [lognormal, gamma]                      # lognormal, gamma, uniform, powerlaw
  polydispersity: [0.0, 0.05, 0.1, 0.15, 0.2, 0.3]  # delta = s.d./mean; 0 = mono, shared
  seeds: [1, 2, 3, 4]
  n_particles: 5000
  placement: quantile    # sizes at the (i + 1/2)/N quantiles (or random, from the seed)
  closures: [bmcsl, percus_yevick]                  # theory curves (any number of species)
  theory_points: 61      # fine delta grid of the theory curves

robustness:            # snakemake --cores 2 robustness (not in all): Delta under each protocol
  n_particles: 5000
  points:              # the mono reference first
    - {size_ratio: 1.0, x_small: 0.0}
    - {size_ratio: 0.9, x_small: 0.1}
    - {size_ratio: 0.95, x_small: 0.02}
    - {size_ratio: 0.85, x_small: 0.05}
  seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  protocols: [extrapolate, paper_z6, paper_md_z6, paper_md_knee]
  protocol_settings:    # the damped compression at the slowest rate measured (docs/jamming.md)
    md_strain_rate: 1.0e-6

finite_size:           # snakemake --cores 2 finite_size (not in all): phi_J from N = 500 to 50000
  points:              # the mono reference first; O'Hern's 50:50 mixture d_s/d_l = 1/1.4 last
    - {size_ratio: 1.0, x_small: 0.0}
    - {size_ratio: 0.9, x_small: 0.1}
    - {size_ratio: 0.7142857142857143, x_small: 0.5}
  sizes:               # N and its seeds 1..n_seeds (N = 5000 packings are shared with robustness)
    - {n_particles: 500, n_seeds: 10}
    - {n_particles: 1000, n_seeds: 10}
    - {n_particles: 2000, n_seeds: 10}
    - {n_particles: 5000, n_seeds: 10}
    - {n_particles: 10000, n_seeds: 6}
    - {n_particles: 20000, n_seeds: 6}
    - {n_particles: 50000, n_seeds: 4}

friction:              # snakemake --cores 2 friction (not in all): phi_J(mu) and Delta of frictional spheres
  n_particles: 5000
  mono_mu: [0.0, 0.001, 0.01, 0.1, 0.2, 0.5, 1.0, 10.0]   # Silbert (2010), Table I
  mono_seeds: [1, 2, 3, 4, 5]
  points:              # the mono reference first
    - {size_ratio: 1.0, x_small: 0.0}
    - {size_ratio: 0.9, x_small: 0.1}
    - {size_ratio: 0.95, x_small: 0.02}
  delta_mu: [0.1, 1.0]
  delta_seeds: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  variants:            # the protocol's own parameters, on mono at variant_mu (docs/jamming.md)
    half_rate: {friction_rate: 5.0e-6}
    double_damping: {friction_gamma: 0.4}
  variant_mu: [0.1, 1.0]
  protocol_settings: {}
