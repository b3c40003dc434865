"""Closure-fed providers against the direct soft-sphere reference in the scenes."""
import logging

import pandas as pd

from cohesive.study import pipeline
from cohesive.study import tradeoffs_scenes as tradeoffs

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
eff = {"clouds": pd.read_csv(i.clouds), "channel": pd.read_csv(i.channel)}
table = tradeoffs.scene_provider_comparison(pd.read_csv(i.pair), pd.read_csv(i.thresholds), eff,
                                            reference=snakemake.params.spec.get("reference", "direct"))
logging.info("\n%s", table.to_string())
pipeline.write_table(table, snakemake.output.table)
tradeoffs.plot_scene_provider_comparison(table, eff, snakemake.output.figure)  # PNG + PDF, each atomically
