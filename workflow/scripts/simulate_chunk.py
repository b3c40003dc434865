"""One chunk of a study's design through the soft-sphere integrator (reads only its rows; no pandas)."""
import logging
import sys

from cohesive.study import pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
# a bar when Snakemake runs in a terminal (script jobs inherit its stderr); none in SLURM logs
e_m_map = list(snakemake.input.e_m_map)  # [] unless studies.<name>.e_m_from: map
info = simulation.simulate_chunk(snakemake.input.design, snakemake.output[0], int(snakemake.wildcards.chunk),
                                 int(snakemake.params.chunk_size), snakemake.params.integrator,
                                 threads=snakemake.threads, progress=sys.stderr.isatty(),
                                 e_m_map=e_m_map[0] if e_m_map else None)
logging.info("chunk %s of %s: rows %d..%d (%d row groups)", snakemake.wildcards.chunk, snakemake.wildcards.study,
             info["start"], info["stop"] - 1, info["row_groups"])
