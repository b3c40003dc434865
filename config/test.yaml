# Tiny configuration for tests and CI: a few dozen points, every rule and form exercised.
simulation:
  chunk_size: 24
  threads: 1
studies:
  tiny:
    sampler: sobol
    seed: 3
    impulse:
      size: 48
      ranges: {Pi1: [1.67e+5, 1.167e+6], Pi2: [5.4e+10, 2.76e+13], Pi3: [162, 1620]}
    restitution:
      size: 24
      ranges: {X: [0.005, 0.05], Y: [1.0e-6, 1.9e-5]}
thresholds:
  size: 12
  iterations: 20
closures:
  jc_power:
    target: J_c
    form: power
    inputs: [Pi1, Pi2, Pi3]
    bootstrap: 20
  jc_gbeta:
    target: J_c
    form: poly
    scale: momentum
    inputs: [g, beta]
    degrees: [1, 2, 3]
    bootstrap: 20
  em_exp:
    target: e_m
    form: exp
    inputs: [X, Y]
    bootstrap: 20
  em_series:
    target: e_m
    form: series
    inputs: [kappa]
    where: {kappa: [0.0, 0.05]}
    bootstrap: 20
  vstick_power:
    target: v_stick
    form: power
    inputs: [Pi1Pi3, Pi2]
    bootstrap: 20
figures:
  gamma: {min: 0.0, max: 1.0, n: 6}
tradeoffs:
  integrator: {study: tiny, size: 16, seed: 21, rk4_steps: [250, 1000], rtols: [1.0e-8, 1.0e-10], paper: true, repeats: 1}
  extremes: {size: 300, decades: 10, seed: 22}
  learning_curve: {study: tiny, closures: [jc_power, jc_gbeta], sizes: [8, 16, 32], seed: 23}
  scene_dt: {dts: [0.1, 0.5], provider: paper, gamma_index: 1, seed: 7, clouds_particles: 150,
             channel_particles: 64, channel_t_end: 100.0}
  scene_providers: {reference: direct}
scenes:
  threads: 1
  material: {radius: 0.005, density: 1000.0, youngs_modulus: 7.0e+9, poisson_ratio: 0.25, A: 1.0e-6}
  friction_load: net
  providers:
    paper: {kind: closure, e_m: "printed:eq37_printed", impulse: "printed:eq34_reading_B"}
    fitted:
      kind: closure
      e_m: results/closures/tiny/em_exp.json
      impulse: results/closures/tiny/jc_gbeta.json
      v_stick: results/closures/tiny/vstick_power.json
    refit: {kind: closure, e_m: results/closures/tiny/em_exp.json, impulse: results/closures/tiny/jc_power.json}
    direct: {kind: direct, impulse: paper}
    map: {kind: map, file: results/collision_map/consistent_pull-off.npz, impulse: paper}
  pair:
    friction: 0.15
    gammas: [0.0, 0.37]
    U_init: {min: 1.0e-3, max: 0.5, n: 7}
    impact_parameters: [0.0, 0.5]
    initial_gap: 1.0e-3
  clouds:
    providers: [paper, refit, direct, map]
    snapshot: {provider: paper, gamma_index: 1}
    n_per_cloud: 300
    size: [0.853, 0.64, 0.64]
    speed: 0.05
    gap: 0.3
    friction: 0.05
    gammas: [0.092, 0.37]
    t_end: 14.0
    t_efficiency: 10.0
    snapshots: [5.0, 14.0]
    dt: 0.1
    n_first: 50
    seeds: 2
    seed_base: 1000
  channel:
    providers: [paper, refit]
    size: [0.256, 0.64, 0.64]
    fluid: {density: 1.0, viscosity: 1.0e-5, bulk_velocity: 0.015625, n_cells: 32, two_way: false}
    spin_up: 200.0
    spin_up_dt: 1.0
    n_particles: 128
    friction: 0.05
    wall_restitution: 1.0
    wall_friction: 0.05
    gammas: [0.0, 0.037]
    t_end: 200.0
    dt: 0.5
    gravity: [0.0, 0.0, 0.0]
    seeds: 2
    seed_base: 2000
  sensitivity:
    provider: direct
    factors: [em-constant, insertion-random]
    clouds: {gamma_index: 1, seeds: 2}
    channel: {gamma_index: 1, seeds: 2}
collision_map:
  maps: [{dissipation: consistent, break_point: pull-off}]
  domain: {g_min: 1.0e-6, g_max: 1.0e+3, beta_min: 1.0e-8, beta_max: 100.0}
  degree: 8
  tol: 1.0e-5
  rtol: 1.0e-11
  threads: 2
  validation: {size: 500, seed: 31, rtol: 1.0e-12, boundary_points: 5}
