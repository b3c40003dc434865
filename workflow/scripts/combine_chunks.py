"""Combine a study's chunks (in chunk order) into points.parquet and points.csv, streaming."""
from cohesive.study import chunks, jobs

jobs.setup_logging(snakemake.log[0])
chunks.combine_chunks(snakemake.input, snakemake.output.parquet, snakemake.output.csv)
