"""closures.csv (parameters) and closure_metrics.csv (fit quality, fitted ranges)."""
import pandas as pd

from cohesive.study import pipeline, tables
from cohesive.closures import Closure

pipeline.setup_logging(snakemake.log[0])
params, metrics = tables.closure_tables([Closure.load(p) for p in snakemake.input.closures])
# the collision map beside the fits (closure `map`, docs/collision_map.md)
maps = [pd.read_csv(p) for p in snakemake.input.map_metrics]
if maps:
    metrics = pd.concat([metrics] + maps, ignore_index=True)
pipeline.write_table(params, snakemake.output.parameters)
pipeline.write_table(metrics, snakemake.output.metrics)
