"""One chunk of a study's design through the soft-sphere integrator."""
import logging

import pandas as pd

from cohesive import pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
design = pd.read_parquet(snakemake.input.design)
chunk = pipeline.chunk_of(design, int(snakemake.wildcards.chunk), int(snakemake.params.chunk_size))
logging.info("chunk %s of %s: points %d..%d", snakemake.wildcards.chunk, snakemake.wildcards.study,
             chunk["point"].min(), chunk["point"].max())
df = simulation.simulate(chunk, snakemake.params.integrator, threads=snakemake.threads)
df.insert(1, "chunk", int(snakemake.wildcards.chunk))
pipeline.write_table(df, snakemake.output[0])
