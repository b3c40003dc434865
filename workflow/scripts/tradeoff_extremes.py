"""Extremes stress study: Pi over many decades beyond the paper's ranges."""
import logging

from cohesive.study import pipeline
from cohesive.study import tradeoffs_integrator as tradeoffs

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
spec = snakemake.params.spec
options = {k: v for k, v in snakemake.params.integrator.items() if k in ("dissipation", "break_point")}
sample = tradeoffs.extremes_sample(int(spec["size"]), float(spec["decades"]), int(spec["seed"]))
points, summary = tradeoffs.extremes_study(sample, threads=snakemake.threads, options=options)
logging.info("\n%s", summary.to_string())
failed = int((points["status"] < 0).sum())
if failed:
    # a failure is a bug to fix, not a row to drop: keep the table, say so loudly
    logging.error("%d of %d extreme points did not end physically", failed, len(points))
pipeline.write_table(points, snakemake.output.points)
pipeline.write_table(summary, snakemake.output.summary)
