"""Compile the integrator kernels once (numba cache) and record the compile time."""
import logging
import time

from cohesive.atomic import write_json
from cohesive.study import pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
t0 = time.perf_counter()
info = simulation.warm_up(snakemake.params.integrator)
info["seconds"] = time.perf_counter() - t0
info["code"] = pipeline.code_digest(snakemake.input.code)
logging.info("warm-up: %s", info)
write_json(snakemake.output[0], info, indent=1)
