# The full study, one switch away from the default (the default pipeline runs reduced
# ensembles to stay within 10 minutes on 2 cores: README "Reproduce", docs/scenes.md section 9):
#
#   snakemake -j2 --configfile config/config.yaml config/full.yaml
#
# Snakemake deep-merges the files in order, so this overlay holds only the keys it changes.
tradeoffs:
  extremes: {size: 20000, decades: 10, seed: 22}
scenes:
  clouds:
    seeds: 5
  channel:
    seeds: 5
    t_end: 3000.0
    gammas: [0.0, 0.0074, 0.0148, 0.0222, 0.0296, 0.037]
  sensitivity:
    clouds: {gamma_index: 2, seeds: 5}
    channel: {gamma_index: 1, seeds: 5}
