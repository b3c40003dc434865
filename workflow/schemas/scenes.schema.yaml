# Schema fragment of the `scenes:` config section (issue 5; docs/scenes.md).
# Wire it into workflow/schemas/config.schema.yaml as
#   properties: {scenes: {$ref: "scenes.schema.yaml"}}      (or paste it under properties.scenes)
# Units: radius [m], density [kg/m^3], youngs_modulus [Pa], A [s], gamma [J/m^2],
# speeds [m/s], lengths [m], times [s], viscosity [m^2/s].
$schema: "https://json-schema.org/draft/2020-12/schema"
description: the scenes of the paper's Section 8 (pair, clouds, channel)
type: object
additionalProperties: false
required: [providers]
$defs:
  positive: {type: number, exclusiveMinimum: 0}
  nonnegative: {type: number, minimum: 0}
  vec3:
    type: array
    items: {type: number}
    minItems: 3
    maxItems: 3
  gammas:
    type: array
    items: {type: number, minimum: 0}
    minItems: 1
  seeds:
    description: an ensemble size (seeds seed_base, seed_base + 1, ...) or an explicit list
    oneOf:
      - {type: integer, minimum: 1}
      - {type: array, items: {type: integer}, minItems: 1}
  scene_providers:
    type: array
    items: {type: string}
    minItems: 1
  rotation:
    description: false = no rotational degree of freedom (no tangential impulse, agglomerates do not spin)
    type: boolean
  e_m_fixed:
    description: a constant e_m [-] instead of the provider's e_m(v) (null = the provider's)
    oneOf:
      - {type: "null"}
      - {type: number, minimum: 0, maximum: 1}
properties:
  threads: {type: integer, minimum: 1}
  friction_load:
    description: normal impulse that loads Coulomb friction (cohesive.hardsphere.FRICTION_LOADS)
    enum: [net, paper, repulsive]
  material:
    type: object
    additionalProperties: false
    properties:
      radius: {$ref: "#/$defs/positive"}
      density: {$ref: "#/$defs/positive"}
      youngs_modulus: {$ref: "#/$defs/positive"}
      poisson_ratio: {type: number, minimum: 0, exclusiveMaximum: 0.5}
      A: {$ref: "#/$defs/nonnegative"}
  providers:
    description: >
      named collision-outcome providers, each a cohesive.providers.make_provider mapping.  kind
      closure | paper | consistent: {e_m, impulse, v_stick (optional)}, each a closure JSON path
      (results/closures/<study>/<closure>.json, declared as a rule input) or printed:<name>
      (eq34_reading_A, eq34_reading_B, eq37_printed), and on_out_of_range: warn (default; the
      scene tables' out_of_range_fraction column counts the collisions outside the closures'
      fitted region) | error (a run stops at the first such collision) | ignore; kind fixed:
      constant e_m [-], J_c [kg m/s]; kind none | direct: the soft-sphere integrator; kind map:
      the collision map {file: results/collision_map/<dissipation>_<break point>.npz (built by
      the pipeline from collision_map.maps, declared as a rule input), impulse: paper (its J_c) |
      consistent (J_eff)}, collisions outside the map's domain integrated as by kind direct and
      counted in out_of_range_fraction (on_out_of_range: ignore by default).
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [kind]
      properties:
        kind: {type: string}
        e_m: {type: [string, number]}
        impulse: {type: string}
        v_stick: {type: string}
        J_c: {type: number}
        file: {type: string}
        on_out_of_range: {enum: [warn, error, ignore]}
  pair:
    type: object
    additionalProperties: false
    required: [gammas]
    properties:
      providers: {$ref: "#/$defs/scene_providers"}
      friction: {$ref: "#/$defs/nonnegative"}
      gammas: {$ref: "#/$defs/gammas"}
      U_init:
        type: object
        additionalProperties: false
        properties:
          min: {$ref: "#/$defs/positive"}
          max: {$ref: "#/$defs/positive"}
          n: {type: integer, minimum: 2}
      impact_parameters:
        description: b/(r1 + r2) of the variants; 0 is head-on
        type: array
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        minItems: 1
      initial_gap: {$ref: "#/$defs/positive"}
  clouds:
    type: object
    additionalProperties: false
    required: [gammas]
    properties:
      providers: {$ref: "#/$defs/scene_providers"}
      n_per_cloud: {type: integer, minimum: 1}
      size: {$ref: "#/$defs/vec3"}
      speed: {$ref: "#/$defs/positive"}
      gap: {$ref: "#/$defs/nonnegative"}
      friction: {$ref: "#/$defs/nonnegative"}
      gammas: {$ref: "#/$defs/gammas"}
      t_end: {$ref: "#/$defs/positive"}
      t_efficiency: {$ref: "#/$defs/positive"}
      snapshots: {type: array, items: {type: number, minimum: 0}}
      dt: {$ref: "#/$defs/positive"}
      n_first: {type: integer, minimum: 1}
      rotation: {$ref: "#/$defs/rotation"}
      e_m_fixed: {$ref: "#/$defs/e_m_fixed"}
      seeds: {$ref: "#/$defs/seeds"}
      seed_base: {type: integer, minimum: 0}
      snapshot:
        type: object
        additionalProperties: false
        properties:
          provider: {type: string}
          gamma_index: {type: integer, minimum: 0}
          seed: {type: integer}
  channel:
    type: object
    additionalProperties: false
    required: [gammas]
    properties:
      providers: {$ref: "#/$defs/scene_providers"}
      size: {$ref: "#/$defs/vec3"}
      fluid:
        type: object
        additionalProperties: false
        properties:
          density: {$ref: "#/$defs/positive"}
          viscosity: {$ref: "#/$defs/positive"}
          bulk_velocity: {$ref: "#/$defs/nonnegative"}
          n_cells: {type: integer, minimum: 4}
          two_way: {type: boolean}
      spin_up: {$ref: "#/$defs/nonnegative"}
      spin_up_dt: {$ref: "#/$defs/positive"}
      n_particles: {type: integer, minimum: 1}
      friction: {$ref: "#/$defs/nonnegative"}
      wall_restitution: {type: number, minimum: 0, maximum: 1}
      wall_friction: {$ref: "#/$defs/nonnegative"}
      gammas: {$ref: "#/$defs/gammas"}
      t_end: {$ref: "#/$defs/positive"}
      dt: {$ref: "#/$defs/positive"}
      gravity: {$ref: "#/$defs/vec3"}
      rotation: {$ref: "#/$defs/rotation"}
      e_m_fixed: {$ref: "#/$defs/e_m_fixed"}
      insertion:
        description: >
          particle velocity at insertion: fluid = the local fluid velocity (default), rest = zero,
          random = the local fluid velocity plus a Gaussian component of standard deviation sigma [m/s]
        type: object
        additionalProperties: false
        properties:
          mode: {enum: [fluid, rest, random]}
          sigma: {$ref: "#/$defs/nonnegative"}
      seeds: {$ref: "#/$defs/seeds"}
      seed_base: {type: integer, minimum: 0}
  sensitivity:
    description: >
      one-factor-at-a-time sensitivity study (cohesive.study.sensitivity, results/scenes/sensitivity.csv):
      the baseline is `provider` (a direct provider) at one gamma of each scene; pair/clouds/channel hold
      overrides of that scene's config for the study (seeds, sizes) and gamma_index (pair: gamma)
    type: object
    additionalProperties: false
    properties:
      provider: {type: string}
      factors:
        description: variant names (cohesive.study.sensitivity.VARIANTS); default all
        type: array
        items: {type: string}
      insertion_sigma: {$ref: "#/$defs/nonnegative"}
      pair:
        type: object
        properties:
          gamma: {$ref: "#/$defs/nonnegative"}
      clouds:
        type: object
        properties:
          gamma_index: {type: integer, minimum: 0}
          seeds: {$ref: "#/$defs/seeds"}
      channel:
        type: object
        properties:
          gamma_index: {type: integer, minimum: 0}
          seeds: {$ref: "#/$defs/seeds"}
