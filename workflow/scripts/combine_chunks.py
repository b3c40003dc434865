"""Combine a study's chunks (in chunk order) into points.parquet and points.csv, streaming."""
from cohesive.study import chunks, pipeline

pipeline.setup_logging(snakemake.log[0])
chunks.combine_chunks(snakemake.input.chunks, snakemake.output.parquet, snakemake.output.csv)
