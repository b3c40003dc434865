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
      size: {$ref: "#/$defs/size", description: "points (sobol, lhs) or points per axis (grid)"}
      ranges:
        description: "[low, high] of each group, low > 0 (log-uniform)"
        type: object
        additionalProperties: false
        required: [Pi1, Pi2, Pi3]
        properties:
          Pi1: {$ref: "#/$defs/range", description: "Pi1 = R*/(v0 A) [-]"}
          Pi2: {$ref: "#/$defs/range", description: "Pi2 = m*/(gamma A^2) [-]"}
          Pi3: {$ref: "#/$defs/range", description: "Pi3 = E* v0 A/gamma [-]"}
  restitution_box:
    type: object
    additionalProperties: false
    required: [size, ranges]
    properties:
      size: {$ref: "#/$defs/size", description: "points (sobol, lhs) or points per axis (grid)"}
      ranges:
        description: "[low, high] of each group, low > 0 (log-uniform)"
        type: object
        additionalProperties: false
        required: [X, Y]
        properties:
          X: {$ref: "#/$defs/range", description: "X = R* E* A^2/m* [-]"}
          Y: {$ref: "#/$defs/range", description: "Y = v0 A/R* [-]"}
  input:
    enum: [Pi1, Pi2, Pi3, X, Y, g, beta, kappa, Pi1Pi3]
properties:
  simulation:
    description: "soft-sphere runs of every design point, in chunked jobs"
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
      method: {enum: [default, rk4, paper], default: default, description: "integration method (docs/integrator.md)"}
      dissipation: {enum: [consistent, paper], default: consistent, description: "viscoelastic term: consistent, or the literal Eq. 25 (sqrt(2) smaller)"}
      break_point: {enum: [pull-off, stable-branch-end], default: pull-off, description: "where the contact breaks: pull-off (Eq. 30) or the end of the stable JKR branch"}
      rtol: {type: number, exclusiveMinimum: 0, description: "relative tolerance of method default (unset: 1e-10)"}
      steps_per_hertz_time: {type: integer, minimum: 1, description: "RK4 steps per Hertz time (method rk4; unset: 1000)"}
  studies:
    description: "named designs of numerical experiments (cohesive.study.designs, docs/pipeline.md); each samples an impulse box, a restitution box or both"
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        description: {type: string, description: "free text about the study (documentation; not read by the code)"}
        sampler: {enum: [sobol, lhs, grid], description: "how a box is filled: sobol (scrambled Sobol sequence), lhs (Latin hypercube), grid (size points per axis); default sobol"}
        seed: {type: integer, minimum: 0, description: "seed of the sampler (the restitution box uses seed + 1); default 0"}
        impulse: {$ref: "#/$defs/impulse_box", description: "impulse design: log-uniform box over (Pi1, Pi2, Pi3) of Eq. 33, for J_c and the other gamma > 0 outputs"}
        restitution: {$ref: "#/$defs/restitution_box", description: "restitution design: log-uniform box over (X, Y) of Eq. 36, run with gamma = 0, for the e_m closures"}
        e_m_from:
          description: >
            where a design row's e_m comes from: integrator (default; the gamma = 0 partner is
            integrated) or map (the collision map's e_m(beta) for the integrator's dissipation
            law and break point, results/collision_map/<dissipation>_<break point>.npz, which
            collision_map.maps must name; half the cost of a row; error <= 3e-10 relative on the
            map's beta range, docs/collision_map.md section 6)
          enum: [integrator, map]
          default: integrator
        mapping:
          type: object
          additionalProperties: false
          description: free dimensional choices (R_eff [m], v0 [m/s], gamma [J/m^2]; m_eff [kg], A [s])
          properties:
            R_eff: {type: number, exclusiveMinimum: 0, description: "R* [m], fixed for both boxes"}
            v0: {type: number, exclusiveMinimum: 0, description: "v0 [m/s], fixed for the impulse box (A, m*, E* follow from the Pi groups)"}
            gamma: {type: number, exclusiveMinimum: 0, description: "gamma [J/m^2], fixed for the impulse box"}
            m_eff: {type: number, exclusiveMinimum: 0, description: "m* [kg], fixed for the restitution box (v0, E* follow from X, Y)"}
            A: {type: number, exclusiveMinimum: 0, description: "A [s], fixed for the restitution box"}
      anyOf:
        - required: [impulse]
        - required: [restitution]
  thresholds:
    description: "sticking-threshold speeds v_stick (bisection on v0 for the stuck/separated boundary), the data of v_stick closures"
    type: object
    additionalProperties: false
    properties:
      size: {type: integer, minimum: 1, description: "first impulse points of each study that get a v_stick"}
      iterations: {type: integer, minimum: 1, description: "bisection steps of the sticking-threshold search"}
  closures:
    description: "named closures to fit (cohesive.closures.ClosureSpec): results/closures/<study>/<name>.json for every study"
    type: object
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [target, form, inputs]
      properties:
        description: {type: string, description: "free text about the closure, stored in its file"}
        target: {enum: [J_c, J_eff, e, e_m, t_col, a_max, v_stick], description: "collision output fitted (J_eff = m*(e_m - e) v0)"}
        form: {enum: [power, exp, series, poly], description: "power C prod x^p; exp C exp(k x1) x2^p; series 1 + sum (-1)^j C_j x^j; poly exp(polynomial in ln x) (docs/pipeline.md)"}
        inputs:
          type: array
          minItems: 1
          uniqueItems: true
          items: {$ref: "#/$defs/input"}
          description: "dimensionless inputs (cohesive.closures.quantities; docs/using-closures.md)"
        scale: {enum: [none, paper, momentum, A, hertz_time, R, hertz_radius, R_over_A], description: "target = scale * closure; default by target: J_c, J_eff paper (v0 gamma A^2), e, e_m none, t_col hertz_time, a_max hertz_radius, v_stick R_over_A"}
        fit_space: {enum: [log, relative], description: "residual ln(model/data) or (model - data)/data; default relative for series, else log"}
        points: {enum: [impulse, restitution, all], description: "design points fitted; default restitution for e_m, else impulse (v_stick: the thresholds table)"}
        where:
          type: object
          propertyNames: {$ref: "#/$defs/input"}
          description: "restrict the fitted points to low <= input <= high"
          additionalProperties:
            type: array
            items: {type: number}
            minItems: 2
            maxItems: 2
        initial:
          type: object
          description: "start values of parameters (power, exp, series)"
          additionalProperties: {type: number}
        bounds:
          type: object
          description: "[low, high] of parameters (power, exp, series)"
          additionalProperties:
            type: array
            items: {type: number}
            minItems: 2
            maxItems: 2
        order: {type: integer, minimum: 1, default: 2, description: "terms of form series"}
        degrees:
          type: array
          minItems: 1
          items: {type: integer, minimum: 0}
          default: [1, 2, 3, 4]
          description: "candidate total degrees of form poly (chosen by cross-validation)"
        cv_folds: {type: integer, minimum: 2, default: 5, description: "folds of the cross-validation"}
        bootstrap: {type: integer, minimum: 0, default: 100, description: "bootstrap resamples for ci95 (0: ci95 null)"}
        seed: {type: integer, minimum: 0, default: 0, description: "seed of folds and bootstrap"}
  collision_map:
    type: object
    additionalProperties: false
    description: "the collision map (issue 10, docs/collision_map.md): one map per (dissipation, break point)"
    required: [maps]
    properties:
      maps:
        description: "the maps to build, one per (dissipation, break point)"
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [dissipation, break_point]
          properties:
            dissipation: {enum: [consistent, paper], description: "dissipation law of the map (as integrator.dissipation)"}
            break_point: {enum: [pull-off], description: "break point of the map (only pull-off is tabulated)"}
      domain:
        description: "the (g, beta) rectangle the map covers (unset: the collision map's built-in domain)"
        type: object
        additionalProperties: false
        properties:
          g_min: {type: number, exclusiveMinimum: 0, description: "smallest adhesion parameter g > 0 [-] (g = 0 is covered by the e_m(beta) line)"}
          g_max: {type: number, exclusiveMinimum: 0, description: "largest adhesion parameter g [-]"}
          beta_min: {type: number, exclusiveMinimum: 0, description: "smallest damping parameter beta [-]"}
          beta_max: {type: number, exclusiveMinimum: 0, description: "largest damping parameter beta [-]"}
      degree: {type: integer, minimum: 4, maximum: 32, description: "Chebyshev points per patch and direction"}
      tol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.001, description: "tail tolerance (relative; absolute in e)"}
      rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.001, description: "integrator rtol of the build samples"}
      threads: {type: integer, minimum: 1, default: 2, description: "numba threads of a map build job"}
      validation:
        description: "check of each built map against fresh integrator runs (results/collision_map/validation.csv)"
        type: object
        additionalProperties: false
        required: [size, seed]
        properties:
          size: {type: integer, minimum: 10, description: "random points with g > 0 (plus size/10 on g = 0)"}
          seed: {type: integer, minimum: 0, description: "seed of the random validation points"}
          rtol: {type: number, exclusiveMinimum: 0, default: 1.0e-12, description: "integrator rtol of the reference runs"}
          boundary_points: {type: integer, minimum: 1, default: 200, description: "points checked along the sticking boundary"}
  scenes: {$ref: "scenes.schema.yaml", description: "the scenes of the paper's Section 8 (workflow/schemas/scenes.schema.yaml, docs/scenes.md)"}
  tradeoffs:
    type: object
    additionalProperties: false
    description: "speed-accuracy trade-off studies (issue 6); each block optional"
    properties:
      integrator:
        description: "cost against error of every integrator method and knob (results/tradeoffs/integrator.csv, .png)"
        type: object
        additionalProperties: false
        required: [study, size, seed, rk4_steps, rtols]
        properties:
          study: {type: string, description: "study whose impulse design is sampled"}
          size: {type: integer, minimum: 1, description: "design points sampled from the study's impulse design"}
          seed: {type: integer, minimum: 0, description: "seed of that sample"}
          rk4_steps: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "RK4 steps per Hertz time tried by method rk4"}
          rtols: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 0.01}, description: "relative tolerances tried by method default"}
          paper: {type: boolean, default: true, description: "also time the paper's method (slow: dt = t_est/10^4)"}
          repeats: {type: integer, minimum: 1, default: 3, description: "timing repeats per setting (best of)"}
      extremes:
        description: "stress study: Pi sampled far beyond the paper's ranges; every point must end physically (status 0 or 1)"
        type: object
        additionalProperties: false
        required: [size, decades, seed]
        properties:
          size: {type: integer, minimum: 1, description: "random points"}
          decades: {type: number, minimum: 0, description: "decades beyond the printed Eq. 34 box on every side"}
          seed: {type: integer, minimum: 0, description: "seed of the points"}
      learning_curve:
        description: "each closure's hold-out error against the number of design points fitted (results/tradeoffs/learning_curve.csv, .png)"
        type: object
        additionalProperties: false
        required: [study, closures, sizes, seed]
        properties:
          study: {type: string, description: "study whose points are fitted"}
          closures: {type: array, minItems: 1, items: {type: string}, description: "closures (names under closures) to refit"}
          sizes: {type: array, minItems: 1, items: {type: integer, minimum: 3}, description: "numbers of fitted points tried"}
          seed: {type: integer, minimum: 0, description: "seed of the hold-out set and the subsamples"}
      scene_dt:
        description: "collision counts and efficiencies of the clouds and channel scenes against the engine step dt"
        type: object
        additionalProperties: false
        required: [dts, provider, gamma_index, seed, clouds_particles, channel_particles, channel_t_end]
        properties:
          dts: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}, description: "time steps [s]"}
          provider: {type: string, description: "provider (a name under scenes.providers) of the runs"}
          gamma_index: {type: integer, minimum: 0, description: "index into each scene's gammas"}
          seed: {type: integer, minimum: 0, description: "seed of the runs"}
          clouds_particles: {type: integer, minimum: 1, description: "particles per cloud"}
          channel_particles: {type: integer, minimum: 1, description: "particles of the channel runs"}
          channel_t_end: {type: number, exclusiveMinimum: 0, description: "[s] after insertion"}
      scene_providers:
        description: "closure-fed providers against the direct model of the same impulse definition in every scene"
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
    description: "the paper's Section 6 figures (Figs. 3-5)"
    type: object
    additionalProperties: false
    properties:
      gamma:
        type: object
        additionalProperties: false
        required: [min, max, n]
        description: surface energies [J/m^2] of the Section 6 grid (Figs. 3-5)
        properties:
          min: {type: number, minimum: 0, description: "smallest gamma [J/m^2]"}
          max: {type: number, exclusiveMinimum: 0, description: "largest gamma [J/m^2]"}
          n: {type: integer, minimum: 2, description: "number of gamma values (linearly spaced)"}
