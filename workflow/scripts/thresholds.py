"""Sticking thresholds v_stick for the first impulse points of a study."""
import pandas as pd

from cohesive.study import pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
settings = snakemake.params.settings
design = pd.read_parquet(snakemake.input.design)
points = design[design["design"] == "impulse"].head(int(settings.get("size", 256)))
df = simulation.sticking_thresholds(points, snakemake.params.integrator, threads=snakemake.threads,
                                  iterations=int(settings.get("iterations", 30)))
pipeline.write_table(df, snakemake.output.parquet)
pipeline.write_table(df, snakemake.output.csv)
