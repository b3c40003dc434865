"""Sensitivity study: every seed of one variant (or the baseline) of one scene."""
from cohesive.study import pipeline, sensitivity
from cohesive.scenes import workflow

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
i = snakemake.input
res = sensitivity.run_variant(snakemake.params.cfg, snakemake.wildcards.scene, snakemake.wildcards.variant,
                              flow_npz=i.get("flow"), baseline_json=i.get("baseline"))
workflow.write_json(res, snakemake.output.json)
