"""Clouds scene: every seed of one (provider, gamma)."""
from cohesive.study import pipeline
from cohesive.scenes import workflow

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
workflow.run_clouds_ensemble(snakemake.params.cfg, snakemake.wildcards.provider, snakemake.wildcards.gi,
                             snakemake.output.json, snakemake.output.npz)
