# Full reproduction.  Units: R_eff [m], v0 [m/s], gamma [J/m^2], m_eff [kg], A [s].
# Pi1 = R*/(v0 A), Pi2 = m*/(gamma A^2), Pi3 = E* v0 A/gamma (Eq. 33); X = R* E* A^2/m*, Y = v0 A/R* (Eq. 36).
simulation:
  chunk_size: 4096
  threads: 1
integrator:
  dissipation: consistent
  break_point: pull-off
studies:
  paper_printed:
    description: "Eq. 34 and Eq. 37 ranges exactly as printed"
    sampler: sobol
    seed: 11
    impulse:
      size: 8192
      ranges: {Pi1: [1.67e+5, 1.167e+6], Pi2: [5.4e+12, 2.76e+13], Pi3: [162, 1620]}
    restitution:
      size: 2048
      ranges: {X: [0.005, 0.05], Y: [1.0e-6, 1.9e-5]}
    mapping: {R_eff: 0.01, v0: 0.01, gamma: 0.1, m_eff: 0.01, A: 1.0e-5}
  paper_cases:
    description: >
      Box spanned by the Section 6 grid (rho = 1000, E = 7 GPa, nu = 0.25, R* in {0.01, 0.02} m,
      v0 in {0.002, 0.05} m/s, A in {1e-4, 1e-5} s, gamma in [0.05, 1] J/m^2): exactly
      Pi1 2.0e+3..1.0e+6, Pi2 1.676e+6..2.681e+10, Pi3 74.67..3.733e+5, X 0.05570..22.28, Y 1.0e-6..5.0e-4
      (cohesive.study.designs.section6_ranges(0.05)), rounded outward.
    sampler: sobol
    seed: 12
    impulse:
      size: 8192
      ranges: {Pi1: [2.0e+3, 1.0e+6], Pi2: [1.6e+6, 2.7e+10], Pi3: [74, 3.8e+5]}
    restitution:
      size: 2048
      ranges: {X: [0.055, 22.5], Y: [9.9e-7, 5.0e-4]}
    mapping: {R_eff: 0.01, v0: 0.01, gamma: 0.1, m_eff: 0.01, A: 1.0e-5}
  wide:
    description: "several decades around both the printed and the Section 6 boxes"
    sampler: sobol
    seed: 13
    impulse:
      size: 16384
      ranges: {Pi1: [1.0e+3, 1.0e+8], Pi2: [1.0e+5, 1.0e+15], Pi3: [10, 1.0e+6]}
    restitution:
      size: 2048
      ranges: {X: [1.0e-4, 30], Y: [1.0e-8, 1.0e-3]}
    mapping: {R_eff: 0.01, v0: 0.01, gamma: 0.1, m_eff: 0.01, A: 1.0e-5}
  scene_box:
    description: >
      The scenes' collisions (docs/scenes.md, section 5), for the `refit` provider: pairs of the 5 mm
      spheres and their agglomerates (R* 2.5-5 mm, m* 0.26-1 g, E* = 3.73 GPa, A = 1e-6 s) at normal
      speeds 1e-6..2 m/s and gamma 0.0037..0.37 J/m^2 (the sensitivity study halves gamma):
      Pi1 1.2e+3..5e+9, Pi2 7e+8..4e+11, Pi3 0.01..2e+6, X 0.01..0.036, Y 4e-10..8e-4, rounded outward.
      No other impulse box reaches Pi3 < 10 (slow collisions: v0 < 1 mm/s at gamma = 0.37).
    sampler: sobol
    seed: 14
    impulse:
      size: 4096
      ranges: {Pi1: [1.0e+3, 1.0e+10], Pi2: [5.0e+8, 5.0e+11], Pi3: [1.0e-2, 3.0e+6]}
    restitution:
      size: 1024
      ranges: {X: [5.0e-3, 5.0e-2], Y: [1.0e-10, 1.0e-3]}
    mapping: {R_eff: 0.01, v0: 0.01, gamma: 0.1, m_eff: 0.01, A: 1.0e-5}
thresholds:
  size: 512
  iterations: 30
closures:
  jc_power:
    description: "Eq. 34 form refitted"
    target: J_c
    form: power
    inputs: [Pi1, Pi2, Pi3]
    bootstrap: 200
  jc_poly_pi:
    description: "flexible: polynomial in ln Pi1, ln Pi2, ln Pi3, degree by 5-fold CV"
    target: J_c
    form: poly
    inputs: [Pi1, Pi2, Pi3]
    degrees: [1, 2, 3, 4, 5]
  jc_power_gbeta:
    description: "power law in the integrator's own parameters: J_c/(m* v0) = C g^p beta^q"
    target: J_c
    form: power
    scale: momentum
    inputs: [g, beta]
    bootstrap: 200
  jc_gbeta:
    description: "physics closure: J_c/(m* v0) = F(g, beta), polynomial in ln g, ln beta"
    target: J_c
    form: poly
    scale: momentum
    inputs: [g, beta]
    degrees: [1, 2, 3, 4, 5, 6]
  jeff_gbeta:
    description: "soft-sphere-consistent impulse J_eff = m*(e_m - e) v0"
    target: J_eff
    form: poly
    scale: momentum
    inputs: [g, beta]
    degrees: [1, 2, 3, 4, 5, 6]
  e_gbeta:
    target: e
    form: poly
    inputs: [g, beta]
    degrees: [1, 2, 3, 4, 5, 6]
  tcol_gbeta:
    target: t_col
    form: poly
    inputs: [g, beta]
    degrees: [1, 2, 3, 4, 5, 6]
  amax_gbeta:
    target: a_max
    form: poly
    inputs: [g, beta]
    degrees: [1, 2, 3, 4, 5, 6]
  em_exp:
    description: "Eq. 37 form refitted"
    target: e_m
    form: exp
    inputs: [X, Y]
    bootstrap: 200
  em_series:
    description: "viscoelastic series 1 - C1 kappa + C2 kappa^2 at small kappa"
    target: e_m
    form: series
    inputs: [kappa]
    order: 2
    where: {kappa: [0.0, 0.05]}
    bootstrap: 200
  em_poly_kappa:
    description: "e_m depends on kappa only (gamma = 0: one parameter); polynomial in ln kappa"
    target: e_m
    form: poly
    inputs: [kappa]
    degrees: [1, 2, 3, 4, 5, 6]
  vstick_power:
    description: "sticking threshold v_stick A/R* = C (R*E*/gamma)^a (m*/(gamma A^2))^b; elastic limit a = -1/3, b = -1/2"
    target: v_stick
    form: power
    inputs: [Pi1Pi3, Pi2]
    bootstrap: 200
  vstick_poly:
    target: v_stick
    form: poly
    inputs: [Pi1Pi3, Pi2]
    degrees: [1, 2, 3, 4]
figures:
  gamma: {min: 0.0, max: 1.0, n: 101}
tradeoffs:
  # cost vs error of every integrator method and knob (results/tradeoffs/integrator.csv)
  integrator:
    study: paper_cases
    size: 200
    seed: 21
    rk4_steps: [250, 1000, 4000]
    rtols: [1.0e-6, 1.0e-8, 1.0e-10, 1.0e-12]
    paper: true
    repeats: 3
  # Pi over 10 decades beyond the printed Eq. 34 box on every side
  # 5000 points by default (the 10-minute budget); config/full.yaml: 20 000
  extremes: {size: 5000, decades: 10, seed: 22}
  # closure error vs number of design points
  learning_curve:
    study: paper_cases
    closures: [jc_power, jc_poly_pi, jc_gbeta, em_exp, em_poly_kappa]
    sizes: [32, 128, 512, 1500, 5000]
    seed: 23
  # scene time step: collision list, efficiency and cost against dt (reduced scenes)
  scene_dt: {dts: [0.1, 0.25, 0.5, 1.0], provider: paper, gamma_index: 2, seed: 7, clouds_particles: 1024,
             channel_particles: 512, channel_t_end: 1000.0}
  # closure-fed providers against the direct soft-sphere integrator in the scenes
  scene_providers: {reference: direct}
# Scenes of the paper's Section 8 (docs/scenes.md).  Providers: `paper` = the
# printed Eqs. 34 (reading B, the one our data support) and 37; `consistent` =
# our fitted e_m, J_eff = m*(e_m - e) v0 and sticking-speed closures (study
# `wide`); `refit` = the Eq. 34 power law and the Eq. 37 exponential refitted
# by the pipeline on the study `scene_box`, whose box covers the scenes' collisions;
# `direct` = the soft-sphere integrator at every collision (the accuracy
# reference; impulse J_c as the paper defines it); `direct_consistent` = the
# integrator with J_eff; `map` / `map_consistent` = the same two from the
# collision map (results/collision_map/, the integrator outside its domain).
scenes:
  threads: 1
  material: {radius: 0.005, density: 1000.0, youngs_modulus: 7.0e+9, poisson_ratio: 0.25, A: 1.0e-6}
  friction_load: net
  providers:
    paper: {kind: closure, e_m: "printed:eq37_printed", impulse: "printed:eq34_reading_B"}
    refit: {kind: closure, e_m: results/closures/scene_box/em_exp.json, impulse: results/closures/scene_box/jc_power.json}
    consistent:
      kind: closure
      e_m: results/closures/wide/em_poly_kappa.json
      impulse: results/closures/wide/jeff_gbeta.json
      v_stick: results/closures/wide/vstick_poly.json
    direct: {kind: direct, impulse: paper}
    direct_consistent: {kind: direct, impulse: consistent}
    map: {kind: map, file: results/collision_map/consistent_pull-off.npz, impulse: paper}
    map_consistent: {kind: map, file: results/collision_map/consistent_pull-off.npz, impulse: consistent}
  pair:
    friction: 0.15
    gammas: [0.0, 0.37]
    U_init: {min: 1.0e-4, max: 1.0, n: 41}
    impact_parameters: [0.0, 0.5]
    initial_gap: 1.0e-3
  clouds:
    providers: [paper, refit, consistent, direct, direct_consistent, map, map_consistent]
    snapshot: {provider: paper, gamma_index: 2}
    n_per_cloud: 4096
    size: [0.853, 0.64, 0.64]
    speed: 0.05
    gap: 0.3
    friction: 0.05
    gammas: [0.092, 0.185, 0.37]
    t_end: 28.0
    t_efficiency: 20.0
    snapshots: [10.0, 28.0]
    dt: 0.1
    n_first: 200
    seeds: 3
    seed_base: 1000
  channel:
    # reduced default (the 10-minute budget of `snakemake -j2`): 2 seeds, three gammas
    # and t_end = 500 s; the full study (config/full.yaml) is seeds: 5, t_end: 3000.0 and
    # gammas: [0.0, 0.0074, 0.0148, 0.0222, 0.0296, 0.037] (docs/scenes.md, section 9)
    providers: [paper, refit, consistent, direct, direct_consistent, map, map_consistent]
    size: [0.256, 0.64, 0.64]
    fluid: {density: 1.0, viscosity: 1.0e-5, bulk_velocity: 0.015625, n_cells: 128, two_way: false}
    spin_up: 2000.0
    spin_up_dt: 0.5
    n_particles: 2048
    friction: 0.05
    wall_restitution: 1.0
    wall_friction: 0.05
    gammas: [0.0, 0.0074, 0.037]
    t_end: 500.0
    # collisions are found exactly within a step; dt only sets how often the
    # drag sees a new fluid velocity (particle response time ~ 550 s):
    # dt = 0.1 ... 1 s give the same collision count and efficiency (results/tradeoffs/scene_dt.csv)
    dt: 1.0
    gravity: [0.0, 0.0, 0.0]
    seeds: 2
    seed_base: 2000
  # one factor at a time from each scene's baseline (direct provider), paired seeds
  # (results/scenes/sensitivity.csv; docs/scenes.md, section 11).  Reduced by default:
  # clouds 3 seeds, channel 2 seeds over the channel's t_end; the full study
  # (config/full.yaml) is clouds.seeds: 5, channel.seeds: 5 (and channel.t_end: 3000.0 above)
  sensitivity:
    provider: direct
    pair: {gamma: 0.37}
    clouds: {gamma_index: 2, seeds: 3}
    channel: {gamma_index: 1, seeds: 2}
# The collision map (docs/collision_map.md): every soft-sphere output over (g, beta)
# at integrator accuracy; results/collision_map/<dissipation>_<break point>.npz
collision_map:
  maps: [{dissipation: consistent, break_point: pull-off}]
  domain: {g_min: 1.0e-6, g_max: 1.0e+3, beta_min: 1.0e-8, beta_max: 100.0}
  degree: 10
  tol: 1.0e-8
  rtol: 1.0e-13
  threads: 2
  validation: {size: 100000, seed: 31, rtol: 1.0e-12, boundary_points: 200}
