"""Closure-fed providers against the direct model of the same impulse definition in the scenes,
and the three sources of difference (printed vs refitted coefficients, form vs exact, impulse model)."""
import logging

import pandas as pd

from cohesive.study import pipeline
from cohesive.study import tradeoffs_scenes as tradeoffs
from cohesive.study.plotting import tradeoffs as plots

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
spec = snakemake.params.spec
eff = {"clouds": pd.read_csv(i.clouds), "channel": pd.read_csv(i.channel)}
pair, thr = pd.read_csv(i.pair), pd.read_csv(i.thresholds)
runs = tradeoffs.seed_runs(i.runs)
providers = set(pair["provider"]) | {p for _, p, _ in runs}
table = tradeoffs.scene_provider_comparison(pair, thr, runs, tradeoffs.comparison_pairs(providers, spec))
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
sources = [(p, r) for _, p, r in tradeoffs.DIFFERENCE_SOURCES]
diff = tradeoffs.difference_sources(tradeoffs.scene_provider_comparison(pair, thr, runs, sources))
logging.info("\n%s", diff.to_string())
pipeline.write_table(diff, snakemake.output.differences)
plots.plot_scene_provider_comparison(table, eff, snakemake.output.figure)  # PNG + PDF, each atomically
