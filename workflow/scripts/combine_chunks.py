"""Combine a study's chunks into points.parquet and points.csv."""
import logging

from cohesive.study import pipeline

pipeline.setup_logging(snakemake.log[0])
df = pipeline.combine(snakemake.input.chunks)
logging.info("%d points, status %s", len(df), df["status"].value_counts().to_dict())
pipeline.write_table(df, snakemake.output.parquet)
pipeline.write_table(df, snakemake.output.csv)
