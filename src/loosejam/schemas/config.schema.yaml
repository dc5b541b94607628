$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the loosejam workflow (config.yaml). Every key has a description
  and a default; unknown keys are errors (a typo must not be silently ignored).
  All quantities are dimensionless (lengths in units of the large diameter d_l).
type: object
additionalProperties: false
default: {}
properties:
  output_dir:
    description: >
      Folder of every generated file (datasets, packings, logs, benchmarks), relative
      to the workflow; the CI config uses its own so a reduced run never mixes with
      the reproduction.
    type: string
    minLength: 1
    default: results
  figures_dir:
    description: >
      Folder of the rendered figures (fig1a, fig1b, fig2 as .pdf and .png) and the
      valley verdict table valley.csv, relative to the workflow; the committed
      figures live in 'figures', the CI config writes its own so that a reduced run
      never overwrites them.
    type: string
    minLength: 1
    default: figures
  grid:
    description: The (R_r, X_s) grid shared by the simulations and the theory.
    type: object
    additionalProperties: false
    default: {}
    properties:
      size_ratio:
        description: Size ratios R_r = d_s/d_l, each in (0, 1].
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 1}
        default: [0.75, 0.80, 0.85, 0.90, 0.95, 1.0]
      x_small:
        description: Mole fractions X_s of the small spheres, each in [0, 1].
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 1}
        default: [0.0, 0.02, 0.05, 0.10, 0.15, 0.20, 0.30, 0.50, 0.70, 1.0]
      seeds:
        description: >
          Random seeds of the initial configurations (one packing per seed), integers
          0 <= seed <= 2147483647 (2^31 - 1: a packing file stores the seed as a
          32-bit integer, CF-1.8 has no 64-bit integers).
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0, maximum: 2147483647}
        default: [1, 2, 3, 4, 5]
  simulation:
    description: >
      DEM jamming of every grid point and seed (loosejam.jamming). The protocol knobs
      under 'protocol_settings' fill each protocol's settings record (loosejam.jamming.protocols).
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_particles:
        description: Number of spheres N per packing (>= 2).
        type: integer
        minimum: 2
        default: 5000
      law:
        description: Contact law (hertz is the paper's; harmonic is the cheap variant).
        type: string
        enum: [hertz, harmonic]
        default: hertz
      protocol:
        description: extrapolate (default), bisect (O'Hern reference), paper_z6 (the paper's Z = 6 rule, minimised), paper_md_z6 or paper_md_knee (the paper's rule as a damped compression), friction (frictional spheres, friction_mu).
        type: string
        enum: [extrapolate, bisect, paper_z6, paper_md_z6, paper_md_knee, friction]
        default: extrapolate
      protocol_settings:
        description: >
          Precision and preparation knobs of the protocols. This block is the one
          definition of every knob of the protocols' settings records
          (loosejam.jamming.protocols; each holds the knobs its protocol reads): its
          type, range and default (the records read their defaults from here; a test
          keeps the two field by field in step).
        type: object
        additionalProperties: false
        default: {}
        properties:
          phi_start: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.55,
                      description: Packing fraction of the random start (all protocols)}
          force_tol: {type: number, exclusiveMinimum: 0, default: 1.0e-7,
                      description: FIRE stops at max force < force_tol x mean contact force}
          energy_tol: {type: number, minimum: 0, default: 1.0e-16,
                       description: "Energy per particle (eps) below which a state is unjammed"}
          max_steps: {type: integer, minimum: 1, default: 100000,
                      description: FIRE iterations allowed per minimisation}
          rungs: {type: boolean, default: true,
                  description: "extrapolate: aim at fixed pressure rungs ending on the floor (cost lever, docs/jamming.md)"}
          coarse_steps_per_decade: {type: number, minimum: 0, default: 1.0,
                                    description: "extrapolate: rungs per decade above the fit window (0: steps_per_decade)"}
          quench_force_tol: {type: number, minimum: 0, default: 1.0e-3,
                             description: "extrapolate/quench: force_tol of the quench (0: force_tol)"}
          carry_force_tol: {type: number, minimum: 0, default: 1.0e-3,
                            description: "extrapolate: force_tol of the decompression steps above the fine rungs (0: force_tol)"}
          window_force_tol: {type: number, minimum: 0, default: 1.0e-4,
                             description: "extrapolate: force_tol of the steps onto the fine rungs, the fitted points (0: force_tol)"}
          lbfgs_handoff_tol: {type: number, minimum: 0, default: 1.0e-2,
                              description: "extrapolate: a decompression step below this tolerance runs FIRE to it, then L-BFGS (0: FIRE only)"}
          quench_dt_start: {type: number, minimum: 0, default: 0.0,
                            description: "extrapolate/quench: FIRE dt_start of the quench (0: 0.02)"}
          max_force_evaluations: {type: integer, minimum: 1, default: 20000000,
                                  description: Budget per packing; past it status is not converged}
          skin: {type: number, exclusiveMinimum: 0, default: 0.3,
                 description: "Verlet-list skin (d_l): pairs closer than sigma_ij + skin are listed"}
          dphi_start: {type: number, exclusiveMinimum: 0, default: 2.0e-3,
                       description: "bisect/compress: first compression step in phi"}
          bisect_tol: {type: number, exclusiveMinimum: 0, default: 2.0e-5,
                       description: "bisect: stop when the bracket is narrower than this"}
          preparation: {type: string, enum: [quench, compress], default: quench,
                        description: "extrapolate: quench to quench_phi, or compress to first jam"}
          quench_phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.68,
                       description: "extrapolate/quench: packing fraction quenched to (>= phi_start)"}
          pressure_floor: {type: number, exclusiveMinimum: 0, default: 5.0e-7,
                           description: "extrapolate: lowest pressure of the decompression (Hertz units, eps d_l^-3)"}
          steps_per_decade: {type: integer, minimum: 1, default: 3,
                             description: "extrapolate: decompression steps per pressure decade"}
          fit_decades: {type: number, exclusiveMinimum: 0, default: 1.0,
                        description: "extrapolate: decades of pressure above the floor fitted"}
          max_dphi: {type: number, exclusiveMinimum: 0, default: 0.01,
                     description: "extrapolate: largest decompression step in phi"}
          strain_step: {type: number, exclusiveMinimum: 0, default: 2.0e-4,
                        description: "paper_z6: relative compression of L_z per step once jammed"}
          paper_z_target:
            type: number
            exclusiveMinimum: 0
            default: 6.0
            description: >
              paper_z6, paper_md_z6: contact number over all particles (rattlers included) at
              which the paper's uniaxial rule stops (not theory.z_target, the theory's RCP condition)
          paper_z6_count: {type: string, enum: [any, above_h_min], default: any,
                           description: "paper_z6: contacts are pairs with any overlap, or with
                             h above the overlap one pair holding energy_tol leaves"}
          md_strain_rate: {type: number, exclusiveMinimum: 0, default: 1.0e-5,
                           description: "paper_md_*: strain rate of L_z (1/t0)"}
          md_dt: {type: number, exclusiveMinimum: 0, default: 0.2,
                  description: "paper_md_*: velocity-Verlet time step (t0)"}
          md_gamma: {type: number, minimum: 0, default: 0.5,
                     description: "paper_md_*: viscous damping coefficient (m/t0)"}
          md_chunk_strain: {type: number, exclusiveMinimum: 0, default: 1.0e-4,
                            description: "paper_md_*: largest affine strain of one box update"}
          md_sample_dphi: {type: number, exclusiveMinimum: 0, default: 2.5e-4,
                           description: "paper_md_*: spacing in phi of the Z samples"}
          md_probe_z: {type: number, exclusiveMinimum: 0, default: 5.0,
                       description: "paper_md_*: naive Z from which relaxed probes start"}
          md_probe_every: {type: integer, minimum: 1, default: 8,
                           description: "paper_md_*: samples between probes below jamming"}
          md_relax_force_tol: {type: number, exclusiveMinimum: 0, default: 1.0e-3,
                               description: "paper_md_*: a probe is balanced at max force <
                                 this x mean contact force"}
          md_relax_max_steps: {type: integer, minimum: 1, default: 80000,
                               description: "paper_md_*: FIRE iterations allowed per probe"}
          md_h_min: {type: number, exclusiveMinimum: 0, default: 1.0e-5,
                     description: "paper_md_*: a probe's contact is a pair with h = 1 -
                       r/sigma_ij above this"}
          md_knee_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                             default: 0.1,
                             description: "paper_md_knee: the knee is where dZ/dphi falls
                               below this fraction of its peak"}
          md_phi_max: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.75,
                       description: "paper_md_*: the compression gives up here"}
          friction_mu: {type: number, minimum: 0, default: 0.5,
                        description: "friction: the Coulomb coefficient mu of every contact (0: no friction effect)"}
          friction_stiffness_ratio: {type: number, exclusiveMinimum: 0, default: 0.2857142857142857,
                                     description: "friction: k_t / (dF_n/d overlap), 2/7 as Silbert et al. (2001, 2010)"}
          friction_phi_start: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.5,
                               description: "friction: the minimised start is shrunk to this fraction before the damped compression (below phi_c(mu = 10) ~ 0.544)"}
          friction_rate: {type: number, exclusiveMinimum: 0, default: 1.0e-5,
                          description: "friction: diameter growth rate d ln d / dt of the damped compression, in 1/t0"}
          friction_dt: {type: number, exclusiveMinimum: 0, default: 0.5,
                        description: "friction: time step of the damped compression, in t0"}
          friction_gamma: {type: number, minimum: 0, default: 0.2,
                           description: "friction: viscous damping of the compression, on v (m/t0) and w (m d_l^2/t0)"}
          friction_probe_dphi: {type: number, exclusiveMinimum: 0, default: 0.002,
                                description: "friction: a relaxed copy of the compressed state is probed every this much of phi"}
          friction_bisect_tol: {type: number, exclusiveMinimum: 0, default: 2.0e-5,
                                description: "friction: the compression's onset of stable probes is bisected to this width of phi"}
          friction_force_tol: {type: number, exclusiveMinimum: 0, default: 1.0e-4,
                               description: "friction: a relaxed state is stable when max |F_i| and max |T_i| / d_i are below this times the mean normal contact force"}
          friction_ke_tol: {type: number, exclusiveMinimum: 0, default: 1.0e-8,
                            description: "friction: ... and its kinetic energy (translation and rotation) below this times its contact energy"}
          friction_phi_max: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.7,
                             description: "friction: the compression gives up here (not converged)"}
          adaptive_dt: {type: boolean, default: true,
                        description: "FIRE time step scaled to the contact stiffness (unless fire.dt_start is set)"}
          dt_factor: {type: number, exclusiveMinimum: 0, default: 0.025,
                      description: "adaptive_dt: dt_start = dt_factor / sqrt(stiffness), in t0"}
          fire:
            description: >
              FIRE 2.0 parameters (loosejam.dem.FireParams; Guenole et al. 2020); a key
              left out keeps the engine's default (LAMMPS's min_style fire). Times in t0.
            type: object
            additionalProperties: false
            default: {}
            properties:
              dt_start: {type: number, exclusiveMinimum: 0, description: "First time step (turns adaptive_dt off)"}
              dt_max: {type: number, exclusiveMinimum: 0, description: "Largest time step (default 10 dt_start)"}
              dt_min: {type: number, exclusiveMinimum: 0, description: "Smallest time step (default 0.02 dt_start)"}
              n_delay: {type: integer, minimum: 0, description: "Steps before dt may grow"}
              f_inc: {type: number, exclusiveMinimum: 0, description: "Time step growth factor"}
              f_dec: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Time step cut on an uphill step"}
              alpha_start: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Initial velocity mixing"}
              f_alpha: {type: number, exclusiveMinimum: 0, maximum: 1, description: "Mixing decay factor"}
              max_uphill: {type: integer, minimum: 0, description: "Consecutive uphill steps before FIRE stops"}
              initial_delay: {type: boolean, description: "No dt decrease during the first n_delay steps"}
              max_displacement: {type: number, exclusiveMinimum: 0, description: "Largest move per step (d_l)"}
      save_positions:
        description: >
          Grid points whose final positions are stored (Figure 2 needs R_r = 0.85 at the
          X_s of its panels), as a list of {size_ratio, x_small}.
        type: array
        items:
          type: object
          additionalProperties: false
          required: [size_ratio, x_small]
          properties:
            size_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
            x_small: {type: number, minimum: 0, maximum: 1}
        default:
          - {size_ratio: 0.85, x_small: 0.0}
          - {size_ratio: 0.85, x_small: 0.02}
          - {size_ratio: 0.85, x_small: 0.05}
          - {size_ratio: 0.85, x_small: 0.10}
          - {size_ratio: 0.85, x_small: 0.20}
  theory:
    description: Zaccone scheme with modified BMCSL contact values (paper Eqs. 1-13).
    type: object
    additionalProperties: false
    default: {}
    properties:
      phi_cp:
        description: Close-packing fraction fixing g0 (Z = 12 there), in (0, 1).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.74
      z_target:
        description: Contact number that defines phi_RCP (isostatic value 6), > 0.
        type: number
        exclusiveMinimum: 0
        default: 6.0
      rules_phi_mono:
        description: One-component phi_J1 used by the Santos et al. (2014) rule, in (0, 1).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.64
      closures:
        description: >
          Label -> closure. kind is bmcsl, bmcsl_modified or percus_yevick; n_l, n_s
          (> 0) are the exponents of Eqs. (9)-(10), used by bmcsl_modified only.
          The figures need the labels 'original' (1, 1) and 'fitted'.
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [kind]
          properties:
            kind: {type: string, enum: [bmcsl, bmcsl_modified, percus_yevick]}
            n_l: {type: number, exclusiveMinimum: 0, default: 1.0}
            n_s: {type: number, exclusiveMinimum: 0, default: 1.0}
        default:
          original: {kind: bmcsl_modified, n_l: 1.0, n_s: 1.0}
          fitted: {kind: bmcsl_modified, n_l: 0.40, n_s: 0.85}
          bmcsl: {kind: bmcsl}
          percus_yevick: {kind: percus_yevick}
      fine_grid:
        description: Fine grid for contours; X_s is 0 then log-spaced from x_small_min to 1.
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_size_ratio: {type: integer, minimum: 3, default: 201,
                         description: Number of R_r values (linear)}
          n_x_small: {type: integer, minimum: 3, default: 201,
                      description: Number of X_s values (0 plus log-spaced)}
          size_ratio_min: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                           default: 0.5, description: Smallest R_r of the fine grid}
          x_small_min: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1,
                        default: 1.0e-4, description: Smallest non-zero X_s of the fine grid}
  accuracy:
    description: >
      The accuracy study (snakemake --cores 2 accuracy; docs/accuracy.md):
      each method runs from the same random starts at every precision level, for
      every N and seed, at the mono point and the binary points; results in
      <output_dir>/accuracy_cost.nc and <figures_dir>/accuracy_cost.pdf/.png.
      Protocol settings not named by a method come from 'simulation'.
    type: object
    additionalProperties: false
    default: {}
    properties:
      points:
        description: >
          Compositions studied, the mono packing first (R_r = 1 or X_s = 0), then the
          binary points whose Delta is measured (default: one inside the claimed valley).
        type: array
        minItems: 2
        items:
          type: object
          additionalProperties: false
          required: [size_ratio, x_small]
          properties:
            size_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
            x_small: {type: number, minimum: 0, maximum: 1}
        default:
          - {size_ratio: 1.0, x_small: 0.0}
          - {size_ratio: 0.9, x_small: 0.1}
      methods:
        description: >
          Protocols with one precision knob each (a protocol_settings key it reads) and its
          levels, loosest first: the last level is the method's reference. 'settings'
          overrides other protocol settings for this method only. n_particles and
          seeds: the design of this method (bisection is too dear at large N).
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [name, protocol, knob, levels, n_particles, seeds]
          properties:
            name: {type: string, pattern: "^[A-Za-z0-9_-]+$",
                   description: "Label of the method (a file-name-safe word)"}
            protocol: {type: string, enum: [extrapolate, bisect, paper_z6, paper_md_z6,
                                                 paper_md_knee, friction]}
            knob: {type: string, description: "The protocol setting varied"}
            levels: {type: array, minItems: 2, items: {type: number},
                     description: "Values of the knob, loosest first; the last is the reference"}
            settings: {type: object, default: {},
                       description: "Other protocol settings for this method"}
            n_particles: {type: array, minItems: 1, uniqueItems: true,
                          items: {type: integer, minimum: 2}}
            seeds: {type: array, minItems: 2, uniqueItems: true,
                    items: {type: integer, minimum: 0, maximum: 2147483647}}
        default:
          - name: extrapolate
            protocol: extrapolate
            knob: pressure_floor
            levels: [1.0e-4, 1.0e-5, 1.0e-6, 5.0e-7, 1.0e-7]
            n_particles: [500, 1000, 2000, 5000]
            seeds: [1, 2, 3, 4]
          - name: bisect
            protocol: bisect
            knob: bisect_tol
            levels: [2.0e-3, 2.0e-4, 2.0e-5]
            n_particles: [500]
            seeds: [1, 2, 3, 4]
      strategy:
        description: >
          The method and level (index into its levels) whose scatter and cost decide
          "more seeds or larger N" (the pipeline's default protocol and precision).
        type: object
        additionalProperties: false
        default: {}
        properties:
          method: {type: string, default: extrapolate}
          level: {type: integer, minimum: 0, default: 3}
      theory_resolutions:
        description: >
          n of the n x n theory grids whose Delta = 0 line is compared with the exact
          one (each n - 1 a multiple of the smallest's).
        type: array
        minItems: 2
        items: {type: integer, minimum: 3}
        default: [11, 21, 41, 81, 161, 321]
  polydisperse:
    description: >
      The polydisperse study (snakemake --cores 2 polydisperse; not part of all): DEM
      packings with sizes from continuous families (mean diameter 1, polydispersity
      delta = s.d./mean), the mono packing (delta = 0) shared by the families, with the
      protocol of 'simulation'; results in <output_dir>/polydisperse.nc and
      <figures_dir>/polydisperse.pdf/.png, with the theory of each closure and the
      Desmond-Weeks and Santos rules.
    type: object
    additionalProperties: false
    default: {}
    properties:
      families:
        description: Size-distribution families (loosejam.theory.distributions).
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, enum: [lognormal, gamma, uniform, powerlaw]}
        default: [lognormal, gamma]
      polydispersity:
        description: >
          Polydispersities delta >= 0 (0, the mono packing, is needed for Delta). The
          engine supports size sets with d_max <= 3.5 mean diameters (at N = 5000:
          log-normal up to delta = 0.35, Gamma up to 0.4; a larger one is an error).
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: number, minimum: 0}
        default: [0.0, 0.05, 0.1, 0.15, 0.2, 0.3]
      seeds:
        description: Random seeds of the initial positions (the same for every delta).
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [1, 2, 3, 4]
      n_particles:
        description: Number of spheres N per packing.
        type: integer
        minimum: 2
        default: 5000
      placement:
        description: >
          quantile (sphere i at the (i + 1/2)/N quantile: the same size set for every
          seed) or random (drawn from the seed).
        type: string
        enum: [quantile, random]
        default: quantile
      closures:
        description: Closures of the theory curves (defined for any number of species).
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, enum: [bmcsl, percus_yevick]}
        default: [bmcsl, percus_yevick]
      theory_points:
        description: Points of the fine delta grid of the theory curves (0 to the largest delta).
        type: integer
        minimum: 2
        default: 61
  robustness:
    description: >
      The robustness study (snakemake --cores 2 robustness, not part of all): Delta of
      a few near-mono points under each protocol, from the same seeds, at the paper's
      N, so that the verdict does not depend on the protocol or on luck. One file per
      packing (results/robustness/<protocol>/...): an interrupted run resumes.
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_particles:
        description: Number of spheres N per packing (the paper's 5000).
        type: integer
        minimum: 2
        default: 5000
      points:
        description: >
          Compositions, the mono reference first (R_r = 1 or X_s = 0); Delta of every
          other point is relative to it under the same protocol.
        type: array
        minItems: 2
        items:
          type: object
          additionalProperties: false
          required: [size_ratio, x_small]
          properties:
            size_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
            x_small: {type: number, minimum: 0, maximum: 1}
        default:
          - {size_ratio: 1.0, x_small: 0.0}
          - {size_ratio: 0.9, x_small: 0.1}
          - {size_ratio: 0.95, x_small: 0.02}
          - {size_ratio: 0.85, x_small: 0.05}
      seeds:
        description: Seeds of the random starts (the same seeds at every point).
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
      protocols:
        description: >
          Protocols compared (labels of loosejam.jamming.PROTOCOLS). paper_md_z6 and
          paper_md_knee come from one damped compression per packing.
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, enum: [extrapolate, bisect, paper_z6, paper_md_z6,
                                     paper_md_knee, friction]}
        default: [extrapolate, paper_z6, paper_md_z6, paper_md_knee]
      protocol_settings:
        description: >
          Protocol settings for every protocol of the study, over the
          simulation's protocol_settings (e.g. md_strain_rate for a faster CI run).
        type: object
        default: {}
  finite_size:
    description: >
      The finite-size study (snakemake --cores 2 finite_size, not part of all): phi_J
      under the simulation's protocol at several N, for the N -> infinity limit, the
      scatter against N and the cost of one phi_J (results/finite_size.nc,
      figures/finite_size.pdf/.png). Packings are the archive's: an N = 5000 packing
      another study made with the same key is reused.
    type: object
    additionalProperties: false
    default: {}
    properties:
      points:
        description: >
          Compositions, the mono reference first (Delta is relative to it, paired by
          seed); default: mono, (0.9, 0.1) and O'Hern's 50:50 mixture d_s/d_l = 1/1.4.
        type: array
        minItems: 2
        items:
          type: object
          additionalProperties: false
          required: [size_ratio, x_small]
          properties:
            size_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
            x_small: {type: number, minimum: 0, maximum: 1}
        default:
          - {size_ratio: 1.0, x_small: 0.0}
          - {size_ratio: 0.9, x_small: 0.1}
          - {size_ratio: 0.7142857142857143, x_small: 0.5}
      sizes:
        description: >
          The N of the study and how many seeds (1, 2, ..., n_seeds) each gets; at least
          3 sizes (the fits have 2 or 3 parameters per point).
        type: array
        minItems: 3
        items:
          type: object
          additionalProperties: false
          required: [n_particles, n_seeds]
          properties:
            n_particles: {type: integer, minimum: 16, maximum: 1000000}
            n_seeds: {type: integer, minimum: 2, maximum: 1000}
        default:
          - {n_particles: 500, n_seeds: 10}
          - {n_particles: 1000, n_seeds: 10}
          - {n_particles: 2000, n_seeds: 10}
          - {n_particles: 5000, n_seeds: 10}
          - {n_particles: 10000, n_seeds: 6}
          - {n_particles: 20000, n_seeds: 6}
          - {n_particles: 50000, n_seeds: 4}
  friction:
    description: >
      The friction study (snakemake --cores 2 friction, not part of all): phi_J and
      z_J of mono spheres against the friction coefficient mu (Silbert 2010), and
      Delta of near-mono binary points against mono at a few mu, paired by seed, all
      under the protocol friction (results/friction.nc, figures/friction.pdf/.png).
      Packings are the archive's.
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_particles: {type: integer, minimum: 16, maximum: 1000000, default: 5000,
                    description: N spheres per packing}
      mono_mu:
        description: Friction coefficients of the mono curve phi_J(mu), z_J(mu).
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0}
        default: [0.0, 0.001, 0.01, 0.1, 0.2, 0.5, 1.0, 10.0]
      mono_seeds:
        description: Seeds of the mono curve.
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [1, 2, 3, 4, 5]
      points:
        description: >
          Compositions of the Delta comparison, the mono reference first (Delta is
          relative to it, paired by seed).
        type: array
        minItems: 2
        items:
          type: object
          additionalProperties: false
          required: [size_ratio, x_small]
          properties:
            size_ratio: {type: number, exclusiveMinimum: 0, maximum: 1}
            x_small: {type: number, minimum: 0, maximum: 1}
        default:
          - {size_ratio: 1.0, x_small: 0.0}
          - {size_ratio: 0.9, x_small: 0.1}
          - {size_ratio: 0.95, x_small: 0.02}
      delta_mu:
        description: Friction coefficients of the Delta comparison.
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, minimum: 0}
        default: [0.1, 1.0]
      delta_seeds:
        description: Seeds of the Delta comparison (the same at every point).
        type: array
        minItems: 2
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
      variants:
        description: >
          Protocol variants measured on mono at the variant_mu (their effect on phi_J
          against the per-seed scatter): label -> protocol settings over the study's.
        type: object
        additionalProperties: {type: object}
        default:
          half_rate: {friction_rate: 5.0e-6}
          double_damping: {friction_gamma: 0.4}
      variant_mu:
        type: array
        uniqueItems: true
        items: {type: number, minimum: 0}
        default: [0.1, 1.0]
        description: Friction coefficients at which the variants run (mono_seeds each).
      protocol_settings:
        description: >
          Settings of the protocol friction for the whole study, over the simulation's
          protocol_settings (friction_mu is set per packing).
        type: object
        default: {}
$defs:
  scene:
    description: >
      A DEM scene (loosejam.dem.Scene.from_config): contact law, skin, masses and the
      effects it calls for. Not a key of config.yaml yet; the protocols build their
      scenes from their settings, and the frictional protocol reads this definition.
      A test keeps these defaults in step with the engine's.
    type: object
    additionalProperties: false
    default: {}
    properties:
      law: {type: string, enum: [hertz, harmonic], default: hertz,
            description: Normal contact law}
      eps: {type: number, exclusiveMinimum: 0, default: 1.0,
            description: Contact stiffness (the energy unit)}
      skin: {type: number, exclusiveMinimum: 0, default: 0.3,
             description: "Verlet-list skin (d_l)"}
      mass: {type: string, enum: [unit, density], default: unit,
             description: "unit: m = 1 for every sphere; density: m = (d/d_l)^3. I = m d^2 / 10 (solid spheres)"}
      effects:
        description: Optional effects, each a name or a mapping with 'name' and its keys
        type: array
        default: []
        items:
          anyOf:
            - {type: string, enum: [viscous_damping, friction]}
            - {$ref: "#/$defs/viscous_damping"}
            - {$ref: "#/$defs/friction"}
  viscous_damping:
    description: "Effect viscous_damping: F_i += -gamma v_i, T_i += -gamma_rot w_i"
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name: {const: viscous_damping, description: The effect's name}
      gamma: {type: number, minimum: 0, default: 0.5,
              description: "Translational damping coefficient (m/t0)"}
      gamma_rot: {type: [number, "null"], minimum: 0, default: null,
                  description: "Rotational damping coefficient (m d_l^2/t0), acts when the scene rotates; null: the number gamma"}
  friction:
    description: "Effect friction: Cundall-Strack tangential spring with Coulomb limit (docs/dem.md, Friction)"
    type: object
    additionalProperties: false
    required: [name]
    properties:
      name: {const: friction, description: The effect's name}
      mu: {type: number, minimum: 0, default: 0.5,
           description: "Coulomb coefficient: |F_t| <= mu |F_n|"}
      stiffness_ratio: {type: number, exclusiveMinimum: 0, default: 0.2857142857142857,
                        description: "k_t / (dF_n/d overlap) at the current overlap (2/7, Silbert 2010)"}
      gamma_t: {type: number, minimum: 0, default: 0.0,
                description: "Tangential damping (m/t0): F_t = -k_t xi - gamma_t u_t"}
