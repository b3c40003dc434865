"""Compile the integrator kernels once (numba cache) and record the compile time."""
import json
import logging
import time

from cohesive.study import pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
t0 = time.perf_counter()
info = simulation.warm_up(snakemake.params.integrator)
info["seconds"] = time.perf_counter() - t0
info["code"] = pipeline.code_digest(snakemake.input.code)
logging.info("warm-up: %s", info)
pipeline.write_text(snakemake.output[0], json.dumps(info, indent=1))
