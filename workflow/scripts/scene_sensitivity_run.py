"""Sensitivity study: the baseline and every variant of one scene, every seed."""
import logging

from cohesive.study import pipeline, sensitivity
from cohesive.scenes import workflow

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
res = sensitivity.run_scene(snakemake.params.cfg, snakemake.wildcards.scene, flow_npz=snakemake.input.get("flow"),
                            log=logging.info)
workflow.write_json(res, snakemake.output.json)
