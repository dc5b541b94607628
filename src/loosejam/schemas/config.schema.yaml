$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the loosejam workflow (config.yaml). Every key has a description
  and a default; unknown keys are errors (a typo must not be silently ignored).
  All quantities are dimensionless (lengths in units of the large diameter d_l).
type: object
additionalProperties: false
default: {}
properties:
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
