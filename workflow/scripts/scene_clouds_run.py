"""Clouds scene: every seed of every gamma of one provider."""
from cohesive.study import pipeline
from cohesive.scenes import workflow

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
for gi, (json_path, npz_path) in enumerate(zip(snakemake.output.json, snakemake.output.npz)):
    workflow.run_clouds_ensemble(snakemake.params.cfg, snakemake.wildcards.provider, gi, json_path, npz_path)
