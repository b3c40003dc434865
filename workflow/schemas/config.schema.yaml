$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Config of the cohesive pipeline (designs -> soft-sphere runs -> closures ->
  figures).  Orders of numbers (low < high) are checked in code
  (cohesive.study.pipeline.check_config) because JSON schema cannot compare two values.
type: object
additionalProperties: false
required: [simulation, studies, closures]
$defs:
  range:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    minItems: 2
    maxItems: 2
  size:
    type: integer
    minimum: 1
    description: "points (sobol, lhs) or points per axis (grid)"
  impulse_box:
    type: object
    additionalProperties: false
    required: [size, ranges]
    properties:
      size: {$ref: "#/$defs/size"}
      ranges:
        type: object
        additionalProperties: false
        required: [Pi1, Pi2, Pi3]
        properties:
          Pi1: {$ref: "#/$defs/range"}
          Pi2: {$ref: "#/$defs/range"}
          Pi3: {$ref: "#/$defs/range"}
  restitution_box:
    type: object
    additionalProperties: false
    required: [size, ranges]
    properties:
      size: {$ref: "#/$defs/size"}
      ranges:
        type: object
        additionalProperties: false
        required: [X, Y]
        properties:
          X: {$ref: "#/$defs/range"}
          Y: {$ref: "#/$defs/range"}
  input:
    enum: [Pi1, Pi2, Pi3, X, Y, g, beta, kappa, Pi1Pi3]
properties:
  simulation:
    type: object
    additionalProperties: false
    required: [chunk_size]
    properties:
      chunk_size: {type: integer, minimum: 1, description: "design points per simulation job"}
      threads: {type: integer, minimum: 1, default: 1, description: "numba threads per simulation job"}
  integrator:
    type: object
    additionalProperties: false
    description: options of cohesive.integrator.collide_batch (unset = its default)
    properties:
      method: {type: string}
      dissipation: {enum: [consistent, paper]}
      break_point: {enum: [pull-off, stable-branch-end]}
      rtol: {type: number, exclusiveMinimum: 0}
      steps_per_hertz_time: {type: integer, minimum: 1}
  studies:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        description: {type: string}
        sampler: {enum: [sobol, lhs, grid]}
        seed: {type: integer, minimum: 0}
        impulse: {$ref: "#/$defs/impulse_box"}
        restitution: {$ref: "#/$defs/restitution_box"}
        mapping:
          type: object
          additionalProperties: false
          description: free dimensional choices (R_eff [m], v0 [m/s], gamma [J/m^2]; m_eff [kg], A [s])
          properties:
            R_eff: {type: number, exclusiveMinimum: 0}
            v0: {type: number, exclusiveMinimum: 0}
            gamma: {type: number, exclusiveMinimum: 0}
            m_eff: {type: number, exclusiveMinimum: 0}
            A: {type: number, exclusiveMinimum: 0}
      anyOf:
        - required: [impulse]
        - required: [restitution]
  thresholds:
    type: object
    additionalProperties: false
    properties:
      size: {type: integer, minimum: 1, description: "first impulse points of each study that get a v_stick"}
      iterations: {type: integer, minimum: 1}
  closures:
    type: object
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [target, form, inputs]
      properties:
        description: {type: string}
        target: {enum: [J_c, J_eff, e, e_m, t_col, a_max, v_stick]}
        form: {enum: [power, exp, series, poly]}
        inputs:
          type: array
          minItems: 1
          uniqueItems: true
          items: {$ref: "#/$defs/input"}
        scale: {enum: [none, paper, momentum, A, hertz_time, R, hertz_radius, R_over_A]}
        fit_space: {enum: [log, relative]}
        points: {enum: [impulse, restitution, all]}
        where:
          type: object
          propertyNames: {$ref: "#/$defs/input"}
          additionalProperties:
            type: array
            items: {type: number}
            minItems: 2
            maxItems: 2
        initial:
          type: object
          additionalProperties: {type: number}
        bounds:
          type: object
          additionalProperties:
            type: array
            items: {type: number}
            minItems: 2
            maxItems: 2
        order: {type: integer, minimum: 1}
        degrees:
          type: array
          minItems: 1
          items: {type: integer, minimum: 0}
        cv_folds: {type: integer, minimum: 2}
        bootstrap: {type: integer, minimum: 0}
        seed: {type: integer, minimum: 0}
  scenes: {$ref: "scenes.schema.yaml"}
  tradeoffs:
    type: object
    additionalProperties: false
    description: "speed-accuracy trade-off studies (issue 6); each block optional"
    properties:
      integrator:
        type: object
        additionalProperties: false
        required: [study, size, seed, rk4_steps, rtols]
        properties:
          study: {type: string, description: "study whose impulse design is sampled"}
          size: {type: integer, minimum: 1}
          seed: {type: integer, minimum: 0}
          rk4_steps: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
          rtols: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.01}}
          paper: {type: boolean, default: true}
          repeats: {type: integer, minimum: 1, default: 3}
      extremes:
        type: object
        additionalProperties: false
        required: [size, decades, seed]
        properties:
          size: {type: integer, minimum: 1}
          decades: {type: number, minimum: 0, description: "decades beyond the printed Eq. 34 box on every side"}
          seed: {type: integer, minimum: 0}
      learning_curve:
        type: object
        additionalProperties: false
        required: [study, closures, sizes, seed]
        properties:
          study: {type: string}
          closures: {type: array, minItems: 1, items: {type: string}}
          sizes: {type: array, minItems: 1, items: {type: integer, minimum: 3}}
          seed: {type: integer, minimum: 0}
      scene_dt:
        type: object
        additionalProperties: false
        required: [dts, provider, gamma_index, seed, clouds_particles, channel_particles, channel_t_end]
        properties:
          dts: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "time steps [s]"}
          provider: {type: string}
          gamma_index: {type: integer, minimum: 0}
          seed: {type: integer, minimum: 0}
          clouds_particles: {type: integer, minimum: 1, description: "particles per cloud"}
          channel_particles: {type: integer, minimum: 1}
          channel_t_end: {type: number, exclusiveMinimum: 0, description: "[s] after insertion"}
      scene_providers:
        type: object
        additionalProperties: false
        properties:
          reference:
            description: reference of any closure-fed provider not named in references
            type: string
            default: direct
          references:
            description: >
              provider -> the direct provider of the same impulse definition it is compared with
              (default paper, refit, map -> direct; consistent, map_consistent -> direct_consistent;
              direct_consistent -> direct)
            type: object
            additionalProperties: {type: string}
  figures:
    type: object
    additionalProperties: false
    properties:
      gamma:
        type: object
        additionalProperties: false
        required: [min, max, n]
        description: surface energies [J/m^2] of the Section 6 grid (Figs. 3-5)
        properties:
          min: {type: number, minimum: 0}
          max: {type: number, exclusiveMinimum: 0}
          n: {type: integer, minimum: 2}
