"""Simulate the paper's Section 6 grid for Figs. 3-5."""
import numpy as np

from cohesive.study import designs, pipeline, simulation

pipeline.setup_logging(snakemake.log[0])
pipeline.set_threads(snakemake.threads)
g = snakemake.params.gamma
grid = designs.section6_grid(np.linspace(g["min"], g["max"], int(g["n"])))
df = simulation.simulate(grid, snakemake.params.integrator, threads=snakemake.threads)
pipeline.write_table(df, snakemake.output.parquet)
pipeline.write_table(df, snakemake.output.csv)
