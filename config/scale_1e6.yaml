# 10^6 design points in chunks of 10^4: 100 simulation jobs (5 SLURM jobs with
# profiles/slurm's sim grouping).  For DAG/memory measurements of large designs
# (docs/scale-out.md) and for real scale-out runs:
#   /usr/bin/time -v snakemake -n --configfile config/scale_1e6.yaml
#   snakemake --profile profiles/slurm --configfile config/scale_1e6.yaml
# The boxes are the paper's printed ranges (config/config.yaml, paper_printed).
simulation:
  chunk_size: 100000
  threads: 1
integrator:
  dissipation: consistent
  break_point: pull-off
studies:
  large:
    description: "Eq. 34 and Eq. 37 ranges as printed, 9e5 + 1e5 points"
    sampler: sobol
    seed: 21
    impulse:
      size: 900000
      ranges: {Pi1: [1.67e+5, 1.167e+6], Pi2: [5.4e+12, 2.76e+13], Pi3: [162, 1620]}
    restitution:
      size: 100000
      ranges: {X: [0.005, 0.05], Y: [1.0e-6, 1.9e-5]}
    mapping: {R_eff: 0.01, v0: 0.01, gamma: 0.1, m_eff: 0.01, A: 1.0e-5}
thresholds:
  size: 512
  iterations: 30
closures:
  jc_power:
    target: J_c
    form: power
    inputs: [Pi1, Pi2, Pi3]
    bootstrap: 200
  jc_gbeta:
    target: J_c
    form: poly
    scale: momentum
    inputs: [g, beta]
    degrees: [1, 2, 3, 4, 5, 6]
  em_exp:
    target: e_m
    form: exp
    inputs: [X, Y]
    bootstrap: 200
  em_series:
    target: e_m
    form: series
    inputs: [kappa]
    order: 2
    where: {kappa: [0.0, 0.05]}
    bootstrap: 200
  vstick_power:
    target: v_stick
    form: power
    inputs: [Pi1Pi3, Pi2]
    bootstrap: 200
figures:
  gamma: {min: 0.0, max: 1.0, n: 101}
