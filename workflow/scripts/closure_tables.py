"""closures.csv (parameters) and closure_metrics.csv (fit quality, fitted ranges)."""
from cohesive.study import pipeline, tables
from cohesive.closures import Closure

pipeline.setup_logging(snakemake.log[0])
params, metrics = tables.closure_tables([Closure.load(p) for p in snakemake.input.closures])
pipeline.write_table(params, snakemake.output.parameters)
pipeline.write_table(metrics, snakemake.output.metrics)
