"""One chunk of a study's design through the soft-sphere integrator."""
import logging
import sys

import pandas as pd

from cohesive.study import pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
design = pd.read_parquet(snakemake.input.design)
chunk = pipeline.chunk_of(design, int(snakemake.wildcards.chunk), int(snakemake.params.chunk_size))
logging.info("chunk %s of %s: points %d..%d", snakemake.wildcards.chunk, snakemake.wildcards.study,
             chunk["point"].min(), chunk["point"].max())
# a bar when Snakemake runs in a terminal (script jobs inherit its stderr); none in SLURM logs
df = simulation.simulate(chunk, snakemake.params.integrator, threads=snakemake.threads,
                         progress=sys.stderr.isatty())
df.insert(1, "chunk", int(snakemake.wildcards.chunk))
pipeline.write_table(df, snakemake.output[0])
