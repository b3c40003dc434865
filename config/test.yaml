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
