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
  agglomerate:
    description: "merged = an agglomerate is one sphere of the summed volume (the paper's); rigid = two sticking spheres stay a rigid two-sphere body (larger agglomerates merged)"
    enum: [merged, rigid]
  e_m_fixed:
    description: a constant e_m [-] instead of the provider's e_m(v) (null = the provider's)
    oneOf:
      - {type: "null"}
      - {type: number, minimum: 0, maximum: 1}
properties:
  threads: {type: integer, minimum: 1, description: "numba threads of a scene job (default 1; the engine gives the same result bit for bit for any count)"}
  friction_load:
    description: normal impulse that loads Coulomb friction (cohesive.hardsphere.FRICTION_LOADS)
    enum: [net, paper, repulsive]
  material:
    description: "particle material of every scene (the paper's Section 8 values by default)"
    type: object
    additionalProperties: false
    properties:
      radius: {$ref: "#/$defs/positive", description: "particle radius [m]"}
      density: {$ref: "#/$defs/positive", description: "particle density [kg/m^3]"}
      youngs_modulus: {$ref: "#/$defs/positive", description: "Young's modulus E [Pa]"}
      poisson_ratio: {type: number, minimum: 0, exclusiveMaximum: 0.5, description: "Poisson ratio nu [-]"}
      A: {$ref: "#/$defs/nonnegative", description: "viscoelastic dissipation constant A [s]"}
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
        kind: {type: string, description: "none, direct, fixed, closure, map, paper or consistent (cohesive.providers.make_provider)"}
        e_m: {type: [string, number], description: "e_m closure (JSON path or printed:<name>); kind fixed: the constant e_m [-]"}
        impulse: {type: string, description: "cohesive-impulse closure (JSON path or printed:<name>); kind direct: paper or consistent impulse"}
        v_stick: {type: string, description: "optional sticking-speed closure (JSON path or printed:<name>)"}
        J_c: {type: number, description: "kind fixed: the constant cohesive impulse J_c [kg m/s]"}
        file: {type: string, description: "kind map: the collision-map file (results/collision_map/<dissipation>_<break point>.npz)"}
        on_out_of_range: {enum: [warn, error, ignore], description: "collisions outside a closure's fitted region: warn (default), error or ignore"}
  pair:
    description: "two particles, head-on and oblique, over a range of approach speeds (paper Figs. 8, 9)"
    type: object
    additionalProperties: false
    required: [gammas]
    properties:
      providers: {$ref: "#/$defs/scene_providers", description: "provider names the scene runs (default all)"}
      friction: {$ref: "#/$defs/nonnegative", description: "Coulomb friction coefficient [-]"}
      gammas: {$ref: "#/$defs/gammas", description: "surface energies [J/m^2]"}
      U_init:
        description: "approach speeds U_init [m/s], log-spaced"
        type: object
        additionalProperties: false
        properties:
          min: {$ref: "#/$defs/positive", description: "smallest U_init [m/s]"}
          max: {$ref: "#/$defs/positive", description: "largest U_init [m/s]"}
          n: {type: integer, minimum: 2, description: "number of speeds"}
      impact_parameters:
        description: b/(r1 + r2) of the variants; 0 is head-on
        type: array
        items: {type: number, minimum: 0, exclusiveMaximum: 1}
        minItems: 1
      initial_gap: {$ref: "#/$defs/positive", description: "surface gap at t = 0 [m]"}
  clouds:
    description: "two colliding particle clouds (paper Figs. 11-13)"
    type: object
    additionalProperties: false
    required: [gammas]
    properties:
      providers: {$ref: "#/$defs/scene_providers", description: "provider names the scene runs (default all)"}
      n_per_cloud: {type: integer, minimum: 1, description: "particles per cloud"}
      size: {$ref: "#/$defs/vec3", description: "edge lengths of each cloud [m]"}
      speed: {$ref: "#/$defs/positive", description: "speed of each cloud towards the other [m/s]"}
      gap: {$ref: "#/$defs/nonnegative", description: "initial distance between the clouds' facing edges [m]"}
      friction: {$ref: "#/$defs/nonnegative", description: "Coulomb friction coefficient [-]"}
      gammas: {$ref: "#/$defs/gammas", description: "surface energies [J/m^2], one ensemble each"}
      t_end: {$ref: "#/$defs/positive", description: "end of a run [s]"}
      t_efficiency: {$ref: "#/$defs/positive", description: "time at which the collision efficiency is taken [s]"}
      snapshots: {type: array, items: {type: number, minimum: 0}, description: "times of the x-z snapshots of Fig. 11 [s], within [0, t_end]"}
      dt: {$ref: "#/$defs/positive", description: "engine step [s]"}
      n_first: {type: integer, minimum: 1, description: "number of first collisions of the mean e_m (Fig. 13)"}
      rotation: {$ref: "#/$defs/rotation", description: "rotational degree of freedom (default true)"}
      e_m_fixed: {$ref: "#/$defs/e_m_fixed", description: "constant e_m [-] instead of the provider's (default null)"}
      agglomerate: {$ref: "#/$defs/agglomerate", description: "agglomerate model (default merged)"}
      seeds: {$ref: "#/$defs/seeds", description: "ensemble: a number of seeds from seed_base, or a list (default 5)"}
      seed_base: {type: integer, minimum: 0, description: "first seed when seeds is a number (default 0)"}
      snapshot:
        description: "which run Fig. 11 shows (default: first provider, largest gamma, first seed)"
        type: object
        additionalProperties: false
        properties:
          provider: {type: string, description: "provider name"}
          gamma_index: {type: integer, minimum: 0, description: "index into clouds.gammas"}
          seed: {type: integer, description: "seed of the run"}
  channel:
    description: "particles in a channel flow between two walls (paper Fig. 14)"
    type: object
    additionalProperties: false
    required: [gammas]
    properties:
      providers: {$ref: "#/$defs/scene_providers", description: "provider names the scene runs (default all)"}
      size: {$ref: "#/$defs/vec3", description: "(Lx, H, Lz) [m]; walls at y = 0 and y = H, periodic in x and z"}
      fluid:
        description: "the carrier fluid (1-D channel-flow solver across H)"
        type: object
        additionalProperties: false
        properties:
          density: {$ref: "#/$defs/positive", description: "fluid density rho_f [kg/m^3]"}
          viscosity: {$ref: "#/$defs/positive", description: "kinematic viscosity nu [m^2/s]"}
          bulk_velocity: {$ref: "#/$defs/nonnegative", description: "bulk velocity U [m/s] held by the pressure gradient"}
          n_cells: {type: integer, minimum: 4, description: "fluid grid cells across H"}
          two_way: {type: boolean, description: "particles act back on the fluid (default false)"}
      spin_up: {$ref: "#/$defs/nonnegative", description: "particle-free start-up of the flow before insertion [s]"}
      spin_up_dt: {$ref: "#/$defs/positive", description: "fluid step of the start-up [s]"}
      n_particles: {type: integer, minimum: 1, description: "particles inserted"}
      friction: {$ref: "#/$defs/nonnegative", description: "particle-particle Coulomb friction [-]"}
      wall_restitution: {type: number, minimum: 0, maximum: 1, description: "restitution coefficient of the hard-sphere walls [-]"}
      wall_friction: {$ref: "#/$defs/nonnegative", description: "friction coefficient of the walls [-]"}
      gammas: {$ref: "#/$defs/gammas", description: "surface energies [J/m^2], one ensemble each"}
      t_end: {$ref: "#/$defs/positive", description: "duration after insertion [s]"}
      dt: {$ref: "#/$defs/positive", description: "engine step [s]"}
      gravity: {$ref: "#/$defs/vec3", description: "body acceleration [m/s^2] (default none, docs/scenes.md)"}
      rotation: {$ref: "#/$defs/rotation", description: "rotational degree of freedom (default true)"}
      e_m_fixed: {$ref: "#/$defs/e_m_fixed", description: "constant e_m [-] instead of the provider's (default null)"}
      agglomerate: {$ref: "#/$defs/agglomerate", description: "agglomerate model (default merged)"}
      insertion:
        description: >
          particle velocity at insertion: fluid = the local fluid velocity (default), rest = zero,
          random = the local fluid velocity plus a Gaussian component of standard deviation sigma [m/s]
        type: object
        additionalProperties: false
        properties:
          mode: {enum: [fluid, rest, random], description: "fluid (default), rest or random"}
          sigma: {$ref: "#/$defs/nonnegative", description: "standard deviation of the random component [m/s] (mode random)"}
      seeds: {$ref: "#/$defs/seeds", description: "ensemble: a number of seeds from seed_base, or a list (default 5)"}
      seed_base: {type: integer, minimum: 0, description: "first seed when seeds is a number (default 0)"}
  sensitivity:
    description: >
      one-factor-at-a-time sensitivity study (cohesive.study.sensitivity, results/scenes/sensitivity.csv):
      the baseline is `provider` (a direct provider) at one gamma of each scene; pair/clouds/channel hold
      overrides of that scene's config for the study (seeds, sizes) and gamma_index (pair: gamma)
    type: object
    additionalProperties: false
    properties:
      provider: {type: string, description: "baseline provider (a direct provider)"}
      factors:
        description: variant names (cohesive.study.sensitivity.VARIANTS); default all
        type: array
        items: {type: string}
      insertion_sigma: {$ref: "#/$defs/nonnegative", description: "sigma [m/s] of the random-insertion variant of the channel"}
      pair:
        description: "overrides of the pair scene for the study"
        type: object
        properties:
          gamma: {$ref: "#/$defs/nonnegative", description: "gamma [J/m^2] of the pair study"}
      clouds:
        description: "overrides of the clouds scene for the study"
        type: object
        properties:
          gamma_index: {type: integer, minimum: 0, description: "index into clouds.gammas"}
          seeds: {$ref: "#/$defs/seeds", description: "ensemble of each variant (as clouds.seeds)"}
      channel:
        description: "overrides of the channel scene for the study"
        type: object
        properties:
          gamma_index: {type: integer, minimum: 0, description: "index into channel.gammas"}
          seeds: {$ref: "#/$defs/seeds", description: "ensemble of each variant (as channel.seeds)"}
