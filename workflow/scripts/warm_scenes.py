"""Compile the scene engine's kernels once (numba cache) before the scene jobs load them."""
import logging
import time

from cohesive.atomic import write_json
from cohesive.scenes import workflow
from cohesive.study import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
t0, c0 = time.perf_counter(), time.process_time()
info = {"collisions": workflow.warm_up()}
info["seconds"], info["cpu_seconds"] = time.perf_counter() - t0, time.process_time() - c0
info["code"] = pipeline.code_digest(snakemake.input.code)
logging.info("scene warm-up: %s", info)
write_json(snakemake.output[0], info, indent=1)
